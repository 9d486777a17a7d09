"""The README is part of the work: it shows the two commands, every onika
command, and every exit code the runtime defines."""

from __future__ import annotations

import re

from conftest import ROOT


def test_readme_documents_the_commands_and_exit_codes():
    text = (ROOT / "README.md").read_text()
    assert "make run" in text and "make test" in text
    ci = (ROOT / ".ci" / "run").read_text()
    assert "make test" in ci
    for command in ("check", "explain", "lexicon", "build", "run", "ctl", "attach", "plot", "draw", "video", "view", "robot",
                    "fetch", "libraries", "new", "test", "init"):
        assert f"onika {command}" in text, command
    header = (ROOT / "runtime" / "include" / "onika.h").read_text()
    codes = sorted({int(c) for c in re.findall(r"#define ONK_EXIT_\w+\s+(\d+)", header)})
    assert codes, "onika.h defines the exit codes"
    table = re.findall(r"^\| ([\d, ]+) \|", text, re.M)
    documented = {int(c) for row in table for c in row.split(",")}
    assert set(codes) <= documented, f"exit codes missing from the README: {set(codes) - documented}"


def test_readme_lists_every_option_of_the_program():
    """Every long option that the program's getopt_long table knows is in
    the README's list of program options, and the reverse."""
    text = (ROOT / "README.md").read_text()
    src = (ROOT / "runtime" / "src" / "onk_args.c").read_text()
    options = set(re.findall(r'\{ "([a-z-]+)", (?:no|required|optional)_argument', src))
    assert {"duration", "log", "log-every", "watchdog"} <= options
    block = text.split("The built program runs the application and exits:", 1)[1].split("Exit status:", 1)[0]
    listed = set(re.findall(r"^    --([a-z-]+)", block, re.M))
    assert listed == options, f"README lists {sorted(listed - options)} too many, {sorted(options - listed)} missing"


def test_the_readme_module_example_checks_builds_and_runs(tmp_path):
    """The complete descriptor of "Writing a module" (lowpass), its source
    and the job that uses it, taken from the README as a reader would copy
    them, in a project of their own: check, then run to the end (exit 0)."""
    import shutil
    from conftest import run_onika
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Writing a module"):text.index("## Where names are found")]
    blocks = re.findall(r"```(yaml|c)\n(.*?)```", section, re.S)
    descriptor = next(b for lang, b in blocks if lang == "yaml" and "name: lowpass" in b)
    source = next(b for lang, b in blocks if lang == "c" and "lowpass_cycle" in b)
    job = next(b for lang, b in blocks if lang == "yaml" and "name: filtered" in b)
    (tmp_path / "lowpass").mkdir()
    (tmp_path / "lowpass" / "lowpass.module.yaml").write_text(descriptor)
    (tmp_path / "lowpass" / "lowpass.c").write_text(source)
    (tmp_path / "filtered.job.yaml").write_text(job)
    (tmp_path / "robots").mkdir()
    shutil.copy(ROOT / "examples" / "robots" / "arm3.urdf", tmp_path / "robots" / "arm3.urdf")
    (tmp_path / "onika.yaml").write_text("kind: project\nsearch: [.]\n")
    (tmp_path / "demo.app.yaml").write_text("kind: application\nname: demo\nsubsystems:\n"
                                            "  - name: arm\n    icons:\n      - job: filtered\n")
    r = run_onika(["check", tmp_path / "demo.app.yaml"], cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    r = run_onika(["run", tmp_path / "demo.app.yaml", "-o", tmp_path / "build"], cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    # settle: 100 -> filt_ready on the 100th Cycle (cycle 99), which ends the job
    assert "[t=0.198000 s, cycle 99] arm: filtered -> done" in r.stdout, r.stdout + r.stderr
