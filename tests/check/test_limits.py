"""Input at the edges of what the file system and a double allow (issue 13,
items 11 and 12): each gets a diagnostic, never an internal error, and what
passes `check` also plans. The check cases (cases/E005_*, E070_*, E130-E134)
hold one document each; these are the cases a single document cannot
express: the environment, the command line, file system objects."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from conftest import ROOT, run_onika
from onika.check import Workspace, collect_inputs
from onika.cli import main
from onika.plan import make_plan

TIMER_JOB = """kind: job
name: j
tasks:
  - {task: timer, module: timer%s}
post: {until: timer_done, timeout: %s}
"""
APP = """kind: application
name: a
subsystems:
  - name: s
    icons: [{job: j}, {object: duration, value: %s}]
"""


def _check(folder: Path, target: str, env=None) -> Workspace:
    ws = Workspace([folder / target], env=env or {}, cwd=folder)
    result = ws.check_file(folder / target)
    if result is not None and ws.rep.error_count == 0 and target.endswith(".app.yaml"):
        make_plan(result, target, str(folder / "out"), ws.rep)  # what build does next must not fail either
    return ws


def _codes(ws: Workspace) -> list[str]:
    return [d.code for d in ws.rep.sorted() if d.severity == "error"]


@pytest.mark.parametrize("where", ["timeout", "modifier", "object"])
@pytest.mark.parametrize("number", [str(10**400), str(2**1024), "9" * 5000, "0x" + "f" * 300])
def test_integers_beyond_a_double_are_refused_where_they_are_written(tmp_path, where, number):
    job = TIMER_JOB % ((", set: {duration: %s}" % number) if where == "modifier" else "",
                       number if where == "timeout" else "5")
    (tmp_path / "j.job.yaml").write_text(job if where != "object" else TIMER_JOB % ("", "5"))
    (tmp_path / "a.app.yaml").write_text(APP % (number if where == "object" else "1.0"))
    if where == "modifier":  # the job sets the duration, so the application gives no object
        (tmp_path / "a.app.yaml").write_text(APP.replace(", {object: duration, value: %s}", ""))
    ws = _check(tmp_path, "a.app.yaml")
    assert _codes(ws) == ["E005"], [d.message for d in ws.rep.items]
    assert "beyond the range of a double" in ws.rep.items[0].message


def test_the_largest_integer_a_double_holds_plans(tmp_path):
    (tmp_path / "j.job.yaml").write_text(TIMER_JOB % ("", str(2**1024 - 2**971)))
    (tmp_path / "a.app.yaml").write_text(APP % "1.0")
    assert _codes(_check(tmp_path, "a.app.yaml")) == []


def test_search_entries_that_are_not_folders_are_said(tmp_path):
    (tmp_path / "j.job.yaml").write_text(TIMER_JOB % ("", "5"))
    for search, code in [("5", "E005"), ('["a\\0b"]', "E005"), ("[%s]" % ("a" * 5000), "E134"),
                         ("[%s]" % "/".join(["b" * 200] * 30), "E134")]:
        (tmp_path / "onika.yaml").write_text(f"kind: project\nsearch: {search}\n")
        ws = _check(tmp_path, "j.job.yaml")
        assert _codes(ws) == [code], (search[:20], [d.message for d in ws.rep.items])
        assert all(len(d.message) < 300 for d in ws.rep.items)  # a long entry is shown shortened


@pytest.mark.parametrize("entry", ["/tmp/" + "a" * 5000, "/tmp/" + "/".join(["c" * 250] * 30), "x\0y"])
def test_onika_path_entries_that_cannot_be_folders_are_said(tmp_path, entry):
    (tmp_path / "j.job.yaml").write_text(TIMER_JOB % ("", "5"))
    ws = _check(tmp_path, "j.job.yaml", env={"ONIKA_PATH": f"{tmp_path}:{entry}"})
    assert _codes(ws) == ["E134"] and "ONIKA_PATH" in ws.rep.items[0].message


def test_a_long_onika_path_from_the_shell(tmp_path):
    (tmp_path / "j.job.yaml").write_text(TIMER_JOB % ("", "5"))
    r = run_onika(["check", "j.job.yaml"], cwd=tmp_path, env_extra={"ONIKA_PATH": "/tmp/" + "a" * 5000})
    assert r.returncode == 1 and "error[E134]" in r.stderr and "internal error" not in r.stderr, r.stderr


def test_a_search_folder_that_can_be_entered_but_not_listed(tmp_path, monkeypatch):
    """As root every folder can be listed, so the refusal is simulated: the
    file system says EACCES for this one folder, as it does to a user
    without read permission (chmod 311)."""
    d = tmp_path / "hidden"
    d.mkdir()
    (d / "j.job.yaml").write_text(TIMER_JOB % ("", "5"))
    real_listdir, real_scandir = os.listdir, os.scandir

    def refuse(fn):
        def wrapped(path="."):
            if os.fspath(path) == str(d):
                raise PermissionError(13, "Permission denied", str(d))
            return fn(path)
        return wrapped
    monkeypatch.setattr(os, "listdir", refuse(real_listdir))
    monkeypatch.setattr(os, "scandir", refuse(real_scandir))
    ws = _check(tmp_path, "hidden/j.job.yaml")
    assert _codes(ws) == ["E123"] and "Permission denied" in ws.rep.items[0].message  # (h1's code for it)
    files, problems = collect_inputs([str(d)])
    assert files == [] and problems == [f"cannot list folder {d}: Permission denied (make it readable, "
                                        "or name the documents in it)"]


def test_file_system_objects_in_place_of_documents(tmp_path, capsys):
    """A FIFO is never waited on; a link loop and a folder named like a
    document are said; none is an internal error."""
    os.mkfifo(tmp_path / "fifo.job.yaml")
    (tmp_path / "loop.job.yaml").symlink_to("loop.job.yaml")
    (tmp_path / "dir.app.yaml").mkdir()
    (tmp_path / "a.app.yaml").write_text(APP.replace("{job: j}, {object: duration, value: %s}", "{job: fifo}, {job: loop}"))
    assert main(["check", str(tmp_path / "fifo.job.yaml")]) == 1
    assert "not a regular file" in capsys.readouterr().err
    assert main(["check", str(tmp_path / "a.app.yaml")]) == 1
    err = capsys.readouterr().err
    assert err.count("error[E007]") == 1 and "error[E122]" in err and "Too many levels of symbolic links" in err, err
    assert main(["check", str(tmp_path / "loop.job.yaml")]) == 1
    assert "internal error" not in capsys.readouterr().err


@pytest.mark.parametrize("command", [["check"], ["build", "-o", "out"], ["lexicon"], ["run"]])
def test_a_5000_character_argument_is_a_usage_error(tmp_path, command, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main([command[0], "a" * 5000, *command[1:]]) == 2
    err = capsys.readouterr().err
    assert "File name too long" in err and "internal error" not in err and len(err) < 300


def test_a_source_may_be_outside_when_the_descriptor_says_so(tmp_path):
    mod = tmp_path / "m"
    mod.mkdir()
    (tmp_path / "shared.c").write_text("int shared;\n")
    (mod / "m.c").write_text("int m;\n")
    (tmp_path / "d.c").mkdir()
    text = ("kind: module\nname: m\nsummary: s\ntiming: periodic\nfrequency: 100\n"
            "ports: [{var: d, type: bool, mode: out-var}]\nbuild:\n  sources: [m.c]\n  sources_outside: [%s]\n")
    for outside, codes in [("../shared.c", []), (str(tmp_path / "shared.c"), []), ("../none.c", ["E026"]),
                           ("../d.c", ["E131"])]:
        (mod / "m.module.yaml").write_text(text % outside)
        ws = Workspace([mod / "m.module.yaml"], env={}, cwd=tmp_path)
        ws.check_file(mod / "m.module.yaml")
        assert _codes(ws) == codes, (outside, [d.message for d in ws.rep.items])


def test_the_library_shares_its_common_code():
    """robot_mujoco builds from ../common/onika_kin_urdf.cpp: Onika's own
    library may use its shared folder from 'sources'."""
    ws = Workspace([ROOT / "modules" / "robot_mujoco" / "robot_mujoco.module.yaml"], env={}, cwd=ROOT)
    assert ws.check_file(ROOT / "modules" / "robot_mujoco" / "robot_mujoco.module.yaml") is not None
    assert _codes(ws) == []
