"""The README's worked example of the operator's connection, step by step:
build tour, start it with --realtime --serve, attach the console, watch q,
change a gain, toggle the logger while `home` runs, try to turn off the
robot, stop.  The console reads its commands from a pipe here (as a
script would); each command is written when the README's user would type
it."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from conftest import ROOT, run_onika

ONIKA = [sys.executable, "-m", "onika.cli"]


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    out = tmp_path_factory.mktemp("readme_operator") / "tour"
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", out], timeout=600)
    assert r.returncode == 0, r.stderr
    return out / "tour"


def ctl(sock, *args):
    r = run_onika(["ctl", sock, *args])
    assert r.returncode == 0, r.stdout + r.stderr
    return json.loads(r.stdout)


def test_the_worked_example(tour, tmp_path):
    prog = subprocess.Popen([str(tour), "--realtime", "--serve", "--log", str(tmp_path / "run.csv")], cwd=tour.parent,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sock = tour.parent / "tour.sock"     # no XDG_RUNTIME_DIR in the tests' environment: next to the program
    console = None
    try:
        deadline = time.monotonic() + 20
        while not sock.exists():
            assert time.monotonic() < deadline and prog.poll() is None, "the program never served"
            time.sleep(0.02)
        console = subprocess.Popen([*ONIKA, "attach", str(tour)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, cwd=ROOT,
                                   env={k: v for k, v in __import__("os").environ.items() if k != "XDG_RUNTIME_DIR"})

        def say(line):
            console.stdin.write(line + "\n")
            console.stdin.flush()

        say("watch q samples=3")
        say("set ctl.omega 25")
        while ctl(sock, "status")["subsystems"][0]["job"] != "home":
            assert time.monotonic() < deadline + 20, "home never came"
            time.sleep(0.05)
        say("status")
        say("off log")
        say("on log")
        say("off robot")
        say("stop")
        shown, errs = console.communicate(timeout=30)   # closes its input: the console ends
        out, err = prog.communicate(timeout=30)
    finally:
        for p in (console, prog):
            if p and p.poll() is None:
                p.kill()
                p.communicate()
    assert console.returncode == 0, errs
    lines = shown.splitlines()
    assert lines[0].split() == ["time", "cycle", "q[yaw]", "q[shoulder]", "q[elbow]"], shown   # the watch
    assert all(len(l.split()) == 5 for l in lines[1:4]), shown
    assert any(l.startswith("set ctl.omega: done, in arm, at cycle") for l in lines), shown
    assert any(l.startswith("off log: done") and l.endswith("the task is off") for l in lines), shown
    assert any(l.startswith("on log: done") and l.endswith("the task is on") for l in lines), shown
    assert any(l.startswith("off robot: refused: task robot is critical") for l in lines), shown
    assert any(l.startswith("stop: done") for l in lines), shown
    assert any(l.split()[:2] == ["arm", "home"] for l in lines), shown     # status: arm runs home
    assert prog.returncode == 143, err
    assert "onika: tour: stopped by the operator at t=" in err
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    acts = [(a["action"], a.get("task"), a["status"]) for a in meta["operator_actions"]]
    assert acts == [("set", "ctl", "done"), ("off", "log", "done"), ("on", "log", "done"),
                    ("off", "robot", "refused"), ("stop", None, "done")], acts
    assert meta["end"] == {"exit": 143, "reason": "stopped by the operator", "time": meta["end"]["time"]}, meta["end"]
    assert meta["complete"] is True
