"""onika check and the program agree on the robot model: each broken URDF of
tests/check/urdf, which check refuses (E150-E159, tests/check/test_urdf.py),
is refused by the built program at start-up too, by robot_mujoco's Init
(urdfdom, MuJoCo's import, onika_kin_urdf.cpp, onika_mj_load.h). And a
good 2-joint model under the tour's 3-value goals is E160 for check and a
start-up error for the program, for the same reason."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

CORPUS = ROOT / "tests" / "check" / "urdf"
EXPECT = re.compile(r"<!--\s*expect:\s*(E\d{3})\s+at\s+(\d+):(\d+)\s*-->")
BROKEN = sorted(p for p in CORPUS.glob("*.urdf") if EXPECT.search(p.read_text()))


@pytest.fixture(scope="module")
def tour(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("tour_urdf")
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", out], timeout=300)
    assert r.returncode == 0, r.stderr
    return out / "tour"


TIP = re.compile(r"<!--\s*tip:\s*(\S+)\s*-->")


def _start(exe: Path, model: Path, cwd: Path) -> subprocess.CompletedProcess:
    tip = TIP.search(model.read_text())
    args = ["--set", f"robot.tip={tip.group(1)}"] if tip else []
    return subprocess.run([str(exe), "--set", f"robot.model={model}", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120, env={"PATH": "/usr/bin:/bin"})


@pytest.mark.parametrize("urdf", BROKEN, ids=lambda p: p.stem)
def test_the_program_refuses_what_check_refuses(tour, urdf, tmp_path):
    r = _start(tour, urdf, tmp_path)
    out = r.stdout + r.stderr
    assert r.returncode == 4, out  # a start-up error
    assert "task robot: init failed" in out, out


def test_wrong_joint_count_check_and_program(tour, tmp_path):
    good = CORPUS / "ok_two_joints.urdf"
    app = (ROOT / "examples" / "apps" / "tour.app.yaml").read_text()
    app = app.replace("    set: {robot.model: ../robots/arm3.urdf}", f"    set: {{robot.model: {good}}}", 1)
    assert str(good) in app
    (tmp_path / "tour.app.yaml").write_text(app)
    r = run_onika(["check", tmp_path / "tour.app.yaml"], env_extra={"ONIKA_PATH": str(ROOT / "examples")})
    assert r.returncode != 0 and "error[E160]" in r.stderr and "has 2 moving joints (j1, j2)" in r.stderr, r.stderr
    p = _start(tour, good, tmp_path)
    assert p.returncode == 4 and "has 3 values, but traj.goal has NDOF=2" in p.stdout + p.stderr


def _stl_block(path: Path, s: float = 0.05) -> None:
    """A cube of side 2s as a binary STL file."""
    import struct
    v = [(-s, -s, -s), (s, -s, -s), (s, s, -s), (-s, s, -s), (-s, -s, s), (s, -s, s), (s, s, s), (-s, s, s)]
    f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (2, 3, 7), (2, 7, 6), (1, 2, 6),
         (1, 6, 5), (0, 4, 7), (0, 7, 3)]
    data = b"\0" * 80 + struct.pack("<I", len(f))
    for tri in f:
        data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[i]) for i in tri) + b"\0\0"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def test_package_mesh_through_ros_package_path(tmp_path):
    """A package:// mesh in a package that only ROS_PACKAGE_PATH leads to:
    onika check and the program find it there, and neither without it."""
    share = tmp_path / "share"
    _stl_block(share / "arm3_description" / "meshes" / "block.stl")
    text = (ROOT / "examples" / "robots" / "arm3.urdf").read_text()
    old = '<geometry><cylinder radius="0.09" length="0.1"/></geometry>'
    robot = tmp_path / "robot" / "arm3_mesh.urdf"
    robot.parent.mkdir()
    robot.write_text(text.replace(old, '<geometry><mesh filename="package://arm3_description/meshes/block.stl"/>'
                                       "</geometry>", 1))
    job = (ROOT / "examples" / "jobs" / "hold.job.yaml").read_text().replace("../robots/arm3.urdf", str(robot))
    (tmp_path / "hold_pkg.job.yaml").write_text(job.replace("name: hold\n", "name: hold_pkg\n"))
    (tmp_path / "pkg.app.yaml").write_text("kind: application\nname: pkg\nsubsystems:\n  - name: arm\n    icons:\n"
                                           "      - job: hold_pkg\n      - {object: duration, value: 0.1}\n")
    ros = {"ROS_PACKAGE_PATH": str(share)}
    nothing = run_onika(["check", tmp_path / "pkg.app.yaml"], env_extra={"ROS_PACKAGE_PATH": ""})
    assert nothing.returncode != 0 and "error[E158]" in nothing.stderr, nothing.stderr
    b = run_onika(["build", tmp_path / "pkg.app.yaml", "-o", tmp_path / "out"], env_extra=ros, timeout=300)
    assert b.returncode == 0, b.stderr
    env = {"PATH": "/usr/bin:/bin", **ros}
    r = subprocess.run([str(tmp_path / "out" / "pkg")], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    r = subprocess.run([str(tmp_path / "out" / "pkg")], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       env={"PATH": "/usr/bin:/bin"})
    assert r.returncode == 4 and "mesh 'package://arm3_description/meshes/block.stl' not found" in r.stdout + r.stderr
