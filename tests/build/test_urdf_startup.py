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


def _start(exe: Path, model: Path, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), "--set", f"robot.model={model}"], cwd=cwd, capture_output=True, text=True,
                          timeout=120, env={"PATH": "/usr/bin:/bin"})


@pytest.mark.parametrize("urdf", BROKEN, ids=lambda p: p.stem)
def test_the_program_refuses_what_check_refuses(tour, urdf, tmp_path):
    r = _start(tour, urdf, tmp_path)
    out = r.stdout + r.stderr
    assert r.returncode == 4, out  # a start-up error
    assert "task robot: init failed" in out, out


def test_wrong_joint_count_check_and_program(tour, tmp_path):
    good = CORPUS / "ok_two_joints.urdf"
    app = (ROOT / "examples" / "apps" / "tour.app.yaml").read_text()
    app = app.replace("  - name: arm\n", f"  - name: arm\n    set: {{robot.model: {good}}}\n", 1)
    (tmp_path / "tour.app.yaml").write_text(app)
    r = run_onika(["check", tmp_path / "tour.app.yaml"], env_extra={"ONIKA_PATH": str(ROOT / "examples")})
    assert r.returncode != 0 and "error[E160]" in r.stderr and "has 2 moving joints (j1, j2)" in r.stderr, r.stderr
    p = _start(tour, good, tmp_path)
    assert p.returncode == 4 and "has 3 values, but traj.goal has NDOF=2" in p.stdout + p.stderr
