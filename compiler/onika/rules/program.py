"""Rules of the whole program an application becomes (issue 17), run by
plan.py both for `onika check` (check_program) and for `onika build`
(make_plan), so that the two never disagree:

- which same-named tasks of a subsystem are one task (_config_key; path
  modifiers by real path), and the note or error when they are not
  (_split: N001, E088);
- consts across jobs and subsystems (_consts_across_jobs: E086, E087);
- each switch between consecutive jobs (_transitions: E089, E090), and
  their listing for `onika check --explain-transitions` (transitions_text);
- helpers for E081 and E082 (_var_pos, _cycle).
"""

from __future__ import annotations

import os

from ..diagnostics import Note, Pos, Reporter
from ..model import Application, Job, ModifierValue, Task


def _jobs_in(seq: list) -> list[Job]:
    """The jobs of a flattened sequence, once each, in the order first met."""
    return list({id(job): job for job, *_ in seq}.values())


def _config_key(t: Task) -> tuple:
    """What makes two same-named tasks of a subsystem one task. A path
    modifier is its file (its real path), however the documents spell it."""
    mods = tuple((mv.modifier.name, mv.origin, None, os.path.realpath(mv.path)) if mv.modifier.type == "path" and mv.path
                 else (mv.modifier.name, mv.origin, mv.value.data if mv.value else None, mv.path) for mv in t.modifiers)
    return (t.module.name, t.frequency, mods, tuple((p.var, v) for p, v in t.ports))


def _differences(a: Task, b: Task) -> list[str]:
    """What differs between two configurations of a task, as short phrases."""
    ka, kb = _config_key(a), _config_key(b)
    out = []
    if ka[0] != kb[0]:
        out.append(f"module {ka[0]} / {kb[0]}")
    if ka[1] != kb[1]:
        out.append(f"frequency {ka[1]} / {kb[1]} Hz")
    ma = {m[0]: m for m in ka[2]}
    mb = {m[0]: m for m in kb[2]}
    va = {mv.modifier.name: mv for mv in a.modifiers}
    vb = {mv.modifier.name: mv for mv in b.modifiers}
    for name in sorted(set(ma) & set(mb)):
        if ma[name] != mb[name]:
            out.append(f"{name} = {_shown_value(va[name])} / {_shown_value(vb[name])}")
    if ka[3] != kb[3]:
        ca, cb = dict(ka[3]), dict(kb[3])
        out.append("connections " + ", ".join(f"{p} -> {ca.get(p, '-')} / {cb.get(p, '-')}"
                                              for p in sorted(set(ca) | set(cb)) if ca.get(p) != cb.get(p)))
    return out


def _shown_value(mv: ModifierValue) -> str:
    if mv.modifier.type == "path" and mv.path:
        return os.path.relpath(os.path.realpath(mv.path))
    if mv.value is None:
        return "(from an object)"
    d = mv.value.data
    return "[" + ", ".join(str(x) for x in d) + "]" if isinstance(d, tuple) else str(d)


def transitions_text(plan) -> str:
    """`onika check --explain-transitions`: each subsystem's switches, in
    order, with the tasks that go off, come on and carry on (program names:
    TASK@JOB is a task of its own)."""
    lines = [f"application {plan.name}"]
    for sub in plan.subsystems:
        lines.append(f"  subsystem {sub.name}{' (service)' if sub.service else ''}:")
        prev = None
        for k, st in enumerate(sub.steps):
            job = sub.jobs[st.job]
            now = set(job.tasks)
            names = lambda ids: ", ".join(plan.tasks[i].name for i in sorted(ids, key=lambda i: plan.tasks[i].name)) or "-"
            if prev is None:
                lines.append(f"    start -> {job.name} ({st.origin}): on {names(now)}")
            else:
                pj, before = prev
                lines.append(f"    {pj} -> {job.name} ({st.origin}): off {names(before - now)}; on {names(now - before)};"
                             f" carry on {names(before & now)}")
            prev = (job.name, now)
        if prev is not None:
            lines.append(f"    {prev[0]} -> done: off {names(prev[1])}")
    return "\n".join(lines) + "\n"


def _var_pos(v) -> Pos:
    """Where a job makes a state variable: its writer's connection, else its first reader's."""
    return v.writer.pos if v.writer is not None else v.readers[0].pos


def _cycle(edges: dict[int, set[int]], stuck: set[int]) -> list[int]:
    """One cycle among the tasks a topological sort could not place, in order."""
    start = min(stuck)
    seen: dict[int, int] = {}
    path = [start]
    while path[-1] not in seen:
        seen[path[-1]] = len(path) - 1
        path.append(min(b for b in edges[path[-1]] if b in stuck))
    return path[seen[path[-1]]:-1]


def _split(first: dict, t: Task, job: Job, pos: Pos, rep: Reporter) -> None:
    """A task named like one of an earlier job of the subsystem but configured
    otherwise: a task of its own (TASK@JOB). For a critical task that is an
    error (E088): it holds the one physical robot (or world) through every
    switch, so a second configuration would be a second robot. Otherwise a
    note (N001), so that the user sees the split."""
    what = _differences(first["task"], t) or ["its configuration"]
    if t.module.critical:
        rep.error("E088", t.pos, f"critical task '{t.name}' (module {t.module.name}) is configured one way in job "
                  f"'{first['job']}' and another in job '{job.name}': {'; '.join(what)}",
                  notes=[Note(first["task"].pos, f"in job '{first['job']}'"),
                         Note(pos, f"job '{job.name}' is used here"), Note(first["icon"], f"job '{first['job']}' is used here")],
                  help="a critical task holds the robot through every reconfiguration, so a subsystem has one of "
                       "it: give it one configuration in every job (the application's 'set:' on the subsystem "
                       "sets it for all of them), or run the other robot in a subsystem of its own")
        return
    rep.note("N001", t.pos, f"task '{t.name}' of job '{job.name}' is configured otherwise than in job "
             f"'{first['job']}' ({'; '.join(what)}), so it is a task of its own, '{t.name}@{job.name}'",
             notes=[Note(first["task"].pos, f"in job '{first['job']}'")],
             help="that is what you want when the jobs need different settings; give the task the same settings "
                  "in both jobs (or set them on the subsystem) to make it one task that carries on")


def _consts_across_jobs(app: Application, sequences: list, renames: list, where: dict, tasks: list,
                        first_icon: dict, order: list, rep: Reporter) -> None:
    """E087: a task reads its consts (in-const, in-both) once, at its Init,
    and must read its own job's value. A reader that two jobs with two
    writers share cannot (in either mode: it carries on through the switch).
    A reader of one job reads, in dynamic mode, where every task is created
    at start-up in the program's one init order, the value of the last
    writer before it: another job's writer created between its own job's
    writer and it would give it the wrong value. (In static mode only the
    job's own tasks exist, so a reader of one job is always right.)
    E086: a variable read at Init through
    'external' is written by another subsystem as out-var (no value at
    Init; the paper forbids the connection wherever it is made)."""
    writers_any: dict[str, tuple] = {}  # variable (in the table) -> (endpoint, job, subsystem) of a writer
    for si, seq in enumerate(sequences):
        for job in _jobs_in(seq):
            rn = renames[si][job.name]
            for v in job.variables:
                if v.writer is not None:
                    writers_any.setdefault(rn.get(v.name, v.name), (v.writer, job, si))
    for si, seq in enumerate(sequences):
        sub = app.subsystems[si]
        writers: dict[str, dict[int, tuple]] = {}   # variable -> writer task -> (job, endpoint)
        readers: dict[str, dict[int, list]] = {}    # variable -> reader task -> [(job, endpoint)]
        for job in _jobs_in(seq):
            rn = renames[si][job.name]
            for v in job.variables:
                name = rn.get(v.name, v.name)
                at_init = [r for r in v.readers if r.port.mode in ("in-const", "in-both")]
                if v.writer is None or not at_init:
                    continue
                w = where[(si, job.name, v.writer.task)]
                writers.setdefault(name, {}).setdefault(w, (job, v.writer))
                for r in at_init:
                    readers.setdefault(name, {}).setdefault(where[(si, job.name, r.task)], []).append((job, r))
            for x in job.external:
                name = rn.get(x.name, x.name)
                w = writers_any.get(name)
                if w is None or w[2] == si or w[0].port.mode != "out-var":
                    continue
                for r in x.readers:
                    if r.port.mode in ("in-const", "in-both"):
                        rep.error("E086", r.pos, f"task '{r.task}' reads '{x.name}' as {r.port.mode} (at Init), "
                                  f"from subsystem '{app.subsystems[w[2]].name}', where task '{w[0].task}' of job "
                                  f"'{w[1].name}' writes it as out-var, which gives no value until its first "
                                  "Cycle", notes=[Note(w[0].pos, f"written here, as out-var ('{name}')")],
                                  help="make the writer out-const or out-both, or the reader in-var "
                                       "(the paper's rule for in-const, across subsystems as within a job)")
        rank = {t: k for k, t in enumerate(order)}
        for name, ws in sorted(writers.items()):
            if len(ws) < 2:
                continue
            writer_of = {}   # job -> its writer task of this variable
            for w, (j, e) in ws.items():
                writer_of[j.name] = (w, j, e)
            for jb in _jobs_in(seq):
                v = jb.var(next((k for k, n in renames[si][jb.name].items() if n == name), name))
                if v is not None and v.writer is not None and jb.name not in writer_of:
                    writer_of[jb.name] = (where[(si, jb.name, v.writer.task)], jb, v.writer)
            for r, uses in sorted(readers[name].items()):
                mine = {writer_of[j.name][0]: writer_of[j.name] for j, _ in uses}
                rjob, rend = uses[0]
                if len(mine) > 1:
                    (w1, j1, e1), (w2, j2, e2) = sorted(mine.values(), key=lambda x: x[0])[:2]
                    how = (f"task '{tasks[r]['name']}' reads it in both jobs, once, at its Init, so it would keep "
                           "one job's value in the other (in either mode: it carries on through the switch)")
                else:
                    (w1, j1, e1), = mine.values()
                    between = [x for x in ws if x != w1 and rank[w1] < rank[x] < rank[r]]
                    if not between:
                        continue
                    w2, (j2, e2) = between[0], ws[between[0]]
                    how = (f"task '{tasks[r]['name']}' of job '{rjob.name}' reads it at its Init, and in dynamic "
                           f"mode every task is created at start-up, '{tasks[w2]['name']}' after "
                           f"'{tasks[w1]['name']}' and before it, so it would read job '{j2.name}''s value")
                first, second = sorted(((w1, j1, e1), (w2, j2, e2)), key=lambda x: x[0])
                rep.error("E087", second[2].pos, f"'{name}' is read at Init in subsystem '{sub.name}' and has two "
                          f"writers: task '{tasks[first[0]]['name']}' in job '{first[1].name}' and task "
                          f"'{tasks[second[0]]['name']}' in job '{second[1].name}'; {how}",
                          notes=[Note(first[2].pos, f"the other writer, in job '{first[1].name}'"),
                                 Note(rend.pos, f"read at Init by task '{rend.task}' in job '{rjob.name}'"),
                                 Note(first_icon[(si, second[1].name)], f"job '{second[1].name}' is used here")],
                          help="give the value one writer in the subsystem (a task both jobs share), or read it "
                               "as in-var; to give each job its own value, use a modifier (set in each job, or "
                               "an object)")
                break


def _transitions(app: Application, sequences: list, where: dict, tasks: list, rep: Reporter) -> None:
    """At each switch of a subsystem, from one job to the next (nested
    applications expanded): E089, a critical task of the first job carries
    on into the second; E090, no resource is closed and opened again (a task
    going off and another of the same module, on the same files, coming on)."""
    for si, seq in enumerate(sequences):
        for (ja, _, _, _, _, pa), (jb, _, _, _, _, pb) in zip(seq, seq[1:]):
            if ja.name == jb.name:
                continue
            a = {where[(si, ja.name, t.name)] for t in ja.tasks}
            b = {where[(si, jb.name, t.name)] for t in jb.tasks}
            for i in sorted(a - b):
                t = tasks[i]["task"]
                if t.module.critical and not any(tasks[k]["task"].name == t.name for k in b):
                    rep.error("E089", pb, f"critical task '{tasks[i]['name']}' (module {t.module.name}) of job "
                              f"'{ja.name}' does not carry on into job '{jb.name}': nothing would hold the robot "
                              "during the switch, and it would be let go",
                              notes=[Note(t.pos, f"in job '{ja.name}'"), Note(pa, f"job '{ja.name}' runs here")],
                              help=f"add task '{t.name}' to job '{jb.name}' with the same configuration")
            gone = {(tasks[i]["task"].module.name, _files(tasks[i]["task"])): i for i in sorted(a - b)
                    if tasks[i]["task"].module.resources and not tasks[i]["task"].module.critical}
            for k in sorted(b - a):
                t = tasks[k]["task"]
                i = gone.get((t.module.name, _files(t)))
                if i is None:
                    continue
                res = ", ".join(n for n, _ in t.module.resources)
                rep.error("E090", t.pos, f"at the switch from job '{ja.name}' to job '{jb.name}', task "
                          f"'{tasks[i]['name']}' would close its {res} and task '{tasks[k]['name']}' open "
                          f"{'it' if len(t.module.resources) == 1 else 'them'} again (module {t.module.name}"
                          + (f", {', '.join(_files(t))}" if _files(t) else "") + ")",
                          notes=[Note(tasks[i]["task"].pos, f"in job '{ja.name}'"), Note(pb, f"job '{jb.name}' runs here")],
                          help="configure the task alike in both jobs, so that it is one task that carries on "
                               "(and keeps its resource open), or give the second one another file")


def _files(t: Task) -> tuple:
    """What a task's resources are opened on: the files its path modifiers
    name (real paths) and its string modifiers (a log's file name, say)."""
    return tuple(sorted(os.path.realpath(mv.path) if mv.modifier.type == "path" else str(mv.value.data)
                        for mv in t.modifiers if mv.modifier.type in ("path", "string")
                        and (mv.path if mv.modifier.type == "path" else mv.value is not None)))
