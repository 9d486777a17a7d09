"""The workbench in a real browser (Debian's Chromium, headless): the
documents, edits on disk, escaping, and the running programs of the issue:
the tour attached in real time, and the faulty application whose suspended
task the page clears. A finished run's plots and frames.

Each test leaves a screenshot in its output folder (conftest.browser)."""

from __future__ import annotations

import concurrent.futures
import json
import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

from view_harness import ROOT, browser, chrome, wait_for, workbench  # noqa: F401 (fixtures)

FAULTS = ROOT / "tests" / "faults" / "apps"
TOUR = ROOT / "examples" / "apps" / "tour.app.yaml"
TWO_ARMS = ROOT / "examples" / "apps" / "two_arms.app.yaml"
FAULT_ARGS = ["--set", "fault.kind=clear", "--set", "fault.clear_after=0", "--set", "fault.at_cycle=100"]


def css(b, sel):
    return b.find_elements(By.CSS_SELECTOR, sel)


def text(b, sel) -> str:
    """The text of the first element that sel selects (read in the page: the
    page redraws its panels, and an element found earlier may be gone)."""
    return js(b, "const e = document.querySelector(arguments[0]); return e ? e.innerText : ''", sel)


def texts(b, sel) -> list:
    return js(b, "return [...document.querySelectorAll(arguments[0])].map(e => e.innerText)", sel)


def attr(b, sel, name):
    return js(b, "const e = document.querySelector(arguments[0]); return e ? e.getAttribute(arguments[1]) : null",
              sel, name)


def click(b, sel):
    wait_for(sel, lambda: js(b, "const e = document.querySelector(arguments[0]); if (!e) return false; "
                                "e.click(); return true;", sel))


def js(b, script, *args):
    return b.execute_script(script, *args)


def node(b, box: str, title: str):
    """The SVG node of a picture (#canvas or #strip) whose dot name is title."""
    return js(b, """for (const g of document.querySelectorAll(arguments[0] + ' g.node')) {
                      const t = g.querySelector('title'); if (t && t.textContent === arguments[1]) return g; }
                    return null;""", box, title)


def click_node(b, box, title):
    g = wait_for(f"node {title} in {box}", lambda: node(b, box, title))
    js(b, "arguments[0].dispatchEvent(new MouseEvent('click', {bubbles: true}))", g)


def state_of(b, title):
    return js(b, """for (const g of document.querySelectorAll('#canvas g.node')) {
                      const t = g.querySelector('title');
                      if (t && t.textContent === arguments[0]) return g.getAttribute('data-state'); }
                    return null;""", title)


def current_icon(b):
    return js(b, "const g = document.querySelector('#strip g.node.current'); "
                 "return g ? g.querySelector('title').textContent : null;")


def open_page(b, w):
    b.get(w.url)
    wait_for("the document list", lambda: css(b, "a.doc"))


# --- programs ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def exes(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("view-build")
    apps = {"tour": TOUR, "faulty_wait": FAULTS / "faulty_wait.app.yaml", "two_arms": TWO_ARMS}

    def build(name):
        r = subprocess.run([os.sys.executable, "-m", "onika.cli", "build", str(apps[name]), "-o", str(out / name)],
                           cwd=ROOT, capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        return out / name / name

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        return dict(zip(apps, pool.map(build, apps)))


def start(exe: Path, cwd: Path, *args):
    sock = cwd / "op.sock"
    p = subprocess.Popen([str(exe), *args, "--serve", str(sock)], cwd=cwd, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    wait_for("the program's socket", lambda: sock.exists() or p.poll() is not None)
    assert p.poll() is None, p.stderr.read()
    return p, sock


# --- documents ------------------------------------------------------------------------

@pytest.fixture
def project(tmp_path) -> Path:
    """A project of our own (the examples, copied), so that its files can be edited."""
    shutil.copytree(ROOT / "examples" / "jobs", tmp_path / "jobs")
    shutil.copytree(ROOT / "examples" / "apps", tmp_path / "apps")
    shutil.copytree(ROOT / "examples" / "robots", tmp_path / "robots")
    (tmp_path / "onika.yaml").write_text("kind: project\nsearch: [jobs, apps]\n")
    return tmp_path


def test_documents_lexicon_and_edits_on_disk(workbench, browser, project):
    w = workbench(["."], cwd=project)
    b = browser
    open_page(b, w)
    names = set(js(b, "return [...document.querySelectorAll('a.doc')].map(a => a.dataset.id)"))
    assert {"apps/tour.app.yaml", "jobs/move_to.job.yaml"} <= names
    assert any(i.endswith("joint_pid.module.yaml") for i in names)   # Onika's module library is listed too
    headings = texts(b, "#docs h3")
    assert headings[:3] == ["APPLICATIONS", "JOBS", "MODULES"], headings
    # a job: its canvas, and its lexicon with the dimmed modules and their reasons
    click(b, 'a.doc[data-id="jobs/move_to.job.yaml"]')
    wait_for("the canvas of move_to", lambda: text(b, "#canvas-title") == "job move_to" and node(b, "#canvas", "ctl"))
    assert all(node(b, "#canvas", t) for t in ("robot", "traj", "ctl", "watch"))
    wait_for("the lexicon", lambda: css(b, "#lexicon li.dim"))
    assert attr(b, "#lexicon li.dim", "title").startswith("cannot join: ")
    hold = '#lexicon li[data-module="joint_hold"]'
    assert "dim" in attr(b, hold, "class") and "q_ref' has two writers" in attr(b, hold, "title")
    assert css(b, "#lexicon li.can")
    assert "none in jobs/move_to.job.yaml" in text(b, "#diag-count")

    # a second writer of tau, written on disk: the diagnostic is on the canvas and in the list
    job = project / "jobs" / "move_to.job.yaml"
    good = job.read_text()
    t0 = time.monotonic()
    job.write_text(good.replace("post:", "  - task: pid2\n    module: joint_pid\npost:"))
    wait_for("the diagnostic of the second writer", lambda: "E030" in text(b, "#diags"), timeout=5)
    took = time.monotonic() - t0
    print(f"\nedit to diagnostic on the page: {took:.2f} s")
    assert took < 1.0, f"the page took {took:.2f} s to show the edit"
    assert "tau" in text(b, "#diags")
    red = js(b, "return document.querySelectorAll('#canvas [stroke=\"#c00000\"], #canvas [fill=\"#c00000\"]').length")
    assert red > 0, "nothing at fault is red on the canvas"
    assert node(b, "#canvas", "pid2") and int(text(b, 'a.doc[data-id="jobs/move_to.job.yaml"] .badge.err')) >= 1
    # its place in the file
    where = text(b, "#diags a.where")
    click(b, "#diags a.where")
    flashed = wait_for("the note on the canvas", lambda: js(b, "const g = document.querySelector('#canvas g.node.flash'); "
                                                               "return g ? g.textContent : null"))
    assert where in flashed and "E03" in flashed, flashed
    hit = wait_for("the source line", lambda: text(b, "#source .hit"))
    assert where.startswith("jobs/move_to.job.yaml:") and hit.split(None, 1)[0] == where.split(":")[1], (where, hit)
    b.save_screenshot(str(project / "broken.png"))
    # fixed: the diagnostic is gone
    t0 = time.monotonic()
    job.write_text(good)
    wait_for("the diagnostic to go", lambda: "E030" not in text(b, "#diags") and not node(b, "#canvas", "pid2"),
             timeout=5)
    took = time.monotonic() - t0
    print(f"fix to clean page: {took:.2f} s")
    assert took < 1.0
    assert "none in jobs/move_to.job.yaml" in text(b, "#diag-count")


def test_names_and_strings_are_escaped(workbench, browser, tmp_path):
    (tmp_path / "jobs").mkdir()
    (tmp_path / "onika.yaml").write_text("kind: project\nsearch: [jobs]\n")
    evil = "<script>window.__pwned = 1</script> \"double\" & 'single' <img src=x onerror=\"window.__pwned = 2\">"
    (tmp_path / "jobs" / "xss.job.yaml").write_text(
        "kind: job\nname: xss\nsummary: " + json.dumps(evil) + "\ntasks:\n"
        "  - task: robot\n    module: robot_mujoco\n    set: {model: \"<script>window.__pwned = 3</script>.urdf\"}\n"
        "  - task: bad\n    module: \"<script>window.__pwned = 4</script>\"\n"
        "post:\n  until: never\n  timeout: 5\n")
    (tmp_path / "jobs" / "quoted.job.yaml").write_text(
        "kind: job\nname: quoted\nsummary: " + json.dumps(evil) + "\ntasks:\n"
        "  - task: robot\n    module: robot_mujoco\n    set: {model: \"a'b\\\"<script>window.__pwned = 5</script>.urdf\"}\n"
        "post:\n  until: never\n  timeout: 5\n")
    w = workbench(["."], cwd=tmp_path)
    b = browser
    open_page(b, w)
    click(b, 'a.doc[data-id="jobs/xss.job.yaml"]')
    wait_for("the diagnostic", lambda: "E005" in text(b, "#diags"))
    assert "<script>window.__pwned = 4</script>" in text(b, "#diags")     # shown as text
    click(b, 'a.doc[data-id="jobs/quoted.job.yaml"]')
    wait_for("the picture", lambda: text(b, "#canvas-title") == "job quoted" and node(b, "#canvas", "robot"))
    svg_text = js(b, "return document.querySelector('#canvas svg').textContent")
    assert "<script>window.__pwned = 1</script>" in svg_text and "\"double\" & 'single'" in svg_text
    assert js(b, "return document.querySelectorAll('#canvas script, #diags script, #canvas img, #diags img').length") == 0
    time.sleep(0.3)
    assert js(b, "return window.__pwned === undefined"), "a document's text ran as a script"


# --- the running tour -------------------------------------------------------------------

def test_attached_to_the_running_tour(workbench, browser, exes, tmp_path):
    # the last job (home) runs for 9 s (its timeout is 10 s), to leave time for the logger's toggle
    prog, sock = start(exes["tour"], tmp_path, "--realtime", "--set", "traj.duration=3",
                         "--set", "home.duration=9")
    try:
        w = workbench([TOUR, "--attach", sock])
        b = browser
        open_page(b, w)
        wait_for("the attachment", lambda: "on" in attr(b, "#conn", "class"))
        assert "attached: tour (realtime clock)" == text(b, "#conn")
        wait_for("the tour's strip", lambda: text(b, "#strip-title") == "application tour")
        # the strip marks the running job, and the mark moves on as the program runs
        first = wait_for("the running icon", lambda: current_icon(b))
        seen = {first}
        wait_for("the running icon to move on", lambda: seen.add(current_icon(b)) or len(seen - {None}) >= 2, timeout=20)
        # the canvas follows the running job: its tasks, coloured by state, with their wires
        wait_for("the canvas of home", lambda: text(b, "#canvas-title") == "job home", timeout=30)
        assert current_icon(b) == "s0/10"
        wait_for("task states", lambda: state_of(b, "ctl") == "on" and state_of(b, "log") == "on")
        assert js(b, "return document.querySelectorAll('#canvas g.edge').length") >= 8
        label = js(b, "return [...document.querySelectorAll('#canvas .ov-label')].map(t => t.textContent)")
        assert any(l.startswith("on · cycle ") for l in label), label
        # the controller's omega, from its panel
        click_node(b, "#canvas", "ctl")
        kp = wait_for("the omega field", lambda: css(b, "#mod-omega"))[0]
        assert text(b, "#now-omega") == "30 rad/s"
        kp.clear()
        kp.send_keys("1e9")
        click(b, "#set-omega")
        assert "above omega's maximum" in wait_for("the range check", lambda: text(b, "#task-reply"))
        kp = css(b, "#mod-omega")[0]
        kp.clear()
        kp.send_keys("25")
        click(b, "#set-omega")
        wait_for("the reply", lambda: "set ctl.omega: done at cycle" in text(b, "#task-reply"))
        wait_for("the new value in the status", lambda: text(b, "#now-omega") == "25 rad/s")
        # the logger off, then on
        click_node(b, "#canvas", "log")
        wait_for("the logger's panel", lambda: text(b, "#task-name") == "log" and text(b, "#task-toggle") == "Turn off")
        click(b, "#task-toggle")
        wait_for("the logger off", lambda: state_of(b, "log") == "off" and text(b, "#task-toggle") == "Turn on")
        click(b, "#task-toggle")
        wait_for("the logger on", lambda: state_of(b, "log") == "on" and text(b, "#task-toggle") == "Turn off")
        # every action is in the event list, with its time and cycle
        events = texts(b, "#events li")
        for what in ("set ctl.omega = 25: done", "off log: done", "on log: done"):
            e = next((x for x in events if what in x), None)
            assert e is not None and e.startswith("t = ") and ", cycle " in e, (what, events)
        assert any("arm: hold -> move_to" in e for e in events)
        # the live plot has samples
        wait_for("plotted samples", lambda: js(b, "return PLOT && PLOT.series.length > 0 && PLOT.series[0].points.length > 10"))
        b.execute_script("window.scrollTo(0, 0)")
        shot = tmp_path / "workbench.png"
        b.save_screenshot(str(shot))
        if os.environ.get("ONIKA_UPDATE_DOCS") == "1":
            shutil.copy(shot, ROOT / "docs" / "workbench.png")
        # detach, and attach again from the page's connect box
        click(b, "#detach-btn")
        wait_for("the detachment", lambda: text(b, "#conn") == "not attached" and "detached from the page" in text(b, "#banner"))
        assert not node(b, "#strip", "s0/10").get_attribute("class").count("current")
        addr = css(b, "#address")[0]
        addr.clear()
        addr.send_keys(str(sock))
        click(b, "#attach-btn")
        wait_for("the attachment again", lambda: text(b, "#conn") == "attached: tour (realtime clock)")
        wait_for("the running icon again", lambda: current_icon(b) == "s0/10")
        # stop: the program ends, and the page says so and stays usable
        click(b, "#stop")
        assert prog.wait(15) == 143
        wait_for("the page to see the program go", lambda: "lost the program" in text(b, "#banner"), timeout=15)
        assert text(b, "#conn") == "not attached"
        click(b, 'a.doc[data-id="examples/jobs/move_to.job.yaml"]')
        wait_for("another document", lambda: text(b, "#canvas-title") == "job move_to")
    finally:
        if prog.poll() is None:
            prog.kill()
            prog.wait()
        print("tour:", prog.returncode, prog.stdout.read()[-2000:], prog.stderr.read()[-2000:])


def test_two_subsystems(workbench, browser, exes, tmp_path):
    """two_arms: a running icon in every row of the strip, and the canvas of
    the subsystem chosen (right's tasks are split by its settings: pid@right)."""
    prog, sock = start(exes["two_arms"], tmp_path, "--realtime", "--set", "traj.duration=8",
                       "--set", "traj@right.duration=8")
    try:
        w = workbench([TWO_ARMS, "--attach", sock])
        b = browser
        open_page(b, w)
        wait_for("a running icon in each row", lambda: js(b, "return document.querySelectorAll("
                                                             "'#strip g.node.current').length") == 3)
        assert js(b, "return [...document.querySelectorAll('#strip g.node.current')].map("
                     "g => g.querySelector('title').textContent).sort()") == ["s0/0", "s1/0", "s2/0"]
        wait_for("the canvas of left's job", lambda: text(b, "#canvas-title") == "job arm_move_to"
                 and state_of(b, "pid") == "on")
        assert js(b, "return !document.getElementById('subsystem').hidden")
        js(b, "const s = document.getElementById('subsystem'); s.value = 'right'; "
              "s.dispatchEvent(new Event('change'))")
        click_node(b, "#canvas", "pid")
        wait_for("right's pid", lambda: text(b, "#task-name") == "pid@right" and text(b, "#now-kp") == "300, 300, 300 N*m/rad")
        assert state_of(b, "pid") == "on" and state_of(b, "traj") == "on"
    finally:
        if prog.poll() is None:
            prog.kill()
            prog.wait()


# --- the faulty application ---------------------------------------------------------------

def test_a_suspended_task_is_cleared(workbench, browser, exes, tmp_path):
    prog, sock = start(exes["faulty_wait"], tmp_path, *FAULT_ARGS)
    try:
        w = workbench([FAULTS / "faulty_wait.app.yaml", "--attach", sock])
        b = browser
        open_page(b, w)
        wait_for("the faulty job's canvas", lambda: text(b, "#canvas-title") == "job faulty_move_wait", timeout=30)
        wait_for("the suspended task", lambda: state_of(b, "fault") == "error")
        colour = js(b, "const g = [...document.querySelectorAll('#canvas g.node')].find(g => "
                       "g.querySelector('title').textContent === 'fault'); return g.querySelector('rect.ov').getAttribute('stroke')")
        assert colour == "#c00000"
        assert "waiting for the operator" in text(b, "#live-jobs")
        click_node(b, "#canvas", "fault")
        wait_for("the clear button", lambda: js(b, "const c = document.getElementById('task-clear'); "
                                                    "return c && !c.hidden"))
        b.save_screenshot(str(tmp_path / "suspended.png"))
        click(b, "#task-clear")
        wait_for("the clear's reply", lambda: "clear fault: done" in text(b, "#task-reply"))
        assert prog.wait(30) == 0
        assert "application complete" in prog.stdout.read()
        wait_for("the page to see the end", lambda: "lost the program" in text(b, "#banner"), timeout=15)
        assert any("clear fault: done" in e for e in texts(b, "#events li"))
    finally:
        if prog.poll() is None:
            prog.kill()
            prog.wait()


# --- a finished run -------------------------------------------------------------------------

def test_a_finished_run(workbench, browser, exes, tmp_path):
    """faulty_wait logged and rendered; its clear sent by a client; then
    `onika view RUN.csv --frames DIR`."""
    from onika.client import Client
    prog, sock = start(exes["faulty_wait"], tmp_path, *FAULT_ARGS, "--log", "run.csv", "--render", "frames",
                       "--render-rate", "20", "--render-at-transitions")
    try:
        with Client(str(sock)) as c:
            wait_for("the wait", lambda: c.status()["subsystems"][0]["waiting"], timeout=30)
            c.set("pid@faulty_move_wait.kp", 350)
            c.clear("fault")
        assert prog.wait(60) == 0
    finally:
        if prog.poll() is None:
            prog.kill()
            prog.wait()
    frames = sorted(p.name for p in (tmp_path / "frames").glob("*.png"))
    assert len(frames) >= 2, frames
    w = workbench([tmp_path / "run.csv", "--frames", tmp_path / "frames"], cwd=ROOT)
    b = browser
    open_page(b, w)
    wait_for("the run's plot", lambda: text(b, "#plot-title") == "Run run.csv")
    assert "faulty_wait, simulated clock" in text(b, "#plot-info")
    events = texts(b, "#events li")
    assert any("arm: clean_move -> faulty_move_wait" in e for e in events), events
    assert any("set pid@faulty_move_wait.kp = 350: done" in e for e in events), events
    assert any(e.startswith("t = ") and "clear fault: done" in e for e in events), events
    wait_for("plotted lines", lambda: js(b, "return PLOT && PLOT.series.length >= 3"))
    labels = js(b, "return PLOT.marks.map(m => m.label)")
    assert "faulty_move_wait" in labels and labels.count("clear fault") == 1, labels
    # the frame under the cursor follows it
    canvas = css(b, "#plot")[0]
    width = canvas.size["width"]
    seen = set()
    for x in (0.1, 0.5, 0.95):
        ActionChains(b).move_to_element_with_offset(canvas, int(width * (x - 0.5)), 0).perform()
        time.sleep(0.2)
        seen.add(attr(b, "#frame", "src"))
    assert len(seen) >= 2, seen
    img_ok = js(b, "const i = document.getElementById('frame'); return i.complete && i.naturalWidth > 0")
    assert img_ok, "the frame did not load"
    assert "t = " in text(b, "#frame-cap")
