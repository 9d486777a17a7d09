"""Injection-safe code generation: names and strings that could break C are
refused with a diagnostic or arrive in the program exactly as written, and
numbers round-trip bit for bit. The program is built and run; a test-only
module (fixtures/inject/echo_str) prints what it received."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from conftest import run_onika
from onika.check import Workspace

FIXTURE = Path(__file__).parent / "fixtures" / "inject"
NASTY = 'quote " backslash \\ */ /* ??/ #define X\nnewline\ttab é 🤖 %s %n'
NUMS = [0.1, -0.0, 1e-310, 1.7976931348623157e308, 123456789.123456789, -2.5e-7]


def test_nasty_strings_paths_and_keyword_names_arrive_exactly(tmp_path):
    weird = tmp_path / 'dir "with\nnewline" é*'  # the path holds '*/', a quote, a newline
    weird.mkdir()
    for f in ("echo_str.module.yaml", "echo_str.c"):
        shutil.copy(FIXTURE / f, weird / f)
    (weird / 'data "1" *.txt').write_bytes(NASTY.encode())
    # task and variable names that are C keywords reach C only inside strings
    text_value, file_value, nums_value = json.dumps(NASTY, ensure_ascii=False), json.dumps('data "1" *.txt'), json.dumps(NUMS)
    (weird / "inject.job.yaml").write_text(
        "kind: job\nname: inject\ntasks:\n"
        "  - task: int\n    module: echo_str\n    rename: {echo_done: return}\n"
        f"    set: {{text: {text_value}, file: {file_value}, nums: {nums_value}}}\n"
        "post: {until: return, timeout: 1}\n", encoding="utf-8")
    (weird / "inject_app.app.yaml").write_text(
        "kind: application\nname: inject_app\nsubsystems:\n  - name: main\n    icons: [{job: inject}]\n")
    out = tmp_path / "out"
    r = run_onika(["run", weird / "inject_app.app.yaml", "-o", out], cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    text = r.stdout
    assert f"TEXT[{len(NASTY.encode())}]={NASTY}\n" in text
    assert f"FILE[{len(NASTY.encode())}]={NASTY}\n" in text
    assert [line[4:] for line in text.splitlines() if line.startswith("NUM=")] == [
        float.hex(x) if x != 0 else ("-0x0p+0" if str(x).startswith("-") else "0x0p+0") for x in NUMS]
    assert "main: inject -> done" in text
    # the generated C mentions the weird folder only in comments made safe, and the strings escaped
    c = (out / "inject_app.c").read_text()
    assert "é*/" not in c and "with\nnewline" not in c and "\\\"" in c


def test_names_that_cannot_reach_c_are_refused(tmp_path):
    bad = {"name: switch": "E023", "name: onk_rt": "E023", "name: 2fast": "E005", "name: \"a b\"": "E005",
           "name: \"x;y\"": "E005", "name: \"résumé\"": "E005"}
    for line, code in bad.items():
        name = line.split(": ", 1)[1].strip('"')
        f = tmp_path / "m.module.yaml"
        f.write_text(f"kind: module\n{line}\nsummary: s\ntiming: periodic\nfrequency: 1\n"
                     "ports: [{var: d, type: bool, mode: out-var}]\n", encoding="utf-8")
        ws = Workspace([f], env={}, cwd=tmp_path)
        ws.check_file(f)
        assert code in {d.code for d in ws.rep.items if d.severity == "error"}, (name, [d.message for d in ws.rep.items])
