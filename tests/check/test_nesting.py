"""Nested applications at scale (issue 13, item 8): each application is
checked once and its result reused, the nesting is walked without
recursion, and its depth (E120) and expanded size (E121) are bounded.
Before: twenty-two files each using the next one twice took `onika check`
past a minute, the plan of 4096 nested steps took half a minute (it grew
with the square of the steps), and a chain of 315 was an internal
RecursionError. The time bounds below leave a factor of ten or more."""

from __future__ import annotations

import time
from pathlib import Path

from conftest import ROOT, run_onika
from onika.check import Workspace
from onika.plan import make_plan
from onika.rules.apps import MAX_NESTING, MAX_STEPS

ENV = {"ONIKA_PATH": str(ROOT / "examples")}  # the job 'home'


def _apps(folder: Path, n: int, uses: int) -> Path:
    """a0 .. a{n-1}, each of about 100 bytes, each using the next one `uses`
    times; the last one runs the job 'home'. Returns a0's file."""
    folder.mkdir(exist_ok=True)
    for i in range(n):
        icons = f"      - app: a{i + 1}\n" * uses if i < n - 1 else "      - job: home\n"
        (folder / f"a{i}.app.yaml").write_text(f"kind: application\nname: a{i}\nsubsystems:\n"
                                               f"  - name: arm\n    icons:\n{icons}")
    return folder / "a0.app.yaml"


def _check(top: Path) -> Workspace:
    ws = Workspace([top], env=ENV)
    ws.check_file(top)
    return ws


def test_twenty_two_files_doubling_are_checked_at_once_and_refused_past_the_step_limit(tmp_path):
    top = _apps(tmp_path, 22, 2)               # a0 would expand to 2**21 steps
    t0 = time.monotonic()
    ws = _check(top)
    assert time.monotonic() - t0 < 5           # about 0.1 s; it was 75 s
    (d,) = ws.rep.sorted()
    # a4 is the first to pass the limit (a5 expands to 2**16 = 65536 steps, a4 to twice that)
    assert d.code == "E121" and d.pos.file.endswith("a4.app.yaml") and (d.pos.line, d.pos.col) == (6, 14)
    assert d.message.startswith(f"application 'a4' expands to 131072 steps, more than the limit of {MAX_STEPS}: "
                                "a4 -> a5 -> a6 -> ")
    assert [n.message for n in d.notes][:2] == ["'a4' uses 'a5' (65536 steps) here, 2 times in all",
                                                "'a5' uses 'a6' (32768 steps) here, 2 times in all"]
    assert len(d.notes) == 17 and d.notes[-1].pos.file.endswith("a20.app.yaml")
    assert ws.app_at(tmp_path / "a5.app.yaml").size == 65536   # within the limit: valid, and checked once


def test_within_the_step_limit_the_doubling_checks_and_plans_in_linear_time(tmp_path):
    top = _apps(tmp_path, 13, 2)               # 4096 steps
    t0 = time.monotonic()
    ws = Workspace([top], env=ENV)
    app = ws.app_at(top)
    plan = make_plan(app, ws.shown(top), str(tmp_path / "build"), ws.rep)
    assert time.monotonic() - t0 < 5           # about 0.15 s; the plan alone took 33 s
    assert not ws.rep.items and app.size == 4096 and app.depth == 13
    (arm,) = plan.subsystems
    assert len(arm.steps) == 4096 and [j.name for j in arm.jobs] == ["home"]
    assert arm.steps[0].origin == "a12.app.yaml:6 (in " + " > ".join(f"a{i}" for i in range(1, 13)) + ")"
    assert [s.path for s in plan.sources if s.path.endswith(".app.yaml")] == sorted(f"a{i}.app.yaml"
                                                                                     for i in range(13))


def test_a_chain_of_315_is_refused_past_the_depth_limit_not_a_traceback(tmp_path):
    top = _apps(tmp_path, 315, 1)
    ws = _check(top)                           # it raised RecursionError
    (d,) = ws.rep.sorted()
    # a250 is the first with more than 64 levels: a250 -> ... -> a314 are 65 applications
    assert d.code == "E120" and d.pos.file.endswith("a250.app.yaml") and (d.pos.line, d.pos.col) == (6, 14)
    assert d.message == (f"applications are nested 65 deep here, more than the limit of {MAX_NESTING}: "
                         "a250 -> a251 -> a252 -> ... (59 more) -> a312 -> a313 -> a314")
    assert [(Path(n.pos.file).name, n.pos.line, n.pos.col, n.message) for n in d.notes] == \
        [(f"a{i}.app.yaml", 6, 14, f"'a{i}' uses 'a{i + 1}' here") for i in range(251, 314)]
    r = run_onika(["check", top], env_extra=ENV)
    assert r.returncode == 1 and "error[E120]" in r.stderr and "internal error" not in r.stderr, r.stderr


def test_a_chain_at_the_depth_limit_builds_the_plan_of_its_innermost_job(tmp_path):
    top = _apps(tmp_path / "chain", MAX_NESTING, 1)
    flat = _apps(tmp_path / "flat", 1, 1)      # a0: just 'home'
    plans = []
    for f in (top, flat):
        ws = Workspace([f], env=ENV)
        app = ws.app_at(f)
        assert app is not None, [d.message for d in ws.rep.items]
        plans.append(make_plan(app, ws.shown(f), str(tmp_path / "build"), ws.rep))
    chain, one = plans
    assert (chain.vars, chain.tasks, chain.init_order, chain.objects) == (one.vars, one.tasks, one.init_order,
                                                                          one.objects)
    (s,), (t,) = chain.subsystems, one.subsystems
    assert (s.jobs, s.tick_ns, [x.job for x in s.steps]) == (t.jobs, t.tick_ns, [x.job for x in t.steps])
    assert s.steps[0].origin == f"a{MAX_NESTING - 1}.app.yaml:6 (in " + \
        " > ".join(f"a{i}" for i in range(1, MAX_NESTING)) + ")"


def test_a_nesting_cycle_through_three_applications_is_one_e066(tmp_path):
    for a, b in (("ca", "cb"), ("cb", "cc"), ("cc", "ca")):
        (tmp_path / f"{a}.app.yaml").write_text(f"kind: application\nname: {a}\nsubsystems:\n  - name: arm\n"
                                                f"    icons:\n      - job: home\n      - app: {b}\n")
    ws = _check(tmp_path / "cb.app.yaml")
    (d,) = ws.rep.sorted()
    assert (d.code, Path(d.pos.file).name, d.pos.line) == ("E066", "ca.app.yaml", 7)
    assert d.message == "application 'cb' contains itself: cb -> cc -> ca -> cb"
    assert [(Path(n.pos.file).name, n.message) for n in d.notes] == [("cb.app.yaml", "'cb' uses 'cc' here"),
                                                                     ("cc.app.yaml", "'cc' uses 'ca' here")]
