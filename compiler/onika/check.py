"""The workspace: loads documents along the search path, once each, and
checks them, handing back the checked model.

It is the only place that knows about files; the rules (rules/) see
declarations and lookups.
"""

from __future__ import annotations

import dataclasses
import errno
import os
import stat
from pathlib import Path
from typing import Optional, Union

from . import documents, libraries, model_cache, robot_model, schema
from .diagnostics import Note, Pos, Reporter, short_path, suggest
from .model import AppDecl, Application, Gap, Job, JobDecl, Module, ObjectType
from .rules import apps as app_rules
from .rules import jobs as job_rules
from .rules import modules as module_rules
from .search import (MAX_DOCUMENTS, MAX_ENTRIES, Problem, SearchDir, build_search_path, describe, find_project_file,
                     kind_of_file, real_path, scan)
from .source import SourceFile, link_loop, load_file

Decl = Union[Module, tuple, JobDecl, AppDecl, None]

KIND_WORDS = {"module": "module", "job": "job", "application": "application", "types": "object type"}


@dataclasses.dataclass
class Loaded:
    source: SourceFile
    kind: Optional[str]
    decl: Decl         # Module, tuple[ObjectType], JobDecl, AppDecl; None if it could not be read


@dataclasses.dataclass
class _Frame:
    """An application on the stack of Workspace.app_at: its nested icons
    (name, position) not yet walked, and the one walked last."""
    path: Path
    decl: AppDecl
    icons: object
    at: Optional[Pos] = None


class Workspace:
    def __init__(self, inputs: list[Path], env: Optional[dict] = None, cwd: Optional[Path] = None,
                 use_lock: bool = True):
        """use_lock: put the project's locked libraries on the search path
        (checking each against onika.lock); onika fetch, which writes the
        lock, reads only the libraries' entries (self.library_entries)."""
        env = os.environ if env is None else env
        self.cwd = (cwd or Path.cwd()).resolve()
        self.rep = Reporter()
        self._loaded: dict[Path, Loaded] = {}
        self._shown: dict[str, SourceFile] = {}
        self._index: Optional[dict] = None
        self._types: Optional[dict[str, list[tuple[ObjectType, Path]]]] = None
        self._modules: dict[Path, Optional[Module]] = {}
        self._jobs: dict[Path, Optional[Job]] = {}
        self._apps: dict[Path, Optional[Application]] = {}
        self._real: dict[Path, Path] = {}
        self._env = env
        self._models: dict[tuple, Optional[robot_model.RobotModel]] = {}
        self._model_lines: dict[str, list[str]] = {}
        self.project_file = find_project_file(inputs[0] if inputs else self.cwd)
        self.use_lock = use_lock
        self.library_entries: list[libraries.Library] = []
        self.libraries: list[libraries.Use] = []   # the locked libraries on the search path
        project_dirs = self._project_dirs()
        if use_lock and self.library_entries:
            self.libraries = self._locked_libraries()
        env_dirs = []
        for part in (env.get("ONIKA_PATH") or "").split(os.pathsep):
            why = folder_problem(part.strip())
            if why:
                self.rep.error("E134", None, f"the ONIKA_PATH folder {short_path(part.strip())} cannot be used: {why}",
                               help="fix or remove this entry of ONIKA_PATH (folders separated by ':')")
            elif part.strip():
                env_dirs.append(part)
        problems: list[Problem] = []
        self.search_dirs: tuple[SearchDir, ...] = build_search_path(
            inputs, project_dirs, os.pathsep.join(env_dirs), problems,
            locked=[(u.library.name, u.folder) for u in self.libraries])
        for pr in problems:
            self._search_problem(pr)

    # --- files ---------------------------------------------------------------

    def shown(self, path: Path) -> str:
        """A path as printed: relative to the current folder when under it."""
        try:
            rel = os.path.relpath(path, self.cwd)
        except ValueError:
            return str(path)
        return rel if not rel.startswith("..") else str(path)

    def real_path(self, path: Path) -> Path:
        """The real path, worked out once per path in a workspace: a
        document is looked up by path several times (module, load), and
        the files found on the search path are real paths already."""
        real = self._real.get(path)
        if real is None:
            real = self._real[path] = real_path(path)  # a loop of links stays one: load reports it (E122)
        return real

    def line(self, shown: str, n: int) -> Optional[str]:
        src = self._shown.get(shown)
        if src is None and shown in self._model_lines:
            lines = self._model_lines[shown]
            return lines[n - 1] if 0 < n <= len(lines) else None
        return src.line(n) if src else None

    def model(self, path: str, fmt: str, at: Pos, tip: str = "",
              tip_at: Optional[Pos] = None) -> Optional[robot_model.RobotModel]:
        """The robot model in this file (a path modifier with 'format'), its
        chain ending at the link tip ("": the only chain), read once per
        workspace; its problems (E150-E159) are reported at their place in
        the file, with a note at the setting that names it (the first one
        met), and at the tip's setting."""
        key = (path, tip)
        if key in self._models:
            return self._models[key]
        model, problems = model_cache.read_model(path, self._env, tip)  # robot_model's, kept across runs
        shown = self.shown(Path(path))
        if problems:
            try:
                with open(path, encoding="utf-8", errors="replace") as f:
                    self._model_lines[shown] = f.read().splitlines()
            except OSError:
                pass
        for pr in problems:
            notes = [Note(Pos(shown, line, col), text) for line, col, text in pr.notes]
            notes.append(Note(at, f"the model file ({fmt}) is named here"))
            if tip and tip_at is not None:
                notes.append(Note(tip_at, f"the tip '{tip}' is named here"))
            self.rep.error(pr.code, Pos(shown, pr.line, pr.col), pr.message, notes=notes, help=pr.help)
        self._models[key] = model
        return model

    def _project_dirs(self) -> list[Path]:
        if self.project_file is None:
            return []
        loaded = self.load(self.project_file, expected="project")
        root = loaded.source.root
        if loaded.kind == "project" and root is not None:
            self.library_entries = libraries.read_entries(root, self.rep)
        search = root.get("search") if loaded.kind == "project" and root is not None else None
        if search is None or not search.is_seq:
            return []  # the schema said why (E004, E005)
        out = []
        for n in search.value:
            if not isinstance(n.value, str) or not n.value or n.bad:
                continue  # said already (E005)
            why = folder_problem(n.value)
            if why:
                self.rep.error("E134", n.pos, f"search folder {short_path(n.value)} cannot be used: {why}",
                               help="fix or remove this entry of 'search' (folders relative to onika.yaml)")
                continue
            out.append(self.project_file.parent / n.value)
        return out

    def lock_file(self) -> Optional[Path]:
        return libraries.lock_path(self.project_file) if self.project_file else None

    def read_lock(self) -> Optional[dict]:
        """onika.lock's entries by name, or None (no lock, or one that
        cannot be read: E186, said here)."""
        path = self.lock_file()
        if path is None:
            return None
        lock, src = libraries.read_lock(path, self.shown(path), self.rep)
        if src is not None:
            self._shown[src.path] = src
        return lock

    def _locked_libraries(self) -> list[libraries.Use]:
        """The libraries of onika.yaml at their locked commits in the cache,
        each checked against onika.lock (E181-E183); offline."""
        lock_path = self.lock_file()
        lock = self.read_lock()
        if lock is None and lock_path is not None and os.path.lexists(lock_path):
            return []  # it could not be read (E186)
        return libraries.locked_folders(self.library_entries, lock, self.shown(lock_path),
                                        libraries.cache_root(self._env), self.rep)

    def origin(self, path: Path) -> str:
        """Where a document on the search path comes from: 'project',
        'library NAME (URL at COMMIT)', 'ONIKA_PATH' or 'onika' (Onika's own
        module library)."""
        path = self.real_path(path)
        for u in self.libraries:
            if path.is_relative_to(real_path(u.folder)):
                return f"library {u.library.name} ({u.locked.url} at {u.locked.commit[:12]})"
        for d in self.search_dirs:
            if path.parent == d.path or (d.recursive and path.is_relative_to(d.path)):
                return {"input": "project", "project": "project", "library": "onika"}.get(d.origin, d.origin)
        return "project"

    def library_of(self, path: Path) -> Optional[libraries.Use]:
        """The locked library a document comes from, or None."""
        path = self.real_path(path)
        return next((u for u in self.libraries if path.is_relative_to(real_path(u.folder))), None)

    def load(self, path: Path, expected: Optional[str] = None) -> Loaded:
        path = self.real_path(path)
        if path in self._loaded:
            return self._loaded[path]
        shown = self.shown(path)
        errors_before = self.rep.error_count
        src = load_file(str(path), shown, self.rep)
        self._shown[shown] = src
        kind, decl = None, None
        if src.root is not None:
            kind = schema.document_kind(src.root, self.rep, expected)
            valid = kind is not None and schema.validate(kind, src.root, self.rep)
            if valid and self.rep.error_count == errors_before:
                decl = self._read(kind, src, path)
        elif self.rep.error_count == errors_before and not src.unread:
            self.rep.error("E002", Pos(shown, 1, 1), "file is empty (or holds only comments)",
                           help="an Onika document starts with 'kind: module', 'kind: types', 'kind: job' "
                                "or 'kind: application'")
        loaded = Loaded(src, kind, decl)
        self._loaded[path] = loaded
        if kind in ("module", "job", "application") and decl is not None:
            documents.check_file_name(kind, src.root.get("name"), shown, self.rep)
        return loaded

    def _read(self, kind: str, src: SourceFile, path: Path) -> Decl:
        if kind == "module":
            return documents.read_module(src.root, src.path, str(path.parent), self.rep)
        if kind == "types":
            return documents.read_types(src.root, str(path))
        if kind == "job":
            return documents.read_job(src.root, src.path, str(path.parent), src.line, self.rep)
        if kind == "application":
            return documents.read_app(src.root, src.path, str(path.parent))
        return None

    # --- names ---------------------------------------------------------------

    def index(self) -> dict:
        if self._index is None:
            self._index, problems = scan(self.search_dirs)
            for files in self._index.values():
                for f in files:
                    self._real.setdefault(f, f)
            for pr in problems:
                self._search_problem(pr)
        return self._index

    def _search_problem(self, pr: Problem) -> None:
        """E122, E123, E124: a part of the search path that could not be searched."""
        shown = self.shown(pr.path)
        where = {"input": "the folder of a file you named", "project": f"'search' in {self._project_shown()}",
                 "locked": f"'libraries' in {self._project_shown()}",
                 "ONIKA_PATH": "ONIKA_PATH", "library": "Onika's module library"}.get(pr.origin, pr.origin)
        if pr.code == "E122":
            link_loop(self.rep, shown, pr.why, help=f"it is on the search path through {where}: remove the link, "
                      "or point it at a document or folder ('ls -l' shows where it points)")
        elif pr.code == "E123":
            self.rep.error("E123", None, f"cannot list folder '{shown}' on the search path ({pr.why}), so a "
                           "document in it could not be found, nor its name be told apart from another's",
                           help=f"it is searched through {where}: make it readable (chmod a+rx), take it off the "
                                "search path, or rename it to start with '.' (such folders, and 'build', "
                                "'__pycache__' and 'node_modules', are not searched)")
        else:
            self.rep.error("E124", None, f"the search path holds {pr.why}; the search stopped in '{shown}'",
                           help=f"it was searching through {where}. A search folder is searched with all its "
                                "subfolders: list the folders that hold the documents (onika.yaml, ONIKA_PATH), "
                                f"not one above them (at most {MAX_DOCUMENTS} documents and {MAX_ENTRIES} files "
                                "and folders in all)")

    def _project_shown(self) -> str:
        return self.shown(self.project_file) if self.project_file else "onika.yaml"

    def _where_looked(self) -> str:
        return "searched " + describe(self.search_dirs, self.shown)

    def resolve(self, kind: str, name: str, pos: Optional[Pos]) -> Optional[Path]:
        """The one file that defines this name, or None (reporting E010 or E011)."""
        files = self.index().get((kind, name), [])
        if len(files) == 1:
            return files[0]
        if not files:
            here = pos.file if pos else None  # never suggest the document that makes the reference
            names = [n for (k, n), fs in self.index().items() if k == kind and not any(self.shown(f) == here for f in fs)]
            unused = len(self.library_entries) - len(self.libraries) if self.use_lock else 0
            self.rep.error("E010", pos, f"no {KIND_WORDS[kind]} named '{name}'{suggest(name, names)}",
                           help=self._where_looked() + f" for '{documents.expected_file_name(kind, name)}'"
                           + (f"; {unused} of the project's libraries could not be used (see the error at "
                              f"{self._project_shown()})" if unused else ""))
            return None
        self.rep.error("E011", pos, f"{KIND_WORDS[kind]} name '{name}' is ambiguous: {len(files)} files define it",
                       notes=[Note(Pos(self.shown(f), 1, 1), self._defined_here(f)) for f in files],
                       help="rename one of them, or take one folder off the search path (onika.yaml, ONIKA_PATH)")
        return None

    def _defined_here(self, f: Path) -> str:
        use = self.library_of(f) if self.libraries else None
        return f"defined here (library '{use.library.name}', {use.locked.url} at {use.locked.commit[:12]})" \
            if use else "defined here"

    def types(self) -> dict[str, list[tuple[ObjectType, Path]]]:
        if self._types is None:
            self._types = {}
            for f in self.index().get(("types", "*"), []):
                loaded = self.load(f)
                if loaded.kind == "types" and loaded.decl is not None:
                    module_rules.object_types(loaded.decl, self.rep)
                    for t in loaded.decl:
                        lst = self._types.setdefault(t.name, [])
                        if not any(p == f for _, p in lst):
                            lst.append((t, f))
        return self._types

    def object_type(self, name: str, pos: Optional[Pos]) -> Optional[ObjectType]:
        found = self.types().get(name, [])
        if len(found) == 1:
            return found[0][0]
        if not found:
            self.rep.error("E010", pos, f"no object type named '{name}'{suggest(name, self.types())}",
                           help=self._where_looked() + " (object types are read from every *.types.yaml file)")
            return None
        self.rep.error("E011", pos, f"object type name '{name}' is ambiguous: {len(found)} type files define it",
                       notes=[Note(t.pos, self._defined_here(f)) for t, f in found],
                       help="rename one of them, or take one folder off the search path (onika.yaml, ONIKA_PATH)")
        return None

    # --- checked documents -------------------------------------------------

    def module_at(self, path: Path) -> Optional[Module]:
        path = self.real_path(path)
        if path in self._modules:
            return self._modules[path]
        self._modules[path] = None
        loaded = self.load(path)
        m = loaded.decl if loaded.kind == "module" else None
        if m is None:
            if loaded.kind not in (None, "module"):
                self._wrong_kind(loaded, "module")
            return None
        before = self.rep.error_count
        for rule in module_rules.MODULE_RULES:
            rule(m, self.rep)
        m = self._with_object_types(m)
        ok = m is not None and self.rep.error_count == before
        self._modules[path] = m if ok else None
        return self._modules[path]

    def checked_modules(self) -> list[Module]:
        """The modules checked so far without an error, by name."""
        return sorted((m for m in self._modules.values() if m is not None), key=lambda m: m.name)

    def _with_object_types(self, m: Module) -> Optional[Module]:
        """Object-filled modifiers take their element type and shape from the object type."""
        if not any(mod.object_type for mod in m.modifiers):
            return m  # nothing to fill in: the module as it is (replace would make an equal copy)
        mods = []
        for mod in m.modifiers:
            if mod.object_type:
                t = self.object_type(mod.object_type, mod.object_pos or mod.pos)
                if t is None:
                    return None
                mod = dataclasses.replace(mod, type=t.element, shape=t.shape, min=t.min, max=t.max, unit=t.unit,
                                          object_file=t.file)
            mods.append(mod)
        return dataclasses.replace(m, modifiers=tuple(mods))

    def _wrong_kind(self, loaded: Loaded, want: str) -> None:
        self.rep.error("E002", loaded.source.root.get("kind").pos if loaded.source.root is not None else None,
                       f"this file is found as a {want} by its name, but its kind is '{loaded.kind}'",
                       help=f"set 'kind: {want}', or rename the file")

    def module(self, name: str, pos: Optional[Pos]) -> Optional[Module]:
        path = self.resolve("module", name, pos)
        return self.module_at(path) if path else None

    def job_at(self, path: Path) -> Optional[Job]:
        path = self.real_path(path)
        if path in self._jobs:
            return self._jobs[path]
        self._jobs[path] = None
        loaded = self.load(path)
        if loaded.kind != "job" or loaded.decl is None:
            if loaded.kind not in (None, "job"):
                self._wrong_kind(loaded, "job")
            return None
        self._jobs[path] = job_rules.check_job(loaded.decl, self.module, self.rep, self.model)
        return self._jobs[path]

    def job(self, name: str, pos: Optional[Pos]) -> Optional[Job]:
        path = self.resolve("job", name, pos)
        return self.job_at(path) if path else None

    def app_at(self, path: Path, chain: tuple = ()) -> Optional[Application]:
        """The checked application in this file. Each application it uses,
        however deep, is checked first, once, and reused wherever it is used
        (the result of a check depends on the document alone). The nesting
        is walked with a stack of our own, not by recursion, since its depth
        is the author's (E120 bounds it once it is known). chain: the
        (application, icon position) pairs this one is used through."""
        path = self.real_path(path)
        if path in self._apps:
            return self._apps[path]
        frames: list[_Frame] = []
        on_stack: dict[str, int] = {}  # application name -> its first frame, for E066
        outer = {c[0] for c in chain}

        def enter(p: Path) -> None:
            loaded = self.load(p)
            self._apps[p] = None  # also while checking: a re-entry is a nesting cycle (E066, by name)
            if loaded.kind != "application" or loaded.decl is None:
                if loaded.kind not in (None, "application"):
                    self._wrong_kind(loaded, "application")
                return
            decl = loaded.decl
            on_stack.setdefault(decl.name, len(frames))
            frames.append(_Frame(p, decl, iter([(i.name, i.pos) for s in decl.subsystems for i in s.icons
                                                if i.kind == "app"])))

        def nested(name: str, pos: Pos) -> Optional[Application]:
            """check_app's lookup for the application at the top of the stack."""
            if name in on_stack or name in outer:
                cycle = chain + tuple((f.decl.name, f.at) for f in frames[:-1]) + ((frames[-1].decl.name, pos),)
                app_rules.nesting_cycle(name, pos, cycle, self.rep)
                return None
            p = self.resolve("application", name, pos)
            if p is None:
                return None
            p = self.real_path(p)
            if p not in self._apps:  # not reached: the walk below checked every one it could resolve
                return self.app_at(p, chain + tuple((f.decl.name, f.at) for f in frames))
            return self._apps[p]

        enter(path)
        while frames:
            f = frames[-1]
            icon = next(f.icons, None)
            if icon is not None:
                name, f.at = icon
                if name in on_stack or name in outer:
                    continue  # a nesting cycle: check_app reports it
                p = self._only_file("application", name)  # else check_app reports E010 or E011
                if p is not None and self.real_path(p) not in self._apps:
                    enter(self.real_path(p))
                continue
            self._apps[f.path] = app_rules.check_app(f.decl, self.job, self.object_type, nested, self.rep,
                                                           self.model)
            frames.pop()
            if on_stack.get(f.decl.name) == len(frames):
                del on_stack[f.decl.name]
        return self._apps[path]

    def _only_file(self, kind: str, name: str) -> Optional[Path]:
        """The file that defines this name when there is exactly one, without a word."""
        files = self.index().get((kind, name), [])
        return files[0] if len(files) == 1 else None

    def app(self, name: str, pos: Optional[Pos], chain: tuple = ()) -> Optional[Application]:
        if app_rules.nesting_cycle(name, pos, chain, self.rep):
            return None
        path = self.resolve("application", name, pos)
        return self.app_at(path, chain) if path else None

    # --- top level ------------------------------------------------------------

    def check_file(self, path: Path) -> Union[Module, Job, Application, tuple, None]:
        """Check one document named by the user, with everything it uses."""
        loaded = self.load(path)
        if loaded.decl is None:
            return None
        if loaded.kind == "module":
            return self.module_at(path)
        if loaded.kind == "types":
            self.types()
            module_rules.object_types(loaded.decl, self.rep)
            return loaded.decl
        if loaded.kind == "job":
            return self.job_at(path)
        if loaded.kind == "application":
            app = self.app_at(path)
            if app is not None:
                self.report_gaps(app)
                from .plan import check_program   # the program-level rules (plan.py, rules/program.py): build never finds more
                check_program(app, self.rep)
            return app
        return None

    def report_gaps(self, app: Application) -> None:
        """W001 for each gap of an application the user named; W002 for each
        variable one of its subsystems reads from others that none writes."""
        for sub, var, job, x in app_rules.external_writers(app) if len(app.subsystems) == 1 else ():
            self.rep.warning("W002", sub.pos, f"subsystem '{sub.name}' reads '{var}' from another subsystem "
                             f"(external in job '{job.name}'), but no other subsystem of '{app.name}' writes it",
                             notes=[Note(x.readers[0].pos, f"read by task '{x.readers[0].task}'")],
                             help="such an application can be used inside one that writes it, but not built")
        for g in app.gaps:
            self.rep.warning("W001", g.pos, f"gap: '{g.action}' needs a '{g.type}' object after it",
                             help=f"application '{app.name}' is incomplete: it can be used as an icon in another "
                                  "application, but not built, until an object fills each gap")


def folder_problem(path: str) -> Optional[str]:
    """Why a folder named on the search path cannot be used, or None. A
    folder that is not there is not a problem: it is skipped, as before."""
    if "\x00" in path:
        return "it holds a NUL character"
    if not path:
        return None
    try:
        os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as e:
        if e.errno == errno.ELOOP:  # a loop of links: the search path says so (E122)
            return None
        return e.strerror or str(e)
    return None


def collect_inputs(args: list[str]) -> tuple[list[Path], list[str]]:
    """Files named on the command line; folders stand for the documents in them.
    Returns (files, problems): a message for each argument that is not there
    and each folder that cannot be listed."""
    files: list[Path] = []
    problems: list[str] = []
    for a in args:
        p = Path(a)
        try:
            mode = os.stat(p).st_mode
        except (FileNotFoundError, NotADirectoryError):
            problems.append(f"no such file or folder: {a}")
            continue
        except (OSError, ValueError) as e:
            if getattr(e, "errno", None) == errno.ELOOP:  # a loop of links: reading it says so (E122)
                files.append(p)
                continue
            problems.append(f"cannot use {short_path(a)}: {getattr(e, 'strerror', None) or e}")
            continue
        if stat.S_ISDIR(mode):
            def unlisted(e: OSError) -> None:
                problems.append(f"cannot list folder {e.filename}: {e.strerror} (make it readable, "
                                "or name the documents in it)")
            for top, dirs, names in os.walk(p, onerror=unlisted):
                dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d not in ("build", "__pycache__"))
                files.extend(Path(top) / n for n in sorted(names) if kind_of_file(n))
        else:
            files.append(p)  # a file, or something else that reading it says more about (E007)
    return files, problems
