"""`onika view`'s server without a browser: where it listens, what it
answers, and bad input (tokens, hosts, files outside the project, malformed
and oversized WebSocket messages, a program that is not there)."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import urllib.error
import urllib.request

import pytest
from websockets.sync.client import connect

from view_harness import ROOT, workbench  # noqa: F401 (a fixture)


def get(w, path, token=True, host=None):
    url = f"http://127.0.0.1:{w.port}{path}"
    if token:
        url += ("&" if "?" in url else "?") + f"token={w.token}"
    req = urllib.request.Request(url, headers={"Host": host} if host else {})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, r.read(), dict(r.headers)
    except urllib.error.HTTPError as e:
        return e.code, e.read(), dict(e.headers)


def test_listens_on_loopback_only(workbench):
    w = workbench(["examples"])
    listening = []   # the kernel's table of TCP sockets: local address, state 0A (LISTEN)
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as f:
            for row in f.readlines()[1:]:
                local, state = row.split()[1], row.split()[3]
                if state == "0A" and int(local.rsplit(":", 1)[1], 16) == w.port:
                    listening.append(local.rsplit(":", 1)[0])
    assert listening == ["0100007F"], listening   # 127.0.0.1 only (no 0.0.0.0, no IPv6)
    # and it is not reachable on another address of this machine
    others = [a for a in socket.gethostbyname_ex(socket.gethostname())[2] if not a.startswith("127.")]
    for addr in others:
        with pytest.raises(OSError):
            socket.create_connection((addr, w.port), timeout=2).close()


def test_documents_and_token(workbench):
    w = workbench(["."])
    status, body, _ = get(w, "/api/project", token=False)
    assert status == 401 and b"token" in body
    status, body, _ = get(w, "/api/project")
    assert status == 200
    docs = {(d["kind"], d["name"]) for d in json.loads(body)["documents"]}
    assert {("application", "tour"), ("job", "move_to"), ("module", "joint_pid")} <= docs
    status, body, headers = get(w, "/", token=False)   # the page itself is public code; its CSP forbids inline scripts
    assert status == 200 and b"app.js" in body and "script-src 'self'" in headers["content-security-policy"]
    status, body, _ = get(w, "/api/doc?id=examples/jobs/move_to.job.yaml")
    doc = json.loads(body)
    assert doc["svg"].startswith("<?xml") and [t["task"] for t in doc["tasks"]] == ["robot", "traj", "ctl", "watch"]


@pytest.mark.parametrize("path", ["/etc/passwd", "../../../../etc/passwd", "examples/../../../etc/passwd",
                                  ".venv/../../../../etc/hostname"])
def test_files_outside_the_project_are_refused(workbench, path):
    w = workbench(["."])
    status, body, _ = get(w, "/api/source?path=" + urllib.request.quote(path))
    assert status in (403, 404), body
    assert b"root:" not in body
    status, body, _ = get(w, "/api/source?path=examples/jobs/home.job.yaml")
    assert status == 200 and "kind: job" in json.loads(body)["lines"]


def test_other_hosts_are_refused(workbench):
    w = workbench(["examples"])
    status, _, _ = get(w, "/api/project", host="evil.example")   # DNS rebinding
    assert status == 400


def test_bad_websocket_messages_get_errors(workbench):
    w = workbench(["examples"])
    with pytest.raises(Exception):   # no token: closed at once
        with connect(f"ws://127.0.0.1:{w.port}/ws") as ws:
            ws.recv(timeout=5)
    with connect(f"ws://127.0.0.1:{w.port}/ws?token={w.token}", max_size=None) as ws:
        hello = json.loads(ws.recv(timeout=5))
        assert hello["type"] == "live" and hello["describe"] is None

        def answer(text):
            ws.send(text)
            while True:
                m = json.loads(ws.recv(timeout=10))
                if m["type"] in ("error", "reply"):
                    return m

        assert "not JSON" in answer("{nope")["message"]
        assert "JSON object" in answer("[1, 2]")["message"]
        assert "unknown op" in answer(json.dumps({"op": "format_disk", "id": 3}))["message"]
        big = answer(json.dumps({"op": "plot", "vars": ["x" * 200_000]}))
        assert "too large" in big["message"]
        m = answer(json.dumps({"op": "attach", "id": 4, "address": str(ROOT / "no-such.sock")}))
        assert m["id"] == 4 and "cannot attach" in m["message"] and "no such socket" in m["message"]
        m = answer(json.dumps({"op": "command", "id": 5, "method": "stop", "params": {}}))
        assert "not attached" in m["message"]
        m = answer(json.dumps({"op": "plot", "id": 6, "vars": "q"}))
        assert "list" in m["message"]
        ws.send(b"\x00\x01")
        assert "binary" in json.loads(ws.recv(timeout=5))["message"]
    # the server kept running
    status, _, _ = get(w, "/api/project")
    assert status == 200


def test_bad_arguments(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "onika.cli", "view", *a], capture_output=True, text=True,
                                    timeout=30, cwd=tmp_path)
    r = run("no-such-folder")
    assert r.returncode == 2 and "no such file or folder: no-such-folder" in r.stderr
    (tmp_path / "bad.csv").write_text("time\n1\n")
    r = run("bad.csv")
    assert r.returncode == 2 and "no metadata file bad.csv.json" in r.stderr
    r = run(".", "--frames", "x")
    assert r.returncode == 2 and "--frames goes with a run log" in r.stderr
    r = run(".", "--port", "70000")
    assert r.returncode == 2 and "--port 70000" in r.stderr
    assert "Traceback" not in r.stderr
