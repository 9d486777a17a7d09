"""What onika build refuses after the checker has accepted the documents:
one fixture folder per code under fixtures/, each holding the application
(named after the code) and what it uses."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import run_onika

FIXTURES = Path(__file__).parent / "fixtures"

CASES = [
    ("E081", "b081", "state variable 'v' is int32 scalar in job 'b081_two' but double scalar in job 'b081_one'"),
    ("E082", "b082", "need init orders that cannot all hold at once (tasks a, b)"),
    ("E083", "b083", "application 'b083_pair' has 2 subsystems"),
    ("E084", "b084", "compiling b084_broken.c of module 'b084_broken' failed"),
    ("E085", "b085", "job 'home' is used in subsystem 's' with different settings or renames"),
    ("E092", "b092", "subsystem 's' reads 'v' from another subsystem (external in job 'b092_j'), but no other"),
]


@pytest.mark.parametrize("code,app,message", CASES, ids=[c[0] for c in CASES])
def test_build_refuses(code, app, message, tmp_path):
    folder = FIXTURES / code
    check = run_onika(["check", folder / f"{app}.app.yaml"], cwd=tmp_path)
    assert "error[" not in check.stderr, check.stderr  # valid documents: only the build can tell
    r = run_onika(["build", folder / f"{app}.app.yaml", "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert r.returncode == 1, r.stderr
    assert f"error[{code}]" in r.stderr and message in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out" / app).exists()  # no program

