"""`onika libraries`: the project's libraries from other sites, and where
each part of an application comes from (the project, a library at its
locked commit, ONIKA_PATH, or Onika's own module library). Pure: it
returns text; cli.py prints it."""

from __future__ import annotations

from pathlib import Path

from .model import Application


def _inside(ws, path: Path) -> str:
    """A document's file as shown: inside its library's folder for a
    library (the cache's absolute path says nothing), else as diagnostics
    show it."""
    use = ws.library_of(path)
    if use is None:
        return ws.shown(path)
    return f"{use.library.name}:{ws.real_path(path).relative_to(use.folder.resolve()).as_posix()}"


def describe_project(ws) -> str:
    if ws.project_file is None:
        return "no onika.yaml here or above: no libraries\n"
    entries = ws.library_entries
    lines = [f"{ws.shown(ws.project_file)}: {len(entries)} librar{'y' if len(entries) == 1 else 'ies'}"
             + (f", locked in {ws.shown(ws.lock_file())}" if entries and ws.libraries else "")]
    usable = {u.library.name: u for u in ws.libraries}
    counts: dict[str, dict[str, int]] = {}
    if ws.libraries:
        for (kind, _), files in ws.index().items():
            for f in files:
                use = ws.library_of(f)
                if use is not None:
                    c = counts.setdefault(use.library.name, {})
                    c[kind] = c.get(kind, 0) + 1
    for lib in entries:
        u = usable.get(lib.name)
        lines.append(f"  {lib.name}  {lib.url}  revision {lib.revision}")
        if u is None:
            lines.append("      not usable: see the error above")
            continue
        c = counts.get(lib.name, {})
        held = ", ".join(f"{n} {k if n == 1 else k + 's'}" for k, n in sorted(c.items())) or "no documents"
        lines.append(f"      commit {u.locked.commit}, content {u.locked.content} (matches the cache)")
        lines.append(f"      {u.folder}: {held.replace('types', 'type file')}")
    return "\n".join(lines) + "\n"


def describe_app(ws, path: Path, app: Application) -> str:
    """Each document the application uses, checked in this workspace (it
    checked nothing else), with its origin."""
    rows: list[tuple[str, str, str, str]] = []
    for kind, found in (("application", ws._apps), ("job", ws._jobs), ("module", ws._modules)):
        for p, doc in found.items():
            if doc is not None:
                rows.append((kind, doc.name, ws.origin(p), _inside(ws, p)))
    type_files = {Path(mod.object_file) for m in ws._modules.values() if m is not None
                  for mod in m.modifiers if mod.object_file}
    for f in type_files:
        for t, tf in (x for ts in ws.types().values() for x in ts):
            if tf == f and any(mod.object_type == t.name for m in ws._modules.values() if m is not None
                               for mod in m.modifiers):
                rows.append(("object type", t.name, ws.origin(f), _inside(ws, f)))
    order = {"application": 0, "job": 1, "module": 2, "object type": 3}
    rows.sort(key=lambda r: (order[r[0]], r[1]))
    w = [max(len(r[i]) for r in rows) for i in range(3)]
    lines = [f"application '{app.name}' ({ws.shown(path)}) uses:"]
    lines += [f"  {k.ljust(w[0])}  {n.ljust(w[1])}  {o.ljust(w[2])}  {f}" for k, n, o, f in rows]
    used = sorted({r[2] for r in rows if r[2].startswith("library ")})
    if not used:
        lines.append("no library from another site")
    return "\n".join(lines) + "\n"
