"""Rules for jobs (seed 3.4, 4.3.2, 4.3.3): tasks, modifiers, connections,
completeness, types, units, const ordering, objects, post-condition and rates.

check_job() runs them in order and returns the checked Job, or None when
any rule reported an error.
"""

from __future__ import annotations

import dataclasses
import heapq
import os
from fractions import Fraction
from typing import Callable, Optional

from ..diagnostics import Note, Pos, Reporter, suggest
from ..model import (GIVES_INITIAL, INPUTS, INTEGER_ELEMENTS, NEEDS_INITIAL, NUMERIC_ELEMENTS, OUTPUTS,
                     Endpoint, External, Job, JobDecl, Module, ModifierValue, StateVar, Task, TaskDecl, Value)
from .values import range_problem, type_problem

MAX_BASE_TICK_HZ = 10_000  # the common base tick must be at most this fast (period >= 100 us)

ModuleLookup = Callable[[str, Pos], Optional[Module]]
# A robot model, read at check time (check.py, robot_model.py): (file, format, where the setting is, the tip
# link, where the tip is set) -> the RobotModel, or None after reporting why the program would refuse it
# (E150-E159).
ModelLookup = Callable[..., Optional[object]]
TIP = "tip"  # a string modifier beside a 'format' one: the link the model's driven chain ends at (robot_model.py)


def tip_of(m: Module, given: dict) -> tuple[str, Optional[Pos]]:
    """The tip link a task of module m names (its string modifier 'tip'), and where: ("", None) for none."""
    mod = m.modifier(TIP)
    if mod is None or mod.type != "string":
        return "", None
    v = given.get(TIP, mod.default)
    return (str(v.data) if v is not None and v.data is not None else ""), (v.pos if v is not None else None)


def unique_task_names(job: JobDecl, rep: Reporter) -> None:
    """E040: instance names are unique in a job (seed 4.3.2: task names identify tasks)."""
    seen: dict[str, TaskDecl] = {}
    for t in job.tasks:
        if t.name in seen:
            rep.error("E040", t.pos, f"two tasks are named '{t.name}'",
                      notes=[Note(seen[t.name].pos, "the first is here")],
                      help="give each task its own instance name")
        else:
            seen[t.name] = t


def module_once(job: JobDecl, rep: Reporter) -> None:
    """E041: a module appears at most once in a job (seed 4.3.2: running a
    module twice concurrently is redundant)."""
    seen: dict[str, TaskDecl] = {}
    for t in job.tasks:
        if t.module in seen:
            rep.error("E041", t.module_pos, f"module '{t.module}' appears twice in job '{job.name}' "
                      f"(tasks '{seen[t.module].name}' and '{t.name}')",
                      notes=[Note(seen[t.module].module_pos, "it is first used here")],
                      help="use one task, and connect more readers to its outputs")
        else:
            seen[t.module] = t


def resolve_path(value: Value, base_dir: str, what: str, rep: Reporter) -> Optional[str]:
    """E019: a path modifier names a file that exists, relative to the document that gives it."""
    p = os.path.normpath(os.path.join(base_dir, str(value.data)))
    if not os.path.isfile(p):
        rep.error("E019", value.pos, f"{what}: no file '{value.data}' (looked for {p})",
                  help="a path is relative to the document that gives it; fix the name, or give it with --set at run time")
        return None
    return p


def value_fits(value: Value, mod, what: str, module: str, rep: Reporter) -> bool:
    """E016 a value of the wrong type or shape for the modifier, E017 one out
    of its range (for a value under a task's 'set:' or a subsystem's 'set:')."""
    why = type_problem(value, mod.type, mod.shape, broadcast=True)
    if why:
        rep.error("E016", value.pos, f"modifier '{what}': {why}")
        return False
    why = range_problem(value, mod.min, mod.max)
    if why:
        rep.error("E017", value.pos, f"modifier '{what}': {why}",
                  notes=[Note(mod.pos, f"the range is declared in module '{module}'")])
        return False
    return True


def modifier_settings(t: TaskDecl, m: Module, job_dir: str, rep: Reporter,
                      models: Optional[ModelLookup] = None) -> tuple[ModifierValue, ...]:
    """E014 unknown modifier, E016 wrong type or shape, E017 out of range,
    E018 a modifier without default that the job does not set."""
    given = {}
    for s in t.settings:
        mod = m.modifier(s.modifier)
        if mod is None:
            names = [x.name for x in m.modifiers]
            rep.error("E014", s.pos, f"module '{m.name}' has no modifier '{s.modifier}'{suggest(s.modifier, names)}",
                      help=f"the modifiers of '{m.name}' are: {', '.join(names) or '(none)'}")
            continue
        if not value_fits(s.value, mod, f"{t.name}.{s.modifier}", m.name, rep):
            continue
        given[s.modifier] = s.value
    out = []
    for mod in m.modifiers:
        if mod.name in given:
            v, base = given[mod.name], job_dir
            out.append(ModifierValue(mod, v, "job"))
        elif mod.object_type:
            out.append(ModifierValue(mod, None, "object"))
            continue
        elif mod.default is not None:
            v, base = mod.default, m.dir
            out.append(ModifierValue(mod, v, "default"))
        else:
            rep.error("E018", t.pos, f"task '{t.name}' does not set modifier '{mod.name}', which has no default",
                      notes=[Note(mod.pos, f"declared in module '{m.name}'")],
                      help=f"add 'set: {{{mod.name}: VALUE}}' to task '{t.name}'")
            continue
        if mod.type == "path":
            p = resolve_path(v, base, f"modifier '{t.name}.{mod.name}'", rep)
            tip, tip_pos = tip_of(m, given)
            model = models(p, mod.format, v.pos, tip, tip_pos) if p and mod.format and models else None
            out[-1] = dataclasses.replace(out[-1], path=p, model=model)
    return tuple(out)


def model_lengths(tasks, overrides: Optional[dict] = None) -> dict:
    """The symbolic lengths the robot models give at check time: {state
    variable: (count, the model's ModifierValue, task name)} for each port
    'from_model: joint_count' of a task whose model is known (a URDF; an
    MJCF model's count is MuJoCo's, at start-up). overrides: {(task,
    modifier): ModifierValue}, a subsystem's settings."""
    overrides = overrides or {}
    out = {}
    for t in tasks:
        for p, var in t.ports:
            if p.from_model != "joint_count":
                continue
            mv = next((overrides.get((t.name, x.modifier.name), x) for x in t.modifiers if x.modifier.format), None)
            model = mv.model if mv is not None else None
            if model is not None and model.ndof is not None:
                out[var] = (model.ndof, mv, t.name)
    return out


def length_problem(value: Value, symbol: str, lengths: dict, what: str, rep: Reporter,
                   broadcast: bool = True) -> bool:
    """E160: a list whose length is a symbolic length the robot model gives
    (NDOF) has that many values. True when it was reported."""
    if value is None or not isinstance(value.data, tuple) or symbol not in lengths:
        return False
    n, mv, task = lengths[symbol]
    if len(value.data) == n:
        return False
    names = ", ".join(mv.model.joint_names)
    rep.error("E160", value.pos, f"{what} has {len(value.data)} value{'s' if len(value.data) != 1 else ''}, but "
              f"{symbol} is {n}: the robot model '{mv.value.data}' of task '{task}' has {n} moving "
              f"joint{'s' if n != 1 else ''} ({names})",
              notes=[Note(mv.value.pos, f"the model of task '{task}' ({mv.model.path}) is given here")],
              help=f"give {n} values, one per joint in this order: {names}"
                   f"{'; or one value, for every joint' if broadcast else ''}")
    return True


def model_capacity(ends_by_var: dict[str, list[Endpoint]], lengths: dict, rep: Reporter) -> None:
    """E160: a variable sized by a length the model gives holds that many
    elements (its capacity: MAX_LENGTH, or the most a port on it declares);
    the program refuses a robot with more joints at start-up."""
    from ..plan import MAX_LENGTH
    for var in sorted(ends_by_var):
        ends = ends_by_var[var]
        sym = next((e.port.shape.symbol for e in ends if e.port.shape.kind == "symbolic"), None)
        if sym not in lengths:
            continue
        n, mv, task = lengths[sym]
        cap = max([MAX_LENGTH] + [e.port.capacity for e in ends if e.port.capacity])
        if n > cap:
            rep.error("E160", mv.value.pos, f"the robot model '{mv.value.data}' of task '{task}' has {n} moving "
                      f"joints, but state variable '{var}' (sized {sym}) holds at most {cap}",
                      help=f"a variable sized {sym} reserves {MAX_LENGTH} elements unless a port on it declares "
                           "a larger 'capacity'; use a robot with fewer joints, or declare one")
            return  # one report per model


def model_length_settings(tasks, lengths: dict, rep: Reporter, overrides: Optional[dict] = None,
                          only: Optional[set] = None) -> None:
    """E160 for the modifier values of these tasks (with a subsystem's
    overrides): a value sized by a length the model gives has that length.
    only: judge just these (task, modifier) pairs."""
    overrides = overrides or {}
    for t in tasks:
        for x in t.modifiers:
            mv = overrides.get((t.name, x.modifier.name), x)
            shape = mv.modifier.shape
            if shape.kind != "symbolic" or mv.value is None or (only is not None and (t.name, x.modifier.name)
                                                                  not in only):
                continue
            if not length_problem(mv.value, shape.symbol, lengths, f"modifier '{t.name}.{x.modifier.name}'", rep):
                start_pose_problem(t, mv, overrides, rep)


def start_pose_problem(t, mv, overrides: dict, rep: Reporter) -> None:
    """E162: a modifier 'from_model: start_pose' (robot_mujoco's q0) holds
    positions within the joint limits of the task's own robot model; all
    zero is the model's own pose, not judged (as the program does)."""
    if mv.modifier.from_model != "start_pose" or mv.value is None:
        return
    fmt = next((overrides.get((t.name, x.modifier.name), x) for x in t.modifiers if x.modifier.format), None)
    model = fmt.model if fmt is not None else None
    if model is None or not model.joints:
        return
    data = mv.value.data if isinstance(mv.value.data, tuple) else (mv.value.data,) * len(model.joints)
    if len(data) != len(model.joints) or not all(isinstance(v, (int, float)) for v in data) or \
            all(v == 0 for v in data):
        return
    bad = [(j, v) for j, v in zip(model.joints, data) if not j.lower <= v <= j.upper]
    if not bad:
        return
    unit = {"prismatic": "m"}
    what = "; ".join(f"{j.name} {v:g} {unit.get(j.type, 'rad')}, outside [{j.lower:g}, {j.upper:g}]" for j, v in bad)
    rep.error("E162", mv.value.pos, f"modifier '{t.name}.{mv.modifier.name}' is a start pose outside the joint limits "
              f"of the robot model '{fmt.value.data}': {what}",
              notes=[Note(fmt.value.pos, f"the model of task '{t.name}' ({model.path}) is given here")],
              help="give each joint a position within its limits (the program refuses this pose at start-up), "
                   "or all zeros for the model's own initial pose")


def renames(t: TaskDecl, m: Module, rep: Reporter) -> dict[str, str]:
    """E015: a rename names a port of the module. E032: two ports of one
    task may not end up on the same state variable."""
    out = {}
    for r in t.renames:
        if m.port(r.port) is None:
            vars_ = [p.var for p in m.ports]
            rep.error("E015", r.pos, f"module '{m.name}' has no port '{r.port}' to rename{suggest(r.port, vars_)}",
                      help=f"the ports of '{m.name}' are: {', '.join(vars_)}")
        else:
            out[r.port] = r.var
    seen: dict[str, str] = {}
    for p in m.ports:
        v = out.get(p.var, p.var)
        if v in seen:
            pos = next((r.var_pos for r in t.renames if r.var == v), t.pos)
            rep.error("E032", pos, f"task '{t.name}' connects two of its ports ('{seen[v]}' and '{p.var}') "
                      f"to state variable '{v}'",
                      help="a task cannot talk to itself through the table; rename one of the ports to another variable")
        else:
            seen[v] = p.var
    return out


def task_frequency(t: TaskDecl, m: Module, rep: Reporter) -> Optional[float]:
    """E052: a frequency is given only for periodic tasks."""
    if m.timing == "aperiodic":
        if t.frequency is not None:
            rep.error("E052", t.frequency_pos or t.pos, f"task '{t.name}' is aperiodic (module '{m.name}') "
                      "and cannot have a frequency", help="remove 'frequency'; the task is woken by its event")
        return None
    return t.frequency if t.frequency is not None else m.frequency


def _endpoint(t: TaskDecl, port, renamed: dict) -> Endpoint:
    pos = next((r.var_pos for r in t.renames if r.port == port.var), t.pos)
    return Endpoint(t.name, port, pos)


def _describe(e: Endpoint) -> str:
    return f"task '{e.task}' ({e.port.mode} {e.port.var})"


def single_writer(var: str, writers: list[Endpoint], rep: Reporter) -> None:
    """E030: no output may share a state variable with another output (seed 4.3.2)."""
    for w in writers[1:]:
        rep.error("E030", w.pos, f"state variable '{var}' has two writers: {_describe(writers[0])} and {_describe(w)}",
                  notes=[Note(writers[0].pos, f"the first writer is {_describe(writers[0])}")],
                  help="each state variable has exactly one writer: sum the values in one task "
                       "(a summer module), or rename one of the outputs")


def initial_values(var: str, writer: Endpoint, readers: list[Endpoint], rep: Reporter) -> None:
    """E031: an in-const or in-both input reads a value at Init, so it cannot
    take it from an out-var, which writes nothing until its first Cycle."""
    if writer.port.mode != "out-var":
        return
    for r in readers:
        if r.port.mode in NEEDS_INITIAL:
            rep.error("E031", r.pos, f"{_describe(r)} needs an initial value, but '{var}' is written by "
                      f"{_describe(writer)}, which gives none",
                      notes=[Note(writer.pos, f"the writer is {_describe(writer)}")],
                      help="make the writer out-const or out-both, or the reader in-var")


def connected(var: str, readers: list[Endpoint], written: list[str], rep: Reporter) -> None:
    """E033: every input is connected: some task in the job writes its state variable (seed 4.3.3)."""
    first = readers[0]
    others = [Note(r.pos, f"also read by {_describe(r)}") for r in readers[1:]]
    rep.error("E033", first.pos, f"input '{var}' of task '{first.task}' is not connected: "
              f"no task in the job writes state variable '{var}'{suggest(var, written)}",
              notes=others, help="add a task whose module writes it, or rename the port to a variable that is written")


def agree(var: str, ends: list[Endpoint], rep: Reporter) -> bool:
    """E034/E035: all ports on one state variable agree in element type and
    shape. True when they do."""
    ref = ends[0]
    ok = True
    for e in ends[1:]:
        ok = ok and (e.port.type, e.port.shape) == (ref.port.type, ref.port.shape)  # else reported below
        if e.port.type != ref.port.type:
            rep.error("E034", e.pos, f"state variable '{var}' is {e.port.type} for {_describe(e)} "
                      f"but {ref.port.type} for {_describe(ref)}",
                      notes=[Note(ref.pos, f"{_describe(ref)} has it as {ref.port.type}")],
                      help="connect ports of the same element type, or rename one to another variable")
        elif e.port.shape != ref.port.shape:
            rep.error("E035", e.pos, f"state variable '{var}' has shape {e.port.shape} for {_describe(e)} "
                      f"but {ref.port.shape} for {_describe(ref)}",
                      notes=[Note(ref.pos, f"{_describe(ref)} has shape {ref.port.shape}")],
                      help="connect ports of the same shape, or rename one to another variable")
    return ok


def units_agree(var: str, ends: list[Endpoint], rep: Reporter) -> None:
    """W003: the ports on one state variable that give a unit give the same
    one (the writer's, when it gives one). Ports without a unit agree with
    any. A warning: units are for people, and nothing is converted."""
    with_unit = [e for e in ends if e.port.unit]
    if not with_unit:
        return
    ref = with_unit[0]
    for e in with_unit[1:]:
        if e.port.unit != ref.port.unit:
            rep.warning("W003", e.pos, f"state variable '{var}' is in {e.port.unit} for {_describe(e)} "
                        f"but in {ref.port.unit} for {_describe(ref)}",
                        notes=[Note(ref.pos, f"{_describe(ref)} has it in {ref.port.unit}")],
                        help="connect ports of the same unit (a task between them can convert), or rename one "
                             "to another variable; if both are one unit spelled two ways, spell it alike")


def external_variables(job: JobDecl, ends_by_var: dict[str, list[Endpoint]], rep: Reporter) -> None:
    """E037: a job's external variables (written by another subsystem) are
    read by some task of the job and written by none."""
    for name, pos in job.external:
        ends = ends_by_var.get(name, [])
        writers = [e for e in ends if e.port.mode in OUTPUTS]
        if writers:
            rep.error("E037", pos, f"'{name}' is external (written by another subsystem), but {_describe(writers[0])} "
                      "writes it in this job", notes=[Note(writers[0].pos, "written here")],
                      help="remove it from 'external', or rename the output")
        elif not ends:
            rep.error("E037", pos, f"'{name}' is external, but no task of job '{job.name}' reads it"
                      f"{suggest(name, ends_by_var)}", help="remove it from 'external'")


def symbolic_lengths(ends_by_var: dict[str, list[Endpoint]], writer_of: dict[str, Endpoint], rep: Reporter,
                     external: frozenset = frozenset()) -> None:
    """E036: a symbolic length names a scalar integer out-const that the job
    provides (or an external variable, which another subsystem provides)."""
    for var, ends in ends_by_var.items():
        for e in ends:
            s = e.port.shape
            if s.kind != "symbolic" or s.symbol in external:
                continue
            w = writer_of.get(s.symbol)
            if w is None:
                rep.error("E036", e.pos, f"the length of '{var}' for {_describe(e)} is '{s.symbol}', "
                          f"but no task in the job provides '{s.symbol}'",
                          help=f"add a task with an out-const port '{s.symbol}' (usually the robot interface)")
            elif w.port.mode != "out-const" or w.port.type not in INTEGER_ELEMENTS or w.port.shape.kind != "scalar":
                rep.error("E036", e.pos, f"the length of '{var}' is '{s.symbol}', which must be a scalar integer "
                          f"out-const, but {_describe(w)} writes it as {w.port.mode} {w.port.type} {w.port.shape}",
                          notes=[Note(w.pos, f"'{s.symbol}' is written here")])
            break  # one report per variable and length


def init_order(job: JobDecl, ends_by_var: dict[str, list[Endpoint]], writer_of: dict[str, Endpoint],
               rep: Reporter) -> tuple[Optional[tuple[str, ...]], tuple]:
    """E042: tasks that give initial values (out-const, out-both) initialize
    before the tasks that read them at Init (in-const, in-both), and before
    tasks whose ports take their length from them. The order is the
    declaration order where the consts leave a choice; a cycle is an error."""
    index = {t.name: i for i, t in enumerate(job.tasks)}
    edges: dict[str, dict[str, str]] = {t.name: {} for t in job.tasks}  # before -> {after: why}
    for var, ends in ends_by_var.items():
        w = writer_of.get(var)
        if w is None or w.port.mode not in GIVES_INITIAL:
            continue
        for r in ends:
            if r.task != w.task and r.port.mode in NEEDS_INITIAL:
                edges[w.task].setdefault(r.task, f"'{r.task}' reads {var} at Init")
    for var, ends in ends_by_var.items():
        for e in ends:
            if e.port.shape.kind == "symbolic":
                w = writer_of.get(e.port.shape.symbol)
                if w is not None and w.task != e.task:
                    edges[w.task].setdefault(e.task, f"'{e.task}' sizes {var} by {e.port.shape.symbol}")
    indeg = {t: 0 for t in edges}
    for a in edges:
        for b in edges[a]:
            indeg[b] += 1
    ready = [(index[t], t) for t, d in indeg.items() if d == 0]
    heapq.heapify(ready)
    order = []
    while ready:
        _, t = heapq.heappop(ready)
        order.append(t)
        for b in sorted(edges[t], key=index.get):
            indeg[b] -= 1
            if indeg[b] == 0:
                heapq.heappush(ready, (index[b], b))
    deps = tuple((a, b, why) for a in sorted(edges, key=index.get) for b, why in sorted(edges[a].items(), key=lambda x: index[x[0]]))
    if len(order) == len(edges):
        return tuple(order), deps
    cycle = _find_cycle({a: sorted(bs, key=index.get) for a, bs in edges.items() if indeg[a] > 0},
                        sorted((t for t in edges if indeg[t] > 0), key=index.get))
    pos = {t.name: t.pos for t in job.tasks}
    chain = " -> ".join(cycle + [cycle[0]])
    notes = [Note(pos[b], f"'{a}' must initialize before '{b}': {edges[a][b]}")
             for a, b in zip(cycle, cycle[1:] + [cycle[0]])]
    rep.error("E042", pos[cycle[0]], f"the tasks' consts form a cycle, so no task can initialize first: {chain}",
              notes=notes, help="break the cycle: make one of these inputs an in-var, which needs no initial value")
    return None, deps


def _find_cycle(edges: dict[str, list[str]], start_candidates: list[str]) -> list[str]:
    """A cycle in a graph where every remaining node has an incoming edge."""
    node = start_candidates[0]
    path: list[str] = []
    seen: dict[str, int] = {}
    while node not in seen:
        seen[node] = len(path)
        path.append(node)
        node = next(b for b in edges[node] if b in edges)
    return path[seen[node]:]


def one_object_type(job: JobDecl, tasks: list[Task], rep: Reporter) -> tuple[Optional[str], tuple]:
    """E060: a job needs objects of at most one type: it is an action, or an
    action requiring an object of exactly one type (seed 4.3.3)."""
    slots = [(t, mv.modifier) for t in tasks for mv in t.modifiers if mv.origin == "object"]
    types = sorted({m.object_type for _, m in slots})
    if len(types) > 1:
        rep.error("E060", job.pos, f"job '{job.name}' needs objects of {len(types)} types ({', '.join(types)}); "
                  "an action can require only one object",
                  notes=[Note(t.pos, f"task '{t.name}' needs a '{m.object_type}' for modifier '{m.name}'") for t, m in slots],
                  help="set all but one of these modifiers in the job ('set:'), or split the job")
        return None, ()
    return (types[0] if types else None), tuple((t.name, m.name) for t, m in slots)


def post_condition(job: JobDecl, variables: dict, rep: Reporter) -> bool:
    """E071: each term of the post-condition names a state variable of the
    job. E072: a bare name is a scalar bool; a comparison is on a scalar
    number (bools compare only with == or != and true or false)."""
    if job.until.never:
        return True
    ok = True
    for c in job.until.all_terms():
        ok &= _post_term(job, c, variables, rep)
    return ok


def _post_term(job: JobDecl, c, variables: dict, rep: Reporter) -> bool:
    v = variables.get(c.var)
    if v is None:
        rep.error("E071", c.pos, f"post-condition names '{c.var}', which is not a state variable of job '{job.name}'"
                  f"{suggest(c.var, variables)}",
                  help="name a variable that a task of this job writes")
        return False
    first = v.writer if isinstance(v, StateVar) else v.readers[0]
    where = Note(first.pos, f"'{c.var}' is {'written' if isinstance(v, StateVar) else 'read'} by "
                            f"{_describe(first)} as {v.type} {v.shape}")
    if v.shape.kind != "scalar":
        rep.error("E072", c.pos, f"post-condition variable '{c.var}' has shape {v.shape}; it must be a scalar",
                  notes=[where])
        return False
    if c.op is None:
        if v.type != "bool":
            rep.error("E072", c.pos, f"post-condition '{c.text}' needs a bool, but '{c.var}' is {v.type}",
                      notes=[where], help=f"compare it with a number, for example 'until: {c.var} < 0.01'")
            return False
    elif v.type == "bool":
        if c.op not in ("==", "!=") or not isinstance(c.value, bool):
            rep.error("E072", c.pos, f"'{c.var}' is a bool; compare it only with == or != and true or false",
                      notes=[where])
            return False
    elif isinstance(c.value, bool):
        rep.error("E072", c.pos, f"'{c.var}' is {v.type}; compare it with a number, not {str(c.value).lower()}",
                  notes=[where])
        return False
    return True


def base_tick(freqs: list[tuple[str, float, Pos]]) -> Fraction:
    """The common base tick: the least common multiple of the rates (as
    exact decimals). Every task then runs every (tick / its rate) ticks."""
    tick = Fraction(0)
    exact: dict[str, Fraction] = {}  # most tasks share a few rates: read each once
    for _, f, _ in freqs:
        text = repr(float(f))
        q = exact.get(text)
        if q is None:
            q = exact[text] = Fraction(text)
        if tick == 0:
            tick = q
        elif q != tick or tick < 0:  # the multiple of a positive rate and itself is the rate
            tick = Fraction(_lcm(tick.numerator * q.denominator, q.numerator * tick.denominator),
                            tick.denominator * q.denominator)
    return tick


def _lcm(a: int, b: int) -> int:
    from math import gcd
    return a // gcd(a, b) * b


def rates(where: str, pos: Pos, freqs: list[tuple[str, float, Pos]], rep: Reporter) -> Optional[Fraction]:
    """E051: the rates admit a common base tick no faster than MAX_BASE_TICK_HZ."""
    if not freqs:
        return Fraction(0)
    tick = base_tick(freqs)
    if tick > MAX_BASE_TICK_HZ:
        rep.error("E051", pos, f"the rates of {where} have no common base tick at or below {MAX_BASE_TICK_HZ} Hz "
                  f"(their least common multiple is {float(tick):.6g} Hz)",
                  notes=[Note(p, f"task '{n}' runs at {f:g} Hz") for n, f, p in freqs],
                  help="choose rates that divide a common rate, for example 1000, 500, 250 and 100 Hz")
        return None
    return tick


def check_job(job: JobDecl, lookup: ModuleLookup, rep: Reporter,
              models: Optional[ModelLookup] = None) -> Optional[Job]:
    before = rep.error_count
    unique_task_names(job, rep)
    module_once(job, rep)
    tasks: list[Task] = []
    decls: list[tuple[TaskDecl, Module, dict]] = []
    freqs = []
    broken = False
    for t in job.tasks:
        m = lookup(t.module, t.module_pos)
        if m is None:
            broken = True
            continue
        mods = modifier_settings(t, m, job.dir, rep, models)
        ren = renames(t, m, rep)
        f = task_frequency(t, m, rep)
        if f is not None:
            freqs.append((t.name, f, t.frequency_pos or t.pos))
        tasks.append(Task(t.name, m, f, mods, tuple((p, ren.get(p.var, p.var)) for p in m.ports), t.pos))
        decls.append((t, m, ren))
    if broken:
        return None  # connections cannot be judged without every module

    external = [n for n, _ in job.external]
    ends_by_var: dict[str, list[Endpoint]] = {}
    for t, m, ren in decls:
        for p in m.ports:
            ends_by_var.setdefault(ren.get(p.var, p.var), []).append(_endpoint(t, p, ren))
    writer_of: dict[str, Endpoint] = {}
    written = [v for v, es in ends_by_var.items() if any(e.port.mode in OUTPUTS for e in es)]
    for var in sorted(ends_by_var):
        ends = ends_by_var[var]
        writers = [e for e in ends if e.port.mode in OUTPUTS]
        readers = [e for e in ends if e.port.mode in INPUTS]
        if writers:
            writer_of[var] = writers[0]
            single_writer(var, writers, rep)
            initial_values(var, writers[0], readers, rep)
        elif readers and var not in external:
            connected(var, readers, written, rep)
        if agree(var, writers + readers, rep):
            units_agree(var, writers + readers, rep)
    external_variables(job, ends_by_var, rep)
    symbolic_lengths(ends_by_var, writer_of, rep, frozenset(external))
    lengths = model_lengths(tasks)
    model_length_settings(tasks, lengths, rep)
    model_capacity(ends_by_var, lengths, rep)
    order, deps = init_order(job, ends_by_var, writer_of, rep)
    obj_type, slots = one_object_type(job, tasks, rep)
    variables = {v: StateVar(v, w.port.type, w.port.shape, w,
                             tuple(e for e in ends_by_var[v] if e.port.mode in INPUTS))
                 for v, w in sorted(writer_of.items())}
    externals = tuple(External(n, ends_by_var[n][0].port.type, ends_by_var[n][0].port.shape, tuple(ends_by_var[n]))
                      for n in sorted(external) if ends_by_var.get(n) and n not in writer_of)
    if job.until is not None:
        post_condition(job, {**{x.name: x for x in externals}, **variables}, rep)
    tick = rates(f"job '{job.name}'", job.pos, freqs, rep)
    if rep.error_count > before or order is None or tick is None or job.until is None:
        return None
    return Job(decl=job, name=job.name, tasks=tuple(tasks), variables=tuple(variables.values()),
               init_order=order, init_deps=deps, object_type=obj_type, object_slots=slots, until=job.until,
               timeout=job.timeout, base_tick=tick, external=externals)
