"""Fuzzing the compiler: hypothesis mutates the valid example documents
(wrong types, unknown keys, unicode, deep nesting, huge numbers, duplicate
keys, anchor/alias bombs, binary data) and `onika check` must answer with
diagnostics or success -- never an exception -- within a bounded time. When
a mutated application is still valid and complete, its program is planned
and generated as `onika build` would, and the C must compile with warnings
as errors (-fsyntax-only: linking each would only repeat the module builds).

The suite runs a quick pass with a fixed seed. A long pass:

    ONIKA_FUZZ_EXAMPLES=20000 .venv/bin/python -m pytest -q tests/fuzz     (or: make fuzz)
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, seed, settings, strategies as st
from ruamel.yaml import YAML

from conftest import ROOT
from onika.check import Workspace
from onika.build import write_sources
from onika.plan import make_plan

EXAMPLES = int(os.environ.get("ONIKA_FUZZ_EXAMPLES", "150"))
TIME_LIMIT = 10.0  # seconds for one document, however malformed

DOCS = sorted((ROOT / "examples").rglob("*.yaml")) + sorted((ROOT / "modules").rglob("*.module.yaml"))
DOCS = [d for d in DOCS if d.suffixes[-2:] != [".types", ".yaml"]]


_TEXTS = {d: d.read_text() for d in DOCS}  # read once: a strategy must not depend on files changing under it


def _load(path: Path):
    return YAML(typ="safe", pure=True).load(_TEXTS[path])


def _dump(data) -> str:
    from io import StringIO
    y = YAML(typ="safe", pure=True)
    y.default_flow_style = False
    out = StringIO()
    y.dump(data, out)
    return out.getvalue()


scalars = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=30),
    st.sampled_from(["", "robot", "q", "NDOF", "in-var", "out-const", "int", "main", "onk_x", "a\"b", "*/",
                     "\\", "é", "🤖", "\u202e", "1e999", "-0", "0x10", "never", "traj_done < 1"]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(st.text(max_size=8), inner, max_size=4)),
                      max_leaves=12)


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
def mutated(draw):
    """(file name, text): an example document with one or more mutations."""
    src = draw(st.sampled_from(DOCS))
    data = _load(src)
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["replace", "add_key", "delete", "deep", "text"]))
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
        except (KeyError, IndexError, TypeError):
            pass
    text = _dump(data)
    tweak = draw(st.sampled_from(["none", "dup", "bomb", "binary", "truncate", "tabs"]))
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
    return src, text


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    """A copy of the project, so that mutated documents sit beside the ones they use."""
    root = tmp_path_factory.mktemp("proj")
    for d in ("examples", "modules"):
        shutil.copytree(ROOT / d, root / d, ignore=shutil.ignore_patterns("*.c", "*.cpp", "*.h"))
    (root / "onika.yaml").write_text((ROOT / "onika.yaml").read_text())
    return root


@seed(1993)
@settings(max_examples=EXAMPLES, deadline=None, derandomize=False,
          suppress_health_check=list(HealthCheck))
@given(case=mutated())
def test_mutated_documents_get_diagnostics_never_an_exception(tree, case):
    src, text = case
    target = tree / src.relative_to(ROOT)
    original = target.read_bytes()
    try:
        target.write_bytes(text.encode("utf-8", errors="surrogateescape"))
        start = time.monotonic()
        ws = Workspace([target], env={}, cwd=tree)
        result = ws.check_file(target)  # must not raise
        for d in ws.rep.items:
            assert d.code and d.message and d.severity in ("error", "warning")
        from onika.model import Application
        if isinstance(result, Application) and result.complete and ws.rep.error_count == 0:
            plan = make_plan(result, ws.shown(target), str(tree / "build"), ws.rep)
            if plan is not None:
                # what onika build would compile: it must compile, warnings as errors
                out = tree / "build" / "fuzz"
                assert write_sources(plan, out, ws.rep) is not None, [d.message for d in ws.rep.items]
                r = subprocess.run(["cc", "-std=c11", "-Wall", "-Wextra", "-Werror", "-fsyntax-only",
                                    "-I", str(ROOT / "runtime" / "include"), "-I", str(out / "include"),
                                    str(out / f"{plan.name}.c")], capture_output=True, text=True)
                assert r.returncode == 0, r.stderr
        assert time.monotonic() - start < TIME_LIMIT
        # the quick validator and the reference agree on every mutated document
        from onika import schema
        try:
            data = YAML(typ="safe", pure=True).load(text)
        except Exception:  # not YAML: nothing to compare
            data = None
        if isinstance(data, dict) and isinstance(data.get("kind"), str) and data["kind"] in schema.KINDS:
            ref = not list(schema.validator(data["kind"]).iter_errors(data))
            assert schema.fast_valid(data["kind"], data) == ref
    finally:
        target.write_bytes(original)
