"""Shared helpers: run the checker in-process or as the installed command."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ONIKA = [sys.executable, "-m", "onika.cli"]


def run_onika(args, cwd=ROOT, env_extra=None, timeout=60, input_bytes=None):
    """Run `onika ARGS` as a separate process; returns CompletedProcess (text)."""
    env = dict(os.environ)
    env.pop("ONIKA_PATH", None)
    env.update(env_extra or {})
    return subprocess.run(ONIKA + [str(a) for a in args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, input=input_bytes)


@pytest.fixture
def onika():
    return run_onika


def pytest_configure(config):
    """onika build's object cache (ONIKA_CACHE) is the session's own: one
    temporary folder for every build of the run, never the user's
    ~/.cache/onika (tests that count cache hits give theirs)."""
    if "ONIKA_CACHE" not in os.environ:
        import tempfile
        os.environ["ONIKA_CACHE"] = config._onika_cache = tempfile.mkdtemp(prefix="onika-test-cache-")


def pytest_unconfigure(config):
    made = getattr(config, "_onika_cache", None)
    if made:
        import shutil
        shutil.rmtree(made, ignore_errors=True)
        os.environ.pop("ONIKA_CACHE", None)
