"""`onika init`, `onika new` and `onika test`: a project's first files.

  onika init [DIR]             onika.yaml (if missing) and the editor setting
                               that maps Onika's documents to the installed
                               schemas (.vscode/settings.json, 'yaml.schemas',
                               which yaml-language-server reads), merged into
                               the settings there;
  onika new module NAME        NAME/NAME.module.yaml, NAME/NAME.c (or .cpp)
                               with the seven routines, NAME/test_NAME.c;
  onika new job NAME           NAME.job.yaml: the module given with --module
                               (if any) and the library's timer;
  onika new app NAME --job J   NAME.app.yaml running job J;
  onika test MODULE            builds and runs a module's unit test.

Each skeleton passes `onika check` and builds as it is. The rendering
functions return {path: text}; writing refuses any file that exists, before
writing anything, so nothing is ever overwritten.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path
from typing import Optional

import jinja2

from . import resources
from .rules.modules import C_KEYWORDS

NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,63}$")  # common.schema.json's identifier
SCHEMA_GLOBS = {  # schema file -> the documents it describes (yaml-language-server's glob patterns)
    "module.schema.json": ["*.module.yaml", "*.module.yml"],
    "job.schema.json": ["*.job.yaml", "*.job.yml"],
    "application.schema.json": ["*.app.yaml", "*.app.yml"],
    "types.schema.json": ["*.types.yaml", "*.types.yml"],
    "project.schema.json": ["onika.yaml"],
}
SETTINGS = Path(".vscode") / "settings.json"
PROJECT = """\
# onika.yaml - the project file: the folders searched (with their subfolders)
# for modules, types, jobs and applications, relative to this file.
kind: project
search: [.]
"""


class NewError(Exception):
    """Why a skeleton or a setting cannot be written, in one line."""


def _env() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(resources.TEMPLATES / "new")),
                              keep_trailing_newline=True, undefined=jinja2.StrictUndefined)


def check_name(what: str, name: str) -> None:
    if not NAME_RE.match(name):
        raise NewError(f"'{name}' is not a valid {what} name: a letter, then letters, digits or '_' "
                       "(at most 64 characters)")
    if what == "module" and (name in C_KEYWORDS or name.lower().startswith("onk")):
        raise NewError(f"'{name}' cannot name a module: C keywords, 'main' and names starting with 'onk' are taken")


def module_files(name: str, lang: str = "c") -> dict[Path, str]:
    check_name("module", name)
    ext = "cpp" if lang == "c++" else "c"
    env, ctx = _env(), {"name": name, "ext": ext, "cxx": lang == "c++"}
    d = Path(name)
    return {d / f"{name}.module.yaml": env.get_template("module.yaml.j2").render(ctx),
            d / f"{name}.{ext}": env.get_template("module.c.j2").render(ctx),
            d / f"test_{name}.{ext}": env.get_template("test.c.j2").render(ctx)}


def job_files(name: str, module: Optional[str] = None) -> dict[Path, str]:
    check_name("job", name)
    if module is not None:
        check_name("module", module)
    summary = f"Runs {module} for one second." if module else "Waits one second."
    text = _env().get_template("job.yaml.j2").render(name=name, module=module, summary=summary)
    return {Path(f"{name}.job.yaml"): text}


def app_files(name: str, job: str) -> dict[Path, str]:
    check_name("application", name)
    check_name("job", job)
    return {Path(f"{name}.app.yaml"): _env().get_template("app.yaml.j2").render(name=name, job=job)}


def editor_settings(existing: Optional[str], schemas: Path = resources.SCHEMAS) -> str:
    """The text of .vscode/settings.json with 'yaml.schemas' mapping each
    kind of document to its installed schema, the rest of `existing` kept.
    A mapping of the same globs to another copy of a schema (an earlier
    install's) is replaced."""
    try:
        settings = json.loads(existing) if existing and existing.strip() else {}
    except json.JSONDecodeError as e:
        raise NewError(f"{SETTINGS} is not plain JSON ({e.msg} at line {e.lineno}); add to its "
                       f"'yaml.schemas' by hand: {json.dumps(_mapping(schemas))}") from None
    if not isinstance(settings, dict):
        raise NewError(f"{SETTINGS} does not hold a JSON object")
    current = settings.get("yaml.schemas", {})
    if not isinstance(current, dict):
        raise NewError(f"{SETTINGS}: 'yaml.schemas' is not a JSON object")
    wanted = _mapping(schemas)
    merged = {k: v for k, v in current.items() if k in wanted or v not in list(wanted.values())}
    merged.update(wanted)
    settings["yaml.schemas"] = merged
    return json.dumps(settings, indent=2) + "\n"


def _mapping(schemas: Path) -> dict[str, list[str]]:
    return {(schemas / f).resolve().as_uri(): globs for f, globs in SCHEMA_GLOBS.items()}


def init_files(folder: Path) -> dict[Path, str]:
    """What `onika init` writes into `folder`: onika.yaml when missing, and
    the editor settings (an update of the existing file)."""
    files: dict[Path, str] = {}
    if not (folder / "onika.yaml").exists():
        files[Path("onika.yaml")] = PROJECT
    settings = folder / SETTINGS
    existing = settings.read_text(encoding="utf-8") if settings.is_file() else None
    text = editor_settings(existing)
    if text != existing:
        files[SETTINGS] = text
    return files


def write(folder: Path, files: dict[Path, str], replace: tuple[Path, ...] = ()) -> list[Path]:
    """Write the files under `folder`; refuses (before writing any) a file
    that exists, except those in `replace`."""
    for rel in files:
        p = folder / rel
        if (p.exists() or p.is_symlink()) and rel not in replace:
            raise NewError(f"{p} exists; onika new never overwrites a file (remove it, or choose another name)")
    written = []
    for rel, text in files.items():
        p = folder / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
        written.append(p)
    return written


# --- onika test: a module's unit test -------------------------------------------

def unit_test_source(module_dir: Path, name: str) -> Optional[Path]:
    for ext in ("c", "cpp"):
        p = module_dir / f"test_{name}.{ext}"
        if p.is_file():
            return p
    return None


def build_unit_test(m, test: Path, out: Path) -> tuple[Optional[Path], Optional[str]]:
    """Compile the module's sources and its test with onika_fake.h and the
    generated ports header into out/; (executable, None) or (None, why),
    `why` being the failed command and its output."""
    from .build import C_FLAGS, CXX_FLAGS, RUNTIME_LIBS
    from .emit import module_header
    from .rules.modules import locate_sources
    sources, problems = locate_sources(m)
    if problems:
        return None, problems[0][2]
    inc = out / "include"
    inc.mkdir(parents=True, exist_ok=True)
    (inc / f"{m.name}.ports.h").write_text(module_header(m), encoding="utf-8")
    rt_build = resources.runtime_build()
    steps = [["make", "-s", "-C", str(resources.RUNTIME), f"BUILD={rt_build}"]]
    pkgs = list(m.pkg_config)
    cflags = _pkg_config(pkgs, "--cflags")
    libs = _pkg_config(pkgs, "--libs")
    if cflags is None or libs is None:
        return None, f"pkg-config does not know one of: {' '.join(pkgs)}"
    cc, cxx = os.environ.get("CC", "cc"), os.environ.get("CXX", "c++")
    objs, cplusplus = [], False
    for i, (_, real) in enumerate([*sources, (str(test), str(test))]):
        is_cxx = not real.endswith(".c")
        cplusplus |= is_cxx
        obj = out / f"{i}_{Path(real).stem}.o"
        steps.append([cxx if is_cxx else cc, *(CXX_FLAGS if is_cxx else C_FLAGS), "-I", str(resources.RUNTIME_INCLUDE),
                      "-I", str(inc), *cflags, "-c", real, "-o", str(obj)])
        objs.append(str(obj))
    exe = out / f"test_{m.name}"
    steps.append([cxx if cplusplus else cc, "-o", str(exe), *objs, str(rt_build / "libonika_rt.a"),
                  *[f"-l{lib}" for lib in m.libraries], *libs, *RUNTIME_LIBS])
    for cmd in steps:
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            return None, f"$ {' '.join(cmd)}\n{r.stdout}{r.stderr}".rstrip()
    return exe, None


def _pkg_config(pkgs: list[str], what: str) -> Optional[list[str]]:
    if not pkgs:
        return []
    r = subprocess.run(["pkg-config", what, *pkgs], capture_output=True, text=True)
    return r.stdout.split() if r.returncode == 0 else None
