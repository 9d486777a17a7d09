"""The robot model at check time (compiler/onika/robot_model.py).

urdf/ holds broken robot models, each with a line

    <!-- expect: CODE at LINE:COL -->

(and, for a case about robot_mujoco's modifier tip, a line <!-- tip: LINK
-->, the tip it is read with), and reading it must give exactly that one
problem there (the position in the URDF). The good models give their moving joints in the program's order.
Through a workspace, a problem is reported in the URDF with a note at the
job's model setting; a wrong-length object or setting against an example
robot's joint count is E160.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from onika.check import Workspace
from onika.robot_model import find_mesh, read_model

HERE = Path(__file__).parent
CORPUS = HERE / "urdf"
ROOT = HERE.parent.parent
EXAMPLES = ROOT / "examples"
EXPECT = re.compile(r"<!--\s*expect:\s*(E\d{3})\s+at\s+(\d+):(\d+)\s*-->")
BROKEN = sorted(p for p in CORPUS.glob("*.urdf") if EXPECT.search(p.read_text()))
TIP = re.compile(r"<!--\s*tip:\s*(\S+)\s*-->")


def tip_of(path: Path) -> str:
    """The tip a corpus case is read with ("": none)."""
    m = TIP.search(path.read_text())
    return m.group(1) if m else ""

JOB = """kind: job
name: {name}
tasks:
  - task: robot
    module: robot_mujoco
    set: {{model: {model}}}
  - task: hold
    module: joint_hold
  - task: pid
    module: joint_pid
  - task: timer
    module: timer
    set: {{duration: 1.0}}
post: {{until: timer_done, timeout: 5}}
"""


def test_the_corpus_covers_every_model_rule():
    codes = {EXPECT.search(p.read_text()).group(1) for p in BROKEN}
    assert len(BROKEN) >= 12
    assert codes == {f"E{n}" for n in range(150, 160)}


@pytest.mark.parametrize("path", BROKEN, ids=lambda p: p.stem)
def test_broken_model(path: Path):
    m = EXPECT.search(path.read_text())
    model, problems = read_model(str(path), env={}, tip=tip_of(path))
    assert model is None
    assert [(p.code, p.line, p.col) for p in problems] == [(m.group(1), int(m.group(2)), int(m.group(3)))], \
        "\n".join(f"{p.line}:{p.col}: {p.code}: {p.message}" for p in problems)
    assert all(p.help for p in problems)


def test_good_model_joints_in_order():
    model, problems = read_model(str(CORPUS / "ok_two_joints.urdf"))
    assert problems == ()
    assert model.format == "urdf" and model.ndof == 2
    assert model.joint_names == ("j1", "j2")
    assert [(j.lower, j.upper, j.effort, j.velocity) for j in model.joints] == [(-1.0, 1.0, 10.0, 2.0)] * 2


@pytest.mark.parametrize("robot,names", [
    ("arm3", ("yaw", "shoulder", "elbow")),
    ("arm6", ("waist", "shoulder", "elbow", "forearm_roll", "wrist_pitch", "wrist_roll")),
])
def test_example_robots(robot, names):
    """The example robots read cleanly, their moving joints root to tip (the
    order of onika_kin_urdf.cpp and of MuJoCo's import of a serial chain)."""
    model, problems = read_model(str(EXAMPLES / "robots" / f"{robot}.urdf"))
    assert problems == ()
    assert model.joint_names == names and model.ndof == len(names)
    assert all(j.lower < j.upper and j.effort > 0 for j in model.joints)


PANDA = EXAMPLES / "robots" / "panda" / "panda.urdf"
PANDA_ARM = tuple(f"fer_joint{i}" for i in range(1, 8))


@pytest.mark.parametrize("tip", ["fer_link8", "fer_hand", "fer_hand_tcp"])
def test_panda_chain_to_a_tip(tip):
    """The Panda (a tree: its hand has two moving fingers) with a tip at the
    flange, the hand or its tool frame: the arm's 7 joints, root to tip,
    with franka_description's limits; the fingers held, not driven."""
    model, problems = read_model(str(PANDA), env={}, tip=tip)
    assert problems == ()
    assert model.joint_names == PANDA_ARM and model.ndof == 7 and model.tip == tip
    assert model.held == ("fer_finger_joint1", "fer_finger_joint2")
    assert (model.joints[3].lower, model.joints[3].upper) == (-3.0718, -0.0698)  # joint 4: its zero is outside


def test_panda_without_a_tip_is_a_moving_branch():
    _, problems = read_model(str(PANDA), env={})
    assert [p.code for p in problems] == ["E153"] and "fer_finger_joint1" in problems[0].message


def test_fixed_branches_need_no_tip():
    model, problems = read_model(str(CORPUS / "ok_fixed_branches.urdf"), env={})
    assert problems == () and model.joint_names == ("j1", "j2") and model.tip == "l2" and model.held == ()


def test_mjcf_is_only_parsed(tmp_path):
    """An MJCF model (root <mujoco>) is checked to be well-formed XML and
    gives no joint count at check time; a broken one is E150."""
    model, problems = read_model(str(EXAMPLES / "scenes" / "two_arms.xml"))
    assert problems == () and model.format == "mjcf" and model.ndof is None
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco>\n  <worldbody>\n</mujoco>\n")
    model, problems = read_model(str(bad))
    assert model is None and [(p.code, p.line) for p in problems] == [("E150", 3)]


def test_a_urdf_not_named_urdf_is_left_to_mujoco(tmp_path):
    """The program parses only *.urdf files with urdfdom: check, too, only
    parses another name, even with a <robot> root (here a branch)."""
    shutil.copy(CORPUS / "e153_branch.urdf", tmp_path / "robot.xml")
    model, problems = read_model(str(tmp_path / "robot.xml"))
    assert problems == () and model.ndof is None


def test_continuous_joint_needs_no_limit(tmp_path):
    text = (CORPUS / "ok_two_joints.urdf").read_text()
    text = text.replace('<joint name="j2" type="revolute">', '<joint name="j2" type="continuous">', 1)
    text = re.sub(r'(<joint name="j2".*?)<limit[^>]*/>', r"\1", text, flags=re.S)
    (tmp_path / "r.urdf").write_text(text)
    model, problems = read_model(str(tmp_path / "r.urdf"))
    assert problems == ()
    assert model.joints[1].type == "continuous" and model.joints[1].lower == float("-inf")


def _with_mesh(tmp_path: Path, urdf_dir: Path, filename: str) -> Path:
    text = (CORPUS / "ok_two_joints.urdf").read_text()
    text = text.replace("</inertial>", f'</inertial>\n    <visual><geometry><mesh filename="{filename}"/></geometry>'
                                       "</visual>", 1)
    urdf_dir.mkdir(parents=True, exist_ok=True)
    (urdf_dir / "r.urdf").write_text(text)
    return urdf_dir / "r.urdf"


def test_mesh_in_a_subfolder(tmp_path):
    urdf = _with_mesh(tmp_path, tmp_path, "meshes/l1.stl")
    assert [p.code for p in read_model(str(urdf), env={})[1]] == ["E158"]
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "l1.stl").write_bytes(b"solid x\nendsolid x\n")
    assert read_model(str(urdf), env={})[1] == ()


def test_package_mesh_beside_urdf_folder(tmp_path):
    """package://PKG/meshes/x.stl in a ROS package's layout: urdf/ and meshes/ side by side."""
    pkg = tmp_path / "arm_description"
    urdf = _with_mesh(tmp_path, pkg / "urdf", "package://arm_description/meshes/l1.stl")
    (pkg / "meshes").mkdir()
    (pkg / "meshes" / "l1.stl").write_bytes(b"solid x\nendsolid x\n")
    model, problems = read_model(str(urdf), env={})
    assert problems == ()


def test_package_mesh_through_ros_package_path(tmp_path):
    """A package elsewhere is found through ROS_PACKAGE_PATH (as the program
    finds it, onika_mj_load.h); without it, E158 names every place looked at."""
    urdf = _with_mesh(tmp_path, tmp_path / "robot", "package://arm_description/meshes/l1.stl")
    share = tmp_path / "share"
    (share / "arm_description" / "meshes").mkdir(parents=True)
    (share / "arm_description" / "meshes" / "l1.stl").write_bytes(b"solid x\nendsolid x\n")
    _, problems = read_model(str(urdf), env={})
    assert [p.code for p in problems] == ["E158"]
    assert "ROS_PACKAGE_PATH" in problems[0].help and str(tmp_path / "robot" / "meshes" / "l1.stl") in problems[0].message
    env = {"ROS_PACKAGE_PATH": f"{tmp_path / 'nowhere'}:{share}"}
    assert read_model(str(urdf), env=env)[1] == ()
    found, looked = find_mesh(str(urdf), "package://arm_description/meshes/l1.stl", env)
    assert found == str(share / "arm_description" / "meshes" / "l1.stl") and looked[0].startswith(str(tmp_path / "nowhere"))


@pytest.mark.parametrize("name", ["e153_branch", "e156_inverted", "e150_syntax"])
def test_reported_in_the_urdf_with_a_note_at_the_setting(tmp_path, monkeypatch, name):
    shutil.copy(CORPUS / f"{name}.urdf", tmp_path / "robot.urdf")
    (tmp_path / "j.job.yaml").write_text(JOB.format(name="j", model="robot.urdf"))
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path / "j.job.yaml"], env={})
    assert ws.check_file(tmp_path / "j.job.yaml") is None
    m = EXPECT.search((tmp_path / "robot.urdf").read_text())
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    assert [(d.code, d.pos.file, d.pos.line, d.pos.col) for d in errors] == \
        [(m.group(1), "robot.urdf", int(m.group(2)), int(m.group(3)))]
    assert errors[0].notes[-1].pos[:3] == ("j.job.yaml", 6, 18)
    assert ws.line("robot.urdf", int(m.group(2))) is not None  # the snippet is shown


def test_two_jobs_one_model_one_report(tmp_path, monkeypatch):
    shutil.copy(CORPUS / "e155_zero_axis.urdf", tmp_path / "robot.urdf")
    for n in ("a", "b"):
        (tmp_path / f"{n}.job.yaml").write_text(JOB.format(name=n, model="robot.urdf"))
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path], env={})
    for n in ("a", "b"):
        ws.check_file(tmp_path / f"{n}.job.yaml")
    assert [d.code for d in ws.rep.sorted() if d.severity == "error"] == ["E155"]


APP = """kind: application
name: {name}
subsystems:
  - name: arm
{set}    icons:
      - job: move_to
      - {{object: joint_position, value: {value}}}
"""


@pytest.mark.parametrize("robot,value,ok", [
    (None, "[0.6, -0.4]", False),                      # arm3 (the job's own): 2 of 3
    (None, "[0.6, -0.4, 0.9]", True),
    ("arm6", "[0.6, -0.4, 0.9]", False),               # the subsystem chooses arm6: 3 of 6
    ("arm6", "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]", True),
])
def test_wrong_length_object_on_an_example_robot(tmp_path, monkeypatch, robot, value, ok):
    """An object sized NDOF after a job whose robot is an example robot:
    check knows the joint count from the URDF (E160 at the object)."""
    setting = f"    set: {{robot.model: {EXAMPLES / 'robots' / (robot or 'x')}.urdf}}\n" if robot else ""
    (tmp_path / "t.app.yaml").write_text(APP.format(name="t", set=setting, value=value))
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path / "t.app.yaml"], env={"ONIKA_PATH": str(EXAMPLES)})
    ws.check_file(tmp_path / "t.app.yaml")
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    if ok:
        assert errors == []
        return
    assert [(d.code, d.pos.file, d.pos.line, d.pos.col) for d in errors] == [("E160", "t.app.yaml", 8 if robot else 7, 41)]
    n = 6 if robot else 3
    assert f"{robot or 'arm3'}.urdf" in errors[0].message and f"has {n} moving joints" in errors[0].message
    assert errors[0].notes[0].pos.file.endswith("t.app.yaml" if robot else "move_to.job.yaml")


def test_subsystem_model_against_a_job_setting(tmp_path, monkeypatch):
    """A job that sets a 3-value goal is right for arm3, its own robot, and
    wrong in a subsystem that gives it arm6: E160 at the job's value."""
    job = JOB.replace("  - task: hold\n    module: joint_hold\n",
                      "  - task: traj\n    module: joint_traj\n    set: {{goal: [0.1, 0.2, 0.3]}}\n")
    job = job.replace("timer_done", "traj_done").replace("  - task: timer\n    module: timer\n    set: {{duration: 1.0}}\n", "")
    (tmp_path / "g.job.yaml").write_text(job.format(name="g", model=EXAMPLES / "robots" / "arm3.urdf"))
    (tmp_path / "s.app.yaml").write_text(f"kind: application\nname: s\nsubsystems:\n  - name: arm\n"
                                         f"    set: {{robot.model: {EXAMPLES / 'robots' / 'arm6.urdf'}}}\n"
                                         "    icons:\n      - job: g\n")
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path / "s.app.yaml"], env={})
    assert ws.check_file(tmp_path / "g.job.yaml") is not None
    ws.check_file(tmp_path / "s.app.yaml")
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    assert [(d.code, d.pos.file, d.pos.line) for d in errors] == [("E160", "g.job.yaml", 9)]
    assert "arm6.urdf" in errors[0].message and errors[0].notes[0].pos.file == "s.app.yaml"


@pytest.mark.parametrize("robot,values,bad", [
    (None, ("[0.5, 0.2]", "[-0.5, -0.2, -0.5]"), [11]),            # the first object: 2 of 3
    ("arm6", ("[0.5, 0.2, 0.5]", "[-0.5, -0.2, -0.5]"), [12, 14]),  # the outer subsystem gives visit arm6
    ("arm6", ("[1, 2, 3, 4, 5, 6]", "[0, 0, 0, 0, 0, 0]"), []),
])
def test_object_after_a_nested_application(tmp_path, monkeypatch, robot, values, bad):
    """patrol's objects fill the gap of visit's move_to: judged against its
    robot, with the outer subsystem's robot.model applied."""
    text = (EXAMPLES / "apps" / "patrol.app.yaml").read_text()
    text = text.replace("[0.5, 0.2, 0.5]", values[0]).replace("[-0.5, -0.2, -0.5]", values[1])
    if robot:
        text = text.replace("  - name: arm\n", f"  - name: arm\n    set: {{robot.model: {EXAMPLES / 'robots' / robot}.urdf}}\n")
    (tmp_path / "p.app.yaml").write_text(text.replace("name: patrol", "name: p"))
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path / "p.app.yaml"], env={"ONIKA_PATH": str(EXAMPLES)})
    ws.check_file(tmp_path / "p.app.yaml")
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    assert [(d.code, d.pos.file, d.pos.line) for d in errors] == [("E160", "p.app.yaml", n) for n in bad]
    assert all("after application 'visit' (its job 'move_to'" in d.message for d in errors)


def test_positions_past_comments_and_across_lines(tmp_path):
    """A '<joint' in a comment is not a joint, a start tag may span lines,
    and two elements may share one line: the position is still the one the
    element's own text gives."""
    (tmp_path / "r.urdf").write_text(
        '<robot name="r">\n'
        '  <!-- <joint name="j1" type="floating"> in a comment -->\n'
        '  <link name="base"/><link name="l1"><inertial><mass value="1"/>'
        '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>\n'
        '  <joint name="j0" type="fixed"><parent link="base"/><child link="l0"/></joint>'
        '<link name="l0"/>\n'
        '  <joint\n'
        '      name="j1"\n'
        '      type="planar"><parent link="l0"/><child link="l1"/></joint>\n'
        '</robot>\n')
    _, problems = read_model(str(tmp_path / "r.urdf"))
    assert [(p.code, p.line, p.col) for p in problems] == [("E154", 7, 13)]


MODULE = """kind: module
name: my_arm
summary: Another robot interface, under another name and other port names.
timing: periodic
frequency: 100
ports:
  - {{var: JOINTS, type: int32, mode: out-const{from_model}}}
  - {{var: angles, type: double, shape: JOINTS, mode: out-var}}
  - {{var: arm_done, type: bool, mode: out-var}}
modifiers:
  - {{name: description, type: path{format}}}
  - {{name: gains, type: double, shape: JOINTS, default: 1.0}}
{extra}build:
  sources: [my_arm.c]
"""


def _my_arm(tmp_path, from_model=", from_model: joint_count", format=", format: urdf", extra=""):
    d = tmp_path / "my_arm"
    d.mkdir()
    (d / "my_arm.c").write_text("/* not compiled by check */\n")
    (d / "my_arm.module.yaml").write_text(MODULE.format(from_model=from_model, format=format, extra=extra))
    return d / "my_arm.module.yaml"


def test_from_model_is_general(tmp_path, monkeypatch):
    """Any module may say which port its model gives: here 'JOINTS' of a
    module 'my_arm', from its modifier 'description'."""
    _my_arm(tmp_path)
    (tmp_path / "j.job.yaml").write_text(
        "kind: job\nname: j\ntasks:\n  - task: arm\n    module: my_arm\n"
        f"    set: {{description: {EXAMPLES / 'robots' / 'arm6.urdf'}, gains: [1, 2, 3]}}\n"
        "post: {until: arm_done, timeout: 5}\n")
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path / "j.job.yaml"], env={"ONIKA_PATH": str(tmp_path)})
    ws.check_file(tmp_path / "j.job.yaml")
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    assert [(d.code, d.pos.file, d.pos.line) for d in errors] == [("E160", "j.job.yaml", 6)]
    assert "JOINTS is 6" in errors[0].message and "modifier 'arm.gains'" in errors[0].message


@pytest.mark.parametrize("kw,why", [
    ({"format": ""}, "has no modifiers with a 'format'"),
    ({"extra": "  - {name: other, type: path, format: urdf, default: my_arm.c}\n"}, "has 2 modifiers with a 'format'"),
    ({"from_model": ", shape: 3, from_model: joint_count"}, "not a scalar integer out-const"),
])
def test_from_model_needs_one_model(tmp_path, kw, why):
    path = _my_arm(tmp_path, **kw)  # 'extra' is a third modifier
    ws = Workspace([path], env={})
    ws.check_file(path)
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    assert [d.code for d in errors] == ["E161"] and why in errors[0].message, [d.message for d in errors]


def test_more_joints_than_the_variables_hold(tmp_path, monkeypatch):
    """33 joints: more than an NDOF-sized variable holds (32), which the
    program refuses at start-up: E160 at the model setting."""
    inert = '<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
    body = '<robot name="long">\n  <link name="l0"/>\n'
    for i in range(1, 34):
        body += (f'  <joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
                 f'<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
                 f'  <link name="l{i}">{inert}</link>\n')
    (tmp_path / "long.urdf").write_text(body + "</robot>\n")
    (tmp_path / "j.job.yaml").write_text(JOB.format(name="j", model="long.urdf"))
    monkeypatch.chdir(tmp_path)
    ws = Workspace([tmp_path / "j.job.yaml"], env={})
    ws.check_file(tmp_path / "j.job.yaml")
    errors = [d for d in ws.rep.sorted() if d.severity == "error"]
    assert [(d.code, d.pos.file, d.pos.line, d.pos.col) for d in errors] == [("E160", "j.job.yaml", 6, 18)]
    assert "has 33 moving joints" in errors[0].message and "holds at most 32" in errors[0].message
