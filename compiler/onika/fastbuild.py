"""The no-op build: `onika build` (or `onika run`) of an application whose
last build is up to date, without checking its documents again.

A full build (cli.py's _build: check, plan, build.py) ends by writing a
fingerprint into the output folder (FILE, listed in the build's manifest
like every file it writes): the files and folders the result depends on,
each with its size and modification time, and the settings it was built
with.  The next `onika build APP -o DIR` reads it before anything heavy is
imported (jsonschema, Jinja2, the rules: most of a check's time) and takes
the short way only when all of this holds:

  - the same command: the application as given, the output folder, the
    sanitizer, the current folder;
  - the same environment (ONIKA_PATH, ROS_PACKAGE_PATH, CC, CXX, PATH, the
    cache's location) and the same Python;
  - every file of Onika itself (the compiler, its templates and schemas, the
    runtime's sources and the runtime library built from them) unchanged;
  - every folder of the search path holding the same documents, unchanged
    (so a new document that would shadow another one, E011, is seen), and
    onika.yaml and onika.lock where they were (or still absent);
  - every source of the program (plan.sources: the documents it was built
    from, the robot's URDF) unchanged;
  - ninja has no work (`ninja -n`).

Then it says "onika: built DIR/APP (up to date)", as the full build would,
and `run` starts the program.  Anything else takes the full build, which
checks everything again.  A change that keeps a file's size and time (a
copy with `cp -p` of another file of the same size) is not seen; nor is a
robot mesh removed since (the program then says so at start-up).
ONIKA_NO_FAST=1 turns the short way off; ONIKA_FAST_REPORT=1 makes it say
when it is taken.  Standard library only.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Iterable, Optional

FILE = ".onika-fast"
VERSION = 1
ENV = ("ONIKA_PATH", "ROS_PACKAGE_PATH", "CC", "CXX", "PATH", "ONIKA_CACHE", "XDG_CACHE_HOME", "HOME")
DOC_SUFFIXES = (".module.yaml", ".job.yaml", ".app.yaml", ".types.yaml")


def _stat(path: str) -> list:
    """[size, mtime_ns] of a file, or None when it is not there."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return [st.st_size, st.st_mtime_ns]


def _walk(root: str, recursive: bool) -> list:
    """Every document (and onika.yaml, onika.lock) under root, sorted, with
    its [size, mtime_ns].  Other files are not a check's inputs: a module's
    sources are ninja's (their depfiles), a robot's URDF a plan source; and
    an output folder inside the project changes with every build."""
    def keep(name: str) -> bool:
        return name.endswith(DOC_SUFFIXES) or name in ("onika.yaml", "onika.lock")
    out = []
    if recursive:
        for d, dirs, files in os.walk(root, followlinks=True):
            dirs.sort()
            out += [[os.path.join(d, f), _stat(os.path.join(d, f))] for f in sorted(files) if keep(f)]
    else:
        try:
            names = sorted(os.listdir(root))
        except OSError:
            return [[root, "absent"]]
        out = [[os.path.join(root, f), _stat(os.path.join(root, f))] for f in names if keep(f)]
    return out


def _own_files() -> list[str]:
    """Onika's own files whose change changes a build: the package (with its
    templates, and the schemas, runtime and library when installed), and, in
    a clone, the schemas and the runtime's sources."""
    from . import resources  # light: paths only
    roots = [Path(__file__).resolve().parent, resources.SCHEMAS, resources.RUNTIME / "include",
             resources.RUNTIME / "src"]
    files = []
    for r in roots:
        for d, dirs, names in os.walk(r):
            dirs[:] = sorted(x for x in dirs if x != "__pycache__")
            files += [os.path.join(d, n) for n in sorted(names) if not n.endswith(".pyc")]
    return sorted(set(files))


def inputs(app_arg: str, out: Path, sanitize: Optional[str], search: Iterable[tuple[str, bool]],
           sources: Iterable[str], project_file: Optional[str], runtime_lib: str) -> dict:
    """What a build depends on (see the module's docstring), to be hashed."""
    here = os.getcwd()
    anc, d = [], os.path.abspath(os.path.dirname(os.path.abspath(app_arg)) if os.path.exists(app_arg) else here)
    while True:  # where onika.yaml could be found, nearest first
        anc += [os.path.join(d, "onika.yaml"), os.path.join(d, "onika.lock")]
        parent = os.path.dirname(d)
        if parent == d:
            break
        d = parent
    return {
        "version": VERSION, "python": sys.executable, "cwd": here, "app": app_arg,
        "out": str(out.resolve()), "sanitize": sanitize or "",
        "env": {k: os.environ.get(k) for k in ENV},
        "search": [[p, rec] for p, rec in search],
        "sources": sorted(sources), "project": project_file or "", "anc": anc, "runtime_lib": runtime_lib,
    }


def digest(inp: dict) -> str:
    """The fingerprint of what inp names, as the files are now."""
    h = hashlib.sha256(json.dumps(inp, sort_keys=True).encode())
    state = {
        "own": [[f, _stat(f)] for f in _own_files()],
        "search": [_walk(p, rec) for p, rec in inp["search"]],
        "sources": [[f, _stat(f)] for f in inp["sources"]],
        "anc": [[f, _stat(f)] for f in inp["anc"]],
        "runtime_lib": _stat(inp["runtime_lib"]),
    }
    h.update(json.dumps(state, sort_keys=True).encode())
    return h.hexdigest()


def record(inp: dict, program: str) -> str:
    """The text of FILE for a build of PROGRAM (the plan's name) that just succeeded."""
    return json.dumps({"inputs": inp, "digest": digest(inp), "program": program}, sort_keys=True, indent=1) + "\n"


def _ninja() -> Optional[str]:
    for name in ("ninja", "ninja-build"):
        for d in os.environ.get("PATH", "").split(os.pathsep):
            p = os.path.join(d or ".", name)
            if os.path.isfile(p) and os.access(p, os.X_OK):
                return p
    return None


def up_to_date(app_arg: str, out_arg: Optional[str], sanitize: Optional[str]) -> Optional[Path]:
    """The program, when the last build in the output folder is up to date
    (the short way may be taken); None otherwise (take the full build)."""
    if os.environ.get("ONIKA_NO_FAST") == "1":
        return None
    if out_arg:
        out = Path(out_arg)
    else:  # the full build's default, build/NAME: NAME is the file's (an application is found by its name)
        base = os.path.basename(app_arg)
        name = base[:-len(".app.yaml")] if base.endswith(".app.yaml") else base
        if not name.isidentifier():
            return None
        out = Path("build") / name
    try:
        rec = json.loads((out / FILE).read_text())
        inp = rec["inputs"]
        if (inp.get("version") != VERSION or inp.get("app") != app_arg or inp.get("out") != str(out.resolve())
                or inp.get("sanitize") != (sanitize or "") or inp.get("cwd") != os.getcwd()
                or inp.get("python") != sys.executable or inp.get("env") != {k: os.environ.get(k) for k in ENV}):
            return None  # another command, Python or environment: the recorded inputs say nothing of this one
        if digest(inp) != rec["digest"]:
            return None
    except (OSError, ValueError, KeyError, TypeError):
        return None
    ninja = _ninja()
    if ninja is None:
        return None
    try:
        r = subprocess.run([ninja, "-C", str(out), "-n"], capture_output=True, text=True)
    except OSError:
        return None
    if r.returncode != 0 or "no work to do" not in r.stdout:
        return None
    name = rec.get("program")
    if not name:
        return None
    exe = out / name
    return exe if os.access(exe, os.X_OK) else None


def shown(path: Path) -> str:
    """As check.Workspace.shown: relative to the current folder when under it."""
    try:
        rel = os.path.relpath(path.resolve(), os.getcwd())
    except ValueError:
        return str(path)
    return rel if not rel.startswith("..") else str(path.resolve())
