"""Stage 7: write the generated sources and compile them, with the module
library and the runtime, into one standalone executable.

This is the only stage besides the CLI that touches files or runs programs.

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
import shlex
import stat
import subprocess
import tempfile
from pathlib import Path
from typing import Optional

from . import __version__
from .diagnostics import Reporter, short_path
from .emit import module_header, program_c
from .model import Module
from .plan import Plan
from .rules.modules import locate_sources
from . import resources
from .search import kind_of_file

RUNTIME = resources.RUNTIME
C_FLAGS = ["-std=c11", "-Wall", "-Wextra", "-Werror", "-O2"]
CXX_FLAGS = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-O2"]
# What the runtime itself links against: the operator's endpoint parses and
# writes JSON with Jansson (Debian libjansson-dev).
RUNTIME_LIBS = ["-ljansson", "-lpthread", "-lm"]

MANIFEST = ".onika-build"   # in the output folder: what onika wrote there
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
        self.files[rel] = hashlib.sha256(data).hexdigest()
        return target

    def clear(self, rel: str) -> Path:
        """Make room for a file that a compiler writes: the old one (onika's,
        or prepare would have refused the folder) is removed, so that the
        compiler never writes through a link."""
        self._folder(rel)
        target = self.path(rel)
        try:
            if os.path.lexists(target):
                os.unlink(target)
        except OSError as e:
            raise OutputError(f"cannot replace {short_path(target)}: {e.strerror or e}")
        return target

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


def build(plan: Plan, out: Path, rep: Reporter, sanitize: Optional[str] = None) -> Optional[Path]:
    """Build the program into out/; returns the executable, or None after reporting.
    sanitize: None, "address" (AddressSanitizer with UndefinedBehaviorSanitizer) or
    "thread" (ThreadSanitizer): everything, the runtime included, is built with it."""
    sources = {}
    for m in plan.modules:  # checked again: the files may have changed since they were checked
        found, problems = locate_sources(m)
        for code, pos, message, help in problems:
            rep.error(code, pos, message, help=help)
        sources[m.name] = object_names(m, found)
    if rep.error_count:
        return None
    objects = [obj for m in plan.modules for _, _, obj in sources[m.name]]
    targets = source_targets(plan) + objects + [f"obj/{plan.name}.o", plan.name]
    output = prepare_output(out, targets, rep)
    if output is None:
        return None
    try:
        output.pending(targets)
        return _build(plan, output, sources, rep, sanitize)
    except OutputError as e:
        _e140(rep, str(e))
        return None
    finally:
        try:
            output.save()
        except OutputError:
            pass  # said already, or the build failed for another reason that is said


def _build(plan: Plan, output: Output, sources: dict, rep: Reporter, sanitize: Optional[str]) -> Optional[Path]:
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
    include = ["-I", str(RUNTIME / "include"), "-I", str(out / "include")]
    objs: list[str] = []
    libs: list[str] = []
    pkgs: list[str] = []
    cplusplus = False
    for m in plan.modules:
        mpkgs = list(m.pkg_config)
        cflags = _pkg_config(mpkgs, "--cflags", rep, m.pos)
        if cflags is None:
            return None
        for src, real, rel in sources[m.name]:
            is_cxx = not src.endswith(".c")
            cplusplus |= is_cxx
            obj = output.clear(rel)
            cmd = [cxx if is_cxx else cc, *(CXX_FLAGS if is_cxx else C_FLAGS), *san, *include, *cflags,
                   "-c", real, "-o", str(obj)]
            if not _run(cmd, f"compiling {src} of module '{m.name}'", rep, m.pos):
                return None
            output.written(rel)
            objs.append(str(obj))
        libs += [f"-l{lib}" for lib in m.libraries if f"-l{lib}" not in libs]
        pkgs += [p for p in mpkgs if p not in pkgs]
    prog_obj = output.clear(f"obj/{plan.name}.o")
    if not _run([cc, *C_FLAGS, *san, *include, "-c", str(out / f"{plan.name}.c"), "-o", str(prog_obj)],
                f"compiling the generated {plan.name}.c", rep):
        return None
    output.written(f"obj/{plan.name}.o")
    plibs = _pkg_config(pkgs, "--libs", rep, None)
    if plibs is None:
        return None
    exe = output.clear(plan.name)
    link = [cxx if cplusplus else cc, *san, "-o", str(exe), str(prog_obj), *objs, str(rt_build / "libonika_rt.a"),
            *libs, *plibs, *RUNTIME_LIBS]
    if not _run(link, f"linking {exe.name}", rep):
        return None
    output.written(plan.name)
    return exe
