"""The no-op build's short way (compiler/onika/fastbuild.py): a build whose
inputs are unchanged is not checked again, and any change that a check
could see takes the full build.  ONIKA_FAST_REPORT=1 makes the short way
say that it was taken, which is what these tests read."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import run_onika

SHORT = "the last build's inputs are unchanged: not checked again"
REPORT = {"ONIKA_FAST_REPORT": "1"}


@pytest.fixture
def project(tmp_path) -> Path:
    p = tmp_path / "p"
    (p / "tick").mkdir(parents=True)
    (p / "onika.yaml").write_text("kind: project\nsearch: [.]\n")
    (p / "tick" / "tick.module.yaml").write_text(
        "kind: module\nname: tick\nsummary: counts its cycles\ntiming: periodic\nfrequency: 100\n"
        "ports:\n  - {var: ticks, type: int32, mode: out-var}\n"
        "modifiers:\n  - {name: step, type: int32, default: 1, min: 1, max: 10, summary: per cycle}\n"
        "build:\n  sources: [tick.c]\n  omit: [init, on, off, kill, error, clear]\n")
    (p / "tick" / "tick.c").write_text(
        '#include "tick.ports.h"\n'
        "int tick_cycle(onk_ctx *ctx) { tick_ticks(ctx)[0] += (int32_t)onk_mod(ctx, tick_MOD_step, 0); "
        "return ONK_OK; }\n")
    (p / "count.job.yaml").write_text(
        "kind: job\nname: count\ntasks:\n  - {task: t, module: tick, set: {step: 2}}\n"
        "post: {until: ticks >= 10, timeout: 5}\n")
    (p / "demo.app.yaml").write_text("kind: application\nname: demo\nsubsystems:\n"
                                     "  - name: main\n    icons:\n      - job: count\n")
    return p


def build(p: Path, *extra, env=None):
    r = run_onika(["build", "demo.app.yaml", "-o", "out", *extra], cwd=p, env_extra={**REPORT, **(env or {})},
                  timeout=300)
    return r, SHORT in r.stderr


def test_an_unchanged_build_takes_the_short_way_and_a_changed_job_does_not(project):
    r, short = build(project)
    assert r.returncode == 0 and not short and "linked" in r.stderr, r.stderr
    r, short = build(project)
    assert r.returncode == 0 and short and "onika: built out/demo (up to date)" in r.stderr, r.stderr
    # a modifier changed: checked and built again
    job = project / "count.job.yaml"
    job.write_text(job.read_text().replace("step: 2", "step: 5"))
    r, short = build(project)
    assert r.returncode == 0 and not short and "1 compiled" in r.stderr, r.stderr
    r, short = build(project)
    assert short, r.stderr
    # ONIKA_NO_FAST=1: the full build, which finds nothing to do
    r, short = build(project, env={"ONIKA_NO_FAST": "1"})
    assert r.returncode == 0 and not short and "(up to date)" in r.stderr, r.stderr


def test_a_new_document_that_shadows_another_is_seen(project):
    build(project)
    (project / "more").mkdir()
    (project / "more" / "count.job.yaml").write_text((project / "count.job.yaml").read_text())
    r, short = build(project)
    assert not short and r.returncode == 1 and "E011" in r.stderr, r.stderr


def test_the_project_file_and_the_environment_are_inputs(project):
    build(project)
    (project / "onika.yaml").write_text("kind: project\nsearch: [., tick]\n")
    r, short = build(project)
    assert r.returncode == 0 and not short, r.stderr
    assert build(project)[1]
    r, short = build(project, env={"ONIKA_PATH": str(project / "tick")})
    assert not short, r.stderr


def test_a_failed_build_leaves_no_short_way(project):
    assert build(project)[0].returncode == 0
    src = project / "tick" / "tick.c"
    good = src.read_text()
    src.write_text(good.replace("return ONK_OK;", "return ONK_OK"))  # a syntax error
    r, short = build(project)
    assert r.returncode == 1 and not short and "E084" in r.stderr, r.stderr
    src.write_text(good)  # the old bytes again, but the last build failed: checked and built (the object cached)
    r, short = build(project)
    assert r.returncode == 0 and not short and "from the object cache, linked" in r.stderr, r.stderr


def test_run_takes_the_short_way_and_starts_the_program(project):
    r = run_onika(["run", "demo.app.yaml", "-o", "out"], cwd=project, env_extra=REPORT, timeout=300)
    assert r.returncode == 0 and SHORT not in r.stderr, r.stderr
    r = run_onika(["run", "demo.app.yaml", "-o", "out", "--", "--report", "ticks"], cwd=project, env_extra=REPORT,
                  timeout=300)
    assert r.returncode == 0 and SHORT in r.stderr, r.stderr
    assert "main: count -> done" in r.stdout and "onika: final ticks = 10" in r.stdout, r.stdout
