"""A new user's first module, with the installed onika (the wheel, in a fresh
venv outside the clone): `onika new module`, `new job`, `new app` in an
empty folder; the skeletons check, build, run and pass their unit test as
they are; then the module is changed as a user would (a port and a modifier
added, and used in the source and the test), the job sets the modifier and
ends on the new port, and everything checks, builds, runs and passes again.

Refusals (a bad name, an existing file) are said in one line, and nothing
is written."""

from __future__ import annotations

import subprocess

import pytest

import wheel_env

from onika import new



@pytest.fixture(scope="session")
def installed(tmp_path_factory):
    return wheel_env.installed(tmp_path_factory)


def _onika(installed, *args, cwd):
    r = subprocess.run([str(installed["bin"] / "onika"), *map(str, args)], cwd=cwd, env=installed["env"],
                       capture_output=True, text=True, timeout=300)
    return r.returncode, r.stdout + r.stderr


def _ok(installed, *args, cwd) -> str:
    rc, out = _onika(installed, *args, cwd=cwd)
    assert rc == 0, f"onika {' '.join(map(str, args))}: exit {rc}\n{out}"
    assert "Traceback" not in out
    return out


PORT = "  - {var: count, type: int32, mode: out-var, summary: The cycles since On times step.}\n"
MODIFIER = "  - {name: step, type: int32, default: 1, min: 0, max: 1000, summary: What each cycle adds to count.}\n"


@pytest.mark.parametrize("lang", ["c", "c++"])
def test_a_new_module_job_and_app_then_changed_as_a_user_would(installed, tmp_path, lang):
    proj = tmp_path / "first"
    proj.mkdir()
    out = _ok(installed, "new", "module", "counter", "--lang", lang, cwd=proj)
    ext = "cpp" if lang == "c++" else "c"
    for f in ["onika.yaml", ".vscode/settings.json", "counter/counter.module.yaml", f"counter/counter.{ext}",
              f"counter/test_counter.{ext}"]:
        assert (proj / f).is_file(), f
        assert f"wrote {f}" in out
    _ok(installed, "new", "job", "count_up", "--module", "counter", cwd=proj)
    _ok(installed, "new", "app", "first", "--job", "count_up", cwd=proj)
    assert "3 documents checked, no errors" in _ok(installed, "check", ".", cwd=proj)
    run = _ok(installed, "run", "first", "-o", "out", "--", "--report", "count", cwd=proj)
    assert "main: count_up -> done" in run and "final count = 101" in run  # 1 s at 100 Hz, step 1
    assert "14 passed, 0 failed" in _ok(installed, "test", "counter", cwd=proj)

    # the user's change: an out-var 'level' and a modifier 'offset', used in Cycle
    desc = proj / "counter" / "counter.module.yaml"
    text = desc.read_text()
    assert PORT in text and MODIFIER in text
    desc.write_text(text.replace(PORT, PORT + "  - {var: level, type: double, mode: out-var, unit: m, "
                                        "summary: offset plus a tenth of count.}\n")
                        .replace(MODIFIER, MODIFIER + "  - {name: offset, type: double, default: 0.0, unit: m}\n"))
    src = proj / "counter" / f"counter.{ext}"
    text = src.read_text()
    cycle = "    counter_count(ctx)[0] = (int32_t)(s->cycles * onk_mod(ctx, counter_MOD_step, 0));\n"
    assert cycle in text
    src.write_text(text.replace(cycle, cycle + "    counter_level(ctx)[0] = onk_mod(ctx, counter_MOD_offset, 0)"
                                               " + 0.1 * counter_count(ctx)[0];\n"))
    test = proj / "counter" / f"test_counter.{ext}"
    text = test.read_text()
    test.write_text(text.replace("    CHECK(count[0] == 6);\n",
                                 "    CHECK(count[0] == 6);\n"
                                 "    NEAR(P(f, counter_PORT_level)[0], 0.6, 1e-12); /* offset 0 */\n", 1))
    job = proj / "count_up.job.yaml"
    text = job.read_text()
    assert "    module: counter" in text and "  until: timer_done" in text
    job.write_text(text.replace("    module: counter", "    module: counter\n    set: {step: 2, offset: 1.5}")
                       .replace("  until: timer_done", "  until: level >= 5.5"))   # count 40, at cycle 20

    assert "3 documents checked, no errors" in _ok(installed, "check", ".", cwd=proj)
    run = _ok(installed, "run", "first", "-o", "out", "--", "--report", "count,level", cwd=proj)
    assert "[t=0.190000 s, cycle 19] main: count_up -> done" in run, run
    assert "final count = 40" in run and "final level = 5.5" in run
    unit = _ok(installed, "test", "counter/counter.module.yaml", cwd=proj)
    assert "15 passed, 0 failed" in unit

    # a unit test that fails says so, and exits 1
    test.write_text(test.read_text().replace("0.6, 1e-12", "0.7, 1e-12"))
    rc, out = _onika(installed, "test", "counter", cwd=proj)
    assert rc == 1 and "14 passed, 1 failed" in out and "FAIL" in out


def test_refusals_are_one_line_and_write_nothing(installed, tmp_path):
    proj = tmp_path / "p"
    proj.mkdir()
    for args, said in [(["new", "module", "2fast"], "'2fast' is not a valid module name"),
                       (["new", "module", "while"], "'while' cannot name a module"),
                       (["new", "job", "a-b"], "'a-b' is not a valid job name"),
                       (["new", "app", "x", "--job", "no job"], "'no job' is not a valid job name")]:
        rc, out = _onika(installed, *args, cwd=proj)
        assert rc == 1 and out.startswith(f"onika: error: {said}"), out
        assert len(out.strip().splitlines()) == 1, out
    assert list(proj.iterdir()) == []
    _ok(installed, "new", "job", "j", cwd=proj)
    before = (proj / "j.job.yaml").read_text()
    rc, out = _onika(installed, "new", "job", "j", cwd=proj)
    assert rc == 1 and out.strip().splitlines() == [
        "onika: error: j.job.yaml exists; onika new never overwrites a file (remove it, or choose another name)"]
    assert (proj / "j.job.yaml").read_text() == before
    # a module whose third file exists is refused whole: none of its files is written
    (proj / "m").mkdir()
    (proj / "m" / "test_m.c").write_text("/* mine */\n")
    rc, out = _onika(installed, "new", "module", "m", cwd=proj)
    assert rc == 1 and "test_m.c exists" in out
    assert sorted(p.name for p in (proj / "m").iterdir()) == ["test_m.c"]


def test_init_merges_into_existing_editor_settings(tmp_path):
    settings = '{"editor.tabSize": 2, "yaml.schemas": {"file:///old/onika/schemas/job.schema.json": ' \
               '["*.job.yaml", "*.job.yml"], "https://example.invalid/x.json": ["x.yaml"]}}'
    import json
    merged = json.loads(new.editor_settings(settings))
    assert merged["editor.tabSize"] == 2
    schemas = merged["yaml.schemas"]
    assert "file:///old/onika/schemas/job.schema.json" not in schemas     # an earlier install's, replaced
    assert schemas["https://example.invalid/x.json"] == ["x.yaml"]        # the user's own, kept
    job = [k for k, v in schemas.items() if "*.job.yaml" in v]
    assert job == [(new.resources.SCHEMAS / "job.schema.json").resolve().as_uri()]
    with pytest.raises(new.NewError, match="not plain JSON"):
        new.editor_settings('{"a": 1, // a comment\n}')


def test_a_folder_off_the_projects_search_path_is_said(installed, tmp_path):
    (tmp_path / "onika.yaml").write_text("kind: project\nsearch: [jobs]\n")
    out = _ok(installed, "new", "module", "m", cwd=tmp_path)
    assert f"onika: note: . is not on the search path of {tmp_path / 'onika.yaml'}" in out
    assert not (tmp_path / ".vscode").exists()  # a project exists: onika new leaves its setting alone
    (tmp_path / "jobs").mkdir()
    out = _ok(installed, "new", "job", "j", "-C", "jobs", cwd=tmp_path)
    assert out == "onika: wrote jobs/j.job.yaml\n"
