"""Fuzzing the compiler: hypothesis mutates the valid example documents
(wrong types, unknown keys, unicode, deep nesting, integers far beyond a
double, duplicate keys, anchor/alias bombs, binary data), several at once,
nested applications among them, under varied search-path configurations
(onika.yaml's 'search', ONIKA_PATH) and with file system objects in place
of documents and sources (links to /etc/passwd, link loops, FIFOs,
folders). `onika check` must answer with diagnostics or success -- never an
exception -- within a bounded time. When a checked application is valid and
complete, its program is planned and generated as `onika build` would, into
a folder onika made or into one it must refuse (a module's folder, a file,
/dev/null), and the C must compile with warnings as errors (-fsyntax-only:
linking each would only repeat the module builds). No file of the tree that
onika did not generate may change.

The tree is a copy of examples/ and modules/ (with their C sources) that is
also Onika's own library for the test (ONIKA_HOME), so that every module
is found once and a mutated application reaches plan and emit; a test
below holds that the unmutated examples do.

The suite runs a quick pass with a fixed seed. A long pass:

    ONIKA_FUZZ_EXAMPLES=20000 .venv/bin/python -m pytest -q tests/fuzz     (or: make fuzz)
"""

from __future__ import annotations

import copy
import functools
import hashlib
import os
import re
import shutil
import subprocess
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, seed, settings, strategies as st
from ruamel.yaml import YAML

from conftest import ROOT
from onika import emit, search
from onika.build import write_sources
from onika.check import Workspace
from onika.model import Application
from onika.plan import make_plan

EXAMPLES = int(os.environ.get("ONIKA_FUZZ_EXAMPLES", "150"))
TIME_LIMIT = 10.0  # seconds for one example, however malformed

# the documents, by their path in the tree, with their text (read once: a
# strategy must not depend on files changing under it)
NESTED = sorted((ROOT / "tests" / "build" / "apps").glob("*.app.yaml"))
TEXTS: dict[str, str] = {}
for _d in sorted((ROOT / "examples").rglob("*.yaml")) + sorted((ROOT / "modules").rglob("*.module.yaml")):
    if _d.suffixes[-2:] != [".types", ".yaml"]:
        TEXTS[str(_d.relative_to(ROOT))] = _d.read_text()
for _d in NESTED:  # nested applications, three levels deep, and subsystem settings
    TEXTS[f"examples/nested/{_d.name}"] = _d.read_text().replace("../../../examples/robots/", "../robots/")
DOCS = sorted(TEXTS)
APPS = [d for d in DOCS if d.endswith(".app.yaml")]
SOURCES = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "modules").rglob("*") if p.suffix in (".c", ".cpp"))
NAMES = sorted({Path(d).name.split(".")[0] for d in DOCS})


PARSED = {rel: YAML(typ="safe", pure=True).load(text) for rel, text in TEXTS.items()}


def _load(rel: str):
    return copy.deepcopy(PARSED[rel])


def _dump(data) -> str:
    from io import StringIO
    y = YAML(typ="safe")  # libyaml's emitter, when it is there: quicker
    y.default_flow_style = False
    out = StringIO()
    y.dump(data, out)
    return out.getvalue()


big_integers = st.one_of(
    st.integers(min_value=-(2**1100), max_value=2**1100),
    st.sampled_from([2**63, 2**64, -(2**63) - 1, 2**70 + 1, 2**1023, 2**1024, 2**1024 - 2**971, -(2**1024),
                     10**308, 10**309, 10**400, 10**4000]))
scalars = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-(2**70), max_value=2**70), big_integers,
    st.floats(allow_nan=False, allow_infinity=False), st.sampled_from([1e-12, 5e-324, 1e308, 0.001, 0.0009, 1e6]),
    st.text(max_size=30),
    st.sampled_from(["", "robot", "q", "NDOF", "in-var", "out-const", "int", "main", "onk_x", "a\"b", "*/",
                     "\\", "é", "🤖", "\u202e", "1e999", "-0", "0x10", "never", "traj_done < 1", "q_err < 1e999",
                     "q_err < 1e-999", "q_err < " + "9" * 400, "a\x00b", "obj", "include", "Obj",
                     "../../x.c", "/etc/passwd.c", "../common/onika_kin_urdf.cpp", "a/u.c", "??=", "%s%n"]),
    st.sampled_from(NAMES))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(st.text(max_size=8), inner, max_size=4)),
                      max_leaves=12)
icons = st.one_of(
    st.builds(lambda n: {"app": n}, st.sampled_from(NAMES + ["obj"])),
    st.builds(lambda n: {"job": n}, st.sampled_from(NAMES)),
    st.builds(lambda t, v: {"object": t, "value": v},
              st.sampled_from(["duration", "joint_position", "cartesian_point", "nope"]),
              st.one_of(scalars, st.lists(st.one_of(st.floats(allow_nan=False, allow_infinity=False), big_integers),
                                          max_size=7))))
source_lists = st.lists(st.sampled_from(["{name}.c", "./{name}.c", "{name}.cpp", "../common/onika_kin_urdf.cpp",
                                         "../../outside.c", "/etc/passwd.c", "evil.c", "a/u.c", "../timer/timer.c"]),
                        min_size=1, max_size=3)


def _paths(data, prefix=()):
    yield prefix
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _paths(v, prefix + (i,))


def _set(data, path, value):
    if not path:
        return value
    node = data
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    return data


@st.composite
def mutated(draw, rel: str) -> str:
    """The text of a document with one or more mutations."""
    data = _load(rel)
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["replace", "add_key", "delete", "deep", "icon", "sources", "none"]))
        paths = list(_paths(data))
        path = draw(st.sampled_from(paths))
        try:
            if kind == "replace":
                data = _set(data, path, draw(values))
            elif kind == "add_key":
                target = data
                for p in path:
                    target = target[p]
                if isinstance(target, dict):
                    target[draw(st.text(max_size=10))] = draw(values)
            elif kind == "delete" and path:
                parent = data
                for p in path[:-1]:
                    parent = parent[p]
                del parent[path[-1]]
            elif kind == "deep":
                v = draw(values)
                for _ in range(draw(st.integers(10, 200))):
                    v = [v]
                data = _set(data, path, v)
            elif kind == "icon" and isinstance(data, dict) and data.get("kind") == "application":
                icons_of = data["subsystems"][draw(st.integers(0, len(data["subsystems"]) - 1))]["icons"]
                icons_of.insert(draw(st.integers(0, len(icons_of))), draw(icons))
            elif kind == "sources" and isinstance(data, dict) and data.get("kind") == "module":
                name = data.get("name", "m")
                key = draw(st.sampled_from(["sources", "sources_outside"]))
                data.setdefault("build", {})[key] = [s.format(name=name) for s in draw(source_lists)]
        except (KeyError, IndexError, TypeError, AttributeError, ValueError):
            pass
    text = _dump(data)
    # an alias bomb costs the checker about half a second to refuse (it expands 120000 values first): rarer
    tweak = draw(st.sampled_from(["none"] * 5 + ["dup", "dup", "binary", "binary", "truncate", "truncate", "tabs",
                                                 "digits", "digits"] + ["bomb"] * (draw(st.integers(0, 4)) == 0)))
    if tweak == "dup":
        lines = text.splitlines(True)
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        text = "".join(lines[:i + 1] + lines[i:i + 1] + lines[i + 1:])
    elif tweak == "bomb":
        text += "bomb0: &b0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
            f"bomb{i}: &b{i} [{', '.join(['*b%d' % (i - 1)] * 10)}]\n" for i in range(1, 7))
    elif tweak == "binary":
        cut = draw(st.integers(0, len(text)))
        text = text[:cut] + draw(st.binary(min_size=1, max_size=40)).decode("latin-1") + text[cut:]
    elif tweak == "truncate":
        text = text[:draw(st.integers(0, len(text)))]
    elif tweak == "tabs":
        text = text.replace("  ", "\t", 1)
    elif tweak == "digits":  # a number longer than Python reads (4300 digits), as text
        numbers = list(re.finditer(r"(?<![\w.])\d+(\.\d+)?(?![\w.])", text))
        if numbers:
            m = numbers[draw(st.integers(0, len(numbers) - 1))]
            text = text[:m.start()] + draw(st.sampled_from(["9" * 5000, "1" + "0" * 400, "1e999", "1e-999"])) + text[m.end():]
    return text


LONG = "a" * 5000
FOLDERS = ["modules", "examples", ".", "..", "examples/apps", "/nonexistent", LONG, "/".join(["b" * 250] * 30),
           "a\x00b", "", "modules/timer", "/etc"]


@st.composite
def search_paths(draw) -> tuple[str, str]:
    """(onika.yaml's text, ONIKA_PATH): mostly the tree's own configuration."""
    if draw(st.integers(0, 3)) > 0:
        return "kind: project\nsearch: [modules, examples]\n", ""
    search_text = draw(st.one_of(
        st.builds(lambda fs: _dump({"kind": "project", "search": fs}), st.lists(st.sampled_from(FOLDERS), max_size=4)),
        st.builds(lambda v: _dump({"kind": "project", "search": v}), scalars),
        st.just("kind: project\nsearch: [modules, examples]\n")))
    env = ":".join(draw(st.lists(st.sampled_from(FOLDERS + [str(ROOT / "modules")]), max_size=3)))
    return search_text, env


FS_ACTIONS = ["link_passwd", "loop", "dangling", "folder", "fifo", "empty", "link_doc"]


@st.composite
def cases(draw):
    """What one example changes: mutated documents (one to three), the
    search-path configuration, at most one file system object, the
    application checked besides them, and the output folder."""
    n = draw(st.sampled_from([1, 1, 1, 2, 3]))
    docs = draw(st.lists(st.sampled_from(DOCS), min_size=n, max_size=n, unique=True))
    texts = {rel: draw(mutated(rel)) for rel in docs}
    config = draw(search_paths())
    fs = None
    if draw(st.integers(0, 4)) == 0:
        where = draw(st.sampled_from(DOCS + SOURCES + ["examples/robots/arm3.urdf", "modules/timer/evil.c"]))
        fs = (where, draw(st.sampled_from(FS_ACTIONS)), draw(st.sampled_from(DOCS)))
    also = draw(st.sampled_from(APPS))
    out = draw(st.sampled_from(["made"] * 6 + ["module folder", "file", "/dev/null"]))
    return texts, config, fs, also, out


def _snapshot(tree: Path) -> dict[str, tuple]:
    """Every file of the tree but the build folder, with its size and time."""
    out = {}
    for top, dirs, files in os.walk(tree):
        if Path(top) == tree:
            dirs[:] = [d for d in dirs if d != "build"]
        for f in files:
            p = Path(top) / f
            st_ = os.lstat(p)
            out[str(p.relative_to(tree))] = (st_.st_size, st_.st_mtime_ns, st_.st_mode)
    return out


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    """A copy of the project, so that mutated documents sit beside the ones
    they use; it is Onika's library for these tests (ONIKA_HOME), so each
    module is found once (not also in the repository's modules/)."""
    # in a folder of its own: a mutated 'search: [..]' then searches this folder, not pytest's
    # whole temporary folder, which holds whatever the suite's earlier tests left there (copies
    # of the examples, builds): an example's time would depend on the tests run before it
    root = tmp_path_factory.mktemp("fuzz") / "proj"
    root.mkdir()
    for d in ("examples", "modules"):
        shutil.copytree(ROOT / d, root / d)
    (root / "examples" / "nested").mkdir()
    for rel in DOCS:
        if rel.startswith("examples/nested/"):
            (root / rel).write_text(TEXTS[rel])
    (root / "onika.yaml").write_text("kind: project\nsearch: [modules, examples]\n")
    (root / "outside.c").write_text("/* outside the library: a module's 'sources' may not name it */\n")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(search, "ONIKA_HOME", root)
        # one template environment for every example (emission makes one per program; compiling the
        # template is most of its time, and the same each time)
        mp.setattr(emit, "_environment", functools.lru_cache(maxsize=None)(emit._environment))
        yield root


def _remove(p: Path) -> None:
    if p.is_dir() and not p.is_symlink():
        shutil.rmtree(p)
    elif os.path.lexists(p):
        p.unlink()


def _file_system_object(tree: Path, where: str, action: str, other: str) -> None:
    p = tree / where
    _remove(p)
    if action == "link_passwd":
        p.symlink_to("/etc/passwd")
    elif action == "loop":
        p.symlink_to(p.name)
    elif action == "dangling":
        p.symlink_to("nowhere/at/all")
    elif action == "folder":
        p.mkdir()
        (p / "inside.c").write_text("int x;\n")
    elif action == "fifo":
        os.mkfifo(p)
    elif action == "empty":
        p.write_bytes(b"")
    elif action == "link_doc":
        p.symlink_to(tree / other)


COMPILED: set[str] = set()  # digests of the generated C already compiled: each once


def _compile(out: Path, name: str) -> None:
    c = (out / f"{name}.c").read_bytes() + b"".join(p.read_bytes() for p in sorted((out / "include").glob("*.h")))
    digest = hashlib.sha256(c).hexdigest()
    if digest in COMPILED:
        return
    r = subprocess.run(["cc", "-std=c11", "-Wall", "-Wextra", "-Werror", "-fsyntax-only",
                        "-I", str(ROOT / "runtime" / "include"), "-I", str(out / "include"),
                        str(out / f"{name}.c")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    COMPILED.add(digest)


def _build_sources(tree: Path, ws: Workspace, app: Application, shown: str, out_choice: str) -> None:
    plan = make_plan(app, shown, str(tree / "build"), ws.rep)
    if plan is None:
        return
    out = {"made": tree / "build" / "fuzz", "module folder": tree / "modules" / "timer",
           "file": tree / "examples" / "robots" / "arm3.urdf", "/dev/null": Path("/dev/null")}[out_choice]
    before = len(ws.rep.items)
    files = write_sources(plan, out, ws.rep)
    said = [d.code for d in ws.rep.items[before:]]
    if out_choice == "made":
        assert files is not None, [d.message for d in ws.rep.items[before:]]
        _compile(out, plan.name)  # what onika build would compile: it must compile, warnings as errors
    else:
        assert files is None and said in (["E140"], ["E141"]), said


@seed(1993)
@settings(max_examples=EXAMPLES, deadline=None, derandomize=False,
          suppress_health_check=list(HealthCheck),
          # no explain phase: it traces every line once an example fails, which makes a
          # failure take many minutes to report; the shrunk example is what we read
          phases=[Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink])
@given(case=cases())
def test_mutated_documents_get_diagnostics_never_an_exception(tree, case):
    texts, (search_text, onika_path), fs, also, out_choice = case
    before = _snapshot(tree)
    touched = set(texts) | {"onika.yaml"} | ({fs[0]} if fs else set())
    saved = {rel: (tree / rel).read_bytes() if (tree / rel).is_file() else None for rel in touched}
    try:
        for rel, text in texts.items():
            (tree / rel).write_bytes(text.encode("utf-8", errors="surrogateescape"))
        (tree / "onika.yaml").write_bytes(search_text.encode("utf-8", errors="surrogateescape"))
        if fs:
            _file_system_object(tree, *fs)
        start = time.monotonic()
        targets = [tree / rel for rel in texts] + ([] if any(r in APPS for r in texts) else [tree / also])
        ws = Workspace(targets, env={"ONIKA_PATH": onika_path}, cwd=tree)
        results = [(t, ws.check_file(t)) for t in targets]  # must not raise
        for d in ws.rep.items:
            assert d.code and d.message and d.severity in ("error", "warning", "note")
        for t, result in results:
            if isinstance(result, Application) and result.complete:  # its documents are valid: it plans
                _build_sources(tree, ws, result, ws.shown(t), out_choice)
        assert time.monotonic() - start < TIME_LIMIT
        # the quick validator and the reference agree on every mutated document
        from onika import schema
        for text in texts.values():
            try:
                data = YAML(typ="safe", pure=True).load(text)
            except Exception:  # not YAML: nothing to compare
                data = None
            if isinstance(data, dict) and isinstance(data.get("kind"), str) and data["kind"] in schema.KINDS:
                ref = not list(schema.validator(data["kind"]).iter_errors(data))
                assert schema.fast_valid(data["kind"], data) == ref
    finally:
        for rel, data in saved.items():
            _remove(tree / rel)
            if data is not None:
                (tree / rel).write_bytes(data)
    after = _snapshot(tree)
    assert sorted(after) == sorted(before), set(after) ^ set(before)
    changed = [rel for rel in after if rel not in touched and after[rel] != before[rel]]
    assert not changed, f"files that onika did not generate changed: {changed}"  # never written over
    for rel, data in saved.items():
        assert data is None or (tree / rel).read_bytes() == data


def test_the_unmutated_examples_reach_plan_and_emit(tree):
    """The fuzzer's tree finds every module once and compiles, so that a
    mutated application can get past check: each example plans."""
    for rel in APPS:
        ws = Workspace([tree / rel], env={}, cwd=tree)
        app = ws.check_file(tree / rel)
        assert ws.rep.error_count == 0, [d.message for d in ws.rep.items]
        if app.complete and not any(d.code == "W002" for d in ws.rep.items):
            assert make_plan(app, rel, str(tree / "build"), ws.rep) is not None, [d.message for d in ws.rep.items]
