"""Cross-checks between two independent engines on each robot's one URDF.

modules/common/tools/crosscheck.cpp parses the URDF with urdfdom into `kin` (modules/common/
onika_kin.h), builds Simbody's model and Onika's forward kinematics from it,
and compares them with MuJoCo 2.2's import of the same file at 200 random
configurations (fixed seed): gravity torques vs qfrc_bias at zero velocity,
bias forces at random velocities, mass matrices, body origins vs xpos, the
tool point and its Jacobian.  Every element must agree to 1e-6 relative
(with an absolute floor only for values near zero, see crosscheck.cpp).
A disagreement means a bug in the URDF conversion: fix it, never loosen TOL.

The Panda (examples/robots/panda/, a tree cut at a tip: its fingers held
off the chain, merged into the hand's body of kin) is checked at each tip.
With its inertias made diagonal (a copy made here), every quantity agrees
to TOL: the tree's conversion is exact. As published, its inertias have
products that MuJoCo 2.2 diagonalizes with mju_eig3, whose reconstruction
of fer_link1's tensor is off by 9e-10 kg m^2 (measured): the mass matrix
and bias forces then agree to PANDA_EIG3 only (measured 2.1e-4, 1.8e-5),
and the other quantities to TOL.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT

HERE = Path(__file__).parent
COMMON = ROOT / "modules" / "common"
ROBOTS = ["arm3", "arm6"]
QUANTITIES = ["gravity", "bias", "mass", "bodies", "tool", "jacobian"]
TOL = 1e-6
PANDA_EIG3 = 1e-3   # mass, bias on the published Panda: MuJoCo's mju_eig3 precision (see above)
LINE = re.compile(r"^crosscheck (\w+) (\w+) max_rel (\S+) at config (-?\d+)")


def pkg(flag: str, *names: str) -> list[str]:
    return subprocess.run(["pkg-config", flag, *names], check=True, capture_output=True, text=True).stdout.split()


@pytest.fixture(scope="session")
def crosscheck(tmp_path_factory) -> Path:
    exe = tmp_path_factory.mktemp("crosscheck") / "crosscheck"
    cmd = ["c++", "-std=c++17", "-Wall", "-Wextra", "-Werror", "-O2", "-I", str(COMMON),
           *pkg("--cflags", "simbody", "urdfdom"), str(COMMON / "tools" / "crosscheck.cpp"),
           str(COMMON / "onika_kin_urdf.cpp"), "-o", str(exe), *pkg("--libs", "simbody", "urdfdom"), "-lmujoco"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return exe


@pytest.mark.parametrize("robot", ROBOTS)
def test_simbody_and_mujoco_agree_on_the_same_urdf(crosscheck, robot):
    from onika.robot_model import read_model
    urdf = str(ROOT / "examples" / "robots" / f"{robot}.urdf")
    r = subprocess.run([str(crosscheck), urdf, "200", "20240611", read_model(urdf)[0].tip],
                       capture_output=True, text=True, timeout=120)
    print(r.stdout)
    found = {m.group(2): float(m.group(3)) for m in map(LINE.match, r.stdout.splitlines()) if m}
    assert sorted(found) == sorted(QUANTITIES), r.stdout + r.stderr
    assert all(v <= TOL for v in found.values()), found
    assert r.returncode == 0, r.stdout + r.stderr


def _panda(crosscheck, urdf: Path, tip: str) -> dict:
    r = subprocess.run([str(crosscheck), str(urdf), "200", "20240611", tip], capture_output=True, text=True,
                       timeout=120)
    print(r.stdout)
    found = {m.group(2): float(m.group(3)) for m in map(LINE.match, r.stdout.splitlines()) if m}
    assert sorted(found) == sorted(QUANTITIES), r.stdout + r.stderr
    return found


@pytest.mark.parametrize("tip", ["fer_link8", "fer_hand", "fer_hand_tcp"])
def test_panda_tree_with_diagonal_inertias(crosscheck, tmp_path, tip):
    panda = ROOT / "examples" / "robots" / "panda"
    text = re.sub(r'(ix[yz]|iyz)="[^"]*"', r'\1="0"', (panda / "panda.urdf").read_text())
    (tmp_path / "panda.urdf").write_text(text)
    (tmp_path / "meshes").symlink_to(panda / "meshes")
    found = _panda(crosscheck, tmp_path / "panda.urdf", tip)
    assert all(v <= TOL for v in found.values()), found


def test_panda_as_published(crosscheck):
    found = _panda(crosscheck, ROOT / "examples" / "robots" / "panda" / "panda.urdf", "fer_hand")
    assert all(found[q] <= TOL for q in ("gravity", "bodies", "tool", "jacobian")), found
    assert found["mass"] <= PANDA_EIG3 and found["bias"] <= PANDA_EIG3, found
