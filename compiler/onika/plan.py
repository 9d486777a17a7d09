"""Stage 5: a checked, complete Application -> the Plan of one program.

Every decision about the generated program is made here, and emission
(emit.py) only prints it:

- Tasks. Within a subsystem, a task of one job and a task of another are
  the same task when they have the same instance name and the same
  configuration (module, frequency, modifier values, connections): the
  robot interface of every job is one task, created once. Same-named tasks
  that differ get distinct names: TASK@JOB after the first job using them,
  TASK@SUBSYSTEM for a same-named task of another subsystem.
- The state variable table is the union of every job's variables; all jobs
  must agree on each one's element type and shape (E081). A symbolic length
  (such as NDOF) reserves MAX_LENGTH elements. Each variable's unit is its
  writer's port's, else that of the first port that gives one (W003 warns
  when they differ); each modifier's is its descriptor's.
- One init order for all tasks: the union of every job's const
  dependencies, ties broken by first appearance (E082 if the union has a
  cycle).
- Each subsystem's base tick is the least common multiple of the rates of
  all its tasks; its period is rounded to whole nanoseconds.
- Nested applications are expanded in place: their steps, with each gap
  filled by the object that follows the application icon.
- The program records the documents it was built from (the applications,
  jobs, module descriptors, the types files it uses and the files its path
  modifiers name), each once, sorted by its path relative to the
  application's folder, with the SHA-256 of its bytes, read here.
"""

from __future__ import annotations

import dataclasses
import errno
import hashlib
import heapq
import os
import stat
import sys
from dataclasses import dataclass
from fractions import Fraction
from typing import Optional

from .diagnostics import Note, Pos, Reporter
from .model import (OUTPUTS, Application, Job, Module, ModifierValue, ObjectValue, Shape, Step, Subsystem, Task)
from .rules.apps import external_writers, subsystem_jobs
from .rules.jobs import base_tick
from .rules.program import _config_key, _consts_across_jobs, _cycle, _jobs_in, _split, _transitions, _var_pos


def _rename_maps(sub: Subsystem) -> dict[str, dict[str, str]]:
    """job name -> its variables' renaming in this subsystem."""
    return {job.name: rn for job, rn in reversed(subsystem_jobs(sub))}

MAX_LENGTH = 32  # elements reserved for a symbolic length (NDOF <= 32), unless a port declares a capacity

C_TYPE = {"double": "ONK_F64", "float": "ONK_F32", "int32": "ONK_I32", "int64": "ONK_I64",
          "uint32": "ONK_U32", "bool": "ONK_BOOL"}
TYPE_SIZE = {"double": 8, "float": 4, "int32": 4, "int64": 8, "uint32": 4, "bool": 1}
C_DIR = {"in-const": "ONK_IN_CONST", "out-const": "ONK_OUT_CONST", "in-var": "ONK_IN_VAR",
         "out-var": "ONK_OUT_VAR", "in-both": "ONK_IN_BOTH", "out-both": "ONK_OUT_BOTH"}
C_ON_ERROR = {"fail": "ONK_ON_ERROR_FAIL", "clear": "ONK_ON_ERROR_CLEAR", "wait": "ONK_ON_ERROR_WAIT"}
C_OP = {None: "ONK_OP_TRUE", "==": "ONK_OP_EQ", "!=": "ONK_OP_NE", "<": "ONK_OP_LT", "<=": "ONK_OP_LE",
        ">": "ONK_OP_GT", ">=": "ONK_OP_GE"}


@dataclass(frozen=True)
class PVar:
    name: str
    type: str            # element type (model.ELEMENTS)
    offset: int          # bytes into the global table
    capacity: int        # elements reserved
    count: int           # fixed element count (capacity when symbolic)
    len_var: int         # index of the length variable, or -1
    shape: Shape
    unit: Optional[str] = None  # its writer's port's unit, else the first port's that has one


@dataclass(frozen=True)
class PModifier:
    name: str
    kind: str            # ONK_MOD_REAL, _INT, _BOOL, _STRING, _PATH
    count: int
    len_var: int
    default: tuple       # the values as written: one (for every element) or a list; () for none
    text: Optional[str]  # string default, or a path relative to the output folder
    min: float
    max: float
    origin: str          # "job", "default" or "object"
    unit: Optional[str] = None  # the descriptor's (an object type's for an object modifier)
    live: bool = False   # the module reads it in every Cycle: the operator may set it while the task is on


@dataclass(frozen=True)
class PTask:
    name: str            # unique in the program
    module: str
    subsystem: int
    ports: tuple[tuple[int, str, str], ...]  # (variable index, ONK_ direction, port name)
    modifiers: tuple[PModifier, ...]
    divisor: int         # 0 for aperiodic tasks
    frequency: Optional[float]
    event_var: int       # aperiodic: variable index of the event, else -1
    critical: bool
    jobs: tuple[str, ...]  # the jobs it belongs to (for comments)


@dataclass(frozen=True)
class PJob:
    name: str
    tasks: tuple[int, ...]         # program task indices, in the job's init order
    post_var: int
    post_writer: int               # task writing post_var: the condition waits for its first cycle in the job
    post_op: str
    post_value: float
    post_text: str
    timeout: float
    sinks: tuple[tuple[int, int], ...]  # (task index, modifier index)
    on_error: str                  # ONK_ON_ERROR_FAIL, _CLEAR or _WAIT
    # a compound post-condition (postcond.py): its terms, each (var, writer,
    # ONK_OP_, value, text), and its postfix program, each ("ONK_POST_TERM",
    # term) or ("ONK_POST_AND" | _OR | _NOT, 0); () for one comparison
    post_terms: tuple[tuple[int, int, str, float, str], ...] = ()
    post_ops: tuple[tuple[str, int], ...] = ()


@dataclass(frozen=True)
class PObject:
    name: str            # for messages: "TYPE at FILE:LINE"
    type: str
    values: tuple[float, ...]


@dataclass(frozen=True)
class PStep:
    job: int             # index into the subsystem's jobs
    object: int          # index into Plan.objects, or -1
    origin: str          # where the icon is: "tour.app.yaml:12" (through "patrol > visit" for nested ones)


@dataclass(frozen=True)
class PSubsystem:
    name: str
    tick_hz: Fraction
    tick_ns: int
    jobs: tuple[PJob, ...]
    steps: tuple[PStep, ...]
    service: bool                    # the application ends when the others are done


@dataclass(frozen=True)
class PSource:
    path: str            # relative to the application's folder, '/'-separated
    sha256: str          # hex digest of the file's bytes


@dataclass(frozen=True)
class Plan:
    name: str
    source: str                      # the application file, as given
    vars: tuple[PVar, ...]
    table_size: int
    tasks: tuple[PTask, ...]
    init_order: tuple[int, ...]
    subsystems: tuple[PSubsystem, ...]
    objects: tuple[PObject, ...]
    modules: tuple[Module, ...]      # every module used, sorted by name
    sources: tuple[PSource, ...] = ()  # the documents it was built from, sorted by path


class PlanError(Exception):
    """Raised after a diagnostic was reported: the plan cannot be made."""


def _flatten(app: Application, sub: Subsystem, rep: Reporter) -> list[tuple[Job, Optional[ObjectValue], Pos,
                                                                        tuple[str, ...], dict, Pos]]:
    """The (job, object, icon position, nesting, settings, top icon) sequence of a
    subsystem, with nested applications expanded, their gaps filled by the
    object after their icon, and the subsystem settings that apply (an
    outer application's win over an inner one's). One settings dict per
    expanded application, shared by its steps. The top icon is the icon of
    the subsystem itself that the step comes from (the application icon that
    holds it, for a nested one): where the user who composes this
    application makes a change. The nesting is walked with
    a stack of our own: it is as deep as the author made it (at most
    MAX_NESTING, and at most MAX_STEPS steps, checked with the application)."""
    out = []
    stack = [(iter(sub.steps), None, (), {(task, mv.modifier.name): mv for task, mv in sub.settings}, None)]
    while stack:
        steps, filler, via, settings, top = stack[-1]
        st = next(steps, None)
        if st is None:
            stack.pop()
            continue
        obj = st.object
        if st.kind == "job":
            if obj is None and st.job.object_type is not None:
                obj = filler  # a gap of a nested application, filled from outside
            out.append((st.job, obj, st.pos, via, settings, top or st.pos))
            continue
        nested = st.app
        if len(nested.subsystems) != 1:
            rep.error("E083", st.pos, f"application '{nested.name}' has {len(nested.subsystems)} subsystems; "
                      "using an application with parallel subsystems as an icon is not supported yet",
                      help="use an application with one subsystem here, or put the subsystems side by side")
            raise PlanError
        inner = {(task, mv.modifier.name): mv for task, mv in nested.subsystems[0].settings}
        inner.update(settings)
        stack.append((iter(nested.subsystems[0].steps), obj if obj is not None else filler, via + (nested.name,),
                      inner, top or st.pos))
    return out


def _with_settings(t: Task, settings: dict, rn: dict[str, str]) -> Task:
    """The task with the subsystem's settings applied to its modifiers and
    its variables renamed into the application's table."""
    mods = tuple(settings.get((t.name, mv.modifier.name), mv) for mv in t.modifiers)
    mods = tuple(dataclasses.replace(mv, modifier=dataclasses.replace(mv.modifier, shape=_rs(mv.modifier.shape, rn)))
                 if mv.modifier.shape.kind == "symbolic" else mv for mv in mods)
    ports = tuple((dataclasses.replace(p, shape=_rs(p.shape, rn)) if p.shape.kind == "symbolic" else p, rn.get(v, v))
                  for p, v in t.ports)  # only a symbolic shape changes (_rs)
    return dataclasses.replace(t, modifiers=mods, ports=ports)


def _rs(shape: Shape, rn: dict[str, str]) -> Shape:
    """A shape with its length variable renamed."""
    return dataclasses.replace(shape, symbol=rn.get(shape.symbol, shape.symbol)) if shape.kind == "symbolic" else shape


def _task_name(name: str, si: int, sub: str, job: str, taken: dict[str, int]) -> str:
    """A unique program-wide task name: the task's own name if free; else
    qualified by its subsystem (a same-named task of another subsystem), or by
    its job (a differently configured same-named task of this subsystem).
    taken: the names given so far, with their subsystems."""
    if name not in taken:
        return name
    for candidate in (f"{name}@{sub}" if taken[name] != si else f"{name}@{job}", f"{name}@{sub}.{job}"):
        if candidate not in taken:
            return candidate
    i = 2
    while f"{name}@{sub}.{job}.{i}" in taken:
        i += 1
    return f"{name}@{sub}.{job}.{i}"


def _modifier(mv: ModifierValue, var_index: dict[str, int], out_dir: str) -> PModifier:
    m = mv.modifier
    symbolic = m.shape.kind == "symbolic"
    count = MAX_LENGTH if symbolic else m.shape.length
    len_var = var_index[m.shape.symbol] if symbolic else -1
    if m.type in ("string", "path"):
        text = "" if mv.value is None else str(mv.value.data)
        if m.type == "path" and mv.path:
            text = os.path.relpath(mv.path, out_dir)
        return PModifier(m.name, "ONK_MOD_PATH" if m.type == "path" else "ONK_MOD_STRING", 1, -1, (), text,
                         0.0, 0.0, mv.origin, m.unit or None)
    kind = {"bool": "ONK_MOD_BOOL", "int32": "ONK_MOD_INT", "int64": "ONK_MOD_INT",
            "uint32": "ONK_MOD_INT"}.get(m.type, "ONK_MOD_REAL")
    if mv.value is None:  # an object fills it before the task is turned on
        default: tuple = ()
    else:
        data = mv.value.data if isinstance(mv.value.data, tuple) else (mv.value.data,)
        default = tuple(float(x) for x in data)
    lo = m.min if m.min is not None else (0.0 if m.type in ("bool", "uint32") else -sys.float_info.max)
    hi = m.max if m.max is not None else (1.0 if m.type == "bool" else sys.float_info.max)
    if m.type == "uint32":
        lo, hi = max(lo, 0.0), min(hi, 4294967295.0)
    elif m.type == "int32":
        lo, hi = max(lo, -2147483648.0), min(hi, 2147483647.0)
    return PModifier(m.name, kind, count, len_var, default, None, float(lo), float(hi), mv.origin, m.unit or None,
                     m.live)


def make_plan(app: Application, source: str, out_dir: str, rep: Reporter) -> Optional[Plan]:
    """The plan of a complete application, or None after reporting why not."""
    try:
        return _make_plan(app, source, out_dir, rep)
    except PlanError:
        return None


def check_program(app: Application, rep: Reporter) -> Optional[Plan]:
    """The program-level rules, for `onika check`: everything make_plan
    would refuse, but for the gaps (W001) and, in an application of one
    subsystem, the variables another subsystem must write (W002), since such
    an application can still be used as an icon. The plan it returns has no
    sources and no output folder; --explain-transitions prints from it."""
    try:
        return _make_plan(app, "", "", rep, check=True)
    except PlanError:
        return None


def _make_plan(app: Application, source: str, out_dir: str, rep: Reporter, check: bool = False) -> Plan:
    if app.gaps and not check:
        rep.error("E080", app.decl.pos, f"application '{app.name}' is incomplete ({len(app.gaps)} "
                  f"gap{'s' if len(app.gaps) != 1 else ''}), so it cannot be built",
                  notes=[Note(g.pos, f"gap: '{g.action}' needs a '{g.type}' object after it") for g in app.gaps],
                  help="add an object after each action that needs one, or use this application as an icon "
                       "in another application, followed by its object")
        raise PlanError
    sequences = [_flatten(app, s, rep) for s in app.subsystems]
    renames = [_rename_maps(s) for s in app.subsystems]
    for s, seq in zip(app.subsystems, sequences):
        seen: dict[str, tuple] = {}
        job_renames: dict[int, list] = {}  # id(job) -> its renamings in the subsystem, once each
        for j, m in subsystem_jobs(s):
            job_renames.setdefault(id(j), []).append(tuple(sorted(m.items())))
        keys: dict[int, tuple] = {}  # id(settings dict) -> its key: one per expanded application, not per step
        for job, _, pos, _, settings, top in seq:
            key = keys.get(id(settings))
            if key is None:
                key = keys[id(settings)] = (tuple(sorted((k, repr(v)) for k, v in settings.items())),)
            rn = tuple(sorted(job_renames.get(id(job), ())))
            if job.name in seen and seen[job.name][0] != (key, rn):
                rep.error("E085", top, f"job '{job.name}' is used in subsystem '{s.name}' with different settings "
                          "or renames in different places",
                          notes=([Note(pos, "the job's icon, inside this one")] if pos != top else [])
                                + [Note(seen[job.name][1], "first used here")],
                          help="one job has one configuration in a subsystem; copy the job under another name")
                raise PlanError
            seen.setdefault(job.name, ((key, rn), top))
    missing = external_writers(app)
    if missing and not (check and len(app.subsystems) == 1):
        sub, var, job, x = missing[0]
        rep.error("E092", sub.pos, f"subsystem '{sub.name}' reads '{var}' from another subsystem (external in job "
                  f"'{job.name}'), but no other subsystem of '{app.name}' writes it, so it cannot be built",
                  notes=[Note(x.readers[0].pos, f"read by task '{x.readers[0].task}'")] +
                        [Note(s.pos, f"subsystem '{s.name}' also reads '{v}'") for s, v, _, _ in missing[1:]],
                  help="add a subsystem whose jobs write it, or use this application inside one that does")
        raise PlanError

    # --- state variables: the union of every job's table ------------------
    seen_var: dict[str, tuple] = {}
    capacity: dict[str, int] = {}  # symbolic lengths: the largest capacity any port declares
    writer_unit: dict[str, str] = {}  # units: the first writer's that gives one ...
    port_unit: dict[str, str] = {}    # ... else the first port's that gives one
    first_icon: dict[tuple[int, str], Pos] = {}  # (subsystem, job) -> the icon that first runs it
    for si, seq in enumerate(sequences):
        for job, _, _, _, _, top in seq:
            first_icon.setdefault((si, job.name), top)
    for si, seq in enumerate(sequences):
        for job in _jobs_in(seq):  # a job's variables are the same at each of its steps
            rn = renames[si][job.name]
            for t in job.tasks:
                for p, var in t.ports:
                    var = rn.get(var, var)
                    capacity[var] = max(capacity.get(var, MAX_LENGTH), p.capacity or MAX_LENGTH)
                    if p.unit:
                        port_unit.setdefault(var, p.unit)
                        if p.mode in OUTPUTS:
                            writer_unit.setdefault(var, p.unit)
            for v0 in job.variables:
                v = dataclasses.replace(v0, name=rn.get(v0.name, v0.name), shape=_rs(v0.shape, rn))
                if v.name not in seen_var:
                    seen_var[v.name] = (v, job, v0, si)
                else:
                    first, fjob, f0, fsi = seen_var[v.name]
                    if (first.type, first.shape) != (v.type, v.shape):
                        rep.error("E081", first_icon[(si, job.name)], f"state variable '{v.name}' is {v.type} "
                                  f"{v.shape} in job '{job.name}' but {first.type} {first.shape} in job "
                                  f"'{fjob.name}'; one program has one table",
                                  notes=[Note(_var_pos(v0), f"'{v0.name}' is {v.type} {v.shape} here, in job "
                                                            f"'{job.name}'"),
                                         Note(_var_pos(f0), f"'{f0.name}' is {first.type} {first.shape} here, in job "
                                                            f"'{fjob.name}'"),
                                         Note(first_icon[(fsi, fjob.name)], f"job '{fjob.name}' is used here")],
                                  help="rename the variable in one of the jobs (or, in the application, with "
                                       "'rename:' on the subsystem)")
                        raise PlanError
    for sub, var, job, x in missing:   # check mode: another subsystem would write it, where this is an icon
        seen_var.setdefault(var, (dataclasses.replace(x, name=var), job, x, app.subsystems.index(sub)))
    names = sorted(seen_var)
    var_index = {n: i for i, n in enumerate(names)}
    pvars = []
    offset = 0
    for n in names:
        v = seen_var[n][0]
        size = TYPE_SIZE[v.type]
        offset = (offset + size - 1) // size * size
        cap = capacity.get(n, MAX_LENGTH) if v.shape.kind == "symbolic" else v.shape.length
        pvars.append(PVar(n, v.type, offset, cap, cap, var_index[v.shape.symbol] if v.shape.kind == "symbolic" else -1,
                          v.shape, writer_unit.get(n) or port_unit.get(n)))
        offset += cap * size
    table_size = (offset + 7) // 8 * 8 or 8

    # --- tasks: shared across a subsystem's jobs when configured alike --------
    errors_before = rep.error_count
    tasks: list[dict] = []
    taken_names: dict[str, int] = {}
    by_key: dict[tuple, int] = {}
    same_name: dict[tuple[int, str], int] = {}  # (subsystem, task name) -> its first program task
    objects: list[PObject] = []
    psubs = []
    for si, (sub, seq) in enumerate(zip(app.subsystems, sequences)):
        jobs: list[PJob] = []
        job_index: dict[str, int] = {}
        steps = []
        for job, obj, pos, via, settings, _ in seq:
            if job.name not in job_index:
                idx = []
                rn = renames[si][job.name]
                by_name: dict[str, Task] = {}  # job.task(name), without a search per task
                for jt in job.tasks:
                    by_name.setdefault(jt.name, jt)
                for tname in job.init_order:
                    t = _with_settings(by_name.get(tname), settings, rn)
                    key = (si, t.name, _config_key(t))
                    if key not in by_key:
                        other = same_name.get((si, t.name))
                        if other is not None:
                            _split(tasks[other], t, job, pos, rep)
                        name = _task_name(t.name, si, sub.name, job.name, taken_names)
                        same_name.setdefault((si, t.name), len(tasks))
                        taken_names[name] = si
                        by_key[key] = len(tasks)
                        tasks.append({"name": name, "task": t, "sub": si, "jobs": [], "first": len(tasks),
                                      "icon": pos, "job": job.name})
                    tasks[by_key[key]]["jobs"].append(job.name)
                    idx.append(by_key[key])
                task_of = {job.init_order[i]: idx[i] for i in range(len(idx))}
                sinks = []
                for tname, mname in job.object_slots:
                    t = by_name.get(tname)
                    mi = next(i for i, mv in enumerate(t.modifiers) if mv.modifier.name == mname)
                    sinks.append((task_of[tname], mi))
                c = job.until
                job_index[job.name] = len(jobs)

                def term(c):
                    if c.never:
                        return -1, -1, C_OP[None], 0.0, c.text
                    own = job.var(c.var)  # None when another subsystem writes it: nothing to wait for here
                    return (var_index[rn.get(c.var, c.var)], task_of[own.writer.task] if own is not None else -1,
                            C_OP[c.op], float(c.value) if c.value is not None else 0.0, c.text)

                pvar, writer, pop, pvalue, _ = term(c)
                terms = tuple(term(t) for t in c.terms)
                ops = tuple(("ONK_POST_TERM", x) if isinstance(x, int) else
                            ({"and": "ONK_POST_AND", "or": "ONK_POST_OR", "not": "ONK_POST_NOT"}[x], 0)
                            for x in c.rpn)
                jobs.append(PJob(job.name, tuple(idx), pvar, writer, pop, pvalue, c.text,
                                 job.timeout, tuple(sinks),
                                 C_ON_ERROR[job.decl.on_error], terms, ops))
            oi = -1
            if obj is not None:
                oi = len(objects)
                data = obj.value.data if isinstance(obj.value.data, tuple) else (obj.value.data,)
                objects.append(PObject(f"{obj.type.name} at {os.path.basename(obj.value.pos.file)}:{obj.value.pos.line}",
                                       obj.type.name, tuple(float(x) for x in data)))
            origin = f"{os.path.basename(pos.file)}:{pos.line}" + (f" (in {' > '.join(via)})" if via else "")
            steps.append(PStep(job_index[job.name], oi, origin))
        freqs = [(x["name"], x["task"].frequency, x["task"].pos) for x in tasks
                 if x["sub"] == si and x["task"].frequency is not None]
        tick = base_tick(freqs) if freqs else Fraction(1000)
        psubs.append((sub.name, tick, jobs, steps, sub.service))

    where = {(x["sub"], job, x["task"].name): i for i, x in enumerate(tasks) for job in x["jobs"]}
    if rep.error_count == errors_before:
        _transitions(app, sequences, where, tasks, rep)
    if rep.error_count != errors_before:
        raise PlanError

    # --- one init order: the union of every job's dependencies ---------------
    edges: dict[int, set[int]] = {i: set() for i in range(len(tasks))}
    why_edge: dict[tuple[int, int], tuple[str, str]] = {}  # (before, after) -> (job, why), the first
    for si, seq in enumerate(sequences):
        for job in _jobs_in(seq):
            for before, after, why in job.init_deps:
                a, b = where[(si, job.name, before)], where[(si, job.name, after)]
                edges[a].add(b)
                why_edge.setdefault((a, b), (job.name, why))
    # across subsystems: a const (or a length) read from another subsystem is given first
    givers = {}
    for i, x in enumerate(tasks):
        for p, var in x["task"].ports:
            if p.mode in ("out-const", "out-both"):
                givers.setdefault(var, i)
    for i, x in enumerate(tasks):
        for p, var in x["task"].ports:
            needs = [var] if p.mode in ("in-const", "in-both") else []
            needs += [p.shape.symbol] if p.shape.kind == "symbolic" else []
            for n in needs:
                g = givers.get(n)
                if g is not None and g != i and tasks[g]["sub"] != x["sub"]:
                    edges[g].add(i)
                    why_edge.setdefault((g, i), ("", f"'{n}' comes from subsystem "
                                                     f"'{app.subsystems[tasks[g]['sub']].name}'"))
    indeg = {i: 0 for i in edges}
    for a in edges:
        for b in edges[a]:
            indeg[b] += 1
    ready = [i for i in edges if indeg[i] == 0]
    heapq.heapify(ready)
    order = []
    while ready:
        i = heapq.heappop(ready)
        order.append(i)
        for b in sorted(edges[i]):
            indeg[b] -= 1
            if indeg[b] == 0:
                heapq.heappush(ready, b)
    if len(order) != len(tasks):
        stuck = {i for i in edges if indeg[i] > 0}
        cycle = _cycle(edges, stuck)
        steps = [(a, b) + why_edge[(a, b)] for a, b in zip(cycle, cycle[1:] + cycle[:1])]
        path = "; ".join(f"{tasks[a]['name']} before {tasks[b]['name']}" + (f" in job '{j}'" if j else "")
                         + f" ({why})" for a, b, j, why in steps)
        last_job = next((j for _, _, j, _ in reversed(steps) if j), None)
        at = next((first_icon[(tasks[b]["sub"], last_job)] for _, b, j, _ in reversed(steps) if j), app.decl.pos)
        rep.error("E082", at, f"the jobs of '{app.name}' need init orders that cannot all hold at once: {path}",
                  notes=[Note(first_icon[(tasks[b]["sub"], j)], f"job '{j}' needs {tasks[a]['name']} before "
                                                                 f"{tasks[b]['name']}")
                         for a, b, j, _ in steps if j],
                  help="every task of a subsystem is created at start-up in dynamic mode, so the consts of all "
                       "its jobs must admit one order; rename a task in one job so that it is a task of its own")
        raise PlanError
    _consts_across_jobs(app, sequences, renames, where, tasks, first_icon, order, rep)
    if rep.error_count != errors_before:
        raise PlanError

    # --- emit-ready rows ----------------------------------------------------------
    ptasks = []
    for x in tasks:
        t: Task = x["task"]
        m = t.module
        tick = psubs[x["sub"]][1]
        divisor = int(tick / Fraction(repr(float(t.frequency)))) if t.frequency is not None else 0
        ptasks.append(PTask(
            name=x["name"], module=m.name, subsystem=x["sub"],
            ports=tuple((var_index[v], C_DIR[p.mode], p.var) for p, v in t.ports),
            modifiers=tuple(_modifier(mv, var_index, out_dir) for mv in t.modifiers),
            divisor=divisor, frequency=t.frequency,
            event_var=var_index[dict((p.var, v) for p, v in t.ports)[m.event]] if m.timing == "aperiodic" else -1,
            critical=m.critical, jobs=tuple(dict.fromkeys(x["jobs"]))))
    subsystems = tuple(PSubsystem(n, tick, round(Fraction(10**9) / tick), tuple(jobs), tuple(steps), service)
                       for n, tick, jobs, steps, service in psubs)
    modules = {x["task"].module.name: x["task"].module for x in tasks}
    used_modules = tuple(modules[n] for n in sorted(modules))
    return Plan(name=app.name, source=source, vars=tuple(pvars), table_size=table_size, tasks=tuple(ptasks),
                init_order=tuple(order), subsystems=subsystems, objects=tuple(objects),
                modules=used_modules,
                sources=() if check else _sources(app, sequences, [x["task"] for x in tasks], used_modules, rep))


def _document(decl) -> str:
    """The file of an application or job declaration (absolute): its folder
    and the name it is found by."""
    return os.path.join(decl.dir, os.path.basename(decl.path))


def _sources(app: Application, sequences: list, tasks: list[Task], modules: tuple[Module, ...],
             rep: Reporter) -> tuple[PSource, ...]:
    """Every file the program is built from, once each, by its path relative
    to the application's folder (so that the C is the same in any clone),
    with the SHA-256 of its bytes."""
    files = [_document(app.decl)]
    pending = [app]
    walked = {id(app)}
    while pending:  # nested applications, however deep, each once however often used
        for sub in pending.pop().subsystems:
            for st in sub.steps:
                if st.app is not None and id(st.app) not in walked:
                    walked.add(id(st.app))
                    files.append(_document(st.app.decl))
                    pending.append(st.app)
    for seq in sequences:
        for job, obj, *_ in seq:
            files.append(_document(job.decl))
            if obj is not None and obj.type.file:
                files.append(obj.type.file)
    files += [os.path.join(m.dir, os.path.basename(m.path)) for m in modules]
    for t in tasks:  # with the subsystems' settings applied: the files this program uses
        for mv in t.modifiers:
            if mv.modifier.object_file:
                files.append(mv.modifier.object_file)
            if mv.modifier.type == "path" and mv.path:
                files.append(mv.path)
    out: dict[str, PSource] = {}
    for f in dict.fromkeys(os.path.normpath(f) for f in files):
        try:
            rel = os.path.relpath(f, app.decl.dir)
        except ValueError:  # another drive: no relative path
            rel = f
        rel = rel.replace(os.sep, "/")
        try:  # a regular file only, opened without blocking: a FIFO put there since the check is refused
            with os.fdopen(os.open(f, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)), "rb") as fh:
                if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                    raise OSError(errno.EINVAL, "not a regular file")
                digest = hashlib.sha256(fh.read()).hexdigest()
        except OSError as e:
            rep.error("E019", None, f"cannot read '{f}' to record it in the program: {e.strerror}",
                      help="the file was there when it was checked; build again")
            raise PlanError
        out[rel] = PSource(rel, digest)
    return tuple(out[k] for k in sorted(out))
