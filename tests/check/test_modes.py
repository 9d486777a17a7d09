"""The whole 6x6 table of port modes (seed 4.3.2), both ways round.

Task 'first' has a port on state variable v in mode A, task 'second' in
mode B. The connection rules must give:
  two outputs                         -> E030 (single writer)
  in-const or in-both fed by out-var  -> E031 (needs an initial value)
  anything else                       -> no connection error
and where one task gives an initial value that the other reads at Init,
the reader must initialize after the writer, even when listed first.
"""

from __future__ import annotations

import itertools

import pytest

from onika.check import Workspace
from onika.model import GIVES_INITIAL, INPUTS, MODES, NEEDS_INITIAL, OUTPUTS

MODULE = """kind: module
name: {name}
summary: test module
timing: periodic
frequency: 100
ports:
  - {{var: v, type: double, mode: {mode}}}
"""

DONE = """kind: module
name: m_done
summary: gives the post-condition
timing: periodic
frequency: 100
ports:
  - {var: done, type: bool, mode: out-var}
"""

JOB = """kind: job
name: pair
tasks:
  - {task: first, module: m_first}
  - {task: second, module: m_second}
  - {task: end, module: m_done}
post: {until: done, timeout: 1}
"""


def expected(a: str, b: str) -> set:
    if a in OUTPUTS and b in OUTPUTS:
        return {"E030"}
    if a in OUTPUTS and b in INPUTS:
        w, r = a, b
    elif b in OUTPUTS and a in INPUTS:
        w, r = b, a
    else:
        return set()
    return {"E031"} if (r in NEEDS_INITIAL and w == "out-var") else set()


@pytest.mark.parametrize("a,b", list(itertools.product(MODES, MODES)), ids=lambda m: m)
def test_mode_pair(a, b, tmp_path, monkeypatch):
    (tmp_path / "m_first.module.yaml").write_text(MODULE.format(name="m_first", mode=a))
    (tmp_path / "m_second.module.yaml").write_text(MODULE.format(name="m_second", mode=b))
    (tmp_path / "m_done.module.yaml").write_text(DONE)
    job_file = tmp_path / "pair.job.yaml"
    job_file.write_text(JOB)
    monkeypatch.chdir(tmp_path)
    ws = Workspace([job_file], env={})
    job = ws.check_file(job_file)
    codes = {d.code for d in ws.rep.items if d.severity == "error"}
    want = expected(a, b)
    assert codes & {"E030", "E031"} == want, [d.message for d in ws.rep.items]
    if a in INPUTS and b in INPUTS:
        assert codes == {"E033"}  # nobody writes v: an input pair alone is incomplete, not conflicting
        return
    if want:
        assert job is None
        return
    assert codes == set() and job is not None
    # the writer gives an initial value that the reader needs: writer initializes first
    writer, reader = ("first", "second") if a in OUTPUTS else ("second", "first")
    wmode, rmode = (a, b) if a in OUTPUTS else (b, a)
    order = list(job.init_order)
    if wmode in GIVES_INITIAL and rmode in NEEDS_INITIAL:
        assert order.index(writer) < order.index(reader)
    else:
        assert order == ["first", "second", "end"]  # no constraint: declaration order
    var = job.var("v")
    assert var.writer.task == writer and [r.task for r in var.readers] == [reader]
