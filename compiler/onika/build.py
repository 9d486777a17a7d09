"""Stage 7: write the generated sources and compile them, with the module
library and the runtime, into one standalone executable.

This is the only stage besides the CLI that touches files or runs programs.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
from pathlib import Path
from typing import Optional

from .diagnostics import Reporter
from .emit import module_header, program_c
from .plan import Plan
from .search import ONIKA_HOME

RUNTIME = ONIKA_HOME / "runtime"
C_FLAGS = ["-std=c11", "-Wall", "-Wextra", "-Werror", "-O2"]
CXX_FLAGS = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-O2"]


def write_sources(plan: Plan, out: Path) -> list[Path]:
    """DIR/APP.c and DIR/include/NAME.ports.h; returns the files written."""
    (out / "include").mkdir(parents=True, exist_ok=True)
    files = [out / f"{plan.name}.c"]
    files[0].write_text(program_c(plan), encoding="utf-8")
    for m in plan.modules:
        h = out / "include" / f"{m.name}.ports.h"
        h.write_text(module_header(m), encoding="utf-8")
        files.append(h)
    return files


def _run(cmd: list[str], what: str, rep: Reporter, pos=None) -> bool:
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        rep.error("E084", pos, f"{what}: cannot run {cmd[0]}: {e.strerror}",
                  help="install a C compiler (make run installs gcc), or set CC")
        return False
    if r.returncode != 0:
        out = (r.stderr or r.stdout).strip().splitlines()
        shown = "\n".join(out[:30]) + ("\n..." if len(out) > 30 else "")
        rep.error("E084", pos, f"{what} failed:\n{shown}",
                  help=f"the command was: {' '.join(shlex.quote(c) for c in cmd)}")
        return False
    return True


def _pkg_config(pkgs: list[str], flag: str, rep: Reporter, pos) -> Optional[list[str]]:
    if not pkgs:
        return []
    try:
        r = subprocess.run(["pkg-config", flag, *pkgs], capture_output=True, text=True)
    except OSError:
        rep.error("E084", pos, "pkg-config is not installed", help="install pkg-config")
        return None
    if r.returncode != 0:
        rep.error("E084", pos, f"pkg-config {flag} {' '.join(pkgs)} failed: {r.stderr.strip()}",
                  help="install the development package that provides it")
        return None
    return shlex.split(r.stdout)


SANITIZERS = {
    "address": ["-fsanitize=address,undefined", "-fno-omit-frame-pointer", "-fno-sanitize-recover=all"],
    "thread": ["-fsanitize=thread"],
}


def build(plan: Plan, out: Path, rep: Reporter, sanitize: Optional[str] = None) -> Optional[Path]:
    """Build the program into out/; returns the executable, or None after reporting.
    sanitize: None, "address" (AddressSanitizer with UndefinedBehaviorSanitizer) or
    "thread" (ThreadSanitizer): everything, the runtime included, is built with it."""
    out.mkdir(parents=True, exist_ok=True)
    write_sources(plan, out)
    cc = os.environ.get("CC", "cc")
    cxx = os.environ.get("CXX", "c++")
    san = SANITIZERS[sanitize] if sanitize else []
    rt_build = RUNTIME / "build" / (f"san-{sanitize}" if sanitize else "")
    make = ["make", "-s", "-C", str(RUNTIME)]
    if sanitize:
        make += [f"BUILD={rt_build.relative_to(RUNTIME)}", f"OPT=-O1 -g {' '.join(san)}", str(rt_build.relative_to(RUNTIME) / "libonika_rt.a")]
    if not _run(make, "building the runtime (make -C runtime)", rep):
        return None
    include = ["-I", str(RUNTIME / "include"), "-I", str(out / "include")]
    objs: list[str] = []
    libs: list[str] = []
    pkgs: list[str] = []
    cplusplus = False
    obj_dir = out / "obj"
    for m in plan.modules:
        mdir = Path(m.dir)
        mpkgs = list(m.pkg_config)
        cflags = _pkg_config(mpkgs, "--cflags", rep, m.pos)
        if cflags is None:
            return None
        for src in m.sources:
            is_cxx = not src.endswith(".c")
            cplusplus |= is_cxx
            obj = obj_dir / m.name / (Path(src).name + ".o")
            obj.parent.mkdir(parents=True, exist_ok=True)
            cmd = [cxx if is_cxx else cc, *(CXX_FLAGS if is_cxx else C_FLAGS), *san, *include, *cflags,
                   "-c", str(mdir / src), "-o", str(obj)]
            if not _run(cmd, f"compiling {src} of module '{m.name}'", rep, m.pos):
                return None
            objs.append(str(obj))
        libs += [f"-l{lib}" for lib in m.libraries if f"-l{lib}" not in libs]
        pkgs += [p for p in mpkgs if p not in pkgs]
    prog_obj = obj_dir / f"{plan.name}.o"
    if not _run([cc, *C_FLAGS, *san, *include, "-c", str(out / f"{plan.name}.c"), "-o", str(prog_obj)],
                f"compiling the generated {plan.name}.c", rep):
        return None
    plibs = _pkg_config(pkgs, "--libs", rep, None)
    if plibs is None:
        return None
    exe = out / plan.name
    link = [cxx if cplusplus else cc, *san, "-o", str(exe), str(prog_obj), *objs, str(rt_build / "libonika_rt.a"),
            *libs, *plibs, "-lpthread", "-lm"]
    if not _run(link, f"linking {exe.name}", rep):
        return None
    return exe


