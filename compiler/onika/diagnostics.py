"""Diagnostics: what a rule reports, and how it is printed.

A diagnostic has a location, a severity, a stable code (see codes.py), a
lowercase message, optional notes at related places, and optional help.
Rendering is pure: the functions here return text.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Callable, Iterable, NamedTuple, Optional


class Pos(NamedTuple):
    """A place in a source file. line and col are 1-based; length is the
    caret width (in characters, on that line). A named tuple: immutable,
    ordered, and cheap to make (every YAML value gets one)."""

    file: str
    line: int
    col: int
    length: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Note:
    pos: Optional[Pos]
    message: str


@dataclass(frozen=True)
class Diagnostic:
    severity: str  # "error", "warning" or "note" (something the user should see, not a fault)
    code: str
    message: str
    pos: Optional[Pos]
    notes: tuple[Note, ...] = ()
    help: Optional[str] = None

    def sort_key(self):
        p = self.pos or Pos("", 0, 0)
        return (p.file, p.line, p.col, self.code, self.message)


MAX_PER_FILE = 200  # diagnostics kept per file; the rest are counted, not shown


class Reporter:
    """Collects diagnostics; every stage reports into one of these and goes on.

    At most MAX_PER_FILE diagnostics are kept for one file: a file with more
    is usually not the document it was meant to be, and the first ones
    tell why. The others are counted in `dropped` (and still make the
    check fail)."""

    def __init__(self) -> None:
        self._seen: set = set()
        self._per_file: dict[str, int] = {}
        self.items: list[Diagnostic] = []
        self.dropped = 0
        self._dropped_errors = 0
        self._errors = 0   # errors in items: counted as added, since error_count is asked after every step

    def error(self, code: str, pos: Optional[Pos], message: str, *,
              notes: Iterable[Note] = (), help: Optional[str] = None) -> None:
        self.add(Diagnostic("error", code, message, pos, tuple(notes), help))

    def warning(self, code: str, pos: Optional[Pos], message: str, *,
                notes: Iterable[Note] = (), help: Optional[str] = None) -> None:
        self.add(Diagnostic("warning", code, message, pos, tuple(notes), help))

    def note(self, code: str, pos: Optional[Pos], message: str, *,
             notes: Iterable[Note] = (), help: Optional[str] = None) -> None:
        self.add(Diagnostic("note", code, message, pos, tuple(notes), help))

    def full(self, file: Optional[str]) -> bool:
        """True once a file has all the diagnostics it will show: callers
        may skip building more messages for it."""
        return self._per_file.get(file or "", 0) >= MAX_PER_FILE

    def add(self, d: Diagnostic) -> None:
        key = (d.severity, d.code, d.message, d.pos)
        if key in self._seen:
            return
        f = d.pos.file if d.pos else ""
        if self.full(f):
            self.dropped += 1
            self._dropped_errors += d.severity == "error"
            return
        self._per_file[f] = self._per_file.get(f, 0) + 1
        self._seen.add(key)
        self.items.append(d)
        self._errors += d.severity == "error"

    @property
    def error_count(self) -> int:
        return self._errors + self._dropped_errors

    def sorted(self) -> list[Diagnostic]:
        return sorted(self.items, key=Diagnostic.sort_key)


# --- rendering -------------------------------------------------------------

LineSource = Callable[[str, int], Optional[str]]  # (file, 1-based line) -> text


def _snippet(pos: Pos, lines: LineSource) -> list[str]:
    text = lines(pos.file, pos.line)
    if text is None:
        return []
    text = text.rstrip("\r\n").expandtabs(1)
    if len(text) > 200:  # keep huge lines readable: show a window around the column
        start = max(0, pos.col - 80)
        text = text[start:start + 160]
        col = pos.col - start
    else:
        col = pos.col
    gutter = str(pos.line)
    width = max(1, min(pos.length, max(1, len(text) - col + 1)))
    pad = " " * len(gutter)
    return [f" {gutter} | {text}", f" {pad} | {' ' * (col - 1)}{'^' * width}"]


def _printable(s: str) -> str:
    """Messages quote user text; keep control characters out of the terminal."""
    return "".join(c if c.isprintable() or c == "\n" else f"\\x{ord(c):02x}" if ord(c) < 256
                   else f"\\u{ord(c):04x}" for c in s)


def render_text(diags: Iterable[Diagnostic], lines: LineSource) -> str:
    out: list[str] = []
    for d in diags:
        where = f"{d.pos}: " if d.pos else "onika: "
        out.append(f"{where}{d.severity}[{d.code}]: {_printable(d.message)}")
        if d.pos:
            out.extend(_snippet(d.pos, lines))
        for n in d.notes:
            nwhere = f"{n.pos}: " if n.pos else ""
            out.append(f"{nwhere}note: {_printable(n.message)}")
            if n.pos:
                out.extend(_snippet(n.pos, lines))
        if d.help:
            out.append(f"help: {_printable(d.help)}")
    return "\n".join(out) + ("\n" if out else "")


def _pos_fields(pos: Optional[Pos]) -> dict:
    if pos is None:
        return {"file": None, "line": None, "col": None}
    return {"file": pos.file, "line": pos.line, "col": pos.col}


def to_json(diags: Iterable[Diagnostic]) -> str:
    rows = []
    for d in diags:
        row = _pos_fields(d.pos)
        row.update(code=d.code, severity=d.severity, message=d.message,
                   notes=[dict(_pos_fields(n.pos), message=n.message) for n in d.notes],
                   help=d.help)
        rows.append(row)
    return json.dumps(rows, indent=2, ensure_ascii=False) + "\n"


def summary(diags: list[Diagnostic], dropped: int = 0) -> str:
    e = sum(1 for d in diags if d.severity == "error")
    w = sum(1 for d in diags if d.severity == "warning")
    n = sum(1 for d in diags if d.severity == "note")
    parts = []
    if dropped:
        parts.append(f"{dropped} more not shown (at most {MAX_PER_FILE} per file)")
    if e:
        parts.append(f"{e} error{'s' if e != 1 else ''}")
    if w:
        parts.append(f"{w} warning{'s' if w != 1 else ''}")
    if n:
        parts.append(f"{n} note{'s' if n != 1 else ''}")
    return ", ".join(parts[1:] + parts[:1]) if dropped else ", ".join(parts)


def did_you_mean(word: str, candidates: Iterable[str]) -> Optional[str]:
    """The closest candidate by edit distance (difflib), or None."""
    import difflib
    cands = sorted(set(candidates))
    best = difflib.get_close_matches(word, cands, n=1, cutoff=0.6)
    if not best:
        lowered = {c.lower(): c for c in cands}
        best = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
        best = [lowered[b] for b in best]
    return best[0] if best else None


def suggest(word: str, candidates: Iterable[str]) -> str:
    """' (did you mean 'x'?)' or ''."""
    m = did_you_mean(word, candidates)
    return f"; did you mean '{m}'?" if m else ""


MAX_SHOWN_PATH = 80  # a path longer than this is shown shortened in a message


def short_path(path) -> str:
    """A path as quoted in a message: shortened when long (a 5000-character entry)."""
    text = str(path)
    if len(text) <= MAX_SHOWN_PATH:
        return repr(text)
    return f"{text[:40]!r}...({len(text)} characters)"
