"""`onika robot URDF`: what the robot interface will use of a model, and
its refusals (compiler/onika/robot_cmd.py, cli.py's cmd_robot).

The description is read from the table on stdout: one row per driven
joint, root to tip, with its type, limits and their unit, effort and
velocity; NDOF and the tip on the first line; the joints held off the
chain below. Bad input is a diagnostic as onika check gives it (a caret
under the place in the file) or one line, exit 1 (2 for a usage error),
never a traceback.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

ROBOTS = ROOT / "examples" / "robots"
HERE = Path(__file__).parent
JOINT_ROW = re.compile(r"^\s+(\d+)\s+(\w+)\s+(revolute|continuous|prismatic)\s+(\S+)\s+(\S+)\s+(rad|m)\s+(\S+)\s+"
                       r"(N m|N)\s+(\S+)\s+(rad/s|m/s)$")


def robot(*args, env_extra=None):
    r = run_onika(["robot", *map(str, args)], env_extra=env_extra)
    assert "Traceback" not in r.stderr, r.stderr
    return r


def joints(stdout: str) -> list[tuple]:
    return [m.groups() for m in map(JOINT_ROW.match, stdout.splitlines()) if m]


def test_arm3():
    r = robot(ROBOTS / "arm3.urdf")
    assert r.returncode == 0, r.stderr
    assert "NDOF 3, driven root to tip 'tool' (the end of its only chain)" in r.stdout
    assert joints(r.stdout) == [
        ("0", "yaw", "revolute", "-2.6", "2.6", "rad", "20", "N m", "3", "rad/s"),
        ("1", "shoulder", "revolute", "-1.7", "1.7", "rad", "30", "N m", "3", "rad/s"),
        ("2", "elbow", "revolute", "-2.3", "2.3", "rad", "15", "N m", "3", "rad/s")]
    assert "held off the chain: none" in r.stdout


def test_arm6():
    r = robot(ROBOTS / "arm6.urdf")
    assert r.returncode == 0, r.stderr
    assert "NDOF 6," in r.stdout
    assert [j[1] for j in joints(r.stdout)] == ["waist", "shoulder", "elbow", "forearm_roll", "wrist_pitch",
                                                "wrist_roll"]


def test_panda_at_its_hand_holds_its_fingers():
    r = robot(ROBOTS / "panda" / "panda.urdf", "--tip", "fer_hand")
    assert r.returncode == 0, r.stderr
    assert "NDOF 7, driven root to tip 'fer_hand' (--tip)" in r.stdout
    rows = joints(r.stdout)
    assert [j[1] for j in rows] == [f"fer_joint{i}" for i in range(1, 8)]
    assert rows[3][3:5] == ("-3.0718", "-0.0698")  # a range that excludes 0
    held = re.findall(r"^  (fer_finger_joint\d)\s+prismatic\s+(\S+ m)$", r.stdout, re.M)
    assert held == [("fer_finger_joint1", "0 m"), ("fer_finger_joint2", "0 m")], r.stdout


def test_a_prismatic_joint_in_metres_and_a_shorter_tip():
    r = robot(HERE / "fixed_end.urdf", "--tip", "flange")
    assert r.returncode == 0, r.stderr
    assert joints(r.stdout)[2] == ("2", "j3", "prismatic", "0", "0.2", "m", "50", "N", "0.5", "m/s")
    assert "tip 'flange' (--tip)" in r.stdout


def test_the_panda_without_a_tip_is_refused_with_a_caret():
    r = robot(ROBOTS / "panda" / "panda.urdf")
    assert r.returncode == 1 and r.stdout == ""
    assert re.search(r"panda\.urdf:333:3: error\[E153\]: link 'fer_hand' has 2 child joints", r.stderr), r.stderr
    assert "\n     |   ^\n" in r.stderr
    assert "with --tip" in r.stderr and "modifier tip" not in r.stderr


def test_unknown_tip():
    r = robot(ROBOTS / "arm3.urdf", "--tip", "tol")
    assert r.returncode == 1
    assert re.search(r"arm3\.urdf:\d+:1: error\[E153\]: the tip 'tol' \(--tip\) is not a link of robot 'arm3'; "
                     r"did you mean 'tool'\?", r.stderr), r.stderr
    assert "| ^" in r.stderr and r.stderr.endswith("onika: 1 error\n")


def test_missing_file(tmp_path):
    r = robot(tmp_path / "none.urdf")
    assert r.returncode == 1
    assert re.match(r".*none\.urdf:1:1: error\[E150\]: cannot read the model file", r.stderr), r.stderr


def test_not_xml(tmp_path):
    (tmp_path / "notes.urdf").write_text("just some notes\n")
    r = robot(tmp_path / "notes.urdf")
    assert r.returncode == 1
    assert "notes.urdf:1:1: error[E150]: the model file is not well-formed XML" in r.stderr
    assert " 1 | just some notes\n   | ^\n" in r.stderr


def test_an_xml_file_that_is_not_a_urdf(tmp_path):
    (tmp_path / "scene.xml").write_text('<mujoco model="scene"/>\n')
    r = robot(tmp_path / "scene.xml")
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and "is an MJCF model (<mujoco>): onika robot reads a URDF" in r.stderr


def test_a_urdf_error_in_the_file_has_its_caret(tmp_path):
    (tmp_path / "bad.urdf").write_text('<robot name="bad">\n  <link name="a"/>\n  <joint name="j" type="revolute">\n'
                                       '    <parent link="a"/><child link="b"/>\n  </joint>\n</robot>\n')
    r = robot(tmp_path / "bad.urdf", "--crosscheck", "5")
    assert r.returncode == 1 and r.stdout == ""  # refused before the harness
    assert "bad.urdf:4:36: error[E151]: joint 'j' names child link 'b'" in r.stderr
    assert " 4 |     <parent link=\"a\"/><child link=\"b\"/>\n   |" + " " * 36 + "^\n" in r.stderr


@pytest.mark.parametrize("args, message", [
    (["--crosscheck", "0"], "argument --crosscheck: N must be a positive integer, not '0'"),
    (["--crosscheck", "-3"], "argument --crosscheck: N must be a positive integer, not '-3'"),
    (["--crosscheck", "many"], "argument --crosscheck: N must be a positive integer, not 'many'"),
    (["--crosscheck", "2", "--seed", "x"], "argument --seed: S must be an integer"),
    (["--seed", "3"], "--seed and --tolerance go with --crosscheck N"),
    (["--crosscheck", "2", "--tolerance", "mas=1"], "(did you mean 'mass'?)"),
    (["--crosscheck", "2", "--tolerance", "mass=-1"], "the tolerance of mass must be a positive number"),
])
def test_usage_errors(args, message):
    r = robot(ROBOTS / "arm3.urdf", *args)
    assert r.returncode == 2
    assert message in r.stderr.splitlines()[-1], r.stderr


def test_no_writable_cache_is_one_line(tmp_path):
    (tmp_path / "ro").write_text("a file, not a folder\n")
    r = robot(ROBOTS / "arm3.urdf", "--crosscheck", "1", env_extra={"XDG_CACHE_HOME": str(tmp_path / "ro")})
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1].startswith("onika: error: cannot write the cache folder "), r.stderr


# ---- the start pose (compiler/onika/robot_pose.py) ------------------------------------------

PANDA_READY = "0,-0.785,0,-2.356,0,1.571,0.785"
RANK = re.compile(r"rank (\d+)")


def pose_lines(stdout: str) -> list[str]:
    return stdout[stdout.index("pose"):].splitlines()


def test_the_zero_pose_of_arm3_is_singular_and_a_bent_one_is_not():
    r = robot(ROBOTS / "arm3.urdf")
    assert r.returncode == 0, r.stderr
    lines = pose_lines(r.stdout)
    assert lines[0].endswith("[0, 0, 0]")
    assert "singular for the tool point: its position Jacobian has rank 1 < 3" in lines[1], lines
    assert "start it elsewhere (robot.q0)" in lines[1]
    r = robot(ROBOTS / "arm3.urdf", "--q0", "0,0.3,0.6")
    lines = pose_lines(r.stdout)
    assert lines[0] == "pose q0: [0, 0.3, 0.6]"  # from "the start pose q0: ..."
    assert lines[1].startswith("  not singular for the tool point: position Jacobian rank 3"), lines


def test_the_panda_zero_pose_is_outside_its_limits_and_its_ready_pose_is_regular():
    r = robot(ROBOTS / "panda" / "panda.urdf", "--tip", "fer_hand")
    lines = pose_lines(r.stdout)
    assert "outside the joint limits: fer_joint4 (0, limits [-3.0718, -0.0698])" in lines[1], lines
    assert "singular for the tool frame (position and orientation): rank 5 of 6" in r.stdout
    r = robot(ROBOTS / "panda" / "panda.urdf", "--tip", "fer_hand", "--q0", PANDA_READY)
    lines = pose_lines(r.stdout)
    assert not any("outside" in ln for ln in lines), lines
    assert "not singular for the tool frame (position and orientation): rank 6 of 6" in r.stdout
    # a q0 outside the limits is what the program refuses
    r = robot(ROBOTS / "panda" / "panda.urdf", "--tip", "fer_hand", "--q0", "0,0,0,0.5,0,1,0")
    assert "fer_joint4 (0.5, limits [-3.0718, -0.0698]): the program refuses this q0" in r.stdout


def test_arm6_zero_pose_loses_one_orientation():
    r = robot(ROBOTS / "arm6.urdf")
    assert "not singular for the tool point: position Jacobian rank 3" in r.stdout
    m = RANK.findall(r.stdout)
    assert m == ["3", "5"], r.stdout  # its wrist axes aligned: rank 5 of 6


@pytest.mark.parametrize("q0, message", [("1,2", "--q0 has 2 values, the chain has 3 driven joints"),
                                         ("a,b,c", "expected numbers separated by commas")])
def test_a_bad_q0_is_a_usage_error(q0, message):
    r = robot(ROBOTS / "arm3.urdf", "--q0", q0)
    assert r.returncode == 2 and message in r.stderr, r.stderr
