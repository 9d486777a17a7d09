"""`onika plot`: a run log (RUN.csv and its metadata RUN.csv.json) as a figure.

    figure, warnings = plot(["run.csv"], out="run.png")       # the default figure
    figure, warnings = plot(["a.csv", "b.csv"], ["tau"])      # chosen variables, two runs overlaid

The default figure of a robot run finds its variables by role, in each joint
group: q (measured joint positions), q_ref (their reference), tau (joint
torques) and q_err (the tracking error).  A group is the suffix that a
subsystem's rename gives them: q_left, q_ref_left, tau_left and q_err_left
are the group "left".  Each joint has a row: q against q_ref, and tau with
its saturation limit.  The group's error has a row of its own.  A log with
no q and no tau gets one panel per logged variable.  Job transitions are
vertical lines, with the job's name, and every other job is shaded.

Warnings (the `Finding`s returned, one line each on stderr from the command)
are judged per job: per stretch of rows in which the subsystem ran one job.
The job is the one that owns the group (the subsystem of the same name, else
the application's only non-service subsystem).  Jobs with fewer than
MIN_ROWS rows are not judged.

- saturation: |tau| >= (1 - SAT_TOLERANCE) * limit on more than SAT_FRACTION
  (10%) of the job's rows.  The limit of a joint is the smallest of the
  tau_max modifiers at start-up (task@job or task@subsystem before the task's
  own) and the robot's effort limit from the `kin` constant (its URDF
  `effort`; robot_mujoco clamps the applied torque to it).
- chatter: tau changes sign between consecutive rows on more than
  CHATTER_FRACTION (50%) of the job's rows.  Values within CHATTER_FLOOR (1%)
  of the limit from zero (of the largest |tau| of the run without a limit)
  count as zero, so that noise around a torque of zero is not chatter.
- growing error: over the last GROW_WINDOW (10%) of the job's rows (at least
  5), the error rises on at least GROW_RISING (80%) of the rows, ends at least
  GROW_FACTOR (2) times where the window began, and ends above GROW_FLOOR
  (10%) of its largest value in the run.

Bad input raises PlotError (the command: exit 2, with its message).
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Sequence

SAT_FRACTION = 0.10
SAT_TOLERANCE = 1e-3
CHATTER_FRACTION = 0.50
CHATTER_FLOOR = 0.01
GROW_WINDOW = 0.10
GROW_RISING = 0.80
GROW_FACTOR = 2.0
GROW_FLOOR = 0.10
MIN_ROWS = 10

ROLES = ("q_err", "q_ref", "tau", "q")  # longest first: q_ref_left is q_ref's, not q's
FORMATS = (".png", ".svg", ".pdf")
KIN_HEAD, KIN_JREC, KIN_EFFORT = 5, 26, 12  # modules/common/onika_kin.h


class PlotError(Exception):
    """Bad input: a missing file, a log without metadata, an unknown variable."""


@dataclass
class Column:
    name: str
    variable: Optional[str]
    element: Optional[int]
    element_name: Optional[str]
    unit: Optional[str]
    values: list


@dataclass
class Run:
    path: Path
    meta: dict
    time: list
    columns: dict          # name -> Column (state variables only)
    jobs: dict             # subsystem -> list of job names, one a row
    label: str = ""

    def variables(self) -> dict:
        """variable -> its columns, in the log's order."""
        out: dict = {}
        for c in self.columns.values():
            out.setdefault(c.variable, []).append(c)
        return out


@dataclass
class Finding:
    kind: str              # "saturation", "chatter" or "growing error"
    run: str
    column: str
    job: str
    start: float
    end: float
    text: str

    def __str__(self) -> str:
        return self.text


@dataclass
class Group:
    suffix: str
    subsystem: Optional[str]
    q: list = field(default_factory=list)
    q_ref: list = field(default_factory=list)
    tau: list = field(default_factory=list)
    q_err: list = field(default_factory=list)

    def joints(self) -> list:
        """(key, name) of each joint, from q, else from tau."""
        cols = self.q or self.tau
        return [(_key(c), c.element_name or (str(c.element) if c.element is not None else c.name)) for c in cols]


def _key(c: Column):
    return c.element if c.element is not None else c.name


# ---------------------------------------------------------------- reading

def load_run(path) -> Run:
    path = Path(path)
    if path.is_dir():
        raise PlotError(f"{path} is a folder, not a run log (RUN.csv)")
    if not path.is_file():
        raise PlotError(f"no such file: {path}")
    mpath = Path(str(path) + ".json")
    if not mpath.is_file():
        raise PlotError(f"{path} has no metadata file {mpath.name} beside it (a run log written by --log, or by "
                        "the logger module, has one)")
    try:
        meta = json.loads(mpath.read_text())
    except (OSError, ValueError) as e:
        raise PlotError(f"{mpath}: not a run log's metadata: {e}") from None
    if not isinstance(meta, dict) or not isinstance(meta.get("columns"), list):
        raise PlotError(f"{mpath}: not a run log's metadata (no \"columns\")")
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise PlotError(f"{path}: cannot read it: {e}") from None
    if not rows:
        raise PlotError(f"{path}: empty (not even a header row)")
    header, body = rows[0], [r for r in rows[1:] if len(r) == len(rows[0])]  # a row cut by SIGKILL is left out
    names = [c.get("name") for c in meta["columns"] if isinstance(c, dict)]
    if header != names:
        raise PlotError(f"{path}: its header does not match the columns of {mpath.name}")
    if not body:
        raise PlotError(f"{path}: no rows to plot")
    if "time" not in header:
        raise PlotError(f"{path}: no time column")
    cols = list(zip(*body))
    time, columns, jobs = [], {}, {}
    for i, (name, info) in enumerate(zip(header, meta["columns"])):
        if name == "cycle":
            continue
        if name.startswith("job[") and info.get("subsystem"):
            jobs[info["subsystem"]] = list(cols[i])
            continue
        try:
            values = [float(v) for v in cols[i]]
        except ValueError:
            raise PlotError(f"{path}: column {name} holds a value that is not a number") from None
        if name == "time":
            time = values
            continue
        columns[name] = Column(name, info.get("variable") or name, info.get("element"), info.get("element_name"),
                               info.get("unit"), values)
    run = Run(path, meta, time, columns, jobs)
    run.label = path.name
    return run


def _labels(runs: Sequence[Run]) -> None:
    """Name each run by its file (its path where two share a name), and by the
    modifiers in which the runs differ (the --set that made each one)."""
    names = [r.path.name for r in runs]
    for r in runs:
        r.label = str(r.path) if names.count(r.path.name) > 1 else r.path.name
    if len(runs) < 2:
        return
    mods = [{f"{m.get('task')}.{m.get('modifier')}": m.get("value") for m in r.meta.get("modifiers", [])
             if isinstance(m, dict)} for r in runs]
    keys = sorted(set().union(*mods))
    differ = [k for k in keys if len({json.dumps(m.get(k)) for m in mods}) > 1]
    for r, m in zip(runs, mods):
        shown = [f"{k}={_short(m.get(k))}" for k in differ if not k.endswith(".file")][:3]
        if shown:
            r.label += f" ({', '.join(shown)})"


def _short(v) -> str:
    if isinstance(v, list) and v and all(x == v[0] for x in v):
        v = v[0]
    if isinstance(v, list):
        return ",".join(_short(x) for x in v)
    if isinstance(v, float) and v.is_integer():
        v = int(v)
    return str(v)


# ---------------------------------------------------------------- roles and limits

def groups(run: Run) -> list:
    """The joint groups of a run, by role and suffix; [] when it has no q and no tau."""
    subsystems = [s.get("name") for s in run.meta.get("subsystems", []) if isinstance(s, dict)]
    working = [s.get("name") for s in run.meta.get("subsystems", []) if isinstance(s, dict) and not s.get("service")]
    found: dict = {}
    for var, cols in run.variables().items():
        for role in ROLES:
            if var == role or var.startswith(role + "_"):
                suffix = var[len(role) + 1:]
                if suffix not in found:
                    sub = suffix if suffix in subsystems else (working[0] if len(working) == 1 else None)
                    found[suffix] = Group(suffix, sub)
                getattr(found[suffix], role).extend(cols)
                break
    return [g for g in found.values() if g.q or g.tau]


def _modifier(run: Run, name: str, where: Sequence[str]):
    """The value of modifier NAME: of TASK@X for X in WHERE first, else of TASK."""
    best = None
    for m in run.meta.get("modifiers", []):
        if not isinstance(m, dict) or m.get("modifier") != name:
            continue
        task = str(m.get("task", ""))
        at = task.partition("@")[2]
        if at and at in where:
            return m.get("value"), task
        if not at and best is None:
            best = (m.get("value"), task)
    return best or (None, None)


def limits(run: Run, group: Group, job: Optional[str] = None) -> dict:
    """joint key -> (limit, where it comes from) of the group's torques."""
    where = [x for x in (job, group.subsystem, group.suffix) if x]
    value, task = _modifier(run, "tau_max", where)
    kin = None
    for c in run.meta.get("constants", []):
        if isinstance(c, dict) and c.get("variable") in ("kin", f"kin_{group.suffix}"):
            kin = c.get("value")
    out = {}
    for i, col in enumerate(group.tau):
        cands = []
        if value is not None:
            v = value[i] if isinstance(value, list) and i < len(value) else value
            if isinstance(v, (int, float)) and v > 0:
                cands.append((float(v), f"{task}.tau_max"))
        j = col.element if col.element is not None else i
        at = KIN_HEAD + KIN_JREC * j + KIN_EFFORT
        if isinstance(kin, list) and len(kin) > at and kin[1] > j and kin[at] > 0:
            cands.append((float(kin[at]), "URDF effort"))
        if cands:
            best = min(cands)
            others = [f"{w} {v:g}" for v, w in cands if (v, w) != best]
            out[_key(col)] = (best[0], best[1] + (f" < {', '.join(others)}" if others else ""))
    return out


# ---------------------------------------------------------------- warnings

def _segments(jobs: list):
    """(job, first row, end row) of each stretch of rows with one job."""
    start = 0
    for i in range(1, len(jobs) + 1):
        if i == len(jobs) or jobs[i] != jobs[start]:
            yield jobs[start], start, i
            start = i


def findings(run: Run) -> list:
    out = []
    for g in groups(run):
        jobs = run.jobs.get(g.subsystem) if g.subsystem else None
        segs = list(_segments(jobs)) if jobs else [("(the run)", 0, len(run.time))]
        peak = {c.name: max((abs(v) for v in c.values if math.isfinite(v)), default=0.0) for c in g.tau + g.q_err}
        for job, a, b in segs:
            n = b - a
            if job == "done" or n < MIN_ROWS:
                continue
            t0, t1 = run.time[a], run.time[b - 1]
            span = f"job {job} (t={t0:g}-{t1:g} s, {n} rows)"
            lim = limits(run, g, job)
            for c in g.tau:
                x = c.values[a:b]
                limit, source = lim.get(_key(c), (None, None))
                if limit:
                    at = sum(1 for v in x if abs(v) >= (1 - SAT_TOLERANCE) * limit)
                    if at > SAT_FRACTION * n:
                        out.append(Finding("saturation", run.label, c.name, job, t0, t1,
                                           f"{run.label}: {c.name} at its limit ±{limit:g} {_unit(c.unit)} ({source}) "
                                           f"on {100 * at / n:.0f}% of {span}"))
                floor = CHATTER_FLOOR * (limit or peak[c.name])
                s = [0 if abs(v) <= floor else (1 if v > 0 else -1) for v in x]
                flips = sum(1 for u, v in zip(s, s[1:]) if u * v < 0)
                if flips > CHATTER_FRACTION * (n - 1):
                    out.append(Finding("chatter", run.label, c.name, job, t0, t1,
                                       f"{run.label}: chatter: {c.name} changes sign on {100 * flips / (n - 1):.0f}% "
                                       f"of the logged ticks of {span}"))
            for c in g.q_err:
                e = [abs(v) for v in c.values[a:b]]
                w = max(5, int(GROW_WINDOW * n))
                tail = e[-w:]
                rising = sum(1 for u, v in zip(tail, tail[1:]) if v > u)
                if (rising >= GROW_RISING * (len(tail) - 1) and tail[-1] >= GROW_FACTOR * tail[0]
                        and tail[-1] > GROW_FLOOR * peak[c.name]):
                    out.append(Finding("growing error", run.label, c.name, job, t0, t1,
                                       f"{run.label}: {c.name} grows at the end of {span}: from {tail[0]:.3g} to "
                                       f"{tail[-1]:.3g} {_unit(c.unit)} in its last {len(tail)} rows"))
    return out


# ---------------------------------------------------------------- drawing

def _unit(u: Optional[str]) -> str:
    return (u or "").replace("*", "·")


def _ylabel(what: str, unit: Optional[str]) -> str:
    return f"{what} [{_unit(unit)}]" if unit else what


def _transitions(run: Run, subsystem: Optional[str]) -> list:
    service = {s.get("name") for s in run.meta.get("subsystems", []) if isinstance(s, dict) and s.get("service")}
    out = []
    for t in run.meta.get("transitions", []):
        if not isinstance(t, dict) or t.get("subsystem") in service or not isinstance(t.get("time"), (int, float)):
            continue
        if subsystem is None or t.get("subsystem") == subsystem:
            out.append(t)
    return out


def _mark_jobs(axes: list, runs: Sequence[Run], subsystem: Optional[str], top) -> None:
    """A vertical line at each transition within the logged time on every
    axes (gid "transition"), each job's name at the top of TOP, over the
    middle of its logged stretch, and every other job shaded."""
    lo = min(r.time[0] for r in runs)
    hi = max(r.time[-1] for r in runs)
    eps = 1e-9 * max(1.0, abs(hi))
    seen, drawn = set(), set()
    for k, run in enumerate(runs):
        trs = _transitions(run, subsystem)
        order = list(dict.fromkeys(t.get("subsystem") for t in trs))
        several = len(order) > 1
        if several and k == 0 and not top.get_title():
            top.set_title(" ", fontsize=8, pad=10 * len(order))  # room for a row of job names per subsystem
        color = "0.35" if len(runs) == 1 else f"C{k}"
        for i, t in enumerate(trs):
            key = (t.get("time"), t.get("to"), t.get("subsystem"))
            if key in seen:
                continue
            seen.add(key)
            x = float(t["time"])
            nxt = [u for u in trs[i + 1:] if u.get("subsystem") == t.get("subsystem")]
            end = min(float(nxt[0]["time"]) if nxt else hi, hi)
            a, b = max(x, lo), end
            inside = lo - eps <= x <= hi + eps and x not in drawn  # one line where subsystems switch at once
            drawn.add(x)
            for ax in axes:
                if inside:
                    ax.axvline(x, color=color, lw=0.8, ls=":", gid="transition", zorder=1)
                if k == 0 and i % 2 == 1 and b > a and not several:
                    ax.axvspan(a, b, color="0.93", zorder=0, gid="job-span")
            if t.get("to") != "done" and b > a:
                who = f"{t['subsystem']}: " if several else ""
                top.annotate(f"{who}{t.get('to')}", xy=((a + b) / 2, 1.0), xycoords=("data", "axes fraction"),
                             xytext=(0, 2 + 10 * order.index(t.get("subsystem"))), textcoords="offset points",
                             fontsize=8, color=color,
                             ha="center", va="bottom", gid="transition-label")
    for ax in axes:
        ax.set_xlim(lo, hi)


def _style(k: int, runs: int, ref: bool = False) -> dict:
    if runs == 1:
        return dict(color="black", ls="--", lw=1.0) if ref else dict(color="C0", lw=1.2)
    return dict(color=f"C{k}", ls="--", lw=0.9, alpha=0.7) if ref else dict(color=f"C{k}", lw=1.2)


def _name(run: Run, col_name: str, runs: int) -> str:
    return col_name if runs == 1 else f"{col_name} ({run.label})"


def _same(run: Run, g0: Group) -> Optional[Group]:
    for g in groups(run):
        if g.suffix == g0.suffix:
            return g
    return None


def _new_figure(**kw):
    """A Figure on the Agg canvas: no pyplot, no display, no global backend."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(layout="constrained", **kw)
    FigureCanvasAgg(fig)
    return fig


def default_figure(runs: Sequence[Run]):
    gs0 = groups(runs[0])
    rows = sum(len(g.joints()) + (1 if g.q_err else 0) for g in gs0)
    ncols = 2 if any(g.q and g.tau for g in gs0) else 1
    fig = _new_figure(figsize=(13 if ncols == 2 else 8, 1.0 + 2.1 * rows))
    grid = fig.add_gridspec(rows, ncols)
    row, first, allaxes = 0, None, []
    for g in gs0:
        top_row = row
        group_axes = []
        title = f" ({g.suffix})" if g.suffix else ""
        sources = {src for _, src in limits(runs[0], g).values()}
        one_source = sources.pop() if len(sources) == 1 and len(limits(runs[0], g)) == len(g.tau) else None
        for jkey, jname in g.joints():
            cols = []
            if g.q:
                cols.append("q")
            if g.tau:
                cols.append("tau")
            for ci, what in enumerate(cols):
                ax = fig.add_subplot(grid[row, ci], sharex=first)
                first = first or ax
                group_axes.append(ax)
                for k, run in enumerate(runs):
                    gr = _same(run, g)
                    if gr is None:
                        continue
                    if what == "q":
                        for role, ref in (("q", False), ("q_ref", True)):
                            for c in getattr(gr, role):
                                if _key(c) == jkey:
                                    ax.plot(run.time, c.values, label=_name(run, c.name, len(runs)),
                                            **_style(k, len(runs), ref))
                        unit = next((c.unit for c in g.q), None)
                        ax.set_ylabel(f"{jname}\n" + _ylabel("q", unit))
                    else:
                        for c in gr.tau:
                            if _key(c) == jkey:
                                ax.plot(run.time, c.values, label=_name(run, c.name, len(runs)),
                                        **_style(k, len(runs)))
                        unit = next((c.unit for c in g.tau), None)
                        ax.set_ylabel(f"{jname}\n" + _ylabel("tau", unit))
                if what == "tau":
                    _draw_limit(ax, runs[0], g, jkey, one_source)
                _legend(ax, runs)
                if row == top_row:
                    ax.set_title(("joint position: measured q, reference q_ref" if what == "q"
                                  else "joint torque tau, and its limit"
                                  + (f" ({one_source})" if one_source else "")) + title, fontsize=11, pad=16)
            row += 1
        if g.q_err:
            ax = fig.add_subplot(grid[row, :], sharex=first)
            first = first or ax
            group_axes.append(ax)
            for k, run in enumerate(runs):
                gr = _same(run, g)
                for c in (gr.q_err if gr else []):
                    ax.plot(run.time, c.values, label=_name(run, c.name, len(runs)), **_style(k, len(runs)))
            ax.set_ylabel(_ylabel("tracking error\n" + g.q_err[0].variable, g.q_err[0].unit))
            _legend(ax, runs)
            row += 1
        _mark_jobs(group_axes, runs, g.subsystem, group_axes[0])
        if ncols == 2 and len(group_axes) > 1 and g.q and g.tau:
            _mark_jobs([], runs, g.subsystem, group_axes[1])
        if g.q_err and len(group_axes) > 1:
            _mark_jobs([], runs, g.subsystem, group_axes[-1])
            group_axes[-1].set_title(" ", fontsize=8, pad=2)  # room for the job names above the panel
        allaxes += group_axes
    for ax in allaxes:
        ax.grid(True, lw=0.3, alpha=0.6)
        ax.tick_params(labelsize=9)
    for ax in fig.axes:
        ax.tick_params(labelbottom=False)
    bottom = [ax for ax in fig.axes if ax.get_subplotspec().is_last_row()]
    for ax in bottom:
        ax.tick_params(labelbottom=True)
        ax.set_xlabel("time [s]")
    _title(fig, runs)
    _run_legend(fig, runs)
    return fig


def _legend(ax, runs: Sequence[Run]) -> None:
    """The panel's lines by name; with several runs, the first run's lines
    stand for all (the figure's legend names the runs by colour)."""
    if len(runs) == 1:
        ax.legend(loc="best", fontsize=8, framealpha=0.85)
        return
    suffix = f" ({runs[0].label})"
    hs, ls = [], []
    for line in ax.lines:
        lab = line.get_label()
        if lab.startswith("_") or (line.get_gid() != "limit" and not lab.endswith(suffix)):
            continue
        hs.append(line)
        ls.append(lab[:-len(suffix)] if lab.endswith(suffix) else lab)
    ax.legend(hs, ls, loc="best", fontsize=8, framealpha=0.85)


def _run_legend(fig, runs: Sequence[Run]) -> None:
    if len(runs) < 2:
        return
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=f"C{k % 10}", lw=2) for k in range(len(runs))]
    fig.legend(handles, [r.label for r in runs], loc="outside lower center", ncols=min(len(runs), 4), fontsize=10,
               title="runs (colour); dashed: the reference")


def _draw_limit(ax, run: Run, g: Group, jkey, one_source: Optional[str] = None) -> None:
    lim = limits(run, g).get(jkey)
    if not lim:
        return
    value, source = lim
    lo, hi = ax.get_ylim()
    off = max(abs(lo), abs(hi)) < value / 3  # far off: keep the data readable, say where the limit is
    unit = _unit(g.tau[0].unit)
    ax.axhline(value, color="C3", ls="--", lw=1.0, gid="limit",
               label=f"limit ±{value:g} {unit}{' (off scale)' if off else ''}"
                     + ("" if one_source else f": {source}"))
    ax.axhline(-value, color="C3", ls="--", lw=1.0, gid="limit", label="_limit")
    if off:
        ax.set_ylim(lo, hi)
    else:
        ax.set_ylim(min(lo, -value * 1.08), max(hi, value * 1.08))


def variables_figure(runs: Sequence[Run], names: Sequence[str]):
    fig = _new_figure(figsize=(12, 1.0 + 2.3 * len(names)))
    first, axes = None, []
    for i, name in enumerate(names):
        ax = fig.add_subplot(len(names), 1, i + 1, sharex=first)
        first = first or ax
        axes.append(ax)
        unit = None
        for k, run in enumerate(runs):
            cols = _select(run, name)
            for j, c in enumerate(cols):
                unit = unit or c.unit
                style = dict(color=f"C{j % 10}", lw=1.2) if len(runs) == 1 else \
                    dict(color=f"C{k % 10}", lw=1.2, ls=("-", "--", ":", "-.")[j % 4])
                ax.plot(run.time, c.values, label=_name(run, c.name, len(runs)), **style)
        ax.set_ylabel(_ylabel(name, unit))
        ax.legend(loc="upper right", fontsize=8, framealpha=0.85, ncols=1 if len(ax.lines) < 6 else 2)
        ax.grid(True, lw=0.3, alpha=0.6)
        if i < len(names) - 1:
            ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel("time [s]")
    _mark_jobs(axes, runs, None, axes[0])
    _title(fig, runs)
    _run_legend(fig, runs)
    return fig


def _select(run: Run, name: str) -> list:
    if name in run.columns:
        return [run.columns[name]]
    return run.variables().get(name, [])


def _title(fig, runs: Sequence[Run]) -> None:
    app = runs[0].meta.get("application", "")
    what = runs[0].label if len(runs) == 1 else f"{len(runs)} runs overlaid"
    fig.suptitle(f"{app}: {what}" if app else what, fontsize=13)


# ---------------------------------------------------------------- the whole

def plot(paths: Sequence, variables: Sequence[str] = (), out=None):
    """Read the runs, draw them, save the figure to OUT (when given); returns
    (matplotlib Figure, [Finding]).  Raises PlotError on bad input."""
    if not paths:
        raise PlotError("no run log given (RUN.csv)")
    if out is not None and Path(out).suffix.lower() not in FORMATS:
        raise PlotError(f"cannot write {out}: the figure is written as .png, .svg or .pdf")
    runs = [load_run(p) for p in paths]
    _labels(runs)
    for name in variables:
        for run in runs:
            if not _select(run, name):
                from .diagnostics import did_you_mean
                known = sorted(set(run.variables()) | set(run.columns))
                m = did_you_mean(name, known)
                raise PlotError(f"{run.path} has no variable '{name}'" + (f"; did you mean {m}?" if m else "")
                                + f" (it logs: {', '.join(sorted(run.variables()))})")
    warnings = [f for run in runs for f in findings(run)]
    if variables:
        fig = variables_figure(runs, list(variables))
    elif groups(runs[0]):
        fig = default_figure(runs)
    else:
        fig = variables_figure(runs, list(runs[0].variables()))
    if out is not None:
        try:
            fig.savefig(out, dpi=90)
        except OSError as e:
            raise PlotError(f"cannot write {out}: {e.strerror or e}") from None
    return fig, warnings


def split_arguments(args: Sequence[str]) -> tuple:
    """`RUN.csv [VAR...] [RUN2.csv ...]`: the runs (arguments ending in .csv,
    or naming a file) and the variables (the others)."""
    runs, names = [], []
    for a in args:
        (runs if a.lower().endswith(".csv") or os.path.exists(a) or os.sep in a else names).append(a)
    return runs, names
