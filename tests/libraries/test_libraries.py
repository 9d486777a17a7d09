"""Module libraries from other sites (compiler/onika/libraries.py): a bare
git repository made here holds a module (descriptor and C source) and a
job; a project lists it under onika.yaml's `libraries:` and has an
application of that job. It is reached through `git daemon` on 127.0.0.1
(git://) and through file://.

What is asserted: onika fetch locks the upstream commit and its content
hash; onika build then compiles and links the library's module offline
(the daemon stopped) and the program runs; a branch that moved upstream
is refused (E184) and the old commit stays in use until --update; a
tampered cache is refused (E183) naming both hashes, and fetch repairs it;
a name that a library and the project (or two libraries) define is E011;
no lock (E181), a cleared cache (E182), an unknown revision or an
unreachable site (E185) say what to do.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import time
from pathlib import Path

import pytest

from conftest import run_onika
from onika.libraries import tree_hash

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")

GIT = ["git", "-c", "user.name=onika-test", "-c", "user.email=test@onika.invalid", "-c", "init.defaultBranch=main"]

MODULE = """\
kind: module
name: lib_pulse
summary: Raises pulse_done once a duration has passed since the job started.
timing: periodic
frequency: 100
ports:
  - {var: pulse_done, type: bool, mode: out-var}
modifiers:
  - {name: duration, type: double, default: 0.05, unit: s, summary: How long to wait.}
build:
  sources: [lib_pulse.c]
"""

SOURCE = """\
#include "lib_pulse.ports.h"

static double t0; /* time of On (s) */

int lib_pulse_init(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int lib_pulse_on(onk_ctx *ctx) { t0 = ctx->time_s; return ONK_OK; }
int lib_pulse_cycle(onk_ctx *ctx)
{
    lib_pulse_pulse_done(ctx)[0] = ctx->time_s - t0 + 1e-9 >= onk_mod(ctx, lib_pulse_MOD_duration, 0);
    return ONK_OK;
}
int lib_pulse_off(onk_ctx *ctx) { lib_pulse_pulse_done(ctx)[0] = 0; return ONK_OK; }
int lib_pulse_kill(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int lib_pulse_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int lib_pulse_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
"""

JOB = """\
kind: job
name: pulse
summary: {summary}
tasks:
  - {{task: p, module: lib_pulse, set: {{duration: {duration}}}}}
post:
  until: pulse_done
  timeout: 1
"""

APP = """\
kind: application
name: waiter
subsystems:
  - name: main
    icons:
      - job: pulse
"""


def git(*args, cwd: Path) -> str:
    return subprocess.run([*GIT, *args], cwd=cwd, check=True, capture_output=True, text=True).stdout.strip()


class Upstream:
    """A library's repository: a work tree (work/) pushed to a bare one (lib.git)."""

    def __init__(self, root: Path):
        self.root = root
        self.work = root / "work"
        self.bare = root / "lib.git"
        (self.work / "pulse").mkdir(parents=True)
        git("init", "--quiet", cwd=self.work)
        (self.work / "pulse" / "lib_pulse.module.yaml").write_text(MODULE)
        (self.work / "pulse" / "lib_pulse.c").write_text(SOURCE)
        self.change("one pulse", 0.05)
        git("init", "--quiet", "--bare", str(self.bare), cwd=root)
        git("push", "--quiet", str(self.bare), "main", cwd=self.work)

    def change(self, summary: str, duration: float) -> None:
        (self.work / "pulse.job.yaml").write_text(JOB.format(summary=summary, duration=duration))
        git("add", "-A", cwd=self.work)
        git("commit", "--quiet", "-m", summary, cwd=self.work)

    def push(self, summary: str, duration: float) -> str:
        self.change(summary, duration)
        git("push", "--quiet", str(self.bare), "main", cwd=self.work)
        return self.head()

    def head(self) -> str:
        return git("rev-parse", "main", cwd=self.bare)

    @property
    def file_url(self) -> str:
        return self.bare.as_uri()


class Daemon:
    """git daemon serving the upstream's folder on 127.0.0.1, at a free port."""

    def __init__(self, base: Path):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.port = s.getsockname()[1]
        self.proc = subprocess.Popen(["git", "daemon", "--reuseaddr", "--export-all", f"--base-path={base}",
                                      "--listen=127.0.0.1", f"--port={self.port}", str(base)],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 10
        while True:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                break
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    self.stop()
                    pytest.fail(f"git daemon did not start: {self.proc.stderr.read().decode(errors='replace')}")
                time.sleep(0.05)

    def url(self, name: str) -> str:
        return f"git://127.0.0.1:{self.port}/{name}"

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc.stderr.close()


@pytest.fixture
def upstream(tmp_path) -> Upstream:
    return Upstream(tmp_path / "site")


@pytest.fixture
def daemon(upstream):
    d = Daemon(upstream.root)
    yield d
    d.stop()


def project(tmp_path: Path, *libraries: tuple[str, str, str]) -> Path:
    p = tmp_path / "proj"
    (p / "apps").mkdir(parents=True, exist_ok=True)
    entries = "".join(f"  - {{name: {n}, url: \"{u}\", revision: {r}}}\n" for n, u, r in libraries)
    (p / "onika.yaml").write_text(f"kind: project\nsearch: [apps]\nlibraries:\n{entries}")
    (p / "apps" / "waiter.app.yaml").write_text(APP)
    return p


def onika(args, proj: Path, cache: Path, **kw):
    return run_onika(args, cwd=proj, env_extra={"ONIKA_CACHE": str(cache)}, **kw)


def lock(proj: Path) -> dict[str, str]:
    text = (proj / "onika.lock").read_text()
    return dict(re.findall(r'^\s+(?:- )?(\w+): "([^"]*)"', text, re.M))


def cached(cache: Path) -> Path:
    (folder,) = [p for p in cache.glob("pulse-*/*") if p.is_dir()]
    return folder


def test_fetch_over_git_daemon_locks_then_builds_and_runs_offline(tmp_path, upstream, daemon):
    proj = project(tmp_path, ("pulse", daemon.url("lib.git"), "main"))
    cache = tmp_path / "cache"
    r = onika(["fetch"], proj, cache)
    assert r.returncode == 0, r.stderr
    got = lock(proj)
    assert got["url"] == daemon.url("lib.git") and got["revision"] == "main"
    assert got["commit"] == upstream.head()
    checkout = tmp_path / "checkout"   # the same commit, checked out by git on its own, has the same hash
    git("clone", "--quiet", upstream.file_url, str(checkout), cwd=tmp_path)
    shutil.rmtree(checkout / ".git")
    assert got["content"] == tree_hash(checkout) == tree_hash(cached(cache))
    daemon.stop()   # offline from here on
    out = tmp_path / "out"
    r = onika(["build", "apps/waiter.app.yaml", "-o", out], proj, cache, timeout=120)
    assert r.returncode == 0, r.stderr
    run = subprocess.run([str(out / "waiter")], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "main: pulse -> done" in run.stdout
    r = onika(["libraries", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 0, r.stderr
    row = next(ln for ln in r.stdout.splitlines() if "lib_pulse" in ln).split()
    assert row[:4] == ["module", "lib_pulse", "library", "pulse"], r.stdout
    assert f"({daemon.url('lib.git')} at {got['commit'][:12]})" in r.stdout
    assert "pulse:pulse/lib_pulse.module.yaml" in r.stdout
    assert re.search(r"application\s+waiter\s+project\s+apps/waiter.app.yaml", r.stdout), r.stdout
    r = onika(["fetch"], proj, cache)   # the site is gone: fetch says so, the lock stays
    assert r.returncode == 1 and "error[E185]" in r.stderr and "git could not fetch" in r.stderr, r.stderr
    assert lock(proj) == got


@pytest.mark.parametrize("transport", ["git", "file"])
def test_a_moved_branch_is_refused_until_update(tmp_path, upstream, daemon, transport):
    url = daemon.url("lib.git") if transport == "git" else upstream.file_url
    proj = project(tmp_path, ("pulse", url, "main"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0
    first = lock(proj)
    new = upstream.push("two pulses", 0.1)
    r = onika(["fetch"], proj, cache)
    assert r.returncode == 1
    assert "error[E184]" in r.stderr and first["commit"] in r.stderr and new in r.stderr, r.stderr
    assert "onika fetch --update" in r.stderr
    assert lock(proj) == first
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)   # the locked commit stays in use
    assert r.returncode == 0, r.stderr
    r = onika(["libraries", "apps/waiter.app.yaml"], proj, cache)
    assert first["commit"][:12] in r.stdout and new[:12] not in r.stdout, r.stdout
    r = onika(["fetch", "--update"], proj, cache)
    assert r.returncode == 0, r.stderr
    assert lock(proj)["commit"] == new and lock(proj)["content"] != first["content"]
    r = onika(["fetch"], proj, cache)   # nothing moved since
    assert r.returncode == 0 and "E184" not in r.stderr, r.stderr


def test_a_tampered_cache_is_refused_naming_both_hashes(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0
    locked = lock(proj)["content"]
    source = cached(cache) / "pulse" / "lib_pulse.c"
    source.write_text(source.read_text().replace("1e-9", "1e-3"))
    tampered = tree_hash(cached(cache))
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 1
    assert re.search(r"onika.yaml:4:5: error\[E183\]: library 'pulse': the cached copy .* does not match", r.stderr)
    assert locked in r.stderr and tampered in r.stderr and tampered != locked, r.stderr
    r = onika(["build", "apps/waiter.app.yaml", "-o", tmp_path / "out"], proj, cache)
    assert r.returncode == 1 and "error[E183]" in r.stderr
    r = onika(["fetch"], proj, cache)   # checks the locked commit out again
    assert r.returncode == 0 and "checked out again" in r.stderr, r.stderr
    assert "1e-9" in source.read_text()
    (cached(cache) / "extra.job.yaml").write_text("kind: job\n")   # an added file is tampering too
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 1 and "error[E183]" in r.stderr


def test_a_name_from_a_library_and_the_project_is_ambiguous(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0
    (proj / "apps" / "pulse.job.yaml").write_text(JOB.format(summary="mine", duration=0.2))
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 1
    assert "error[E011]: job name 'pulse' is ambiguous: 2 files define it" in r.stderr, r.stderr
    assert f"defined here (library 'pulse', {upstream.file_url} at {lock(proj)['commit'][:12]})" in r.stderr


def test_a_name_from_two_libraries_is_ambiguous(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"), ("again", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0, "two names for one repository are two libraries"
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 1
    assert "error[E011]: job name 'pulse' is ambiguous" in r.stderr, r.stderr
    assert "defined here (library 'pulse'" in r.stderr and "defined here (library 'again'" in r.stderr


def test_without_a_lock_or_the_cache_check_says_to_fetch(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 1
    assert "onika.yaml:4:5: error[E181]: library 'pulse' is not locked: there is no onika.lock" in r.stderr
    assert "run 'onika fetch'" in r.stderr
    assert onika(["fetch"], proj, cache).returncode == 0
    shutil.rmtree(cache / [p.name for p in cache.glob("pulse-*")][0])
    r = onika(["run", "apps/waiter.app.yaml", "-o", tmp_path / "out"], proj, cache)
    assert r.returncode == 1
    assert "error[E182]: library 'pulse' (commit" in r.stderr and "run 'onika fetch'" in r.stderr, r.stderr
    r = onika(["fetch"], proj, cache)   # the locked commit comes back, not a newer one
    upstream.push("later", 0.1)
    assert r.returncode == 0
    r = onika(["run", "apps/waiter.app.yaml", "-o", tmp_path / "out"], proj, cache, timeout=120)
    assert r.returncode == 0 and "main: pulse -> done" in r.stdout, r.stderr
    (proj / "onika.yaml").write_text((proj / "onika.yaml").read_text().replace("revision: main", "revision: v1"))
    r = onika(["check", "apps/waiter.app.yaml"], proj, cache)
    assert r.returncode == 1 and "error[E181]: library 'pulse' is locked for revision 'main'" in r.stderr


def test_a_revision_the_repository_lacks_is_E185(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "no-such-branch"))
    cache = tmp_path / "cache"
    r = onika(["fetch"], proj, cache)
    assert r.returncode == 1
    col = (proj / "onika.yaml").read_text().splitlines()[3].index("no-such-branch") + 1
    assert f"onika.yaml:4:{col}: error[E185]: library 'pulse'" in r.stderr, r.stderr
    assert "has no branch, tag or commit 'no-such-branch'" in r.stderr


def test_a_tag_and_a_commit_are_revisions(tmp_path, upstream):
    first = upstream.head()
    git("tag", "v1", cwd=upstream.work)
    git("push", "--quiet", str(upstream.bare), "v1", cwd=upstream.work)
    upstream.push("two pulses", 0.1)
    proj = project(tmp_path, ("pulse", upstream.file_url, "v1"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0
    assert lock(proj)["commit"] == first
    (proj / "onika.yaml").write_text((proj / "onika.yaml").read_text().replace("revision: v1", f"revision: {first}"))
    r = onika(["fetch"], proj, cache)
    assert r.returncode == 0, r.stderr
    assert lock(proj)["commit"] == first and lock(proj)["revision"] == first


def test_the_lexicon_shows_where_a_library_module_comes_from(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0
    commit = lock(proj)["commit"][:12]
    r = onika(["lexicon", "pulse"], proj, cache)
    assert r.returncode == 0, r.stderr
    labelled = [ln for ln in r.stdout.splitlines() if "[library " in ln]
    assert len(labelled) == 1 and labelled[0].split()[:2] == ["x", "lib_pulse"], r.stdout
    assert labelled[0].endswith(f"[library pulse at {commit}]")
    r = onika(["draw", "--lexicon", "pulse", "-o", tmp_path / "lex.svg"], proj, cache)
    assert r.returncode == 0, r.stderr
    svg = (tmp_path / "lex.svg").read_text()
    assert svg.count(f"\u2913 library pulse at {commit}") == 1 and svg.count("\u2913") == 1
    title = svg.index(">lib_pulse</text>")
    assert title < svg.index("\u2913 library pulse") < title + 400, "the label sits under the module's title"


def test_onika_libraries_lists_the_project_s_libraries_and_their_state(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    r = onika(["libraries"], proj, cache)
    assert r.returncode == 1 and "error[E181]" in r.stderr
    assert "pulse  " + upstream.file_url + "  revision main\n      not usable" in r.stdout, r.stdout
    assert onika(["fetch"], proj, cache).returncode == 0
    r = onika(["libraries", "."], proj, cache)
    assert r.returncode == 0, r.stderr
    got = lock(proj)
    assert f"commit {got['commit']}, content {got['content']} (matches the cache)" in r.stdout, r.stdout
    assert r.stdout.rstrip().endswith(": 1 job, 1 module"), r.stdout


def test_onika_libraries_app_names_each_origin(tmp_path, upstream):
    proj = project(tmp_path, ("pulse", upstream.file_url, "main"))
    cache = tmp_path / "cache"
    assert onika(["fetch"], proj, cache).returncode == 0
    (proj / "apps" / "tick.job.yaml").write_text("kind: job\nname: tick\nsummary: Wait.\ntasks:\n"
                                                 "  - {task: t, module: timer}\npost:\n  until: timer_done\n"
                                                 "  timeout: 1\n")
    (proj / "apps" / "both.app.yaml").write_text("kind: application\nname: both\nsubsystems:\n  - name: main\n"
                                                 "    icons:\n      - job: pulse\n      - job: tick\n"
                                                 "      - {object: duration, value: 0.1}\n")
    r = onika(["libraries", "both"], proj, cache)
    assert r.returncode == 0, r.stderr
    rows = {tuple(ln.split()[:3]) for ln in r.stdout.splitlines()[1:]}
    assert rows == {("application", "both", "project"), ("job", "tick", "project"), ("job", "pulse", "library"),
                    ("module", "lib_pulse", "library"), ("module", "timer", "onika"),
                    ("object", "type", "duration")}, r.stdout
    assert re.search(r"object type\s+duration\s+onika\s+\S+core\.types\.yaml$", r.stdout, re.M), r.stdout


def test_fetch_without_libraries_writes_no_lock(tmp_path):
    (tmp_path / "onika.yaml").write_text("kind: project\nsearch: []\n")
    r = onika(["fetch"], tmp_path, tmp_path / "cache")
    assert r.returncode == 0 and "lists no libraries: nothing to fetch" in r.stderr, r.stderr
    assert not (tmp_path / "onika.lock").exists() and not (tmp_path / "cache").exists()
