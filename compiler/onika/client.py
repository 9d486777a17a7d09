"""The operator's client: talk to a running program's endpoint (--serve).

The protocol is JSON-RPC 2.0, one message per line, on a Unix-domain socket
or a TCP connection (docs/operator-protocol.md). `onika ctl` and `onika
attach` are built on this module; tests and notebooks can use it directly:

    from onika.client import Client, find_socket

    with Client(find_socket("build/tour/tour")) as c:
        print(c.status()["subsystems"][0]["job"])
        c.set("pid.kp", 50)
        with c.subscribe(["q", "q_err"], rate=20) as samples:
            for s in samples:
                print(s.time, s.values["q_err"])
                if s.time > 2:
                    break

One reader thread per connection reads every line and hands it on: a reply
to the call waiting for its id, a `sample` notification to the queue of its
subscription. Nothing here prints or exits (that is cli.py's part).
"""

from __future__ import annotations

import glob
import itertools
import json
import os
import queue
import re
import socket
import stat
import threading
from concurrent.futures import Future
from concurrent.futures import TimeoutError as FutureTimeout
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Optional

# The endpoint's error codes (docs/operator-protocol.md, "Errors").
PARSE_ERROR = -32700
INVALID_REQUEST = -32600
METHOD_NOT_FOUND = -32601
INVALID_PARAMS = -32602
REFUSED = -32001
BAD_TOKEN = -32002
QUEUE_FULL = -32003
ENDING = -32004
LINE_TOO_LONG = -32005

METHODS = ("describe", "status", "read", "subscribe", "unsubscribe", "set", "on", "off", "clear",
           "pause", "resume", "step", "stop")

MAX_LINE = 64 << 20   # a reply longer than this is a broken peer, not a program's answer


class OperatorError(Exception):
    """The program answered with a JSON-RPC error."""

    def __init__(self, code: int, message: str, data: Any = None):
        super().__init__(f"{message} (error {code})")
        self.code = code
        self.message = message
        self.data = data

    def as_json(self) -> dict:
        """The error object as the program sent it."""
        out = {"code": self.code, "message": self.message}
        if self.data is not None:
            out["data"] = self.data
        return out


class NoConnection(Exception):
    """Nothing to talk to: no socket found, nothing listening, or the
    connection ended. The message names the address and what to do."""


@dataclass(frozen=True)
class Address:
    kind: str              # "unix" or "tcp"
    path: str = ""         # unix
    host: str = ""         # tcp
    port: int = 0          # tcp

    def __str__(self) -> str:
        if self.kind == "unix":
            return f"unix:{self.path}"
        return f"tcp:[{self.host}]:{self.port}" if ":" in self.host else f"tcp:{self.host}:{self.port}"


def parse_address(address: str) -> Address:
    """`unix:PATH`, a plain path, or `tcp:HOST:PORT` (HOST may be [v6])."""
    if address.startswith("tcp:"):
        rest = address[4:]
        host, sep, port = rest.rpartition(":")
        if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
            raise ValueError(f"'{address}' is not an address: write tcp:HOST:PORT, for example tcp:127.0.0.1:7000")
        return Address("tcp", host=host.strip("[]"), port=int(port))
    path = address[5:] if address.startswith("unix:") else address
    if not path:
        raise ValueError("an empty socket path")
    return Address("unix", path=path)


def _is_socket(path: str) -> bool:
    try:
        return stat.S_ISSOCK(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True   # someone else's, or not a pid we can judge: keep it
    return True


def runtime_sockets(app: str, runtime_dir: Optional[str] = None) -> list[str]:
    """The sockets `--serve` made for application APP in $XDG_RUNTIME_DIR
    (onika-APP-PID.sock), newest first, those of processes that are gone
    left out."""
    rdir = runtime_dir if runtime_dir is not None else os.environ.get("XDG_RUNTIME_DIR", "")
    if not rdir:
        return []
    pattern = re.compile(rf"onika-{re.escape(app)}-(\d+)\.sock$")
    found = []
    for p in glob.glob(os.path.join(glob.escape(rdir), f"onika-{glob.escape(app)}-*.sock")):
        m = pattern.search(os.path.basename(p))
        if m and _is_socket(p) and _alive(int(m.group(1))):
            try:
                found.append((os.stat(p).st_mtime_ns, p))
            except OSError:
                continue
    return [p for _, p in sorted(found, reverse=True)]


def find_socket(program_or_socket: str, runtime_dir: Optional[str] = None) -> str:
    """The address to connect to, from what a user types:

    - `unix:PATH` or `tcp:HOST:PORT`: as given;
    - a socket: that socket;
    - a program (or an application's name): the socket its `--serve` made,
      PROGRAM.sock next to it, else the newest $XDG_RUNTIME_DIR/onika-APP-PID.sock
      of a running process, APP being the program's name.

    Raises NoConnection, saying where it looked, when there is none."""
    arg = program_or_socket
    if arg.startswith(("unix:", "tcp:")):
        parse_address(arg)   # a malformed one is a ValueError with the form to use
        return arg
    if _is_socket(arg):
        return f"unix:{arg}"
    app = os.path.basename(arg.rstrip("/"))
    looked = []
    if os.path.isfile(arg):
        beside = arg + ".sock"
        if _is_socket(beside):
            return f"unix:{beside}"
        looked.append(beside)
    elif os.path.exists(arg):
        raise NoConnection(f"{arg} is neither a socket nor a program")
    rdir = runtime_dir if runtime_dir is not None else os.environ.get("XDG_RUNTIME_DIR", "")
    if app:
        found = runtime_sockets(app, rdir)
        if found:
            return f"unix:{found[0]}"
        looked.append(os.path.join(rdir, f"onika-{app}-PID.sock") if rdir else "$XDG_RUNTIME_DIR (not set)")
    if not os.path.exists(arg) and os.sep in arg:
        raise NoConnection(f"{arg}: no such socket or program (a program started with --serve prints its "
                           "socket: 'onika: serving on ...')")
    raise NoConnection(f"no operator's socket for {arg} (looked for {' and '.join(looked)}): "
                       "start the program with --serve, or give the socket it printed "
                       "('onika: serving on ...')")


@dataclass(frozen=True)
class Sample:
    """One complete set of the subscribed variables at the end of one instant."""

    subscription: int
    time: float            # s, the program's time
    cycle: int
    values: dict           # variable -> number or list
    dropped: int = 0       # samples of this subscription lost so far (the client read too slowly)


_END = object()


@dataclass
class Subscription:
    """The samples of one subscription, in order, as an iterator (or a
    queue: `get(timeout)`). Iteration ends when it is closed or the
    connection ends; `close()` unsubscribes. At most `max_pending` samples
    wait to be taken: past that the oldest is dropped, and counted in
    `lost` (the reader thread never waits for a slow consumer)."""

    client: "Client"
    id: int
    rate: float
    vars: tuple
    reply: dict = field(default_factory=dict)
    max_pending: int = 10000
    lost: int = 0
    _queue: "queue.Queue" = field(default_factory=queue.Queue, repr=False)
    _closed: bool = False

    def _put(self, sample: Sample) -> None:
        """From the reader thread: never blocks."""
        while self._queue.qsize() >= self.max_pending:
            try:
                self._queue.get_nowait()
                self.lost += 1
            except queue.Empty:
                break
        self._queue.put(sample)

    def get(self, timeout: Optional[float] = None) -> Sample:
        """The next sample; queue.Empty after timeout seconds, NoConnection
        when the subscription or the connection has ended."""
        item = self._queue.get(timeout=timeout)
        if item is _END:
            self._queue.put(_END)   # every later get ends too
            raise NoConnection(f"the subscription to {', '.join(self.vars)} has ended")
        return item

    def __iter__(self) -> Iterator[Sample]:
        while True:
            item = self._queue.get()
            if item is _END:
                self._queue.put(_END)
                return
            yield item

    def pending(self) -> int:
        """Samples received and not yet taken."""
        return self._queue.qsize()

    def close(self) -> Optional[dict]:
        """Unsubscribe (once); the program's reply, or None if the
        connection is gone."""
        if self._closed:
            return None
        self._closed = True
        try:
            return self.client.call("unsubscribe", subscription=self.id)
        except (NoConnection, OperatorError):
            return None
        finally:
            self.client._drop_subscription(self.id)

    def __enter__(self) -> "Subscription":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class Client:
    """A connection to a program's operator endpoint.

    `Client("unix:/run/user/1000/onika-tour-42.sock")`, a plain socket path,
    or `Client("tcp:127.0.0.1:7000", token="...")`. `timeout` (s) bounds
    the connection and each call (None: wait for ever)."""

    def __init__(self, address: str, token: Optional[str] = None, timeout: Optional[float] = 10.0,
                 on_notification: Optional[Callable[[str, dict], None]] = None):
        self.address = parse_address(address)
        self.token = token
        self.timeout = timeout
        self.on_notification = on_notification
        self._ids = itertools.count(1)
        self._lock = threading.Lock()           # _pending, _subs, _closed
        self._send_lock = threading.Lock()
        self._pending: dict[int, tuple[Future, Optional[Callable[[dict], None]]]] = {}
        self._subs: dict[int, Subscription] = {}
        self._early: dict[int, list] = {}       # samples of a subscription whose reply is not read yet
        self._closed = False
        self._why_closed = ""
        self.bad_lines = 0                      # lines that were not JSON-RPC messages
        self._sock = self._connect()
        self._reader = threading.Thread(target=self._read_loop, name=f"onika-client {self.address}", daemon=True)
        self._reader.start()

    # --- connection -------------------------------------------------------------------
    def _connect(self) -> socket.socket:
        a = self.address
        try:
            if a.kind == "unix":
                s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                s.settimeout(self.timeout)
                s.connect(a.path)
            else:
                s = socket.create_connection((a.host, a.port), timeout=self.timeout)
        except FileNotFoundError:
            raise NoConnection(f"cannot connect to {a}: no such socket; is the program running with --serve?") \
                from None
        except ConnectionRefusedError:
            raise NoConnection(f"cannot connect to {a}: nothing listens there (the program has ended?); "
                               "start it with --serve") from None
        except socket.timeout:
            raise NoConnection(f"cannot connect to {a}: no answer within {self.timeout} s") from None
        except OSError as e:
            raise NoConnection(f"cannot connect to {a}: {e.strerror or e}") from None
        s.settimeout(None)   # the reader blocks; calls time out on their futures
        return s

    def close(self) -> None:
        """End the connection; waiting calls raise NoConnection and
        subscriptions end."""
        self._shutdown("the connection was closed")
        if threading.current_thread() is not self._reader:
            self._reader.join(timeout=5)

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def closed(self) -> bool:
        return self._closed

    def _shutdown(self, why: str) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._why_closed = why
            pending, self._pending = self._pending, {}
            subs, self._subs = self._subs, {}
        try:
            self._sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        self._sock.close()
        for fut, _ in pending.values():
            if not fut.done():
                fut.set_exception(NoConnection(f"{self.address}: {why} before the reply"))
        for sub in subs.values():
            sub._queue.put(_END)

    # --- reading ----------------------------------------------------------------------
    def _read_loop(self) -> None:
        buf = bytearray()
        why = "the program closed the connection"
        try:
            while True:
                chunk = self._sock.recv(1 << 16)
                if not chunk:
                    break
                scan = len(buf)   # a newline can only be in what just came
                buf += chunk
                start = 0
                while True:
                    nl = buf.find(b"\n", max(scan, start))
                    if nl < 0:
                        break
                    line = bytes(buf[start:nl])
                    start = nl + 1
                    if line.strip():
                        self._dispatch(line)
                del buf[:start]
                if len(buf) > MAX_LINE:
                    why = f"a line from the program longer than {MAX_LINE >> 20} MiB"
                    break
        except OSError as e:
            if not self._closed:
                why = f"the connection failed: {e.strerror or e}"
        self._shutdown(why)

    def _dispatch(self, line: bytes) -> None:
        try:
            msg = json.loads(line)
        except ValueError:
            self.bad_lines += 1
            return
        if not isinstance(msg, dict):
            self.bad_lines += 1
            return
        if "method" in msg:   # a notification from the program
            params = msg.get("params") if isinstance(msg.get("params"), dict) else {}
            if msg["method"] == "sample":
                self._sample(params)
            elif self.on_notification is not None:
                self.on_notification(msg["method"], params)
            return
        rid = msg.get("id")
        with self._lock:
            entry = self._pending.pop(rid, None) if isinstance(rid, int) else None
        if entry is None:
            self.bad_lines += 1   # a reply to nothing we asked (or to a call that timed out)
            return
        fut, hook = entry
        if "error" in msg:
            err = msg["error"] if isinstance(msg["error"], dict) else {}
            fut.set_exception(OperatorError(err.get("code", 0), str(err.get("message", "error")), err.get("data")))
            return
        result = msg.get("result")
        if hook is not None:
            hook(result)   # on this thread, before any later line: a subscription's queue exists before its samples
        fut.set_result(result)

    def _sample(self, p: dict) -> None:
        sid = p.get("subscription")
        try:
            sample = Sample(int(sid), float(p.get("time", 0.0)), int(p.get("cycle", 0)), dict(p.get("values") or {}),
                            int(p.get("dropped", 0)))
        except (TypeError, ValueError):
            self.bad_lines += 1
            return
        with self._lock:
            sub = self._subs.get(sample.subscription)
            if sub is None:
                early = self._early.setdefault(sample.subscription, [])
                if len(early) < 1000:
                    early.append(sample)
                return
        sub._put(sample)

    def _drop_subscription(self, sid: int) -> None:
        with self._lock:
            sub = self._subs.pop(sid, None)
        if sub is not None:
            sub._queue.put(_END)

    # --- requests ---------------------------------------------------------------------
    def _send(self, msg: dict) -> None:
        data = (json.dumps(msg, separators=(",", ":"), allow_nan=False) + "\n").encode()
        try:
            with self._send_lock:
                self._sock.sendall(data)
        except OSError as e:
            self._shutdown(f"the connection failed: {e.strerror or e}")
            raise NoConnection(f"{self.address}: cannot send: {e.strerror or e}") from None

    def _params(self, params: dict) -> dict:
        params = {k: v for k, v in params.items() if v is not None}
        if self.token is not None:
            params["token"] = self.token
        return params

    def request(self, method: str, params: Optional[dict] = None, timeout: Any = "default",
                hook: Optional[Callable[[Any], None]] = None) -> Any:
        """Send one request and wait for its reply: the result, or
        OperatorError. `timeout` (s, None: for ever) defaults to the
        client's."""
        if timeout == "default":
            timeout = self.timeout
        fut: Future = Future()
        with self._lock:
            if self._closed:
                raise NoConnection(f"{self.address}: {self._why_closed}")
            rid = next(self._ids)
            self._pending[rid] = (fut, hook)
        self._send({"jsonrpc": "2.0", "id": rid, "method": method, "params": self._params(params or {})})
        try:
            return fut.result(timeout)
        except FutureTimeout:
            with self._lock:
                self._pending.pop(rid, None)
            raise NoConnection(f"{self.address}: no reply to '{method}' within {timeout} s") from None

    def call(self, method: str, /, **params) -> Any:
        """`call("set", target="pid.kp", value=50)`: the result, or
        OperatorError(code, message, data)."""
        return self.request(method, params)

    def notify(self, method: str, /, **params) -> None:
        """A request without an id: applied, never answered."""
        with self._lock:
            if self._closed:
                raise NoConnection(f"{self.address}: {self._why_closed}")
        self._send({"jsonrpc": "2.0", "method": method, "params": self._params(params)})

    def subscribe(self, vars, rate: float = 10.0, max_pending: int = 10000) -> Subscription:
        """Samples of these variables, at most `rate` per second of the
        program's time. The reply (with the rate the program granted) is in
        `.reply`; at most `max_pending` samples wait to be taken."""
        names = (vars,) if isinstance(vars, str) else tuple(vars)
        holder: dict = {}

        def hook(result):
            if isinstance(result, dict) and isinstance(result.get("subscription"), int):
                sid = result["subscription"]
                sub = Subscription(self, sid, float(result.get("rate", rate)), names, result, max(1, max_pending))
                with self._lock:
                    self._subs[sid] = sub
                    early = self._early.pop(sid, [])
                for s in early:
                    sub._put(s)
                holder["sub"] = sub

        result = self.request("subscribe", {"vars": list(names), "rate": rate}, hook=hook)
        if "sub" not in holder:
            raise OperatorError(INVALID_REQUEST, f"subscribe: a reply without a subscription: {result!r}")
        return holder["sub"]

    # --- the methods, by name ---------------------------------------------------------
    def describe(self) -> dict:
        return self.call("describe")

    def status(self) -> dict:
        return self.call("status")

    def read(self, *vars: str) -> dict:
        """`read("q", "q_err")`: {"time", "cycle", "values": {...}}."""
        return self.call("read", vars=list(vars))

    def set(self, target: str, value) -> dict:
        """`set("pid.kp", 50)` (every element) or `set("pid.kp", [50, 60, 70])`."""
        return self.call("set", target=target, value=value)

    def on(self, task: str) -> dict:
        return self.call("on", task=task)

    def off(self, task: str) -> dict:
        return self.call("off", task=task)

    def clear(self, task: str) -> dict:
        return self.call("clear", task=task)

    def pause(self) -> dict:
        return self.call("pause")

    def resume(self) -> dict:
        return self.call("resume")

    def step(self, n: int = 1) -> dict:
        """Run n instants (simulated clock); the reply comes after the n-th."""
        return self.request("step", {"n": n}, timeout=None if self.timeout is None else max(self.timeout, 60.0))

    def stop(self) -> dict:
        return self.call("stop")

    def unsubscribe(self, subscription: int) -> dict:
        self._drop_subscription(subscription)
        return self.call("unsubscribe", subscription=subscription)


def read_token(path: str) -> str:
    """A token file's first line, spaces trimmed (as --serve-token reads it)."""
    text = Path(path).read_text(encoding="utf-8", errors="replace")
    return (text.splitlines() or [""])[0].strip()
