"""Rules for applications (seed 3.1, 4.4): icon sequences, objects, gaps,
nested applications and subsystem rates.

check_app() returns the checked Application (which may have gaps: an
incomplete application is a valid document), or None on any error.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Callable, Optional

from ..diagnostics import Note, Pos, Reporter, suggest
from ..model import (AppDecl, Application, Gap, IconDecl, Job, ModifierValue, ObjectType, ObjectValue, Step,
                     Subsystem, SubsystemDecl)
from .jobs import TIP, length_problem, model_length_settings, model_lengths, rates, resolve_path, value_fits
from .values import range_problem, type_problem

JobLookup = Callable[[str, Pos], Optional[Job]]
TypeLookup = Callable[[str, Pos], Optional[ObjectType]]
AppLookup = Callable[[str, Pos], Optional[Application]]  # a nested application, already checked (check.py)

MAX_NESTING = 64     # applications in one chain of nested applications, the outer one included (E120)
MAX_STEPS = 100_000  # steps of an application once its nested applications are expanded (E121)


BUILD_FOLDERS = ("include", "obj")  # onika build's own folders in the output folder, beside the program APP


def build_name(app: AppDecl, rep: Reporter) -> None:
    """E133: an application's name is its program's file name in the output
    folder, so it is not the name of a folder the build makes there (in any
    case, for file systems that ignore it)."""
    if app.name.lower() in BUILD_FOLDERS:
        rep.error("E133", app.pos, f"an application cannot be named '{app.name}': its program would be "
                  f"DIR/{app.name}, where onika build keeps its {app.name.lower()}/ folder",
                  help=f"rename the application (and its file); the names {' and '.join(BUILD_FOLDERS)} are taken")


def unique_subsystems(app: AppDecl, rep: Reporter) -> None:
    """E068: subsystem names are unique in an application."""
    seen = {}
    for s in app.subsystems:
        if s.name in seen:
            rep.error("E068", s.pos, f"two subsystems of '{app.name}' are named '{s.name}'",
                      notes=[Note(seen[s.name], "the first is here")])
        else:
            seen[s.name] = s.pos


def object_value(icon: IconDecl, t: ObjectType, rep: Reporter) -> bool:
    """E063: an object's value has its type's element, shape and range."""
    why = type_problem(icon.value, t.element, t.shape, broadcast=False) or range_problem(icon.value, t.min, t.max)
    if why:
        rep.error("E063", icon.value.pos, f"value of '{t.name}' object: {why}",
                  notes=[Note(t.pos, f"type '{t.name}' is {t.element} {t.shape}"
                                     f"{f' in [{t.min!r}, {t.max!r}]' if t.min is not None or t.max is not None else ''}")])
        return False
    return True


def misplaced_object(icon: IconDecl, prev: Optional[IconDecl], rep: Reporter) -> None:
    """E061: an object follows an action that requires an object, and nothing else."""
    if prev is None:
        rep.error("E061", icon.pos, f"'{icon.name}' object starts the subsystem; an object must follow "
                  "the action that requires it", help="move the object after its job")
    elif prev.kind == "object":
        rep.error("E061", icon.pos, f"a second object ('{icon.name}') follows the same action; "
                  "an action requiring an object takes exactly one",
                  notes=[Note(prev.pos, "the first object is here")], help="remove one of the two objects")
    else:
        rep.error("E061", icon.pos, f"'{icon.name}' object follows {prev.kind} '{prev.name}', which requires no object",
                  notes=[Note(prev.pos, f"{prev.kind} '{prev.name}' is an action without an object")],
                  help="remove the object, or put it after the action that needs it")


def wrong_object(icon: IconDecl, action: IconDecl, want: str, rep: Reporter) -> None:
    """E062: the object after an action requiring an object is of that type."""
    rep.error("E062", icon.pos, f"{action.kind} '{action.name}' requires a '{want}' object, not a '{icon.name}'",
              notes=[Note(action.pos, f"{action.kind} '{action.name}' requires a '{want}'")],
              help=f"give a '{want}' object here")


def mixed_gaps(icon: IconDecl, sub: Application, rep: Reporter) -> None:
    """E064: an incomplete application can be used as an icon only if all of
    its gaps are of one type (seed 4.4.2); it then requires one object of that type."""
    rep.error("E064", icon.pos, f"application '{icon.name}' has gaps of {len(sub.gap_types)} types "
              f"({', '.join(sub.gap_types)}), so it cannot be used as an icon",
              notes=[Note(g.pos, f"gap: needs a '{g.type}'") for g in sub.gaps],
              help="fill the gaps in that application until the remaining ones are all of one type")


def _compose(outer: dict[str, str], inner: dict[str, str]) -> dict[str, str]:
    """The renaming of a nested subsystem's `inner` renames seen from the
    subsystem around it, whose renames are `outer`: inner's apply first."""
    out = {k: outer.get(v, v) for k, v in inner.items()}
    for k, v in outer.items():
        out.setdefault(k, v)
    return out


def _distinct_jobs(steps) -> list[Job]:
    """Every job these steps may run, nested applications included, once
    each, in the order they are first met. A nested application's jobs come
    from its subsystems' lists (made when it was checked), once per
    application however often it is used: no walk grows with the expansion."""
    out: list[Job] = []
    seen: set = set()
    apps_seen: set = set()
    for st in steps:
        if st.job is not None:
            found = (st.job,)
        elif st.app is not None and id(st.app) not in apps_seen:
            apps_seen.add(id(st.app))
            found = tuple(j for s in st.app.subsystems for j, _ in subsystem_jobs(s))
        else:
            continue
        for j in found:
            if id(j) not in seen:
                seen.add(id(j))
                out.append(j)
    return out


def _job_renames(steps, renames) -> tuple[tuple[Job, dict[str, str]], ...]:
    """subsystem_jobs for a subsystem of these steps and renames: each
    (job, renaming) once, in the order first met."""
    base = dict(renames)
    out: list = []
    seen: set = set()
    apps_seen: set = set()
    for st in steps:
        if st.job is not None:
            found = ((st.job, base),)
        elif st.app is not None and id(st.app) not in apps_seen:
            apps_seen.add(id(st.app))  # the same renames wherever it is used in this subsystem
            found = tuple((j, _compose(base, r)) for s in st.app.subsystems for j, r in subsystem_jobs(s))
        else:
            continue
        for j, rn in found:
            key = (id(j), tuple(sorted(rn.items())))
            if key not in seen:
                seen.add(key)
                out.append((j, rn))
    return tuple(out)


def subsystem_settings(sub, app: AppDecl, jobs: list[Job], rep: Reporter, models=None) -> tuple:
    """E067: a subsystem's 'set: {TASK.MODIFIER: VALUE}' names a task of one
    of its jobs and one of that task's modifiers (E014), with a value of the
    modifier's type and range (E016, E017); an object's modifier is filled
    by its object, not set (E016). The value overrides the modifier in every
    job of the subsystem."""
    out = []
    for s in sub.settings:
        task, mod_name = s.modifier.split(".", 1)
        found = [(j, t) for j in jobs for t in j.tasks if t.name == task]
        if not found:
            names = sorted({t.name for j in jobs for t in j.tasks})
            rep.error("E067", s.pos, f"no job of subsystem '{sub.name}' has a task named '{task}'"
                      f"{suggest(task, names)}", help=f"the tasks of its jobs are: {', '.join(names)}")
            continue
        job, t = found[0]
        mv = next((m for m in t.modifiers if m.modifier.name == mod_name), None)
        if mv is None:
            names = [m.modifier.name for m in t.modifiers]
            rep.error("E014", s.pos, f"task '{task}' (module '{t.module.name}') has no modifier '{mod_name}'"
                      f"{suggest(mod_name, names)}", help=f"its modifiers are: {', '.join(names)}")
            continue
        m = mv.modifier
        if m.object_type:
            rep.error("E016", s.value.pos, f"modifier '{s.modifier}' is filled by a '{m.object_type}' object; "
                      "give the object after the job instead")
            continue
        if not value_fits(s.value, m, s.modifier, t.module.name, rep):
            continue
        path = model = None
        if m.type == "path":
            path = resolve_path(s.value, app.dir, f"modifier '{s.modifier}'", rep)
            if path is None:
                continue
            if m.format and models is not None:
                tip, tip_pos = _subsystem_tip(sub, task, t)
                model = models(path, m.format, s.value.pos, tip, tip_pos)
        out.append((task, ModifierValue(m, s.value, "application", path, model)))
    return tuple(out)


def _subsystem_tip(sub, task: str, t) -> tuple:
    """The tip of task t (its modifier 'tip') with the subsystem's settings applied, and where it is set."""
    for s in sub.settings:
        if s.modifier == f"{task}.{TIP}":
            return str(s.value.data), s.value.pos
    mv = next((x for x in t.modifiers if x.modifier.name == TIP and x.modifier.type == "string"), None)
    if mv is None or mv.value is None:
        return "", None
    return str(mv.value.data or ""), mv.value.pos


def model_lengths_in_subsystem(sub: SubsystemDecl, steps: list[Step], used: list[Job], settings: tuple,
                               rep: Reporter) -> None:
    """E160 in an application: with the subsystem's settings applied (a
    robot model chosen for every job), each object after a job, and each
    modifier value the subsystem's settings change or that a job sets,
    has the length the job's robot model gives (NDOF, its joint count)."""
    overrides = {(task, mv.modifier.name): mv for task, mv in settings}
    for job in used:
        lengths = model_lengths(job.tasks, overrides)
        if overrides and lengths:
            model_length_settings(job.tasks, lengths, rep, overrides)
    for st in steps:
        if st.object is None:
            continue
        targets = [(st.job, overrides)] if st.kind == "job" else _gap_jobs(st.app, overrides)
        for job, settings in targets:
            if _object_length(st, job, settings, rep):
                break


def _object_length(st: Step, job: Job, settings: dict, rep: Reporter) -> bool:
    """E160 for the object of this step, filling the slots of this job with
    these settings applied. True when it was reported."""
    lengths = model_lengths(job.tasks, settings)
    for task, mod_name in job.object_slots:
        t = job.task(task)
        mod = t.module.modifier(mod_name) if t else None
        if mod is not None and mod.shape.kind == "symbolic":
            via = f"job '{job.name}' (modifier" if st.kind == "job" else \
                f"application '{st.app.name}' (its job '{job.name}', modifier"
            if length_problem(st.object.value, mod.shape.symbol, lengths,
                              f"the '{st.object.type.name}' object after {via} '{task}.{mod_name}')",
                              rep, broadcast=False):
                return True
    return False


def _gap_jobs(app: Application, outer: dict) -> list:
    """The jobs whose gaps the object after this (nested) application fills,
    each with the settings that apply to it there: its own subsystem's,
    overridden by those of the applications around it (as plan.py expands
    them). Walked with a stack of our own; each nested application once per
    set of settings."""
    out: list = []
    seen: set = set()
    stack = [(app, outer)]
    while stack:
        a, settings = stack.pop()
        key = (id(a), tuple(sorted((k, id(v)) for k, v in settings.items())))
        if key in seen or not a.gaps:
            continue
        seen.add(key)
        for sub in a.subsystems:
            inner = {(task, mv.modifier.name): mv for task, mv in sub.settings}
            inner.update(settings)
            for st in sub.steps:
                if st.object is not None:
                    continue
                if st.kind == "job" and st.job.object_type is not None:
                    out.append((st.job, inner))
                elif st.kind == "app" and st.app is not None:
                    stack.append((st.app, inner))
    return out


def subsystem_rates(name: str, pos: Pos, jobs: list[Job], rep: Reporter) -> Optional[Fraction]:
    """E051 for a subsystem: the rates of every task it may run admit one base tick."""
    freqs = []
    seen = set()
    for job in jobs:
        for t in job.tasks:
            if t.frequency is not None and (t.name, t.frequency) not in seen:
                seen.add((t.name, t.frequency))
                freqs.append((f"{job.name}.{t.name}", t.frequency, t.pos))
    return rates(f"subsystem '{name}'", pos, freqs, rep)


def check_app(app: AppDecl, jobs: JobLookup, types: TypeLookup, apps: AppLookup,
              rep: Reporter, models=None) -> Optional[Application]:
    """The checked application. `apps` hands back the nested applications,
    each checked before (check.py walks them first, without recursion);
    nothing here walks into them but the lists they carry."""
    before = rep.error_count
    build_name(app, rep)
    unique_subsystems(app, rep)
    failed = False  # an icon names no valid job or application (reported there, maybe earlier)
    resolved = []
    for sub in app.subsystems:
        steps: list[Step] = []
        gaps: list[Gap] = []
        pending: Optional[tuple[IconDecl, str, int]] = None  # (action icon, type needed, index in steps)
        prev: Optional[IconDecl] = None
        unknown_prev = False  # the previous icon did not resolve: do not judge the object after it
        unresolved = False    # some icon did not resolve: the subsystem's settings cannot be judged
        for icon in sub.icons:
            if icon.kind == "object":
                t = types(icon.name, icon.pos)
                if unknown_prev:
                    pass
                elif pending is None:
                    misplaced_object(icon, prev, rep)
                elif t is not None and t.name != pending[1]:
                    wrong_object(icon, pending[0], pending[1], rep)
                elif t is not None and object_value(icon, t, rep):
                    i = pending[2]
                    old = steps[i]
                    steps[i] = Step(old.kind, old.job, old.app, ObjectValue(t, icon.value), old.pos)
                pending = None
                unknown_prev = False
                prev = icon
                continue
            if pending is not None:
                gaps.append(Gap(pending[1], pending[0].pos, pending[0].name))
            pending = None
            unknown_prev = False
            need: Optional[str] = None
            if icon.kind == "job":
                job = jobs(icon.name, icon.pos)
                if job is None:
                    unknown_prev = unresolved = True
                else:
                    steps.append(Step("job", job, None, None, icon.pos))
                    need = job.object_type
            else:
                nested = apps(icon.name, icon.pos)
                if nested is None:
                    unknown_prev = unresolved = True
                else:
                    steps.append(Step("app", None, nested, None, icon.pos))
                    if len(nested.gap_types) > 1:
                        mixed_gaps(icon, nested, rep)
                        unknown_prev = True
                    elif nested.gap_types:
                        need = nested.gap_types[0]
            if need is not None:
                pending = (icon, need, len(steps) - 1)
            prev = icon
        if pending is not None:
            gaps.append(Gap(pending[1], pending[0].pos, pending[0].name))
        failed = failed or unresolved
        resolved.append((sub, steps, gaps, unresolved))
    size_depth = nesting_limits(app, [st for _, steps, _, _ in resolved for st in steps], rep)
    if size_depth is None:
        return None  # past a limit: the lists below would be as large as the expansion
    subsystems = []
    all_gaps: list[Gap] = []
    for sub, steps, gaps, unresolved in resolved:
        used = _distinct_jobs(steps)
        tick = subsystem_rates(sub.name, sub.pos, used, rep)
        settings = subsystem_settings(sub, app, used, rep, models) if not unresolved else ()
        if not unresolved:
            model_lengths_in_subsystem(sub, steps, used, settings, rep)
        renames = subsystem_renames(sub, used, rep) if not unresolved else ()
        subsystems.append(Subsystem(sub.name, tuple(steps), tuple(gaps), tick or Fraction(0), sub.pos, settings,
                                    renames, sub.service, jobs=_job_renames(steps, renames)))
        all_gaps.extend(gaps)
    if rep.error_count > before or failed:
        return None
    service_subsystems(app, subsystems, rep)
    result = Application(decl=app, name=app.name, subsystems=tuple(subsystems), gaps=tuple(all_gaps),
                         size=size_depth[0], depth=size_depth[1])
    one_writer_across_subsystems(result, rep)
    if rep.error_count > before:
        return None
    return result


def _steps(n: int) -> str:
    return f"{n} step{'s' if n != 1 else ''}"


def _path_text(names: list[str]) -> str:
    """'a -> b -> c', with the middle of a long chain left out."""
    if len(names) > 8:
        names = names[:3] + [f"... ({len(names) - 6} more)"] + names[-3:]
    return " -> ".join(names)


def _heaviest_path(name: str, steps, measure) -> list[tuple[str, Step, int]]:
    """From an application with these steps down, the nested application
    with the largest measure (depth or size) at each level, the first of
    them on a tie: (application, its icon of the next one, how many times
    it uses that one)."""
    path = []
    while True:
        apps = [st for st in steps if st.app is not None]
        if not apps:
            return path
        best = max(apps, key=lambda st: measure(st.app))  # the first of the largest
        path.append((name, best, sum(1 for st in apps if st.app is best.app)))
        name, steps = best.app.name, [st for s in best.app.subsystems for st in s.steps]


def nesting_limits(app: AppDecl, steps: list[Step], rep: Reporter) -> Optional[tuple[int, int]]:
    """E120: a chain of nested applications is at most MAX_NESTING long.
    E121: an application, nested ones expanded, has at most MAX_STEPS steps.
    Both are properties of the application alone, wherever it is used, so
    its checked result can be reused everywhere. Its nested applications
    are within both (or they would not be here), so only this one can go
    past them. Returns (size, depth), or None after reporting."""
    depth = 1 + max((st.app.depth for st in steps if st.app is not None), default=0)
    size = sum(1 if st.app is None else st.app.size for st in steps)
    if depth > MAX_NESTING:
        path = _heaviest_path(app.name, steps, lambda a: a.depth)
        names = [a for a, _, _ in path] + [path[-1][1].app.name]
        rep.error("E120", path[0][1].pos, f"applications are nested {depth} deep here, more than the limit of "
                  f"{MAX_NESTING}: {_path_text(names)}",
                  notes=[Note(st.pos, f"'{a}' uses '{st.app.name}' here") for a, st, _ in path[1:]],
                  help="each nested application is expanded into the one that uses it; use fewer levels, for "
                       "example by listing the jobs of an inner application in the one that uses it")
        return None
    if size > MAX_STEPS:
        path = _heaviest_path(app.name, steps, lambda a: a.size)
        names = [a for a, _, _ in path] + [path[-1][1].app.name]
        rep.error("E121", path[0][1].pos, f"application '{app.name}' expands to {size} steps, more than the "
                  f"limit of {MAX_STEPS}: {_path_text(names)}",
                  notes=[Note(st.pos, f"'{a}' uses '{st.app.name}' ({_steps(st.app.size)}) here"
                                      f"{f', {n} times in all' if n > 1 else ''}") for a, st, n in path],
                  help="a nested application is expanded in place each time it is used, so one used twice in one "
                       "used twice runs four times: use nested applications fewer times, or split the program")
        return None
    return size, depth


def nesting_cycle(name: str, pos: Pos, chain: tuple, rep: Reporter) -> bool:
    """E066: an application may not contain itself, directly or through others.
    chain holds (application, icon position) from the outermost one."""
    names = [c[0] for c in chain]
    if name not in names:
        return False
    start = names.index(name)
    loop = names[start:] + [name]
    rep.error("E066", pos, f"application '{name}' contains itself: {' -> '.join(loop)}",
              notes=[Note(p, f"'{a}' uses '{b}' here") for (a, p), b in zip(chain[start:], loop[1:]) if p != pos],
              help="an application cannot run itself; remove one of these icons")
    return True


# --- the table across subsystems (seed 3.2, 3.3) --------------------------------

def subsystem_jobs(sub: Subsystem) -> list[tuple[Job, dict[str, str]]]:
    """Every job a subsystem may run, with the renaming of its variables into
    the application's table: a nested application's renames apply first,
    then those of the subsystems around it. Each (job, renaming) once, in
    the order first met; the list was made when the application was checked."""
    if sub.jobs or not sub.steps:
        return list(sub.jobs)
    return list(_job_renames(sub.steps, sub.renames))  # a subsystem made by hand, not by check_app


def _renamed_shape(shape, rn: dict[str, str]):
    if shape.kind != "symbolic":
        return shape
    return type(shape)(shape.kind, shape.length, rn.get(shape.symbol, shape.symbol))


def table_use(app: Application) -> list[tuple[Subsystem, dict, dict]]:
    """Per subsystem: {table variable: (job, writer endpoint, shape)} and
    {table variable: (job, External, shape)} for what it reads from other
    subsystems; shapes with their length variables renamed into the table."""
    out = []
    for sub in app.subsystems:
        writes: dict = {}
        reads: dict = {}
        for job, rn in subsystem_jobs(sub):
            for v in job.variables:
                writes.setdefault(rn.get(v.name, v.name), (job, v.writer, _renamed_shape(v.shape, rn)))
            for x in job.external:
                reads.setdefault(rn.get(x.name, x.name), (job, x, _renamed_shape(x.shape, rn)))
        out.append((sub, writes, reads))
    return out


def subsystem_renames(sub: SubsystemDecl, jobs: list[Job], rep: Reporter) -> tuple[tuple[str, str], ...]:
    """E094: a subsystem's 'rename: {JOB_VARIABLE: TABLE_VARIABLE}' names a
    variable of its jobs, and does not merge two of them into one."""
    used = set()
    for job in jobs:
        used.update(v.name for v in job.variables)
        used.update(x.name for x in job.external)
    out = []
    targets: dict[str, str] = {}
    renamed = {r.port for r in sub.renames}
    for r in sub.renames:
        if r.port not in used:
            rep.error("E094", r.pos, f"no job of subsystem '{sub.name}' has a state variable '{r.port}'"
                      f"{suggest(r.port, used)}", help="rename only variables that the subsystem's jobs use")
            continue
        clash = targets.get(r.var) or (r.var if r.var in used and r.var not in renamed else None)
        if clash:
            rep.error("E094", r.var_pos, f"renaming '{r.port}' to '{r.var}' would merge it with '{clash}' "
                      f"in subsystem '{sub.name}'", help="choose a name that no other variable of the subsystem has")
            continue
        targets[r.var] = r.port
        out.append((r.port, r.var))
    return tuple(out)


def service_subsystems(app: AppDecl, subs: list[Subsystem], rep: Reporter) -> None:
    """E069: 'until: never' only in a service subsystem (the others must end
    for the application to end), and at least one subsystem is not a service."""
    for sub in subs:
        if sub.service:
            continue
        for job in _distinct_jobs(sub.steps):
            if job.until.never:
                rep.error("E069", sub.pos, f"job '{job.name}' runs until never, but subsystem '{sub.name}' "
                          "is not a service, so the application would never end",
                          notes=[Note(job.decl.until_pos, "until: never")],
                          help="mark the subsystem 'service: true', or give the job a post-condition")
                return
    if subs and all(s.service for s in subs):
        rep.error("E069", app.pos, f"every subsystem of '{app.name}' is a service, so nothing would end it",
                  help="an application ends when its subsystems that are not services are done")


def one_writer_across_subsystems(app: Application, rep: Reporter) -> None:
    """E091: no two subsystems may write one state variable (the single-writer
    rule of seed 4.3.2, across the parallel subsystems that share the table).
    E093: a variable a subsystem reads from another has the writer's type and shape."""
    use = table_use(app)
    first_writer: dict[str, tuple] = {}
    for sub, writes, _ in use:
        for var, (job, w, shape) in sorted(writes.items()):
            if var in first_writer:
                fsub, fjob, fw, _ = first_writer[var]
                rep.error("E091", sub.pos, f"state variable '{var}' could be written by two subsystems: "
                          f"'{fsub.name}' (job {fjob.name}, task {fw.task}) and '{sub.name}' (job {job.name}, "
                          f"task {w.task})",
                          notes=[Note(fw.pos, f"written in subsystem '{fsub.name}'"),
                                 Note(w.pos, f"written in subsystem '{sub.name}'")],
                          help="subsystems share one table: rename the variable in one subsystem "
                               "('rename:' on the subsystem), or read it there as 'external'")
            else:
                first_writer[var] = (sub, job, w, shape)
    for sub, _, reads in use:
        for var, (job, x, xshape) in sorted(reads.items()):
            if var not in first_writer or first_writer[var][0] is sub:
                continue
            wsub, wjob, w, wshape = first_writer[var]
            if (w.port.type, wshape) != (x.type, xshape):
                rep.error("E093", sub.pos, f"subsystem '{sub.name}' reads '{var}' as {x.type} {xshape}, but "
                          f"subsystem '{wsub.name}' writes it as {w.port.type} {wshape}",
                          notes=[Note(x.readers[0].pos, "read here"), Note(w.pos, "written here")])


def external_writers(app: Application) -> list[tuple[Subsystem, str, Job, object]]:
    """The variables a subsystem reads from others that no other subsystem
    writes: (subsystem, variable, job, External). W002 when checked, E092 at build."""
    use = table_use(app)
    missing = []
    for sub, _, reads in use:
        for var, (job, x, _) in sorted(reads.items()):
            if not any(var in w for s, w, _ in use if s is not sub):
                missing.append((sub, var, job, x))
    return missing
