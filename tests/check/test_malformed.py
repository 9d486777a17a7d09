"""No input produces a traceback, however malformed: every file in
malformed/ and every generated monster gets diagnostics, exit status 1, and
nothing else."""

from __future__ import annotations

import json
import random
import re
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st, HealthCheck

from conftest import run_onika
from onika.cli import main

CORPUS = Path(__file__).parent / "malformed"
LINE = re.compile(r"^(\S.*?):(\d+):(\d+): (error|warning|note)(\[[EW]\d{3}\])?: ")


def _generated(tmp: Path) -> list[Path]:
    rnd = random.Random(1993)
    files = {
        "garbage.job.yaml": bytes(rnd.randrange(256) for _ in range(4096)),
        "huge.job.yaml": b"kind: job\nname: huge\nsummary: " + b"x" * (5 * 1024 * 1024) + b"\n",
        "deep_lists.job.yaml": b"kind: job\nname: " + b"[" * 20000 + b"]" * 20000 + b"\n",
        "deep_maps.job.yaml": b"kind: job\nsummary: " + b"{a: " * 5000 + b"1" + b"}" * 5000 + b"\n",
        "deep_block.job.yaml": "".join(" " * i + "a:\n" for i in range(300)).encode(),
        "alias_bomb.job.yaml": (b"a: &a [x, x, x, x, x, x, x, x, x, x]\n"
                                + b"".join(f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 10)}]\n".encode()
                                           for i in range(8))
                                + b"kind: job\n"),
        "long_line.job.yaml": b"kind: job\nname: " + b"n" * 300000 + b"\n",
        "many_keys.job.yaml": b"kind: job\n" + b"".join(f"k{i}: {i}\n".encode() for i in range(20000)),
        "many_tasks.job.yaml": (b"kind: job\nname: many_tasks\ntasks:\n"
                                + b"".join(f"  - {{task: t{i}, module: robot_mujoco}}\n".encode() for i in range(3000))
                                + b"post: {until: d, timeout: 1}\n"),
    }
    out = []
    for name, data in files.items():
        p = tmp / name
        p.write_bytes(data)
        out.append(p)
    return out


def _corpus():
    return sorted(CORPUS.iterdir())


@pytest.mark.parametrize("path", _corpus(), ids=lambda p: p.name)
def test_corpus_file_gets_diagnostics(path: Path, capsys):
    status = main(["check", "--format", "json", str(path)])
    out = capsys.readouterr().out
    rows = json.loads(out)
    assert status == 1, rows
    errors = [r for r in rows if r["severity"] == "error"]
    assert errors, "a malformed file must get at least one error"
    for r in rows:
        assert set(r) == {"file", "line", "col", "code", "severity", "message", "notes", "help"}
        assert re.fullmatch(r"[EW]\d{3}", r["code"])
        first = r["message"].split()[0]
        assert first[0].islower() or first.isupper() or first[0] in "'\"(", "messages start in lowercase"
        if r["file"] is not None:
            assert r["line"] >= 1 and r["col"] >= 1


def test_generated_monsters(tmp_path):
    files = _generated(tmp_path)
    r = run_onika(["check", *files], cwd=tmp_path, timeout=120)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout
    for f in files:
        assert f"{f.name}:" in r.stderr, f"no diagnostic for {f.name}"
    for line in r.stderr.splitlines():
        assert LINE.match(line) or line.startswith((" ", "help: ", "onika: ")), line


def test_whole_corpus_in_one_process_text_format():
    r = run_onika(["check", *_corpus()])
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    assert re.search(r"onika: \d+ errors", r.stderr)


ALPHABET = st.sampled_from(list("kind: job\nname tasks-[]{},'\"&*!|>#%@`?\t ~0.5e-9\\\x00\x85\u2028é"))


@settings(max_examples=300, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(st.text(ALPHABET, max_size=200))
def test_random_text_never_crashes(tmp_path_factory, text):
    d = tmp_path_factory.mktemp("fuzz", numbered=True)
    f = d / "f.job.yaml"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    from onika.check import Workspace
    ws = Workspace([f], env={}, cwd=d)
    ws.check_file(f)  # must not raise
    # random text is never a valid job (it would need tasks of real modules and a post-condition)
    assert ws.rep.error_count >= 1
    assert all(d.pos is None or d.pos.file == "f.job.yaml" or d.pos.file.endswith(".yaml") for d in ws.rep.items)
