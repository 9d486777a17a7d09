"""What an adversarial probe broke in the generated programs (issue 13),
kept broken here: each test failed before its fix.  So far: a FIFO as the
log (it blocked the program for ever), start-up errors after 'start' lines
(runtime/tests: test_no_start_before_every_thread), and numbers read
loosely on the command line."""

from __future__ import annotations

import os
import subprocess
import threading
import time
from pathlib import Path

import pytest

from conftest import ROOT, run_onika


@pytest.fixture(scope="module")
def tour(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("tour")
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", d], timeout=300)
    assert r.returncode == 0, r.stderr
    return d / "tour"


def run(exe: Path, *args, cwd: Path, timeout: float = 30) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_a_fifo_as_the_log_is_refused_at_once(tour, tmp_path):
    fifo = tmp_path / "log.fifo"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    r = run(tour, "--log", fifo, cwd=tmp_path, timeout=10)           # it used to block here for ever
    assert time.monotonic() - t0 < 5
    assert r.returncode == 4, r.stderr
    assert (f"onika: log file {fifo} is a FIFO, not a regular file: give --log-special to write the log to it "
            "(without its metadata file)") in r.stderr
    assert "start ->" not in r.stdout


def test_a_fifo_nothing_reads_is_refused_even_when_asked_for(tour, tmp_path):
    fifo = tmp_path / "log.fifo"
    os.mkfifo(fifo)
    r = run(tour, "--log", fifo, "--log-special", cwd=tmp_path, timeout=10)
    assert r.returncode == 4, r.stderr
    assert f"cannot open log file {fifo}: No such device or address (a FIFO that nothing reads)" in r.stderr


def test_a_fifo_with_a_reader_gets_the_whole_log_when_asked_for(tour, tmp_path):
    fifo = tmp_path / "log.fifo"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "rb").read()))
    reader.start()
    time.sleep(0.2)                                                   # the reader opens first
    r = run(tour, "--log", fifo, "--log-special", "--log-vars", "q", cwd=tmp_path, timeout=60)
    reader.join(30)
    assert r.returncode == 0, r.stderr
    lines = got[0].decode().splitlines()
    assert lines[0] == "time,cycle,job[arm],q[yaw],q[shoulder],q[elbow]"
    assert len(lines) == 1 + 3751
    assert not (tmp_path / "log.fifo.json").exists()                   # no metadata beside a FIFO


def test_a_device_is_refused_unless_asked_for(tour, tmp_path):
    r = run(tour, "--log", "/dev/null", cwd=tmp_path)
    assert r.returncode == 4 and "log file /dev/null is a character device, not a regular file" in r.stderr
    r = run(tour, "--log", "/dev/null", "--log-special", cwd=tmp_path)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("args,message", [
    (["--duration", " 5"], "onika: --duration needs a positive number of seconds, in decimal (for example 2.5 or "
                           "1e-3), not ' 5'"),
    (["--duration", "0x10"], "not '0x10'"),
    (["--watchdog", "1e-999"], "--watchdog needs a number of seconds (0: off), in decimal"),
    (["--set", "ctl.omega=0x10"], "onika: --set ctl.omega=0x10: '0x10' is not a number (write a decimal number, for "
                               "example 2.5 or -1e-3)"),
    (["--set", "ctl.omega= 400"], "' 400' is not a number"),
    (["--set", "traj.duration=1e-320"], "1e-320 is too small to be stored (it would become 0"),
])
def test_numbers_on_the_command_line_are_read_strictly(tour, tmp_path, args, message):
    r = run(tour, *args, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr
    assert "start ->" not in r.stdout


@pytest.fixture
def small_disk(tmp_path):
    """A 512 KiB tmpfs: a full disk in a folder of its own (needs root)."""
    d = tmp_path / "small"
    d.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=512k", "tmpfs", str(d)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    yield d
    subprocess.run(["umount", str(d)], check=False)


def test_a_full_disk_stops_the_program_with_whole_rows(tour, tmp_path, small_disk):
    import json
    import pandas as pd
    log = small_disk / "run.csv"
    r = run(tour, "--log", log, "--trace", cwd=tmp_path, timeout=60)   # about 1.2 MB of rows
    assert r.returncode == 7, r.stderr[-3000:]
    said = [i for i, line in enumerate(r.stderr.splitlines())
            if line.startswith(f"onika: cannot write log file {log}: No space left on device (it holds rows 0 to ")]
    assert len(said) == 1, r.stderr[-3000:]                          # once, when it happened
    lines = r.stderr.splitlines()
    # the orderly shutdown (the log's thread may find the full disk only as the run ends: the
    # simulated clock runs ahead of it, by up to a ring of rows)
    assert "onika: trace: task robot: Off" in lines and "onika: trace: task robot: Kill" in lines
    assert lines[-1].startswith("onika: tour: the run log could not be written at t=") and lines[-1].endswith("(exit 7)")
    text = log.read_text()
    assert text.endswith("\n")                                          # whole rows only
    df = pd.read_csv(log)
    assert not df.isna().any().any() and df["cycle"].diff().dropna().eq(1).all()
    assert 100 < len(df) < 3751
    meta = json.loads(Path(f"{log}.json").read_text())                  # parses; says it is incomplete, from where
    assert meta["complete"] is False and meta["write_error"] == "No space left on device"
    assert meta["incomplete_from_row"] == meta["rows"] == len(df)
    assert meta["end"]["exit"] == 7
    assert sorted(p.name for p in small_disk.iterdir()) == ["run.csv", "run.csv.json"]


# Module names taken from the C library's and MuJoCo's exported symbols
# (issue 13, item 3): `sem` defined sem_init, and the program crashed in
# start-up with no message; `mju` defined mju_error.
CLASHING = ["sem", "pthread_mutex", "mtx", "cnd", "inotify", "mju"]
ROUTINES = ["init", "on", "cycle", "off", "kill", "error", "clear"]


def test_module_names_never_take_a_librarys_symbols(tmp_path):
    mods = tmp_path / "mods"
    for name in CLASHING:
        d = mods / name
        d.mkdir(parents=True)
        (d / f"{name}.module.yaml").write_text(
            f"kind: module\nname: {name}\nsummary: A module named like a library's functions.\n"
            f"timing: periodic\nfrequency: 100\nports:\n  - {{var: x_{name}, type: double, mode: out-var}}\n"
            f"build:\n  sources: [{name}.c]\n")
        body = "\n".join(f"int {name}_{r}(onk_ctx *ctx) {{ (void)ctx; return ONK_OK; }}" for r in ROUTINES
                         if r not in ("init", "cycle"))
        # Init writes its output's first value, as modules do: called by the C library as sem_init(&s, 0, 0),
        # it would write through a pointer that is not one
        body += f"\nint {name}_init(onk_ctx *ctx) {{ ONK_PORT(ctx, {name}_PORT_x_{name}, double)[0] = 0.5; return ONK_OK; }}"
        (d / f"{name}.c").write_text(
            f'#include "{name}.ports.h"\n{body}\n'
            f"int {name}_cycle(onk_ctx *ctx) {{ ONK_PORT(ctx, {name}_PORT_x_{name}, double)[0] += 1; return ONK_OK; }}\n")
    tasks = "".join(f"  - {{task: t_{n}, module: {n}}}\n" for n in CLASHING)
    (tmp_path / "clash.job.yaml").write_text(
        f"kind: job\nname: clash\ntasks:\n  - task: robot\n    module: robot_mujoco\n"
        f"    set: {{model: {ROOT / 'examples' / 'robots' / 'arm3.urdf'}}}\n  - {{task: hold, module: joint_hold}}\n"
        f"  - {{task: pid, module: joint_pid}}\n  - {{task: timer, module: timer}}\n"
        f"{tasks}post:\n  until: timer_done\n  timeout: 10\n")
    (tmp_path / "clash.app.yaml").write_text(
        "kind: application\nname: clash\nsubsystems:\n  - name: arm\n    icons:\n"
        "      - job: clash\n      - {object: duration, value: 0.1}\n")
    env = {"ONIKA_PATH": str(mods)}
    r = run_onika(["build", tmp_path / "clash.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=env,
                  timeout=300)
    assert r.returncode == 0, r.stderr
    r = run(tmp_path / "b" / "clash", "--report", ",".join(f"x_{n}" for n in CLASHING), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr                       # it used to crash at start-up
    for n in CLASHING:
        assert f"onika: final x_{n} = " in r.stdout
    syms = subprocess.run(["nm", str(tmp_path / "b" / "clash")], capture_output=True, text=True).stdout.split()
    assert "onkm_sem_init" in syms and "onkm_mju_error" in syms and "sem_init" not in syms


# A crash in a module (issue 13, item 4): the handler says which task and
# routine, at which time and cycle, writes out the log's rows whole, then
# re-raises: the standard exit status stays.
FAULTY = Path(__file__).parent / "apps" / "faulty.app.yaml"
FAULT_AT = 100                 # the fault task's Cycle of the fault: the tick 751 + 100 of the run
FAULT_TICK = 751 + FAULT_AT


@pytest.fixture(scope="module")
def faulty(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("faulty")
    r = run_onika(["build", FAULTY, "-o", d], timeout=300)
    assert r.returncode == 0, r.stderr
    return d / "faulty"


def check_log_whole_to(log: Path, last_cycle: int, reason: str) -> None:
    import json
    import pandas as pd
    assert log.read_text().endswith("\n")
    df = pd.read_csv(log)
    assert list(df["cycle"]) == list(range(last_cycle + 1))           # no row lost, none cut
    meta = json.loads(Path(f"{log}.json").read_text())
    assert meta["complete"] is False and reason in meta["end"]["reason"], meta["end"]


@pytest.mark.parametrize("kind,sig", [("segv", "SIGSEGV"), ("abort", "SIGABRT")])
def test_a_crash_in_a_module_is_said_and_the_log_kept(faulty, tmp_path, kind, sig):
    import signal as sg
    log = tmp_path / "run.csv"
    r = run(faulty, "--set", f"fault.kind={kind}", "--set", f"fault.at_cycle={FAULT_AT}", "--log", log,
            cwd=tmp_path)
    assert r.returncode == -getattr(sg, sig), r.stderr                # the standard end: killed by the signal
    t = f"{FAULT_TICK * 0.002:.6f}"
    assert (f"onika: fatal signal {sig} in task fault (subsystem arm), in its Cycle routine, at t={t} s, "
            f"cycle {FAULT_TICK}: the program ends at once; the run log is whole up to the last finished tick"
            ) in r.stderr
    check_log_whole_to(log, FAULT_TICK - 1, f"fatal signal {sig} in task fault")


def test_a_module_that_calls_exit_does_not_look_like_a_completed_application(faulty, tmp_path):
    log = tmp_path / "run.csv"
    r = run(faulty, "--set", "fault.kind=exit", "--set", f"fault.at_cycle={FAULT_AT}", "--log", log, cwd=tmp_path)
    assert r.returncode == 1, r.stderr                                  # exit(0) from the module
    assert "application complete" not in r.stdout + r.stderr
    assert (f"onika: exit() was called in task fault (subsystem arm), in its Cycle routine, at "
            f"t={FAULT_TICK * 0.002:.6f} s, cycle {FAULT_TICK}: the application did not complete (exit 1)") in r.stderr
    check_log_whole_to(log, FAULT_TICK - 1, "exit() was called in task fault")


@pytest.mark.parametrize("sig,code", [("SIGHUP", 129), ("SIGQUIT", 131), ("SIGUSR1", 138), ("SIGUSR2", 140)])
def test_hangup_quit_and_user_signals_shut_down_in_order(faulty, tmp_path, sig, code):
    import signal as sg
    log = tmp_path / "run.csv"
    p = subprocess.Popen([str(faulty), "--realtime", "--log", str(log), "--trace"], cwd=tmp_path,  # runs 2 s
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(0.3)
    p.send_signal(getattr(sg, sig))
    out, err = p.communicate(timeout=30)
    assert p.returncode == code, err[-2000:]
    assert f"onika: stopped by {sig} at t=" in err
    assert "onika: trace: task robot: Off" in err and "onika: trace: task robot: Kill" in err
    import json
    meta = json.loads(Path(f"{log}.json").read_text())
    assert meta["complete"] is True and meta["end"]["exit"] == code


# Unstable physics (issue 13, item 1): MuJoCo resets a state that blew up
# and says so once on stdout, with a MUJOCO_LOG.TXT in the current folder;
# the tour then went on to "application complete".
@pytest.mark.parametrize("damping,said", [
    ("-5", "task robot: cycle error: joint yaw (DOF 0) at "),                          # it drifts beyond its limits
    # it blows up at once: on joint_ctpd (whose model has the same damping) the joint leaves its limits in
    # the second cycle, before MuJoCo's reset, which joint_pid met first
    ("-1e12", "task robot: cycle error: joint yaw (DOF 0) at "),
])
def test_unstable_physics_is_an_error_of_the_robot_interface(tour, tmp_path, damping, said):
    urdf = tmp_path / "unstable.urdf"
    urdf.write_text((ROOT / "examples" / "robots" / "arm3.urdf").read_text().replace('damping="0.5"',
                                                                                      f'damping="{damping}"'))
    r = run(tour, "--set", f"robot.model={urdf}", cwd=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    assert said in r.stderr and "job move_to failed: task robot:" in r.stderr
    assert "application complete" not in r.stdout
    assert "WARNING" not in r.stdout and not (tmp_path / "MUJOCO_LOG.TXT").exists()
    if "MuJoCo reset the simulation" in r.stderr:
        assert "onika: MuJoCo warning (task robot): Nan, Inf or huge value in QACC at DOF 0" in r.stderr


def test_unstable_physics_in_a_shared_world_is_an_error_of_the_world(tmp_path):
    scene = tmp_path / "two_arms.xml"
    scene.write_text((ROOT / "examples" / "scenes" / "two_arms.xml").read_text().replace('damping="0.5"',
                                                                                          'damping="-1e12"'))
    d = tmp_path / "b"
    r = run_onika(["build", ROOT / "examples" / "apps" / "two_arms.app.yaml", "-o", d], timeout=300)
    assert r.returncode == 0, r.stderr
    r = run(d / "two_arms", "--set", f"world.model={scene}", cwd=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "world: task world: cycle error: joint left_yaw (DOF 0) at " in r.stderr   # far beyond [-2.6, 2.6]
    assert "application complete" not in r.stdout and not (tmp_path / "MUJOCO_LOG.TXT").exists()
