"""`onika plot`: the default figure of the tour's run log, checked through
matplotlib's objects (labels, units, lines), its warnings, the overlay of
two runs, and what bad input says.

The tour as it was before issue 18, on joint_pid (tests/plot/apps/pid_tour:
the example jobs now use joint_ctpd and a supervisor that fails a chattering
run), is built once; three runs of it: the normal one, one whose
derivative gain makes every joint's torque chatter (--set pid.kd=40: a 500 Hz
PD loop needs kd * dt / I < 2, see modules/joint_pid/joint_pid.module.yaml), and the
normal one again under another name for the overlay.
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

pytest.importorskip("matplotlib")
from onika.plot import PlotError, plot, split_arguments  # noqa: E402


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("plot")
    r = run_onika(["build", Path(__file__).parent / "apps" / "pid_tour.app.yaml", "-o", out / "tour"], timeout=600)
    assert r.returncode == 0, r.stderr
    exe = out / "tour" / "pid_tour"
    runs = {"normal": [], "chatter": ["--set", "pid.kd=40"], "qd_only": ["--log-vars", "qd,traj_done"]}
    paths = {}
    for name, extra in runs.items():
        p = subprocess.run([str(exe), "--log", f"{name}.csv", *extra], cwd=out, capture_output=True, text=True,
                           timeout=60)
        assert p.returncode == 0, p.stderr   # the chattering run still says "application complete"
        paths[name] = out / f"{name}.csv"
    return paths


def meta(path: Path) -> dict:
    return json.loads(Path(str(path) + ".json").read_text())


def axes_by_ylabel(fig) -> dict:
    return {ax.get_ylabel(): ax for ax in fig.axes}


def transition_xs(ax) -> list:
    return sorted(line.get_xdata()[0] for line in ax.lines if line.get_gid() == "transition")


def test_default_figure_has_the_panels_labels_units_and_transitions(logs, tmp_path):
    fig, warnings = plot([logs["normal"]], out=tmp_path / "tour.png")
    assert (tmp_path / "tour.png").stat().st_size > 10_000
    m = meta(logs["normal"])
    by = axes_by_ylabel(fig)
    joints = ("yaw", "shoulder", "elbow")
    for j in joints:  # one row a joint: q against q_ref in rad, tau in N·m with the limit
        q, tau = by[f"{j}\nq [rad]"], by[f"{j}\ntau [N·m]"]
        assert {line.get_label() for line in q.lines if line.get_gid() is None} == {f"q[{j}]", f"q_ref[{j}]"}
        assert f"tau[{j}]" in {line.get_label() for line in tau.lines}
        limit = [line for line in tau.lines if line.get_gid() == "limit"]
        effort = {"yaw": 20, "shoulder": 30, "elbow": 15}[j]   # the URDF effort, below pid.tau_max 50
        assert sorted(line.get_ydata()[0] for line in limit) == [-effort, effort]
        assert limit[0].get_label().startswith(f"limit ±{effort} N·m")
    # where the limits come from: the column's title
    assert by["yaw\ntau [N·m]"].get_title() == "joint torque tau, and its limit (URDF effort < pid.tau_max 50)"
    err = by["tracking error\nq_err [rad]"]
    assert [line.get_label() for line in err.lines if line.get_gid() is None] == ["q_err"]
    assert err.get_xlabel() == "time [s]"
    # a line at every job transition (but the service subsystems'), on every panel
    times = sorted(t["time"] for t in m["transitions"])
    assert len(times) == 7
    for ax in fig.axes:
        assert transition_xs(ax) == pytest.approx(times)
    # the jobs named at the top: the steps of the application, in order
    top = by["yaw\nq [rad]"]
    names = [t.get_text() for t in top.texts if t.get_gid() == "transition-label"]
    assert names == ["pid_move_to", "pid_hold", "pid_move_to", "pid_hold", "pid_move_to", "pid_home"] == m["subsystems"][0]["steps"]
    # the measured line is the log's column
    rows = list(csv.DictReader(open(logs["normal"])))
    q_yaw = next(line for line in top.lines if line.get_label() == "q[yaw]")
    assert q_yaw.get_ydata()[-1] == pytest.approx(float(rows[-1]["q[yaw]"]))
    assert len(q_yaw.get_xdata()) == len(rows)


def test_the_normal_run_has_no_warning_and_the_command_writes_the_figure(logs, tmp_path):
    _, warnings = plot([logs["normal"]])
    assert warnings == []
    r = run_onika(["plot", logs["normal"], "-o", tmp_path / "tour.svg"])
    assert r.returncode == 0, r.stderr
    assert "warning" not in r.stderr and (tmp_path / "tour.svg").read_text().startswith("<?xml")


def test_chatter_is_warned_about(logs, tmp_path):
    # the torque really changes sign on most ticks of every move_to (checked here on the log itself)
    rows = list(csv.DictReader(open(logs["chatter"])))
    move = [float(r["tau[elbow]"]) for r in rows if r["job[arm]"] == "pid_move_to"][:751]
    flips = sum(1 for a, b in zip(move, move[1:]) if a * b < 0)
    assert flips > 0.9 * (len(move) - 1)
    _, warnings = plot([logs["chatter"]])
    chatter = [w for w in warnings if w.kind == "chatter"]
    assert {w.column for w in chatter} == {"tau[yaw]", "tau[shoulder]", "tau[elbow]"}
    assert {w.job for w in chatter} == {"pid_move_to", "pid_hold", "pid_home"}
    first = next(w for w in chatter if w.column == "tau[elbow]")
    assert first.start == 0 and first.end == 1.5
    assert "changes sign" in first.text and "job pid_move_to" in first.text
    # it saturates too: the robot clamps to the URDF effort (15 N·m at the elbow)
    assert any(w.kind == "saturation" and w.column == "tau[elbow]" and "±15 N·m" in w.text for w in warnings)
    r = run_onika(["plot", logs["chatter"], "-o", tmp_path / "c.png"])
    assert r.returncode == 0
    lines = [line for line in r.stderr.splitlines() if line.startswith("onika: plot: warning: ")]
    assert len(lines) == len(warnings) and any("chatter: tau[elbow]" in line for line in lines)


def test_two_runs_overlaid_with_a_legend_naming_each(logs, tmp_path):
    other = tmp_path / "again.csv"
    shutil.copy(logs["normal"], other)
    shutil.copy(str(logs["normal"]) + ".json", str(other) + ".json")
    fig, _ = plot([logs["normal"], logs["chatter"]], out=tmp_path / "both.png")
    q = axes_by_ylabel(fig)["elbow\nq [rad]"]
    labels = {line.get_label() for line in q.lines if line.get_gid() is None}
    assert {"q[elbow] (normal.csv (pid.kd=4))", "q[elbow] (chatter.csv (pid.kd=40))"} <= labels
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["normal.csv (pid.kd=4)", "chatter.csv (pid.kd=40)"]
    # the same transitions are drawn once
    assert transition_xs(q) == pytest.approx(sorted(t["time"] for t in meta(logs["normal"])["transitions"]))
    fig, _ = plot([logs["normal"], other])
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["normal.csv", "again.csv"]


def test_chosen_variables(logs):
    fig, _ = plot([logs["normal"]], ["qd", "tau[yaw]"])
    assert [ax.get_ylabel() for ax in fig.axes] == ["qd [rad/s]", "tau[yaw] [N·m]"]
    assert [line.get_label() for line in fig.axes[0].lines if line.get_gid() is None] == \
        ["qd[yaw]", "qd[shoulder]", "qd[elbow]"]


@pytest.mark.parametrize("case", ["missing", "no_meta", "unknown_var", "bad_format", "not_csv"])
def test_bad_input_is_said_in_one_line_with_exit_2(logs, tmp_path, case):
    bare = tmp_path / "bare.csv"
    shutil.copy(logs["normal"], bare)
    junk = tmp_path / "junk.csv"
    junk.write_text("a,b\n1,2\n")
    Path(str(junk) + ".json").write_text("{not json")
    args, says = {
        "missing": ([tmp_path / "nope.csv"], "no such file"),
        "no_meta": ([bare], "has no metadata file bare.csv.json"),
        "unknown_var": ([logs["normal"], "qq"], "has no variable 'qq'; did you mean q?"),
        "bad_format": ([logs["normal"], "-o", tmp_path / "x.jpg"], ".png, .svg or .pdf"),
        "not_csv": ([junk], "not a run log's metadata"),
    }[case]
    if "-o" not in args:
        args = [*args, "-o", tmp_path / "x.png"]
    r = run_onika(["plot", *args])
    assert r.returncode == 2, r.stderr
    assert says in r.stderr and "Traceback" not in r.stderr
    assert r.stderr.startswith("onika: plot: error: ") and r.stderr.count("\n") == 1
    runs, names = split_arguments([str(a) for a in args[:args.index("-o")]])
    with pytest.raises(PlotError, match=says.replace("?", r"\?").replace(".", r"\.")):
        plot(runs, names, out=args[args.index("-o") + 1])


def test_an_error_growing_at_the_end_of_a_job_is_warned_about(logs, tmp_path):
    """The normal log, with q_err made to rise over the last 10% of the first
    move_to (rows 675 to 750) to 0.01 rad: the only warning."""
    grown = tmp_path / "grown.csv"
    rows = list(csv.reader(open(logs["normal"])))
    i = rows[0].index("q_err")
    for k in range(675, 751):
        rows[1 + k][i] = repr(0.001 + 0.009 * (k - 675) / 75)
    with open(grown, "w", newline="") as f:
        csv.writer(f).writerows(rows)
    shutil.copy(str(logs["normal"]) + ".json", str(grown) + ".json")
    _, warnings = plot([grown])
    assert [(w.kind, w.column, w.job, w.end) for w in warnings] == [("growing error", "q_err", "pid_move_to", 1.5)]
    assert "to 0.01 rad in its last 75 rows" in warnings[0].text


def test_a_log_without_joint_roles_gets_a_panel_per_variable(logs):
    fig, warnings = plot([logs["qd_only"]])
    assert [ax.get_ylabel() for ax in fig.axes] == ["qd [rad/s]", "traj_done"] and warnings == []


def test_a_logger_task_log_is_drawn_over_its_own_time(logs):
    """The logger module's log (home_log.csv, the home job only): the
    transitions outside its rows are left out, and home is named."""
    home = logs["normal"].parent / "home_log.csv"
    fig, warnings = plot([home])
    ax = axes_by_ylabel(fig)["yaw\nq [rad]"]
    lo, hi = ax.get_xlim()
    assert lo == pytest.approx(5.5, abs=0.03) and hi == pytest.approx(7.5)
    assert transition_xs(ax) == pytest.approx([7.5])
    assert [t.get_text() for t in ax.texts if t.get_gid() == "transition-label"] == ["pid_home"]
    assert warnings == []
