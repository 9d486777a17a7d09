"""Emission means exactly what the document said: strings and numbers are
compiled with the real C compiler and read back."""

from __future__ import annotations

import struct
import subprocess

import pytest

from onika.emit import c_comment, c_num, c_str

NASTY = ['plain', 'quote " and \\ backslash', 'new\nline\ttab\r', '*/ comment end /* start', '??/ trigraph ??=',
         '#define X 1', 'int main(void) { return 1; }', 'café ünï 模块 🤖', '\x01\x7f control', '%s %n printf',
         '"; system("rm -rf /"); "', '\\\\\\']
NUMBERS = [0.0, -0.0, 0.1, 1 / 3, 1e-310, 5e-324, 1.7976931348623157e308, -2.5e-7, 123456789.123456789, 400.0, 2**53 + 1.0]


def _compile_and_run(tmp_path, body: str) -> bytes:
    src = tmp_path / "t.c"
    src.write_text("#include <stdio.h>\n#include <string.h>\nint main(void) {\n" + body + "\nreturn 0; }\n")
    exe = tmp_path / "t"
    r = subprocess.run(["cc", "-std=c11", "-Wall", "-Wextra", "-Werror", "-o", str(exe), str(src)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return subprocess.run([str(exe)], capture_output=True, check=True).stdout


def test_strings_round_trip_through_the_c_compiler(tmp_path):
    body = "\n".join(f"{{ static const char s[] = {c_str(s)}; fwrite(s, 1, sizeof s - 1, stdout); fputc(0, stdout); }}"
                     for s in NASTY)
    out = _compile_and_run(tmp_path, body)
    assert out.split(b"\0")[:-1] == [s.encode("utf-8") for s in NASTY]


def test_comments_cannot_end_early(tmp_path):
    # if a comment ended early, the rest would be code and fail to compile (or print)
    body = "\n".join(f"/* {c_comment(s)} */" for s in NASTY) + '\nfputs("ok", stdout);'
    assert _compile_and_run(tmp_path, body) == b"ok"


def test_numbers_round_trip_exactly(tmp_path):
    body = "\n".join(f"{{ double d = {c_num(x)}; fwrite(&d, sizeof d, 1, stdout); }}" for x in NUMBERS)
    out = _compile_and_run(tmp_path, body)
    got = struct.unpack(f"{len(NUMBERS)}d", out)
    assert [struct.pack("d", g) for g in got] == [struct.pack("d", x) for x in NUMBERS]  # bit for bit, -0.0 too


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), float("-inf")])
def test_non_finite_numbers_are_never_emitted(bad):
    with pytest.raises(ValueError):
        c_num(bad)
