"""Faults: what a user sees when a module fails, writes a bad number,
overruns or hangs, when a resource is missing at start-up, and when the
program is stopped by SIGINT or SIGTERM at any time.

The fault-injection module (modules/fault) sits in the torque path of
tests/faults/apps/faulty.app.yaml (clean_move, faulty_move, clean_move: the
fault task exists only in faulty_move, between the controller and the
robot); each test picks the fault with --set fault.kind=... .  The job
policy for task errors is FAIL (the only one jobs can choose today); policy
CLEAR (Clear retried every tick, hold ticks meanwhile) is tested in the
runtime's C unit tests (runtime/tests/test_main.c).
"""

from __future__ import annotations

import concurrent.futures
import csv
import math
import random
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

HERE = Path(__file__).parent
APPS = HERE / "apps"
TRANSITION = re.compile(r"^\[t=(\d+\.\d+) s, cycle (\d+)\] (\w+): (\w+) -> (\w+)$", re.M)
FAULT_AT = 100            # the fault task's Cycle at which the fault starts (0.2 s into faulty_move)
FAULT_TICK = 751 + FAULT_AT  # faulty_move starts cycling at tick 751 (clean_move ends at tick 750)


@pytest.fixture(scope="module")
def exes(tmp_path_factory) -> dict[str, Path]:
    """faulty, tour and two_arms, built in parallel."""
    out = tmp_path_factory.mktemp("faults")
    apps = {"faulty": APPS / "faulty.app.yaml", "tour": ROOT / "examples" / "apps" / "tour.app.yaml",
            "two_arms": ROOT / "examples" / "apps" / "two_arms.app.yaml"}

    def build(name):
        r = run_onika(["build", apps[name], "-o", out / name], timeout=600)
        assert r.returncode == 0, r.stderr
        return out / name / name

    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        return dict(zip(apps, pool.map(build, apps)))


def run(exe: Path, *args, cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def fault(exes, tmp_path, kind, *args, at=FAULT_AT, timeout=60):
    return run(exes["faulty"], "--set", f"fault.kind={kind}", "--set", f"fault.at_cycle={at}", *args, cwd=tmp_path,
               timeout=timeout)


def jobs(stdout: str) -> list[tuple[str, str]]:
    return [(a, b) for _, _, _, a, b in TRANSITION.findall(stdout)]


def stats(stdout: str) -> dict[str, int]:
    return {k: int(v) for k, v in re.findall(r"onika: stats: (?:task|subsystem) (\S+): (\d+)", stdout)}


def read_log(path: Path) -> tuple[list[str], list[list[str]]]:
    """Header and rows; asserts the file is whole: a header, then only whole
    rows with the header's column count, cycles 0, 1, 2, ... in order."""
    text = path.read_text()
    assert text == "" or text.endswith("\n"), "the log ends in the middle of a row"
    lines = text.splitlines()
    assert lines, "the log has no header"
    header = lines[0].split(",")
    assert header[:2] == ["time", "cycle"]
    rows = [line.split(",") for line in lines[1:]]
    jobs = [i for i, h in enumerate(header) if h.startswith("job[")]   # the job each subsystem ran: names
    assert jobs == list(range(2, 2 + len(jobs))) and jobs, header
    for i, row in enumerate(rows):
        assert len(row) == len(header), (i, row)
        assert int(row[1]) == i, (i, row)
        for k, v in enumerate(row):
            if k not in jobs:
                float(v)
    keep = [k for k in range(len(header)) if k not in jobs]
    return [header[k] for k in keep], [[row[k] for k in keep] for row in rows]


# --------------------------------------------------------------------------
# faults in a module
# --------------------------------------------------------------------------

def test_no_fault_the_application_completes(exes, tmp_path):
    r = fault(exes, tmp_path, "none", "--stats")
    assert r.returncode == 0, r.stderr
    assert jobs(r.stdout) == [("start", "clean_move"), ("clean_move", "faulty_move"), ("faulty_move", "clean_move"),
                              ("clean_move", "done")]
    assert stats(r.stdout)["fault"] == 750


def test_init_error_at_start_up_kills_the_task_which_is_not_created(exes, tmp_path):
    r = fault(exes, tmp_path, "init", "--stats", "--trace")
    assert r.returncode == 4, r.stderr
    assert ("[t=0.000000 s, cycle 0] arm: task fault: init failed: fault injected: Init fails (kind init) "
            "(killed, not created)") in r.stderr
    assert "arm: start-up failed: task fault: init failed: fault injected: Init fails (kind init)" in r.stderr
    assert "onika: faulty: start-up error at t=0.000000 s (exit 4)" in r.stderr
    assert "onika: trace: task fault: Init\nonika: trace: task fault: Kill\n" in r.stderr  # Kill at once
    assert r.stderr.count("onika: trace: task fault: Kill") == 1   # not killed again at shutdown
    assert "task fault: On" not in r.stderr
    assert stats(r.stdout)["fault"] == 0 and stats(r.stdout)["robot"] == 0
    assert jobs(r.stdout) == []                                     # nothing moved


def test_init_error_at_a_static_reconfiguration_fails_the_job(exes, tmp_path):
    r = fault(exes, tmp_path, "init", "--mode", "static", "--stats")
    assert r.returncode == 1, r.stderr
    assert jobs(r.stdout) == [("start", "clean_move"), ("clean_move", "faulty_move")]
    assert "arm: task fault: init failed: fault injected: Init fails (kind init) (killed, not created)" in r.stderr
    assert ("[t=1.502000 s, cycle 751] arm: job faulty_move failed: task fault: init failed: fault injected: "
            "Init fails (kind init)") in r.stderr
    assert "onika: faulty: task or job error at t=1.502000 s (exit 1)" in r.stderr
    assert stats(r.stdout)["fault"] == 0


def test_recoverable_cycle_error_continues(exes, tmp_path):
    r = fault(exes, tmp_path, "cycle", "--stats")
    assert r.returncode == 0, r.stderr
    assert (f"[t={FAULT_TICK * 0.002:.6f} s, cycle {FAULT_TICK}] arm: task fault: cycle error: fault injected: "
            f"Cycle fails at cycle {FAULT_AT} (recoverable) (recovered)") in r.stderr
    assert jobs(r.stdout)[-1] == ("clean_move", "done")
    assert stats(r.stdout)["fault"] == 750


def test_unrecoverable_cycle_error_suspends_the_task_and_fails_the_job(exes, tmp_path):
    r = fault(exes, tmp_path, "cycle_fatal", "--stats", "--trace")
    assert r.returncode == 1, r.stderr
    at = f"[t={FAULT_TICK * 0.002:.6f} s, cycle {FAULT_TICK}] arm:"
    assert (f"{at} task fault: cycle error: fault injected: Cycle fails at cycle {FAULT_AT} "
            "(not recovered, task suspended)") in r.stderr
    assert f"{at} job faulty_move failed: task fault: fault injected: Cycle fails at cycle {FAULT_AT}" in r.stderr
    assert f"onika: faulty: task or job error at t={FAULT_TICK * 0.002:.6f} s (exit 1)" in r.stderr
    assert stats(r.stdout)["fault"] == FAULT_AT + 1
    shutdown = r.stderr[r.stderr.index("job faulty_move failed"):]
    assert "task fault: Off" not in shutdown                       # suspended: not turned Off,
    assert "task fault: Kill" in shutdown                          # but killed
    assert "task fault: Clear" not in r.stderr                     # policy FAIL: no Clear


@pytest.mark.parametrize("kind", ["clear", "clear_fail"])
def test_clear_is_not_tried_under_policy_fail(exes, tmp_path, kind):
    """Clear (passing for kind clear, never for clear_fail) is only called by
    policy CLEAR (runtime/tests: test_clear_policy_hold_ticks)."""
    r = fault(exes, tmp_path, kind, "--set", "fault.clear_after=0", "--trace")
    assert r.returncode == 1
    assert "task fault: Clear" not in r.stderr and "error cleared" not in r.stderr
    assert f"job faulty_move failed: task fault: fault injected: Cycle fails at cycle {FAULT_AT}" in r.stderr


@pytest.mark.parametrize("kind,shown", [("nan", "nan"), ("inf", "inf")])
def test_bad_number_is_caught_at_copy_out_and_the_robot_holds(exes, tmp_path, kind, shown):
    log = tmp_path / "log.csv"
    r = fault(exes, tmp_path, kind, "--set", "fault.elem=1", "--log", log, "--log-vars", "q,tau,tau_pid")
    assert r.returncode == 1, r.stderr
    at = f"[t={FAULT_TICK * 0.002:.6f} s, cycle {FAULT_TICK}] arm:"
    why = f"non-finite value tau[1] = {shown} (not copied to the table)"
    assert f"{at} task fault: cycle error: {why} (not recovered, task suspended)" in r.stderr
    assert f"{at} job faulty_move failed: task fault: {why}" in r.stderr
    header, rows = read_log(log)
    assert len(rows) == FAULT_TICK + 1                             # up to the tick of the fault
    values = [float(v) for row in rows for v in row]
    assert all(math.isfinite(v) for v in values)                   # the bad value never reached the table
    q = [h for h in header if h.startswith("q[")]
    tau = [header.index(h) for h in header if h.startswith("tau[")]
    # tau in the table at the fault is the last good command, and the arm did not jump
    assert [rows[-1][i] for i in tau] == [rows[-2][i] for i in tau]
    before, last = rows[FAULT_TICK - 1], rows[-1]
    assert max(abs(float(last[header.index(h)]) - float(before[header.index(h)])) for h in q) < 1e-3


def test_bad_number_recovered_by_error_keeps_going(exes, tmp_path):
    log = tmp_path / "log.csv"
    r = fault(exes, tmp_path, "nan", "--set", "fault.times=5", "--set", "fault.recover=true", "--log", log,
              "--log-vars", "tau")
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("task fault: cycle error: non-finite value tau[0] = nan (not copied to the table) "
                          "(recovered)") == 5
    _, rows = read_log(log)
    assert all(math.isfinite(float(v)) for row in rows for v in row)


def test_overrun_is_counted_and_reported_in_real_time(exes, tmp_path):
    args = ["--set", "traj.duration=0.1", "--set", "fault.times=5", "--set", "fault.busy=3"]
    r = fault(exes, tmp_path, "overrun", "--realtime", "--duration", "2", *args, at=10)  # three 0.1 s moves
    assert r.returncode == 0, r.stderr
    first = re.search(r"\] arm: task fault: overrun: its Cycle took (\d+\.\d+) ms, longer than its period "
                      r"2\.000 ms \(the count is printed at the end\)", r.stderr)
    assert first and float(first.group(1)) >= 6.0, r.stderr        # busy-waits 3 periods
    count = re.search(r"onika: realtime: task fault: 5 overruns \(Cycle longer than its period 2\.000 ms\), "
                      r"longest Cycle (\d+\.\d+) ms", r.stderr)
    assert count and float(count.group(1)) >= 6.0, r.stderr
    assert r.stderr.count("overrun: its Cycle took") == 1           # said once, then counted
    assert re.search(r"onika: realtime: \d+ ticks, [1-9]\d* overruns", r.stderr)
    # simulated time: an overrun only costs time
    r = fault(exes, tmp_path, "overrun", *args, at=10)
    assert r.returncode == 0 and "overrun" not in r.stderr


@pytest.mark.parametrize("kind,routine,args,limit", [
    ("hang", "Cycle", [], "1.000"),                   # the default limit: max(1 s, 100 periods)
    ("hang", "Cycle", ["--watchdog", "0.3"], "0.300"),
    ("hang_init", "Init", ["--watchdog", "0.3"], "0.300"),
])
def test_a_hang_is_ended_by_the_watchdog(exes, tmp_path, kind, routine, args, limit):
    log = tmp_path / "log.csv"
    t0 = time.monotonic()
    r = fault(exes, tmp_path, kind, "--log", log, "--log-vars", "q", *args, timeout=20)
    took = time.monotonic() - t0
    assert r.returncode == 6, r.stderr
    assert took < float(limit) + 2
    assert re.search(rf"onika: watchdog: task fault \(subsystem arm\) has been in its {routine} routine for "
                     rf"\d+\.\d+ s \(limit {limit} s\): it does not return\n", r.stderr), r.stderr
    assert (f"onika: faulty: stopped by the watchdog: task fault hangs in {routine}; no Off or Kill after a hang, "
            "log flushed (exit 6)") in r.stderr
    if kind == "hang":
        _, rows = read_log(log)
        assert len(rows) == FAULT_TICK                              # every tick before the hung one, whole
    else:
        assert jobs(r.stdout) == []


# --------------------------------------------------------------------------
# bad resources: clear errors at start-up, before anything moves
# --------------------------------------------------------------------------

ARM6 = ROOT / "examples" / "robots" / "arm6.urdf"


@pytest.mark.parametrize("args,code,message", [
    (["--set", "robot.model=/nonexistent/arm3.urdf"], 4,
     "arm: task robot: init failed: model file '/nonexistent/arm3.urdf' (modifier model): No such file or directory "
     "(killed, not created)"),
    (["--set", f"robot.model={APPS / 'broken.urdf'}"], 4,
     f"arm: task robot: init failed: model file '{APPS / 'broken.urdf'}' (modifier model) cannot be loaded: "
     "XML parse error"),
    (["--set", f"robot.model={ARM6}"], 4,
     "arm: start-up failed: step 1 (job clean_move): object joint_position at faulty.app.yaml:10 has 3 values, "
     "but traj.goal has NDOF=6 elements"),
    (["--mode", "static", "--set", f"robot.model={ARM6}"], 4,
     "arm: start-up failed: task traj: cannot create: modifier goal was given 3 values, but NDOF=6"),
    (["--set", "pid.kp=300,300"], 4,
     "arm: start-up failed: task pid: cannot create: modifier kp was given 2 values, but NDOF=3"),
    (["--log", "/nonexistent/dir/log.csv"], 4,
     "onika: cannot open log file /nonexistent/dir/log.csv: No such file or directory"),
    (["--log", "."], 4, "onika: cannot open log file .: Is a directory"),
    (["--set", "fault.nope=1"], 2,
     "onika: --set fault.nope=1: task 'fault' has no modifier 'nope' (modifiers: kind at_cycle times elem busy "
     "clear_after recover)"),
    (["--set", "nobody.kp=1"], 2, "onika: --set nobody.kp=1: unknown task 'nobody'"),
    (["--set", "fault.at_cycle=-1"], 2,
     "onika: --set fault.at_cycle=-1: value -1 out of range [0, 1e+09] for fault.at_cycle"),
])
def test_start_up_errors_stop_the_program_before_anything_moves(exes, tmp_path, args, code, message):
    r = run(exes["faulty"], *args, "--trace", cwd=tmp_path)
    assert r.returncode == code, r.stderr
    assert message in r.stderr, r.stderr
    assert jobs(r.stdout) == []                                    # no transition, no tick
    assert "task robot: On" not in r.stderr
    word = "start-up error" if code == 4 else "usage error"
    assert re.search(rf"onika: faulty: {word}(, nothing started| at t=0\.000000 s) \(exit {code}\)", r.stderr)


# --------------------------------------------------------------------------
# signals at random times
# --------------------------------------------------------------------------

KILLS = 30


TRACE = re.compile(r"^onika: trace: task (\S+): (\w+)$")


def _one_kill(exe: Path, cwd: Path, delay: float, sig: int, mode: str, order: list[str]) -> None:
    log = cwd / "log.csv"
    log.unlink(missing_ok=True)
    p = subprocess.Popen([str(exe), "--mode", mode, "--log", str(log), "--trace"], cwd=cwd, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    if delay:
        time.sleep(delay)
    p.send_signal(sig)
    out, err = p.communicate(timeout=30)
    what = f"delay {delay:.4f} s, {signal.Signals(sig).name}, {mode}: exit {p.returncode}\n{err[-3000:]}"
    if p.returncode == -sig:
        # Killed before main() installed the handler (the dynamic loader was
        # still at work): nothing was created, nothing written.
        assert out == "" and err == "" and not log.exists(), what
        return
    assert p.returncode in (0, 128 + sig), what
    lines = err.splitlines()
    if p.returncode:
        name = "SIGINT" if sig == signal.SIGINT else "SIGTERM"
        stops = [i for i, line in enumerate(lines) if line.startswith(f"onika: stopped by {name} at t=")]
        assert len(stops) == 1, what
        reason = "interrupted (SIGINT)" if sig == signal.SIGINT else "terminated (SIGTERM)"
        assert re.fullmatch(rf"onika: \w+: {re.escape(reason)} at t=\d+\.\d+ s \(exit {128 + sig}\)", lines[-1]), what
        before = [m.groups() for m in map(TRACE.match, lines[:stops[0]]) if m]
        final = [m.groups() for m in map(TRACE.match, lines[stops[0]:]) if m]
    else:
        trace = [m.groups() for m in map(TRACE.match, lines) if m]
        k = len(trace)
        while k and trace[k - 1][1] in ("Off", "Kill"):
            k -= 1
        before, final = trace[:k], trace[k:]
    # The orderly shutdown: Off (of the tasks that were on), then Kill (of
    # every created task, once), each in reverse init order; nothing else.
    alive = {t for t, _ in before if [x for x in before if x == (t, "Init")].__len__() >
             [x for x in before if x == (t, "Kill")].__len__()}
    offs = [t for t, r in final if r == "Off"]
    kills = [t for t, r in final if r == "Kill"]
    assert [r for _, r in final] == ["Off"] * len(offs) + ["Kill"] * len(kills), what
    assert kills == [t for t in reversed(order) if t in alive], what
    if p.returncode:  # (a completed application turns each subsystem Off when it is done)
        assert offs == [t for t in reversed(order) if t in offs], what
    assert set(offs) <= alive, what
    if log.exists() and log.stat().st_size:
        header, rows = read_log(log)
        assert len(header) > 2
    else:
        assert p.returncode, what  # an empty log only if stopped during start-up


@pytest.mark.parametrize("app", ["tour", "two_arms"])
def test_sigint_or_sigterm_at_random_times_shuts_down_in_order_with_the_log_complete(exes, tmp_path, app):
    exe = exes[app]
    t0 = time.monotonic()
    r = run(exe, "--log", tmp_path / "full.csv", cwd=tmp_path)
    length = time.monotonic() - t0
    assert r.returncode == 0, r.stderr
    order = [m.group(1) for m in map(TRACE.match, run(exe, "--trace", cwd=tmp_path).stderr.splitlines())
             if m and m.group(2) == "Init"]  # dynamic mode: every task at start-up, in init order
    rng = random.Random(20240606 + len(app))
    delays = [0.0, 0.004, 0.008] + [rng.uniform(0, length * 1.1) for _ in range(KILLS - 3)]
    for i, delay in enumerate(delays):
        sig = signal.SIGINT if i % 2 == 0 else signal.SIGTERM
        _one_kill(exe, tmp_path, delay, sig, "static" if i % 3 == 0 else "dynamic", order)
