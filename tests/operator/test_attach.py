"""`onika attach`: the console, driven through a pipe (commands line by
line, each reply printed), its completion candidates (the pure function,
and prompt_toolkit's completer on a Document), its history file."""

from __future__ import annotations

import threading
import time

import pytest
from prompt_toolkit.document import Document

from conftest import run_onika
from endpoint import Endpoint
from onika.client import Client
from onika.console import Completer, Console, complete, format_status, history_path, names_from_describe


@pytest.fixture
def ep():
    e = Endpoint()
    yield e
    e.close()


def _attach(ep, script: str, **kw):
    return run_onika(["attach", ep.path], input_bytes=script, **kw)


def test_commands_from_a_pipe(ep):
    r = _attach(ep, "status\nset pid.kp 50\nset traj.duration 3\noff logger\noff robot\nclear fault\n"
                    "read q q_err\non pdi\nstep 10\n")
    assert r.returncode == 0, r.stderr
    out = r.stdout.splitlines()
    # status as tables
    assert out[0].startswith("tour  dynamic  simulated clock  t=1.234000 s  cycle 617")
    assert any(line.split()[:3] == ["task", "subsystem", "state"] for line in out)
    assert any(line.split()[:3] == ["fault", "arm", "ERROR"] for line in out)
    assert any("WAITING for clear" in line for line in out)
    text = r.stdout
    assert "set pid.kp: done, in arm, at cycle 618" in text
    assert "set traj.duration: deferred (not live: it takes effect at the task's next On)" in text
    assert "off logger: done" in text and "the task is off" in text
    assert "off robot: refused: task robot is critical: it holds the robot" in text
    assert "clear fault: done" in text
    assert "  q = [0.1, 0.2, 0.3] rad\n  q_err = 0.004 rad" in text
    assert "error -32602: no task 'pdi' (valid: robot, traj, pid, fault, logger)" in text
    assert "step: done" in text
    assert [(x["method"], x["params"]) for x in ep.received[1:3]] == [
        ("status", {}), ("set", {"target": "pid.kp", "value": 50})]   # after describe


def test_describe_and_help(ep):
    r = _attach(ep, "describe\nhelp\nhelp set\nhelp nothing\n")
    assert r.returncode == 0
    assert "pid     arm        joint_pid     2 ms              kp*=[400, 400, 400], kd*=[4, 4, 4]" in r.stdout
    assert "variables: q[3] rad, qd[3] rad/s, q_err rad, traj_done" in r.stdout
    assert "watch VAR... [rate=HZ] [samples=N]" in r.stdout
    assert "set TASK.MODIFIER VALUE...    change a modifier" in r.stdout
    assert "no command 'nothing'" in r.stdout


def test_watch_prints_a_row_per_sample_without_a_terminal(ep):
    r = _attach(ep, "watch q q_err rate=100 samples=4\nread q_err\n")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "time cycle q[yaw] q[shoulder] q[elbow] q_err"
    rows = [line.split() for line in lines[1:5]]
    assert all(row[2:] == ["0.1", "0.2", "0.3", "0.004"] for row in rows)
    cycles = [int(row[1]) for row in rows]
    assert cycles == sorted(cycles) and len(set(cycles)) == 4
    assert "q_err = 0.004 rad" in r.stdout          # the next command ran after the watch
    assert [x["method"] for x in ep.received].count("unsubscribe") == 1


def test_an_empty_line_ends_a_watch(ep):
    r = _attach(ep, "watch q rate=20\n\nread q_err\n")
    assert r.returncode == 0 and "q_err = 0.004 rad" in r.stdout
    assert [x["method"] for x in ep.received][-3:] == ["subscribe", "unsubscribe", "read"]


def test_mistakes_are_said_and_the_console_goes_on(ep):
    r = _attach(ep, "set pid.kp\nwatch\nwatch q rate=0\nwatch nope samples=1\nfrobnicate x=1\n'unclosed\n"
                    "subscribe q\n# a comment\n\nstatus\n")
    assert r.returncode == 0
    text = r.stdout
    assert "error: set needs a modifier and a value" in text
    assert "error: watch needs one variable or more" in text
    assert "error: watch: rate is a number of samples a second, above 0" in text
    assert "error -32602: no variable 'nope'" in text
    assert "error -32601: no method 'frobnicate'" in text
    assert "error: No closing quotation" in text
    assert "error: in the console, 'watch VAR... [rate=HZ]' subscribes and shows the samples" in text
    assert "monitor:" in text   # status ran at the end


def test_quit_ends_before_the_rest(ep):
    r = _attach(ep, "quit\nstatus\n")
    assert r.returncode == 0 and r.stdout == ""
    assert [x["method"] for x in ep.received] == ["describe"]


def test_stop_ends_the_console_cleanly(ep):
    r = _attach(ep, "stop\nstatus\n")
    assert r.returncode == 0, r.stderr
    assert "stop: done" in r.stdout and "the program has stopped" in r.stdout


def test_a_program_that_goes_away_ends_the_console_with_1(ep):
    def later():
        time.sleep(1.0)
        ep.close()

    threading.Thread(target=later, daemon=True).start()
    r = _attach(ep, "watch q rate=20 samples=100000\nstatus\n")
    assert r.returncode == 1
    assert "ended" in r.stderr or "closed" in r.stderr


def test_no_connection():
    r = run_onika(["attach", "/nonexistent/dir/tour"], input_bytes="status\n")
    assert r.returncode == 1 and "no such socket or program" in r.stderr and "Traceback" not in r.stderr


# --- completion ---------------------------------------------------------------------

@pytest.fixture
def names(ep):
    with Client(ep.address) as c:
        return names_from_describe(c.describe())


def test_names_from_describe(names):
    assert names.tasks == ("robot", "arm/robot", "traj", "arm/traj", "pid", "arm/pid", "fault", "arm/fault",
                           "logger", "arm/logger")
    assert "pid.kp" in names.modifiers and "arm/pid.kp" in names.modifiers
    assert "pid.kp" in names.live and "traj.duration" not in names.live
    assert names.variables == ("q", "qd", "q_err", "traj_done")
    assert names.elements["q"] == ("yaw", "shoulder", "elbow") and names.units["qd"] == "rad/s"


def test_a_name_two_subsystems_share_is_completed_qualified_only():
    d = {"tasks": [{"name": "pid", "qualified": "left/pid", "subsystem": "left", "modifiers": [{"name": "kp"}]},
                   {"name": "pid", "qualified": "right/pid", "subsystem": "right", "modifiers": [{"name": "kp"}]},
                   {"name": "world", "qualified": "world/world", "subsystem": "world"}]}
    n = names_from_describe(d)
    assert n.tasks == ("left/pid", "right/pid", "world", "world/world")
    assert n.modifiers == ("left/pid.kp", "right/pid.kp")


@pytest.mark.parametrize("line,expected", [
    ("", None),   # every method and console command
    ("st", ["status", "step", "stop"]),
    ("se", ["set"]),
    ("set ", "modifiers"),
    ("set pid.k", ["pid.kp", "pid.kd"]),
    ("set arm/pid.k", ["arm/pid.kp", "arm/pid.kd"]),
    ("set pid.kp ", []),
    ("off ", "tasks"),
    ("off lo", ["logger"]),
    ("clear f", ["fault"]),
    ("off logger ", []),
    ("read ", ["q", "qd", "q_err", "traj_done"]),
    ("read q", ["q", "qd", "q_err"]),
    ("read q ", ["qd", "q_err", "traj_done"]),   # a variable already named is not offered again
    ("watch q_e", ["q_err"]),
    ("help w", ["watch"]),
    ("status ", []),
])
def test_completion_candidates(names, line, expected):
    got = complete(line, names)
    if expected is None:
        assert {"status", "describe", "set", "on", "off", "clear", "read", "watch", "help", "quit"} <= set(got)
    elif expected == "modifiers":
        assert got == list(names.modifiers) and "robot.hold_kp" in got
    elif expected == "tasks":
        assert got == list(names.tasks)
    else:
        assert got == expected


def test_prompt_toolkits_completer(ep):
    with Client(ep.address) as c:
        completer = Completer(Console(c))
        got = list(completer.get_completions(Document("set pid.k"), None))
        assert [x.text for x in got] == ["pid.kp", "pid.kd"]
        assert all(x.start_position == -len("pid.k") for x in got)
        assert [x.display_meta_text for x in got] == ["live", "live"]
        got = list(completer.get_completions(Document("off "), None))
        assert got[0].text == "robot" and got[0].start_position == 0


def test_history_is_in_the_users_state_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    assert history_path() == tmp_path / "state" / "onika" / "history"
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro" / "onika").write_text("a file where the folder would be")
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "ro"))
    monkeypatch.setenv("HOME", str(tmp_path))
    assert history_path() == tmp_path / ".onika_history"


def test_status_table_tolerates_missing_fields():
    text = format_status({"application": "x", "subsystems": [{"name": "a", "done": True}],
                          "tasks": [{"name": "t", "state": "on", "cycle_time": None}]})
    assert "a          -    -     -     done" in text and "t     " in text
    assert format_status({}).startswith("?")   # not even a name: no crash
