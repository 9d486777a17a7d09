"""`onika ctl SOCKET METHOD ARGS...`: the words of a command, one request,
the JSON reply on standard output, exit 0 (a result) or 1 (an error, no
connection), against the endpoint of endpoint.py on a real Unix socket."""

from __future__ import annotations

import json
import os
import tempfile

import pytest

from conftest import run_onika
from endpoint import Endpoint
from onika.console import UsageError, parse_command, parse_value


@pytest.fixture
def ep():
    e = Endpoint()
    yield e
    e.close()


# --- the words of a command (no socket) ------------------------------------------

@pytest.mark.parametrize("words,method,params", [
    ("status", "status", {}),
    ("set pid.kp 50", "set", {"target": "pid.kp", "value": 50}),
    ("set pid.kp 2.5", "set", {"target": "pid.kp", "value": 2.5}),
    ("set pid.kp -5", "set", {"target": "pid.kp", "value": -5}),
    ("set pid.kp 1 2 3", "set", {"target": "pid.kp", "value": [1, 2, 3]}),
    ("set pid.kp=1,2.5,3", "set", {"target": "pid.kp", "value": [1, 2.5, 3]}),
    ("set pid.kp [400,400,400]", "set", {"target": "pid.kp", "value": [400, 400, 400]}),
    ("set robot.gravity true", "set", {"target": "robot.gravity", "value": True}),
    ("set target=pid.kp value=50", "set", {"target": "pid.kp", "value": 50}),
    ("set left/pid.kp 50", "set", {"target": "left/pid.kp", "value": 50}),
    ("off logger", "off", {"task": "logger"}),
    ("on logger", "on", {"task": "logger"}),
    ("clear fault", "clear", {"task": "fault"}),
    ("clear task=fault", "clear", {"task": "fault"}),
    ("read q q_err", "read", {"vars": ["q", "q_err"]}),
    ("read q,q_err", "read", {"vars": ["q", "q_err"]}),
    ('read vars=["q"]', "read", {"vars": ["q"]}),
    ("subscribe q rate=50", "subscribe", {"vars": ["q"], "rate": 50}),
    ("unsubscribe 3", "unsubscribe", {"subscription": 3}),
    ("step", "step", {}),
    ("step 10", "step", {"n": 10}),
    ("step n=10", "step", {"n": 10}),
    ("pause", "pause", {}),
    ("describe", "describe", {}),
    ("custom a=1 b=x c=[1,2] d=null", "custom", {"a": 1, "b": "x", "c": [1, 2], "d": None}),
])
def test_words_to_a_request(words, method, params):
    assert parse_command(words.split()) == (method, params)


@pytest.mark.parametrize("words,message", [
    ("set", "set needs a modifier and a value"),
    ("set pid.kp", "set needs a modifier and a value"),
    ("set pid.kp 1 value=2", "a value both as value= and as"),
    ("off", "off needs a task"),
    ("off a b", "off takes one task"),
    ("read", "read needs one variable or more"),
    ("step ten", "is not a whole number"),
    ("step 1.5", "is not a whole number"),
    ("unsubscribe", "needs the subscription's number"),
    ("status now", "status takes no words other than key=value"),
])
def test_words_that_make_no_request(words, message):
    with pytest.raises(UsageError, match=message):
        parse_command(words.split())


def test_values_are_json_when_they_parse():
    assert parse_value("50") == 50 and parse_value("true") is True and parse_value('"x"') == "x"
    assert parse_value("pid") == "pid" and parse_value("1,2") == [1, 2] and parse_value("a,b") == "a,b"
    assert parse_value("NaN") == "NaN" and parse_value("Infinity") == "Infinity"   # never a non-finite number


# --- the command ----------------------------------------------------------------

def _ctl(ep, *args, **kw):
    return run_onika(["ctl", ep.path, *args], **kw)


def test_status_prints_the_result_as_json(ep):
    r = _ctl(ep, "status")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["subsystems"][0]["job"] == "move_to"
    assert r.stdout.count("\n") == 1 and r.stderr == ""


def test_the_shortcuts_send_the_protocols_params(ep):
    for args, method, params in [
        (["set", "pid.kp", "50"], "set", {"target": "pid.kp", "value": 50}),
        (["set", "pid.kd", "1", "2", "3"], "set", {"target": "pid.kd", "value": [1, 2, 3]}),
        (["off", "logger"], "off", {"task": "logger"}),
        (["clear", "fault"], "clear", {"task": "fault"}),
        (["read", "q", "q_err"], "read", {"vars": ["q", "q_err"]}),
        (["step", "10"], "step", {"n": 10}),
    ]:
        r = _ctl(ep, *args)
        assert r.returncode == 0, (args, r.stdout, r.stderr)
        assert ep.received[-1]["method"] == method and ep.received[-1]["params"] == params
        reply = json.loads(r.stdout)
        assert reply.get("command", method) == method
    assert json.loads(_ctl(ep, "read", "q").stdout)["values"] == {"q": [0.1, 0.2, 0.3]}


def test_an_error_reply_is_printed_and_exits_1(ep):
    r = _ctl(ep, "off", "robot")
    assert r.returncode == 1
    err = json.loads(r.stdout)
    assert err["code"] == -32001 and err["data"]["status"] == "refused" and "critical" in err["data"]["why"]
    r = _ctl(ep, "on", "pdi")
    assert r.returncode == 1 and json.loads(r.stdout)["data"]["valid"][:3] == ["robot", "traj", "pid"]
    r = _ctl(ep, "frobnicate")
    assert r.returncode == 1 and json.loads(r.stdout)["code"] == -32601
    r = _ctl(ep, "set", "robot.hold_kp", "-5")   # a negative number is a value, not an option
    assert r.returncode == 1 and "outside [0, 100000]" in json.loads(r.stdout)["message"]
    assert ep.received[-1]["params"] == {"target": "robot.hold_kp", "value": -5}


def test_a_usage_error_exits_2_and_sends_nothing(ep):
    r = _ctl(ep, "set", "pid.kp")
    assert r.returncode == 2 and "usage: set TASK.MODIFIER VALUE" in r.stderr and r.stdout == ""
    r = _ctl(ep, "watch", "q")
    assert r.returncode == 2 and "onika attach" in r.stderr
    assert ep.received == []


def test_no_connection_says_where_and_what_to_do():
    d = tempfile.mkdtemp(prefix="onk-ctl-")
    r = run_onika(["ctl", os.path.join(d, "tour.sock"), "status"])
    assert r.returncode == 1 and r.stdout == ""
    assert "tour.sock" in r.stderr and "--serve" in r.stderr and "Traceback" not in r.stderr
    prog = os.path.join(d, "tour")
    open(prog, "w").close()
    r = run_onika(["ctl", prog, "status"], env_extra={"XDG_RUNTIME_DIR": d})
    assert r.returncode == 1 and f"{prog}.sock" in r.stderr and "start the program with --serve" in r.stderr
    r = run_onika(["ctl", "tcp:127.0.0.1:1", "status"])
    assert r.returncode == 1 and "tcp:127.0.0.1:1" in r.stderr and "nothing listens" in r.stderr
    r = run_onika(["ctl", "tcp:nohost", "status"])
    assert r.returncode == 2 and "tcp:HOST:PORT" in r.stderr


def test_a_program_finds_its_socket(ep):
    prog = os.path.join(ep.dir, "tour")   # the endpoint's socket is tour.sock next to it
    open(prog, "w").close()
    r = run_onika(["ctl", prog, "status"])
    assert r.returncode == 0 and json.loads(r.stdout)["application"] == "tour"


def test_subscribe_prints_the_reply_then_samples(ep):
    r = _ctl(ep, "subscribe", "q", "q_err", "rate=100", "--samples", "3")
    assert r.returncode == 0, r.stderr
    lines = [json.loads(x) for x in r.stdout.splitlines()]
    assert lines[0] == {"subscription": 1, "rate": 100.0}
    assert len(lines) == 4 and all(set(x["values"]) == {"q", "q_err"} for x in lines[1:])
    assert [x["cycle"] for x in lines[1:]] == sorted(x["cycle"] for x in lines[1:])
    assert ep.received[-1]["method"] == "unsubscribe"


def test_the_token(ep, tmp_path):
    ep.token = "s3cret"
    (tmp_path / "token").write_text("s3cret\n")
    r = _ctl(ep, "status")
    assert r.returncode == 1 and json.loads(r.stdout)["code"] == -32002
    r = run_onika(["ctl", "--token", tmp_path / "token", ep.path, "status"])
    assert r.returncode == 0, r.stdout + r.stderr
    r = _ctl(ep, "read", "q", "--token", str(tmp_path / "token"))   # ctl's options may follow the method
    assert r.returncode == 0 and ep.received[-1]["params"] == {"vars": ["q"], "token": "s3cret"}
    r = run_onika(["ctl", "--token", tmp_path / "missing", ep.path, "status"])
    assert r.returncode == 2 and "token file" in r.stderr
