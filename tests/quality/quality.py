#!/usr/bin/env python3
"""The quality table of the example jobs on the example robots (issue 18).

    python tests/quality/quality.py [--out DIR] [LOG.csv ...]      (make quality)

Builds and runs, with the run log (--log), each example application on each
example robot:
  - the tour (move_to, hold, home: joint space): tour.app.yaml on arm3,
    tour_arm6.app.yaml on arm6, tour_panda.app.yaml on the Panda;
  - reach (Cartesian points): reach_arm3, reach_arm6, reach_panda.app.yaml;
  - reach_pose (position and orientation, 6 joints or more):
    reach_pose_arm6, reach_pose_panda.app.yaml;
the same job files on every robot, only the robot's set: block (and the
joint goals' length) differing.  It prints one table: a row per job run,
with its figures against their bounds.  Given run logs, it judges those
instead.  Exits 1 when a figure misses its bound.

The figures of one job run (the rows of the log in which the subsystem ran
that job).  In joint space, per joint j, e_j = q_ref_j - q_j; in Cartesian
space e = x_err (cart_error: |x_goal - x_ee|), the tracking error
x_track_err (|x_ref - x_ee|).  limit_j is the URDF effort (kin):

  final    joint: max_j |e_j| at the job's last row (the goal, the end of
           the trajectory or the held pose, against the measured position),
           bound FINAL_MAX (1e-3 rad); Cartesian: x_err at the job's last
           row, bound CART_MAX (1e-3 m)
  orient.  a pose goal's r_err (pose_error: the angle of R_goal R_ee^T) at
           the job's last row, in degrees; bound ROT_MAX (0.5 degree)
  settle   time from the job's start after which the error stays below the
           final bound to the job's end (0: never above); no bound, a figure
  rms      RMS of e (joint) or of x_track_err (Cartesian) over the job's
           rows; no bound
  peak     the largest |tau_j| / limit_j, with the joint; no bound
  sat      the largest share of the job's rows in which a torque sits at its
           limit (|tau_j| >= 0.999 limit_j); bound SAT_MAX (5% of the job)
  chatter  sign flips of a torque between consecutive rows, both sides above
           5% of its limit (joint_supervisor's rule), summed over joints;
           bound 0

The end-to-end test (test_quality.py) asserts the same bounds.
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT / "compiler"))
from onika.plot import KIN_EFFORT, KIN_HEAD, KIN_JREC, load_run  # noqa: E402

FINAL_MAX = 1e-3       # rad
CART_MAX = 1e-3        # m
ROT_MAX = 0.5          # degrees
SAT_MAX = 0.05         # share of a job's rows
SAT_TOLERANCE = 1e-3   # |tau| >= (1 - SAT_TOLERANCE) limit is "at the limit"
CHATTER_FLOOR = 0.05   # share of the limit: both sides of a flip above it
APPS_DIR = ROOT / "examples" / "apps"
ROBOTS = ("arm3", "arm6", "panda")
# (robot, application): the tour and reach on each robot
APPS = {("arm3", "tour"): APPS_DIR / "tour.app.yaml", ("arm6", "tour"): APPS_DIR / "tour_arm6.app.yaml",
        ("panda", "tour"): APPS_DIR / "tour_panda.app.yaml",
        **{(r, "reach"): APPS_DIR / f"reach_{r}.app.yaml" for r in ROBOTS},
        # pose goals need 6 joints: not arm3
        **{(r, "reach_pose"): APPS_DIR / f"reach_pose_{r}.app.yaml" for r in ("arm6", "panda")}}


@dataclass
class Row:
    robot: str
    job: str
    unit: str      # of final, rms: "rad" (joint space) or "m" (Cartesian)
    t0: float
    t1: float
    final: float
    settle: float
    rms: float
    peak: float
    peak_joint: str
    sat: float
    sat_joint: str
    chatter: int
    chatter_joint: str
    rot: float = math.nan   # a pose goal's final orientation error (degrees); nan: not a pose job

    def misses(self) -> list[str]:
        out = []
        bound = FINAL_MAX if self.unit == "rad" else CART_MAX
        if not self.final <= bound:
            out.append(f"final error {self.final:.3g} {self.unit} > {bound:g}")
        if not math.isnan(self.rot) and not self.rot <= ROT_MAX:
            out.append(f"final orientation error {self.rot:.3g} deg > {ROT_MAX:g}")
        if not self.sat <= SAT_MAX:
            out.append(f"{self.sat_joint} saturated on {100 * self.sat:.1f}% > {100 * SAT_MAX:g}% of the job")
        if self.chatter:
            out.append(f"{self.chatter_joint} chatters ({self.chatter} sign flips)")
        return out


def judge(csv_path, robot: str | None = None) -> list[Row]:
    """One Row per job run of the log's (only) subsystem."""
    run = load_run(csv_path)
    kin = next(c["value"] for c in run.meta["constants"] if c.get("variable") == "kin")
    n = int(kin[1])
    robot = robot or Path(csv_path).stem

    def col(var, j):
        return next(c for c in run.columns.values() if c.variable == var and c.element == j)

    q = [col("q", j) for j in range(n)]
    q_ref = [col("q_ref", j) for j in range(n)]
    cart = any(c.variable == "x_err" for c in run.columns.values())
    if cart:
        x_err, x_track = col("x_err", None).values, col("x_track_err", None).values
    pose = any(c.variable == "r_err" for c in run.columns.values())
    if pose:
        r_err = col("r_err", None).values
    tau = [col("tau", j) for j in range(n)]
    names = [c.element_name or str(j) for j, c in enumerate(q)]
    limit = [float(kin[KIN_HEAD + KIN_JREC * j + KIN_EFFORT]) or math.inf for j in range(n)]
    (jobs,) = run.jobs.values()
    # one job run from each change of job to the next; two runs of one job in
    # a row (reach -> reach) are two runs, split at their transition
    # (the row logged at a transition's time is the old job's last)
    starts = sorted({0} | {k for k in range(1, len(jobs)) if jobs[k] != jobs[k - 1]}
                    | {next((k for k, t in enumerate(run.time) if t > tr["time"] + 1e-9), len(run.time))
                       for tr in run.meta.get("transitions", []) if tr.get("from") == tr.get("to")})
    rows = []
    for a, b in zip(starts, starts[1:] + [len(run.time)]):
        job = jobs[a]
        if job == "done" or b <= a:
            continue
        if cart:
            err, bound = x_err[a:b], CART_MAX
            sq = [v * v for v in x_track[a:b]]
        else:
            err = [max(abs(q_ref[j].values[k] - q[j].values[k]) for j in range(n)) for k in range(a, b)]
            bound = FINAL_MAX
            sq = [(q_ref[j].values[k] - q[j].values[k]) ** 2 for j in range(n) for k in range(a, b)]
        above = [k for k in range(len(err)) if not err[k] < bound]
        settle = 0.0 if not above else (run.time[a + above[-1] + 1] - run.time[a] if above[-1] + 1 < len(err)
                                        else math.inf)
        peak = [max(abs(v) for v in tau[j].values[a:b]) / limit[j] for j in range(n)]
        sat = [sum(1 for v in tau[j].values[a:b] if abs(v) >= (1 - SAT_TOLERANCE) * limit[j]) / (b - a)
               for j in range(n)]
        flips = []
        for j in range(n):
            x, fl = tau[j].values[a:b], CHATTER_FLOOR * limit[j]
            flips.append(sum(1 for u, v in zip(x, x[1:]) if u * v < 0 and abs(u) > fl and abs(v) > fl))
        jp, js, jc = (max(range(n), key=f.__getitem__) for f in (peak, sat, flips))
        rows.append(Row(robot, job, "m" if cart else "rad", run.time[a], run.time[b - 1], err[-1], settle,
                        math.sqrt(sum(sq) / len(sq)), peak[jp], names[jp], sat[js], names[js], sum(flips), names[jc],
                        math.degrees(r_err[b - 1]) if pose else math.nan))
    return rows


def run_app(robot: str, app: str, out: Path) -> Path:
    """Build and run application APP ("tour" or "reach") on ROBOT with --log; the log's path."""
    out.mkdir(parents=True, exist_ok=True)
    log = out / f"{app}_{robot}.csv"
    r = subprocess.run([sys.executable, "-m", "onika.cli", "run", str(APPS[robot, app]), "-o",
                        str(out / f"{app}_{robot}"), "--", "--log", str(log)], cwd=out, capture_output=True, text=True,
                       timeout=900)
    if r.returncode != 0:
        raise RuntimeError(f"{app} on {robot} exits {r.returncode}:\n{r.stdout}{r.stderr}")
    return log


def table(rows: list[Row]) -> str:
    w = max([6] + [len(r.robot) for r in rows])
    head = (f"{'robot':<{w}} {'job':<10} {'t (s)':>11}  {'final':>12} {'orient.':>8} {'settle (s)':>10} {'rms':>11} "
            f"{'peak |tau|/effort':>24}  {'saturated':>9}  {'chatter':>7}  verdict")
    bound = (f"{'':<{w}} {'bound':<10} {'':>11}  {'<= 1e-3':>12} {'<= 0.5°':>8} {'':>10} {'':>11} {'':>24}  {'<= 5%':>9}  "
             f"{'0':>7}")
    lines = [head, bound, "-" * len(head)]
    for r in rows:
        m = r.misses()
        rot = "" if math.isnan(r.rot) else f"{r.rot:.4f}°"
        lines.append(f"{r.robot:<{w}} {r.job:<10} {r.t0:5.2f}-{r.t1:5.2f}  {r.final:8.2e} {r.unit:<3} {rot:>8} {r.settle:10.3f} "
                     f"{r.rms:7.2e} {r.unit:<3} {100 * r.peak:5.1f}% ({r.peak_joint:>14})  {100 * r.sat:8.1f}%  "
                     f"{r.chatter:7d}  {'PASS' if not m else 'MISS: ' + '; '.join(m)}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", help="run logs to judge (default: run the tour and reach on every robot)")
    ap.add_argument("--out", help="folder for the programs and logs (default: a temporary one)")
    a = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory(prefix="onika-quality-") as tmp:
        out = Path(a.out or tmp)
        logs = [(Path(p), None) for p in a.logs] or [(run_app(r, app, out), r) for r, app in APPS]
        for log, robot in logs:
            rows += judge(log, robot)
    print(table(rows))
    bad = [r for r in rows if r.misses()]
    print(f"{len(rows)} job runs, {len(bad)} missing a bound")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
