"""Const ordering (seed 3.4): the computed init order, and cycles."""

from __future__ import annotations

from onika.check import Workspace

MOD = """kind: module
name: {name}
summary: test
timing: periodic
frequency: 100
ports:
{ports}
"""


def _module(tmp, name, *ports):
    body = "\n".join(f"  - {{var: {v}, type: {t}, mode: {m}{', shape: ' + s if s else ''}}}"
                     for v, t, m, s in ports)
    (tmp / f"{name}.module.yaml").write_text(MOD.format(name=name, ports=body))


def _job(tmp, tasks, until="done"):
    lines = "\n".join(f"  - {{task: {t}, module: {m}}}" for t, m in tasks)
    f = tmp / "j.job.yaml"
    f.write_text(f"kind: job\nname: j\ntasks:\n{lines}\npost: {{until: {until}, timeout: 1}}\n")
    return f


def _check(tmp, f, monkeypatch):
    monkeypatch.chdir(tmp)
    ws = Workspace([f], env={})
    return ws, ws.check_file(f)


def test_chain_of_consts_orders_against_declaration(tmp_path, monkeypatch):
    # c reads b's const, b reads a's const; they are listed c, b, a
    _module(tmp_path, "ma", ("x", "int32", "out-const", None), ("done", "bool", "out-var", None))
    _module(tmp_path, "mb", ("x", "int32", "in-const", None), ("y", "double", "out-both", None))
    _module(tmp_path, "mc", ("y", "double", "in-both", None))
    f = _job(tmp_path, [("c", "mc"), ("b", "mb"), ("a", "ma")])
    ws, job = _check(tmp_path, f, monkeypatch)
    assert job is not None, [d.message for d in ws.rep.items]
    assert job.init_order == ("a", "b", "c")


def test_symbolic_length_orders_the_length_provider_first(tmp_path, monkeypatch):
    # 'user' never reads N, but its port is sized by N: N's writer goes first
    _module(tmp_path, "mn", ("N", "int32", "out-const", None), ("v", "double", "out-var", "N"))
    _module(tmp_path, "mu", ("v", "double", "in-var", "N"), ("done", "bool", "out-var", None))
    f = _job(tmp_path, [("user", "mu"), ("robot", "mn")])
    ws, job = _check(tmp_path, f, monkeypatch)
    assert job is not None, [d.message for d in ws.rep.items]
    assert job.init_order == ("robot", "user")


def test_independent_tasks_keep_declaration_order(tmp_path, monkeypatch):
    _module(tmp_path, "m1", ("done", "bool", "out-var", None))
    _module(tmp_path, "m2", ("other", "bool", "out-var", None))
    f = _job(tmp_path, [("z", "m2"), ("a", "m1")])
    ws, job = _check(tmp_path, f, monkeypatch)
    assert job.init_order == ("z", "a")


def test_cycle_is_printed(tmp_path, monkeypatch):
    _module(tmp_path, "mp", ("x", "int32", "out-const", None), ("y", "int32", "in-const", None),
            ("done", "bool", "out-var", None))
    _module(tmp_path, "mq", ("y", "int32", "out-const", None), ("z", "int32", "in-const", None))
    _module(tmp_path, "mr", ("z", "int32", "out-const", None), ("x", "int32", "in-const", None))
    f = _job(tmp_path, [("p", "mp"), ("q", "mq"), ("r", "mr")])
    ws, job = _check(tmp_path, f, monkeypatch)
    assert job is None
    (d,) = [d for d in ws.rep.items if d.severity == "error"]
    assert d.code == "E042"
    assert "p -> r -> q -> p" in d.message or "p -> q -> r -> p" in d.message
    # one note per dependency in the cycle, each naming the variable
    assert len(d.notes) == 3 and all("reads" in n.message for n in d.notes)
    assert (d.pos.line, d.pos.col) == (4, 12)
