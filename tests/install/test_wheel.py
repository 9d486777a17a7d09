"""Installing anywhere: the wheel built from the repository, installed into a
fresh virtual environment outside the clone, checks, builds and runs an
application of a project folder of its own, with the library's modules.

The fresh environment gets the wheel itself (`pip install --no-deps
--no-index`): its onika, its schemas, runtime sources and module library.
Its dependencies (ruamel.yaml, jsonschema, Jinja2, ...) are not downloaded
again: a .pth file in its site-packages names the project venv's
site-packages, which Python appends to sys.path after the environment's
own. A .pth in a folder that a .pth names is not processed, so the clone's
editable install of onika is not seen; the test asserts that the onika run
is the installed one.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

import wheel_env

ROOT = Path(__file__).resolve().parent.parent.parent


@pytest.fixture(scope="session")
def wheel(tmp_path_factory):
    return wheel_env.wheel(tmp_path_factory)


@pytest.fixture(scope="session")
def installed(tmp_path_factory):
    return wheel_env.installed(tmp_path_factory)


def _run(cmd, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=300, **kw)


JOB = """\
kind: job
name: go_to
summary: Move the arm to a joint position, with the library's modules only.
tasks:
  - {task: robot, module: robot_mujoco, set: {model: robots/arm3.urdf}}
  - {task: traj, module: joint_traj, set: {duration: 0.5}}
  - {task: ctl, module: joint_ctpd}
  - {task: watch, module: joint_supervisor}
post:
  until: traj_done and q_err < 0.001
  timeout: 5
"""

APP = """\
kind: application
name: visit
subsystems:
  - name: arm
    icons:
      - job: go_to
      - {object: joint_position, value: [0.3, -0.2, 0.4]}
      - job: pause
      - {object: duration, value: 0.1}
"""

PAUSE = """\
kind: job
name: pause
summary: Wait, the arm held where it is.
tasks:
  - {task: robot, module: robot_mujoco, set: {model: robots/arm3.urdf}}
  - {task: hold, module: joint_hold}
  - {task: ctl, module: joint_ctpd}
  - {task: wait, module: timer}
post:
  until: timer_done
  timeout: 5
"""


def test_wheel_holds_the_sources_and_nothing_built(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in ["onika/cli.py", "onika/resources.py", "onika/new.py", "onika/templates/program.c.j2",
                   "onika/templates/new/module.c.j2", "onika/templates/new/test.c.j2",
                   "onika/_home/schemas/job.schema.json", "onika/_home/schemas/common.schema.json",
                   "onika/_home/runtime/Makefile", "onika/_home/runtime/README.md",
                   "onika/_home/runtime/include/onika.h", "onika/_home/runtime/include/onika_fake.h",
                   "onika/_home/runtime/src/onk_exec.c",
                   "onika/_home/modules/core.types.yaml", "onika/_home/modules/timer/timer.module.yaml",
                   "onika/_home/modules/timer/timer.c", "onika/_home/modules/common/onika_kin.h",
                   "onika/_home/modules/common/tools/crosscheck.cpp"]:
        assert needed in names, needed
    # every file of the library and every runtime source is there
    for folder, prefix in [(ROOT / "modules", "onika/_home/modules/"), (ROOT / "runtime" / "src", "onika/_home/runtime/src/"),
                           (ROOT / "runtime" / "include", "onika/_home/runtime/include/")]:
        for f in folder.rglob("*"):
            if f.is_file() and f.suffix not in (".o", ".a"):
                assert prefix + f.relative_to(folder).as_posix() in names, f
    built = [n for n in names if n.endswith((".o", ".a", ".so")) or "/build/" in n or "__pycache__" in n]
    assert built == []
    assert not any(n.startswith("onika/_home/runtime/tests/") for n in names)


def test_installed_onika_checks_builds_and_runs_a_project_of_its_own(installed):
    env, base = installed["env"], installed["base"]
    proj = base / "project"
    (proj / "robots").mkdir(parents=True)
    shutil.copy(ROOT / "examples" / "robots" / "arm3.urdf", proj / "robots" / "arm3.urdf")
    (proj / "onika.yaml").write_text("kind: project\nsearch: [.]\n")
    (proj / "go_to.job.yaml").write_text(JOB)
    (proj / "pause.job.yaml").write_text(PAUSE)
    (proj / "visit.app.yaml").write_text(APP)
    onika = installed["bin"] / "onika"

    r = _run([onika, "check", "."], cwd=proj, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "3 documents checked, no errors" in r.stderr

    r = _run([onika, "build", "visit", "-o", "out"], cwd=proj, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (proj / "out" / "visit").is_file()
    # the runtime was built in the cache folder, not in the installed package
    libs = list((base / "cache" / "onika").glob("runtime-*/libonika_rt.a"))
    assert len(libs) == 1, libs
    assert not (installed["site"] / "onika" / "_home" / "runtime" / "build").exists()

    r = _run([onika, "run", "visit.app.yaml", "-o", "out", "--", "--report", "q_err"], cwd=proj, env=env)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "arm: start -> go_to" in out and "arm: go_to -> pause" in out and "arm: pause -> done" in out
    assert "visit: application complete" in out
    q_err = float(out.split("final q_err = ")[1].split()[0])
    assert q_err < 1e-3

    # onika init maps the documents to the installed schemas (its onika.yaml kept)
    r = _run([onika, "init"], cwd=proj, env=env)
    assert r.returncode == 0 and r.stderr == "onika: wrote .vscode/settings.json\n", r.stderr
    schemas = json.loads((proj / ".vscode" / "settings.json").read_text())["yaml.schemas"]
    installed_schemas = installed["site"] / "onika" / "_home" / "schemas"
    assert schemas[(installed_schemas / "job.schema.json").as_uri()] == ["*.job.yaml", "*.job.yml"]
    assert all(Path(k.removeprefix("file://")).is_file() for k in schemas) and len(schemas) == 5
    assert (proj / "onika.yaml").read_text() == "kind: project\nsearch: [.]\n"

    # a library module's unknown name is still told with the installed library's names
    (proj / "bad.job.yaml").write_text(JOB.replace("joint_ctpd", "joint_ctdp").replace("go_to", "bad"))
    r = _run([onika, "check", "bad.job.yaml"], cwd=proj, env=env)
    assert r.returncode == 1
    assert "did you mean 'joint_ctpd'" in r.stderr and "Traceback" not in r.stderr
