"""End to end: build the example applications with `onika build`, run the
programs against MuJoCo 2.2, and check what they did.

Tolerances: each move_to ends (its trajectory done) with every joint within
MOVE_TOL of its goal; the application ends at home within HOME_TOL.
"""

from __future__ import annotations

import csv
import json
import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

MOVE_TOL = 0.02   # rad, at the end of each move_to
HOME_TOL = 0.01   # rad, at the end of the application
GOALS = [(0.6, -0.4, 0.9), (-0.5, 0.3, -0.6), (0.3, 0.8, 0.2)]  # examples/apps/tour.app.yaml
TOUR = ["start", "move_to", "hold", "move_to", "hold", "move_to", "home", "done"]
TRANSITION = re.compile(r"^\[t=(\d+\.\d+) s, cycle (\d+)\] (\w+): (\w+) -> (\w+)$")


@pytest.fixture(scope="session")
def tour_exe(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("tour")
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", out], timeout=300)
    assert r.returncode == 0, r.stderr
    exe = out / "tour"
    assert exe.is_file()
    return exe


def run(exe: Path, *args, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=120)


def transitions(stdout: str) -> list[tuple[float, int, str, str]]:
    out = []
    for line in stdout.splitlines():
        m = TRANSITION.match(line)
        if m:
            out.append((float(m.group(1)), int(m.group(2)), m.group(4), m.group(5)))
    return out


def jobs_run(trs) -> list[str]:
    return [trs[0][2]] + [b for _, _, _, b in trs]


def log_rows(path: Path) -> dict[int, dict[str, float]]:
    """The run log's rows by cycle, each value under its variable and element
    index ("q[0]", whatever its joint is named in the CSV), as the metadata
    file says; the job columns are left out."""
    meta = json.loads(Path(f"{path}.json").read_text())
    key = {c["name"]: c["name"] if c.get("element") is None or "variable" not in c else f"{c['variable']}[{c['element']}]"
           for c in meta["columns"]}
    with open(path, newline="") as f:
        return {int(r["cycle"]): {key[k]: float(v) for k, v in r.items() if not k.startswith("job[")}
                for r in csv.DictReader(f)}


def final_errors(trs, rows) -> list[float]:
    """Largest joint error against the goal when each move_to ended."""
    errs = []
    ends = [c for _, c, a, b in trs if a == "move_to"]
    for cycle, goal in zip(ends, GOALS):
        row = rows[cycle]
        errs.append(max(abs(row[f"q[{j}]"] - g) for j, g in enumerate(goal)))
    return errs


@pytest.mark.parametrize("mode", ["dynamic", "static"])
def test_tour_runs_its_jobs_in_order_and_reaches_each_goal(tour_exe, tmp_path, mode):
    r = run(tour_exe, "--mode", mode, "--log", tmp_path / "log.csv", "--log-vars", "q", "--report", "q", cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    trs = transitions(r.stdout)
    assert jobs_run(trs) == TOUR
    assert "onika: tour: application complete" in r.stdout
    rows = log_rows(tmp_path / "log.csv")
    errs = final_errors(trs, rows)
    assert len(errs) == 3 and max(errs) < MOVE_TOL, errs
    last = rows[max(rows)]
    assert max(abs(last[f"q[{j}]"]) for j in range(3)) < HOME_TOL
    # the move lasts its duration (1.5 s in move_to) in simulated time
    t0, t1 = trs[0][0], trs[1][0]
    assert t1 - t0 == pytest.approx(1.5, abs=0.01)


def test_no_cycle_is_lost_through_a_dynamic_switch(tour_exe, tmp_path):
    r = run(tour_exe, "--mode", "dynamic", "--stats", cwd=tmp_path)
    assert r.returncode == 0
    stats = dict(re.findall(r"onika: stats: (?:task|subsystem) (\S+): (\d+)", r.stdout))
    ticks = int(stats["arm"])
    switches = len(transitions(r.stdout)) - 2  # not start, not done
    assert switches == 5
    # the robot interface and the controller are in every job: they cycle on every tick, switches included
    assert int(stats["robot"]) == ticks
    assert int(stats["ctl"]) == ticks and int(stats["watch"]) == ticks


def test_static_switches_take_a_reconfiguration_tick_where_only_critical_tasks_run(tour_exe, tmp_path):
    r = run(tour_exe, "--mode", "static", "--stats", cwd=tmp_path)
    assert r.returncode == 0
    stats = dict(re.findall(r"onika: stats: (?:task|subsystem) (\S+): (\d+)", r.stdout))
    ticks, switches = int(stats["arm"]), 5
    assert int(stats["robot"]) == ticks            # critical: holds the arm through every switch
    assert int(stats["ctl"]) == ticks - switches   # not critical: one tick lost at each switch


def test_set_changes_a_modifier_at_run_time(tour_exe, tmp_path):
    r = run(tour_exe, "--set", "traj.duration=0.5", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    trs = transitions(r.stdout)
    # the move's time is up at 0.5 s (1.5 s without --set); it ends once the arm is there too (q_err < 0.001)
    assert trs[1][2:] == ("move_to", "hold") and 0.5 <= trs[1][0] < 0.6


@pytest.mark.parametrize("args,message", [
    (["--set", "ctl.kx=1"], "task 'ctl' has no modifier 'kx'"),
    (["--set", "traj.duration=-3"], "traj.duration"),
    (["--set", "nobody.kp=1"], "nobody"),
    (["--report", "nope"], "unknown state variable 'nope'"),
    (["--mode", "sideways"], "--mode must be"),
])
def test_bad_options_are_refused_before_anything_moves(tour_exe, tmp_path, args, message):
    r = run(tour_exe, *args, cwd=tmp_path)
    assert r.returncode == 2
    assert message in r.stderr
    assert "start -> move_to" not in r.stdout


def test_help(tour_exe, tmp_path):
    r = run(tour_exe, "--help", cwd=tmp_path)
    assert r.returncode == 0 and "--mode static|dynamic" in r.stdout and "exit codes" in r.stdout


def test_realtime_prints_lateness_statistics(tour_exe, tmp_path):
    r = run(tour_exe, "--realtime", "--duration", "0.3", cwd=tmp_path)
    assert r.returncode == 5  # the duration elapsed before the application completed
    assert re.search(r"onika: realtime: \d+ ticks, \d+ overruns, lateness mean [\d.]+ us, p99 [>\d]+ us, max", r.stderr)


def test_nested_application_runs_the_inner_jobs_with_the_outer_objects(tmp_path):
    r = run_onika(["run", ROOT / "examples" / "apps" / "patrol.app.yaml", "-o", tmp_path / "b", "--",
                   "--report", "q"], cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert jobs_run(transitions(r.stdout)) == ["start", "move_to", "hold", "move_to", "hold", "home", "done"]


def test_building_an_incomplete_application_is_refused_with_its_gaps(tmp_path):
    r = run_onika(["build", ROOT / "examples" / "apps" / "visit.app.yaml", "-o", tmp_path / "b"], cwd=tmp_path)
    assert r.returncode == 1
    assert "error[E080]: application 'visit' is incomplete (1 gap), so it cannot be built" in r.stderr
    assert "note: gap: 'move_to' needs a 'joint_position' object after it" in r.stderr
    assert not (tmp_path / "b").exists()


def test_build_writes_sources_and_executable(tour_exe):
    out = tour_exe.parent
    assert (out / "tour.c").is_file()
    assert sorted(p.name for p in (out / "include").iterdir()) == [
        f"{m}.ports.h" for m in ("joint_ctpd", "joint_hold", "joint_home", "joint_supervisor", "joint_traj", "logger",
                                       "robot_mujoco", "timer")]


def test_three_levels_of_nesting_run_their_jobs_in_order_with_the_outer_objects(tmp_path):
    apps = Path(__file__).parent / "apps"
    r = run_onika(["run", apps / "nest_outer.app.yaml", "-o", tmp_path / "b", "--", "--log", tmp_path / "l.csv",
                   "--log-vars", "q"], cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    trs = transitions(r.stdout)
    assert jobs_run(trs) == ["start",
                             "move_to", "hold",            # nest_middle > nest_inner, goal of the first object
                             "home",                       # nest_middle
                             "move_to", "hold",            # nest_middle > nest_inner, the same goal (the gap filled again)
                             "move_to", "hold",            # nest_inner, goal of the second object
                             "home", "done"]
    rows = log_rows(tmp_path / "l.csv")
    ends = [c for _, c, a, b in trs if a == "move_to"]
    goals = [(0.4, -0.3, 0.5), (0.4, -0.3, 0.5), (-0.2, 0.2, -0.2)]
    for cycle, goal in zip(ends, goals):
        assert max(abs(rows[cycle][f"q[{j}]"] - g) for j, g in enumerate(goal)) < MOVE_TOL


def test_checked_nesting_reports_the_inner_gaps_as_the_outer_requirement():
    from onika.check import Workspace
    apps = Path(__file__).parent / "apps"
    ws = Workspace([apps], env={}, cwd=ROOT)
    middle = ws.app("nest_middle", None, ())
    assert [g.type for g in middle.gaps] == ["joint_position", "joint_position"]
    outer = ws.app("nest_outer", None, ())
    assert outer.complete
