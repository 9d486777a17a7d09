"""onika draw: every example document draws, and the SVG says what it shows
in real text (task names, wire labels, gap types, dimmed reasons, errors)."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from conftest import ROOT, run_onika
from onika.check import Workspace
from onika.draw import draw_document, render

SVG = "{http://www.w3.org/2000/svg}"
EXAMPLES = sorted(p for d in ("examples", "modules") for p in (ROOT / d).rglob("*.yaml")
                  if p.name.endswith((".module.yaml", ".types.yaml", ".job.yaml", ".app.yaml")))
SEARCH = {"ONIKA_PATH": os.pathsep.join([str(ROOT / "examples"), str(ROOT / "modules")])}


def draw(path: Path, cwd: Path = ROOT, env=None, **kw) -> tuple[bytes, Workspace]:
    ws = Workspace([path], env=env or {}, cwd=cwd)
    source, what = draw_document(ws, path, **kw)
    assert source is not None, what
    return render(source, "svg"), ws


def texts(svg: bytes) -> list[str]:
    root = ET.fromstring(svg)
    return [t.text or "" for t in root.iter(SVG + "text")]


def joined(svg: bytes) -> str:
    return "\n".join(texts(svg))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_example_draws_as_svg(path: Path):
    svg, ws = draw(path)
    assert ws.rep.error_count == 0
    root = ET.fromstring(svg)
    assert root.tag == SVG + "svg"
    assert texts(svg), "an SVG with no text"
    assert b"<!--" not in svg, "dot's comments (its version) make the bytes depend on the machine"


def test_module_icon_shows_pins_modes_and_modifiers():
    svg, _ = draw(ROOT / "modules/joint_pid/joint_pid.module.yaml")
    t = texts(svg)
    assert "joint_pid" in t
    assert "\u25a0 NDOF" in t and "\u25b6 q" in t and "tau \u25b6" in t   # in-const, in-var, out-var
    assert "double[NDOF] N*m" in t
    assert any(x.startswith("kp : double[NDOF] = 100 N*m/rad") and "[live]" in x for x in t)
    for mode in ("in-const", "out-const", "in-var", "out-var", "in-both", "out-both"):
        assert any(mode in x for x in t), f"the legend lacks {mode}"


def test_job_canvas_names_tasks_and_labels_every_wire():
    path = ROOT / "examples/jobs/move_to.job.yaml"
    svg, ws = draw(path)
    t = texts(svg)
    job = ws.job_at(path)
    for task in job.tasks:
        assert any(x.startswith(task.name) for x in t), f"task {task.name} is not a text element"
    edge_labels = set()
    for g in ET.fromstring(svg).iter(SVG + "g"):
        if g.get("class") == "edge":
            edge_labels.update(x.text for x in g.iter(SVG + "text"))
    for v in job.variables:
        if v.readers:
            assert v.name in edge_labels, f"the wire of {v.name} is not labelled"
    assert "until: traj_done and q_err < 0.001 \u00b7 timeout: 10 s" in [" ".join(x.split()) for x in t]
    assert any("critical" in x for x in t)
    assert "set duration = 1.5" in t and "rate 500 Hz (default)" in t
    # const wires are dashed, var wires are not
    styles = {}
    for g in ET.fromstring(svg).iter(SVG + "g"):
        if g.get("class") == "edge":
            label = next(x.text for x in g.iter(SVG + "text"))
            styles[label] = next(g.iter(SVG + "path")).get("stroke-dasharray") is not None
    assert styles["NDOF"] and styles["q_min"] and not styles["q"] and not styles["tau"]


def test_externals_enter_from_the_edge_and_renames_show_on_the_pin(tmp_path):
    svg, _ = draw(ROOT / "examples/jobs/arm_move_to.job.yaml")
    t = joined(svg)
    assert "external" in t and "from another subsystem" in t
    job = tmp_path / "renamed.job.yaml"
    job.write_text("kind: job\nname: renamed\nsummary: a rename.\ntasks:\n"
                   "  - task: robot\n    module: robot_mujoco\n    set: {model: %s}\n"
                   "  - task: pid\n    module: joint_pid\n    rename: {tau: tau_pid}\n"
                   "  - task: sum\n    module: torque_sum\n    rename: {tau_a: tau_pid, tau_b: tau_pid}\n"
                   "post:\n  until: never\n  timeout: 1\n" % (ROOT / "examples/robots/arm3.urdf"))
    svg, ws = draw(job, cwd=tmp_path, env=SEARCH)
    assert "tau \u2192 tau_pid \u25b6" in texts(svg)


def test_application_rows_objects_and_gaps(tmp_path):
    svg, _ = draw(ROOT / "examples/apps/two_arms.app.yaml")
    t = texts(svg)
    assert "subsystem world (service)" in [" ".join(x.split()) for x in t] and "subsystem left" in t
    assert "object joint_position" in t and "[0.5, \u22120.4, 0.8] rad".replace("\u2212", "-") in t
    app = tmp_path / "gappy.app.yaml"
    app.write_text("kind: application\nname: gappy\nsummary: a gap.\nsubsystems:\n"
                   "  - name: arm\n    icons:\n      - job: move_to\n      - job: home\n")
    svg, ws = draw(app, cwd=tmp_path, env=SEARCH)
    assert ws.rep.error_count == 0
    t = texts(svg)
    assert "gap: needs a" in t and "joint_position object" in t


def test_lexicon_dims_with_the_reason():
    path = ROOT / "examples/jobs/move_to.job.yaml"
    svg, _ = draw(path, lexicon_of=True)
    nodes = {}
    for g in ET.fromstring(svg).iter(SVG + "g"):
        if g.get("class") == "node":
            nodes[g.findtext(SVG + "title")] = " ".join(" ".join(x.text or "" for x in g.iter(SVG + "text")).split())
    assert "dimmed: module 'joint_ctpd' appears twice in job" in nodes["m/joint_ctpd"]   # the reason, on its icon
    assert "dimmed" not in nodes["m/timer"]                                            # timer can join
    assert "can be added" in joined(svg)


def test_errors_are_drawn_in_red_with_code_and_message(tmp_path):
    job = tmp_path / "broken.job.yaml"
    job.write_text("kind: job\nname: broken\nsummary: errors.\ntasks:\n"
                   "  - task: traj\n    module: joint_traj\n    set: {durration: 1}\n"
                   "  - task: ghost\n    module: no_such_module\n"
                   "post:\n  until: traj_done\n  timeout: 1\n")
    svg, ws = draw(job, cwd=tmp_path, env=SEARCH)
    assert ws.rep.error_count >= 2
    t = joined(svg)
    assert "E014" in t and "durration" in t           # the unknown modifier, beside traj
    assert "E010" in t and "no_such_module" in t      # the unknown module, beside ghost
    assert "ghost" in t and "traj" in t               # both tasks still drawn
    assert "#c00000" in svg.decode()                  # in red


def test_drawing_is_deterministic_across_processes(tmp_path):
    outs = []
    for i, seed in enumerate(("1", "2")):
        out = tmp_path / f"{i}.svg"
        r = run_onika(["draw", "examples/apps/tour.app.yaml", "-o", out], env_extra={"PYTHONHASHSEED": seed})
        assert r.returncode == 0, r.stderr
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]


def test_cli_formats_and_errors(tmp_path):
    for fmt, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
        out = tmp_path / f"job.{fmt}"
        r = run_onika(["draw", "move_to", "-o", out])
        assert r.returncode == 0, r.stderr
        assert out.read_bytes().startswith(magic)
    r = run_onika(["draw", "move_to", "-o", tmp_path / "x.gif"])
    assert r.returncode == 2 and "svg" in r.stderr
    bad = tmp_path / "bad.job.yaml"
    bad.write_text("kind: job\nname: bad\nsummary: x\ntasks:\n  - task: t\n    module: no_such\n"
                   "post:\n  until: never\n  timeout: 1\n")
    r = run_onika(["draw", bad, "-o", tmp_path / "bad.svg"], env_extra=SEARCH)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "bad.job.yaml:6:13" in r.stderr and (tmp_path / "bad.svg").is_file()


def test_nested_application_is_one_icon_and_expand_opens_it():
    path = ROOT / "examples/apps/patrol.app.yaml"
    svg, _ = draw(path)
    t = texts(svg)
    assert t.count("application visit") == 2 and "job move_to" not in t
    svg, ws = draw(path, expand=True)
    assert ws.rep.error_count == 0
    t = texts(svg)
    assert t.count("application visit (expanded)") == 2 and t.count("job move_to") == 2
    assert "[0.5, 0.2, 0.5] rad" in t and "gap: needs a" not in t   # the object fills visit's gap


def test_errors_of_a_used_job_are_beside_its_icon(tmp_path):
    (tmp_path / "clash.job.yaml").write_text(
        "kind: job\nname: clash\nsummary: two writers.\ntasks:\n"
        "  - task: hold\n    module: joint_hold\n  - task: traj\n    module: joint_traj\n"
        "  - task: pid\n    module: joint_pid\n"
        "post:\n  until: traj_done\n  timeout: 1\n")
    app = tmp_path / "uses.app.yaml"
    app.write_text("kind: application\nname: uses\nsummary: x.\nsubsystems:\n"
                   "  - name: arm\n    icons:\n      - job: clash\n      - {object: joint_position, value: [0, 0, 0]}\n")
    svg, ws = draw(app, cwd=tmp_path, env=SEARCH)
    t = joined(svg)
    assert "E030" in t and "job clash" in t
    svg, ws = draw(tmp_path / "clash.job.yaml", cwd=tmp_path, env=SEARCH)
    red_wires = set()
    for g in ET.fromstring(svg).iter(SVG + "g"):
        if g.get("class") == "edge" and next(g.iter(SVG + "path")).get("stroke") == "#c00000":
            red_wires.update(x.text for x in g.iter(SVG + "text"))
    assert "q_ref" in red_wires, "the wire at fault (two writers) is red"


def test_object_types_draw_with_element_unit_and_range():
    svg, _ = draw(ROOT / "modules/core.types.yaml")
    t = texts(svg)
    assert "object joint_position" in t and "double[NDOF] rad" in t and "0 to 86400" in t
