#!/usr/bin/env python3
"""The quality table of the example joint-space jobs (issue 18).

    python tests/quality/quality.py [--out DIR] [LOG.csv ...]      (make quality)

Builds and runs the tour on each robot (examples/apps/tour.app.yaml on
arm3, tour_arm6.app.yaml on arm6: the same jobs move_to, hold, home) with
the run log (--log), and prints one table: a row per job run (each move and
hold of the tour), with its figures against their bounds.  Given run logs,
it judges those instead.  Exits 1 when a figure misses its bound.

The figures of one job run (the rows of the log in which the subsystem ran
that job), per joint j, e_j = q_ref_j - q_j, limit_j the URDF effort (kin):

  final    max_j |e_j| at the job's last row: the goal (the end of the
           trajectory, or the held pose) against the measured position;
           bound FINAL_MAX (1e-3 rad)
  settle   time from the job's start after which max_j |e_j| stays below
           FINAL_MAX to the job's end (0: never above); no bound, a figure
  rms      RMS of e over the job's rows and joints; no bound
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
SAT_MAX = 0.05         # share of a job's rows
SAT_TOLERANCE = 1e-3   # |tau| >= (1 - SAT_TOLERANCE) limit is "at the limit"
CHATTER_FLOOR = 0.05   # share of the limit: both sides of a flip above it
APPS = {"arm3": ROOT / "examples/apps/tour.app.yaml", "arm6": ROOT / "examples/apps/tour_arm6.app.yaml"}


@dataclass
class Row:
    robot: str
    job: str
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

    def misses(self) -> list[str]:
        out = []
        if not self.final <= FINAL_MAX:
            out.append(f"final error {self.final:.3g} rad > {FINAL_MAX:g}")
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
    tau = [col("tau", j) for j in range(n)]
    names = [c.element_name or str(j) for j, c in enumerate(q)]
    limit = [float(kin[KIN_HEAD + KIN_JREC * j + KIN_EFFORT]) or math.inf for j in range(n)]
    (jobs,) = run.jobs.values()
    rows, start = [], 0
    for i in range(1, len(jobs) + 1):
        if i < len(jobs) and jobs[i] == jobs[start]:
            continue
        a, b, job = start, i, jobs[start]
        start = i
        if job == "done":
            continue
        err = [max(abs(q_ref[j].values[k] - q[j].values[k]) for j in range(n)) for k in range(a, b)]
        above = [k for k in range(len(err)) if not err[k] < FINAL_MAX]
        settle = 0.0 if not above else (run.time[a + above[-1] + 1] - run.time[a] if above[-1] + 1 < len(err)
                                        else math.inf)
        sq = [(q_ref[j].values[k] - q[j].values[k]) ** 2 for j in range(n) for k in range(a, b)]
        peak = [max(abs(v) for v in tau[j].values[a:b]) / limit[j] for j in range(n)]
        sat = [sum(1 for v in tau[j].values[a:b] if abs(v) >= (1 - SAT_TOLERANCE) * limit[j]) / (b - a)
               for j in range(n)]
        flips = []
        for j in range(n):
            x, fl = tau[j].values[a:b], CHATTER_FLOOR * limit[j]
            flips.append(sum(1 for u, v in zip(x, x[1:]) if u * v < 0 and abs(u) > fl and abs(v) > fl))
        jp, js, jc = (max(range(n), key=f.__getitem__) for f in (peak, sat, flips))
        rows.append(Row(robot, job, run.time[a], run.time[b - 1], err[-1], settle, math.sqrt(sum(sq) / len(sq)),
                        peak[jp], names[jp], sat[js], names[js], sum(flips), names[jc]))
    return rows


def run_app(robot: str, out: Path) -> Path:
    """Build and run the tour on ROBOT with --log; the log's path."""
    out.mkdir(parents=True, exist_ok=True)
    log = out / f"{robot}.csv"
    r = subprocess.run([sys.executable, "-m", "onika.cli", "run", str(APPS[robot]), "-o", str(out / robot), "--",
                        "--log", str(log)], cwd=out, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        raise RuntimeError(f"the tour on {robot} exits {r.returncode}:\n{r.stdout}{r.stderr}")
    return log


def table(rows: list[Row]) -> str:
    head = (f"{'robot':<6} {'job':<8} {'t (s)':>11}  {'final (rad)':>11} {'settle (s)':>10} {'rms (rad)':>9} "
            f"{'peak |tau|/effort':>24}  {'saturated':>9}  {'chatter':>7}  verdict")
    bound = (f"{'':<6} {'bound':<8} {'':>11}  {'<= 1e-3':>11} {'':>10} {'':>9} {'':>24}  {'<= 5%':>9}  "
             f"{'0':>7}")
    lines = [head, bound, "-" * len(head)]
    for r in rows:
        m = r.misses()
        lines.append(f"{r.robot:<6} {r.job:<8} {r.t0:5.2f}-{r.t1:5.2f}  {r.final:11.2e} {r.settle:10.3f} "
                     f"{r.rms:9.2e} {100 * r.peak:5.1f}% ({r.peak_joint:>14})  {100 * r.sat:8.1f}%  "
                     f"{r.chatter:7d}  {'PASS' if not m else 'MISS: ' + '; '.join(m)}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", help="run logs to judge (default: run the tour on arm3 and arm6)")
    ap.add_argument("--out", help="folder for the programs and logs (default: a temporary one)")
    a = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory(prefix="onika-quality-") as tmp:
        out = Path(a.out or tmp)
        logs = [(Path(p), None) for p in a.logs] or [(run_app(r, out), r) for r in APPS]
        for log, robot in logs:
            rows += judge(log, robot)
    print(table(rows))
    bad = [r for r in rows if r.misses()]
    print(f"{len(rows)} job runs, {len(bad)} missing a bound")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
