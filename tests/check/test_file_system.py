"""File system objects on the search path (issue 13, item 9), made in a
temporary folder, since the tree cannot hold them. Before: a FIFO named
like a document hung check and build for ever; a loop of symbolic links on
the search path made every check an internal error; a folder that cannot
be listed was skipped without a word (a false 'no job named'); and past
20000 documents the scan stopped without a word, in a time that grew with
the square of the types files (56 s for 20000)."""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ONIKA, ROOT, run_onika
from onika import search
from onika.check import Workspace

EXAMPLES = ROOT / "examples"


def _app(folder: Path, job: str = "hold") -> Path:
    """An application of one job (hold needs a duration)."""
    f = folder / "one.app.yaml"
    f.write_text(f"kind: application\nname: one\nsubsystems:\n  - name: arm\n    icons:\n"
                 f"      - job: {job}\n      - {{object: duration, value: 0.5}}\n")
    return f


def _codes(ws: Workspace) -> list[tuple[str, str]]:
    return [(d.code, d.message) for d in ws.rep.sorted()]


def test_a_fifo_named_like_a_document_is_refused_not_opened(tmp_path):
    os.mkfifo(tmp_path / "hold.job.yaml")       # found before examples/jobs/hold.job.yaml: E011 too
    app = _app(tmp_path)
    for args in (["check", app], ["check", tmp_path], ["build", tmp_path / "hold.job.yaml", "-o", tmp_path / "b"]):
        r = run_onika(args, timeout=30)          # each of them used to wait for a writer for ever
        assert r.returncode == 1, r.stderr
        assert "hold.job.yaml:1:1: error[E007]: this is a FIFO (named pipe), not a regular file, so it is not " \
               "read as a document" in r.stderr, r.stderr
        assert "internal error" not in r.stderr


def test_a_device_named_like_a_document_is_refused(tmp_path):
    os.symlink("/dev/zero", tmp_path / "endless.job.yaml")
    ws = Workspace([tmp_path / "endless.job.yaml"], env={})
    ws.check_file(tmp_path / "endless.job.yaml")
    assert [c for c, _ in _codes(ws)] == ["E007"] and "a character device" in _codes(ws)[0][1]


def test_a_loop_of_links_on_the_search_path_is_said_not_an_internal_error(tmp_path):
    d = tmp_path / "path"
    d.mkdir()
    os.symlink("y.job.yaml", d / "x.job.yaml")
    os.symlink("x.job.yaml", d / "y.job.yaml")
    os.symlink("l2", d / "l1")                   # a loop of linked folders: never entered, so harmless
    os.symlink("l1", d / "l2")
    app = EXAMPLES / "apps" / "tour.app.yaml"
    ws = Workspace([app], env={"ONIKA_PATH": str(d)})
    ws.check_file(app)
    got = _codes(ws)
    assert [c for c, _ in got] == ["E122", "E122"], got
    assert got[0][1] == (f"'{d / 'x.job.yaml'}' is a symbolic link that leads back to itself (Too many levels "
                         "of symbolic links), so it cannot be read")
    assert "y.job.yaml" in got[1][1]
    r = run_onika(["check", app], env_extra={"ONIKA_PATH": str(d)})
    assert r.returncode == 1 and r.stderr.count("error[E122]") == 2 and "internal error" not in r.stderr, r.stderr
    # a loop named on the command line, and a search folder that is a loop
    r = run_onika(["check", d / "x.job.yaml"], env_extra={"ONIKA_PATH": str(d / "l1")})
    assert r.returncode == 1 and "internal error" not in r.stderr, r.stderr
    assert f"error[E122]: '{d / 'l1'}' is a symbolic link that leads back to itself" in r.stderr
    assert f"error[E122]: '{d / 'x.job.yaml'}' is a symbolic link" in r.stderr
    assert "E002" not in r.stderr                # not 'file is empty' as well


def _without_root_reading():
    """preexec_fn: drop the capabilities that let root read any folder
    (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH) from the bounding set, so that
    the program run next is held to the folders' modes."""
    prctl = ctypes.CDLL(None, use_errno=True).prctl
    for cap in (1, 2):
        prctl(24, cap, 0, 0, 0)                  # PR_CAPBSET_DROP; fails harmlessly without CAP_SETPCAP


def test_a_folder_that_cannot_be_listed_is_said_not_skipped(tmp_path):
    d = tmp_path / "path"
    secret = d / "jobs"
    secret.mkdir(parents=True)
    (secret / "hold2.job.yaml").write_text((EXAMPLES / "jobs" / "hold.job.yaml").read_text().replace(
        "name: hold", "name: hold2"))
    app = _app(tmp_path, "hold2")
    secret.chmod(0o111)                          # can be entered, not listed
    try:
        probe = subprocess.run([sys.executable, "-c", f"import os; os.listdir({str(secret)!r})"],
                               preexec_fn=_without_root_reading, capture_output=True, text=True)
        if probe.returncode == 0:
            pytest.skip(f"this user can list a folder of mode 0111 even without CAP_DAC_OVERRIDE and "
                        f"CAP_DAC_READ_SEARCH (uid {os.geteuid()}), so there is no unreadable folder to test with")
        env = dict(os.environ, ONIKA_PATH=str(d))
        r = subprocess.run(ONIKA + ["check", str(app)], cwd=ROOT, env=env, capture_output=True, text=True,
                           timeout=60, preexec_fn=_without_root_reading)
    finally:
        secret.chmod(0o755)
    assert r.returncode == 1, r.stderr
    assert (f"onika: error[E123]: cannot list folder '{secret}' on the search path (Permission denied), so a "
            "document in it could not be found") in r.stderr, r.stderr
    assert "it is searched through ONIKA_PATH: make it readable (chmod a+rx)" in r.stderr
    assert "error[E010]: no job named 'hold2'" in r.stderr   # still said, now with its reason beside it


def test_past_the_document_limit_the_scan_stops_and_says_where(tmp_path, monkeypatch):
    d = tmp_path / "many"
    d.mkdir()
    for i in range(30):
        (d / f"j{i:02d}.job.yaml").touch()
    monkeypatch.setattr(search, "MAX_DOCUMENTS", 20)
    ws = Workspace([], env={"ONIKA_PATH": str(d)}, cwd=tmp_path)  # no onika.yaml above: only d and the library
    ws.index()
    assert _codes(ws) == [("E124", "the search path holds more than 20 documents; the search stopped in 'many'")]
    monkeypatch.setattr(search, "MAX_DOCUMENTS", 100)
    monkeypatch.setattr(search, "MAX_ENTRIES", 25)
    ws = Workspace([], env={"ONIKA_PATH": str(d)}, cwd=tmp_path)
    ws.index()
    assert _codes(ws) == [("E124", "the search path holds more than 25 files and folders; the search stopped "
                                   "in 'many'")]


def test_twenty_thousand_types_files_are_scanned_in_linear_time_and_all_kept(tmp_path):
    d = tmp_path / "types"
    d.mkdir()
    n = 20_001                                   # one past the old, silent limit
    for i in range(n):
        os.close(os.open(d / f"t{i}.types.yaml", os.O_CREAT | os.O_WRONLY, 0o644))
    ws = Workspace([], env={"ONIKA_PATH": str(d)}, cwd=tmp_path)
    t0 = time.monotonic()
    index = ws.index()
    assert time.monotonic() - t0 < 5             # about 0.2 s; it was 56 s
    assert not ws.rep.items
    assert len(index[("types", "*")]) == n + 1   # and core.types.yaml of the library, scanned after them
    assert ws.resolve("module", "joint_pid", None) is not None
