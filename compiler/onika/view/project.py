"""The documents side of the workbench: what the page lists, draws and
shows, read afresh from disk for every request.

A Project is the folder the workbench was opened on (the folder of its
onika.yaml when there is one). Every answer is made from a new Workspace, so
that an edit on disk is seen by the next request; the pictures are
`onika draw`'s, with `onika check`'s diagnostics laid over them and listed
beside them. Nothing here is asynchronous: the server calls it in a thread.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..check import Workspace
from ..diagnostics import Diagnostic
from ..search import find_project_file

KINDS = ("application", "job", "module", "types")
MAX_SOURCE = 1 << 20   # a source file shown in the page: at most 1 MiB


class Refused(Exception):
    """A request the workbench does not answer (a file outside the project,
    a document it does not list); str() says why."""


@dataclass(frozen=True)
class DocRef:
    id: str         # the path shown, relative to the project's root
    kind: str
    name: str
    path: Path      # real path


def diag_json(d: Diagnostic) -> dict:
    pos = d.pos
    return {"severity": d.severity, "code": d.code, "message": d.message,
            "file": pos.file if pos else None, "line": pos.line if pos else None, "col": pos.col if pos else None,
            "help": d.help,
            "notes": [{"message": n.message, "file": n.pos.file if n.pos else None,
                       "line": n.pos.line if n.pos else None, "col": n.pos.col if n.pos else None}
                      for n in d.notes]}


class Project:
    def __init__(self, target: Optional[Path] = None):
        target = Path(target or ".").resolve()
        self.target = target
        pf = find_project_file(target)
        self.root = pf.parent if pf else (target if target.is_dir() else target.parent)
        # a project's folder is searched as its onika.yaml says; a folder
        # without one is searched whole; a document, with its folder
        self.inputs = [] if pf is not None and target == self.root else [target]

    def workspace(self) -> Workspace:
        return Workspace(self.inputs, cwd=self.root)

    def watched(self) -> list[Path]:
        """What is watched for changes that redraw the page: the folders of
        the search path (not the whole project folder, which may hold a
        virtual environment and build folders), and the project file."""
        ws = self.workspace()
        out: list[Path] = []
        for d in sorted((d.path for d in ws.search_dirs), key=lambda p: len(p.parts)):
            if not any(d == o or o in d.parents for o in out):
                out.append(d)
        if ws.project_file is not None:
            out.append(ws.project_file)
        return out

    def opened(self) -> Optional[str]:
        """The id of the document the workbench was opened on, if any."""
        return self.workspace().shown(self.target) if self.target.is_file() else None

    # --- the listing -----------------------------------------------------------

    def _refs(self, ws: Workspace) -> list[DocRef]:
        refs: dict[Path, DocRef] = {}
        for (kind, name), files in sorted(ws.index().items()):
            if kind not in KINDS:
                continue
            for f in files:
                if f not in refs:
                    refs[f] = DocRef(ws.shown(f), kind, name if kind != "types" else f.name, f)
        return sorted(refs.values(), key=lambda r: (KINDS.index(r.kind), r.name, r.id))

    def documents(self) -> dict:
        ws = self.workspace()
        refs = self._refs(ws)
        for r in refs:
            ws.check_file(r.path)
        counts: dict[str, list[int]] = {}
        for d in ws.rep.items:
            if d.pos is not None and d.severity != "note":
                c = counts.setdefault(d.pos.file, [0, 0])
                c[0 if d.severity == "error" else 1] += 1
        return {"root": str(self.root),
                "documents": [{"id": r.id, "kind": r.kind, "name": r.name,
                               "errors": counts.get(r.id, [0, 0])[0], "warnings": counts.get(r.id, [0, 0])[1]}
                              for r in refs]}

    def find(self, ws: Workspace, doc_id: str) -> DocRef:
        for r in self._refs(ws):
            if r.id == doc_id:
                return r
        raise Refused(f"no document {doc_id!r} in this project")

    def by_name(self, kind: str, name: str) -> Optional[str]:
        """The id of the one document of that kind and name, or None."""
        ws = self.workspace()
        files = ws.index().get((kind, name), [])
        return ws.shown(files[0]) if len(files) == 1 else None

    # --- one document ------------------------------------------------------------

    def document(self, doc_id: str) -> dict:
        from ..draw import draw_document, render
        ws = self.workspace()
        ref = self.find(ws, doc_id)
        source, what = draw_document(ws, ref.path)
        diags = [diag_json(d) for d in ws.rep.sorted()]
        out = {"id": ref.id, "kind": ref.kind, "name": ref.name, "diagnostics": diags, "svg": None,
               "why": None, "tasks": [], "actions": []}
        if source is None:
            out["why"] = what
        else:
            out["svg"] = render(source, "svg").decode("utf-8")
        loaded = ws.load(ref.path)
        decl = loaded.decl
        if ref.kind == "job" and decl is not None:
            out["tasks"] = [{"task": t.name, "module": t.module} for t in decl.tasks]
        if ref.kind == "application" and decl is not None:
            # the action icons of each subsystem, in order, as dot named them
            # (draw.Drawer.row: "s{subsystem}/{icon}"), to mark the running job
            for si, sub in enumerate(decl.subsystems):
                acts = [{"node": f"s{si}/{i}", "job": ic.name, "kind": ic.kind}
                        for i, ic in enumerate(sub.icons) if ic.kind != "object"]
                out["actions"].append({"subsystem": sub.name, "icons": acts})
        return out

    def lexicon(self, doc_id: str) -> dict:
        """The lexicon of a job: every module, dimmed ones with the reasons."""
        from ..lexicon import lexicon, search_modules
        ws = self.workspace()
        ref = self.find(ws, doc_id)
        loaded = ws.load(ref.path)
        if ref.kind != "job" or loaded.decl is None:
            raise Refused(f"{doc_id} is not a job that could be read")
        entries = lexicon(loaded.decl, search_modules(ws), ws.module)
        return {"id": ref.id, "job": loaded.decl.name,
                "entries": [{"module": e.module.name, "summary": " ".join(e.module.summary.split()),
                             "reasons": list(e.reasons), "needs": list(e.needs)} for e in entries]}

    # --- a file's text -------------------------------------------------------------

    def source(self, rel: str) -> dict:
        """The text of a document or file under the project's root; anything
        else is refused."""
        if not isinstance(rel, str) or not rel or "\0" in rel:
            raise Refused("no file named")
        p = (self.root / rel)
        try:
            real = p.resolve(strict=True)
        except (OSError, RuntimeError):
            raise Refused(f"no such file: {rel}") from None
        ws = self.workspace()
        listed = {r.path for r in self._refs(ws)}
        if real not in listed and self.root not in real.parents:
            raise Refused(f"{rel} is outside the project folder {self.root}")
        if not real.is_file():
            raise Refused(f"{rel} is not a file")
        if real.stat().st_size > MAX_SOURCE:
            raise Refused(f"{rel} is larger than {MAX_SOURCE} bytes")
        try:
            text = real.read_text(encoding="utf-8", errors="replace")
        except OSError as e:
            raise Refused(f"cannot read {rel}: {e.strerror or e}") from None
        return {"path": rel, "lines": text.splitlines()}
