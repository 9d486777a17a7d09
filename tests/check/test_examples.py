"""The examples and the module library pass the checker, and the checked
model holds what the back end needs."""

from __future__ import annotations

from fractions import Fraction

from conftest import ROOT, run_onika
from onika.check import Workspace


def _ws():
    return Workspace([ROOT / "examples"], env={}, cwd=ROOT)


def test_examples_and_library_check_clean():
    r = run_onika(["check", "examples", "modules"])
    assert r.returncode == 0, r.stderr
    assert "error[" not in r.stderr and "no errors" in r.stderr
    # the one incomplete example is reported as such, and only it
    assert r.stderr.count("warning[W001]") == 1 and "visit.app.yaml" in r.stderr


def test_move_to_model():
    ws = _ws()
    job = ws.job("move_to", None)
    assert job is not None, [d.message for d in ws.rep.items]
    assert [t.name for t in job.tasks] == ["robot", "traj", "ctl", "watch"]
    assert job.init_order == ("robot", "traj", "ctl", "watch")
    assert job.object_type == "joint_position"
    assert job.object_slots == (("traj", "goal"),)
    assert job.base_tick == Fraction(500)
    assert job.until.var == "traj_done" and job.until.op is None
    ndof = job.var("NDOF")
    assert ndof.writer.task == "robot" and ndof.is_const
    assert sorted(r.task for r in ndof.readers) == ["ctl", "traj", "watch"]
    assert job.var("tau").writer.task == "ctl"
    # every input of every task is connected to the one writer
    for t in job.tasks:
        for port, var in t.ports:
            v = job.var(var)
            assert v is not None and v.type == port.type and v.shape == port.shape


def test_home_goes_to_the_start_pose_and_logs_at_50_hz():
    job = _ws().job("home", None)
    assert job.object_type is None  # a plain action: its goal is the robot's, not an object
    assert job.task("home").module.name == "joint_home"
    assert job.task("log").frequency == 50
    assert job.base_tick == Fraction(500)
    # it ends when the move's time is up and the arm is there
    assert [(t.var, t.op, t.value) for t in job.until.all_terms()] == [("traj_done", None, None),
                                                                        ("q_err", "<", 0.001)]
    assert job.until.rpn == (0, 1, "and")


def test_tour_binds_each_object_to_its_action():
    ws = _ws()
    app = ws.app("tour", None, ())
    assert app is not None and app.complete
    (arm,) = app.subsystems
    seq = [(s.job.name, s.object.value.data if s.object else None) for s in arm.steps]
    assert seq == [("move_to", (0.6, -0.4, 0.9)), ("hold", 0.5), ("move_to", (-0.5, 0.3, -0.6)),
                   ("hold", 0.5), ("move_to", (0.3, 0.8, 0.2)), ("home", None)]
    assert arm.base_tick == Fraction(500)


def test_incomplete_app_is_an_action_requiring_its_gap_type():
    ws = _ws()
    visit = ws.app("visit", None, ())
    assert not visit.complete and visit.gap_types == ("joint_position",)
    patrol = ws.app("patrol", None, ())
    assert patrol.complete
    steps = patrol.subsystems[0].steps
    assert [(s.kind, s.app.name if s.app else s.job.name) for s in steps] == [
        ("app", "visit"), ("app", "visit"), ("job", "home")]
    assert steps[0].object.value.data == (0.5, 0.2, 0.5)
    assert steps[1].object.value.data == (-0.5, -0.2, -0.5)


def test_checked_model_is_frozen():
    import dataclasses
    import pytest
    job = _ws().job("move_to", None)
    with pytest.raises(dataclasses.FrozenInstanceError):
        job.name = "x"
