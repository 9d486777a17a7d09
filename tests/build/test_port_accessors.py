"""The typed port accessors of NAME.ports.h (onika.emit.module_header):
NAME_VAR(ctx) returns `const T *` for an input port and `T *` for an
output, T the descriptor's element type as the runtime lays it out, and
NAME_VAR_len(ctx) the element count.

What they are for: a module that reads a port with the wrong element type,
or writes through an input, does not compile under the library's flags
(onika.build.C_FLAGS / CXX_FLAGS, warnings as errors), and the compiler's
message names the accessor. Tested on a tiny module, compiled directly (C
and C++) and built with `onika build` (the error is E084 and quotes the
line), and its right-typed twin compiles, builds and runs.
"""

from __future__ import annotations

import os
import re
import subprocess
import textwrap
from pathlib import Path

import pytest

from conftest import ROOT, run_onika
from onika.build import C_FLAGS, CXX_FLAGS
from onika.check import Workspace
from onika.emit import C_ELEMENT, module_header
from onika.plan import C_TYPE

DESCRIPTOR = """\
kind: module
name: {name}
summary: test module for the typed port accessors
timing: periodic
frequency: 100
ports:
  - {{var: n, type: int32, mode: in-const}}
  - {{var: sig, type: double, shape: 3, mode: in-var}}
  - {{var: flag, type: bool, mode: in-var}}
  - {{var: out, type: double, shape: 3, mode: out-var}}
  - {{var: {name}_done, type: bool, mode: out-var}}
build:
  sources: [{name}.{ext}]
"""

ROUTINES = """
int {m}_init(onk_ctx *ctx) {{ (void)ctx; return ONK_OK; }}
int {m}_on(onk_ctx *ctx) {{ (void)ctx; return ONK_OK; }}
int {m}_off(onk_ctx *ctx) {{ (void)ctx; return ONK_OK; }}
int {m}_kill(onk_ctx *ctx) {{ (void)ctx; return ONK_OK; }}
int {m}_error(onk_ctx *ctx) {{ (void)ctx; return ONK_ERR; }}
int {m}_clear(onk_ctx *ctx) {{ (void)ctx; return ONK_OK; }}
"""

RIGHT = """
int {m}_cycle(onk_ctx *ctx)
{{
    const int32_t *n = {m}_n(ctx);
    const double *sig = {m}_sig(ctx);
    const uint8_t *flag = {m}_flag(ctx);
    double *out = {m}_out(ctx);
    for (uint32_t j = 0; j < {m}_out_len(ctx) && j < {m}_sig_len(ctx); j++)
        out[j] = 2.0 * sig[j] + (double)n[0] + (double)flag[0];
    {m}_{m}_done(ctx)[0] = 1;
    return ONK_OK;
}}
"""

# Each wrong use: (the accessor the error must name, the body of Cycle).
WRONG = {
    "double_as_float": ("{m}_sig", "const float *sig = {m}_sig(ctx); return sig[0] > 0.0f ? ONK_OK : ONK_ERR;"),
    "int32_as_int64": ("{m}_n", "const int64_t *n = {m}_n(ctx); return n[0] ? ONK_OK : ONK_ERR;"),
    "double_output_as_float": ("{m}_out", "float *out = {m}_out(ctx); out[0] = 1.0f; return ONK_OK;"),
    "write_through_input": ("{m}_sig", "{m}_sig(ctx)[0] = 1.0; return ONK_OK;"),
    "input_as_mutable": ("{m}_sig", "double *sig = {m}_sig(ctx); sig[0] = 1.0; return ONK_OK;"),
}


def write_module(folder: Path, name: str, ext: str, cycle: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.module.yaml").write_text(DESCRIPTOR.format(name=name, ext=ext))
    src = folder / f"{name}.{ext}"
    src.write_text(f'#include "{name}.ports.h"\n' + ROUTINES.format(m=name) + cycle)
    return src


def header_for(folder: Path, name: str) -> Path:
    d = folder / f"{name}.module.yaml"
    ws = Workspace([d], env={}, cwd=folder)
    m = ws.module_at(d)
    assert m is not None, [x.message for x in ws.rep.items]
    inc = folder / "include"
    inc.mkdir(exist_ok=True)
    (inc / f"{name}.ports.h").write_text(module_header(m))
    return inc


def compile_one(src: Path, inc: Path, tmp: Path) -> subprocess.CompletedProcess:
    cxx = src.suffix != ".c"
    cmd = [os.environ.get("CXX", "c++") if cxx else os.environ.get("CC", "cc"), *(CXX_FLAGS if cxx else C_FLAGS),
           "-I", str(ROOT / "runtime" / "include"), "-I", str(inc), "-c", str(src), "-o", str(tmp / "m.o")]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("ext", ["c", "cpp"])
def test_right_types_compile(ext, tmp_path):
    src = write_module(tmp_path, "pacc", ext, RIGHT.format(m="pacc"))
    r = compile_one(src, header_for(tmp_path, "pacc"), tmp_path)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("ext", ["c", "cpp"])
@pytest.mark.parametrize("case", sorted(WRONG))
def test_wrong_use_is_a_compile_error_naming_the_accessor(case, ext, tmp_path):
    accessor, body = WRONG[case]
    accessor = accessor.format(m="pacc")
    src = write_module(tmp_path, "pacc", ext, "int pacc_cycle(onk_ctx *ctx)\n{\n    " + body.format(m="pacc") + "\n}\n")
    r = compile_one(src, header_for(tmp_path, "pacc"), tmp_path)
    assert r.returncode != 0, f"{case} compiled:\n{src.read_text()}"
    lines = r.stderr.splitlines()
    # an error whose message, or the source line the compiler quotes under it, names the accessor
    named = [i for i, line in enumerate(lines) if "error" in line and
             any(re.search(rf"\b{accessor}\b", x) for x in lines[i:i + 2])]
    assert named, r.stderr


def test_element_types_match_the_runtime():
    """C_ELEMENT (the accessors' element types) says what onika.h says of
    each onk_type ('ONK_F64 = 4, /* double */'), for every descriptor type."""
    header = (ROOT / "runtime" / "include" / "onika.h").read_text()
    runtime = dict(re.findall(r"^\s*(ONK_\w+)\s*=\s*\d+,?\s*/\*\s*(\w+)", header, re.M))
    assert set(C_ELEMENT) == set(C_TYPE)
    for t, onk in C_TYPE.items():
        assert runtime.get(onk) == C_ELEMENT[t], (t, onk, runtime.get(onk))


def test_taken_names_get_no_accessor(tmp_path):
    """A port whose accessor would be another name of the header (a routine,
    an enum constant, another port's _len) gets none, said in a comment,
    and the header still compiles."""
    (tmp_path / "clash.module.yaml").write_text(textwrap.dedent("""\
        kind: module
        name: clash
        summary: test module
        timing: periodic
        frequency: 100
        ports:
          - {var: init, type: double, mode: out-var}
          - {var: x, type: double, mode: out-var}
          - {var: x_len, type: double, mode: out-var}
          - {var: N_PORTS, type: double, mode: out-var}
          - {var: PORT_x, type: double, mode: out-var}
          - {var: ok, type: int32, mode: in-var}
        build:
          sources: [clash.c]
        """))
    (tmp_path / "clash.c").write_text("")
    inc = header_for(tmp_path, "clash")
    text = (inc / "clash.ports.h").read_text()
    for var in ("init", "N_PORTS", "PORT_x", "x_len"):
        assert f"no accessor clash_{var}:" in text, var
    assert "no accessor clash_x_len:" in text and "*clash_x(onk_ctx *ctx)" in text  # x keeps its pointer
    assert "const int32_t *clash_ok(const onk_ctx *ctx)" in text and "clash_ok_len(" in text
    src = tmp_path / "use.c"
    src.write_text('#include "clash.ports.h"\n'
                   "double use(onk_ctx *ctx) { return clash_x(ctx)[0] + clash_ok(ctx)[0] + "
                   "ONK_PORT(ctx, clash_PORT_init, double)[0]; }\n")
    r = compile_one(src, inc, tmp_path)
    assert r.returncode == 0, r.stderr


def write_app(folder: Path, cycle: str) -> Path:
    """An application of one job: task src (pacc_src) writes sig and flag,
    task use (pacc_use, the module under test) reads them, its port sig
    renamed to the variable 'feed' (the accessor keeps the module's name)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "pacc_src.module.yaml").write_text(textwrap.dedent("""\
        kind: module
        name: pacc_src
        summary: test module
        timing: periodic
        frequency: 100
        ports:
          - {var: n, type: int32, mode: out-const}
          - {var: feed, type: double, shape: 3, mode: out-var}
          - {var: flag, type: bool, mode: out-var}
        build:
          sources: [pacc_src.c]
        """))
    (folder / "pacc_src.c").write_text('#include "pacc_src.ports.h"\n' + textwrap.dedent("""\
        int pacc_src_init(onk_ctx *ctx) { pacc_src_n(ctx)[0] = 10; return ONK_OK; }
        int pacc_src_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
        int pacc_src_cycle(onk_ctx *ctx)
        {
            double *f = pacc_src_feed(ctx);
            for (uint32_t j = 0; j < pacc_src_feed_len(ctx); j++) f[j] = (double)j;
            pacc_src_flag(ctx)[0] = 1;
            return ONK_OK;
        }
        int pacc_src_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
        int pacc_src_kill(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
        int pacc_src_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
        int pacc_src_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
        """))
    write_module(folder, "pacc", "c", cycle)
    (folder / "pacc_j.job.yaml").write_text(textwrap.dedent("""\
        kind: job
        name: pacc_j
        tasks:
          - {task: src, module: pacc_src}
          - {task: use, module: pacc, rename: {sig: feed}}
        post: {until: pacc_done, timeout: 1}
        """))
    app = folder / "pacc.app.yaml"
    app.write_text("kind: application\nname: pacc\nsubsystems:\n  - name: s\n    icons: [{job: pacc_j}]\n")
    return app


def test_onika_build_wrong_type_is_e084_naming_the_accessor(tmp_path):
    app = write_app(tmp_path / "docs", "int pacc_cycle(onk_ctx *ctx)\n{\n    const float *sig = pacc_sig(ctx);\n"
                                       "    pacc_pacc_done(ctx)[0] = sig[0] > 0.0f;\n    return ONK_OK;\n}\n")
    check = run_onika(["check", app], cwd=tmp_path)
    assert "error[" not in check.stderr, check.stderr  # the documents are right; only the C is wrong
    r = run_onika(["build", app, "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert r.returncode == 1, r.stderr
    assert "error[E084]" in r.stderr and "compiling pacc.c of module 'pacc' failed" in r.stderr, r.stderr
    assert "pacc_sig" in r.stderr, r.stderr
    assert not (tmp_path / "out" / "pacc").exists()


def test_onika_build_right_types_build_and_run(tmp_path):
    app = write_app(tmp_path / "docs", RIGHT.format(m="pacc"))
    r = run_onika(["build", app, "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "out" / "include" / "pacc.ports.h").read_text()
    assert "const double *pacc_sig(const onk_ctx *ctx)" in header  # the module's name, not the job's 'feed'
    assert "feed" not in header
    run = subprocess.run([str(tmp_path / "out" / "pacc"), "--duration", "1", "--report", "out"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    # out[j] = 2 feed[j] + n + flag = 2 j + 10 + 1
    assert "final out = [11, 13, 15]" in run.stdout + run.stderr, run.stdout + run.stderr


def test_library_modules_use_the_accessors():
    """The library shows the way: no module of modules/ reads a port with
    ONK_PORT (the accessors say the type; ONK_PORT stays for user modules,
    and the test modules under tests/ keep using it)."""
    users = [str(p.relative_to(ROOT)) for ext in ("c", "cpp") for p in sorted((ROOT / "modules").glob(f"*/*.{ext}"))
             if "ONK_PORT(" in p.read_text()]
    assert not users, f"modules still using ONK_PORT: {users}"


HAND_WRITTEN = {"fault": "modules/fault/fault.module.yaml",
                "stamp_writer": "tests/parallel/modules/stamp_writer/stamp_writer.module.yaml",
                "stamp_checker": "tests/parallel/modules/stamp_checker/stamp_checker.module.yaml"}


@pytest.mark.parametrize("name", sorted(HAND_WRITTEN))
def test_runtime_tests_hand_written_ports_headers_are_in_the_generated_form(name):
    """runtime/tests/ports/NAME.ports.h (make -C runtime test builds these
    modules without the compiler) is, after its own opening comment, what
    module_header generates: accessors included."""
    d = (ROOT / HAND_WRITTEN[name]).resolve()
    ws = Workspace([d], env={}, cwd=ROOT)
    m = ws.module_at(d)
    assert m is not None, [x.message for x in ws.rep.items]
    guard = f"#ifndef {name.upper()}_PORTS_H\n"
    gen = module_header(m)
    hand = (ROOT / "runtime" / "tests" / "ports" / f"{name}.ports.h").read_text()
    assert hand[hand.index(guard):] == gen[gen.index(guard):]
