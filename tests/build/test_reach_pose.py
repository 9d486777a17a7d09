"""Pose goals on two robots: examples/apps/reach_pose_arm6.app.yaml and
reach_pose_panda.app.yaml run the shared job examples/jobs/reach_pose.job.yaml
(pose_traj -> pose_ik -> computed torque, judged by cart_error, pose_error
and pose_monitor, supervised by joint_supervisor) through the same three
poses, and differ only in the robot chosen in the subsystem's `set:` (model,
tip and start pose).

Each application is built and run with `onika run APP -o DIR -- --log
FILE`, and the run log is judged independently of the program's own
monitors (issue 18's bounds), for each move (the rows between two job
transitions):
  - the job ends (its post-condition `settled`) with the tool point within
    POS_TOL of the goal point, measured from the logged x_ee, and the tool
    frame within ROT_TOL of the goal orientation: the angle of R_goal
    R_ee^T, R_goal computed here from the goal's roll-pitch-yaw (URDF's
    convention, R = Rz(yaw) Ry(pitch) Rx(roll)) and R_ee logged by fk;
  - the move turns the tool by tens of degrees (at least MIN_TURN between
    its start and its goal), so that the orientation is really exercised;
  - no torque sits at its limit (|tau| >= 0.999 effort, the URDF's effort
    from kin) in more than SAT_MAX of the move's rows, and no torque
    chatters (a sign flip between consecutive rows with both sides above 5%
    of the effort: tests/quality's and joint_supervisor's rule);
  - pose_monitor's printed figures agree with the log.
Two more runs of the built programs: arm3 chosen instead is refused at
start-up (a pose needs 6 joints), and the Panda without joint_ctpd's friction
compensation fails the job through its supervisor, naming joint 7.
"""

from __future__ import annotations

import concurrent.futures
import csv
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

sys.path.insert(0, str(ROOT / "tests" / "quality"))
from quality import CHATTER_FLOOR, SAT_MAX, SAT_TOLERANCE  # noqa: E402  (the bounds of make quality)

from onika.plot import KIN_EFFORT, KIN_HEAD, KIN_JREC  # noqa: E402

ROBOTS = ["arm6", "panda"]
POSES = [(0.4, 0.0, 0.4, 3.1416, 0, 1.5708), (0.45, -0.15, 0.3, 2.7, 0.3, 1.0),
         (0.3, 0.2, 0.45, 2.8, -0.3, 2.2)]            # examples/apps/reach_pose_*.app.yaml
POS_TOL = 1e-3                 # m, issue 18: Cartesian goals within 1 mm
ROT_TOL = math.radians(0.5)    # rad, issue 18: orientation goals within 0.5 degree
MIN_TURN = math.radians(20)    # rad, each move turns the tool at least this much
SETTLE_MAX = 4.0               # s, each move of 2 s has settled by then
QUALITY = re.compile(r"^onika: quality (\w+): goal \[([^\]]*)\] settle_time (\S+) s final_error (\S+) m "
                     r"rms_error (\S+) m final_rot_error (\S+) rad rms_rot_error (\S+) rad$")


def rpy_to_mat(r, p, y):
    """URDF's roll-pitch-yaw, R = Rz(y) Ry(p) Rx(r), as rows."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def angle_between(a, b):
    """The angle of the rotation a b^T (rad), from its trace and its skew part."""
    m = [[sum(a[i][k] * b[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    c = (m[0][0] + m[1][1] + m[2][2] - 1) / 2
    s = math.hypot(m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]) / 2
    return math.atan2(s, c)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict:
    """Build and run both applications (one per core), each with its log."""
    out = tmp_path_factory.mktemp("reach_pose")

    def run(robot):
        log = out / f"{robot}.csv"
        r = run_onika(["run", ROOT / "examples" / "apps" / f"reach_pose_{robot}.app.yaml", "-o", out / robot,
                       "--", "--log", log], cwd=out, timeout=900)
        return r, log

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        return dict(zip(ROBOTS, pool.map(run, ROBOTS)))


def read_log(log: Path):
    """The log's rows (each a dict of floats, the job columns left out) and its metadata."""
    with open(log, newline="") as f:
        rows = [{k: float(v) for k, v in row.items() if not k.startswith("job[")} for row in csv.DictReader(f)]
    return rows, json.loads(Path(str(log) + ".json").read_text())


def columns(meta: dict, var: str) -> list[str]:
    """The column names of a variable, in element order."""
    return [c["name"] for c in meta["columns"] if c.get("variable") == var]


@pytest.mark.parametrize("robot", ROBOTS)
def test_each_pose_is_reached_cleanly(runs, robot):
    r, log = runs[robot]
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    figures = [m.groups() for m in map(QUALITY.match, r.stdout.splitlines()) if m]
    assert len(figures) == len(POSES), r.stdout
    rows, meta = read_log(log)
    transitions = meta["transitions"]
    assert [t["to"] for t in transitions] == ["reach_pose"] * len(POSES) + ["done"]
    at = {int(row["cycle"]): i for i, row in enumerate(rows)}
    kin = next(c["value"] for c in meta["constants"] if c.get("variable") == "kin")
    n = int(kin[1])
    effort = [float(kin[KIN_HEAD + KIN_JREC * j + KIN_EFFORT]) for j in range(n)]
    tau, x_ee, r_ee = columns(meta, "tau"), columns(meta, "x_ee"), columns(meta, "R_ee")
    assert len(tau) == n and len(x_ee) == 3 and len(r_ee) == 9
    for k, pose in enumerate(POSES):
        # a move: from the row after the transition that started it to the row of the one that ended it
        a, b = at[transitions[k]["cycle"]] + (1 if k else 0), at[transitions[k + 1]["cycle"]]
        move = rows[a:b + 1]
        goal_r = rpy_to_mat(*pose[3:])

        def frame(row):
            return [[row[r_ee[3 * i + j]] for j in range(3)] for i in range(3)]

        pos_err = math.dist([move[-1][c] for c in x_ee], pose[:3])
        rot_err = angle_between(goal_r, frame(move[-1]))
        turn = angle_between(goal_r, frame(move[0]))
        sat = max(sum(1 for row in move if abs(row[tau[j]]) >= (1 - SAT_TOLERANCE) * effort[j]) / len(move)
                  for j in range(n))
        flips = sum(1 for j in range(n) for u, v in zip(move, move[1:])
                    if u[tau[j]] * v[tau[j]] < 0 and min(abs(u[tau[j]]), abs(v[tau[j]])) > CHATTER_FLOOR * effort[j])
        settle = float(figures[k][2])
        print(f"{robot} move {k + 1}: turn {math.degrees(turn):.1f} deg, final {1e3 * pos_err:.4f} mm "
              f"{math.degrees(rot_err):.4f} deg, settle {settle:.3f} s, saturated {100 * sat:.1f}%, {flips} flips")
        assert turn > MIN_TURN, (k, math.degrees(turn))
        assert pos_err <= POS_TOL, (k, pos_err)
        assert rot_err <= ROT_TOL, (k, math.degrees(rot_err))
        assert sat <= SAT_MAX, (k, sat)
        assert flips == 0, (k, flips)
        assert move[-1]["settled"] == 1
        # the monitor's own figures agree with the log
        assert [float(v) for v in figures[k][1].split(",")][:3] == pytest.approx(pose[:3])
        assert float(figures[k][3]) == pytest.approx(pos_err, rel=1e-3, abs=1e-9)
        assert float(figures[k][5]) == pytest.approx(rot_err, rel=1e-3, abs=1e-7)
        assert 0 < settle < SETTLE_MAX


def test_the_two_applications_differ_only_in_the_robot():
    a = (ROOT / "examples" / "apps" / "reach_pose_arm6.app.yaml").read_text().splitlines()
    b = (ROOT / "examples" / "apps" / "reach_pose_panda.app.yaml").read_text().splitlines()
    differ = [(x.strip(), y.strip()) for x, y in zip(a, b) if x != y]
    assert len(a) == len(b)
    assert [x.split(":")[0] for x, _ in differ] == ["name", "robot.model", "robot.tip", "robot.q0"], differ


def test_a_robot_of_three_joints_is_refused_at_start_up(runs, tmp_path):
    """arm3 cannot choose its tool's point and orientation independently:
    the same program with arm3 chosen stops at start-up, naming the reason."""
    r, log = runs["arm6"]
    assert r.returncode == 0, r.stdout + r.stderr
    exe = log.parent / "arm6" / "reach_pose_arm6"
    p = subprocess.run([str(exe), "--set", f"robot.model={ROOT / 'examples' / 'robots' / 'arm3.urdf'}",
                        "--set", "robot.q0=0", "--set", "robot.tip="], cwd=tmp_path, capture_output=True, text=True,
                       timeout=120)
    out = p.stdout + p.stderr
    assert p.returncode == 4, out
    assert "task ik: init failed: the robot has 3 joints: a pose (position and orientation) needs at least 6" in out


def test_without_friction_compensation_the_panda_fails_on_its_wrist(runs, tmp_path):
    """The job's supervisor (joint_supervisor) makes a bad run a failure:
    without joint_ctpd's compensation (friction_band 0) the Panda's joint
    friction (0.2 N*m, MuJoCo's frictionloss) holds its light joint 7 behind
    the reference, and the job fails naming the joint and the symptom
    instead of ending in a timeout or a wrong pose."""
    r, log = runs["panda"]
    assert r.returncode == 0, r.stdout + r.stderr
    exe = log.parent / "panda" / "reach_pose_panda"
    p = subprocess.run([str(exe), "--set", "ctl.friction_band=0"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    out = p.stdout + p.stderr
    assert p.returncode == 1, out
    assert re.search(r"job reach_pose failed: task watch: joint 6 \(fer_joint7\): tracking error \S+ rad exceeds "
                     r"err_max 0\.05 rad", out), out
