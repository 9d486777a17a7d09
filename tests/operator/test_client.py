"""onika.client against a JSON-RPC endpoint on a real Unix socket
(endpoint.py): addresses, finding a program's socket, framing, replies
matched to their requests by id, samples to their subscriptions, errors."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

import pytest

from endpoint import Endpoint
from onika.client import (Address, Client, NoConnection, OperatorError, find_socket, parse_address, read_token,
                          runtime_sockets)


@pytest.fixture
def ep():
    e = Endpoint()
    yield e
    e.close()


def _listening_socket(path: str) -> socket.socket:
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.bind(path)
    s.listen(1)
    return s


# --- addresses ----------------------------------------------------------------

def test_addresses():
    assert parse_address("unix:/run/x.sock") == Address("unix", path="/run/x.sock")
    assert parse_address("build/tour/tour.sock") == Address("unix", path="build/tour/tour.sock")
    assert parse_address("tcp:127.0.0.1:7000") == Address("tcp", host="127.0.0.1", port=7000)
    assert parse_address("tcp:[::1]:7000") == Address("tcp", host="::1", port=7000)
    assert str(parse_address("tcp:[::1]:7000")) == "tcp:[::1]:7000"
    for bad in ("tcp:127.0.0.1", "tcp::80", "tcp:host:0", "tcp:host:99999", "tcp:host:x", "unix:"):
        with pytest.raises(ValueError):
            parse_address(bad)


def test_find_socket_of_a_socket_a_program_or_an_application(tmp_path, monkeypatch):
    d = tempfile.mkdtemp(prefix="onk-fs-")
    monkeypatch.setenv("XDG_RUNTIME_DIR", d)
    prog = os.path.join(d, "tour")
    open(prog, "w").close()
    # nothing yet: the message says where it looked and what to do
    with pytest.raises(NoConnection, match=r"tour\.sock.*--serve"):
        find_socket(prog)
    # $XDG_RUNTIME_DIR/onika-APP-PID.sock: the newest of a live process; a dead process's is skipped
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    socks = []
    for pid in (os.getpid(), dead.pid):
        socks.append(_listening_socket(os.path.join(d, f"onika-tour-{pid}.sock")))
        time.sleep(0.01)
    _listening_socket(os.path.join(d, "onika-tour2-1.sock"))   # another application
    mine = os.path.join(d, f"onika-tour-{os.getpid()}.sock")
    assert runtime_sockets("tour", d) == [mine]
    assert find_socket(prog) == f"unix:{mine}"
    assert find_socket("tour") == f"unix:{mine}"                # an application's name
    # PROGRAM.sock next to the program comes first
    socks.append(_listening_socket(prog + ".sock"))
    assert find_socket(prog) == f"unix:{prog}.sock"
    # a socket, or an address, as given
    assert find_socket(mine) == f"unix:{mine}"
    assert find_socket("tcp:127.0.0.1:9") == "tcp:127.0.0.1:9"
    with pytest.raises(NoConnection, match="no such socket or program"):
        find_socket(os.path.join(d, "nothing", "here"))
    with pytest.raises(NoConnection, match="neither a socket nor a program"):
        find_socket(d)
    for s in socks:
        s.close()


def test_no_listener_is_a_clear_error():
    d = tempfile.mkdtemp(prefix="onk-nl-")
    with pytest.raises(NoConnection, match=r"no such socket; is the program running with --serve\?"):
        Client(os.path.join(d, "gone.sock"))
    # a socket file left behind by a program that ended
    path = os.path.join(d, "stale.sock")
    _listening_socket(path).close()
    with pytest.raises(NoConnection, match="nothing listens there"):
        Client(f"unix:{path}")


def test_read_token(tmp_path):
    (tmp_path / "t").write_text("  s3cret  \nsecond line\n")
    assert read_token(str(tmp_path / "t")) == "s3cret"


# --- requests and replies -------------------------------------------------------

def test_call_and_the_helpers(ep):
    with Client(ep.address) as c:
        assert c.status()["subsystems"][0]["job"] == "move_to"
        assert [t["name"] for t in c.describe()["tasks"]][:3] == ["robot", "traj", "pid"]
        assert c.read("q", "q_err")["values"] == {"q": [0.1, 0.2, 0.3], "q_err": 0.004}
        r = c.set("pid.kp", 50)
        assert (r["command"], r["status"], r["target"]) == ("set", "done", "pid.kp")
        assert c.set("traj.duration", 2.0)["status"] == "deferred"   # not live, task on
        assert c.off("logger")["state"] == "off" and c.on("logger")["state"] == "on"
        assert c.clear("fault")["state"] == "on"
        assert c.pause()["status"] == "done" and c.resume()["status"] == "done"
        assert c.step(10)["n"] == 10
    sent = [r for r in ep.received if r.get("method") == "set"]
    assert sent[0] == {"jsonrpc": "2.0", "id": sent[0]["id"], "method": "set",
                       "params": {"target": "pid.kp", "value": 50}}
    assert len({r["id"] for r in ep.received}) == len(ep.received)   # one id per request


def test_errors_carry_code_message_and_data(ep):
    with Client(ep.address) as c:
        with pytest.raises(OperatorError) as e:
            c.off("robot")
        assert e.value.code == -32001
        assert e.value.data["status"] == "refused" and "critical" in e.value.data["why"]
        with pytest.raises(OperatorError) as e:
            c.on("pdi")
        assert e.value.code == -32602 and "pid" in e.value.data["valid"]
        with pytest.raises(OperatorError) as e:
            c.call("nonsense")
        assert e.value.code == -32601 and e.value.as_json()["data"]["valid"][0] == "describe"
        # the connection is still good after errors
        assert c.status()["cycle"] == 617


def test_the_token_goes_with_every_request():
    ep = Endpoint(token="s3cret")
    try:
        with Client(ep.address) as c:
            with pytest.raises(OperatorError) as e:
                c.status()
            assert e.value.code == -32002
        with Client(ep.address, token="s3cret") as c:
            assert c.status()["application"] == "tour"
            c.read("q")
        assert all(r["params"].get("token") == "s3cret" for r in ep.received[1:])
    finally:
        ep.close()


def test_replies_split_into_single_bytes_and_glued_to_samples():
    ep = Endpoint(split_replies=True, glue_samples=True)
    try:
        with Client(ep.address) as c:
            for _ in range(3):
                assert c.status()["cycle"] == 617
            assert c.read("q")["values"]["q"] == [0.1, 0.2, 0.3]
            assert c.bad_lines == 0
    finally:
        ep.close()


def test_replies_are_matched_by_id_not_by_order(ep):
    with Client(ep.address) as c:
        slow = {}
        t = threading.Thread(target=lambda: slow.update(r=c.call("slow", delay=0.5)))
        t.start()
        time.sleep(0.1)
        t0 = time.monotonic()
        assert c.status()["application"] == "tour"     # answered while 'slow' still waits
        assert time.monotonic() - t0 < 0.4
        t.join(5)
        assert slow["r"] == {"slow": True}


def test_calls_from_many_threads(ep):
    with Client(ep.address) as c:
        out = []

        def worker(i):
            for _ in range(20):
                out.append(c.read("q_err")["values"]["q_err"] == 0.004 and c.status()["cycle"] == 617)

        threads = [threading.Thread(target=worker, args=(i,)) for i in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(30)
        assert out == [True] * 80


def test_a_connection_that_ends_fails_waiting_calls(ep):
    c = Client(ep.address, timeout=5)
    result = {}

    def wait_slow():
        try:
            c.call("slow", delay=3)
        except NoConnection as e:
            result["e"] = str(e)

    t = threading.Thread(target=wait_slow)
    t.start()
    time.sleep(0.2)
    ep.close()   # the program goes away while a call waits
    t.join(5)
    assert "before the reply" in result["e"]
    assert c.closed
    with pytest.raises(NoConnection):
        c.status()
    c.close()


def test_stop_then_the_connection_ends(ep):
    with Client(ep.address) as c:
        assert c.stop()["command"] == "stop"
        deadline = time.monotonic() + 5
        while not c.closed and time.monotonic() < deadline:
            time.sleep(0.01)
        assert c.closed


def test_a_call_that_gets_no_reply_times_out(tmp_path):
    d = tempfile.mkdtemp(prefix="onk-to-")
    path = os.path.join(d, "mute.sock")
    srv = _listening_socket(path)   # accepts (the kernel's backlog), never answers
    try:
        with Client(path, timeout=0.3) as c:
            with pytest.raises(NoConnection, match="no reply to 'status' within 0.3 s"):
                c.status()
    finally:
        srv.close()


# --- subscriptions ---------------------------------------------------------------

def test_samples_go_to_their_subscription(ep):
    with Client(ep.address) as c:
        a = c.subscribe(["q", "q_err"], rate=200)
        b = c.subscribe("traj_done", rate=100)
        assert a.id != b.id and a.rate == 200 and a.reply["subscription"] == a.id
        got_a = [a.get(timeout=5) for _ in range(10)]
        got_b = [b.get(timeout=5) for _ in range(5)]
        assert all(set(s.values) == {"q", "q_err"} and s.subscription == a.id for s in got_a)
        assert all(set(s.values) == {"traj_done"} and s.subscription == b.id for s in got_b)
        cycles = [s.cycle for s in got_a]
        assert cycles == sorted(cycles) and len(set(cycles)) == 10
        # calls keep working between samples
        assert c.read("q")["cycle"] == 617
        r = a.close()
        assert r["subscription"] == a.id and r["samples"] >= 10
        assert all(s.subscription == a.id for s in a)   # what was left, then the iteration ends
        with pytest.raises(NoConnection):
            a.get(timeout=1)
        # b goes on
        assert b.get(timeout=5).subscription == b.id
    # closing the client ends b's iteration (after what was left)
    assert all(s.subscription == b.id for s in b)


def test_a_subscription_is_an_iterator(ep):
    with Client(ep.address) as c:
        with c.subscribe(["q"], rate=100) as sub:
            n = 0
            for s in sub:
                assert s.values["q"] == [0.1, 0.2, 0.3] and s.dropped == 0
                n += 1
                if n == 5:
                    break
        assert not ep._subs   # unsubscribed at the end of the with


def test_subscribe_errors(ep):
    with Client(ep.address) as c:
        with pytest.raises(OperatorError) as e:
            c.subscribe(["nope"], rate=10)
        assert e.value.code == -32602 and "q" in e.value.data["valid"]


def test_the_wire_is_one_json_object_a_line():
    """What the client writes, read by a bare socket server."""
    d = tempfile.mkdtemp(prefix="onk-wire-")
    path = os.path.join(d, "w.sock")
    srv = _listening_socket(path)
    lines = []

    def serve():
        conn, _ = srv.accept()
        f = conn.makefile("rb")
        for _ in range(2):
            line = f.readline()
            lines.append(line)
            req = json.loads(line)
            conn.sendall((json.dumps({"jsonrpc": "2.0", "id": req["id"], "result": {"ok": 1}}) + "\n").encode())
        conn.close()

    t = threading.Thread(target=serve)
    t.start()
    with Client(path) as c:
        assert c.call("set", target="pid.kp", value=[1, 2.5, 3]) == {"ok": 1}
        assert c.call("status") == {"ok": 1}
    t.join(5)
    srv.close()
    assert all(ln.endswith(b"\n") and ln.count(b"\n") == 1 for ln in lines)
    first = json.loads(lines[0])
    assert first["jsonrpc"] == "2.0" and first["method"] == "set" and first["params"]["value"] == [1, 2.5, 3]
    assert json.loads(lines[1])["params"] == {}


def test_a_consumer_that_never_reads_loses_the_oldest_samples(ep):
    with Client(ep.address) as c:
        sub = c.subscribe(["q"], rate=500, max_pending=5)
        deadline = time.monotonic() + 10
        while sub.lost < 10 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert sub.lost >= 10 and sub.pending() <= 5
        first = sub.get(timeout=1)
        assert all(sub.get(timeout=5).cycle > first.cycle for _ in range(3))   # still in order
        assert c.status()["cycle"] == 617   # replies are not held up by the samples
        sub.close()
