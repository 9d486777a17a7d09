"""The wheel, built once per test session, and a fresh virtual environment
holding it, outside the clone (test_wheel.py says how its dependencies are
reached without a download). A plain module, not a conftest.py: a second
conftest would take the name `conftest` that other tests import from
tests/conftest.py. Each test module of this folder makes its fixtures from
wheel() and installed(), which build once per process."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent


def run(cmd, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=300, **kw)


_MADE: dict = {}


def wheel(tmp_path_factory) -> Path:
    if "wheel" in _MADE:
        return _MADE["wheel"]
    out = tmp_path_factory.mktemp("wheel")
    # from a copy of what the wheel is made of, so that setuptools' build/ is not left in the clone (a stale
    # build/lib would go into later wheels); runtime/build is copied too, to show that the wheel leaves it out
    src = tmp_path_factory.mktemp("source")
    for f in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / f, src / f)
    for d in ("compiler", "schemas", "runtime", "modules"):
        shutil.copytree(ROOT / d, src / d, symlinks=True, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    r = run([sys.executable, "-m", "pip", "wheel", src, "--no-deps", "--no-build-isolation", "-q", "-w", out],
            cwd=out)
    assert r.returncode == 0, r.stdout + r.stderr
    wheels = list(out.glob("onika-*.whl"))
    assert len(wheels) == 1, wheels
    _MADE["wheel"] = wheels[0]
    return wheels[0]


def installed(tmp_path_factory) -> dict:
    """A fresh venv holding the wheel; the environment to run its onika in."""
    if "installed" in _MADE:
        return _MADE["installed"]
    whl = wheel(tmp_path_factory)
    base = tmp_path_factory.mktemp("fresh")
    venv = base / "venv"
    r = run([sys.executable, "-m", "venv", "--without-pip", venv])
    assert r.returncode == 0, r.stderr
    py = venv / "bin" / "python"
    site = Path(run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip())
    r = run([sys.executable, "-m", "pip", "--python", py, "install", "-q", "--no-deps", "--no-index", whl])
    assert r.returncode == 0, r.stdout + r.stderr
    (site / "onika_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("ONIKA_PATH", "PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["XDG_CACHE_HOME"] = str(base / "cache")
    where = run([py, "-c", "import onika.resources as r; print(r.__file__); print(r.installed())"], env=env, cwd=base)
    assert where.returncode == 0, where.stderr
    assert where.stdout.split() == [str(site / "onika" / "resources.py"), "True"]
    _MADE["installed"] = {"env": env, "bin": venv / "bin", "site": site, "base": base}
    return _MADE["installed"]


