"""The run log (runtime/include/onika.h, RUN LOG): one CSV that pandas reads
with no options, beside it a metadata file; joint-named columns, no
constant columns, the flag row, decimation, byte-identical logs of a
simulated run with several subsystems, and whole logs after a program is
killed at a random moment."""

from __future__ import annotations

import hashlib
import json
import random
import signal
import subprocess
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pandas as pd
import pytest

from conftest import ROOT, run_onika

APPS = ROOT / "examples" / "apps"
TOUR_TRANSITIONS = [("start", "move_to"), ("move_to", "hold"), ("hold", "move_to"), ("move_to", "hold"),
                    ("hold", "move_to"), ("move_to", "home"), ("home", "done")]


@pytest.fixture(scope="module")
def exes(tmp_path_factory) -> dict[str, Path]:
    out = {}
    for app in ("tour", "two_arms"):
        d = tmp_path_factory.mktemp(app)
        r = run_onika(["build", APPS / f"{app}.app.yaml", "-o", d], timeout=300)
        assert r.returncode == 0, r.stderr
        out[app] = d / app
    return out


def run(exe: Path, *args, cwd: Path, timeout=120) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def urdf_joints(path: Path) -> list[tuple[str, float, float]]:
    joints = []
    for j in ET.parse(path).getroot().iter("joint"):
        if j.get("type") in ("revolute", "prismatic", "continuous"):
            lim = j.find("limit")
            joints.append((j.get("name"), float(lim.get("lower")), float(lim.get("upper"))))
    return joints


def test_the_tour_log_opens_in_pandas_with_joint_names_and_no_constants(exes, tmp_path):
    r = run(exes["tour"], "--log", tmp_path / "run.csv", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(tmp_path / "run.csv")                      # no options
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    joints = urdf_joints(ROOT / "examples" / "robots" / "arm3.urdf")
    names = [j for j, _, _ in joints]
    assert list(df.columns[:3]) == ["time", "cycle", "job[arm]"]
    for v in ("q", "q_ref", "qd", "tau"):
        assert [c for c in df.columns if c.startswith(v + "[")] == [f"{v}[{j}]" for j in names]
    assert not {"NDOF", "NKIN", "kin", "q_min", "q_max"} & {c.split("[")[0] for c in df.columns}
    assert not [c for c in df.columns if c.startswith("kin")]
    # the metadata describes every column, in order, with its unit
    cols = meta["columns"]
    assert [c["name"] for c in cols] == list(df.columns)
    by = {c["name"]: c for c in cols}
    assert by["time"]["unit"] == "s"
    assert by[f"q[{names[1]}]"] == {"name": f"q[{names[1]}]", "variable": "q", "element": 1,
                                    "element_name": names[1], "type": "double", "unit": "rad"}
    assert by[f"tau[{names[0]}]"]["unit"] == "N*m" and by["traj_done"]["type"] == "bool"
    # the constants, once, with the robot's numbers
    const = {c["variable"]: c for c in meta["constants"]}
    assert const["NDOF"]["value"] == 3
    assert const["q_min"]["value"] == pytest.approx([lo for _, lo, _ in joints])
    assert const["q_max"]["value"] == pytest.approx([hi for _, _, hi in joints])
    assert const["q_min"]["element_names"] == names
    assert len(const["kin"]["value"]) == const["NKIN"]["value"]
    # the program: sources with their hashes, mode, clock, base tick
    assert meta["application"] == "tour" and meta["mode"] == "dynamic" and meta["clock"] == "simulated"
    assert meta["subsystems"] == [{"name": "arm", "base_tick_s": 0.002, "base_tick_ns": 2000000, "service": False,
                                   "steps": ["move_to", "hold", "move_to", "hold", "move_to", "home"]}]
    assert {s["path"] for s in meta["sources"]} >= {"tour.app.yaml", "../jobs/move_to.job.yaml",
                                                     "../robots/arm3.urdf"}
    for s in meta["sources"]:
        assert hashlib.sha256((APPS / s["path"]).read_bytes()).hexdigest() == s["sha256"], s
    # every transition, as printed, with its time and cycle
    trs = meta["transitions"]
    assert [(t["from"], t["to"]) for t in trs] == TOUR_TRANSITIONS
    for t in trs:
        assert f"[t={t['time']:.6f} s, cycle {t['cycle']}] arm: {t['from']} -> {t['to']}" in r.stdout
    assert meta["rows"] == len(df) == 3751 and meta["dropped_rows"] == 0
    assert meta["complete"] is True and meta["end"]["exit"] == 0
    assert df["cycle"].diff().dropna().eq(1).all()
    assert meta["messages"] == []
    # the modifiers at start-up, with units
    mods = {(m["task"], m["modifier"]): m for m in meta["modifiers"]}
    assert mods[("traj", "duration")]["value"] == 1.5 and mods[("traj", "duration")]["unit"] == "s"


def test_the_tick_that_ends_a_job_shows_its_flag(exes, tmp_path):
    r = run(exes["tour"], "--log", tmp_path / "run.csv", "--log-vars", "traj_done,timer_done", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(tmp_path / "run.csv").set_index("cycle")
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    ends = [t for t in meta["transitions"] if t["from"] != "start"]
    for t in ends:
        row = df.loc[t["cycle"]]
        assert row["job[arm]"] == t["from"], t                    # the job that ran in that tick
        flag = "timer_done" if t["from"] == "hold" else "traj_done"
        assert row[flag] == 1, (t, row.to_dict())
        if t["to"] != "done":
            assert df.loc[t["cycle"] + 1, "job[arm]"] == t["to"]
    assert (df["traj_done"] == 1).sum() == 4                     # three moves and home: only their last tick


def test_log_every_n_ticks_keeps_the_ticks_that_end_jobs(exes, tmp_path):
    r = run(exes["tour"], "--log", tmp_path / "run.csv", "--log-every", "100", "--log-vars", "q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(tmp_path / "run.csv")
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    ends = {t["cycle"] for t in meta["transitions"] if t["from"] != "start"}
    assert set(df["cycle"]) == set(range(0, 3751, 100)) | ends
    assert list(df["cycle"]) == sorted(df["cycle"])
    assert meta["log_every"] == 100 and meta["rows"] == len(df)
    r = run(exes["tour"], "--log", tmp_path / "b.csv", "--log-every", "0", cwd=tmp_path)
    assert r.returncode == 2 and "onika: --log-every needs a whole number of ticks, 1 or more" in r.stderr


def test_log_vars_keep_their_order_and_constants_stay_in_the_metadata(exes, tmp_path):
    r = run(exes["tour"], "--log=run.csv", "--log-vars=tau,q,NDOF", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(tmp_path / "run.csv")
    assert [c.split("[")[0] for c in df.columns] == ["time", "cycle", "job"] + ["tau"] * 3 + ["q"] * 3
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    assert "NDOF" in {c["variable"] for c in meta["constants"]}


def test_two_arms_gives_the_same_log_byte_for_byte_five_times(exes, tmp_path):
    logs = []
    for i in range(5):
        r = run(exes["two_arms"], "--log", f"run{i}.csv", cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        meta = (tmp_path / f"run{i}.csv.json").read_bytes().replace(f'"run{i}.csv"'.encode(), b'"run.csv"')
        logs.append(((tmp_path / f"run{i}.csv").read_bytes(), meta))
    assert all(log == logs[0] for log in logs[1:]), "the runs of two_arms differ"
    df = pd.read_csv(tmp_path / "run0.csv")
    assert list(df.columns[2:5]) == ["job[world]", "job[left]", "job[right]"]
    assert "q_left[shoulder]" in df.columns                      # world_mujoco's joints, without the arm's prefix


def test_a_message_of_a_kilobyte_passes_whole(exes, tmp_path):
    deep = tmp_path / ("d" * 250) / ("e" * 250) / ("f" * 250) / ("g" * 250) / "arm3.urdf"
    assert len(str(deep)) > 1024                                  # the message: more than 1 KiB
    r = run(exes["tour"], "--set", f"robot.model={deep}", cwd=tmp_path)
    assert r.returncode == 4
    assert f"task robot: init failed: model file '{deep}' (modifier model): No such file or directory" in r.stderr


KILLS = 12


def check_whole(csv: Path, meta: Path, what: str, killed: bool) -> None:
    """A log left by a program stopped at any moment: whole rows with
    consecutive cycles, and a metadata file that parses.  After SIGKILL,
    which no program can answer, the last row may be cut (the kernel may
    end a write between two pages): the rows before it are whole."""
    m = json.loads(meta.read_text())                             # parses, whatever the moment
    text = csv.read_text()
    if killed and not text.endswith("\n"):
        csv.write_text(text[: text.rfind("\n") + 1])
    else:
        assert text.endswith("\n"), what
    df = pd.read_csv(csv)
    assert not df.isna().any().any(), what                        # no row is short
    assert df["cycle"].diff().dropna().eq(1).all(), what
    assert m["columns"] and [c["name"] for c in m["columns"]] == list(df.columns), what
    if m["complete"]:
        assert m["rows"] == len(df), what


@pytest.mark.parametrize("app", ["tour", "two_arms"])
def test_a_program_stopped_at_a_random_moment_leaves_a_whole_log(exes, tmp_path, app):
    exe = exes[app]
    t0 = time.monotonic()
    assert run(exe, cwd=tmp_path).returncode == 0
    length = time.monotonic() - t0
    rng = random.Random(1212 + len(app))
    sigs = [signal.SIGINT, signal.SIGTERM, signal.SIGKILL]
    seen = 0
    for i in range(KILLS):
        sig = sigs[i % 3]
        csv, meta = tmp_path / f"k{i}.csv", tmp_path / f"k{i}.csv.json"
        p = subprocess.Popen([str(exe), "--log", str(csv)], cwd=tmp_path, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(rng.uniform(0.02, length * 0.9))
        p.send_signal(sig)
        _, err = p.communicate(timeout=30)
        what = f"{signal.Signals(sig).name} after start: exit {p.returncode}\n{err[-2000:]}"
        if sig != signal.SIGKILL:
            assert p.returncode in (0, 128 + sig), what
        if not meta.exists():                                      # stopped before the log was laid out
            assert p.returncode != 0, what
            continue
        check_whole(csv, meta, what, killed=sig == signal.SIGKILL)
        m = json.loads(meta.read_text())
        if p.returncode == 128 + sig:                             # an orderly shutdown: the log is complete
            assert m["complete"] and m["end"]["exit"] == 128 + sig, what
        seen += 1
    assert seen >= KILLS // 2


def test_a_real_time_run_logs_every_tick_off_the_control_thread(exes, tmp_path):
    r = run(exes["tour"], "--realtime", "--duration", "0.3", "--log", "rt.csv", cwd=tmp_path)
    assert r.returncode == 5, r.stderr                              # --duration elapsed: exit 5
    df = pd.read_csv(tmp_path / "rt.csv")
    meta = json.loads((tmp_path / "rt.csv.json").read_text())
    assert meta["clock"] == "real-time" and meta["end"]["exit"] == 5
    assert meta["rows"] + meta["dropped_rows"] == 150                # every tick of 0.3 s at 500 Hz, or counted
    if meta["dropped_rows"] == 0:
        assert list(df["cycle"]) == list(range(150)) and meta["complete"] is True
    assert list(df["time"]) == sorted(df["time"])
