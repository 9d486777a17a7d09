"""Unit tests of the module library: each module's routines called directly.

For every module in modules/ there is a C (or C++) test program here,
test_NAME.c or test_NAME.cpp, that builds a fake onk_ctx by hand (fake_ctx.h:
ports, modifiers, time, the reconfiguring flag), calls the module's
Init/On/Cycle/Off/Kill/Error/Clear and checks the values they produce.  No
runtime loop: the runtime library is linked only for onk_fail.

This file generates the modules' NAME.ports.h with the compiler
(onika.emit.module_header on the checked descriptors) and NAME.defaults.h
(NAME_DEFAULT_mod: the descriptor's scalar modifier defaults), compiles each
module's sources with the module's own flags (as `onika build` does: C11 or
C++17, -Wall -Wextra -Werror, the descriptor's pkg-config cflags), compiles
the test program (C++ test programs also get urdfdom, for the kinematic table,
and MuJoCo, for reference values), links it with the descriptor's libraries,
runs it in a fresh folder and asserts its last line: "N passed, 0 failed".
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from onika.build import C_FLAGS, CXX_FLAGS, RUNTIME_LIBS
from onika.check import Workspace
from onika.emit import module_header

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
RUNTIME = ROOT / "runtime"
MODULES_DIR = ROOT / "modules"
COMMON = MODULES_DIR / "common"
KIN_URDF = COMMON / "onika_kin_urdf.cpp"
# Another helper owns these modules' tests.
SKIP = {"fault"}
# What a C++ test program needs beyond its module: the URDF -> kin parser and
# MuJoCo (reference values).
CXX_TEST_PKGS = ["urdfdom"]
CXX_TEST_LIBS = ["mujoco"]
LAST = re.compile(r"^(\d+) passed, (\d+) failed$")


def descriptors() -> list[Path]:
    return sorted(p for p in MODULES_DIR.glob("*/*.module.yaml") if p.parent.name not in SKIP)


MODULE_NAMES = [p.name[: -len(".module.yaml")] for p in descriptors()]


def unit_test_source(name: str) -> Path | None:
    for ext in (".c", ".cpp"):
        p = HERE / f"test_{name}{ext}"
        if p.is_file():
            return p
    return None


def pkg(flag: str, pkgs: list[str]) -> list[str]:
    if not pkgs:
        return []
    r = subprocess.run(["pkg-config", flag, *pkgs], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"pkg-config {flag} {' '.join(pkgs)}: {r.stderr.strip()}")
    return r.stdout.split()


def defaults_header(m) -> str:
    """NAME.defaults.h: NAME_DEFAULT_mod for each scalar modifier default of
    the descriptor, so that tests use the values a job gets when it sets none."""
    lines = [f"/* {m.name}.defaults.h - from {m.name}.module.yaml, for the unit tests */",
             f"#ifndef {m.name.upper()}_DEFAULTS_H", f"#define {m.name.upper()}_DEFAULTS_H"]
    for mod in m.modifiers:
        v = mod.default.data if mod.default is not None else None
        if isinstance(v, bool):
            lines.append(f"#define {m.name}_DEFAULT_{mod.name} {int(v)}")
        elif isinstance(v, (int, float)):
            lines.append(f"#define {m.name}_DEFAULT_{mod.name} ({float(v)!r})")
        elif isinstance(v, str):
            lines.append(f"#define {m.name}_DEFAULT_{mod.name} {json.dumps(v)}")
    lines.append("#endif")
    return "\n".join(lines) + "\n"


@dataclass
class Built:
    exe: Path | None = None
    errors: list[str] = field(default_factory=list)


def _compile(cmd: list[str]) -> str | None:
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    return None if r.returncode == 0 else f"$ {' '.join(cmd)}\n{r.stdout}{r.stderr}"


@pytest.fixture(scope="session")
def built(tmp_path_factory) -> dict[str, Built]:
    """Every module's test program, compiled (in parallel) and linked."""
    out = tmp_path_factory.mktemp("modules_unit")
    r = subprocess.run(["make", "-s", "-C", str(RUNTIME)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, "make -C runtime failed:\n" + r.stdout + r.stderr
    librt = RUNTIME / "build" / "libonika_rt.a"

    ws = Workspace(descriptors(), env={}, cwd=ROOT)
    inc = out / "include"
    inc.mkdir()
    modules = {}
    results = {name: Built() for name in MODULE_NAMES}
    for d, name in zip(descriptors(), MODULE_NAMES):
        m = ws.module_at(d)
        if m is None:
            results[name].errors.append(f"{d} does not check: " + "; ".join(x.message for x in ws.rep.items))
            continue
        (inc / f"{m.name}.ports.h").write_text(module_header(m))
        (inc / f"{m.name}.defaults.h").write_text(defaults_header(m))
        modules[m.name] = m

    cc, cxx = os.environ.get("CC", "cc"), os.environ.get("CXX", "c++")
    base_inc = ["-I", str(RUNTIME / "include"), "-I", str(inc)]
    jobs: dict[Path, list[str]] = {}  # object -> command (an object shared by modules is built once)
    objects: dict[str, list[Path]] = {}
    link: dict[str, list[str]] = {}
    obj_dir = out / "obj"

    def source_object(src: Path, cflags: list[str]) -> Path:
        is_cxx = src.suffix != ".c"
        obj = obj_dir / (src.parent.name + "__" + src.name + ".o")
        if obj not in jobs:
            jobs[obj] = [cxx if is_cxx else cc, *(CXX_FLAGS if is_cxx else C_FLAGS), *base_inc, *cflags,
                         "-c", str(src), "-o", str(obj)]
        return obj

    obj_dir.mkdir()
    for name, m in modules.items():
        test = unit_test_source(name)
        if test is None:
            results[name].errors.append(f"no test program tests/modules_unit/test_{name}.c or .cpp")
            continue
        test_cxx = test.suffix == ".cpp"
        try:
            mflags = pkg("--cflags", list(m.pkg_config))
            tflags = pkg("--cflags", CXX_TEST_PKGS) if test_cxx else []
            pkgs = list(dict.fromkeys(list(m.pkg_config) + (CXX_TEST_PKGS if test_cxx else [])))
            plibs = pkg("--libs", pkgs)
        except RuntimeError as e:
            results[name].errors.append(str(e))
            continue
        objs = [source_object((Path(m.dir) / s).resolve(), mflags) for s in m.sources]
        if test_cxx and KIN_URDF.resolve() not in [(Path(m.dir) / s).resolve() for s in m.sources]:
            objs.append(source_object(KIN_URDF, pkg("--cflags", ["urdfdom"])))
        tobj = obj_dir / f"test_{name}.o"
        jobs[tobj] = [cxx if test_cxx else cc, *(CXX_FLAGS if test_cxx else C_FLAGS), *base_inc,
                      "-I", str(HERE), "-I", str(COMMON), *tflags, f'-DONK_TEST_ROOT="{ROOT}"',
                      "-c", str(test), "-o", str(tobj)]
        objects[name] = [tobj, *objs]
        any_cxx = test_cxx or any(not s.endswith(".c") for s in m.sources)
        libs = list(dict.fromkeys(list(m.libraries) + (CXX_TEST_LIBS if test_cxx else [])))
        exe = out / f"test_{name}"
        link[name] = [cxx if any_cxx else cc, "-o", str(exe), *map(str, objects[name]), str(librt),
                      *[f"-l{lib}" for lib in libs], *plibs, *RUNTIME_LIBS]

    # The heavy translation units (Simbody, Eigen) first, so that two cores stay busy.
    def weight(cmd):
        return -sum(("simbody" in a.lower() or "eigen" in a.lower()) for a in cmd)

    order = sorted(jobs, key=lambda o: weight(jobs[o]))
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
        failed = dict(zip(order, pool.map(_compile, [jobs[o] for o in order])))
        ready = []
        for name, objs in objects.items():
            errs = [failed[o] for o in objs if failed.get(o)]
            if errs:
                results[name].errors += errs
            else:
                ready.append(name)
        for name, err in zip(ready, pool.map(_compile, [link[n] for n in ready])):
            if err:
                results[name].errors.append(err)
            else:
                results[name].exe = Path(link[name][2])
    return results


def test_every_module_has_a_unit_test():
    missing = [n for n in MODULE_NAMES if unit_test_source(n) is None]
    assert not missing, f"modules without tests/modules_unit/test_NAME.c(pp): {missing}"


@pytest.mark.parametrize("name", MODULE_NAMES)
def test_module(built, name, tmp_path):
    b = built[name]
    assert b.exe is not None, "\n".join(b.errors)
    r = subprocess.run([str(b.exe)], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    print(r.stdout)
    print(r.stderr)
    lines = r.stdout.strip().splitlines()
    m = LAST.match(lines[-1]) if lines else None
    assert m, f"no final 'N passed, M failed' line (exit {r.returncode}):\n{r.stdout}\n{r.stderr}"
    fails = [ln for ln in lines if ln.startswith("FAIL")]
    assert int(m.group(2)) == 0, "\n".join(fails)
    assert int(m.group(1)) > 0
    assert r.returncode == 0, r.stdout + r.stderr
