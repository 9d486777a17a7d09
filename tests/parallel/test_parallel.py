"""Parallel subsystems: two arms in one world, each on its own thread; the
shared table never seen torn; and the same under ThreadSanitizer."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, run_onika

HERE = Path(__file__).parent
TRANSITION = re.compile(r"^\[t=(\d+\.\d+) s, cycle (\d+)\] (\w+): (\w+) -> (\w+)$", re.M)
GOALS = {"left": [0.5, -0.4, 0.8, -0.5, 0.3, -0.6], "right": [-0.3, 0.6, -0.2, 0.4, -0.6, 1.0]}
TOL = 0.02  # rad, each arm at the end of its last move


def _build(app: Path, out: Path, *extra) -> Path:
    env = {"ONIKA_PATH": str(HERE / "modules")}
    r = run_onika(["build", app, "-o", out, *extra], cwd=out.parent, env_extra=env, timeout=600)
    assert r.returncode == 0, r.stderr
    return out / app.name.split(".")[0]


def _finals(stdout: str) -> dict[str, list[float]]:
    return {m.group(1): [float(x) for x in m.group(2).split(", ")]
            for m in re.finditer(r"onika: final (\w+) = \[?([^\]\n]+)\]?", stdout)}


@pytest.fixture(scope="module")
def two_arms(tmp_path_factory):
    return _build(ROOT / "examples" / "apps" / "two_arms.app.yaml", tmp_path_factory.mktemp("two") / "b")


@pytest.mark.parametrize("mode", ["dynamic", "static"])
def test_both_arms_move_through_their_goals_at_the_same_time(two_arms, tmp_path, mode):
    r = subprocess.run([str(two_arms), "--mode", mode, "--report", "q_left,q_right", "--stats"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    trs = [(float(t), s, a, b) for t, _, s, a, b in TRANSITION.findall(r.stdout)]
    for arm in ("left", "right"):
        mine = [(t, a, b) for t, s, a, b in trs if s == arm]
        assert [(a, b) for _, a, b in mine] == [("start", "arm_move_to"), ("arm_move_to", "arm_move_to"),
                                                ("arm_move_to", "done")]
    # in parallel: each arm's first move ends at 1.5 s of simulated time (plus a switch tick in static mode)
    ends = {s: t for t, s, a, b in trs if (a, b) == ("arm_move_to", "arm_move_to")}
    assert ends["left"] == pytest.approx(1.5, abs=0.01) and ends["right"] == pytest.approx(1.5, abs=0.01)
    assert not any(s == "world" and b == "done" for _, s, _, b in trs)  # a service: stopped, not done
    finals = _finals(r.stdout)
    for arm in ("left", "right"):
        goal = GOALS[arm][3:]
        assert max(abs(q - g) for q, g in zip(finals[f"q_{arm}"], goal)) < TOL, finals
    stats = dict(re.findall(r"onika: stats: (?:task|subsystem) (\S+): (\d+)", r.stdout))
    assert stats["traj"] != "0" and stats["traj@right"] != "0"  # the same job, a task per arm


def _torn(exe: Path, cwd: Path, *args, code: int = 0) -> dict:
    r = subprocess.run([str(exe), "--report", "torn,checked", *args], cwd=cwd, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == code, r.stdout + r.stderr
    return {k: v[0] for k, v in _finals(r.stdout).items()}


def test_the_shared_table_is_never_seen_torn(tmp_path):
    """The checker counts a cycle as torn when the 64 elements it copied in
    are not all equal (its runtime unit test feeds it a torn vector and sees
    it counted); the writer's subsystem writes them all equal every cycle."""
    exe = _build(HERE / "apps" / "torn.app.yaml", tmp_path / "b")
    simulated = _torn(exe, tmp_path)  # lockstep: both threads copy at every instant
    assert simulated["checked"] >= 20000 and simulated["torn"] == 0
    free = _torn(exe, tmp_path, "--realtime", "--duration", "1.5", code=5)  # free-running threads, real clock
    assert free["checked"] > 1000 and free["torn"] == 0


def test_parallel_programs_run_clean_under_thread_sanitizer(tmp_path):
    exe = _build(HERE / "apps" / "torn.app.yaml", tmp_path / "t", "--sanitize", "thread")
    env = {"TSAN_OPTIONS": "halt_on_error=1 exitcode=96", "PATH": "/usr/bin:/bin"}
    r = subprocess.run([str(exe), "--report", "torn,checked"], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600, env=env)
    assert r.returncode == 0 and "WARNING: ThreadSanitizer" not in r.stderr, r.stderr[-3000:]
    assert "onika: final torn = 0" in r.stdout
    arms = _build(ROOT / "examples" / "apps" / "two_arms.app.yaml", tmp_path / "a", "--sanitize", "thread")
    # the run log's thread and rings too, in lockstep and in the free run of real time
    for args in (["--duration", "1.0", "--log", "tsan.csv"], ["--realtime", "--duration", "0.5", "--log", "rt.csv"]):
        r = subprocess.run([str(arms), *args], cwd=tmp_path, capture_output=True, text=True, timeout=600, env=env)
        assert r.returncode == 5 and "WARNING: ThreadSanitizer" not in r.stderr, r.stderr[-3000:]
        assert (tmp_path / args[-1]).read_text().count("\n") > 100
