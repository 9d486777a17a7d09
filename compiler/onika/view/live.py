"""The running side of the workbench: one attachment to a program's
operator endpoint (docs/operator-protocol.md), shared by every page.

The connection is onika.client's (a socket and a reader thread). A poller
thread reads `status` five times a second and tells the pages; a change of a
subsystem's step is a job transition. Each page's plot is one subscription,
whose samples a thread of its own forwards in batches. Nothing here waits on
a page: messages go out through `post`, which drops what a page's full queue
cannot take. Commands are sent from the server's worker threads.
"""

from __future__ import annotations

import queue
import threading
import time
from typing import Any, Callable, Optional

from ..client import Client, NoConnection, OperatorError

POLL = 0.2              # s between two status requests
BATCH = 0.1             # s of samples sent to a page at once
PLOT_RATE = 50.0        # Hz asked of the program for a page's plot
COMMANDS = ("set", "on", "off", "clear", "pause", "resume", "step", "stop")


class Live:
    """post(page_or_None, message): None for every page."""

    def __init__(self, post: Callable[[Optional[Any], dict], None]):
        self.post = post
        self.client: Optional[Client] = None
        self.address: Optional[str] = None
        self.describe: Optional[dict] = None
        self.status: Optional[dict] = None
        self.events: list[dict] = []          # this attachment's events, for a page that comes later
        self._lock = threading.Lock()         # client, describe, status, events, _plots
        self._plots: dict[Any, tuple] = {}     # page -> (subscription, thread)
        self._poller: Optional[threading.Thread] = None
        self._gen = 0                          # attachments so far: an old poller stops

    # --- attach and detach ----------------------------------------------------------

    def attach(self, address: str, token: Optional[str] = None) -> dict:
        """Blocking: connect and describe; raises NoConnection or OperatorError."""
        self.detach("attached to another program", quiet=True)
        client = Client(address, token=token, timeout=5.0)
        try:
            describe = client.describe()
            status = client.status()
        except Exception:
            client.close()
            raise
        with self._lock:
            self._gen += 1
            gen = self._gen
            self.client, self.address, self.describe, self.status = client, str(client.address), describe, status
            self.events = []
        self.event("attached", f"attached to {describe.get('application')} at {client.address}", status)
        self.post(None, {"type": "attached", "address": self.address, "describe": describe, "status": status})
        self._poller = threading.Thread(target=self._poll, args=(gen,), name="onika-view poll", daemon=True)
        self._poller.start()
        return describe

    def detach(self, why: str = "detached", quiet: bool = False) -> None:
        with self._lock:
            client, self.client = self.client, None
            plots, self._plots = self._plots, {}
            self._gen += 1
            was = self.address
            self.describe = self.status = None
        if client is None:
            return
        for sub, _ in plots.values():
            sub.close()
        client.close()
        if not quiet:
            self.event("detached", why, None)
            self.post(None, {"type": "detached", "address": was, "why": why})

    def hello(self) -> dict:
        with self._lock:
            return {"type": "live", "address": self.address, "describe": self.describe, "status": self.status,
                    "events": list(self.events)}

    # --- events -----------------------------------------------------------------------

    def event(self, kind: str, text: str, where: Optional[dict], **extra) -> None:
        e = {"type": "event", "kind": kind, "text": text, "wall": time.time(),
             "time": where.get("time") if where else None, "cycle": where.get("cycle") if where else None, **extra}
        with self._lock:
            self.events.append(e)
            del self.events[:-500]
        self.post(None, e)

    # --- status -----------------------------------------------------------------------

    def _poll(self, gen: int) -> None:
        last: dict = {}
        with self._lock:
            if self.status:
                last = {s["name"]: s for s in self.status.get("subsystems", [])}
        while True:
            time.sleep(POLL)
            with self._lock:
                if gen != self._gen:
                    return
                client = self.client
            try:
                status = client.status()
            except (NoConnection, OperatorError) as e:
                with self._lock:
                    if gen != self._gen:
                        return
                self.detach(f"lost the program: {e}")
                return
            with self._lock:
                if gen != self._gen:
                    return
                self.status = status
            for s in status.get("subsystems", []):
                before = last.get(s["name"])
                if before is not None and (before.get("step") != s.get("step") or before.get("done") != s.get("done")):
                    self.event("transition", f"{s['name']}: {before.get('job') or 'start'} -> "
                                             f"{s.get('job') or 'done'}", s, subsystem=s["name"],
                               job=s.get("job"))
                last[s["name"]] = s
            self.post(None, {"type": "status", "status": status})

    # --- commands ------------------------------------------------------------------------

    def command(self, method: str, params: dict) -> dict:
        """Blocking: one operator command; {"result": ...} or {"error": ...}."""
        with self._lock:
            client = self.client
        if client is None:
            return {"error": {"message": "not attached to a program: attach first"}}
        if method not in COMMANDS:
            return {"error": {"message": f"unknown command {method!r}; the commands are {', '.join(COMMANDS)}"}}
        what = method + (f" {params.get('target') or params.get('task')}" if params.get("target") or params.get("task") else "") \
            + (f" = {params['value']}" if "value" in params else "") + (f" {params['n']}" if "n" in params else "")
        try:
            result = client.request(method, params)
        except OperatorError as e:
            data = e.data if isinstance(e.data, dict) else {}
            self.event("command", f"{what}: {e.message}", data or None, status=data.get("status", "error"))
            return {"error": {"code": e.code, "message": e.message, "data": e.data}}
        except NoConnection as e:
            self.event("command", f"{what}: {e}", None, status="error")
            return {"error": {"message": str(e)}}
        status = result.get("status") if isinstance(result, dict) else None
        if method == "set":   # describe has the modifiers' values as the endpoint knows them
            try:
                d = client.describe()
                with self._lock:
                    self.describe = d
                self.post(None, {"type": "describe", "describe": d})
            except (NoConnection, OperatorError):
                pass
        self.event("command", f"{what}: {status}" + (" (at the task's next On)" if status == "deferred" else ""),
                   result if isinstance(result, dict) else None, status=status)
        return {"result": result}

    # --- plots ---------------------------------------------------------------------------

    def plot(self, page: Any, names: list, rate: float = PLOT_RATE) -> dict:
        """Blocking: the page's plot now streams these variables (none: stops)."""
        self.unplot(page)
        with self._lock:
            client = self.client
        if client is None:
            return {"error": {"message": "not attached to a program"}}
        if not names:
            return {"result": {"vars": []}}
        try:
            sub = client.subscribe(list(names), rate=rate)
        except (OperatorError, NoConnection) as e:
            return {"error": {"message": getattr(e, "message", str(e))}}
        t = threading.Thread(target=self._forward, args=(page, sub), name="onika-view plot", daemon=True)
        with self._lock:
            self._plots[page] = (sub, t)
        t.start()
        return {"result": {"vars": list(names), "rate": sub.rate}}

    def unplot(self, page: Any) -> None:
        with self._lock:
            entry = self._plots.pop(page, None)
        if entry is not None:
            entry[0].close()

    def _forward(self, page: Any, sub) -> None:
        batch: list = []
        due = time.monotonic() + BATCH
        while True:
            try:
                s = sub.get(timeout=max(0.0, due - time.monotonic()))
                batch.append([s.time, s.values])
            except queue.Empty:
                pass
            except NoConnection:
                if batch:
                    self.post(page, {"type": "samples", "samples": batch})
                return
            if time.monotonic() >= due:
                if batch:
                    self.post(page, {"type": "samples", "samples": batch})
                    batch = []
                due = time.monotonic() + BATCH
