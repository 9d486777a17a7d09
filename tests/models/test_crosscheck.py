"""Cross-checks between two independent engines on each robot's one URDF,
through `onika robot URDF --crosscheck N` (compiler/onika/robot_cmd.py).

modules/common/tools/crosscheck.cpp parses the URDF with urdfdom into `kin`
(modules/common/onika_kin.h), builds Simbody's model and Onika's forward
kinematics from it, and compares them with MuJoCo 2.2's import of the same
file at N random configurations (fixed seed): gravity torques vs qfrc_bias
at zero velocity, bias forces at random velocities, mass matrices, body
origins vs xpos, the tool point and its Jacobian.  Every element must agree
to 1e-6 relative (with an absolute floor only for values near zero, see
crosscheck.cpp).  A disagreement means a bug in the URDF conversion: fix it,
never loosen TOL.

tests/models/fixed_inner.urdf and fixed_end.urdf have no <mujoco> element,
so MuJoCo fuses their fixed links into their parents' bodies: the harness
compares the dynamics with MuJoCo's model with them kept (its fusion
re-diagonalizes the fused inertia, a round-off of ~1e-8 of it, which fails
1e-6 on their mass matrices: the tests assert it is there, so that they keep
exercising it), and the tool point at the fused body plus the fixed offset.

The Panda (examples/robots/panda/, a tree cut at a tip: its fingers held
off the chain, merged into the hand's body of kin) is checked at each tip.
With its inertias made diagonal (a copy made here), every quantity agrees
to TOL: the tree's conversion is exact. As published, its inertias have
products that MuJoCo 2.2 diagonalizes with mju_eig3, whose reconstruction
of fer_link1's tensor is off by 9e-10 kg m^2 (measured): the mass matrix
and bias forces then agree to PANDA_EIG3 only (measured 2.1e-4, 1.8e-5 at
200 configurations; 2.1e-4, 2.9e-6 at 50), which the command is told with
--tolerance, and the other quantities to TOL.

The harness is built once per session, into a cache folder of the
session's own (XDG_CACHE_HOME): the first test to need it builds it.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

HERE = Path(__file__).parent
ROBOTS = ROOT / "examples" / "robots"
QUANTITIES = ["gravity", "bias", "mass", "bodies", "tool", "jacobian"]
TOL = 1e-6
PANDA_EIG3 = 1e-3   # mass, bias on the published Panda: MuJoCo's mju_eig3 precision (see above)
CONFIGS = "50"
ROW = re.compile(r"^  (\w+)\s+(\S+)\s+(\S+)( \(--tolerance\))?\s+(\d+)\s+.*\s(ok|FAILED)$")
FUSION = re.compile(r"mass by up to (\S+) \(config \d+\)")


@pytest.fixture(scope="session")
def cache(tmp_path_factory) -> dict:
    """XDG_CACHE_HOME for every `onika robot` of the session (one harness build)."""
    return {"XDG_CACHE_HOME": str(tmp_path_factory.getbasetemp() / "xdg-cache")}


def crosscheck(cache, urdf, *args) -> tuple[dict, object]:
    r = run_onika(["robot", urdf, "--crosscheck", CONFIGS, *args], env_extra=cache, timeout=600)
    print(r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    rows = {m.group(1): (float(m.group(2)), float(m.group(3)), m.group(6))
            for m in map(ROW.match, r.stdout.splitlines()) if m}
    assert sorted(rows) == sorted(QUANTITIES), r.stdout + r.stderr
    return rows, r


@pytest.mark.parametrize("urdf, tip, fused", [
    (ROBOTS / "arm3.urdf", None, None), (ROBOTS / "arm6.urdf", None, None),
    (HERE / "fixed_inner.urdf", None, "block"),
    (HERE / "fixed_end.urdf", None, "tool"), (HERE / "fixed_end.urdf", "flange", "flange"),
    (HERE / "fixed_end.urdf", "tool", "tool")],
    ids=["arm3", "arm6", "fixed_inner", "fixed_end", "fixed_end@flange", "fixed_end@tool"])
def test_simbody_and_mujoco_agree_on_the_same_urdf(cache, urdf, tip, fused):
    rows, r = crosscheck(cache, urdf, *(["--tip", tip] if tip else []))
    assert all(err <= TOL and tol == TOL and verdict == "ok" for err, tol, verdict in rows.values()), rows
    assert r.returncode == 0, r.stdout + r.stderr
    assert "onika: crosscheck passed" in r.stderr
    # the false failures of the former harness are still there to be avoided: MuJoCo fuses these links, and
    # its fused mass matrix is off by more than TOL (so the dynamics must be compared with the kept model);
    # an end link is no body of MuJoCo's (so the tool point is the fused body plus the fixed offset)
    fusion = FUSION.search(r.stdout)
    assert (fusion is not None and float(fusion.group(1)) > TOL) == (fused is not None), r.stdout
    fused_tip = fused if fused != "block" else None
    assert (f"tip: MuJoCo fused '{fused_tip}' into body 'l3'" in r.stdout) == (fused_tip is not None), r.stdout


@pytest.mark.parametrize("mujoco", [
    '<mujoco><compiler fusestatic="true" discardvisual="false"/></mujoco>',   # fusestatic said, replaced
    "<mujoco>\n    <compiler angle='radian'/>\n  </mujoco>",                  # a compiler without fusestatic
    '<mujoco><option timestep="0.002"/></mujoco>',                              # no compiler
    '<mujoco/>'], ids=["fusestatic", "compiler", "option", "empty"])
def test_static_bodies_kept_whatever_the_urdf_says_of_mujoco(cache, tmp_path, mujoco):
    text = (HERE / "fixed_end.urdf").read_text().replace('<robot name="fixed_end">',
                                                         f'<robot name="fixed_end">\n  {mujoco}')
    (tmp_path / "fixed_end.urdf").write_text(text)
    rows, r = crosscheck(cache, tmp_path / "fixed_end.urdf")
    assert r.returncode == 0 and all(err <= TOL for err, _, _ in rows.values()), rows
    assert "tip: MuJoCo fused 'tool' into body 'l3'" in r.stdout, r.stdout


@pytest.mark.parametrize("tip", ["fer_link8", "fer_hand", "fer_hand_tcp"])
def test_panda_tree_with_diagonal_inertias(cache, tmp_path, tip):
    panda = ROBOTS / "panda"
    text = re.sub(r'(ix[yz]|iyz)="[^"]*"', r'\1="0"', (panda / "panda.urdf").read_text())
    (tmp_path / "panda.urdf").write_text(text)
    (tmp_path / "meshes").symlink_to(panda / "meshes")
    rows, r = crosscheck(cache, tmp_path / "panda.urdf", "--tip", tip)
    assert all(err <= TOL for err, _, _ in rows.values()), rows
    assert r.returncode == 0


def test_panda_as_published_fails_tol_on_mass_and_bias(cache):
    rows, r = crosscheck(cache, ROBOTS / "panda" / "panda.urdf", "--tip", "fer_hand")
    assert r.returncode == 1
    assert all(rows[q][0] <= TOL for q in ("gravity", "bodies", "tool", "jacobian")), rows
    assert rows["mass"][2] == "FAILED" and TOL < rows["mass"][0] <= PANDA_EIG3, rows
    assert "onika: error: crosscheck: mass disagrees: relative error" in r.stderr, r.stderr
    assert "at configuration" in r.stderr and "M[" in r.stderr


def test_panda_as_published_within_the_documented_eig3_tolerance(cache):
    rows, r = crosscheck(cache, ROBOTS / "panda" / "panda.urdf", "--tip", "fer_hand",
                         "--tolerance", f"mass={PANDA_EIG3:g}", "--tolerance", f"bias={PANDA_EIG3:g}")
    assert r.returncode == 0, r.stdout + r.stderr
    assert all(rows[q][0] <= TOL and rows[q][1] == TOL for q in ("gravity", "bodies", "tool", "jacobian")), rows
    assert rows["mass"][1] == PANDA_EIG3 and rows["bias"][1] == PANDA_EIG3
    assert f"{PANDA_EIG3:g} (--tolerance)" in r.stdout


def test_the_harness_is_built_once_into_the_cache(cache):
    crosscheck(cache, ROBOTS / "arm3.urdf")  # built by now, whichever test came first
    rows, r = crosscheck(cache, ROBOTS / "arm3.urdf")
    assert "building the cross-check harness" not in r.stderr
    built = list(Path(cache["XDG_CACHE_HOME"]).glob("onika/crosscheck-*/crosscheck"))
    assert len(built) == 1, built


def test_a_continuous_joint_is_sampled_within_one_turn(cache, tmp_path):
    text = (ROBOTS / "arm3.urdf").read_text().replace('<joint name="yaw" type="revolute">',
                                                      '<joint name="yaw" type="continuous">')
    (tmp_path / "arm3.urdf").write_text(text)
    rows, r = crosscheck(cache, tmp_path / "arm3.urdf")
    assert r.returncode == 0 and all(err <= TOL for err, _, _ in rows.values()), rows
    assert " 0  yaw       continuous   none   none  rad" in r.stdout
    yaw = [float(m.group(1)) for m in re.finditer(r"^config \d+: q = \(([^,]+),", r.stdout, re.M)]
    assert yaw and all(-math.pi <= q <= math.pi for q in yaw), yaw
