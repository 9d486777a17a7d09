"""Name resolution: where modules, types, jobs and applications are found.

The search path, in order:
  1. the folder of each file named on the command line;
  2. the project's folders: the 'search' list of the nearest onika.yaml
     above the first input (or the current folder);
  3. each folder in the ONIKA_PATH environment variable (':'-separated),
     the counterpart of the seed's remote file systems;
  4. Onika's own module library (modules/ beside the compiler).
Folders in 2-4 are searched with their subfolders. A document is found by
its file name: NAME.module.yaml, NAME.job.yaml, NAME.app.yaml; object types
are read from every *.types.yaml file. A name found in two different files
is ambiguous (E011): nothing on the path silently shadows anything else.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional

ONIKA_HOME = Path(__file__).resolve().parent.parent.parent
SUFFIXES = {".module.yaml": "module", ".module.yml": "module", ".job.yaml": "job", ".job.yml": "job",
            ".app.yaml": "application", ".app.yml": "application",
            ".types.yaml": "types", ".types.yml": "types"}
MAX_FILES = 20_000  # a search folder this big is a mistake (the root folder, say)


def kind_of_file(name: str) -> Optional[tuple[str, str]]:
    """(kind, name) from a file name, or None for other files."""
    for suffix, kind in SUFFIXES.items():
        if name.endswith(suffix) and len(name) > len(suffix):
            return kind, name[: -len(suffix)]
    return None


@dataclass(frozen=True)
class SearchDir:
    path: Path
    origin: str        # "input", "project", "ONIKA_PATH" or "library"
    recursive: bool


def find_project_file(start: Path) -> Optional[Path]:
    start = Path(os.path.realpath(start))  # not resolve(): a link loop is said when it is read (E007)
    d = start if start.is_dir() else start.parent
    for p in [d, *d.parents]:
        f = p / "onika.yaml"
        if f.is_file():
            return f
    return None


def build_search_path(inputs: Iterable[Path], project_dirs: Iterable[Path], env: Optional[str]) -> tuple[SearchDir, ...]:
    dirs: list[SearchDir] = []
    seen: set = set()

    def add(p: Path, origin: str, recursive: bool) -> None:
        try:
            rp = p.resolve()
            if (rp, recursive) in seen or (rp, True) in seen or not rp.is_dir():
                return
        except (OSError, ValueError, RuntimeError):  # the workspace says why (E134)
            return
        key = (rp, recursive)
        seen.add(key)
        dirs.append(SearchDir(rp, origin, recursive))

    for p in inputs:
        add(p if p.is_dir() else p.parent, "input", p.is_dir())
    for p in project_dirs:
        add(p, "project", True)
    for part in (env or "").split(os.pathsep):
        if part.strip():
            add(Path(part.strip()), "ONIKA_PATH", True)
    add(ONIKA_HOME / "modules", "library", True)
    return tuple(dirs)


def scan(dirs: tuple[SearchDir, ...], errors: Optional[list] = None) -> dict[tuple[str, str], list[Path]]:
    """(kind, name) -> files, in search-path order; types files under ('types', '*').
    errors: gets (folder, OSError) for each search folder that cannot be listed."""
    found: dict[tuple[str, str], list[Path]] = {}
    count = 0
    for d in dirs:
        # a search folder that can be entered but not listed is said, not skipped (its subfolders are skipped)
        def unlisted(e: OSError, d=d) -> None:
            if errors is not None and e.filename == str(d.path):
                errors.append((d.path, e))
        if d.recursive:
            walker = os.walk(d.path, onerror=unlisted)
        else:
            try:
                walker = [(str(d.path), [], os.listdir(d.path))]
            except OSError as e:
                unlisted(e)
                continue
        for top, subdirs, files in walker:
            subdirs[:] = sorted(s for s in subdirs if not s.startswith(".") and s not in ("build", "__pycache__", "node_modules"))
            for f in sorted(files):
                k = kind_of_file(f)
                if not k:
                    continue
                count += 1
                if count > MAX_FILES:
                    return found
                kind, name = k
                key = ("types", "*") if kind == "types" else (kind, name)
                # top is a real path (a resolved search folder, and os.walk does not
                # enter linked folders), so only a linked file needs resolving
                p = Path(top) / f
                if os.path.islink(p):
                    p = Path(os.path.realpath(p))  # not resolve(): a link loop is read (E007), not raised
                lst = found.setdefault(key, [])
                if p not in lst:
                    lst.append(p)
    return found


def describe(dirs: tuple[SearchDir, ...], shown) -> str:
    return "; ".join(f"{shown(d.path)}/ ({d.origin})" for d in dirs)
