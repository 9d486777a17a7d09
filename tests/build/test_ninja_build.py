"""Building fast (issue 19): onika build writes build.ninja and runs ninja,
so a rebuild compiles only what changed; module objects come from a cache
shared by output folders (ONIKA_CACHE); compile_commands.json and
`onika check --emit-headers` are for editors; a descriptor's build options
(flags, defines, include, std) reach the compiler; a module may omit
routines (build: omit), and one that is missing is E170, not a linker error."""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import pytest

from conftest import run_onika
from onika.build import LIBRARY, module_flags, read_ninja_output
from onika.diagnostics import Reporter, render_text
from onika.diagnostics import Pos
from onika.model import Module

ROUTINES = ("init", "on", "cycle", "off", "kill", "error", "clear")


def _module(folder: Path, name: str, port: str, body: dict[str, str], build_extra: str = "",
            modifiers: str = "") -> None:
    """A module NAME in folder/NAME: its Cycle sets the bool out-var port to
    1; body maps a routine to its C body (a routine absent from body is
    not defined)."""
    d = folder / name
    d.mkdir(parents=True)
    (d / f"{name}.module.yaml").write_text(
        f"kind: module\nname: {name}\nsummary: a module of test_ninja_build\ntiming: periodic\nfrequency: 100\n"
        f"ports:\n  - {{var: {port}, type: bool, mode: out-var}}\n{modifiers}"
        f"build:\n  sources: [{name}.c]\n{build_extra}")
    src = [f'#include "{name}.ports.h"']
    for r in ROUTINES:
        if r in body:
            src.append(f"int {name}_{r}(onk_ctx *ctx) {{ {body[r]} }}")
    (d / f"{name}.c").write_text("\n".join(src) + "\n")


ALL = {r: "(void)ctx; return ONK_OK;" for r in ROUTINES}
ALL["cycle"] = "{m}_done(ctx)[0] = 1; return ONK_OK;"


def _routines(name: str, port: str, leave_out=()) -> dict[str, str]:
    return {r: b.replace("{m}_done", f"{name}_{port}") for r, b in ALL.items() if r not in leave_out}


def _app(folder: Path, app: str, tasks: list[tuple[str, str]], until: str, job_set: str = "") -> Path:
    (folder / "onika.yaml").write_text("kind: project\nsearch: [.]\n")
    lines = [f"kind: job\nname: {app}_j\ntasks:"]
    for task, module in tasks:
        lines.append(f"  - {{task: {task}, module: {module}{job_set if task == tasks[0][0] else ''}}}")
    lines.append(f"post: {{until: {until}, timeout: 1}}")
    (folder / f"{app}_j.job.yaml").write_text("\n".join(lines) + "\n")
    f = folder / f"{app}.app.yaml"
    f.write_text(f"kind: application\nname: {app}\nsubsystems:\n  - name: s\n    icons: [{{job: {app}_j}}]\n")
    return f


@pytest.fixture
def cache(tmp_path) -> dict:
    """An empty object cache of the test's own."""
    return {"ONIKA_CACHE": str(tmp_path / "cache")}


@pytest.fixture
def project(tmp_path) -> Path:
    """Two modules, nb_a (with a modifier 'gain') and nb_b, and application nb_app using both."""
    d = tmp_path / "p"
    d.mkdir()
    _module(d, "nb_a", "a_done", _routines("nb_a", "a_done"),
            modifiers="modifiers:\n  - {name: gain, type: double, default: 1.0}\n")
    _module(d, "nb_b", "b_done", _routines("nb_b", "b_done"))
    _app(d, "nb_app", [("a", "nb_a"), ("b", "nb_b")], "a_done", job_set=", set: {gain: 2.0}")
    return d


def _built(r) -> str:
    assert r.returncode == 0, r.stderr
    m = re.search(r"onika: built \S+ \((.*)\)", r.stderr)
    assert m, r.stderr
    return m.group(1)


def _ninja_explain(out: Path) -> str:
    """What ninja would do now (a dry run), as ninja says it."""
    return subprocess.run(["ninja", "-C", str(out), "-n"], capture_output=True, text=True, check=True).stdout


def test_a_rebuild_with_nothing_changed_does_nothing(project, cache):
    out = project / "b"
    assert _built(run_onika(["build", "nb_app.app.yaml", "-o", out], cwd=project, env_extra=cache,
                            timeout=300)) == "3 compiled, 0 from the object cache, linked"
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*")   # but ninja's logs and onika's manifest
              if p.is_file() and ".ninja" not in p.name and p.name != ".onika-build"}
    assert _built(run_onika(["build", "nb_app.app.yaml", "-o", out], cwd=project, env_extra=cache,
                            timeout=300)) == "up to date"
    assert "ninja: no work to do." in _ninja_explain(out)
    # nothing was rewritten: the generated sources, build.ninja, the objects and the program keep their mtimes
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps
    os.utime(out / "nb_app.c")
    subprocess.run(["ninja", "-C", str(out)], check=True, capture_output=True)
    # ninja run by hand changed its own logs (and rebuilt): the folder is still onika's
    assert _built(run_onika(["build", "nb_app.app.yaml", "-o", out], cwd=project, env_extra=cache,
                            timeout=300)) == "up to date"
    assert subprocess.run([str(out / "nb_app")], capture_output=True, timeout=30).returncode == 0


def test_a_changed_modifier_recompiles_only_the_program(project, cache):
    out = project / "b"
    _built(run_onika(["build", "nb_app.app.yaml", "-o", out], cwd=project, env_extra=cache, timeout=300))
    job = project / "nb_app_j.job.yaml"
    job.write_text(job.read_text().replace("gain: 2.0", "gain: 3.0"))
    before = {p.name: p.stat().st_mtime_ns for p in (out / "include").iterdir()}
    dry = _ninja_explain(out)
    assert "no work to do" in dry   # ninja alone does not know the job: onika regenerates first
    r = run_onika(["build", "nb_app.app.yaml", "-o", out, ], cwd=project, env_extra=cache, timeout=300)
    assert _built(r) == "1 compiled, 0 from the object cache, linked"
    assert {p.name: p.stat().st_mtime_ns for p in (out / "include").iterdir()} == before
    assert "3.0" in (out / "nb_app.c").read_text()
    log = (out / ".ninja_log").read_text().splitlines()
    last = [line.split("\t")[3] for line in log[1:]][-2:]   # the edges of the last build
    assert sorted(last) == ["nb_app", "obj/nb_app.o"], log


def test_two_applications_share_the_module_objects(project, cache):
    """A second application that uses nb_b (with nb_a) in another output
    folder compiles none of them: both come from the cache."""
    _app(project, "nb_two", [("x", "nb_b"), ("y", "nb_a")], "b_done")
    first = _built(run_onika(["build", "nb_app.app.yaml", "-o", project / "b1"], cwd=project, env_extra=cache,
                             timeout=300))
    assert first == "3 compiled, 0 from the object cache, linked"
    second = _built(run_onika(["build", "nb_two.app.yaml", "-o", project / "b2"], cwd=project, env_extra=cache,
                              timeout=300))
    assert second == "1 compiled, 2 from the object cache, linked"   # the program's C only
    assert subprocess.run([str(project / "b2" / "nb_two")], capture_output=True, timeout=30).returncode == 0
    # a changed source is a miss, and a new entry
    src = project / "nb_b" / "nb_b.c"
    src.write_text(src.read_text() + "/* changed */\n")
    third = _built(run_onika(["build", "nb_two.app.yaml", "-o", project / "b3"], cwd=project, env_extra=cache,
                             timeout=300))
    assert third == "2 compiled, 1 from the object cache, linked"


def test_a_changed_header_is_a_cache_miss(project, cache):
    """The key holds the headers the source includes (from its depfile), not
    only the source: a descriptor that changes the ports header recompiles."""
    _built(run_onika(["build", "nb_app.app.yaml", "-o", project / "b1"], cwd=project, env_extra=cache, timeout=300))
    desc = project / "nb_b" / "nb_b.module.yaml"
    desc.write_text(desc.read_text().replace("summary: a module", "summary: another module")
                    .replace("mode: out-var}", "mode: out-var, unit: rad}"))
    r = run_onika(["build", "nb_app.app.yaml", "-o", project / "b2"], cwd=project, env_extra=cache, timeout=300)
    assert _built(r) == "2 compiled, 1 from the object cache, linked"


def test_compile_commands_lists_every_compile_with_its_flags(project, cache):
    out = project / "b"
    _built(run_onika(["build", "nb_app.app.yaml", "-o", out], cwd=project, env_extra=cache, timeout=300))
    entries = json.loads((out / "compile_commands.json").read_text())
    files = sorted(Path(e["file"]).name for e in entries)
    assert files == ["nb_a.c", "nb_app.c", "nb_b.c"]
    for e in entries:
        assert e["directory"] == str(out.resolve())
        args = e["arguments"]
        assert args[0] in (os.environ.get("CC", "cc"),) and "-Werror" in args and "-std=c11" in args
        assert args[args.index("-c") + 1] == e["file"] or os.path.join(e["directory"], args[args.index("-c") + 1]) == e["file"]
        assert (out / e["output"]).is_file()
        # the command, run again in the folder, compiles
        assert subprocess.run(args[:-1] + [str(out / "again.o")], cwd=e["directory"],
                              capture_output=True).returncode == 0


def test_check_emit_headers_writes_the_ports_headers(project, tmp_path):
    hdr = tmp_path / "headers"
    r = run_onika(["check", "nb_app.app.yaml", "--emit-headers", hdr], cwd=project)
    assert r.returncode == 0, r.stderr
    assert "2 ports headers in" in r.stderr
    assert sorted(p.name for p in hdr.iterdir()) == ["nb_a.ports.h", "nb_b.ports.h"]
    text = (hdr / "nb_a.ports.h").read_text()
    assert "static inline uint8_t *nb_a_a_done(onk_ctx *ctx)" in text
    # the same bytes as the build's, and not rewritten when unchanged
    stamp = (hdr / "nb_a.ports.h").stat().st_mtime_ns
    run_onika(["check", "nb_app.app.yaml", "--emit-headers", hdr], cwd=project)
    assert (hdr / "nb_a.ports.h").stat().st_mtime_ns == stamp
    # and a source compiles against them without a build (as an editor's clangd would)
    runtime = LIBRARY.parent / "runtime" / "include"
    assert subprocess.run(["cc", "-std=c11", "-Wall", "-Werror", "-fsyntax-only", "-I", str(runtime), "-I", str(hdr),
                           str(project / "nb_a" / "nb_a.c")], capture_output=True).returncode == 0


def _mpi_module(folder: Path, build_extra: str) -> None:
    _module(folder, "nb_pi", "pi_done", {**_routines("nb_pi", "pi_done"),
                                        "init": "(void)ctx; return M_PI > 3.14 ? ONK_OK : ONK_ERR;"},
            build_extra=build_extra)
    (folder / "nb_pi" / "nb_pi.c").write_text("#include <math.h>\n" + (folder / "nb_pi" / "nb_pi.c").read_text())


@pytest.mark.parametrize("extra", ["  std: gnu11\n", "  defines: [_DEFAULT_SOURCE]\n"], ids=["std", "defines"])
def test_m_pi_with_gnu11_or_default_source(tmp_path, cache, extra):
    _mpi_module(tmp_path, extra)
    _app(tmp_path, "nb_pi_app", [("p", "nb_pi")], "pi_done")
    _built(run_onika(["build", "nb_pi_app.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=cache,
                     timeout=300))
    assert subprocess.run([str(tmp_path / "b" / "nb_pi_app")], capture_output=True, timeout=30).returncode == 0


def test_m_pi_without_options_is_the_compilers_error(tmp_path, cache):
    _mpi_module(tmp_path, "")
    _app(tmp_path, "nb_pi_app", [("p", "nb_pi")], "pi_done")
    r = run_onika(["build", "nb_pi_app.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=cache, timeout=300)
    assert r.returncode == 1 and "error[E084]: compiling nb_pi.c of module 'nb_pi' failed" in r.stderr, r.stderr
    assert "M_PI" in r.stderr and "FAILED" not in r.stderr and "ninja:" not in r.stderr


def test_include_and_flags_reach_the_compiler(tmp_path, cache):
    """An include folder relative to the descriptor, and a user module's
    flags after the defaults: -Wno-error lets a warning through."""
    _module(tmp_path, "nb_fl", "fl_done", {**_routines("nb_fl", "fl_done"),
                                          "init": "int unused = NB_ANSWER; (void)ctx; return ONK_OK;"},
            build_extra="  include: [inc]\n  flags: [-Wno-error]\n")
    (tmp_path / "nb_fl" / "inc").mkdir()
    (tmp_path / "nb_fl" / "inc" / "nb_answer.h").write_text("#define NB_ANSWER 42\n")
    src = tmp_path / "nb_fl" / "nb_fl.c"
    src.write_text('#include "nb_answer.h"\n' + src.read_text())
    _app(tmp_path, "nb_fl_app", [("f", "nb_fl")], "fl_done")
    _built(run_onika(["build", "nb_fl_app.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=cache,
                     timeout=300))
    cmd = next(e["arguments"] for e in json.loads((tmp_path / "b" / "compile_commands.json").read_text())
               if e["file"].endswith("nb_fl.c"))
    assert cmd.index("-Wno-error") > cmd.index("-Werror") and str(tmp_path / "nb_fl" / "inc") in cmd
    # without the flag, the unused variable is an error, as for every module
    desc = tmp_path / "nb_fl" / "nb_fl.module.yaml"
    desc.write_text(desc.read_text().replace("  flags: [-Wno-error]\n", ""))
    r = run_onika(["build", "nb_fl_app.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=cache, timeout=300)
    assert r.returncode == 1 and "unused variable" in r.stderr and "error[E084]" in r.stderr, r.stderr


def _lib_module(flags: tuple[str, ...]) -> Module:
    pos = Pos("modules/nb_lib/nb_lib.module.yaml", 2, 7)
    return Module(name="nb_lib", summary="", timing="periodic", frequency=100.0, event=None, event_pos=None,
                  critical=False, ports=(), modifiers=(), resources=(), sources=(), libraries=(), pkg_config=(),
                  path=pos.file, dir=str(LIBRARY / "nb_lib"), pos=pos, flags=flags,
                  flags_pos=tuple(Pos(pos.file, 9, 12 + 4 * i) for i in range(len(flags))))


def test_the_librarys_modules_keep_werror():
    """A module of Onika's own library gets -Werror after its flags, and a
    flag that turns warnings as errors off is E172 at the flag."""
    rep = Reporter()
    before, after = module_flags(_lib_module(("-O3",)), False, rep)
    assert rep.error_count == 0 and "-Werror" in before and after == ["-O3", "-Werror"]
    rep = Reporter()
    module_flags(_lib_module(("-O3", "-Wno-error")), False, rep)
    text = render_text(rep.sorted(), lambda f, n: None)
    assert "modules/nb_lib/nb_lib.module.yaml:9:16: error[E172]: module 'nb_lib' of Onika's own library turns " \
           "warnings as errors off (-Wno-error)" in text, text
    # and the library's real modules are built so: test_every_library_module_is_built_with_werror_last


def test_every_library_module_is_built_with_werror_last(tmp_path, cache):
    f = Path(__file__).resolve().parents[2] / "examples" / "apps" / "tour.app.yaml"
    _built(run_onika(["build", f, "-o", tmp_path / "b"], env_extra=cache, timeout=600))
    for e in json.loads((tmp_path / "b" / "compile_commands.json").read_text()):
        if e["file"].startswith(str(LIBRARY)):
            ws = [a for a in e["arguments"] if a.startswith("-W") or a == "-w"]
            assert ws[-1] == "-Werror" and "-w" not in ws and not any(a.startswith("-Wno-error") for a in ws), e


def test_omitted_routines_take_the_runtimes_defaults(tmp_path, cache):
    """build: omit leaves routines out; the program links and runs (the
    module table holds NULL for each, the runtime's default)."""
    _module(tmp_path, "nb_om", "om_done", _routines("nb_om", "om_done", leave_out=("init", "on", "off", "kill",
                                                                                    "error", "clear")),
            build_extra="  omit: [init, on, off, kill, error, clear]\n")
    _app(tmp_path, "nb_om_app", [("o", "nb_om")], "om_done")
    _built(run_onika(["build", "nb_om_app.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=cache,
                     timeout=300))
    c = (tmp_path / "b" / "nb_om_app.c").read_text()
    assert '{ "nb_om", NULL, NULL, onkm_nb_om_cycle, NULL, NULL, NULL, NULL }' in c
    r = subprocess.run([str(tmp_path / "b" / "nb_om_app")], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr


def test_a_missing_routine_is_e170_naming_module_and_routine(tmp_path, cache):
    _module(tmp_path, "nb_miss", "miss_done", _routines("nb_miss", "miss_done", leave_out=("off", "clear")),
            build_extra="  omit: [clear]\n")
    _app(tmp_path, "nb_miss_app", [("m", "nb_miss")], "miss_done")
    assert run_onika(["check", "nb_miss_app.app.yaml"], cwd=tmp_path).returncode == 0
    r = run_onika(["build", "nb_miss_app.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path, env_extra=cache,
                  timeout=300)
    assert r.returncode == 1, r.stderr
    assert ("nb_miss/nb_miss.module.yaml:2:7: error[E170]: module 'nb_miss' does not define its off routine "
            "(nb_miss_off), and its descriptor does not omit it") in r.stderr, r.stderr
    assert r.stderr.count("error[") == 1 and "undefined reference" not in r.stderr, r.stderr
    assert not (tmp_path / "b" / "nb_miss_app").exists()


def test_ninja_output_is_read_into_failures():
    text = ("@@onika [1/3] CC module m: /x/m.c\nonika-cache: hit obj/m/m.c.o\n"
            "@@onika [2/3] CC /p/app.c\nFAILED: obj/app.o \nrm -f obj/app.o && cc ...\n"
            "app.c:1:1: error: oops\n@@onika [3/3] CC module n: /x/n.c\nonika-cache: miss obj/n/n.c.o\n"
            "ninja: build stopped: subcommand failed.\n")
    stats, failed, errors = read_ninja_output(text)
    assert (stats.compiled, stats.cached, stats.linked) == (2, 1, False)
    assert failed == [(["obj/app.o"], "app.c:1:1: error: oops")] and errors == []


def test_concurrent_builds_share_one_cache(project, cache):
    """Two builds at once, of two applications sharing both modules, into
    two folders and one empty cache: each object is written under a
    temporary name and renamed, so both programs link and run, and a third
    build finds every module object in the cache."""
    _app(project, "nb_two", [("x", "nb_b"), ("y", "nb_a")], "b_done")
    env = {**os.environ, **cache}
    env.pop("ONIKA_PATH", None)
    from conftest import ONIKA
    procs = [subprocess.Popen(ONIKA + ["build", f"{app}.app.yaml", "-o", str(project / out)], cwd=project, env=env,
                              stderr=subprocess.PIPE, text=True)
             for app, out in (("nb_app", "c1"), ("nb_two", "c2"))]
    for p in procs:
        assert p.wait(timeout=300) == 0, p.stderr.read()
        p.stderr.close()
    for exe in (project / "c1" / "nb_app", project / "c2" / "nb_two"):
        assert subprocess.run([str(exe)], capture_output=True, timeout=30).returncode == 0
    assert not list(Path(cache["ONIKA_CACHE"]).rglob(".onika-*"))   # no temporary file left
    third = _built(run_onika(["build", "nb_two.app.yaml", "-o", project / "c3"], cwd=project, env_extra=cache,
                             timeout=300))
    assert third == "1 compiled, 2 from the object cache, linked"
