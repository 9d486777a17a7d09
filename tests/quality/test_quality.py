"""Issue 18 end to end: the example jobs (the tour: move_to, hold, home; and
reach) on arm3, arm6 and the Panda, the same job files on every robot,
judged from their run logs against the bounds of quality.py (final error
1e-3 rad or 1 mm, saturation <= 5% of a job, no chatter), and a bad run
(joint_pid with the gains tuned for arm3, on arm6) failing its job through
joint_supervisor.

Builds and runs nine real programs against MuJoCo (each about 5-8 s of
simulated time, run as fast as possible).  The full table: make quality."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import quality  # noqa: E402

from conftest import run_onika  # noqa: E402


JOBS = {"tour": ["move_to", "hold", "move_to", "hold", "move_to", "home"], "reach": ["reach"] * 3,
        "reach_pose": ["reach_pose"] * 3}


@pytest.mark.parametrize("robot, app", sorted(quality.APPS))
def test_the_example_jobs_meet_the_bounds(robot, app, tmp_path):
    rows = quality.judge(quality.run_app(robot, app, tmp_path), robot)
    print(quality.table(rows))
    assert [r.job for r in rows] == JOBS[app]
    assert {r.unit for r in rows} == {"rad" if app == "tour" else "m"}
    for r in rows:
        assert r.final <= (quality.FINAL_MAX if app == "tour" else quality.CART_MAX), r
        if app == "reach_pose":
            assert r.rot <= quality.ROT_MAX, r
        assert r.sat <= quality.SAT_MAX, r
        assert r.chatter == 0, r
        assert not r.misses()


def test_the_old_gains_on_arm6_fail_the_job_naming_the_joint_and_the_symptom(tmp_path):
    app = HERE / "apps" / "old_gains_arm6.app.yaml"
    r = run_onika(["build", app, "-o", tmp_path / "old"], timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    log = tmp_path / "old.csv"
    p = subprocess.run([str(tmp_path / "old" / "old_gains_arm6"), "--log", str(log)], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    out = p.stdout + p.stderr
    print(out)
    assert p.returncode == 1, out
    assert ("job old_gains_move failed: task watch: joint 3 (forearm_roll): torque chatters, its sign changed on "
            in out), out
    assert "the gains are too high for this joint" in out
    assert "onika: old_gains_arm6: task or job error at t=0.100000 s (exit 1)" in out
    assert "application complete" not in out
    # the quality table, from the same log, misses its bounds too
    (row,) = quality.judge(log, "arm6")
    assert row.misses()
