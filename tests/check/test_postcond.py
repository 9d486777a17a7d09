"""Reading and checking post-conditions: the grammar (postcond.py) and its
diagnostics, at the place in the 'until' string."""

from __future__ import annotations

import pytest

from conftest import run_onika
from onika.postcond import ParseError, parse, stack_depth

JOB = """kind: job
name: j
tasks:
  - {task: robot, module: robot_mujoco, set: {model: ROBOT}}
  - {task: traj, module: joint_traj}
  - {task: pid, module: joint_pid}
post:
  until: UNTIL
  timeout: 5
"""


def check(tmp_path, until: str):
    robot = (__import__("conftest").ROOT / "examples" / "robots" / "arm3.urdf")
    (tmp_path / "j.job.yaml").write_text(JOB.replace("ROBOT", str(robot)).replace("UNTIL", until))
    return run_onika(["check", "j.job.yaml"], cwd=tmp_path)


@pytest.mark.parametrize("text,rpn", [
    ("done", (0,)),
    ("a and b or c", (0, 1, "and", 2, "or")),
    ("a or b and c", (0, 1, 2, "and", "or")),
    ("not a and b", (0, "not", 1, "and")),
    ("not (a and b)", (0, 1, "and", "not")),
    ("((a))", (0,)),
])
def test_precedence(text, rpn):
    assert parse(text).rpn == rpn


def test_limits():
    with pytest.raises(ParseError, match="at most 16"):
        parse(" and ".join(f"v{i}" for i in range(17)))
    assert stack_depth(parse("a and (b or (c and d))").rpn) == 4


@pytest.mark.parametrize("until,where,what", [
    ('"traj_done and"', "8:24", "at the end, expected"),
    ('"traj_done q_err"', "8:21", "at 'q_err'"),
    ('"q_err < big"', "8:19", "expected a number"),
    ('"(traj_done"', "8:21", "expected )"),
    ('"traj_done & q_err"', "8:21", "at '&'"),
    ('"and traj_done"', "8:11", "at 'and', expected"),
])
def test_unreadable_conditions_say_where(tmp_path, until, where, what):
    r = check(tmp_path, until)
    assert r.returncode == 1 and f"j.job.yaml:{where}: error[E070]" in r.stderr and what in r.stderr, r.stderr


def test_each_term_is_checked_at_its_name(tmp_path):
    r = check(tmp_path, '"traj_done and q_eror < 0.01"')
    assert r.returncode == 1, r.stderr
    assert "j.job.yaml:8:25: error[E071]: post-condition names 'q_eror'" in r.stderr and "did you mean 'q_err'" in r.stderr
    r = check(tmp_path, '"q_err < 0.01 or traj_done < 1"')
    assert "j.job.yaml:8:27: error[E072]: 'traj_done' is a bool; compare it only with == or !=" in r.stderr, r.stderr
    r = check(tmp_path, '"traj_done and q_err < 1e999"')
    assert "j.job.yaml:8:33: error[E070]: post-condition compares with 1e999" in r.stderr, r.stderr
    r = check(tmp_path, '"traj_done and q_err < 0.005"')
    assert r.returncode == 0, r.stderr
