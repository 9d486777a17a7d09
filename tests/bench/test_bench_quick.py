"""The benchmark suite keeps working: bench.py --quick runs every benchmark
with tiny sizes and prints all six figures with their goals.  Nothing about
speed is asserted (issue 7: no timed tests)."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent


def test_bench_quick(tmp_path_factory):
    if subprocess.run(["pkg-config", "--exists", "urdfdom"]).returncode != 0:
        pytest.skip("urdfdom (liburdfdom-dev) is not installed")
    # its own build folder: a `make bench` running meanwhile rewrites build/docs
    r = subprocess.run([sys.executable, str(BENCH / "bench.py"), "--quick", "--build", str(BENCH / "build-quick")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    figures = re.findall(r"^FIGURE (\S+) .*: measured ratio [0-9.]+ \((goal (<=|>=) [0-9.]+\) (PASS|MISS)|no goal\))$",
                         r.stdout, re.M)
    numbers = {f[0] for f in figures}
    for want in ("1a", "1b", "2a", "2b", "3", "4", "5", "6a", "6b", "6c", "8a", "8b", "8c"):
        assert want in numbers, f"figure {want} missing:\n{r.stdout}"
    assert "no cycle lost" in r.stdout
    assert re.search(r"^    per process \(3 processes, one after the other\): [0-9.]+, [0-9.]+, [0-9.]+$", r.stdout, re.M)
    assert "ros2_control" in r.stdout
    assert "== Summary" in r.stdout
