"""The Franka Emika Panda (examples/robots/panda/panda.urdf, a tree: its hand
has two moving fingers) under the shared hold job
(examples/apps/hold_panda.app.yaml: the chain cut at the hand with
robot.tip, the start pose robot.q0): onika check accepts it, the built
program runs against MuJoCo and exits 0, and check and the program agree on
the driven joints (their names, order and limits) and on NDOF = 7. A q0
outside the limits (the Panda's zero pose: joint 4 at 0) or of another
length, and no tip, are start-up errors. Without q0 (all zero: the URDF's
zero pose) the program runs, joint 4 starting beyond its limit and pushed
back by MuJoCo's limit constraint while the hold pulls it to 0, and the
supervisor fails the job (`onika robot` says the zero pose is outside the
limits)."""

from __future__ import annotations

import csv
import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

from onika.robot_model import read_model

APP = ROOT / "examples" / "apps" / "hold_panda.app.yaml"
PANDA = ROOT / "examples" / "robots" / "panda" / "panda.urdf"
Q0 = [0, -0.785, 0, -2.356, 0, 1.571, 0.785]   # the app's robot.q0: franka's "ready" pose
DRIFT_MAX = 1e-3   # rad: joint_ctpd (gravity and friction from the model) holds the ready pose within this in 1 s
FINAL = re.compile(r"^onika: final (\w+) = \[?([^\]\n]*)\]?$", re.M)


@pytest.fixture(scope="module")
def program(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("panda")
    r = run_onika(["build", APP, "-o", out], timeout=300)
    assert r.returncode == 0, r.stderr
    return out / "hold_panda"


def _run(exe: Path, cwd: Path, *args) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True, timeout=120,
                          env={"PATH": "/usr/bin:/bin"})


def test_check_accepts_the_panda():
    r = run_onika(["check", APP])
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("tip", ["fer_hand", "fer_link8"])   # the app's, and the flange
def test_holds_the_panda_and_agrees_with_check(program, tmp_path, tip):
    model, problems = read_model(str(PANDA), env={}, tip=tip)
    assert problems == ()
    r = _run(program, tmp_path, "--set", f"robot.tip={tip}", "--report", "NDOF,q_min,q_max,q", "--log", "run.csv")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    final = {k: [float(x) for x in v.split(",")] for k, v in FINAL.findall(out)}
    assert final["NDOF"] == [7] and model.ndof == 7
    assert final["q_min"] == [j.lower for j in model.joints], out
    assert final["q_max"] == [j.upper for j in model.joints], out
    assert max(abs(a - b) for a, b in zip(final["q"], Q0)) < DRIFT_MAX, out
    with open(tmp_path / "run.csv", newline="") as f:
        header = next(csv.reader(f))
    assert [h for h in header if h.startswith("q[")] == [f"q[{n}]" for n in model.joint_names]
    assert model.held == ("fer_finger_joint1", "fer_finger_joint2")  # not columns: held by the robot interface
    assert not any("finger" in h for h in header)


@pytest.mark.parametrize("args,message", [
    (["--set", "robot.q0=0.5"], "q0[3] (joint fer_joint4) is 0.5, outside its limits [-3.0718, -0.0698]"),
    (["--set", "robot.q0=0.1,0.2"], "q0 has 2 values, but the model has NDOF=7 joints"),
    (["--set", "robot.tip="], "link 'fer_hand' has several child joints with moving joints below them"),
    (["--set", "robot.tip=fer_link9"], "tip 'fer_link9' (modifier tip) is not a link"),
])
def test_start_up_errors(program, tmp_path, args, message):
    r = _run(program, tmp_path, *args)
    assert r.returncode == 4 and message in r.stdout + r.stderr, r.stdout + r.stderr


def test_the_zero_pose_starts_beyond_joint_4s_limit_and_the_supervisor_fails_the_job(program, tmp_path):
    r = _run(program, tmp_path, "--set", "robot.q0=0", "--report", "q")
    out = r.stdout + r.stderr
    # the hold holds the pose at its start, beyond the limit: a bad run, failed once the grace time is over
    assert r.returncode == 1, out
    assert "job hold failed: task watch: joint 3 (fer_joint4): at -0.06" in out, out
    assert "it reaches its limit [-3.0718, -0.0698] (margin 0.001 rad, at t=0.100 s)" in out, out
    q = [float(x) for x in dict(FINAL.findall(out))["q"].split(",")]
    assert -0.0698 < q[3] < 0, out  # pushed towards its range [-3.0718, -0.0698], not into it: the hold pulls to 0
