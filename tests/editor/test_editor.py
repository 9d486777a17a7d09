"""The editor setting that `onika init` writes, tried with yaml-language-server
itself (installed from this folder's package-lock.json by `make setup`: npm
ci; never downloaded here): the test speaks the Language Server Protocol to
it over stdio, configured with the 'yaml.schemas' of the written
.vscode/settings.json, opens documents that have no schema line, and asserts
the diagnostics of schema errors and the schema's descriptions on hover.

The schemas' $id (https://onika.invalid/schemas/NAME.schema.json) is never
fetched: the $refs between schemas ('common.schema.json#/...') resolve to
the installed files beside them, which the diagnostics through a $ref show.
"""

from __future__ import annotations

import json
import queue
import re
import subprocess
import sys
import threading
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SERVER = HERE / "node_modules" / "yaml-language-server" / "bin" / "yaml-language-server"
TIMEOUT = 30.0  # s, for any one answer of the server


class Server:
    """A yaml-language-server over stdio: requests, notifications, and the
    server's own requests (workspace/configuration) answered from `settings`."""

    def __init__(self, settings: dict, root: Path):
        assert SERVER.is_file(), f"{SERVER} is missing: run `make setup` (npm ci in tests/editor)"
        self.settings = settings
        self.proc = subprocess.Popen(["node", str(SERVER), "--stdio"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.messages: queue.Queue = queue.Queue()
        self.next_id = 0
        threading.Thread(target=self._read, daemon=True).start()
        self.request("initialize", {"processId": None, "rootUri": root.as_uri(),
                                    "workspaceFolders": [{"uri": root.as_uri(), "name": root.name}],
                                    "capabilities": {"workspace": {"configuration": True},
                                                     "textDocument": {"hover": {"contentFormat": ["markdown",
                                                                                                  "plaintext"]},
                                                                      "publishDiagnostics": {}}}})
        self.notify("initialized", {})
        self.notify("workspace/didChangeConfiguration", {"settings": settings})

    def _read(self) -> None:
        out = self.proc.stdout
        while True:
            length = None
            while True:
                line = out.readline()
                if not line:
                    return
                line = line.strip()
                if not line:
                    break
                name, _, value = line.decode().partition(":")
                if name.lower() == "content-length":
                    length = int(value)
            self.messages.put(json.loads(out.read(length)))

    def _send(self, msg: dict) -> None:
        body = json.dumps(msg).encode()
        self.proc.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.proc.stdin.flush()

    def notify(self, method: str, params: dict) -> None:
        self._send({"jsonrpc": "2.0", "method": method, "params": params})

    def request(self, method: str, params: dict):
        self.next_id += 1
        mid = self.next_id
        self._send({"jsonrpc": "2.0", "id": mid, "method": method, "params": params})
        msg = self.wait(lambda m: m.get("id") == mid and "method" not in m)
        assert "error" not in msg, msg
        return msg.get("result")

    def wait(self, want):
        """The next message for which want(message) holds, answering the
        server's requests on the way."""
        while True:
            try:
                msg = self.messages.get(timeout=TIMEOUT)
            except queue.Empty:
                raise AssertionError("yaml-language-server did not answer in time") from None
            if "method" in msg and "id" in msg:  # a request of the server's
                result = None
                if msg["method"] == "workspace/configuration":
                    result = [self._section(item.get("section")) for item in msg["params"]["items"]]
                self._send({"jsonrpc": "2.0", "id": msg["id"], "result": result})
                continue
            if want(msg):
                return msg

    def _section(self, name):
        if not name:
            return self.settings
        node = self.settings
        for part in name.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        return node

    def open(self, path: Path) -> list[dict]:
        """Open a document; the diagnostics the server publishes for it."""
        uri = path.as_uri()
        self.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "yaml", "version": 1,
                                                              "text": path.read_text()}})
        msg = self.wait(lambda m: m.get("method") == "textDocument/publishDiagnostics"
                        and m["params"]["uri"] == uri)
        return msg["params"]["diagnostics"]

    def hover(self, path: Path, line: int, character: int) -> str:
        result = self.request("textDocument/hover", {"textDocument": {"uri": path.as_uri()},
                                                     "position": {"line": line, "character": character}})
        if not result:
            return ""
        contents = result["contents"]
        text = contents["value"] if isinstance(contents, dict) else str(contents)
        return re.sub(r"\\([!-/:-@\[-`{-~])", r"\1", text)  # markdown's escapes undone: the plain text shown

    def close(self) -> None:
        try:
            self.request("shutdown", {})
            self.notify("exit", {})
            self.proc.wait(timeout=5)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()


BAD_JOB = """\
kind: job
name: bad
summary: A job with two schema errors.
tasks:
  - task: clock
    module: timer
    frequncy: 50
post:
  until: timer_done
  timeout: soon
"""

MODULE = """\
kind: module
name: blink
summary: Blinks.
timing: periodic
frequency: often
ports:
  - {var: led, type: bool, mode: out-var}
"""


@pytest.fixture()
def project(tmp_path):
    r = subprocess.run([sys.executable, "-m", "onika.cli", "init", str(tmp_path)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stderr and (tmp_path / "onika.yaml").is_file()
    settings = json.loads((tmp_path / ".vscode" / "settings.json").read_text())
    (tmp_path / "jobs").mkdir()
    (tmp_path / "jobs" / "bad.job.yaml").write_text(BAD_JOB)
    (tmp_path / "blink").mkdir()
    (tmp_path / "blink" / "blink.module.yaml").write_text(MODULE)
    # VS Code hands the server the settings as nested sections: {"yaml": {"schemas": ...}}
    server = Server({"yaml": {"schemas": settings["yaml.schemas"], "validate": True, "hover": True,
                              "completion": True, "schemaStore": {"enable": False}}}, tmp_path)
    yield tmp_path, server
    server.close()


def _at(diags, line):
    return [d["message"] for d in diags if d["range"]["start"]["line"] == line]


def test_schema_errors_are_shown_in_a_document_without_a_schema_line(project):
    root, server = project
    job = root / "jobs" / "bad.job.yaml"
    diags = server.open(job)
    assert any("frequncy" in m and "not allowed" in m for m in _at(diags, 6)), diags
    assert _at(diags, 9) == ["must be a positive number of seconds"], diags    # the schema's errorMessage
    assert not [d for d in diags if "Unable to load schema" in d["message"] or "onika.invalid" in d["message"]]
    assert len(diags) == 2, diags
    # through a $ref into common.schema.json, resolved beside the installed module.schema.json
    module = root / "blink" / "blink.module.yaml"
    diags = server.open(module)
    assert _at(diags, 4) == ["must be a frequency in hertz from 0.001 to 1000000"], diags
    assert len(diags) == 1, diags


def test_hover_shows_the_schemas_descriptions(project):
    root, server = project
    module = root / "blink" / "blink.module.yaml"
    server.open(module)
    schema = json.loads((ROOT / "schemas" / "module.schema.json").read_text())
    text = server.hover(module, 3, 2)  # timing
    assert schema["properties"]["timing"]["description"] in text, text
    port = schema["definitions"]["port"]["properties"]
    text = server.hover(module, 6, 30)  # mode, inside a port
    assert port["mode"]["description"] in text, text
    job = root / "jobs" / "bad.job.yaml"
    server.open(job)
    timeout = json.loads((ROOT / "schemas" / "job.schema.json").read_text())
    text = server.hover(job, 8, 4)  # until
    assert timeout["properties"]["post"]["properties"]["until"]["description"] in text, text


def test_each_schema_has_its_stable_id():
    for path in sorted((ROOT / "schemas").glob("*.schema.json")):
        assert json.loads(path.read_text())["$id"] == f"https://onika.invalid/schemas/{path.name}"


def _undescribed(node, path, skip):
    """The paths of properties without a description of their own."""
    if isinstance(node, dict):
        props = node.get("properties")
        if isinstance(props, dict) and path not in skip:
            for key, sub in props.items():
                if isinstance(sub, dict) and "description" not in sub:
                    yield "/".join([*path, "properties", key])
        for key, sub in node.items():
            yield from _undescribed(sub, [*path, key], skip)
    elif isinstance(node, list):
        for i, sub in enumerate(node):
            yield from _undescribed(sub, [*path, str(i)], skip)


@pytest.mark.parametrize("name", ["module", "job", "application", "types", "project", "common"])
def test_every_field_has_a_description_for_the_hover(name):
    schema = json.loads((ROOT / "schemas" / f"{name}.schema.json").read_text())
    skip = [["properties", "build"]]  # the build's keys are described with the build's own work
    assert list(_undescribed(schema, [], skip)) == []
