"""Cross-checks between two independent engines on each robot's one URDF.

crosscheck.cpp parses the URDF with urdfdom into `kin` (modules/common/
onika_kin.h), builds Simbody's model and Onika's forward kinematics from it,
and compares them with MuJoCo 2.2's import of the same file at 200 random
configurations (fixed seed): gravity torques vs qfrc_bias at zero velocity,
bias forces at random velocities, mass matrices, body origins vs xpos, the
tool point and its Jacobian.  Every element must agree to 1e-6 relative
(with an absolute floor only for values near zero, see crosscheck.cpp).
A disagreement means a bug in the URDF conversion: fix it, never loosen TOL.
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
LINE = re.compile(r"^crosscheck (\w+) (\w+) max_rel (\S+) at config (-?\d+)")


def pkg(flag: str, *names: str) -> list[str]:
    return subprocess.run(["pkg-config", flag, *names], check=True, capture_output=True, text=True).stdout.split()


@pytest.fixture(scope="session")
def crosscheck(tmp_path_factory) -> Path:
    exe = tmp_path_factory.mktemp("crosscheck") / "crosscheck"
    cmd = ["c++", "-std=c++17", "-Wall", "-Wextra", "-Werror", "-O2", "-I", str(COMMON),
           *pkg("--cflags", "simbody", "urdfdom"), str(HERE / "crosscheck.cpp"),
           str(COMMON / "onika_kin_urdf.cpp"), "-o", str(exe), *pkg("--libs", "simbody", "urdfdom"), "-lmujoco"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return exe


@pytest.mark.parametrize("robot", ROBOTS)
def test_simbody_and_mujoco_agree_on_the_same_urdf(crosscheck, robot):
    r = subprocess.run([str(crosscheck), str(ROOT / "examples" / "robots" / f"{robot}.urdf"), "200"],
                       capture_output=True, text=True, timeout=120)
    print(r.stdout)
    found = {m.group(2): float(m.group(3)) for m in map(LINE.match, r.stdout.splitlines()) if m}
    assert sorted(found) == sorted(QUANTITIES), r.stdout + r.stderr
    assert all(v <= TOL for v in found.values()), found
    assert r.returncode == 0, r.stdout + r.stderr
