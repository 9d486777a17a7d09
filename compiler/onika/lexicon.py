"""`onika lexicon JOB`: the modules that could be added to a job, and why
the others cannot (the seed's dimmed icons, 4.3.2).

A module is tried by adding it to the job as one more task, named after the
module, and running the job's placement and connection rules on the result.
A module is dimmed when that adds a name or module conflict (E040, E041) or
a connection error (E030, E031, E032, E034, E035). Inputs it would leave
unconnected do not dim it: another task may still be added to write them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .diagnostics import Pos, Reporter
from .model import INPUTS, JobDecl, Module, TaskDecl
from .rules.jobs import check_job

DIMMING = frozenset({"E030", "E031", "E032", "E034", "E035", "E040", "E041"})


@dataclass(frozen=True)
class Entry:
    module: Module
    reasons: tuple[str, ...]   # empty: the module can be added
    needs: tuple[str, ...]     # inputs nothing in the job writes yet


def lexicon(job: JobDecl, modules: list[Module], lookup) -> list[Entry]:
    base = Reporter()
    check_job(job, lookup, base)
    old = {(d.code, d.message) for d in base.items}
    out = []
    for m in sorted(modules, key=lambda m: m.name):
        nowhere = Pos("<lexicon>", 0, 0)
        extra = TaskDecl(name=m.name, module=m.name, frequency=None, settings=(), renames=(),
                         pos=nowhere, module_pos=nowhere, frequency_pos=None)
        trial = dataclasses.replace(job, tasks=job.tasks + (extra,))
        rep = Reporter()

        def look(name, pos, _m=m):
            return _m if pos is nowhere else lookup(name, pos)

        check_job(trial, look, rep)
        reasons = tuple(d.message for d in rep.items
                        if d.code in DIMMING and (d.code, d.message) not in old)
        needs = tuple(sorted({d.message.split("'")[1] for d in rep.items
                              if d.code == "E033" and (d.code, d.message) not in old
                              and f"task '{m.name}'" in d.message}))
        out.append(Entry(m, reasons, needs))
    return out


def module_source(ws, m: Module) -> str:
    """Where a module comes from, for the lexicon: 'library NAME at COMMIT'
    (12 digits) for one of the project's locked libraries (libraries.py),
    '' for the project's own, ONIKA_PATH's and Onika's."""
    use = ws.library_of(Path(m.dir)) if ws.libraries else None
    return f"library {use.library.name} at {use.locked.commit[:12]}" if use else ""


def render(job_name: str, entries: list[Entry], sources: Optional[dict[str, str]] = None) -> str:
    """The lexicon as text; sources: module name -> module_source, shown
    in brackets after the summary where it is not ''."""
    sources = sources or {}
    lines = [f"modules for job '{job_name}' ({sum(1 for e in entries if not e.reasons)} of {len(entries)} can be added):"]
    width = max((len(e.module.name) for e in entries), default=0)
    for e in entries:
        mark = "  " if not e.reasons else "x "
        summary = e.module.summary.strip().splitlines()[0] if e.module.summary.strip() else ""
        source = f"  [{sources[e.module.name]}]" if sources.get(e.module.name) else ""
        lines.append(f"{mark}{e.module.name.ljust(width)}  {summary}{source}")
        for r in e.reasons:
            lines.append(f"{' ' * (width + 4)}dimmed: {r}")
        if not e.reasons and e.needs:
            lines.append(f"{' ' * (width + 4)}needs a writer for: {', '.join(e.needs)}")
    return "\n".join(lines) + "\n"


def search_modules(ws) -> list[Module]:
    """Every module on the workspace's search path that is found once and
    reads, in name order: the lexicon's candidates."""
    modules = []
    for (kind, name), paths in sorted(ws.index().items()):
        if kind == "module" and len(paths) == 1:
            m = ws.module_at(paths[0])
            if m is not None:
                modules.append(m)
    return modules
