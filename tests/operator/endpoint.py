"""A small JSON-RPC 2.0 endpoint on a real Unix-domain socket, speaking the
operator's protocol (docs/operator-protocol.md) for a pretend `tour`
program: the client, `onika ctl` and `onika attach` are tested against it
before (and besides) the real one in the generated programs.

It is no model of the runtime: commands are answered at once, samples are
sent on a timer, and a few switches make the framing hard on purpose
(replies split into single bytes, a sample glued to a reply, a slow method
answered after a later quick one).
"""

from __future__ import annotations

import copy
import json
import os
import socket
import tempfile
import threading
import time
from typing import Optional

TASKS = [
    {"name": "robot", "module": "robot_mujoco", "critical": True, "period": 0.002,
     "modifiers": [{"name": "model", "kind": "path", "count": 1, "live": False, "value": "arm3.urdf"},
                   {"name": "hold_kp", "kind": "real", "count": 1, "min": 0, "max": 100000, "live": True,
                    "unit": "N*m/rad", "value": [200]}]},
    {"name": "traj", "module": "joint_traj", "critical": False, "period": 0.002,
     "modifiers": [{"name": "duration", "kind": "real", "count": 1, "min": 0.01, "max": 600, "live": False,
                    "unit": "s", "value": [1.5]}]},
    {"name": "pid", "module": "joint_pid", "critical": False, "period": 0.002,
     "modifiers": [{"name": "kp", "kind": "real", "count": 3, "min": 0, "max": 100000, "live": True,
                    "unit": "N*m/rad", "value": [400, 400, 400]},
                   {"name": "kd", "kind": "real", "count": 3, "min": 0, "max": 10000, "live": True,
                    "unit": "N*m*s/rad", "value": [4, 4, 4]}]},
    {"name": "fault", "module": "fault", "critical": False, "period": 0.002, "modifiers": []},
    {"name": "logger", "module": "logger", "critical": False, "period": 0.02,
     "modifiers": [{"name": "file", "kind": "string", "count": 1, "live": False, "value": "log.csv"}]},
]
VARIABLES = [
    {"name": "q", "type": "f64", "count": 3, "unit": "rad", "elements": ["yaw", "shoulder", "elbow"]},
    {"name": "qd", "type": "f64", "count": 3, "unit": "rad/s", "elements": ["yaw", "shoulder", "elbow"]},
    {"name": "q_err", "type": "f64", "count": 1, "unit": "rad"},
    {"name": "traj_done", "type": "bool", "count": 1},
]
METHODS = ["describe", "status", "read", "subscribe", "unsubscribe", "set", "on", "off", "clear", "pause",
           "resume", "step", "stop"]


class Endpoint:
    """Serve the pretend program on `path` (a fresh short path by default)."""

    def __init__(self, path: Optional[str] = None, token: Optional[str] = None, split_replies: bool = False,
                 glue_samples: bool = False):
        self.dir = tempfile.mkdtemp(prefix="onk-op-")   # short: a socket path has at most 107 bytes
        self.path = path or os.path.join(self.dir, "tour.sock")
        self.token = token
        self.split_replies = split_replies
        self.glue_samples = glue_samples
        self.tasks = copy.deepcopy(TASKS)   # set changes the values: each endpoint has its own
        self.received: list[dict] = []      # every request, as parsed
        self.applied: list[dict] = []       # every command result that was done or deferred
        self.cycle = 617
        self.paused = False
        self.stopped = threading.Event()
        self.state = {t["name"]: "on" for t in self.tasks}
        self.state["fault"] = "error"
        self.state["logger"] = "on"
        self.values = {"q": [0.1, 0.2, 0.3], "qd": [0.0, 0.0, 0.0], "q_err": 0.004, "traj_done": False}
        self._subs: dict[int, dict] = {}
        self._next_sub = 1
        self._lock = threading.Lock()
        self._conns: list[socket.socket] = []
        self.srv = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.srv.bind(self.path)
        os.chmod(self.path, 0o600)
        self.srv.listen(16)
        threading.Thread(target=self._accept, daemon=True).start()

    @property
    def address(self) -> str:
        return f"unix:{self.path}"

    def close(self) -> None:
        self.stopped.set()
        try:
            self.srv.close()
        except OSError:
            pass
        with self._lock:
            conns, self._conns = self._conns, []
        for c in conns:
            try:
                c.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            c.close()
        try:
            os.unlink(self.path)
        except OSError:
            pass

    # --- connections ----------------------------------------------------------
    def _accept(self) -> None:
        while not self.stopped.is_set():
            try:
                conn, _ = self.srv.accept()
            except OSError:
                return
            with self._lock:
                self._conns.append(conn)
            threading.Thread(target=self._serve, args=(conn,), daemon=True).start()

    def _write(self, conn: socket.socket, wlock: threading.Lock, msgs: list[dict]) -> None:
        data = b"".join((json.dumps(m) + "\n").encode() for m in msgs)
        with wlock:
            try:
                if self.split_replies:
                    for i in range(len(data)):
                        conn.sendall(data[i:i + 1])
                else:
                    conn.sendall(data)
            except OSError:
                pass

    def _serve(self, conn: socket.socket) -> None:
        wlock = threading.Lock()
        buf = b""
        while not self.stopped.is_set():
            try:
                chunk = conn.recv(65536)
            except OSError:
                break
            if not chunk:
                break
            buf += chunk
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                if line.strip():
                    self._line(conn, wlock, line)
        with self._lock:
            for sid in [s for s, sub in self._subs.items() if sub["conn"] is conn]:
                self._subs.pop(sid)["stop"].set()

    def _line(self, conn, wlock, line: bytes) -> None:
        try:
            req = json.loads(line)
        except ValueError:
            self._write(conn, wlock, [{"jsonrpc": "2.0", "id": None,
                                       "error": {"code": -32700, "message": "the line is not JSON"}}])
            return
        self.received.append(req)
        rid = req.get("id")
        params = req.get("params") or {}
        if self.token is not None and params.get("token") != self.token:
            reply = {"error": {"code": -32002, "message": "no token, or a wrong one"}}
        else:
            params = {k: v for k, v in params.items() if k != "token"}
            method = req.get("method")
            if method == "slow":   # answered after a delay, on a thread: later requests overtake it
                def later():
                    time.sleep(float(params.get("delay", 0.3)))
                    self._write(conn, wlock, [{"jsonrpc": "2.0", "id": rid, "result": {"slow": True}}])
                threading.Thread(target=later, daemon=True).start()
                return
            try:
                reply = {"result": self.handle(method, params, conn, wlock)}
            except RpcError as e:
                reply = {"error": e.obj}
        if rid is None:
            return
        msgs = [{"jsonrpc": "2.0", "id": rid, **reply}]
        if self.glue_samples and "result" in reply:   # a sample of another subscription in the same write
            msgs.append({"jsonrpc": "2.0", "method": "sample",
                         "params": {"subscription": 999, "time": 0.0, "cycle": 0, "values": {}, "dropped": 0}})
        self._write(conn, wlock, msgs)
        if req.get("method") == "stop" and "result" in reply:
            threading.Thread(target=self.close, daemon=True).start()

    # --- methods --------------------------------------------------------------
    def _task(self, name) -> dict:
        t = next((t for t in self.tasks if t["name"] == name or f"arm/{t['name']}" == name), None)
        if t is None:
            raise RpcError(-32602, f"no task '{name}'", {"valid": [x["name"] for x in self.tasks]})
        return t

    def _result(self, command: str, status: str = "done", **kw) -> dict:
        r = {"command": command, "status": status, "applied": "now", "subsystem": "arm",
             "cycle": self.cycle + 1, "time": (self.cycle + 1) * 0.002, "queued_cycle": self.cycle, **kw}
        if status in ("done", "deferred"):
            self.applied.append(r)
        return r

    def handle(self, method, params: dict, conn, wlock):
        if method == "describe":
            return {"application": "tour", "mode": "dynamic", "clock": "simulated",
                    "subsystems": [{"name": "arm", "service": False, "tick": 0.002,
                                    "jobs": ["move_to", "hold", "home"]}],
                    "tasks": [{**t, "qualified": f"arm/{t['name']}", "subsystem": "arm"} for t in self.tasks],
                    "variables": VARIABLES}
        if method == "status":
            return {"application": "tour", "mode": "dynamic", "clock": "simulated", "paused": self.paused,
                    "time": self.cycle * 0.002, "cycle": self.cycle,
                    "subsystems": [{"name": "arm", "service": False, "job": "move_to", "step": 0,
                                    "icon": {"job": "move_to", "object": "joint_position"}, "tick": self.cycle,
                                    "time": self.cycle * 0.002, "done": False, "waiting": True,
                                    "lateness": None, "overruns": 0}],
                    "tasks": [{"name": t["name"], "subsystem": "arm", "state": self.state[t["name"]],
                               "cycles": self.cycle, "period": t["period"],
                               "cycle_time": {"last": 3.1e-6, "mean": 2.9e-6, "max": 1.1e-5}, "overruns": 0}
                              for t in self.tasks],
                    "monitor": {"clients": len(self._conns), "samples": 1200, "dropped": 0, "commands": 3,
                                "commands_dropped": 0}}
        if method == "read":
            return {"time": self.cycle * 0.002, "cycle": self.cycle, "values": self._values(params.get("vars"))}
        if method == "subscribe":
            vars = params.get("vars")
            self._values(vars)
            rate = float(params.get("rate", 10))
            with self._lock:
                sid = self._next_sub
                self._next_sub += 1
                stop = threading.Event()
                self._subs[sid] = {"conn": conn, "stop": stop, "samples": 0}
            threading.Thread(target=self._sampler, args=(sid, list(vars), min(rate, 500.0), conn, wlock, stop),
                             daemon=True).start()
            return {"subscription": sid, "rate": min(rate, 500.0)}
        if method == "unsubscribe":
            with self._lock:
                sub = self._subs.pop(params.get("subscription"), None)
            if sub is None:
                raise RpcError(-32602, f"no subscription {params.get('subscription')}", {"valid": list(self._subs)})
            sub["stop"].set()
            return {"subscription": params["subscription"], "samples": sub["samples"], "dropped": 0}
        if method == "set":
            target = str(params.get("target", ""))
            tname, _, mname = target.rpartition(".")
            t = self._task(tname)
            m = next((m for m in t["modifiers"] if m["name"] == mname), None)
            if m is None:
                raise RpcError(-32602, f"task '{tname}' has no modifier '{mname}'",
                               {"valid": [f"{tname}.{x['name']}" for x in t["modifiers"]]})
            if m["kind"] in ("string", "path"):
                raise RpcError(-32602, f"{target} is a {m['kind']}: only --set changes it")
            value = params.get("value")
            values = value if isinstance(value, list) else [value]
            if not values or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
                raise RpcError(-32602, f"{target} takes numbers, not {value!r}")
            if any(not m["min"] <= v <= m["max"] for v in values):
                raise RpcError(-32602, f"{target}: {value!r} is outside [{m['min']}, {m['max']}]")
            if m["live"] or self.state[t["name"]] != "on":
                m["value"] = values * (m["count"] if len(values) == 1 else 1)
                return self._result("set", target=target, state=self.state[t["name"]])
            return self._result("set", "deferred", target=target, applied="next_on", state="on")
        if method in ("on", "off", "clear"):
            t = self._task(params.get("task"))
            name = t["name"]
            if method == "off" and t["critical"]:
                raise RpcError(-32001, f"the command was refused: task {name} is critical",
                               self._result("off", "refused", task=name, state="on",
                                            why=f"task {name} is critical: it holds the robot"))
            if method == "clear" and self.state[name] != "error":
                raise RpcError(-32001, f"the command was refused: task {name} is not in error",
                               self._result("clear", "refused", task=name, state=self.state[name],
                                            why=f"task {name} is not in error"))
            self.state[name] = {"on": "on", "off": "off", "clear": "on"}[method]
            return self._result(method, task=name, state=self.state[name])
        if method in ("pause", "resume"):
            self.paused = method == "pause"
            return self._result(method, subsystem=None)
        if method == "step":
            n = params.get("n", 1)
            self.cycle += n
            self.paused = True
            return self._result("step", subsystem=None, n=n)
        if method == "stop":
            return self._result("stop", subsystem=None)
        raise RpcError(-32601, f"no method '{method}'", {"valid": METHODS})

    def _values(self, vars) -> dict:
        if not isinstance(vars, list) or not vars:
            raise RpcError(-32602, "vars: a list of variable names", {"valid": list(self.values)})
        bad = [v for v in vars if v not in self.values]
        if bad:
            raise RpcError(-32602, f"no variable '{bad[0]}'", {"valid": list(self.values)})
        return {v: self.values[v] for v in vars}

    def _sampler(self, sid, vars, rate, conn, wlock, stop: threading.Event) -> None:
        cycle = self.cycle
        while not stop.wait(1.0 / rate):
            cycle += 1
            with self._lock:
                sub = self._subs.get(sid)
                if sub is None:
                    return
                sub["samples"] += 1
            values = {v: self.values[v] for v in vars}
            self._write(conn, wlock, [{"jsonrpc": "2.0", "method": "sample",
                                       "params": {"subscription": sid, "time": cycle * 0.002, "cycle": cycle,
                                                  "values": values, "dropped": 0}}])


class RpcError(Exception):
    def __init__(self, code: int, message: str, data=None):
        super().__init__(message)
        self.obj = {"code": code, "message": message}
        if data is not None:
            self.obj["data"] = data
