"""The example programs run clean under AddressSanitizer with
UndefinedBehaviorSanitizer (everything built with them: runtime, modules,
generated code), and under valgrind's memcheck."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from conftest import ROOT, run_onika

APPS = ["tour", "patrol", "reach_arm3", "reach_arm6", "two_arms"]  # every complete example application


@pytest.mark.parametrize("app", APPS)
def test_runs_clean_under_asan_and_ubsan(app, tmp_path):
    out = tmp_path / "b"
    r = run_onika(["build", ROOT / "examples" / "apps" / f"{app}.app.yaml", "-o", out, "--sanitize", "address"],
                  cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr
    for mode in ("dynamic", "static"):
        p = subprocess.run([str(out / app), "--mode", mode, "--log", "run.csv"], cwd=tmp_path, capture_output=True,
                           text=True,
                           timeout=300, env={"ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0:exitcode=99",
                                             "UBSAN_OPTIONS": "halt_on_error=1:exitcode=98", "PATH": "/usr/bin:/bin"})
        assert p.returncode == 0, p.stderr[-3000:]
        assert "ERROR: AddressSanitizer" not in p.stderr and "runtime error:" not in p.stderr


@pytest.mark.parametrize("app,duration,seen", [("tour", "1.7", "move_to -> hold"),
                                               ("reach_arm6", "0.4", "start -> reach")])
def test_runs_clean_under_valgrind_memcheck(app, duration, seen, tmp_path):
    assert shutil.which("valgrind"), "valgrind is installed by make test (DEB_PACKAGES)"
    out = tmp_path / "b"
    r = run_onika(["build", ROOT / "examples" / "apps" / f"{app}.app.yaml", "-o", out], cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr
    p = subprocess.run(["valgrind", "--error-exitcode=97", "--leak-check=full", "--errors-for-leak-kinds=definite",
                        "-q", str(out / app), "--duration", duration, "--log", "run.csv"], cwd=tmp_path,
                       capture_output=True, text=True,
                       timeout=600)
    # the duration ends the run early: exit 5, after a clean shutdown
    assert p.returncode == 5, p.stderr[-3000:]
    assert seen in p.stdout
