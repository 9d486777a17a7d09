"""The workbench's tests: `onika view` as a process, Debian's Chromium driven
headless by Selenium through Debian's chromedriver (never a downloaded one).

Where Chromium cannot start, the browser tests are skipped with the reason;
under CI (CI=true) that is a failure instead, so the CI machine runs them.
Each browser test saves a screenshot into its output folder (tmp_path), and
also into $ONIKA_VIEW_SHOTS when that is set, to be looked at.

A module of its own, not a conftest.py: the suite's other tests import
tests/conftest.py as `conftest`, which a second conftest.py would shadow.
The test files import the fixtures from here."""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


class Workbench:
    """`onika view ARGS`, started in cwd; url is the address it printed."""

    def __init__(self, args, cwd: Path, env_extra=None):
        env = dict(os.environ)
        env.pop("ONIKA_PATH", None)
        env.update(env_extra or {})
        self.proc = subprocess.Popen([sys.executable, "-m", "onika.cli", "view", *map(str, args)], cwd=cwd, env=env,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"(http://127\.0\.0\.1:(\d+)/\?token=(\S+))", line)
        if not m:
            self.proc.kill()
            raise AssertionError(f"onika view printed no address: {line!r} {self.proc.stderr.read()}")
        self.url, self.port, self.token = m.group(1), int(m.group(2)), m.group(3)

    def stop(self) -> str:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.stderr.read()


@pytest.fixture
def workbench():
    started = []

    def start(args, cwd=ROOT, env_extra=None):
        w = Workbench(args, cwd, env_extra)
        started.append(w)
        return w

    yield start
    for w in started:
        err = w.stop()
        assert "Traceback" not in err, err


def _chrome():
    """A headless Chromium, or the reason there is none."""
    if not (os.path.exists(CHROMIUM) and os.path.exists(CHROMEDRIVER)):
        return None, f"{CHROMIUM} or {CHROMEDRIVER} is not installed (make setup installs chromium and chromium-driver)"
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        return None, f"selenium is not installed: {e}"
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1600,1500",
              "--no-first-run", "--disable-extensions", "--disable-background-networking"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        return webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts), None
    except Exception as e:  # the reason is printed with the skip
        return None, f"Chromium could not start: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"


@pytest.fixture(scope="session")
def chrome():
    driver, why = _chrome()
    if driver is None:
        if os.environ.get("CI") == "true":
            pytest.fail(f"the browser tests must run under CI: {why}")
        print(f"\nskipping the browser tests: {why}", file=sys.stderr)
        pytest.skip(why)
    yield driver
    driver.quit()


@pytest.fixture
def browser(chrome, tmp_path, request):
    """The session's Chromium, on a fresh page; a screenshot at the end."""
    chrome.get("about:blank")
    chrome.get_log("browser")   # drained: what an earlier test's page logged is not this test's
    yield chrome
    shot = tmp_path / f"{request.node.name}.png"
    chrome.save_screenshot(str(shot))
    if os.environ.get("ONIKA_VIEW_SHOTS"):
        d = Path(os.environ["ONIKA_VIEW_SHOTS"])
        d.mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, d / shot.name)
    errors = [e for e in chrome.get_log("browser") if e.get("level") == "SEVERE"]
    chrome.get("about:blank")   # before the workbench stops: the page would try to reconnect
    assert not errors, f"the page logged errors: {errors}"


def wait_for(what: str, fn, timeout: float = 20.0, every: float = 0.05):
    """fn()'s first true value within timeout seconds, else a failure naming what."""
    end = time.monotonic() + timeout
    last = None
    while time.monotonic() < end:
        try:
            v = fn()
        except Exception as e:  # a node replaced while it was read: try again
            last = e
            v = None
        if v:
            return v
        time.sleep(every)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}" + (f" (last error: {last})" if last else ""))
