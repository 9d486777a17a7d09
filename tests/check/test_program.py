"""onika check knows the whole program (issue 17): the rules of an
application as one program, on documents written here; the cases of each
code are in cases/, and the agreement with onika build in
tests/build/test_build_errors.py."""

from __future__ import annotations

import shutil
from pathlib import Path

from conftest import ROOT, run_onika

JOB = """kind: job
name: {name}
summary: hold the arm with the robot interface
tasks:
  - task: robot
    module: robot_mujoco
    set: {{model: {model}{extra}}}
  - task: hold
    module: joint_hold
  - task: pid
    module: joint_pid
  - task: timer
    module: timer
    set: {{duration: 0.1}}
post: {{until: timer_done, timeout: 5}}
"""
APP = """kind: application
name: pair
subsystems:
  - name: arm
    icons:
      - job: first
      - job: second
"""


def project(tmp_path: Path, second_model: str, extra: str = "") -> Path:
    shutil.copytree(ROOT / "examples" / "robots", tmp_path / "robots")
    (tmp_path / "jobs").mkdir()
    (tmp_path / "jobs" / "first.job.yaml").write_text(JOB.format(name="first", model="../robots/arm3.urdf", extra=""))
    (tmp_path / "jobs" / "second.job.yaml").write_text(JOB.format(name="second", model=second_model, extra=extra))
    (tmp_path / "pair.app.yaml").write_text(APP)
    (tmp_path / "onika.yaml").write_text("kind: project\nsearch: [jobs]\n")
    return tmp_path / "pair.app.yaml"


def test_two_spellings_of_one_model_are_one_robot(tmp_path):
    app = project(tmp_path, "../robots/./../robots/arm3.urdf")
    r = run_onika(["check", "--explain-transitions", app], cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "E088" not in r.stderr and "N001" not in r.stderr, r.stderr
    assert "first -> second (pair.app.yaml:7): off -; on -; carry on hold, pid, robot, timer" in r.stdout, r.stdout


def test_a_second_configuration_of_the_robot_is_an_error(tmp_path):
    app = project(tmp_path, "../robots/arm3.urdf", ", hold_kp: 300")
    r = run_onika(["check", app], cwd=tmp_path)
    assert r.returncode == 1
    assert ("jobs/second.job.yaml:5:11: error[E088]: critical task 'robot' (module robot_mujoco) is configured one "
            "way in job 'first' and another in job 'second': hold_kp = 200 / 300") in r.stderr, r.stderr
    assert "jobs/first.job.yaml:5:11: note: in job 'first'" in r.stderr
    # and the build, which runs the same rules, makes no program
    b = run_onika(["build", app, "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert b.returncode == 1 and "error[E088]" in b.stderr and not (tmp_path / "out" / "pair").exists()


def test_another_robot_model_is_an_error(tmp_path):
    app = project(tmp_path, "../robots/arm6.urdf")
    r = run_onika(["check", app], cwd=tmp_path)
    assert r.returncode == 1 and "error[E088]" in r.stderr
    assert "model = robots/arm3.urdf / robots/arm6.urdf" in r.stderr, r.stderr


def test_explain_transitions_of_the_tour():
    r = run_onika(["check", "--explain-transitions", ROOT / "examples" / "apps" / "tour.app.yaml"])
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "application tour",
        "  subsystem arm:",
        "    start -> move_to (tour.app.yaml:10): on ctl, robot, traj, watch",
        "    move_to -> hold (tour.app.yaml:12): off traj; on hold, timer; carry on ctl, robot, watch",
        "    hold -> move_to (tour.app.yaml:14): off hold, timer; on traj; carry on ctl, robot, watch",
        "    move_to -> hold (tour.app.yaml:16): off traj; on hold, timer; carry on ctl, robot, watch",
        "    hold -> move_to (tour.app.yaml:18): off hold, timer; on traj; carry on ctl, robot, watch",
        "    move_to -> home (tour.app.yaml:20): off traj; on home, log; carry on ctl, robot, watch",
        "    home -> done: off ctl, home, log, robot, watch",
    ]
    # home's move is a task of its own module (joint_home): no task is split (N001, its case folder), no fault
    assert "note[" not in r.stderr
    assert "error[" not in r.stderr and "warning[" not in r.stderr


def test_explain_transitions_needs_an_application():
    r = run_onika(["check", "--explain-transitions", ROOT / "examples" / "jobs" / "home.job.yaml"])
    assert r.returncode == 2 and "needs an application" in r.stderr


def test_a_const_with_two_writers_is_refused_in_either_mode(tmp_path):
    """E087 is decided at check time: the reconfiguration mode is chosen when
    the program starts (--mode static|dynamic), so the application is refused
    for both, and onika build makes no program."""
    case = ROOT / "tests" / "check" / "cases" / "E087_two_const_writers"
    r = run_onika(["check", case / "c087.app.yaml"], cwd=tmp_path)
    assert r.returncode == 1 and "error[E087]" in r.stderr
    assert "task 'w1' in job 'c087_one' and task 'w2' in job 'c087_two'" in r.stderr
    assert "read at Init by task 'r' in job 'c087_one'" in r.stderr
    b = run_onika(["build", case / "c087.app.yaml", "-o", tmp_path / "out"], cwd=tmp_path, timeout=300)
    assert b.returncode == 1 and "error[E087]" in b.stderr and not (tmp_path / "out" / "c087").exists()
