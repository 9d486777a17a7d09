"""Golden files of the generated C, compared byte for byte.

Each folder here is a case: `input` names an application (relative to the
repository), and `expected/` holds the files that `onika build APP -o
tests/golden/CASE` writes: APP.c and include/NAME.ports.h. Every expected .c
is also compiled with -std=c11 -Wall -Wextra -Werror.

To refresh the expected files after a deliberate change to the generated
code, run

    ONIKA_UPDATE_GOLDEN=1 .venv/bin/python -m pytest -q tests/golden

and read `git diff tests/golden` before committing it.
"""

from __future__ import annotations

import difflib
import os
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT
from onika.check import Workspace
from onika.emit import module_header, program_c
from onika.plan import make_plan

HERE = Path(__file__).parent
CASES = sorted(p for p in HERE.iterdir() if (p / "input").is_file())
UPDATE = os.environ.get("ONIKA_UPDATE_GOLDEN") == "1"


def generate(case: Path) -> dict[str, str]:
    app_file = ROOT / (case / "input").read_text().strip()
    ws = Workspace([app_file], env={}, cwd=ROOT)
    app = ws.app_at(app_file)
    assert app is not None, [d.message for d in ws.rep.items]
    plan = make_plan(app, ws.shown(app_file), str(case), ws.rep)
    assert plan is not None, [d.message for d in ws.rep.items]
    files = {f"{plan.name}.c": program_c(plan)}
    files.update({f"include/{m.name}.ports.h": module_header(m) for m in plan.modules})
    return files


@pytest.mark.parametrize("case", CASES, ids=lambda p: p.name)
def test_generated_c_matches_golden(case: Path):
    files = generate(case)
    expected_dir = case / "expected"
    if UPDATE:
        for name, text in files.items():
            (expected_dir / name).parent.mkdir(parents=True, exist_ok=True)
            (expected_dir / name).write_text(text, encoding="utf-8")
    existing = sorted(str(p.relative_to(expected_dir)) for p in expected_dir.rglob("*") if p.is_file())
    assert existing == sorted(files), "the generated files differ from the expected set"
    for name, text in files.items():
        want = (expected_dir / name).read_text(encoding="utf-8")
        if text != want:
            diff = "".join(difflib.unified_diff(want.splitlines(True), text.splitlines(True),
                                                f"expected/{name}", f"generated/{name}"))
            pytest.fail(f"{case.name}/{name} differs from its golden file "
                        f"(ONIKA_UPDATE_GOLDEN=1 refreshes it):\n{diff}")


@pytest.mark.parametrize("case", CASES, ids=lambda p: p.name)
def test_golden_c_compiles_with_warnings_as_errors(case: Path, tmp_path):
    expected_dir = case / "expected"
    for c_file in sorted(expected_dir.glob("*.c")):
        r = subprocess.run(["cc", "-std=c11", "-Wall", "-Wextra", "-Werror", "-c", str(c_file),
                            "-I", str(ROOT / "runtime" / "include"), "-I", str(expected_dir / "include"),
                            "-o", str(tmp_path / "out.o")], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("case", CASES, ids=lambda p: p.name)
def test_golden_ports_headers_compile_as_c_and_cxx(case: Path, tmp_path):
    """Every generated NAME.ports.h (its typed accessors included) compiles
    alone, as C11 and as C++17, with warnings as errors."""
    expected_dir = case / "expected"
    for h in sorted((expected_dir / "include").glob("*.ports.h")):
        for compiler, std, lang in (("cc", "-std=c11", "c"), ("c++", "-std=c++17", "c++")):
            r = subprocess.run([compiler, std, "-Wall", "-Wextra", "-Werror", "-x", lang, "-c", str(h),
                                "-I", str(ROOT / "runtime" / "include"), "-o", str(tmp_path / "out.o")],
                               capture_output=True, text=True)
            assert r.returncode == 0, f"{h.name} as {lang}:\n{r.stderr}"


def test_generation_is_deterministic_across_processes(tmp_path):
    """Same input, same bytes: two processes with different hash seeds."""
    outs = []
    for seed in ("1", "2"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        code = ("import sys; sys.path.insert(0, %r); from test_golden import generate; from pathlib import Path; "
                "files = generate(Path(%r)); sys.stdout.write(''.join(k + chr(0) + v for k, v in sorted(files.items())))"
                % (str(HERE), str(CASES[0])))
        r = subprocess.run([os.sys.executable, "-c", code], env=env, capture_output=True, text=True,
                           cwd=str(ROOT / "tests"))
        assert r.returncode == 0, r.stderr
        outs.append(r.stdout)
    assert outs[0] == outs[1] and len(outs[0]) > 1000
