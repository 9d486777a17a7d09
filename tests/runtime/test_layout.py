"""The runtime's layout (runtime/README.md, "The files"): one file per
concern, each small enough to read in one sitting, each saying which part of
the contract in onika.h it implements, and no circle between files.

The call graph is read from the objects of `make -C runtime`: file A depends
on file B when A's object uses a symbol that B's object defines (nm).  A
circle is reported with the files on it and one symbol of each edge."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUNTIME = ROOT / "runtime"
SRC = RUNTIME / "src"
MAX_LINES = 600


def sources() -> list[Path]:
    return sorted(SRC.glob("*.c"))


def onika_sections() -> set[str]:
    """The section names of onika.h: its header's headings (' * CLOCKS')
    and its banners ('/* MODULE SERVICES: ...')."""
    text = (RUNTIME / "include" / "onika.h").read_text()
    heads = set(re.findall(r"^ \* ([A-Z][A-Z ,-]{2,}[A-Z])(?: \(.*)?$", text, re.M))
    banners = set(re.findall(r"^/\* ([A-Z][A-Z ,-]{2,}[A-Z])(?: \(|:)", text, re.M))
    return {h.strip() for h in heads | banners}


def test_each_file_is_short_and_says_what_it_implements():
    sections = onika_sections()
    assert {"CLOCKS", "THREADS", "WATCHDOG", "RUN LOG", "TASK STATES AND ERRORS"} <= sections, sections
    for f in sources():
        lines = f.read_text().splitlines()
        assert len(lines) <= MAX_LINES, f"{f.name}: {len(lines)} lines (at most {MAX_LINES}: split it by concern)"
        head = re.sub(r"\s*\n \*\s*", " ", f.read_text().split("*/", 1)[0])
        assert head.startswith("/*"), f"{f.name} does not open with a comment"
        assert "onika.h" in head, f"{f.name}: its opening comment does not say which part of onika.h it implements"
        named = [s for s in sections if s in head]
        assert named, f"{f.name}: its opening comment names no section of onika.h ({sorted(sections)})"


def test_the_readme_lists_every_file():
    readme = (RUNTIME / "README.md").read_text()
    for f in sorted(SRC.glob("*.[ch]")):
        assert f"`{f.name}`" in readme, f"runtime/README.md does not list {f.name}"


def symbols(obj: Path) -> tuple[set[str], set[str]]:
    out = subprocess.run(["nm", "-P", str(obj)], capture_output=True, text=True, check=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2:
            continue
        name, kind = parts[0], parts[1]
        if kind == "U":
            used.add(name)
        elif kind in "TDBRVWC":
            defined.add(name)
    return defined, used


def test_no_circle_between_files():
    r = subprocess.run(["make", "-s", "-C", str(RUNTIME)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    objs = {f.stem: RUNTIME / "build" / "obj" / f"{f.stem}.o" for f in sources()}
    defs, uses = {}, {}
    for name, o in objs.items():
        assert o.is_file(), f"{o} was not built"
        defs[name], uses[name] = symbols(o)
    owner = {s: n for n, ds in defs.items() for s in ds}
    edges: dict[str, dict[str, str]] = {n: {} for n in objs}
    for n, us in uses.items():
        for s in sorted(us):
            if s in owner and owner[s] != n:
                edges[n].setdefault(owner[s], s)
    # a cycle, if any, by depth-first search
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        path.append(n)
        for m in sorted(edges[n]):
            if state.get(m) == 1:
                return path[path.index(m):] + [m]
            if m not in state:
                c = visit(m)
                if c:
                    return c
        state[n] = 2
        path.pop()
        return None

    for n in sorted(objs):
        if n not in state:
            cycle = visit(n)
            assert not cycle, "files call each other: " + " -> ".join(
                f"{a} ({edges[a][b]})" for a, b in zip(cycle, cycle[1:])) + f" -> {cycle[-1]}"
    # the front end sits above the executive: nothing calls it
    callers = [n for n in objs if "onk_main" in edges[n]]
    assert not callers, f"the executive calls the front end: {callers}"
