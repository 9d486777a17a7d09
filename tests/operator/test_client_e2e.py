"""The client against a real program: tour built by `onika build`, started
with `--realtime --serve`, driven by onika.client, `onika ctl` and `onika
attach`, then stopped by the operator.

This needs the runtime's endpoint (onk_serve.c, branches main and wa): a
program whose --help has no --serve skips these tests, saying so.
"""

from __future__ import annotations

import os
import queue
import subprocess
import tempfile
import threading
import time

import pytest

from conftest import ROOT, run_onika
from onika.client import Client, OperatorError, find_socket


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    out = tmp_path_factory.mktemp("e2e_operator") / "tour"
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", out], timeout=600)
    if r.returncode != 0 and "undefined reference" in r.stderr:
        pytest.skip("the runtime does not have the operator's symbols yet (branches main, wa): " +
                    r.stderr.strip().splitlines()[-1])
    assert r.returncode == 0, r.stderr
    exe = out / "tour"
    usage = subprocess.run([str(exe), "--help"], capture_output=True, text=True, timeout=30)
    if "--serve" not in usage.stdout + usage.stderr:
        pytest.skip("the program has no --serve yet: the runtime's endpoint lands from branches main and wa")
    return exe


class Running:
    """The program, with its output lines collected by threads."""

    def __init__(self, exe, *args, env=None):
        self.lines: "queue.Queue[str]" = queue.Queue()
        self.output: list[str] = []
        self.proc = subprocess.Popen([str(exe), *args], cwd=exe.parent, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, env=env)
        for stream in (self.proc.stdout, self.proc.stderr):
            threading.Thread(target=self._read, args=(stream,), daemon=True).start()

    def _read(self, stream):
        for line in stream:
            self.output.append(line)
            self.lines.put(line)

    def address(self, timeout=20.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.1)
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            if line.startswith("onika: serving on "):
                return line[len("onika: serving on "):].strip()
        raise AssertionError("no 'onika: serving on' line:\n" + "".join(self.output))

    def end(self, timeout=20.0) -> int:
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise AssertionError("the program did not end:\n" + "".join(self.output))


def test_status_watch_set_and_stop(tour):
    sock = os.path.join(tempfile.mkdtemp(prefix="onk-e2e-"), "tour.sock")
    run = Running(tour, "--realtime", "--serve", sock)
    try:
        address = run.address()
        assert address == f"unix:{sock}"
        assert oct(os.stat(sock).st_mode & 0o777) == "0o600"
        with Client(address) as c:
            d = c.describe()
            assert d["application"] == "tour" and d["clock"] == "realtime"
            ctl = next(t for t in d["tasks"] if t["name"] == "ctl")
            assert {m["name"]: m["live"] for m in ctl["modifiers"]} == {"omega": True, "zeta": True,
                                                                       "feedforward": False,
                                                                       "implicit_damping": False,
                                                                       "friction_band": True,
                                                                       "effort_scale": True}
            st = c.status()
            assert st["subsystems"][0]["name"] == "arm" and st["subsystems"][0]["job"] in ("move_to", "hold")
            with c.subscribe(["q", "q_err"], rate=50) as sub:
                samples = [sub.get(timeout=10) for _ in range(5)]
            assert all(len(s.values["q"]) == 3 for s in samples)
            cycles = [s.cycle for s in samples]
            assert cycles == sorted(cycles) and len(set(cycles)) == 5
            r = c.set("ctl.omega", 25)
            assert r["status"] == "done" and r["cycle"] - r["queued_cycle"] <= 2
            with pytest.raises(OperatorError) as e:
                c.off("robot")
            assert e.value.code == -32001 and e.value.data["status"] == "refused"
            with pytest.raises(OperatorError) as e:
                c.on("pdi")
            assert e.value.code == -32602 and "ctl" in e.value.data["valid"]
            # the command line tools on the same program
            r = run_onika(["ctl", sock, "read", "q_err"])
            assert r.returncode == 0, r.stderr
            r = run_onika(["attach", sock], input_bytes="status\nwatch q rate=20 samples=3\n")
            assert r.returncode == 0, r.stderr
            assert "ctl" in r.stdout and r.stdout.count("\n") > 5
            assert c.stop()["command"] == "stop"
        assert run.end() == 143
    finally:
        if run.proc.poll() is None:
            run.proc.kill()
            run.proc.wait()


def test_the_default_socket_is_found_from_the_program(tour):
    rdir = tempfile.mkdtemp(prefix="onk-xdg-")
    env = dict(os.environ, XDG_RUNTIME_DIR=rdir)
    run = Running(tour, "--realtime", "--serve", env=env)
    try:
        address = run.address()
        assert address == f"unix:{rdir}/onika-tour-{run.proc.pid}.sock"
        assert find_socket(str(tour), runtime_dir=rdir) == address
        r = run_onika(["ctl", tour, "stop"], env_extra={"XDG_RUNTIME_DIR": rdir})
        assert r.returncode == 0, r.stderr
        assert run.end() == 143
    finally:
        if run.proc.poll() is None:
            run.proc.kill()
            run.proc.wait()
