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
                    "fetch", "libraries"):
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
