"""One small invalid document per rule: each case folder under cases/ holds a
document with a line

    # expect: CODE at LINE:COL

and the checker must report exactly that one diagnostic of that severity
(errors for E codes, warnings for W codes), at exactly that place. The place
may name another file of the case folder, `# expect: CODE at FILE:LINE:COL`,
where a diagnostic is reported in a file that is not a document (a robot's
URDF, E150-E159). A case may also say

    # onika-path: DIR [DIR...]

(folders relative to the case) to put on ONIKA_PATH, and

    # check: FILE

to check another document of the case (an application, for the rules of
the whole program that a job's own check cannot see) while the diagnostic
is expected in this one.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from onika.check import Workspace
from onika.codes import CODES

CASES = Path(__file__).parent / "cases"
EXPECT = re.compile(r"#\s*expect:\s*([EWN]\d{3})\s+at\s+(?:([^\s:]+):)?(\d+):(\d+)")
PATHS = re.compile(r"#\s*onika-path:\s*(.+)")
CHECK = re.compile(r"#\s*check:\s*(\S+)")


def _targets():
    out = []
    for f in sorted(CASES.rglob("*.yaml")):
        text = f.read_text(encoding="utf-8", errors="replace")
        m = EXPECT.search(text)
        if m:
            out.append(pytest.param(f, m.group(1), int(m.group(3)), int(m.group(4)), m.group(2) or f.name,
                                    id=str(f.relative_to(CASES))))
    return out


TARGETS = _targets()

# Codes whose invalid input cannot be a file in this tree: git keeps no FIFO
# and no folder that cannot be listed, and a loop of symbolic links would
# trip every tool that walks tests/ (and 100000 documents would not be a
# small case). Each is made in a temporary folder by the test named here,
# which asserts the code.
ELSEWHERE = {
    "E122": "test_file_system.py",  # a loop of symbolic links on the search path
    "E123": "test_file_system.py",  # a folder on the search path that cannot be listed
    "E124": "test_file_system.py",  # a search path past its limits (lowered for the test)
    # a library's cache and its site (a git repository made by the test)
    "E183": "../libraries/test_libraries.py",  # a cached library that no longer matches its lock
    "E184": "../libraries/test_libraries.py",  # a branch that moved upstream since it was locked
    "E185": "../libraries/test_libraries.py",  # a site that cannot be reached, a revision it lacks
}


@pytest.mark.parametrize("path,code,line,col,file", TARGETS)
def test_case(path: Path, code: str, line: int, col: int, file: str, monkeypatch):
    case_dir = path.parent
    monkeypatch.chdir(case_dir)
    text = path.read_bytes().decode("utf-8", errors="replace")  # some cases are not UTF-8 on purpose
    m = PATHS.search(text)
    env = {"ONIKA_PATH": os.pathsep.join(str(case_dir / d) for d in m.group(1).split()) if m else ""}
    other = CHECK.search(text)
    target = case_dir / other.group(1) if other else path
    ws = Workspace([target], env=env)
    ws.check_file(target)
    severity = {"E": "error", "W": "warning", "N": "note"}[code[0]]
    got = [(d.code, d.pos.file if d.pos else None, d.pos.line if d.pos else None, d.pos.col if d.pos else None)
           for d in ws.rep.sorted() if d.severity == severity]
    assert got == [(code, file, line, col)], "\n".join(f"{d.pos}: {d.code}: {d.message}" for d in ws.rep.sorted())


def test_every_code_has_a_case():
    """Each documented code of onika check is exercised by at least one
    invalid document (or, for the few in ELSEWHERE, by the test named
    there); each code of onika build by a test under tests/build."""
    covered = {p.values[1] for p in TARGETS}
    covered |= {c for c, test in ELSEWHERE.items() if c in (CASES.parent / test).read_text()}
    missing = sorted(c for c, code in CODES.items() if code.stage == "check" and c not in covered)
    assert not missing, f"codes without a test case in tests/check/cases (or a test in ELSEWHERE): {missing}"
    import importlib.util
    build = CASES.parent.parent / "build"
    spec = importlib.util.spec_from_file_location("test_build_errors", build / "test_build_errors.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    asserted = {c for c, _, _ in mod.CASES}
    tests = "".join(f.read_text() for f in sorted(build.glob("test_*.py")))
    asserted |= {c for c in CODES if f"error[{c}]" in tests}
    untested = sorted(c for c, code in CODES.items() if code.stage == "build" and c not in asserted)
    assert not untested, f"build codes that no test under tests/build asserts: {untested}"
