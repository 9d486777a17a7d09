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
