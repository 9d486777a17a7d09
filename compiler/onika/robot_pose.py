"""The start pose of a robot, as `onika robot` reports it: is it within the
joint limits, and is it singular?

The robot interface starts at q0 (robot_mujoco's modifier; default all zero:
the URDF's zero pose).  A Cartesian job started at a singular pose (an arm
stretched straight, a wrist with two axes aligned) loses directions in which
the tool can move: the damped least-squares IK then moves the joints fast
and far for a small step of the tool.  The tool frame's Jacobian at the pose,
by central differences of yourdfpy's forward kinematics (the URDF's own
transforms, independent of Onika's `kin` table), gives the answer: its rank
(singular values above RANK_TOL of the largest), for the position (3 rows)
and for the whole frame (6 rows).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Optional, Sequence

from .robot_model import RobotModel

STEP = 1e-6       # rad or m, central differences
RANK_TOL = 1e-6   # a singular value below this share of the largest counts as zero


@dataclass(frozen=True)
class PoseReport:
    q: tuple[float, ...]
    outside: tuple[str, ...]            # "joint (q, [lower, upper])" for each joint outside its limits
    position_sv: tuple[float, ...]      # singular values of the 3 x n position Jacobian (m/rad)
    frame_sv: tuple[float, ...]         # of the 6 x n Jacobian (position and orientation)

    @property
    def position_rank(self) -> int:
        return _rank(self.position_sv)

    @property
    def frame_rank(self) -> int:
        return _rank(self.frame_sv)


def _rank(sv: Sequence[float]) -> int:
    return sum(1 for s in sv if sv and s > RANK_TOL * max(sv))


def analyse(model: RobotModel, q0: Optional[Sequence[float]] = None) -> PoseReport:
    """The report for pose q0 (None: all zero) of MODEL (a URDF read by robot_model)."""
    import numpy as np
    import yourdfpy
    logging.getLogger("yourdfpy").setLevel(logging.ERROR)
    u = yourdfpy.URDF.load(model.path, build_scene_graph=True, load_meshes=False,
                           build_collision_scene_graph=False, load_collision_meshes=False)
    names = list(u.actuated_joint_names)
    driven = [names.index(j.name) for j in model.joints]
    base = np.zeros(len(names))
    for name in model.held:  # held off the chain at their hold position, as robot_mujoco does
        if name in names:
            jt = u.joint_map[name]
            lim = jt.limit
            lo = lim.lower if lim is not None and lim.lower is not None else -math.inf
            hi = lim.upper if lim is not None and lim.upper is not None else math.inf
            base[names.index(name)] = min(max(0.0, lo), hi)
    q = list(q0) if q0 is not None else [0.0] * len(driven)

    def frame(qq):
        cfg = base.copy()
        for k, i in enumerate(driven):
            cfg[i] = qq[k]
        u.update_cfg(cfg)
        return u.get_transform(model.tip, u.base_link)

    cols_p, cols_w = [], []
    for k in range(len(driven)):
        plus, minus = list(q), list(q)
        plus[k] += STEP
        minus[k] -= STEP
        tp, tm = frame(plus), frame(minus)
        cols_p.append((tp[:3, 3] - tm[:3, 3]) / (2 * STEP))
        dr = tp[:3, :3] @ tm[:3, :3].T           # a small rotation: its axis-angle over 2 STEP
        cols_w.append(np.array([dr[2, 1] - dr[1, 2], dr[0, 2] - dr[2, 0], dr[1, 0] - dr[0, 1]]) / (4 * STEP))
    jp = np.array(cols_p).T
    j6 = np.vstack([jp, np.array(cols_w).T])
    outside = tuple(f"{j.name} ({v:g}, limits [{j.lower:g}, {j.upper:g}])" for j, v in zip(model.joints, q)
                    if not j.lower <= v <= j.upper)
    return PoseReport(tuple(q), outside, tuple(float(s) for s in np.linalg.svd(jp, compute_uv=False)),
                      tuple(float(s) for s in np.linalg.svd(j6, compute_uv=False)))


def text(model: RobotModel, r: PoseReport, given: bool) -> str:
    """A paragraph for `onika robot`: the pose, its limits, its singularity."""
    n = len(model.joints)
    which = "the start pose q0" if given else "the zero pose (the start pose by default: robot.q0 all zero)"
    out = [f"{which}: [{', '.join(f'{v:g}' for v in r.q)}]"]
    if r.outside:
        out.append(f"  outside the joint limits: {'; '.join(r.outside)}: "
                   + ("the program refuses this q0" if given else
                      "the arm would start there and be pushed into its range at once")
                   + "; set robot.q0 to a pose within them")
    want_p, want_f = min(3, n), min(6, n)
    sv = ", ".join(f"{s:.3g}" for s in r.position_sv)
    if r.position_rank < want_p:
        out.append(f"  singular for the tool point: its position Jacobian has rank {r.position_rank} < {want_p} "
                   f"(singular values {sv} m/rad): a Cartesian job started here moves the joints fast and far; "
                   "start it elsewhere (robot.q0)")
    else:
        out.append(f"  not singular for the tool point: position Jacobian rank {want_p} (singular values {sv} m/rad)")
    if n >= 6 or r.frame_rank < want_f:
        sv6 = ", ".join(f"{s:.3g}" for s in r.frame_sv)
        state = "singular" if r.frame_rank < want_f else "not singular"
        out.append(f"  {state} for the tool frame (position and orientation): rank {r.frame_rank} of {want_f} "
                   f"(singular values {sv6})")
    return "\n".join(out) + "\n"
