"""`onika view`: the workbench's web server (Starlette on uvicorn).

The page (static/) asks for the documents over HTTP and talks to the server
over one WebSocket, which carries the running program's status, samples and
events, and takes its commands. The server binds to 127.0.0.1 only, answers
only requests with the session's token (printed in the address) and a
loopback Host, refuses files outside the project, and answers a bad
WebSocket message with an error message without closing anything.

    page  --HTTP-->  /api/project /api/doc /api/lexicon /api/source /api/run /api/frame/NAME
    page <--WS--->   /ws   (messages: docs/workbench.md)
    server --operator protocol--> the program (live.py)
"""

from __future__ import annotations

import asyncio
import contextlib
import hmac
import json
import secrets
import socket
import sys
from pathlib import Path
from typing import Any, Optional

from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from ..client import NoConnection, OperatorError
from .live import Live
from .project import Project, Refused

STATIC = Path(__file__).parent / "static"
MAX_MESSAGE = 64 * 1024        # a page's message: larger ones are answered with an error
WS_LIMIT = 4 * 1024 * 1024     # the WebSocket layer's own limit (it closes the connection past it)
OUTBOX = 2000                  # messages waiting for one page; past it, samples and status are dropped
WATCH_FILES = (".yaml", ".yml", ".urdf", ".xml")
CSP = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
       "connect-src 'self' ws://127.0.0.1:* ws://localhost:*; object-src 'none'; base-uri 'none'; "
       "frame-ancestors 'none'; form-action 'none'")
OPS = ("attach", "detach", "command", "plot")


class Page:
    """One open page: its WebSocket and the messages waiting for it."""

    def __init__(self, ws: WebSocket):
        self.ws = ws
        self.outbox: asyncio.Queue = asyncio.Queue(OUTBOX)
        self.dropped = 0


class Workbench:
    def __init__(self, project: Project, *, attach: Optional[str] = None, attach_token: Optional[str] = None,
                 run: Optional[Path] = None, frames: Optional[Path] = None, token: Optional[str] = None):
        self.project = project
        self.attach_to = attach
        self.attach_token = attach_token
        self.run = run
        self.frames = frames
        self.token = token or secrets.token_urlsafe(18)
        self.pages: set[Page] = set()
        self.loop: Optional[asyncio.AbstractEventLoop] = None
        self.live = Live(self.post)
        self.watch_error: Optional[str] = None
        self.app = Starlette(
            routes=[Route("/", self.index), Route("/api/project", self.api_project),
                    Route("/api/doc", self.api_doc), Route("/api/lexicon", self.api_lexicon),
                    Route("/api/source", self.api_source), Route("/api/run", self.api_run),
                    Route("/api/frame/{name}", self.api_frame), WebSocketRoute("/ws", self.websocket),
                    Mount("/static", StaticFiles(directory=STATIC), name="static")],
            middleware=[Middleware(TrustedHostMiddleware, allowed_hosts=["127.0.0.1", "localhost"])],
            lifespan=self.lifespan)

    # --- messages to pages (from any thread) ---------------------------------------

    def post(self, page: Optional[Page], msg: dict) -> None:
        if self.loop is None:
            return
        try:
            self.loop.call_soon_threadsafe(self._deliver, page, msg)
        except RuntimeError:
            pass  # the loop has closed: the server is ending

    def _deliver(self, page: Optional[Page], msg: dict) -> None:
        for p in ([page] if page is not None else list(self.pages)):
            if p not in self.pages:
                continue
            try:
                p.outbox.put_nowait(msg)
            except asyncio.QueueFull:
                p.dropped += 1   # a page that does not read loses messages; nothing waits for it

    # --- life -------------------------------------------------------------------

    @contextlib.asynccontextmanager
    async def lifespan(self, app):
        self.loop = asyncio.get_running_loop()
        stop = asyncio.Event()
        watcher = asyncio.create_task(self.watch(stop))
        if self.attach_to:
            try:
                await asyncio.to_thread(self.live.attach, self.attach_to, self.attach_token)
            except (NoConnection, OperatorError, OSError, ValueError) as e:
                sys.stderr.write(f"onika: warning: cannot attach to {self.attach_to}: {e}; "
                                 "the page's connect box can try again\n")
        try:
            yield
        finally:
            stop.set()
            watcher.cancel()
            await asyncio.to_thread(self.live.detach, "the workbench stopped", True)

    async def watch(self, stop: asyncio.Event) -> None:
        """Tell the pages which documents changed on disk (watchfiles: inotify)."""
        from watchfiles import awatch
        paths = [str(p) for p in await asyncio.to_thread(self.project.watched) if p.exists()]
        root = self.project.root

        def wanted(_change, path: str) -> bool:
            return path.endswith(WATCH_FILES) and "/.git/" not in path

        try:
            async for changes in awatch(*paths, watch_filter=wanted, debounce=150, step=30, stop_event=stop):
                shown = sorted({_rel(root, p) for _, p in changes})
                self.post(None, {"type": "changed", "paths": shown})
        except (OSError, RuntimeError) as e:
            self.watch_error = f"file watching stopped: {e}"
            self.post(None, {"type": "error", "message": self.watch_error})

    # --- HTTP ---------------------------------------------------------------------

    def _authorized(self, request) -> bool:
        given = request.query_params.get("token") or request.headers.get("x-onika-token") or ""
        return hmac.compare_digest(given.encode(), self.token.encode())

    async def index(self, request: Request) -> Response:
        r = FileResponse(STATIC / "index.html")
        r.headers["Content-Security-Policy"] = CSP
        r.headers["Cache-Control"] = "no-store"
        return r

    async def _answer(self, request: Request, fn, *args) -> Response:
        if not self._authorized(request):
            return _error(401, "this workbench needs its token: open the address that 'onika view' printed")
        try:
            return _json(await asyncio.to_thread(fn, *args))
        except Refused as e:
            return _error(403 if "outside" in str(e) else 404, str(e))

    async def api_project(self, request: Request) -> Response:
        def info() -> dict:
            out = self.project.documents()
            out.update(run=self.run.name if self.run else None, attach=self.attach_to, watch_error=self.watch_error,
                       open=self.project.opened())
            return out
        return await self._answer(request, info)

    async def api_doc(self, request: Request) -> Response:
        return await self._answer(request, self.project.document, request.query_params.get("id", ""))

    async def api_lexicon(self, request: Request) -> Response:
        return await self._answer(request, self.project.lexicon, request.query_params.get("id", ""))

    async def api_source(self, request: Request) -> Response:
        return await self._answer(request, self.project.source, request.query_params.get("path", ""))

    async def api_run(self, request: Request) -> Response:
        from .runlog import PlotError, frames_json, run_json

        def run() -> dict:
            if self.run is None:
                raise Refused("no run was opened: start 'onika view RUN.csv'")
            try:
                out = run_json(self.run)
            except PlotError as e:
                raise Refused(str(e)) from None
            out["frames"] = frames_json(self.frames)
            return out
        return await self._answer(request, run)

    async def api_frame(self, request: Request) -> Response:
        if not self._authorized(request):
            return _error(401, "this workbench needs its token")
        name = request.path_params["name"]
        if self.frames is None or "/" in name or not name.endswith(".png"):
            return _error(404, f"no frame {name}")
        f = (self.frames / name)
        if not f.is_file() or f.resolve().parent != self.frames.resolve():
            return _error(404, f"no frame {name}")
        return FileResponse(f, media_type="image/png")

    # --- the WebSocket ------------------------------------------------------------------

    async def websocket(self, ws: WebSocket) -> None:
        origin = ws.headers.get("origin")
        host = ws.headers.get("host", "")
        if origin is not None and origin not in (f"http://{host}",):
            await ws.close(code=1008)
            return
        if not hmac.compare_digest((ws.query_params.get("token") or "").encode(), self.token.encode()):
            await ws.close(code=1008)
            return
        await ws.accept()
        page = Page(ws)
        self.pages.add(page)
        page.outbox.put_nowait(self.live.hello())
        sender = asyncio.create_task(self._send_loop(page))
        try:
            while True:
                msg = await ws.receive()
                if msg["type"] == "websocket.disconnect":
                    break
                text = msg.get("text")
                if text is None:
                    data = msg.get("bytes") or b""
                    self._reply(page, None, error=f"a binary message of {len(data)} bytes: send JSON text")
                    continue
                await self._take(page, text)
        except WebSocketDisconnect:
            pass
        finally:
            self.pages.discard(page)
            sender.cancel()
            await asyncio.to_thread(self.live.unplot, page)

    async def _send_loop(self, page: Page) -> None:
        try:
            while True:
                msg = await page.outbox.get()
                await page.ws.send_text(json.dumps(msg, allow_nan=False, default=str))
        except (WebSocketDisconnect, RuntimeError, OSError, ValueError):
            pass

    def _reply(self, page: Page, rid: Any, result: Any = None, error: Optional[str] = None, data: Any = None) -> None:
        msg: dict = {"type": "reply" if error is None else "error", "id": rid}
        if error is None:
            msg["result"] = result
        else:
            msg["message"] = error
            if data is not None:
                msg["data"] = data
        self._deliver(page, msg)

    async def _take(self, page: Page, text: str) -> None:
        """One message from a page: checked, then done; every problem answered."""
        if len(text) > MAX_MESSAGE:
            return self._reply(page, None, error=f"message of {len(text)} characters is too large "
                                                 f"(at most {MAX_MESSAGE})")
        try:
            msg = json.loads(text)
        except ValueError as e:
            return self._reply(page, None, error=f"message is not JSON: {e}")
        if not isinstance(msg, dict):
            return self._reply(page, None, error="message must be a JSON object with an 'op'")
        rid = msg.get("id")
        if rid is not None and not isinstance(rid, (int, str)) or isinstance(rid, bool):
            rid = None
        op = msg.get("op")
        if op not in OPS:
            return self._reply(page, rid, error=f"unknown op {op!r}; the ops are {', '.join(OPS)}")
        if op == "attach":
            address = msg.get("address")
            token = msg.get("token")
            if not isinstance(address, str) or not address.strip():
                return self._reply(page, rid, error="attach needs an 'address': a socket path, unix:PATH "
                                                    "or tcp:HOST:PORT")
            if token is not None and not isinstance(token, str):
                return self._reply(page, rid, error="'token' must be a string")
            try:
                d = await asyncio.to_thread(self.live.attach, address.strip(), token or None)
            except (NoConnection, OperatorError, OSError, ValueError) as e:
                return self._reply(page, rid, error=f"cannot attach to {address.strip()}: "
                                                    f"{getattr(e, 'message', None) or e}")
            return self._reply(page, rid, {"application": d.get("application")})
        if op == "detach":
            await asyncio.to_thread(self.live.detach, "detached from the page")
            return self._reply(page, rid, {"detached": True})
        if op == "command":
            method, params = msg.get("method"), msg.get("params", {})
            if not isinstance(method, str) or not isinstance(params, dict):
                return self._reply(page, rid, error="command needs a 'method' (string) and 'params' (object)")
            out = await asyncio.to_thread(self.live.command, method, params)
            if "error" in out:
                e = out["error"]
                return self._reply(page, rid, error=e.get("message", "error"), data=e.get("data"))
            return self._reply(page, rid, out["result"])
        if op == "plot":
            names = msg.get("vars", [])
            if not isinstance(names, list) or not all(isinstance(n, str) for n in names) or len(names) > 64:
                return self._reply(page, rid, error="plot needs 'vars': a list of at most 64 variable names")
            out = await asyncio.to_thread(self.live.plot, page, names)
            if "error" in out:
                return self._reply(page, rid, error=out["error"]["message"])
            return self._reply(page, rid, out["result"])


def _rel(root: Path, path: str) -> str:
    p = Path(path)
    try:
        return str(p.relative_to(root))
    except ValueError:
        return str(p)


def _json(obj) -> Response:
    return Response(json.dumps(obj, allow_nan=False, default=str), media_type="application/json",
                    headers={"Cache-Control": "no-store"})


def _error(status: int, message: str) -> Response:
    return JSONResponse({"error": message}, status_code=status)


def serve(bench: Workbench, port: int = 0, out=sys.stdout) -> int:
    """Bind 127.0.0.1:port, print the address, serve until interrupted."""
    import uvicorn
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(("127.0.0.1", port))
    except OSError as e:
        sys.stderr.write(f"onika: error: cannot listen on 127.0.0.1:{port}: {e.strerror or e}; "
                         "give another --port, or 0 for any free one\n")
        return 2
    sock.listen(64)
    real_port = sock.getsockname()[1]
    out.write(f"onika: the workbench is at http://127.0.0.1:{real_port}/?token={bench.token}\n")
    out.flush()
    config = uvicorn.Config(bench.app, log_level="warning", ws_max_size=WS_LIMIT, lifespan="on",
                            ws_ping_interval=None)
    server = uvicorn.Server(config)
    server.run(sockets=[sock])
    return 0
