"""The command line: output formats, exit statuses, explain, lexicon, search path."""

from __future__ import annotations

import json
import re
import textwrap
from pathlib import Path

from conftest import ROOT, run_onika
from onika.codes import CODES

TWO_WRITERS = textwrap.dedent(f"""\
    kind: job
    name: clash
    tasks:
      - task: robot
        module: robot_mujoco
        set: {{model: {ROOT / 'examples' / 'robots' / 'arm3.urdf'}}}
      - task: hold
        module: joint_hold
      - task: traj
        module: joint_traj
      - task: pid
        module: joint_pid
    post: {{until: traj_done, timeout: 5}}
    """)


def _write(tmp: Path, name: str, text: str) -> Path:
    p = tmp / name
    p.write_text(text)
    return p


def test_text_format_has_location_caret_note_and_help(tmp_path):
    f = _write(tmp_path, "clash.job.yaml", TWO_WRITERS)
    r = run_onika(["check", f], cwd=tmp_path, env_extra={"ONIKA_PATH": str(ROOT / "modules")})
    assert r.returncode == 1
    lines = r.stderr.splitlines()
    i = lines.index("clash.job.yaml:9:11: error[E030]: state variable 'q_ref' has two writers: "
                    "task 'hold' (out-var q_ref) and task 'traj' (out-var q_ref)")
    assert lines[i + 1] == " 9 |   - task: traj"
    assert lines[i + 2] == "   |           ^^^^"
    assert lines[i + 3] == "clash.job.yaml:7:11: note: the first writer is task 'hold' (out-var q_ref)"
    assert lines[i + 4] == " 7 |   - task: hold"
    assert lines[i + 6].startswith("help: ")
    assert lines[-1] == "onika: 2 errors"


def test_json_format(tmp_path):
    f = _write(tmp_path, "clash.job.yaml", TWO_WRITERS)
    r = run_onika(["check", "--format", "json", f], cwd=tmp_path)
    assert r.returncode == 1
    rows = json.loads(r.stdout)
    assert [(d["code"], d["line"], d["col"]) for d in rows] == [("E030", 9, 11), ("E030", 9, 11)]
    d = rows[0]
    assert d["file"] == "clash.job.yaml" and d["severity"] == "error"
    assert d["notes"] == [{"file": "clash.job.yaml", "line": 7, "col": 11,
                           "message": "the first writer is task 'hold' (out-var q_ref)"}]
    assert "q_ref" in d["message"] and "qd_ref" in rows[1]["message"]


def test_output_is_deterministic(tmp_path):
    f = _write(tmp_path, "clash.job.yaml", TWO_WRITERS)
    a = run_onika(["check", "--format", "json", f, ROOT / "examples"], cwd=tmp_path)
    b = run_onika(["check", "--format", "json", ROOT / "examples", f], cwd=tmp_path)
    assert a.stdout == b.stdout


def test_exit_statuses(tmp_path):
    assert run_onika(["check", ROOT / "examples" / "apps" / "tour.app.yaml"]).returncode == 0
    assert run_onika(["check", _write(tmp_path, "x.job.yaml", "kind: job\n")], cwd=tmp_path).returncode == 1
    for usage in (["check"], ["check", tmp_path / "missing.yaml"], ["frobnicate"], [],
                  ["check", "--format", "xml", "x"], ["explain", "E999"]):
        r = run_onika(usage)
        assert r.returncode == 2, (usage, r.stderr)
        assert "Traceback" not in r.stderr and r.stderr.strip()


def test_explain_every_code(capsys):
    from onika.cli import main
    for code in CODES:
        assert main(["explain", code.lower()]) == 0
        out = capsys.readouterr().out
        assert out.startswith(f"{code}: {CODES[code].title}\n")
        assert len(out) > 80, f"{code} needs a real explanation"
    listing = run_onika(["explain"]).stdout.splitlines()
    assert [l.split()[0] for l in listing] == list(CODES)


def test_explain_reads_loose_codes_and_suggests_near_ones():
    r = run_onika(["explain", "e3O"])
    assert r.returncode == 0 and r.stdout.startswith("E030: ")
    r = run_onika(["explain", "E0300"])
    assert r.returncode == 2 and "did you mean E030?" in r.stderr


def _lexicon_entries(out: str) -> dict:
    """module -> (dimmed, [reasons]) from `onika lexicon` output."""
    entries = {}
    current = None
    for line in out.splitlines()[1:]:
        if not line.startswith("    "):
            current = line[2:].split()[0]
            entries[current] = (line.startswith("x "), [])
        else:
            entries[current][1].append(line.strip())
    return entries


def test_lexicon_dims_conflicting_modules():
    r = run_onika(["lexicon", "move_to"])
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("modules for job 'move_to'")
    entries = _lexicon_entries(r.stdout)
    assert not entries["timer"][0] and not entries["logger"][0]  # can be added
    dimmed, why = entries["robot_mujoco"]
    assert dimmed and any("module 'robot_mujoco' appears twice" in w for w in why)
    dimmed, why = entries["joint_hold"]
    assert dimmed and any("'q_ref' has two writers" in w for w in why)
    dimmed, why = entries["joint_pid"]
    assert dimmed and any("tau" in w for w in why)


def test_lexicon_of_a_file_and_of_a_missing_job(tmp_path):
    r = run_onika(["lexicon", ROOT / "examples" / "jobs" / "hold.job.yaml"])
    assert r.returncode == 0 and "x joint_traj" in r.stdout  # q_ref would get two writers
    # the hold job has a task named 'timer': the timer module conflicts by name and by module
    dimmed, why = _lexicon_entries(r.stdout)["timer"]
    assert dimmed and "dimmed: two tasks are named 'timer'" in why
    assert any(w.startswith("dimmed: module 'timer' appears twice") for w in why)
    r = run_onika(["lexicon", "no_such_job"], cwd=tmp_path)
    assert r.returncode == 1 and "error[E010]: no job named 'no_such_job'" in r.stderr


def _module(name: str) -> str:
    return (f"kind: module\nname: {name}\nsummary: s\ntiming: periodic\nfrequency: 10\n"
            "ports: [{var: done, type: bool, mode: out-var}]\n")


def test_onika_path_finds_and_ambiguity_is_reported(tmp_path):
    (tmp_path / "lib1").mkdir()
    (tmp_path / "lib2" / "deep").mkdir(parents=True)
    (tmp_path / "app").mkdir()
    _write(tmp_path / "lib1", "remote.module.yaml", _module("remote"))
    job = _write(tmp_path / "app", "j.job.yaml",
                 "kind: job\nname: j\ntasks: [{task: r, module: remote}]\npost: {until: done, timeout: 1}\n")
    r = run_onika(["check", job], cwd=tmp_path / "app")
    assert r.returncode == 1 and "no module named 'remote'" in r.stderr and "(library)" in r.stderr
    r = run_onika(["check", job], cwd=tmp_path / "app", env_extra={"ONIKA_PATH": str(tmp_path / "lib1")})
    assert r.returncode == 0, r.stderr
    _write(tmp_path / "lib2" / "deep", "remote.module.yaml", _module("remote"))
    r = run_onika(["check", job], cwd=tmp_path / "app",
                  env_extra={"ONIKA_PATH": f"{tmp_path / 'lib1'}:{tmp_path / 'lib2'}"})
    assert r.returncode == 1
    assert "error[E011]: module name 'remote' is ambiguous: 2 files define it" in r.stderr
    assert re.search(r"note: defined here", r.stderr)


def test_folders_are_expanded(tmp_path):
    r = run_onika(["check", ROOT / "examples"], cwd=tmp_path)
    n = sum(1 for p in (ROOT / "examples").rglob("*.yaml") if p.name.endswith((".job.yaml", ".app.yaml", ".types.yaml")))
    assert r.returncode == 0 and f"{n} documents checked" in r.stderr
    r = run_onika(["check", tmp_path], cwd=tmp_path)
    assert r.returncode == 2 and "no Onika documents" in r.stderr


def test_an_internal_bug_is_reported_without_a_traceback(monkeypatch, capsys):
    from onika import check
    from onika.cli import main

    def boom(self, path):
        raise KeyError("planted")

    monkeypatch.setattr(check.Workspace, "check_file", boom)
    monkeypatch.delenv("ONIKA_DEBUG", raising=False)
    assert main(["check", str(ROOT / "examples")]) == 3
    err = capsys.readouterr().err
    assert "onika: internal error: KeyError: 'planted'" in err and "This is a bug in Onika" in err
    assert "Traceback" not in err
