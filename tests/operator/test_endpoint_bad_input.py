"""The operator's endpoint under bad input (issue 14, "Bad input"): a real
`tour`, built by `onika build` and run in real time with --serve, is sent
malformed JSON, binary garbage, a 10 MiB line, half a message and a
disconnect, 200 clients that connect and drop, more clients than it takes at
once, a client that subscribes and never reads, and names that do not exist.

It must answer every well-formed request, give a JSON-RPC error for every
bad line, never wait for a client, and end as it would have alone: the same
ticks and Cycle counts (--stats) as a run without the endpoint, exit 0."""

from __future__ import annotations

import json
import os
import random
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

from conftest import ROOT, run_onika


@pytest.fixture(scope="module")
def tour(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("tour")
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", d], timeout=300)
    assert r.returncode == 0, r.stderr
    return d / "tour"


def connect(path: str, timeout: float = 10) -> socket.socket:
    deadline = time.monotonic() + timeout
    while True:
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            s.connect(path)
            return s
        except OSError:
            s.close()
            if time.monotonic() > deadline:
                raise
            time.sleep(0.02)


class Client:
    """One connection: every message read back, replies matched by id."""

    def __init__(self, path: str):
        self.s = connect(path)
        self.s.settimeout(10)
        self.buf = b""
        self.next_id = 1000

    def send(self, data: bytes) -> None:
        self.s.sendall(data)

    def message(self) -> dict:
        while b"\n" not in self.buf:
            chunk = self.s.recv(1 << 16)
            if not chunk:
                raise ConnectionError("the program closed the connection")
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return json.loads(line)

    def reply(self) -> dict:
        """The next reply (samples skipped)."""
        while True:
            m = self.message()
            if "method" not in m:
                return m

    def call(self, method: str, **params) -> dict:
        self.next_id += 1
        self.send(json.dumps({"jsonrpc": "2.0", "id": self.next_id, "method": method, "params": params}).encode()
                  + b"\n")
        m = self.reply()
        assert m.get("id") == self.next_id, m
        return m


def stats(out: str) -> list[str]:
    return [line for line in out.splitlines() if line.startswith("onika: stats:")]


def garbage_lines(n: int, rng: random.Random) -> list[bytes]:
    """Lines of random bytes, none blank (a blank line asks nothing)."""
    alphabet = bytes(b for b in range(256) if b not in b" \t\r\n")
    return [bytes(rng.choice(alphabet) for _ in range(rng.randint(1, 200))) for _ in range(n)]


def test_bad_input_costs_no_tick(tour, tmp_path):
    alone = subprocess.run([str(tour), "--stats"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert alone.returncode == 0, alone.stderr
    sock = os.path.join(tempfile.mkdtemp(prefix="onk-bad-"), "tour.sock")  # short: at most 107 bytes
    t0 = time.monotonic()
    p = subprocess.Popen([str(tour), "--realtime", "--serve", sock, "--stats"], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    rng = random.Random(14)
    held: list[socket.socket] = []
    try:
        c = Client(sock)
        assert "result" in c.call("status")

        # a client that subscribes 60 times to the fastest rate, and never reads
        slow = connect(sock)
        slow.sendall(b"".join(b'{"jsonrpc":"2.0","id":%d,"method":"subscribe","params":{"vars":["q","qd","tau"],'
                              b'"rate":100000}}\n' % i for i in range(60)))
        held.append(slow)

        # malformed JSON and binary garbage: one error a line, in order
        bad = [b"{", b"{\"jsonrpc\":\"2.0\",", b"nul\x00l", b"[1,2", b"\"unterminated", b"{}",
               b"[]", b"42", b"{\"jsonrpc\":\"2.0\",\"id\":{},\"method\":\"status\"}",
               b"{\"jsonrpc\":\"2.0\",\"id\":3,\"method\":7}", b"{\"jsonrpc\":\"2.0\",\"id\":4,\"method\":\"status\","
               b"\"params\":[]}", b"{\"id\":5,\"method\":\"status\"}"] + garbage_lines(300, rng)
        c.send(b"\n".join(bad) + b"\n")
        codes = [c.reply()["error"]["code"] for _ in bad]
        assert set(codes) <= {-32700, -32600}, codes
        assert codes[:12] == [-32700] * 5 + [-32600] * 7, codes[:12]
        assert "result" in c.call("status")

        # a 10 MiB line: -32005 once, then the next request is answered
        c.send(b"x" * (10 << 20) + b"\n")
        e = c.reply()
        assert e["error"]["code"] == -32005 and e["id"] is None, e
        assert "result" in c.call("read", vars=["q"])

        # unknown names: errors that list the valid ones
        e = c.call("fly")["error"]
        assert e["code"] == -32601 and "status" in e["data"]["valid"], e
        e = c.call("off", task="nobody")["error"]
        assert e["code"] == -32602 and "ctl" in e["data"]["valid"], e
        e = c.call("set", target="ctl.kq", value=1)["error"]
        assert e["code"] == -32602 and "ctl.omega" in e["data"]["valid"], e
        e = c.call("set", target="nobody.kp", value=1)["error"]
        assert e["code"] == -32602 and "ctl" in e["data"]["valid"], e
        e = c.call("read", vars=["q", "nothing"])["error"]
        assert e["code"] == -32602 and "q" in e["data"]["valid"], e
        e = c.call("subscribe", vars=[], rate=10)["error"]
        assert e["code"] == -32602, e
        e = c.call("set", target="ctl.omega", value="30")["error"]
        assert e["code"] == -32602, e
        e = c.call("set", target="ctl.omega", value=[1, 2, 3, 4, 5, 6, 7])["error"]
        assert e["code"] == -32602, e
        e = c.call("set", target="ctl.omega", value=-5)["error"]
        assert e["code"] == -32602, e
        e = c.call("unsubscribe", subscription=12345)["error"]
        assert e["code"] == -32602, e

        # half a message, then gone; 200 clients that come and go
        # (with the 60 held subscribers, only a few slots are free: a client that
        # comes before the server has seen the last one go is turned away, and
        # its write may then meet a closed socket)
        for i in range(200):
            k = connect(sock)
            try:
                if i % 3 == 0:
                    k.sendall(b'{"jsonrpc":"2.0","id":1,"method":"sta')
                elif i % 3 == 1:
                    k.sendall(bytes(rng.randrange(256) for _ in range(64)))
            except (BrokenPipeError, ConnectionResetError):
                pass
            k.close()

        # more clients at once than it takes: those past 64 get one error and are closed
        crowd = [connect(sock) for _ in range(70)]
        time.sleep(0.3)
        turned_away = 0
        for k in crowd:
            k.setblocking(False)
            try:
                data = k.recv(4096)
            except BlockingIOError:
                data = None
            if data:
                assert json.loads(data.split(b"\n")[0])["error"]["code"] == -32003, data
                turned_away += 1
        assert turned_away >= 70 - 62, turned_away   # 64 at most, with c and slow
        for k in crowd:
            k.close()

        # well-formed requests are all answered, also after all that
        for _ in range(20):
            assert "result" in c.call("status")
            assert "result" in c.call("read", vars=["q", "q_err", "traj_done"])
        st = c.call("status")["result"]
        assert st["monitor"]["dropped"] > 0, st["monitor"]        # the slow client's samples
        assert st["monitor"]["subscriptions"] == 60, st["monitor"]
        c.s.close()
        out, err = p.communicate(timeout=60)
        took = time.monotonic() - t0
    finally:
        for k in held:
            k.close()
        if p.poll() is None:
            p.kill()
            p.communicate()
    out, err = out.decode(), err.decode()
    assert p.returncode == 0, err
    assert "onika: serving on unix:" + sock in err
    assert stats(out) == stats(alone.stdout), (out, alone.stdout)   # no tick lost, no Cycle lost
    assert "subsystem arm: 3751 ticks" in out
    assert not os.path.exists(sock), "the socket was not removed at the end"
    assert took < 7.5 + 4, f"7.5 s of real time took {took:.1f} s: the program waited"
