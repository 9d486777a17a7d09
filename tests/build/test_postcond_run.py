"""Compound post-conditions (compiler/onika/postcond.py, the runtime's
postfix program): a program of three jobs, each ending on and, or, not."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from conftest import run_onika

HERE = Path(__file__).parent / "postcond"


def test_and_or_not_end_their_jobs_when_they_hold(tmp_path):
    r = run_onika(["build", HERE / "pc.app.yaml", "-o", tmp_path / "pc"], cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr
    c = (tmp_path / "pc" / "pc.c").read_text()
    assert "static const onk_post_op ss0_job0_post_ops[]" in c and ".n_post_ops = N(ss0_job2_post_ops)" in c
    run = subprocess.run([str(tmp_path / "pc" / "pc")], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    times = dict(re.findall(r"\[t=([\d.]+) s, cycle \d+\] arm: (\S+ -> \S+)", run.stdout)[i][::-1]
                 for i in range(4))
    assert times == {"start -> pc_or": "0.000000",
                     "pc_or -> pc_and": "0.300000",     # traj_done or timer_done: the 0.3 s timer
                     "pc_and -> pc_not": "0.900000",    # traj_done and timer_done: the 0.6 s move
                     "pc_not -> done": "1.150000"}, run.stdout   # not (traj_done ...) and timer_done: its 0.25 s timer
