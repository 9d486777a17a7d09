"""Stage 1: YAML text -> a tree of Nodes, each with its source position.

ruamel.yaml composes the YAML into its node graph (which carries marks);
we turn that graph into our own small Node tree, checking on the way what
YAML itself lets through but a document must not have: duplicate keys,
non-string keys, custom tags, non-finite numbers, and documents so deep or
so large (alias bombs) that they could only be an accident or an attack.
Nothing here raises: every problem becomes a diagnostic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Optional, Union

from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.nodes import MappingNode, ScalarNode, SequenceNode

from .diagnostics import Note, Pos, Reporter

MAX_BYTES = 4 * 1024 * 1024  # a document larger than this is refused (E007)
MAX_DEPTH = 64               # nesting deeper than this is refused (E007)
MAX_NODES = 200_000          # nodes after alias expansion (E007)

Scalar = Union[str, int, float, bool, None]


@dataclass(frozen=True)
class Node:
    """A YAML value with its position.

    value is a Scalar, a tuple of Nodes (sequence), or a dict str -> Node
    (mapping, in source order). For mappings, keys holds each key's position.
    """

    value: Any
    pos: Pos
    keys: dict = field(default_factory=dict, compare=False)

    @property
    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_seq(self) -> bool:
        return isinstance(self.value, tuple)

    def get(self, key: str) -> Optional["Node"]:
        return self.value.get(key) if self.is_map else None

    def key_pos(self, key: str) -> Pos:
        return self.keys.get(key, self.pos) if self.is_map else self.pos

    def plain(self) -> Any:
        """The value as plain Python data (for JSON Schema validation)."""
        if self.is_map:
            return {k: v.plain() for k, v in self.value.items()}
        if self.is_seq:
            return [v.plain() for v in self.value]
        return self.value

    def at(self, path) -> "Node":
        """The node at a JSON-Schema-style path (keys and indices)."""
        node = self
        for p in path:
            if node.is_map and isinstance(p, str) and p in node.value:
                node = node.value[p]
            elif node.is_seq and isinstance(p, int) and 0 <= p < len(node.value):
                node = node.value[p]
            else:
                break
        return node


@dataclass(frozen=True)
class SourceFile:
    path: str            # as shown in diagnostics
    text: str
    root: Optional[Node]  # None when the file could not be read as YAML

    def line(self, n: int) -> Optional[str]:
        lines = self.text.splitlines()
        return lines[n - 1] if 1 <= n <= len(lines) else None


class _TooBig(Exception):
    def __init__(self, pos: Pos, why: str):
        self.pos, self.why = pos, why


def _pos(path: str, mark, text_lines: list[str], length: Optional[int] = None) -> Pos:
    line, col = mark.line + 1, mark.column + 1
    return Pos(path, line, col, max(1, length or 1))


def _scalar_length(node: ScalarNode) -> int:
    s, e = node.start_mark, node.end_mark
    if s.line == e.line:
        return max(1, e.column - s.column)
    return 1


def read_text(path: str, data: bytes, rep: Reporter) -> Optional[str]:
    """Decode a file's bytes, or report why it is not a text document."""
    here = Pos(path, 1, 1)
    if len(data) > MAX_BYTES:
        rep.error("E007", here, f"file is too large ({len(data)} bytes; the limit is {MAX_BYTES})",
                  help="an Onika document is a few kilobytes; check that this is the file you meant")
        return None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        before = data[:e.start]
        line = before.count(b"\n") + 1
        col = e.start - (before.rfind(b"\n") + 1) + 1
        rep.error("E007", Pos(path, line, col), f"file is not UTF-8 text (byte 0x{data[e.start]:02x} at offset {e.start})",
                  help="save the document as UTF-8")
        return None
    if text.startswith("\ufeff"):
        text = text[1:]
    if "\x00" in text:
        off = text.index("\x00")
        line = text.count("\n", 0, off) + 1
        col = off - (text.rfind("\n", 0, off) + 1) + 1
        rep.error("E007", Pos(path, line, col), "file contains a NUL character; it is binary, not a YAML document")
        return None
    return text


def parse(path: str, text: str, rep: Reporter) -> SourceFile:
    """Parse YAML text into a Node tree, reporting problems (E001, E005, E006, E007)."""
    yaml = YAML(typ="safe", pure=True)
    lines = text.splitlines()
    try:
        graph = yaml.compose(text)
    except MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        pos = _pos(path, mark, lines) if mark else Pos(path, 1, 1)
        what = (e.problem or e.context or "invalid YAML").strip()
        ctx = f" ({e.context.strip()})" if e.context and e.problem else ""
        notes = []
        if e.context_mark and e.problem_mark and (e.context_mark.line, e.context_mark.column) != (e.problem_mark.line, e.problem_mark.column):
            notes.append(Note(_pos(path, e.context_mark, lines), e.context.strip() if e.context else "context"))
            ctx = ""
        rep.error("E001", pos, f"YAML syntax error: {what}{ctx}", notes=notes)
        return SourceFile(path, text, None)
    except YAMLError as e:  # errors without a mark (reader errors and the like)
        rep.error("E001", Pos(path, 1, 1), f"YAML error: {str(e).splitlines()[0] if str(e) else type(e).__name__}")
        return SourceFile(path, text, None)
    except RecursionError:
        rep.error("E007", Pos(path, 1, 1), f"document is nested too deeply (the limit is {MAX_DEPTH} levels)")
        return SourceFile(path, text, None)
    if graph is None:
        return SourceFile(path, text, None)
    counter = [0]
    try:
        root = _convert(graph, path, lines, yaml, rep, 0, counter)
    except _TooBig as e:
        rep.error("E007", e.pos, e.why,
                  help="split the document, or remove aliases that repeat large parts of it")
        return SourceFile(path, text, None)
    return SourceFile(path, text, root)


def _convert(node, path, lines, yaml, rep: Reporter, depth: int, counter: list) -> Node:
    counter[0] += 1
    pos = _pos(path, node.start_mark, lines)
    if counter[0] > MAX_NODES:
        raise _TooBig(pos, f"document has too many values after expanding aliases (the limit is {MAX_NODES})")
    if depth > MAX_DEPTH:
        raise _TooBig(pos, f"document is nested too deeply (the limit is {MAX_DEPTH} levels)")
    tag = str(node.tag)
    if isinstance(node, MappingNode):
        if tag not in ("tag:yaml.org,2002:map",):
            rep.error("E005", pos, f"unsupported YAML tag '{tag}'", help="remove the tag; Onika documents use plain YAML")
        out: dict[str, Node] = {}
        keys: dict[str, Pos] = {}
        for knode, vnode in node.value:
            kpos = _pos(path, knode.start_mark, lines,
                        _scalar_length(knode) if isinstance(knode, ScalarNode) else 1)
            if str(knode.tag) == "tag:yaml.org,2002:merge":
                rep.error("E005", kpos, "YAML merge keys ('<<') are not supported",
                          help="write the keys out; Onika documents are small")
                continue
            if not isinstance(knode, ScalarNode) or str(knode.tag) != "tag:yaml.org,2002:str":
                shown = knode.value if isinstance(knode, ScalarNode) else "a collection"
                rep.error("E005", kpos, f"mapping key {shown!r} is not a string" if isinstance(knode, ScalarNode)
                          else "mapping key is a collection, not a string",
                          help="quote the key, or use a name made of letters, digits and '_'")
                continue
            key = knode.value
            if key in out:
                rep.error("E006", kpos, f"duplicate key '{key}'",
                          notes=[Note(keys[key], f"'{key}' first appears here")],
                          help="remove one of the two; YAML would silently keep only the last")
                continue
            out[key] = _convert(vnode, path, lines, yaml, rep, depth + 1, counter)
            keys[key] = kpos
        return Node(out, pos, keys)
    if isinstance(node, SequenceNode):
        if tag != "tag:yaml.org,2002:seq":
            rep.error("E005", pos, f"unsupported YAML tag '{tag}'", help="remove the tag; Onika documents use plain YAML")
        return Node(tuple(_convert(v, path, lines, yaml, rep, depth + 1, counter) for v in node.value), pos)
    # scalar
    spos = _pos(path, node.start_mark, lines, _scalar_length(node))
    value: Scalar
    if tag in ("tag:yaml.org,2002:str",):
        value = node.value
    elif tag in ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool",
                 "tag:yaml.org,2002:null"):
        try:
            value = yaml.constructor.construct_object(node)
        except (YAMLError, ValueError, OverflowError):
            rep.error("E005", spos, f"cannot read {node.value!r} as a value")
            value = node.value
        if isinstance(value, float) and not math.isfinite(value):
            rep.error("E005", spos, f"non-finite number {node.value!r} is not allowed",
                      help="state variables, modifiers and objects hold finite numbers; write a finite bound")
            value = None
    elif tag == "tag:yaml.org,2002:timestamp":
        value = node.value  # a date-looking string stays text
    else:
        rep.error("E005", spos, f"unsupported YAML tag '{tag}'", help="remove the tag; Onika documents use plain YAML")
        value = node.value
    return Node(value, spos)


def load_file(path: str, shown: str, rep: Reporter) -> SourceFile:
    """Read and parse one file; shown is the path used in diagnostics."""
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as e:
        rep.error("E007", Pos(shown, 1, 1), f"cannot read file: {e.strerror or e}")
        return SourceFile(shown, "", None)
    text = read_text(shown, data, rep)
    if text is None:
        return SourceFile(shown, "", None)
    return parse(shown, text, rep)
