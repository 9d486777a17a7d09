"""Name resolution: where modules, types, jobs and applications are found.

The search path, in order:
  1. the folder of each file named on the command line;
  2. the project's folders: the 'search' list of the nearest onika.yaml
     above the first input (or the current folder);
  2b. the project's libraries from other sites (onika.yaml's 'libraries'),
     each the folder of its locked commit in the cache (libraries.py), in
     the order onika.yaml lists them: after the project's own folders,
     which are what the user is working on, and before ONIKA_PATH, which
     differs from machine to machine while the lock does not;
  3. each folder in the ONIKA_PATH environment variable (':'-separated),
     the counterpart of the seed's remote file systems;
  4. Onika's own module library (modules/ beside the compiler).
Folders in 2-4 are searched with their subfolders. A document is found by
its file name: NAME.module.yaml, NAME.job.yaml, NAME.app.yaml; object types
are read from every *.types.yaml file. A name found in two different files
is ambiguous (E011): nothing on the path silently shadows anything else.

The scan lists each folder once (os.scandir), in one pass over the tree,
into a dict from (kind, name) to files, so it takes time in proportion to
what it lists. Nothing is skipped without a word: a folder it cannot list
(E123), a document name that is a symbolic link loop (E122) and a search
path past its limits (E124, MAX_DOCUMENTS documents or MAX_ENTRIES files
and folders) are reported, each naming the path. Only regular files are
read as documents (source.load_file); a FIFO or a device named like one
is refused when it is used (E007), never opened.
"""

from __future__ import annotations

import errno
import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional

from . import resources

ONIKA_HOME = resources.HOME  # its modules/ is the library (a clone's root, or the installed package's data)
SUFFIXES = {".module.yaml": "module", ".module.yml": "module", ".job.yaml": "job", ".job.yml": "job",
            ".app.yaml": "application", ".app.yml": "application",
            ".types.yaml": "types", ".types.yml": "types"}
MAX_DOCUMENTS = 100_000   # documents on the whole search path (E124): more is a mistake (the root folder, say)
MAX_ENTRIES = 1_000_000   # files and folders listed on the whole search path (E124), documents or not
SKIPPED = ("build", "__pycache__", "node_modules")  # subfolders never searched, besides those starting with '.'


def kind_of_file(name: str) -> Optional[tuple[str, str]]:
    """(kind, name) from a file name, or None for other files."""
    for suffix, kind in SUFFIXES.items():
        if name.endswith(suffix) and len(name) > len(suffix):
            return kind, name[: -len(suffix)]
    return None


@dataclass(frozen=True)
class SearchDir:
    path: Path
    origin: str        # "input", "project", "locked", "ONIKA_PATH" or "library"
    recursive: bool
    locked: str = ""   # origin "locked": the library's name in onika.yaml


@dataclass(frozen=True)
class Problem:
    """Something on the search path that could not be searched; check.py
    reports it (E122, E123, E124), naming `path`."""
    code: str
    path: Path          # the link, the folder, or the folder where the scan stopped
    origin: str         # the search folder's origin ("input", "ONIKA_PATH", ...)
    why: str            # the system's words (strerror), or the limit


def real_path(p: Path) -> Path:
    """os.path.realpath as a Path. Path.resolve() raises RuntimeError on a
    loop of symbolic links; this never raises, and a loop stays a link,
    which load_file reports as one (E122)."""
    return Path(os.path.realpath(p))


def find_project_file(start: Path) -> Optional[Path]:
    start = real_path(start)
    d = start if start.is_dir() else start.parent
    for p in [d, *d.parents]:
        f = p / "onika.yaml"
        if f.is_file():
            return f
    return None


def build_search_path(inputs: Iterable[Path], project_dirs: Iterable[Path], env: Optional[str],
                      problems: Optional[list] = None,
                      locked: Iterable[tuple[str, Path]] = ()) -> tuple[SearchDir, ...]:
    """The search folders, each once; a folder that does not exist is left
    out without a word (as in PATH), one that is a loop of symbolic links or
    cannot be looked at goes into `problems`."""
    dirs: list[SearchDir] = []
    seen: set = set()

    def add(p: Path, origin: str, recursive: bool, library: str = "") -> None:
        rp = real_path(p)
        try:
            is_dir = stat.S_ISDIR(os.stat(rp).st_mode)
        except OSError as e:
            if e.errno == errno.ELOOP and problems is not None:
                problems.append(Problem("E122", p, origin, e.strerror))
            elif e.errno not in (errno.ENOENT, errno.ENOTDIR) and problems is not None:
                problems.append(Problem("E123", p, origin, e.strerror))
            return
        key = (rp, recursive)
        if key in seen or (rp, True) in seen or not is_dir:
            return
        seen.add(key)
        dirs.append(SearchDir(rp, origin, recursive, library))

    for p in inputs:
        add(p if os.path.isdir(p) else p.parent, "input", os.path.isdir(p))  # isdir never raises
    for p in project_dirs:
        add(p, "project", True)
    for name, p in locked:     # the libraries of onika.lock (2b above)
        add(p, "locked", True, name)
    for part in (env or "").split(os.pathsep):
        if part.strip():
            add(Path(part.strip()), "ONIKA_PATH", True)
    add(ONIKA_HOME / "modules", "library", True)
    return tuple(dirs)


def scan(dirs: tuple[SearchDir, ...]) -> tuple[dict[tuple[str, str], list[Path]], list[Problem]]:
    """(kind, name) -> files, in search-path order, types files under
    ('types', '*'); and what could not be searched. Each folder is listed
    once, in the order os.walk would take (a folder's documents, then its
    subfolders by name), with a stack of our own; linked folders are not
    entered, as os.walk does not enter them."""
    found: dict[tuple[str, str], list[Path]] = {}
    have: set = set()      # (key, path) already in found: a folder may be on the path twice
    problems: list[Problem] = []
    documents = entries = 0
    for d in dirs:
        stack = [str(d.path)]
        while stack:
            top = stack.pop()
            try:
                with os.scandir(top) as it:
                    listed = sorted(it, key=lambda e: e.name)
            except OSError as e:
                problems.append(Problem("E123", Path(top), d.origin, e.strerror or str(e)))
                continue
            entries += len(listed)
            if entries > MAX_ENTRIES:
                problems.append(Problem("E124", Path(top), d.origin, f"more than {MAX_ENTRIES} files and folders"))
                return found, problems
            subdirs = []
            for e in listed:
                name = e.name
                try:
                    is_dir = e.is_dir()         # through a link, as os.walk has it
                except OSError:
                    is_dir = False              # a loop of links, say: a file, for what follows
                if is_dir:
                    if d.recursive and not name.startswith(".") and name not in SKIPPED and not e.is_symlink():
                        subdirs.append(e.path)
                    continue
                k = kind_of_file(name)
                if not k:
                    continue
                # top is a real path (a resolved search folder, and linked folders
                # are not entered), so only a linked file needs resolving
                p = Path(e.path)
                if e.is_symlink():
                    try:
                        os.stat(p)
                    except OSError as err:
                        if err.errno == errno.ELOOP:
                            problems.append(Problem("E122", p, d.origin, err.strerror))
                            continue
                    p = real_path(p)            # a dangling link stays: reading it says why not
                kind, name = k
                key = ("types", "*") if kind == "types" else (kind, name)
                if (key, p) in have:
                    continue
                documents += 1
                if documents > MAX_DOCUMENTS:
                    problems.append(Problem("E124", Path(top), d.origin, f"more than {MAX_DOCUMENTS} documents"))
                    return found, problems
                have.add((key, p))
                found.setdefault(key, []).append(p)
            stack.extend(reversed(subdirs))
    return found, problems


def describe(dirs: tuple[SearchDir, ...], shown) -> str:
    return "; ".join(f"{shown(d.path)}/ ({f'library {d.locked}' if d.locked else d.origin})" for d in dirs)
