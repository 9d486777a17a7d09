"""Stage 7: write the generated sources and compile them, with the module
library and the runtime, into one standalone executable.

This is the only stage besides the CLI that touches files or runs programs.

The compiling is ninja's: the build writes DIR/build.ninja (and
DIR/compile_commands.json, for editors) and runs ninja in DIR, which
compiles only what changed (headers from the compiler's depfiles) and in
parallel. A generated file is written only when its bytes change, so a
rebuild after one modifier value changed recompiles the program's C file
alone. Module sources compile through objcache.py, the object cache shared
by every output folder. A compile that fails is still E084, naming the
module; a link that fails because a routine is missing is E170.

The output folder is onika's own: new, empty, or one that onika build made
before, which holds its manifest (MANIFEST) listing every file it wrote
there with the SHA-256 of its bytes. The build writes nothing else there,
never over a file that the manifest does not list or one changed since it
was written (E141), and refuses a folder that holds documents or sources
it did not write: -o naming a module's folder, say.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shlex
import shutil
import stat
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from . import __version__
from .cnames import ROUTINES
from .diagnostics import Reporter, short_path
from .emit import module_header, program_c
from .model import Module
from .plan import Plan
from .rules.modules import locate_sources
from . import resources
from .fastbuild import FILE as FAST_FILE
from .search import kind_of_file

# Where Onika's own files are (resources.py): every use of them in the build is here.
RUNTIME = resources.RUNTIME
LIBRARY = resources.MODULES               # Onika's own modules: always -Werror (E172)
OBJCACHE = Path(__file__).resolve().parent / "objcache.py"   # run by build.ninja, as a script

WARNINGS = ["-Wall", "-Wextra", "-Werror"]
C_STD, CXX_STD = "c11", "c++17"            # a module's build: std replaces its language's
C_FLAGS = [f"-std={C_STD}", *WARNINGS, "-O2"]
CXX_FLAGS = [f"-std={CXX_STD}", *WARNINGS, "-O2"]
# What the runtime itself links against: the operator's endpoint parses and
# writes JSON with Jansson (Debian libjansson-dev).
RUNTIME_LIBS = ["-ljansson", "-lpthread", "-lm"]

MANIFEST = ".onika-build"   # in the output folder: what onika wrote there
NINJA_LOGS = (".ninja_log", ".ninja_deps")   # ninja's own files there: listed, their digests not kept
SOURCE_SUFFIXES = (".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp")


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


FILE_MODE = 0o666 & ~_umask()  # what open() would give a new file (mkstemp gives 0600)


class OutputError(Exception):
    """A file of the output folder could not be written (E140)."""


def object_names(m: Module, sources: list[tuple[str, str]]) -> list[tuple[str, str, str]]:
    """(source as written, real path, object path in the output folder) for
    each source of a module: obj/MODULE/NAME.o, or obj/MODULE/I@NAME.o when
    two of its sources share a base name (a/x.c and b/x.c), so that no
    object overwrites another ('@' is in no source name)."""
    names = [os.path.basename(src) for src, _ in sources]
    return [(src, real, f"obj/{m.name}/{name}.o" if names.count(name) == 1 else f"obj/{m.name}/{i}@{name}.o")
            for i, ((src, real), name) in enumerate(zip(sources, names))]


def _sha256(path: Path) -> Optional[str]:
    """The digest of a regular file's bytes (a link is not followed), or None."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0))
    except OSError:
        return None
    with open(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        h = hashlib.sha256()
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
        return h.hexdigest()


class Output:
    """The output folder, and the only way the build writes into it: each
    file is recorded in the manifest, as pending (None) before it is
    written and with its digest once it is whole."""

    def __init__(self, root: Path, files: dict[str, Optional[str]]):
        self.root, self.files = root, files

    def path(self, rel: str) -> Path:
        return self.root / rel

    def _folder(self, rel: str) -> None:
        d = self.path(rel).parent
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise OutputError(f"cannot create the folder {short_path(d)}: {e.strerror or e}")

    def pending(self, rels: list[str]) -> None:
        """These files are about to be written: recorded first, so that a
        build stopped half-way leaves them to the next build."""
        for rel in rels:
            self.files[rel] = None
        self.save()

    def write_text(self, rel: str, text: str) -> Path:
        """Write a whole file: into a new file beside it, renamed over the
        old one (a link there is replaced, never followed)."""
        self._folder(rel)
        target = self.path(rel)
        data = text.encode("utf-8")
        digest = hashlib.sha256(data).hexdigest()
        if _sha256(target) == digest:   # the same bytes: left alone, so its mtime rebuilds nothing
            self.files[rel] = digest
            return target
        try:
            fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".onika-")
            try:
                os.fchmod(fd, FILE_MODE)
                with open(fd, "wb") as f:
                    f.write(data)
                os.replace(tmp, target)
            except BaseException:
                os.unlink(tmp)
                raise
        except OSError as e:
            raise OutputError(f"cannot write {short_path(target)}: {e.strerror or e}")
        self.files[rel] = digest
        return target

    def clear_link(self, rel: str) -> None:
        """A file that ninja's commands write: a link there (not onika's:
        prepare refuses one it recorded) is removed, never written through."""
        target = self.path(rel)
        self._folder(rel)
        try:
            if os.path.islink(target):
                os.unlink(target)
        except OSError as e:
            raise OutputError(f"cannot replace {short_path(target)}: {e.strerror or e}")

    def written(self, rel: str) -> None:
        self.files[rel] = _sha256(self.path(rel))

    def save(self) -> None:
        text = json.dumps({"onika": __version__, "files": dict(sorted(self.files.items()))}, indent=1) + "\n"
        try:
            fd, tmp = tempfile.mkstemp(dir=self.root, prefix=".onika-")
            os.fchmod(fd, FILE_MODE)
            with open(fd, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, self.root / MANIFEST)
        except OSError as e:
            raise OutputError(f"cannot write {short_path(self.root / MANIFEST)}: {e.strerror or e}")


def _e140(rep: Reporter, why: str) -> None:
    rep.error("E140", None, why, help="give -o a folder that can be created and written, for example build/APP")


def _e141(rep: Reporter, out: Path, why: str, help: Optional[str] = None) -> None:
    rep.error("E141", None, f"output folder {short_path(out)} {why}",
              help=help or "give -o a new or empty folder, or one that onika build made; onika never writes "
                           "over a file it did not generate")


def _read_manifest(out: Path) -> Optional[dict]:
    try:
        with open(out / MANIFEST, encoding="utf-8") as f:
            data = json.load(f)
        files = data["files"]
        if isinstance(files, dict) and all(isinstance(k, str) and (v is None or isinstance(v, str))
                                           for k, v in files.items()):
            return files
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return None


def _entries(out: Path) -> list[str]:
    """Every file and folder under out, relative, '/'-separated (links not followed)."""
    def unlisted(e: OSError) -> None:
        raise e
    found = []
    for top, dirs, files in os.walk(out, onerror=unlisted):
        rel = os.path.relpath(top, out)
        for n in sorted(dirs) + sorted(files):
            found.append(n if rel == "." else f"{rel}/{n}".replace(os.sep, "/"))
    return found


def prepare_output(out: Path, targets: list[str], rep: Reporter) -> Optional[Output]:
    """The output folder, made if new, once it is sure that writing the
    targets (paths relative to it) writes over nothing onika did not write
    there; None after reporting why not (E140, E141)."""
    try:
        st = os.stat(out)
    except (FileNotFoundError, NotADirectoryError):
        st = None
    except (OSError, ValueError) as e:
        _e140(rep, f"cannot use {short_path(out)} as the output folder: {getattr(e, 'strerror', None) or e}")
        return None
    if st is not None and not stat.S_ISDIR(st.st_mode):
        what = "a file" if stat.S_ISREG(st.st_mode) else "a device, a FIFO or a socket"
        _e140(rep, f"the output folder {short_path(out)} is {what}, not a folder")
        return None
    if st is None:
        try:
            out.mkdir(parents=True)
        except OSError as e:
            _e140(rep, f"cannot create the output folder {short_path(out)}: {e.strerror or e}")
            return None
        files: dict[str, Optional[str]] = {}
    else:
        try:
            present = _entries(out)
        except OSError as e:
            _e140(rep, f"cannot list the output folder {short_path(out)}: {e.strerror or e}")
            return None
        if MANIFEST in present:
            files = _read_manifest(out)
            if files is None:
                _e141(rep, out, f"has a manifest ({MANIFEST}) that cannot be read, so what onika wrote there "
                      "is not known", help="remove the folder (or its files) if it is an old build, or give -o "
                      "another folder")
                return None
        elif present:
            sources = [r for r in present if kind_of_file(os.path.basename(r)) or r.endswith(SOURCE_SUFFIXES)]
            listed = sorted(sources or present)
            shown = ", ".join(listed[:5]) + (f" and {len(listed) - 5} more" if len(listed) > 5 else "")
            _e141(rep, out, (f"holds documents or sources ({shown})" if sources else f"is not empty ({shown})") +
                  f" and onika did not make it (it has no {MANIFEST} manifest)",
                  help="give -o a new or empty folder; if this is a build of an older onika, remove it first")
            return None
        else:
            files = {}
        folders = {str(Path(t).parent).replace(os.sep, "/") for t in targets} - {"."}
        folders |= {"/".join(f.split("/")[:i]) for f in folders for i in range(1, f.count("/") + 1)}
        for rel in sorted(folders):
            p = out / rel
            if os.path.lexists(p) and (os.path.islink(p) or not p.is_dir()):
                _e141(rep, out, f"holds {rel}, which is not a folder that onika made (a file or a link)")
                return None
        for rel in present:
            p = out / rel
            if rel in files or rel in folders or rel == MANIFEST:
                continue
            if kind_of_file(os.path.basename(rel)) or rel.endswith(SOURCE_SUFFIXES) or rel in targets:
                _e141(rep, out, f"holds {rel}, which onika did not generate there",
                      help="move it away, or give -o another folder; a build folder holds only what onika writes")
                return None
        for rel in targets:
            want = files.get(rel)
            if want is not None and os.path.lexists(out / rel) and _sha256(out / rel) != want:
                _e141(rep, out, f"holds {rel}, which was changed since onika wrote it",
                      help="move it away if the change is to be kept; otherwise remove it and build again")
                return None
    try:  # a folder that cannot be written is found by trying (a read-only mount passes os.access)
        fd, tmp = tempfile.mkstemp(dir=out, prefix=".onika-")
        os.close(fd)
        os.unlink(tmp)
    except OSError as e:
        _e140(rep, f"cannot write in the output folder {short_path(out)}: {e.strerror or e}")
        return None
    files = {rel: digest for rel, digest in files.items() if os.path.lexists(out / rel)}
    return Output(out, files)


def source_targets(plan: Plan) -> list[str]:
    return [f"{plan.name}.c"] + [f"include/{m.name}.ports.h" for m in plan.modules]


def _write_sources(plan: Plan, output: Output) -> list[Path]:
    files = [output.write_text(f"{plan.name}.c", program_c(plan))]
    for m in plan.modules:
        files.append(output.write_text(f"include/{m.name}.ports.h", module_header(m)))
    return files


def write_sources(plan: Plan, out: Path, rep: Reporter) -> Optional[list[Path]]:
    """DIR/APP.c and DIR/include/NAME.ports.h; returns the files written, or
    None after reporting why the folder cannot take them (E140, E141)."""
    output = prepare_output(out, source_targets(plan), rep)
    if output is None:
        return None
    try:
        output.pending(source_targets(plan))
        files = _write_sources(plan, output)
        output.save()
        return files
    except OutputError as e:
        _e140(rep, str(e))
        return None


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


@dataclass(frozen=True)
class Compile:
    """One compiler run of the build: a module source, or the generated program."""
    obj: str                  # the object, relative to the output folder (where ninja runs)
    source: str               # the source's real path, or the generated file's relative one
    argv: tuple[str, ...]     # the compiler's command, without the depfile's options
    what: str                 # for a diagnostic: "compiling x.c of module 'm'"
    module: Optional[Module]  # None for the generated program (not cached)


@dataclass
class BuildStats:
    """What ninja did, for the command line to say: compiles run, objects
    taken from the cache, and whether anything at all was out of date."""
    compiled: int = 0
    cached: int = 0
    linked: bool = False
    up_to_date: bool = False


def _library_module(m: Module) -> bool:
    folder, lib = os.path.realpath(m.dir), os.path.realpath(LIBRARY)
    return folder == lib or folder.startswith(lib + os.sep)


def _turns_werror_off(flag: str) -> bool:
    return flag == "-w" or flag.startswith("-Wno-error")


def module_flags(m: Module, cxx: bool, rep: Reporter) -> tuple[list[str], list[str]]:
    """The compile flags of one of m's sources, as (before, after) the
    build's own (sanitizers, include folders, pkg-config): before, the
    default standard (or the descriptor's 'std' for the source's language),
    -Wall -Wextra -Werror -O2, the descriptor's 'include' folders and
    'defines'; after, its 'flags', so that they win. A module of Onika's own
    library gets -Werror once more after them, and may not turn warnings
    off (E172)."""
    std = C_STD if not cxx else CXX_STD
    if m.std and ("++" in m.std) == cxx:
        std = m.std
    before = [f"-std={std}", *WARNINGS, "-O2"]
    for inc in m.include:
        before += ["-I", os.path.normpath(os.path.join(m.dir, inc))]
    before += [f"-D{d}" for d in m.defines]
    after = list(m.flags)
    if _library_module(m):
        for i, f in enumerate(m.flags):
            if _turns_werror_off(f):
                rep.error("E172", m.flags_pos[i] if i < len(m.flags_pos) else m.pos,
                          f"module '{m.name}' of Onika's own library turns warnings as errors off ({f})",
                          help="the library's modules build with -Wall -Wextra -Werror: fix the warning in the "
                               "source, or move the module out of modules/ (a module of your own may use -Wno-error)")
        after.append("-Werror")
    return before, after


def _unwritable(path: str) -> bool:
    """A path that build.ninja cannot hold (ninja has no escape for a line break)."""
    return "\n" in path or "\r" in path


def _linked(output: "Output", m: Module, real: str, what: str) -> str:
    """The path under which the build names real, a file or folder of
    module m whose path build.ninja cannot hold: through a link that the
    build makes in the output folder, src/MODULE to the module's folder (so
    that a source's #include "x.h" still finds its neighbours), or
    src/MODULE@WHAT to the folder of something outside it."""
    folder = os.path.realpath(m.dir)
    inside = real == folder or real.startswith(folder + os.sep)
    rel = f"src/{m.name}" if inside else f"src/{m.name}@{what}"
    target = folder if inside else (real if os.path.isdir(real) else os.path.dirname(real))
    link = output.path(rel)
    output._folder(rel)
    try:
        if os.path.islink(link) and os.readlink(link) == target:
            pass
        else:
            if os.path.lexists(link):
                os.unlink(link)
            os.symlink(target, link)
    except OSError as e:
        raise OutputError(f"cannot make the link {short_path(link)}: {e.strerror or e}")
    output.files[rel] = None
    rest = os.path.relpath(real, target)
    return rel if rest == "." else f"{rel}/{rest}"


def _ninja_path(path: str) -> str:
    """A path on a build line of build.ninja."""
    return path.replace("$", "$$").replace(" ", "$ ").replace(":", "$:")


def _ninja_command(argv) -> str:
    """A command as a ninja variable's value: shell-quoted, '$' escaped."""
    return " ".join(shlex.quote(a) for a in argv).replace("$", "$$")


def ninja_file(name: str, compiles: list[Compile], link_inputs: list[str], link: list[str]) -> str:
    """build.ninja: each compile (module sources through the object cache,
    objcache.py), and the link; dependencies on headers from the
    compiler's depfiles. Deterministic: the same plan gives the same bytes."""
    objcache = _ninja_command([sys.executable, "-S", str(OBJCACHE)])
    lines = [f"# build.ninja - generated by onika {__version__} for application '{name}'; do not edit",
             "# (onika build rewrites it; run ninja here only through onika build)",
             "ninja_required_version = 1.7", "",
             "rule module_cc",
             f"  command = {objcache} $out -- $cmd -MD -MF $out.d -c $src -o $out",
             "  depfile = $out.d", "  deps = gcc", "  description = CC module $module: $in", "",
             "rule cc",
             "  command = rm -f $out && $cmd -MD -MF $out.d -c $src -o $out",
             "  depfile = $out.d", "  deps = gcc", "  description = CC $in", "",
             "rule link", "  command = rm -f $out && $cmd", "  description = LINK $out", ""]
    for c in compiles:
        if c.module is not None:
            lines += [f"build {_ninja_path(c.obj)}: module_cc {_ninja_path(c.source)}",
                      f"  module = {c.module.name}"]
        else:
            lines.append(f"build {_ninja_path(c.obj)}: cc {_ninja_path(c.source)}")
        lines += [f"  cmd = {_ninja_command(c.argv)}", f"  src = {_ninja_command([c.source])}"]
    lines += [f"build {_ninja_path(name)}: link {' '.join(_ninja_path(i) for i in link_inputs)}",
              f"  cmd = {_ninja_command(link)}", "", f"default {_ninja_path(name)}", ""]
    return "\n".join(lines)


def compile_commands(out: Path, compiles: list[Compile]) -> str:
    """compile_commands.json, for editors (clangd): every compile with its
    real command (the cache's wrapper and the depfile's options left out)."""
    directory = str(out.resolve())
    entries = [{"directory": directory, "file": c.source if os.path.isabs(c.source) else os.path.join(directory, c.source),
                "arguments": [*c.argv, "-c", c.source, "-o", c.obj], "output": c.obj} for c in compiles]
    return json.dumps(entries, indent=1) + "\n"


def find_ninja() -> Optional[str]:
    """Debian's ninja-build (ninja, or ninja-build on some systems), else
    the PyPI package's, if either is there."""
    for name in ("ninja", "ninja-build"):
        found = shutil.which(name)
        if found:
            return found
    try:
        import ninja as pypi_ninja  # type: ignore[import-not-found]
    except ImportError:
        return None
    found = os.path.join(pypi_ninja.BIN_DIR, "ninja")
    return found if os.path.exists(found) else None


STATUS = "@@onika "   # NINJA_STATUS: how onika tells ninja's status lines from a compiler's output
_FAILED = re.compile(r"^FAILED: (?:\[code=\d+\] )?(.*?)\s*$")


def read_ninja_output(text: str) -> tuple[BuildStats, list[tuple[list[str], str]], list[str]]:
    """ninja's output as (what it did, [(outputs of a failed edge, the
    edge's output)], ninja's own errors)."""
    stats, failed, errors = BuildStats(), [], []
    current: Optional[list[str]] = None
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        m = _FAILED.match(line)
        if line.startswith(STATUS):
            current = None
            desc = line[len(STATUS):].split("] ", 1)[-1]
            if desc.startswith("CC "):
                stats.compiled += 1
            elif desc.startswith("LINK "):
                stats.linked = True
        elif m:
            failed.append((m.group(1).split(), []))
            current = failed[-1][1]
            i += 1  # the command ninja ran
        elif line.startswith("onika-cache: hit "):
            stats.cached += 1
            stats.compiled -= 1
        elif line.startswith("onika-cache: "):
            pass
        elif line.startswith("ninja: no work to do"):
            stats.up_to_date = True
        elif line.startswith("ninja: error: ") or line.startswith("ninja: fatal: "):
            errors.append(line[len("ninja: "):])
        elif line.startswith("ninja: "):
            current = None
        elif current is not None:
            current.append(line)
        i += 1
    return stats, [(outs, "\n".join(o).strip()) for outs, o in failed], errors


def _shown(output: str) -> str:
    out = output.splitlines()
    return "\n".join(out[:30]) + ("\n..." if len(out) > 30 else "")


def missing_routines(plan: Plan, out: Path, compiles: list[Compile]) -> list[tuple[Module, str]]:
    """After a failed link: the routines (module, routine) that a module
    neither defines in its objects (nm) nor omits."""
    found: list[tuple[Module, str]] = []
    for m in plan.modules:
        objs = [str(out / c.obj) for c in compiles if c.module is m and (out / c.obj).exists()]
        if not objs:
            continue
        try:
            r = subprocess.run(["nm", "-g", "--defined-only", *objs], capture_output=True, text=True)
        except OSError:
            return []
        if r.returncode != 0:
            continue
        defined = {line.split()[-1] for line in r.stdout.splitlines() if len(line.split()) >= 2}
        found += [(m, rt) for rt in ROUTINES if rt not in m.omit and f"onkm_{m.name}_{rt}" not in defined]
    return found


def build(plan: Plan, out: Path, rep: Reporter, sanitize: Optional[str] = None,
          stats: Optional[BuildStats] = None, fast=None) -> Optional[Path]:
    """Build the program into out/; returns the executable, or None after reporting.
    sanitize: None, "address" (AddressSanitizer with UndefinedBehaviorSanitizer) or
    "thread" (ThreadSanitizer): everything, the runtime included, is built with it.
    stats, if given, is filled with what ninja did.  fast, if given, is a
    function giving the text of fastbuild.FILE, written once the program is
    built (fastbuild.py: the next no-op build's short way)."""
    sources = {}
    for m in plan.modules:  # checked again: the files may have changed since they were checked
        found, problems = locate_sources(m)
        for code, pos, message, help in problems:
            rep.error(code, pos, message, help=help)
        sources[m.name] = object_names(m, found)
    if rep.error_count:
        return None
    objects = [obj for m in plan.modules for _, _, obj in sources[m.name]]
    targets = (source_targets(plan) + objects + [f"obj/{plan.name}.o", plan.name] +
               ["build.ninja", "compile_commands.json", *NINJA_LOGS] + ([FAST_FILE] if fast else []))
    output = prepare_output(out, targets, rep)
    if output is None:
        return None
    try:
        output.pending(targets)
        exe = _build(plan, output, sources, rep, sanitize, stats if stats is not None else BuildStats())
        if fast:  # the short way for the next no-op build, or none after a failure
            output.write_text(FAST_FILE, fast() if exe is not None else "{}\n")
        return exe
    except OutputError as e:
        _e140(rep, str(e))
        return None
    finally:
        try:
            output.save()
        except OutputError:
            pass  # said already, or the build failed for another reason that is said


def _build(plan: Plan, output: Output, sources: dict, rep: Reporter, sanitize: Optional[str],
           stats: BuildStats) -> Optional[Path]:
    out = output.root
    _write_sources(plan, output)
    cc = os.environ.get("CC", "cc")
    cxx = os.environ.get("CXX", "c++")
    san = SANITIZERS[sanitize] if sanitize else []
    rt_build = resources.runtime_build(sanitize)  # writable: runtime/build in a clone, a cache folder installed
    make = ["make", "-s", "-C", str(RUNTIME), f"BUILD={rt_build}"]
    if sanitize:
        make += [f"OPT=-O1 -g {' '.join(san)}", str(rt_build / "libonika_rt.a")]
    if not _run(make, "building the runtime (make -C runtime)", rep):
        return None
    ninja = find_ninja()
    if ninja is None:
        rep.error("E084", None, "ninja is not installed",
                  help="install Debian's ninja-build (make setup does), or the ninja package from PyPI")
        return None
    # relative to the output folder, where ninja runs: the same in every output folder (the cache's key)
    include = ["-I", str(RUNTIME / "include"), "-I", "include"]
    compiles: list[Compile] = []
    libs: list[str] = []
    pkgs: list[str] = []
    cplusplus = False
    for m in plan.modules:
        mpkgs = list(m.pkg_config)
        cflags = _pkg_config(mpkgs, "--cflags", rep, m.pos)
        if cflags is None:
            return None
        for i, (src, real, rel) in enumerate(sources[m.name]):
            is_cxx = not src.endswith(".c")
            cplusplus |= is_cxx
            before, after = module_flags(m, is_cxx, rep)
            before = [_linked(output, m, os.path.realpath(a), f"inc{j}") if _unwritable(a) else a
                      for j, a in enumerate(before)]
            if _unwritable(real):
                real = _linked(output, m, real, str(i))
            argv = (cxx if is_cxx else cc, *before, *san, *include, *cflags, *after)
            compiles.append(Compile(rel, real, argv, f"compiling {src} of module '{m.name}'", m))
        libs += [f"-l{lib}" for lib in m.libraries if f"-l{lib}" not in libs]
        pkgs += [p for p in mpkgs if p not in pkgs]
    if rep.error_count:
        return None
    program = Compile(f"obj/{plan.name}.o", f"{plan.name}.c", (cc, *C_FLAGS, *san, *include),
                      f"compiling the generated {plan.name}.c", None)
    compiles.append(program)
    plibs = _pkg_config(pkgs, "--libs", rep, None)
    if plibs is None:
        return None
    objs = [program.obj] + [c.obj for c in compiles if c.module is not None]
    link_inputs = [*objs, str(rt_build / "libonika_rt.a")]
    link = [cxx if cplusplus else cc, *san, "-o", plan.name, *link_inputs, *libs, *plibs, *RUNTIME_LIBS]
    output.write_text("build.ninja", ninja_file(plan.name, compiles, link_inputs, link))
    output.write_text("compile_commands.json", compile_commands(out, compiles))
    for rel in [c.obj for c in compiles] + [plan.name]:
        output.clear_link(rel)   # ninja's commands never write through a link
    try:
        r = subprocess.run([ninja, "-C", str(out), "-k", "0"], capture_output=True, text=True,
                           env={**os.environ, "NINJA_STATUS": STATUS + "[%f/%t] "})
    except OSError as e:
        rep.error("E084", None, f"cannot run {ninja}: {e.strerror}", help="install Debian's ninja-build")
        return None
    for rel in [c.obj for c in compiles] + [plan.name]:
        output.written(rel)
    for rel in NINJA_LOGS:   # onika's, but their bytes are ninja's to change (a `ninja -t` here, say)
        output.files[rel] = None
    done, failed, errors = read_ninja_output(r.stdout + r.stderr)
    for k, v in vars(done).items():
        setattr(stats, k, v)
    if r.returncode == 0:
        return out / plan.name
    by_obj = {c.obj: c for c in compiles}
    for outs, text in failed:
        c = next((by_obj[o] for o in outs if o in by_obj), None)
        if c is not None:
            rep.error("E084", c.module.pos if c.module else None, f"{c.what} failed:\n{_shown(text)}",
                      help=f"the command was: {' '.join(shlex.quote(a) for a in (*c.argv, '-c', c.source, '-o', c.obj))}"
                           f" (in {short_path(out)})")
            continue
        missing = missing_routines(plan, out, compiles)
        for m, routine in missing:
            rep.error("E170", m.pos, f"module '{m.name}' does not define its {routine} routine "
                      f"({m.name}_{routine}), and its descriptor does not omit it",
                      help=f"define int {m.name}_{routine}(onk_ctx *ctx) in the module's source, or, if it has "
                           f"nothing to do, list it under 'build: omit' (the runtime's default then runs)")
        if not missing:
            rep.error("E084", None, f"linking {plan.name} failed:\n{_shown(text)}",
                      help=f"the command was: {' '.join(shlex.quote(a) for a in link)} (in {short_path(out)})")
    for e in errors:
        rep.error("E084", None, f"ninja: {e}", help=f"the build file is {short_path(out / 'build.ninja')}")
    if not failed and not errors:
        rep.error("E084", None, f"ninja failed:\n{_shown(r.stdout + r.stderr)}",
                  help=f"the build file is {short_path(out / 'build.ninja')}")
    return None
