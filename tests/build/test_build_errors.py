"""onika check and onika build agree: one fixture folder per code under
fixtures/, each holding the application (named after the code) and what it
uses. `check` reports each of these program-level errors itself, with the
same message as `build` (the README's promise: build never finds an error in
an application that check accepted, apart from the C compiler's errors and
missing files); E084 is the C compiler's, which only the build meets."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import run_onika

FIXTURES = Path(__file__).parent / "fixtures"

CASES = [
    ("E081", "b081", "state variable 'v' is int32 scalar in job 'b081_two' but double scalar in job 'b081_one'"),
    ("E082", "b082", "need init orders that cannot all hold at once: a before b ('c1' comes from subsystem 'sa'); b before a"),
    ("E083", "b083", "application 'b083_pair' has 2 subsystems"),
    ("E084", "b084", "compiling b084_broken.c of module 'b084_broken' failed"),
    ("E085", "b085", "job 'home' is used in subsystem 's' with different settings or renames"),
    ("E092", "b092", "subsystem 's' reads 'v' from another subsystem (external in job 'b092_j'), but no other"),
]


ONLY_BUILD = {"E084"}   # the C compiler's error


@pytest.mark.parametrize("code,app,message", CASES, ids=[c[0] for c in CASES])
def test_check_and_build_refuse_alike(code, app, message, tmp_path):
    folder = FIXTURES / code
    check = run_onika(["check", folder / f"{app}.app.yaml"], cwd=tmp_path)
    if code in ONLY_BUILD:
        assert "error[" not in check.stderr, check.stderr  # valid documents: only the compiler can tell
    else:
        assert check.returncode == 1 and f"error[{code}]" in check.stderr and message in check.stderr, check.stderr
        assert check.stderr.count("error[") == 1, check.stderr
    r = run_onika(["build", folder / f"{app}.app.yaml", "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert r.returncode == 1, r.stderr
    assert f"error[{code}]" in r.stderr and message in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out" / app).exists()  # no program


def test_check_codes_of_every_fixture(tmp_path):
    """Every fixture folder named after a code: check gives that code (or,
    for the compiler's, nothing), so a new build-only error cannot creep in."""
    listed = {c for c, _, _ in CASES}
    folders = sorted(p.name for p in FIXTURES.iterdir() if p.is_dir() and p.name[0] == "E")
    assert set(folders) == listed, (folders, listed)


def test_an_application_of_one_subsystem_may_leave_externals_to_others(tmp_path):
    """Like a gap (W001, then E080 at build): one subsystem reading a variable
    that no subsystem writes can still be an icon in an application whose
    other subsystem writes it, so check warns (W002) and build refuses (E092)."""
    f = FIXTURES / "E092" / "b092_alone.app.yaml"
    check = run_onika(["check", f], cwd=tmp_path)
    assert check.returncode == 0 and "warning[W002]" in check.stderr, check.stderr
    r = run_onika(["build", f, "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert r.returncode == 1 and "error[E092]" in r.stderr, r.stderr
