"""The plan: what the compiler decides before it prints any C."""

from __future__ import annotations

from pathlib import Path

from conftest import ROOT
from onika.check import Workspace
from onika.plan import make_plan

HERE = Path(__file__).parent


def _plan(app_file: Path):
    ws = Workspace([app_file], env={}, cwd=ROOT)
    app = ws.app_at(app_file)
    assert app is not None, [d.message for d in ws.rep.items]
    plan = make_plan(app, ws.shown(app_file), str(ROOT / "build" / app.name), ws.rep)
    assert plan is not None, [d.message for d in ws.rep.items]
    return plan


def _mod(task, name):
    return next(m for m in task.modifiers if m.name == name)


def test_subsystem_settings_override_every_job():
    plan = _plan(HERE / "apps" / "tuned_tour.app.yaml")
    tasks = {t.name: t for t in plan.tasks}
    # ctl is in both jobs, configured alike after the override: one task
    assert [t.name for t in plan.tasks].count("ctl") == 1
    ctl = tasks["ctl"]
    assert _mod(ctl, "omega").default == (25.0,) and _mod(ctl, "omega").origin == "application"
    assert _mod(ctl, "zeta").default == (1.0,) and _mod(ctl, "zeta").origin == "default"
    # traj (move_to's) and home (home's, another module) are both set by the subsystem
    assert _mod(tasks["traj"], "duration").default == (1.0,)
    assert _mod(tasks["home"], "duration").default == (1.0,) and _mod(tasks["home"], "duration").origin == "application"
    assert _mod(tasks["robot"], "model").text == "../../examples/robots/arm3.urdf"


def test_tasks_are_shared_across_jobs_and_init_order_is_global():
    plan = _plan(ROOT / "examples" / "apps" / "tour.app.yaml")
    names = [t.name for t in plan.tasks]
    assert names == ["robot", "traj", "ctl", "watch", "hold", "timer", "home", "log"]
    assert plan.init_order[0] == names.index("robot")  # gives NDOF and the limits: first
    (arm,) = plan.subsystems
    assert arm.tick_ns == 2_000_000 and [t.divisor for t in plan.tasks] == [1, 1, 1, 1, 1, 5, 1, 10]
    assert [j.name for j in arm.jobs] == ["move_to", "hold", "home"]
    assert [(s.job, s.object) for s in arm.steps] == [(0, 0), (1, 1), (0, 2), (1, 3), (0, 4), (2, -1)]
    move_to = arm.jobs[0]
    assert plan.tasks[move_to.post_writer].name == "traj" and plan.vars[move_to.post_var].name == "traj_done"
    assert [(plan.tasks[t].name, plan.tasks[t].modifiers[m].name) for t, m in move_to.sinks] == [("traj", "goal")]
    # symbolic lengths reserve MAX_LENGTH elements and name their length variable
    q = next(v for v in plan.vars if v.name == "q")
    assert q.capacity == 32 and plan.vars[q.len_var].name == "NDOF"
    offsets = [(v.offset, v.offset + v.capacity * {"double": 8, "int32": 4, "bool": 1}[v.type]) for v in plan.vars]
    assert all(a[1] <= b[0] for a, b in zip(offsets, offsets[1:])) and offsets[-1][1] <= plan.table_size


def test_units_of_variables_and_modifiers():
    plan = _plan(ROOT / "examples" / "apps" / "tour.app.yaml")
    units = {v.name: v.unit for v in plan.vars}
    assert units["q"] == "rad" and units["qd"] == "rad/s" and units["tau"] == "N*m"
    assert units["NDOF"] is None and units["traj_done"] is None and units["kin"] is None
    traj = next(t for t in plan.tasks if t.name == "traj")
    assert _mod(traj, "duration").unit == "s"
    assert _mod(traj, "goal").unit == "rad"  # an object modifier: its object type's unit
    log = next(t for t in plan.tasks if t.name == "log")
    assert _mod(log, "file").unit is None


def test_a_variable_whose_writer_gives_no_unit_takes_a_readers():
    # world_mujoco's joints may be hinges (rad) or slides (m), so its ports give no unit;
    # the arms' controllers read them in rad
    plan = _plan(ROOT / "examples" / "apps" / "two_arms.app.yaml")
    units = {v.name: v.unit for v in plan.vars}
    assert units["q_left"] == "rad" and units["qd_right"] == "rad/s" and units["tau_left"] == "N*m"


def test_sources_are_every_document_once_relative_to_the_application():
    import hashlib
    plan = _plan(ROOT / "examples" / "apps" / "tour.app.yaml")
    assert [s.path for s in plan.sources] == [
        "../../modules/core.types.yaml",
        "../../modules/joint_ctpd/joint_ctpd.module.yaml", "../../modules/joint_hold/joint_hold.module.yaml",
        "../../modules/joint_home/joint_home.module.yaml", "../../modules/joint_supervisor/joint_supervisor.module.yaml", "../../modules/joint_traj/joint_traj.module.yaml", "../../modules/logger/logger.module.yaml",
        "../../modules/robot_mujoco/robot_mujoco.module.yaml", "../../modules/timer/timer.module.yaml",
        "../jobs/hold.job.yaml", "../jobs/home.job.yaml", "../jobs/move_to.job.yaml",
        "../robots/arm3.urdf", "tour.app.yaml"]
    apps = ROOT / "examples" / "apps"
    for s in plan.sources:
        assert s.sha256 == hashlib.sha256((apps / s.path).read_bytes()).hexdigest()
    # nested applications are sources too
    patrol = [s.path for s in _plan(apps / "patrol.app.yaml").sources]
    assert "patrol.app.yaml" in patrol and "visit.app.yaml" in patrol
    # a model that a subsystem setting replaces is not part of the program
    reach = [s.path for s in _plan(apps / "reach_arm6.app.yaml").sources]
    assert "../robots/arm6.urdf" in reach and "../robots/arm3.urdf" not in reach


def test_generated_c_is_the_same_in_another_clone(tmp_path, monkeypatch):
    import shutil
    import onika.search
    from onika.emit import program_c
    for d in ("examples", "modules"):
        shutil.copytree(ROOT / d, tmp_path / d, ignore=shutil.ignore_patterns("build"))
    (tmp_path / "onika.yaml").write_text((ROOT / "onika.yaml").read_text())
    texts = []
    for root in (ROOT, tmp_path):
        monkeypatch.setattr(onika.search, "ONIKA_HOME", root)  # the clone's own module library
        app_file = root / "examples" / "apps" / "tour.app.yaml"
        ws = Workspace([app_file], env={}, cwd=root)
        plan = make_plan(ws.app_at(app_file), ws.shown(app_file), str(root / "build" / "tour"), ws.rep)
        texts.append(program_c(plan))
    assert texts[0] == texts[1] and "static const onk_source sources[]" in texts[0]


def test_on_error_policies_and_live_modifiers():
    from onika.emit import program_c
    plan = _plan(HERE / "fixtures" / "on_error" / "waiting.app.yaml")
    (arm,) = plan.subsystems
    assert {j.name: j.on_error for j in arm.jobs} == {"wait_move": "ONK_ON_ERROR_WAIT", "home": "ONK_ON_ERROR_FAIL"}
    tasks = {t.name: t for t in plan.tasks}
    # joint_pid reads its gains in every Cycle; joint_traj reads its duration in On
    assert [(m.name, m.live) for m in tasks["pid"].modifiers] == [
        ("kp", True), ("kd", True), ("ki", True), ("tau_max", True)]
    assert not any(m.live for m in tasks["traj"].modifiers)
    assert _mod(tasks["robot"], "hold_kp").live and not _mod(tasks["robot"], "model").live
    c = program_c(plan)
    assert "#if ONK_ABI_VERSION != 4" in c and ".on_error = ONK_ON_ERROR_WAIT" in c
    kp = next(line for line in c.splitlines() if '.name = "kp"' in line)
    duration = next(line for line in c.splitlines() if '.name = "duration"' in line)
    assert ".live = 1" in kp and ".live" not in duration
