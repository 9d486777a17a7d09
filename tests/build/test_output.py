"""The output folder (issue 13, items 10 and 12): onika build writes only
into a folder of its own, never over a file it did not generate, and says
why a folder cannot take the build (E140, E141) instead of failing inside.
Objects never overwrite each other, whatever the sources' names."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import run_onika
from onika.build import MANIFEST, object_names, prepare_output
from onika.diagnostics import Reporter

FIXTURE = Path(__file__).parent / "fixtures" / "output"


@pytest.fixture
def project(tmp_path) -> Path:
    """The fixture, copied: module out_mod in out_mod/, and an application
    named out_mod (the module's name) that uses it."""
    d = tmp_path / "project"
    shutil.copytree(FIXTURE, d)
    return d


def _digests(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_module_folder_is_refused_and_left_as_it_was(project):
    """The probe's case: the application has the module's name and -o is
    the module's folder, so out_mod/out_mod.c would be the generated C."""
    before = _digests(project / "out_mod")
    r = run_onika(["build", "out_mod.app.yaml", "-o", "out_mod"], cwd=project, timeout=120)
    assert r.returncode == 1, r.stderr
    assert ("error[E141]: output folder 'out_mod' holds documents or sources (a/u.c, b/u.c, out_mod.c, "
            "out_mod.module.yaml) and onika did not make it") in r.stderr
    assert "Traceback" not in r.stderr and "internal error" not in r.stderr
    assert _digests(project / "out_mod") == before
    assert sorted(p.name for p in (project / "out_mod").iterdir()) == ["a", "b", "out_mod.c", "out_mod.module.yaml"]


def test_a_build_twice_into_its_folder_with_two_sources_of_one_name(project):
    """a/u.c and b/u.c become two objects (before, one overwrote the other
    and the link failed); the second build reuses the folder it made."""
    for _ in range(2):
        r = run_onika(["build", "out_mod.app.yaml", "-o", "b"], cwd=project, timeout=300)
        assert r.returncode == 0, r.stderr
    objs = sorted(str(p.relative_to(project / "b")) for p in (project / "b" / "obj").rglob("*.o"))
    assert objs == ["obj/out_mod.o", "obj/out_mod/1@u.c.o", "obj/out_mod/2@u.c.o", "obj/out_mod/out_mod.c.o"]
    run = subprocess.run([str(project / "b" / "out_mod")], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0, run.stderr  # Init adds the two helpers' values
    files = json.loads((project / "b" / MANIFEST).read_text())["files"]
    assert sorted(files) == sorted(objs + ["include/out_mod.ports.h", "out_mod", "out_mod.c", "build.ninja",
                                           "compile_commands.json", ".ninja_log", ".ninja_deps", ".onika-fast"])
    assert all(files[f] == hashlib.sha256((project / "b" / f).read_bytes()).hexdigest() for f in files
               if not f.startswith(".ninja_"))   # ninja's logs: listed, digests not kept
    assert files[".ninja_log"] is None and files[".ninja_deps"] is None


def test_object_names_are_distinct():
    class M:
        name = "m"
    srcs = [("x.c", "/m/x.c"), ("a/u.c", "/m/a/u.c"), ("b/u.c", "/m/b/u.c"), ("../common/k.cpp", "/common/k.cpp")]
    names = [o for _, _, o in object_names(M, srcs)]
    assert names == ["obj/m/x.c.o", "obj/m/1@u.c.o", "obj/m/2@u.c.o", "obj/m/k.cpp.o"]


@pytest.mark.parametrize("target", ["file", "/dev/null", "file/below"])
def test_an_output_that_is_not_a_folder_is_said(project, target):
    (project / "file").write_text("a file\n")
    r = run_onika(["build", "out_mod.app.yaml", "-o", target], cwd=project, timeout=120)
    assert r.returncode == 1, r.stderr
    assert "error[E140]" in r.stderr and "internal error" not in r.stderr, r.stderr
    assert (project / "file").read_text() == "a file\n"


def test_an_output_folder_that_cannot_be_written_is_said(tmp_path):
    d = tmp_path / "ro"
    d.mkdir()
    if os.geteuid() == 0:  # root writes anywhere, but not on a read-only mount
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(d)], capture_output=True)
        if r.returncode != 0:
            pytest.skip("cannot mount a read-only tmpfs here")
    else:
        d.chmod(0o555)
    try:
        rep = Reporter()
        assert prepare_output(d / "out", ["app.c"], rep) is None
        assert [x.code for x in rep.items] == ["E140"]
        assert "cannot create the output folder" in rep.items[0].message
        rep = Reporter()
        assert prepare_output(d, ["app.c"], rep) is None
        assert [x.code for x in rep.items] == ["E140"] and "cannot write in the output folder" in rep.items[0].message
    finally:
        if os.geteuid() == 0:
            subprocess.run(["umount", str(d)], check=False)
        else:
            d.chmod(0o755)


def _made(tmp_path) -> Path:
    """A folder as onika leaves it: app.c and include/m.ports.h in its manifest."""
    out = tmp_path / "out"
    rep = Reporter()
    output = prepare_output(out, ["app.c", "include/m.ports.h"], rep)
    output.pending(["app.c", "include/m.ports.h"])
    output.write_text("app.c", "/* generated */\n")
    output.write_text("include/m.ports.h", "/* generated */\n")
    output.save()
    assert not rep.items
    return out


def _refusal(out: Path, targets=("app.c", "include/m.ports.h")) -> str:
    rep = Reporter()
    result = prepare_output(out, list(targets), rep)
    if result is not None:
        assert not rep.items
        return ""
    assert [d.code for d in rep.items] == ["E141"], [d.message for d in rep.items]
    return rep.items[0].message


def test_a_folder_onika_made_is_reused(tmp_path):
    out = _made(tmp_path)
    (out / "run.csv").write_text("a log the program wrote\n")  # not a source: left alone, and tolerated
    assert _refusal(out) == ""


@pytest.mark.parametrize("change,said", [
    (lambda out: (out / "app.c").write_text("/* edited */\n"), "holds app.c, which was changed since onika wrote it"),
    (lambda out: ((out / "app.c").unlink(), (out / "app.c").symlink_to("../elsewhere.c")),
     "holds app.c, which was changed since onika wrote it"),
    (lambda out: (out / "extra.c").write_text("int x;\n"), "holds extra.c, which onika did not generate there"),
    (lambda out: (out / "x.job.yaml").write_text("kind: job\n"), "holds x.job.yaml, which onika did not generate"),
    (lambda out: (out / "app").write_text("not onika's\n"), "holds app, which onika did not generate there"),
    (lambda out: (shutil.rmtree(out / "include"), (out / "include").symlink_to(out.parent)),
     "holds include, which is not a folder that onika made"),
    (lambda out: (out / MANIFEST).write_text("{"), "has a manifest (.onika-build) that cannot be read"),
], ids=["edited", "link", "source", "document", "unlisted target", "linked folder", "bad manifest"])
def test_a_folder_onika_made_is_refused_once_it_holds_what_onika_did_not_write(tmp_path, change, said):
    out = _made(tmp_path)
    (tmp_path / "elsewhere.c").write_text("int precious;\n")
    change(out)
    assert said in _refusal(out, ("app.c", "include/m.ports.h", "app"))
    assert (tmp_path / "elsewhere.c").read_text() == "int precious;\n"


def test_a_generated_file_replaces_a_link_instead_of_writing_through_it(tmp_path):
    out = tmp_path / "out"
    rep = Reporter()
    output = prepare_output(out, ["app.c"], rep)
    output.pending(["app.c"])
    (tmp_path / "victim.c").write_text("int precious;\n")
    (out / "app.c").symlink_to(tmp_path / "victim.c")  # slipped in after the folder was checked
    output.write_text("app.c", "/* generated */\n")
    assert (tmp_path / "victim.c").read_text() == "int precious;\n"
    assert not (out / "app.c").is_symlink() and (out / "app.c").read_text() == "/* generated */\n"
