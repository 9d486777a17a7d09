"""Stage 1: YAML text -> a tree of Nodes, each with its source position.

ruamel.yaml composes the YAML into its node graph (which carries marks);
we turn that graph into our own small Node tree, checking on the way what
YAML itself lets through but a document must not have: duplicate keys,
non-string keys, custom tags, non-finite numbers, and documents so deep or
so large (alias bombs) that they could only be an accident or an attack.
Nothing here raises: every problem becomes a diagnostic.
"""

from __future__ import annotations

import errno
import math
import os
import re
import stat
from dataclasses import dataclass, field
from typing import Any, Optional, Union

from ruamel.yaml import YAML
from ruamel.yaml.composer import Composer
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.events import AliasEvent
from ruamel.yaml.nodes import MappingNode, ScalarNode, SequenceNode
from ruamel.yaml.resolver import VersionedResolver, implicit_resolvers
from ruamel.yaml.tag import Tag

from .diagnostics import Note, Pos, Reporter

MAX_BYTES = 4 * 1024 * 1024  # a document larger than this is refused (E007)
MAX_DEPTH = 64               # nesting deeper than this is refused (E007)
MAX_NODES = 200_000          # nodes after alias expansion (E007)
_FIRST_READ = 1 << 16        # load_file reads this much first (every document so far fits)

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
    bad: bool = field(default=False, compare=False)  # it or a part of it was already reported

    @property
    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_seq(self) -> bool:
        return isinstance(self.value, tuple)

    def get(self, key: str) -> Optional["Node"]:
        value = self.value  # is_map, without a second call: the readers ask for keys all the time
        return value.get(key) if isinstance(value, dict) else None

    def key_pos(self, key: str) -> Pos:
        return self.keys.get(key, self.pos) if self.is_map else self.pos

    def plain(self) -> Any:
        """The value as plain Python data (for JSON Schema validation)."""
        value = self.value
        if isinstance(value, dict):
            return {k: v.plain() for k, v in value.items()}
        if isinstance(value, tuple):
            return [v.plain() for v in value]
        return value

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
    unread: bool = field(default=False, compare=False)  # it could not be read at all (reported)
    lines: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "lines", tuple(self.text.splitlines()))

    def line(self, n: int) -> Optional[str]:
        return self.lines[n - 1] if 1 <= n <= len(self.lines) else None


class _AliasRef:
    """An alias (*name) in the composed graph: the node it refers to, and
    where the alias itself is written (ruamel hands back the anchored node,
    whose marks are those of the anchor)."""

    __slots__ = ("target", "start_mark")

    def __init__(self, target, start_mark):
        self.target, self.start_mark = target, start_mark


class _PositionedComposer(Composer):
    def compose_node(self, parent, index):
        if self.parser.check_event(AliasEvent):
            mark = self.parser.peek_event().start_mark
            return _AliasRef(super().compose_node(parent, index), mark)
        return super().compose_node(parent, index)


def _expanded_size(node, memo: dict) -> int:
    """How many values a node stands for once its aliases are expanded."""
    if isinstance(node, _AliasRef):
        node = node.target
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # a recursive alias counts once (it is refused as recursive anyway)
    if isinstance(node, MappingNode):
        n = 1 + sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    elif isinstance(node, SequenceNode):
        n = 1 + sum(_expanded_size(v, memo) for v in node.value)
    else:
        n = 1
    memo[key] = n
    return n


class _TooBig(Exception):
    def __init__(self, pos: Pos, why: str, help: str):
        self.pos, self.why, self.help = pos, why, help


_TOKENS = {"'<scalar>'": "a value", "'<stream end>'": "the end of the file", "'<block end>'": "the end of a block",
           "'<block mapping start>'": "the start of a mapping", "'<block sequence start>'": "a list item",
           "'<block sequence entry>'": "a list item ('-')", "'<flow mapping start>'": "'{'",
           "'<flow sequence start>'": "'['", "'<flow mapping end>'": "'}'", "'<flow sequence end>'": "']'",
           "'<document start>'": "'---'", "'<document end>'": "'...'", "'<anchor>'": "an anchor",
           "'<alias>'": "an alias", "'<tag>'": "a tag", "'<key>'": "a key", "'<value>'": "a value",
           "'<flow entry>'": "','"}


def _plain_words(msg: str) -> str:
    """ruamel's message with its token names in words people use."""
    msg = msg.strip()
    for token, words in _TOKENS.items():
        msg = msg.replace(token, words)
    return msg


def _pos(path: str, mark, text_lines, length: Optional[int] = None) -> Pos:
    line, col = mark.line + 1, mark.column + 1
    return Pos(path, line, col, max(1, length or 1))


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
        col = len(before[before.rfind(b"\n") + 1:].decode("utf-8", errors="replace")) + 1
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


_ALIAS = re.compile(r"(?:^|[\s\[{,:])\*[^\s\[\]{},]")
C_SAFE_DEPTH = 2000  # libyaml's composer recurses in C: only documents provably shallower go to it


def _compose(text: str):
    """(node graph, constructor): libyaml (ruamel.yaml.clib) when the document
    is provably shallow and has no alias, for speed; otherwise the
    pure-Python composer, which stops deep nesting with a RecursionError
    instead of crashing and tells where each alias is written."""
    longest = max(map(len, text.splitlines()), default=0)
    shallow = text.count("[") + text.count("{") + longest < C_SAFE_DEPTH
    if shallow and not ("*" in text and _ALIAS.search(text)) and _CLoader is not None:  # no '*': no alias
        loader = _CLoader(text)
        try:
            return loader.get_single_node(), _C_SCALARS
        finally:
            loader.dispose()
    y = YAML(typ="safe", pure=True)
    y.Composer = _PositionedComposer
    return y.compose(text), y.constructor


def _implicit_resolvers_12() -> tuple[dict, tuple]:
    """ruamel's YAML 1.2 implicit resolvers (resolver.implicit_resolvers), as
    VersionedResolver arranges them: first character -> ((tag, match), ...),
    in ruamel's order, the resolvers for any first character last. Each tag
    is one shared Tag, as ruamel's default tags are."""
    by_first: dict = {}
    for versions, tag, regexp, first in implicit_resolvers:
        if (1, 2) in versions:
            entry = (Tag(suffix=tag), regexp.lazy_self().match)  # the compiled pattern behind ruamel's LazyEval
            for ch in (first if first is not None else [None]):
                by_first.setdefault(ch, []).append(entry)
    anywhere = tuple(by_first.pop(None, ()))
    return {ch: tuple(lst) + anywhere for ch, lst in by_first.items()}, anywhere


_IMPLICIT_12, _IMPLICIT_ANY = _implicit_resolvers_12()


class _Yaml12Resolver(VersionedResolver):
    """YAML 1.2 resolution, without working out the document's version again
    for every scalar (ruamel's default does, and it dominates large loads).

    resolve() is VersionedResolver.resolve with its rule table built once
    (ruamel builds it for every loader, that is for every document, and
    looks it up twice per scalar). This resolver has no path resolvers, so
    descending and ascending the document needs no bookkeeping."""

    yaml_path_resolvers: dict = {}  # its own, empty: none is ever added

    @property
    def processing_version(self):
        return (1, 2)

    def descend_resolver(self, current_node, current_index) -> None:
        pass

    def ascend_resolver(self) -> None:
        pass

    def resolve(self, kind, value, implicit):
        if kind is ScalarNode:
            if implicit[0]:
                for tag, match in _IMPLICIT_12.get(value[0] if value else "", _IMPLICIT_ANY):
                    if match(value):
                        return tag
            return self.DEFAULT_SCALAR_TAG
        if kind is SequenceNode:
            return self.DEFAULT_SEQUENCE_TAG
        if kind is MappingNode:
            return self.DEFAULT_MAPPING_TAG
        return None


try:  # the C extension is optional; without it every document takes the pure parser
    from ruamel.yaml.cyaml import CParser
    from ruamel.yaml.constructor import SafeConstructor

    class _CLoader(CParser, _Yaml12Resolver):
        """libyaml's parser and composer with YAML 1.2 resolution, one per
        document. It refers to nothing of its own (ruamel's loaders point
        at themselves as parser, composer, constructor and resolver), so it
        is freed as soon as the document is composed, not by the cycle
        collector."""

        def __init__(self, stream: str) -> None:
            CParser.__init__(self, stream)
            _Yaml12Resolver.__init__(self)

    class _ScalarConstructor(SafeConstructor, _Yaml12Resolver):
        """The safe constructor with YAML 1.2 resolution, for the scalars
        (numbers, booleans, null) of documents composed by libyaml. It keeps
        nothing between documents: only its per-tag functions are called
        (see _convert), never construct_object, which would remember every
        node."""

        def __init__(self) -> None:
            SafeConstructor.__init__(self, loader=self)
            _Yaml12Resolver.__init__(self, loadumper=self)

    _C_SCALARS = _ScalarConstructor()
except ImportError:
    _CLoader = None


def parse(path: str, text: str, rep: Reporter) -> SourceFile:
    """Parse YAML text into a Node tree, reporting problems (E001, E005, E006, E007)."""
    lines = None  # positions come from ruamel's marks
    try:
        graph, constructor = _compose(text)
    except MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        pos = _pos(path, mark, lines) if mark else Pos(path, 1, 1)
        context = _plain_words(e.context or "")
        if "single document" in context:
            rep.error("E001", pos, "a second YAML document starts here; an Onika file holds one document",
                      help="remove the '---' line and what follows, or move it to a file of its own")
            return SourceFile(path, text, None)
        what = _plain_words(e.problem or e.context or "invalid YAML")
        notes = []
        if e.context_mark and e.problem_mark and context and \
                (e.context_mark.line, e.context_mark.column) != (e.problem_mark.line, e.problem_mark.column):
            notes.append(Note(_pos(path, e.context_mark, lines), context))
            context = ""
        rep.error("E001", pos, f"YAML syntax error: {what}{f' ({context})' if context else ''}", notes=notes)
        return SourceFile(path, text, None)
    except YAMLError as e:  # errors without a mark (reader errors and the like)
        rep.error("E001", Pos(path, 1, 1), f"YAML error: {str(e).splitlines()[0] if str(e) else type(e).__name__}")
        return SourceFile(path, text, None)
    except RecursionError:
        rep.error("E007", Pos(path, 1, 1), f"document is nested too deeply (the limit is {MAX_DEPTH} levels)")
        return SourceFile(path, text, None)
    if graph is None:
        return SourceFile(path, text, None)
    counter = [0, {}]
    try:
        root = _convert(graph, path, lines, constructor, rep, 0, counter)
    except _TooBig as e:
        rep.error("E007", e.pos, e.why, help=e.help)
        return SourceFile(path, text, None)
    return SourceFile(path, text, root)


_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"
_STR = "tag:yaml.org,2002:str"
_MERGE = "tag:yaml.org,2002:merge"
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_VALUE_TAGS = frozenset(("tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool",
                         "tag:yaml.org,2002:null"))


_MAX_DIGITS = 4300  # sys.get_int_max_str_digits(): Python reads no longer integer
_INT = "tag:yaml.org,2002:int"
_NONZERO_MANTISSA = re.compile(r"[-+]?[0.]*[1-9]")  # a number written with a nonzero digit before any exponent


def _brief(text: str) -> str:
    """A scalar's text as quoted in a message, shortened if long."""
    return repr(text) if len(text) <= 40 else f"{text[:20]!r}...({len(text)} characters)"


def _fits_double(value: int) -> bool:
    try:
        float(value)
        return True
    except OverflowError:
        return False


def _convert(node, path, lines, constructor, rep: Reporter, depth: int, counter: list) -> Node:
    """The Node tree of a composed graph (lines is unused: positions come
    from the marks). counter is [values so far, memo of _expanded_size]."""
    return _Converter(path, constructor, rep, counter).node(node, depth)


_tuple_new = tuple.__new__  # _tuple_new(Pos, (...)) is Pos(...) without the named tuple's Python-level __new__


class _Converter:
    """ruamel's node graph -> Node tree, one document. The checks and the
    order of the diagnostics are those of the rules in the module doc.

    A node's tag is read as text from its Tag: a resolved tag without URI
    escapes is its suffix as is (ruamel would URI-decode it again on every
    access). A scalar's caret spans its text when it is on one line."""

    __slots__ = ("path", "constructor", "rep", "counter")

    def __init__(self, path: str, constructor, rep: Reporter, counter: list):
        self.path, self.constructor, self.rep, self.counter = path, constructor, rep, counter

    def node(self, node, depth: int) -> Node:
        path, counter = self.path, self.counter
        if type(node) is _AliasRef:
            size = _expanded_size(node.target, counter[1])
            if counter[0] + size > MAX_NODES:
                raise _TooBig(_pos(path, node.start_mark, None),
                              f"this alias takes the document past {MAX_NODES} values once aliases are expanded",
                              "remove aliases that repeat large parts of the document")
            node = node.target
        counter[0] += 1
        mark = node.start_mark
        line, col = mark.line + 1, mark.column + 1
        if counter[0] > MAX_NODES:
            raise _TooBig(Pos(path, line, col), f"document has more than {MAX_NODES} values", "split the document")
        if depth > MAX_DEPTH:
            raise _TooBig(Pos(path, line, col), f"document is nested too deeply (the limit is {MAX_DEPTH} levels)",
                          "flatten the document; Onika documents need only a few levels")
        t = node.ctag
        tag = t.suffix if t is not None and t.handle is None and "%" not in t.suffix else str(node.tag)
        if isinstance(node, MappingNode):
            return self.mapping(node, tag, _tuple_new(Pos, (path, line, col, 1)), depth)
        if isinstance(node, SequenceNode):
            pos = _tuple_new(Pos, (path, line, col, 1))
            if tag != _SEQ:
                self.rep.error("E005", pos, f"unsupported YAML tag '{tag}'",
                               help="remove the tag; Onika documents use plain YAML")
            bad = tag != _SEQ
            items = []
            for v in node.value:
                item = self.node(v, depth + 1)
                bad = bad or item.bad
                items.append(item)
            return Node(tuple(items), pos, bad=bad)
        # scalar
        end = node.end_mark
        spos = _tuple_new(Pos, (path, line, col, max(1, end.column - mark.column) if mark.line == end.line else 1))
        value: Scalar
        bad = False
        if tag == _STR:
            value = node.value
            if "\x00" in value:
                self.rep.error("E005", spos, "string holds a NUL character (\\0), which would cut it short in the "
                               "program", help="remove the \\0 (or \\x00) escape; a C string ends at its first NUL")
                bad = True
            if not value.isascii():
                bad_char = next((c for c in value if "\ud800" <= c <= "\udfff"), None)
                if bad_char is not None:
                    self.rep.error("E005", spos, f"string holds a lone UTF-16 surrogate (\\u{ord(bad_char):04x}), "
                                   "which is not a character",
                                   help="write the character itself, or one \\U escape with eight hex digits")
                    bad = True
        elif tag in _VALUE_TAGS:
            constructor = self.constructor
            try:  # what construct_object does for a scalar, without remembering the node
                value = constructor.yaml_constructors[tag](constructor, node)
            except (YAMLError, ValueError, OverflowError):
                if tag == _INT and len(node.value) > _MAX_DIGITS:  # Python reads no longer integer
                    self.rep.error("E005", spos, f"integer {_brief(node.value)} is beyond the range of a double "
                                   "(about 1.8e308)", help="numbers reach the program as doubles; write a smaller one")
                else:
                    self.rep.error("E005", spos, f"cannot read {_brief(node.value)} as a value")
                value, bad = node.value, True
            kind = type(value)
            if kind is float:
                if not math.isfinite(value):
                    self.rep.error("E005", spos, f"non-finite number {_brief(node.value)} is not allowed",
                                   help="state variables, modifiers and objects hold finite numbers; write a finite bound")
                    bad = True
                elif value == 0.0 and _NONZERO_MANTISSA.match(node.value):
                    self.rep.error("E005", spos, f"number {_brief(node.value)} is too small for a double: it would "
                                   "be read as 0", help="write 0 if 0 is meant; the smallest positive double is about 4.9e-324")
                    bad = True
            elif kind is int and value.bit_length() > 1023 and not _fits_double(value):
                self.rep.error("E005", spos, f"integer {_brief(node.value)} is beyond the range of a double "
                               "(about 1.8e308)", help="numbers reach the program as doubles; write a smaller one")
                bad = True
        elif tag == _TIMESTAMP:
            value = node.value  # a date-looking string stays text
        else:
            self.rep.error("E005", spos, f"unsupported YAML tag '{tag}'",
                           help="remove the tag; Onika documents use plain YAML")
            value, bad = node.value, True
        return Node(value, spos, bad=bad)

    def mapping(self, node, tag: str, pos: Pos, depth: int) -> Node:
        path, rep = self.path, self.rep
        if tag != _MAP:
            rep.error("E005", pos, f"unsupported YAML tag '{tag}'", help="remove the tag; Onika documents use plain YAML")
        bad = tag != _MAP
        out: dict[str, Node] = {}
        keys: dict[str, Pos] = {}
        for knode, vnode in node.value:
            km = knode.start_mark
            scalar = isinstance(knode, ScalarNode)
            if scalar:
                ke = knode.end_mark
                kpos = _tuple_new(Pos, (path, km.line + 1, km.column + 1,
                                        max(1, ke.column - km.column) if km.line == ke.line else 1))
            else:
                kpos = _tuple_new(Pos, (path, km.line + 1, km.column + 1, 1))
            t = knode.ctag
            ktag = t.suffix if t is not None and t.handle is None and "%" not in t.suffix else str(knode.tag)
            if ktag == _MERGE:
                rep.error("E005", kpos, "YAML merge keys ('<<') are not supported",
                          help="write the keys out; Onika documents are small")
                continue
            if not scalar or ktag != _STR:
                shown = knode.value if scalar else "a collection"
                rep.error("E005", kpos, f"mapping key {shown!r} is not a string" if scalar
                          else "mapping key is a collection, not a string",
                          help="quote the key, or use a name made of letters, digits and '_'")
                continue
            key = knode.value
            if "\x00" in key:
                rep.error("E005", kpos, "key holds a NUL character (\\0)", help="remove the \\0 (or \\x00) escape")
                bad = True
            if key in out:
                rep.error("E006", kpos, f"duplicate key '{key}'",
                          notes=[Note(keys[key], f"'{key}' first appears here")],
                          help="remove one of the two; YAML would silently keep only the last")
                continue
            child = self.node(vnode, depth + 1)
            bad = bad or child.bad
            out[key] = child
            keys[key] = kpos
        return Node(out, pos, keys, bad=bad)


_FILE_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
               (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _not_regular(mode: int) -> Optional[str]:
    """What a file is when it is not a regular file, in words; else None."""
    if stat.S_ISREG(mode):
        return None
    return next((words for test, words in _FILE_KINDS if test(mode)), "not a regular file")


def link_loop(rep: Reporter, shown: str, why: str, help: Optional[str] = None) -> None:
    """E122, for a document or search folder that is a loop of symbolic links
    (the scan of the search path and load_file say it alike)."""
    rep.error("E122", None, f"'{shown}' is a symbolic link that leads back to itself ({why}), so it cannot be read",
              help=help or "remove the link, or point it at the document ('ls -l' shows where it points)")


def load_file(path: str, shown: str, rep: Reporter) -> SourceFile:
    """Read and parse one file; shown is the path used in diagnostics. Only
    a regular file is read: anything else (a FIFO, a device) is refused
    without being opened, since reading one can block for ever; and it is
    opened without blocking, so that one put there since is refused too."""
    here = Pos(shown, 1, 1)
    try:
        what = _not_regular(os.stat(path).st_mode)
        if what is None:
            fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0))
            with os.fdopen(fd, "rb") as f:
                what = _not_regular(os.fstat(f.fileno()).st_mode)
                if what is None:
                    # read(MAX_BYTES + 1) in two steps: asking for 4 MB at once allocates
                    # them, for documents of a few hundred bytes. A buffered read returns
                    # less than it was asked for only at the end of the file.
                    data = f.read(_FIRST_READ)
                    if len(data) == _FIRST_READ:
                        data += f.read(MAX_BYTES + 1 - _FIRST_READ)
    except (OSError, ValueError) as e:  # ValueError: a NUL in the path
        if getattr(e, "errno", None) == errno.ELOOP:
            link_loop(rep, shown, e.strerror)
        else:
            rep.error("E007", here, f"cannot read file: {getattr(e, 'strerror', None) or e}")
        return SourceFile(shown, "", None, unread=True)
    if what is not None:
        rep.error("E007", here, f"this is {what}, not a regular file, so it is not read as a document",
                  help="a document is a regular file; remove or rename this one (Onika never opens a FIFO or a "
                       "device, since reading one can wait for ever)")
        return SourceFile(shown, "", None, unread=True)
    text = read_text(shown, data, rep)
    if text is None:
        return SourceFile(shown, "", None)
    return parse(shown, text, rep)
