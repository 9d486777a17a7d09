"""The operator's connection on real programs (issue 14): a program built by
`onika build`, run against MuJoCo with --serve, and a client speaking the
protocol of docs/operator-protocol.md over its Unix socket.

- faulty_wait (tests/faults/apps): with on_error: wait, the injected fault
  suspends its task; the arm holds (no joint moves more than 1e-3 rad while
  it waits) until the operator's clear, and the application then completes.
  A gain changed and a task toggled while it waits are recorded in the run
  log's metadata with the clears.
- --replay-operator: the same program, given that metadata, applies the
  actions at the same ticks without any client; its log is the recorded
  run's, byte for byte.
- two_arms: status per subsystem, and commands that name their task.

The client here is a few lines over a socket on purpose: it is what the
protocol document promises that anyone can write."""

from __future__ import annotations

import concurrent.futures
import csv
import json
import os
import socket
import subprocess
import time
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

FAULTS = ROOT / "tests" / "faults" / "apps"
FAULT_AT = 100


class Rpc:
    """One connection: requests answered in order; notifications kept aside."""

    def __init__(self, path: Path, timeout: float = 30):
        deadline = time.monotonic() + timeout
        while True:
            try:
                self.s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self.s.connect(str(path))
                break
            except OSError:
                self.s.close()
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.05)
        self.s.settimeout(timeout)
        self.buf = b""
        self.next_id = 1
        self.notes: list[dict] = []

    def _line(self) -> dict:
        while b"\n" not in self.buf:
            chunk = self.s.recv(65536)
            if not chunk:
                raise ConnectionError("the program closed the connection")
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return json.loads(line)

    def call(self, method: str, **params) -> dict:
        i = self.next_id
        self.next_id += 1
        self.s.sendall(json.dumps({"jsonrpc": "2.0", "id": i, "method": method, "params": params}).encode() + b"\n")
        while True:
            m = self._line()
            if m.get("id") == i:
                return m
            self.notes.append(m)

    def result(self, method: str, **params):
        m = self.call(method, **params)
        assert "result" in m, m
        return m["result"]

    def close(self):
        self.s.close()


@pytest.fixture(scope="module")
def exes(tmp_path_factory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("operator")
    apps = {"faulty_wait": FAULTS / "faulty_wait.app.yaml",
            "two_arms": ROOT / "examples" / "apps" / "two_arms.app.yaml"}

    def build(name):
        r = run_onika(["build", apps[name], "-o", out / name], timeout=600)
        assert r.returncode == 0, r.stderr
        return out / name / name

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        return dict(zip(apps, pool.map(build, apps)))


FAULT_ARGS = ["--set", "fault.kind=clear", "--set", "fault.clear_after=1", "--set", f"fault.at_cycle={FAULT_AT}"]


def wait_until(pred, timeout=30.0, what="the condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        v = pred()
        if v:
            return v
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture(scope="module")
def live(exes, tmp_path_factory):
    """faulty_wait, run with --serve and --log; the operator waits for the
    fault, reads the arm twice, changes a gain, turns pid off and on, clears
    the fault twice (its Clear fails once), and lets the run finish."""
    d = tmp_path_factory.mktemp("live")
    sock = d / "op.sock"
    p = subprocess.Popen([str(exes["faulty_wait"]), *FAULT_ARGS, "--serve", str(sock), "--log", str(d / "run.csv")],
                         cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen: dict = {}
    try:
        c = Rpc(sock)
        st = wait_until(lambda: (lambda s: s if s["subsystems"][0]["waiting"] else None)(c.result("status")),
                        what="the subsystem to wait for the operator")
        seen["status"] = st
        q1 = c.result("read", vars=["q"])
        time.sleep(0.3)
        q2 = c.result("read", vars=["q"])
        seen["reads"] = (q1, q2)
        # the faulty job's pid is its own task (its torques are renamed): pid@faulty_move_wait
        seen["set"] = c.call("set", target="pid@faulty_move_wait.kp", value=350)
        seen["off_robot"] = c.call("off", task="robot")
        seen["off_other_pid"] = c.call("off", task="pid")
        seen["off_pid"] = c.call("off", task="pid@faulty_move_wait")
        seen["on_other_pid"] = c.call("on", task="pid")
        seen["on_pid"] = c.call("on", task="pid@faulty_move_wait")
        seen["on_other"] = c.call("on", task="nobody")
        seen["clear1"] = c.call("clear", task="fault")
        seen["clear2"] = c.call("clear", task="fault")
        c.close()
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    seen.update(rc=p.returncode, out=out, err=err, dir=d)
    return seen


def test_the_fault_suspends_and_the_job_waits(live):
    st = live["status"]
    tasks = {t["name"]: t for t in st["tasks"]}
    assert st["subsystems"][0]["job"] == "faulty_move_wait", st
    assert tasks["fault"]["state"] == "error", tasks["fault"]
    assert tasks["robot"]["state"] == "on"
    assert "waits for the operator (on_error: wait): task fault is suspended" in live["err"]


def test_the_arm_holds_while_it_waits(live):
    (q1, q2) = live["reads"]
    assert q2["cycle"] > q1["cycle"], "the program did not tick while waiting"
    moved = max(abs(a - b) for a, b in zip(q1["values"]["q"], q2["values"]["q"]))
    assert moved <= 1e-3, f"the arm moved {moved} rad while holding"
    # every row of the log while it waited: from the fault to the clear that passed
    meta = json.loads((live["dir"] / "run.csv.json").read_text())
    clears = [a for a in meta["operator_actions"] if a["action"] == "clear"]
    assert [a["status"] for a in clears] == ["failed", "done"], clears
    with open(live["dir"] / "run.csv") as f:
        rows = list(csv.DictReader(f))
    qcols = [k for k in rows[0] if k.startswith("q[")]
    start = next(i for i, r in enumerate(rows) if r["job[arm]"] == "faulty_move_wait") + FAULT_AT + 2
    end = clears[-1]["cycle"]
    held = rows[start:end]
    assert len(held) > 100, f"only {len(held)} rows of holding"
    for k in qcols:
        vals = [float(r[k]) for r in held]
        assert max(vals) - min(vals) <= 1e-3, f"{k} moved {max(vals) - min(vals)} rad while the arm held"


def test_commands_while_waiting(live):
    s = live["set"]["result"]
    assert s["status"] == "done" and s["applied"] == "now", s     # pid's gains are live
    refused = live["off_robot"]["error"]
    assert refused["code"] == -32001 and refused["data"]["status"] == "refused", refused
    assert "critical" in refused["data"]["why"]
    assert "is not on" in live["off_other_pid"]["error"]["data"]["why"]       # clean_move's pid
    assert "not part of job faulty_move_wait" in live["on_other_pid"]["error"]["data"]["why"]
    assert live["off_pid"]["result"]["state"] == "off"
    assert live["on_pid"]["result"]["state"] == "on"
    unknown = live["on_other"]["error"]
    assert unknown["code"] == -32602 and "pid" in unknown["data"]["valid"], unknown
    failed = live["clear1"]["error"]
    assert failed["data"]["status"] == "failed" and "Clear check 1 fails" in failed["data"]["why"], failed
    assert live["clear2"]["result"]["state"] == "on"


def test_it_continues_after_the_clear(live):
    assert live["rc"] == 0, live["err"]
    assert "arm: faulty_move_wait -> clean_move" in live["out"]
    assert "arm: clean_move -> done" in live["out"]
    meta = json.loads((live["dir"] / "run.csv.json").read_text())
    acts = [(a["action"], a.get("task"), a["status"]) for a in meta["operator_actions"]]
    p = "pid@faulty_move_wait"
    assert acts == [("set", p, "done"), ("off", "robot", "refused"), ("off", "pid", "refused"), ("off", p, "done"),
                    ("on", "pid", "refused"), ("on", p, "done"), ("clear", "fault", "failed"),
                    ("clear", "fault", "done")], acts
    for a in meta["operator_actions"]:
        assert a["subsystem"] == "arm" and a["cycle"] >= a["queued_cycle"] and a["time"] > 0


def test_replay_gives_the_same_log(live, exes, tmp_path):
    r = subprocess.run([str(exes["faulty_wait"]), *FAULT_ARGS, "--replay-operator", str(live["dir"] / "run.csv.json"),
                        "--log", str(tmp_path / "replay.csv")], cwd=tmp_path, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    a = (live["dir"] / "run.csv").read_bytes()
    b = (tmp_path / "replay.csv").read_bytes()
    assert len(a) > 10000
    assert a == b, "the replayed run's log differs from the recorded one"
    meta = json.loads((tmp_path / "replay.csv.json").read_text())
    live_meta = json.loads((live["dir"] / "run.csv.json").read_text())
    strip = lambda acts: [{k: v for k, v in x.items() if k != "queued_cycle"} for x in acts]
    assert strip(meta["operator_actions"]) == strip([x for x in live_meta["operator_actions"]
                                                     if x["status"] != "refused"])


def test_replay_refuses_another_programs_actions(exes, tmp_path):
    meta = tmp_path / "other.csv.json"
    meta.write_text(json.dumps({"operator_actions": [
        {"subsystem": "arm", "time": 0.1, "cycle": 5, "action": "off", "task": "logger", "status": "done"}]}))
    r = subprocess.run([str(exes["faulty_wait"]), "--replay-operator", str(meta)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2, r.stderr
    assert "names task \"logger\", which this program does not have" in r.stderr


def test_two_arms_status_per_subsystem_and_named_tasks(exes, tmp_path):
    sock = tmp_path / "two.sock"
    p = subprocess.Popen([str(exes["two_arms"]), "--realtime", "--serve", str(sock), "--duration", "20"], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        c = Rpc(sock)
        st = c.result("status")
        assert [s["name"] for s in st["subsystems"]] == ["world", "left", "right"]
        assert [s["service"] for s in st["subsystems"]] == [True, False, False]
        desc = c.result("describe")
        names = {t["name"]: t["subsystem"] for t in desc["tasks"]}
        right_pid = next(t for t in desc["tasks"] if t["subsystem"] == "right" and t["module"] == "joint_pid")
        r = c.result("set", target=f"right/{right_pid['name']}.kp", value=310)
        assert r["subsystem"] == "right" and r["status"] == "done", r
        # left's pid writes tau_left, which the world (another subsystem) reads
        left_pid = next(n for n, s in names.items() if s == "left" and n.startswith("pid"))
        e = c.call("off", task=f"left/{left_pid}")["error"]
        assert e["code"] == -32001 and e["data"]["subsystem"] == "left", e
        assert "world reads tau_left" in e["data"]["why"], e
        bad = c.call("set", target=f"world/{right_pid['name']}.kp", value=1)["error"]
        assert bad["code"] == -32602, bad
        c.result("stop")
        c.close()
        out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert p.returncode == 143, err
    assert "stopped by the operator" in err


@pytest.mark.parametrize("every", [1, 7])
def test_the_endpoint_leaves_the_log_as_it_is(exes, tmp_path, every):
    """With --serve (and no client), the run log has the same rows, byte for
    byte: the endpoint's rows come on top of the log's, never instead."""
    logs = []
    for k, extra in enumerate(([], ["--serve", str(tmp_path / "s.sock")])):
        log = tmp_path / f"run{k}.csv"
        r = subprocess.run([str(exes["faulty_wait"]), "--log", str(log), "--log-every", str(every), *extra],
                           cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        logs.append(log.read_bytes())
    assert len(logs[0]) > 1000 and logs[0] == logs[1]
