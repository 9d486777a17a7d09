"""The same jobs on two robots: examples/apps/reach_arm3.app.yaml and
reach_arm6.app.yaml run the shared job examples/jobs/reach.job.yaml, and
differ only in the robot chosen in the subsystem's `set:` line.

For each robot the program is built with `onika build` and run against
MuJoCo; cart_monitor prints, for each move, its settle time, final error
and RMS tracking error.  Bounds:
  - each move ends (its job's post-condition `settled`) with the tool point
    within REACH_TOL of the goal, also measured independently from the
    logged x_ee at that cycle;
  - settle time (into the 2 mm band, for good) below SETTLE_MAX, for a
    1.5 s move;
  - RMS tracking error below RMS_MAX, except for arm3's first move, which
    starts at the arm's upright singular pose (the first-order motion
    towards the goal is not available there) and is bounded by
    RMS_MAX_SINGULAR.
A third test shows that the two generated programs differ only where the
robot does: the model path and the application's name.
"""

from __future__ import annotations

import concurrent.futures
import csv
import difflib
import math
import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

ROBOTS = ["arm3", "arm6"]
POINTS = [(0.35, 0.1, 0.45), (0.25, -0.25, 0.35), (0.3, 0.3, 0.5)]  # examples/apps/reach_*.app.yaml
REACH_TOL = 0.001          # m, distance of the tool point to the goal when a move ends
SETTLE_MAX = 1.6           # s
RMS_MAX = 0.002            # m
RMS_MAX_SINGULAR = 0.035   # m, arm3's first move (starts at a singular pose)
QUALITY = re.compile(r"^onika: quality (\w+): goal \[([^\]]*)\] settle_time (\S+) s final_error (\S+) m "
                     r"rms_error (\S+) m$")
TRANSITION = re.compile(r"^\[t=(\d+\.\d+) s, cycle (\d+)\] (\w+): (\w+) -> (\w+)$")


@pytest.fixture(scope="module")
def builds(tmp_path_factory) -> dict[str, Path]:
    """Build both applications in parallel (one per core)."""
    out = tmp_path_factory.mktemp("robots")

    def build(robot):
        r = run_onika(["build", ROOT / "examples" / "apps" / f"reach_{robot}.app.yaml", "-o", out / robot],
                      timeout=600)
        assert r.returncode == 0, r.stderr
        return out / robot

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        return dict(zip(ROBOTS, pool.map(build, ROBOTS)))


@pytest.mark.parametrize("robot", ROBOTS)
def test_reach_visits_each_point_on_both_robots(builds, robot, tmp_path):
    exe = builds[robot] / f"reach_{robot}"
    log = tmp_path / "log.csv"
    r = subprocess.run([str(exe), "--log", str(log), "--log-vars", "x_ee,x_err", "--report", "x_ee"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    moves = [m.groups() for m in map(QUALITY.match, r.stdout.splitlines()) if m]
    assert len(moves) == len(POINTS), r.stdout
    ends = [int(m.group(2)) for m in map(TRANSITION.match, r.stdout.splitlines()) if m and m.group(4) == "reach"]
    with open(log, newline="") as f:
        rows = {int(row["cycle"]): row for row in csv.DictReader(f)}
    for k, ((_, goal, settle, final, rms), point, end) in enumerate(zip(moves, POINTS, ends)):
        assert tuple(float(v) for v in goal.split(",")) == pytest.approx(point)
        x = [float(rows[end][f"x_ee[{i}]"]) for i in range(3)]
        assert math.dist(x, point) < REACH_TOL, (k, x)
        assert float(final) < REACH_TOL
        assert float(settle) < SETTLE_MAX
        assert float(rms) < (RMS_MAX_SINGULAR if robot == "arm3" and k == 0 else RMS_MAX), (k, rms)


def test_the_two_programs_differ_only_where_the_robot_does(builds):
    a = (builds["arm3"] / "reach_arm3.c").read_text().splitlines()
    b = (builds["arm6"] / "reach_arm6.c").read_text().splitlines()
    changed = [line for line in difflib.unified_diff(a, b, lineterm="", n=0)
               if line[:1] in "+-" and not line.startswith(("+++", "---"))]
    assert changed, "the programs should differ in the robot"
    for line in changed:
        # the robot's set: block: its model, and arm3's start pose (its zero pose is singular)
        assert re.search(r"arm[36]\.urdf|reach_arm[36]|task0_mod2\[\] = \{ 0\.0(, 0\.3, 0\.6)? \}|"
                         r"\.n_dflt = [13], .*/\* (application|default) \*/", line), line
    # the headers of the modules are the same
    for h in (builds["arm3"] / "include").iterdir():
        assert h.read_text() == (builds["arm6"] / "include" / h.name).read_text(), h.name
