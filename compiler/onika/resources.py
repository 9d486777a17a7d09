"""Where Onika's own files are: the schemas, the templates, the runtime's
sources, the module library, and a writable place to build the runtime.

There are two layouts, with the same folders under one home:

  - a clone (or its editable install): the repository's root, with
    schemas/, runtime/ and modules/ beside compiler/;
  - an installed wheel: the package's data folder onika/_home/, which the
    wheel's build copies those three folders into (pyproject.toml's
    package-dir and package-data).

Every lookup of these files goes through this module. The runtime's build
is the one thing written: in a clone into runtime/build, as `make -C
runtime` does; installed, site-packages may be read-only, so into
$XDG_CACHE_HOME/onika/runtime-HASH (default ~/.cache/onika), where HASH is
that of the runtime's sources, so that another version's build is never
reused.
"""

from __future__ import annotations

import hashlib
import os
from functools import lru_cache
from pathlib import Path
from typing import Optional

PACKAGE = Path(__file__).resolve().parent
_INSTALLED = PACKAGE / "_home"


def installed() -> bool:
    """True for a wheel's install, False in a clone."""
    return (_INSTALLED / "schemas").is_dir()


HOME = _INSTALLED if installed() else PACKAGE.parent.parent  # holds schemas/, runtime/, modules/
SCHEMAS = HOME / "schemas"          # *.schema.json
RUNTIME = HOME / "runtime"          # the cyclic executive's sources: include/, src/, Makefile
RUNTIME_INCLUDE = RUNTIME / "include"
MODULES = HOME / "modules"          # the module library (searched last)
COMMON = MODULES / "common"         # the library's shared code and tools
TEMPLATES = PACKAGE / "templates"   # Jinja2 templates of the generated C and of `onika new`


def cache_dir() -> Path:
    """$XDG_CACHE_HOME/onika, default ~/.cache/onika (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "onika"


@lru_cache(maxsize=None)
def _runtime_hash() -> str:
    """A hash of the runtime's sources (names and contents), 12 hex digits."""
    h = hashlib.sha256()
    for sub in ("Makefile", "include", "src"):
        p = RUNTIME / sub
        files = [p] if p.is_file() else sorted(f for f in p.rglob("*") if f.is_file())
        for f in files:
            h.update(f.relative_to(RUNTIME).as_posix().encode() + b"\0")
            h.update(f.read_bytes() + b"\0")
    return h.hexdigest()[:12]


def runtime_build(sanitize: Optional[str] = None) -> Path:
    """The folder libonika_rt.a is built in (make's BUILD), for a
    sanitizer's variant in a subfolder san-NAME."""
    base = RUNTIME / "build" if not installed() else cache_dir() / f"runtime-{_runtime_hash()}"
    return base / f"san-{sanitize}" if sanitize else base
