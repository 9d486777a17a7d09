"""Every test file is part of `make test`: pytest's default norecursedirs
skips folders named build, and tests/build went unrun that way until the
project listed its own (pyproject.toml).  This test collects the suite as
`make test` does and compares it with the test files on disk."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT


def test_every_test_file_is_collected():
    r = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "tests"], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    collected = {line.split("::")[0] for line in r.stdout.splitlines() if "::" in line}
    on_disk = {str(p.relative_to(ROOT)) for p in (ROOT / "tests").rglob("test_*.py")
               if "node_modules" not in p.parts}
    assert on_disk - collected == set(), r.stdout[-2000:] + r.stderr[-2000:]
    assert "tests/build/test_e2e.py" in collected
