#!/usr/bin/env python3
"""Onika's benchmark suite (issue 7): the executive and the compiler, each
measured side by side with what it is compared with, in one run.

    .venv/bin/python tests/bench/bench.py           # the full run (make bench), a few minutes
    .venv/bin/python tests/bench/bench.py --quick   # only checks that every benchmark works

Every figure is printed as

    FIGURE n <what>: measured ratio X (goal <= G) PASS|MISS

followed by detail lines (absolute times, sample counts, the comparison).
There are no timed pass/fail tests: A and B run alternately in one process
(A, B, A, B, ...), and the ratio is of their medians.  --quick runs
everything with tiny sizes and says nothing about speed (its PASS/MISS are
meaningless).  See tests/bench/README.md.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import platform
import shlex
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent.parent
sys.path.insert(0, str(ROOT / "compiler"))
sys.path.insert(0, str(BENCH))

import gen  # noqa: E402
from onika.build import C_FLAGS, CXX_FLAGS, RUNTIME_LIBS  # noqa: E402
from onika.check import Workspace  # noqa: E402
from onika.emit import module_header, program_c  # noqa: E402
from onika.plan import make_plan  # noqa: E402

RUNTIME = ROOT / "runtime"
CC = os.environ.get("CC", "cc")
CXX = os.environ.get("CXX", "c++")
WRAPPED = ["onkm_robot_mujoco_cycle", "onkm_bench_plant_cycle", "onkm_bs0_cycle", "clock_nanosleep", "mj_step"]
ARM = {k: str(v) for k, v in gen.ROBOTS.items()}
ROS2_SWITCH_MS = (44, 47)   # issue 7: a ros2_control controller switch blocking a 1 kHz loop


def log(msg: str) -> None:
    sys.stderr.write(msg + "\n")
    sys.stderr.flush()


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise SystemExit(f"bench: command failed ({r.returncode}): {' '.join(shlex.quote(c) for c in cmd)}\n"
                         f"{r.stdout}{r.stderr}")
    return r


def pkg_config(pkgs: list[str], flag: str) -> list[str]:
    return shlex.split(run(["pkg-config", flag, *pkgs]).stdout) if pkgs else []


def onika_env(build: Path) -> dict:
    return {**os.environ, "ONIKA_PATH": f"{BENCH / 'modules'}:{build / 'docs' / 'modules'}"}


def load_app(path: Path, build: Path):
    """Check an application in process; returns (workspace, app) or exits on a diagnostic."""
    ws = Workspace([path], env=onika_env(build))
    app = ws.check_file(path.resolve())
    if app is None or ws.rep.error_count:
        raise SystemExit(f"bench: {path} does not check:\n" +
                         "\n".join(f"{d.pos}: {d.severity} {d.code}: {d.message}" for d in ws.rep.items))
    return ws, app


def write_if_changed(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def stale(obj: Path, deps: list[Path]) -> bool:
    if not obj.exists():
        return True
    t = obj.stat().st_mtime
    return any(d.stat().st_mtime > t for d in deps)


# --------------------------------------------------------------------------- build

def build_harness(build: Path, n_switches: int) -> tuple[Path, dict]:
    """Generate the documents and the programs, compile everything once, link
    one harness.  Returns (executable, {app: [task names]})."""
    t0 = time.perf_counter()
    run(["make", "-s", "-C", str(RUNTIME)])
    lib = RUNTIME / "build" / "libonika_rt.a"
    docs = build / "docs"
    made = gen.write_documents(docs, n_switches=n_switches)
    hdir, inc, obj = build / "harness", build / "include", build / "obj"
    hdir.mkdir(parents=True, exist_ok=True)
    modules: dict[str, object] = {}
    tasks: dict[str, list[str]] = {}
    for name in made["apps"]:
        path = docs / f"{name}.app.yaml"
        ws, app = load_app(path, build)
        # paths (the robot model) relative to the harness's folder, where the program runs from
        plan = make_plan(app, ws.shown(path.resolve()), str(hdir.resolve()), ws.rep)
        if plan is None:
            raise SystemExit(f"bench: no plan for {name}")
        write_if_changed(build / "gen" / f"{name}.c", program_c(plan))
        tasks[name] = [t.name for t in plan.tasks]
        for m in plan.modules:
            modules[m.name] = m
    for m in modules.values():
        write_if_changed(inc / f"{m.name}.ports.h", module_header(m))
    write_if_changed(hdir / "progs.h", "#define BENCH_PROGS " + " ".join(f"X({a})" for a in made["apps"]) + "\n")
    hdr = RUNTIME / "include" / "onika.h"
    includes = ["-I", str(RUNTIME / "include"), "-I", str(inc)]
    jobs = []   # (cmd, obj, deps)
    stage_srcs = []
    libs, pkgs = ["-lmujoco"], []
    for m in sorted(modules.values(), key=lambda m: m.name):
        mdir = Path(m.dir)
        if m.name.startswith("bs") and m.name[2:].isdigit():
            stage_srcs.append(mdir / m.sources[0])
            continue
        cflags = pkg_config(list(m.pkg_config), "--cflags")
        pkgs += [p for p in m.pkg_config if p not in pkgs]
        libs += [f"-l{x}" for x in m.libraries if f"-l{x}" not in libs]
        for src in m.sources:
            cxx = not src.endswith(".c")
            o = obj / m.name / (Path(src).name + ".o")
            jobs.append(([CXX if cxx else CC, *(CXX_FLAGS if cxx else C_FLAGS), *includes, *cflags, "-c",
                          str(mdir / src), "-o", str(o)], o, [mdir / src, inc / f"{m.name}.ports.h", hdr]))
    # The synthetic modules bs0.. in one translation unit (one compiler call instead of dozens).
    unity = obj / "stages.c"
    write_if_changed(unity, "".join(f'#include "{s}"\n' for s in stage_srcs))
    jobs.append(([CC, *C_FLAGS, *includes, "-c", str(unity), "-o", str(obj / "stages.o")], obj / "stages.o",
                 [unity, hdr, *stage_srcs]))
    for name in made["apps"]:
        src = build / "gen" / f"{name}.c"
        jobs.append(([CC, *C_FLAGS, *includes, f"-Dmain=onk_main_{name}", f"-Donk_generated_program={name}",
                      "-c", str(src), "-o", str(obj / f"{name}.o")], obj / f"{name}.o", [src, hdr]))
    for src in ("harness.c", "hand_loops.c", "op_client.c"):
        s = BENCH / "harness" / src
        jobs.append(([CC, *C_FLAGS, "-Wno-missing-field-initializers", *includes, "-I", str(hdir), "-c", str(s),
                      "-o", str(obj / (src + ".o"))], obj / (src + ".o"), [s, hdr, hdir / "progs.h", BENCH / "harness" / "op_client.h"]))
    stale_jobs = [(cmd, o) for cmd, o, deps in jobs if stale(o, deps)]
    if os.environ.get("BENCH_VERBOSE"):
        log("bench: compiling " + " ".join(o.name for _, o in stale_jobs))
    for _, o in stale_jobs:
        o.parent.mkdir(parents=True, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max(2, os.cpu_count() or 2)) as ex:
        list(ex.map(lambda j: run(j[0]), stale_jobs))
    exe = hdir / "harness"
    objs = [str(o) for _, o, _ in jobs]
    run([CXX, "-o", str(exe), *objs, str(lib), *libs, *pkg_config(pkgs, "--libs"), *RUNTIME_LIBS,
         *[f"-Wl,--wrap={w}" for w in WRAPPED]])
    log(f"bench: built {exe.relative_to(ROOT)} ({len(stale_jobs)} compiler runs, {time.perf_counter() - t0:.1f} s)")
    return exe, tasks


# --------------------------------------------------------------------------- measuring

PROCS = 3  # the repetitions of a comparison are split over this many harness processes


def harness(exe: Path, reps: int, n: int, runners: list[str], time_mjstep: bool = False,
            record_forces: bool = False) -> list[list[dict]]:
    """Run the runners alternately (A, B, A, B, ...); returns, per runner,
    its records (one per repetition, each tagged with its process in
    "proc").  The repetitions are split over up to PROCS processes, one
    after the other: this machine's speed can change from one process to
    the next while staying steady within one (seen here: the same binary at
    1a 1.15 in one process, 1.44 in the next), and one process would stand
    for one of those states only.  record_forces: every gen: run records
    the joint forces it applies, for a replay: runner after it (in the
    same process)."""
    out = exe.parent / "out.jsonl"
    env = {**os.environ, **({"BENCH_TIME_MJSTEP": "1"} if time_mjstep else {}),
           **({"BENCH_RECORD_FORCES": "1"} if record_forces else {})}
    procs = min(PROCS, reps)
    recs: list[list[dict]] = [[] for _ in runners]
    for k in range(procs):
        share = reps // procs + (k < reps % procs)
        run([str(exe), "run", str(out), str(share), str(n), *runners], cwd=str(exe.parent), env=env)
        for line in out.read_text().splitlines():
            r = json.loads(line)
            r["proc"] = k
            recs[r["runner"]].append(r)
    return recs


def detail_per_process(ra: list[dict], rb: list[dict], per_a: int = 1, per_b: int = 1) -> None:
    """A detail line with the ratio of medians A / B in each process (none
    for a single process): their spread shows how much the machine's state
    moved the figure."""
    procs = sorted({r["proc"] for r in ra})
    if len(procs) < 2:
        return
    rs = []
    for k in procs:
        sa = samples([r for r in ra if r["proc"] == k])
        sb = samples([r for r in rb if r["proc"] == k])
        rs.append(statistics.median(sa) / per_a / (statistics.median(sb) / per_b))
    detail(f"per process ({len(procs)} processes, one after the other): " + ", ".join(f"{r:.3f}" for r in rs))


SKIP = 5   # first ticks of every repetition left out (warm-up)


def samples(recs: list[dict]) -> list[int]:
    return [x for r in recs for x in r["d"][SKIP:]]


def pct(xs: list[float], p: float) -> float:
    xs = sorted(xs)
    if not xs:
        return float("nan")
    k = min(len(xs) - 1, max(0, int(-(-p * len(xs) // 100)) - 1))   # nearest rank
    return xs[k]


def us(ns: float) -> str:
    return f"{ns / 1000:.3f} us"


FIGURES: list[tuple[str, float, float, str]] = []   # (name, value, goal, "<="|">=")


def figure(name: str, value: float, goal: float, op: str = "<=") -> None:
    """goal = inf: a figure reported without a goal."""
    FIGURES.append((name, value, goal, op))
    if goal == float("inf"):
        print(f"FIGURE {name}: measured ratio {value:.3f} (no goal)", flush=True)
        return
    ok = value <= goal if op == "<=" else value >= goal
    print(f"FIGURE {name}: measured ratio {value:.3f} (goal {op} {goal:g}) {'PASS' if ok else 'MISS'}", flush=True)


def detail(msg: str) -> None:
    print(f"    {msg}", flush=True)


def check_rc(recs, allowed=(0, 5)):
    for r in recs:
        if r["rc"] not in allowed:
            raise SystemExit(f"bench: runner {r['spec']} ended with exit code {r['rc']}")


def compare_cycles(exe, reps, n, a: str, b: str, label_a: str, label_b: str, per_a: int = 1, per_b: int = 1):
    """Median per-tick time of runners a and b (interleaved); returns (ratio, med_a, med_b)."""
    ra, rb = harness(exe, reps, n, [a, b])
    check_rc(ra + rb)
    sa, sb = samples(ra), samples(rb)
    ma, mb = statistics.median(sa) / per_a, statistics.median(sb) / per_b
    for lab, s, m, per, spec in ((label_a, sa, ma, per_a, a), (label_b, sb, mb, per_b, b)):
        detail(f"{lab} [{spec}]: median {us(m)}{' per task' if per > 1 else ' per tick'}, "
               f"p90 {us(pct(s, 90) / per)}, {len(s)} ticks in {reps} runs")
    detail_per_process(ra, rb, per_a, per_b)
    return ma / mb, ma, mb


def fig1(exe, q):
    reps, nc, nm = (PROCS, 200, 100) if q else (21, 20000, 4000)  # quick: one run per process
    print("\n== 1. Executive overhead", flush=True)
    r, ma, mb = compare_cycles(exe, reps, nc, "gen:p_cheap", "hand:cheap", "generated move_to (cheap plant)",
                               "hand-written loop, same calls and copies")
    figure("1a executive vs hand-written loop (move_to, cheap plant)", r, 1.05)
    detail(f"executive's cost per tick: {us(ma - mb)} ({len(['robot', 'traj', 'pid'])} tasks)")
    fig1_instructions(exe, q)
    rc_, mac, mbc = compare_cycles(exe, reps, nc, "gen:p_cheap", "handchk:cheap", "generated move_to (cheap plant)",
                                   "hand-written loop, same calls and copies, and the runtime's NaN/Inf check of "
                                   "every float output before its copy-out")
    detail(f"against a hand-written loop that also checks its float outputs as the runtime does: ratio {rc_:.3f}; "
           f"the check costs the hand loop {us(mbc - mb)} per tick (medians of separate runs)")
    r2, ma2, mb2 = compare_cycles(exe, reps, nm, "gen:p_arm3", f"hand:{ARM['arm3']}",
                                  "generated move_to (MuJoCo arm3)", "hand-written loop, same calls and copies")
    detail(f"with MuJoCo arm3 instead: ratio {r2:.3f} (goal <= 1.05 {'PASS' if r2 <= 1.05 else 'MISS'}), "
           f"executive's cost per tick {us(ma2 - mb2)}")
    rs, ms, _ = compare_cycles(exe, reps, nc, "step:p_cheap", "hand:cheap", "STEP API, one onk_rt_step per tick",
                               "hand-written loop")
    detail(f"through the STEP API (one onk_rt_step call per tick; with one subsystem it runs on the caller's thread): ratio {rs:.3f}")
    r, ma, mb = compare_cycles(exe, reps, nm, "gen:p_arm7", f"bare:{ARM['arm7']}",
                               "generated move_to (MuJoCo arm7, 7 DOF)", "bare loop, same modules, no table")
    figure("1b executive vs bare loop without table (7-DOF, MuJoCo)", r, 1.02)
    detail(f"difference per tick: {us(ma - mb)}")


def instructions(exe: Path, runner: str, n: int) -> int:
    """Instructions that one harness process executes inside the runner
    `runner` for n ticks, counted by callgrind (the same count for the same
    binary and input, whatever else the machine does)."""
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                        # only inside the runners: not the harness's own output of the tick times
                        "--toggle-collect=onk_rt_run", "--toggle-collect=hand_move", str(exe), "run",
                        str(exe.parent / "out_cg.jsonl"), "1", str(n), runner],
                       cwd=str(exe.parent), capture_output=True, text=True)
    m = re.search(r"Collected : (\d+)", r.stderr)
    if r.returncode != 0 or not m:
        raise SystemExit(f"bench: callgrind of {runner} failed:\n{r.stderr[-2000:]}")
    return int(m.group(1))


def fig1_instructions(exe, q):
    """Figure 1a as a ratio of instructions per tick: the difference between
    a long and a short run of each runner, over the ticks between them, so
    that start-up and shutdown cancel.  Time ratios swing by +-0.2 from one
    process to the next on these machines; this one does not."""
    if not shutil.which("valgrind"):
        detail("1a in instructions: valgrind is not installed (make deps installs it)")
        return
    n1, n2 = (200, 1200) if q else (2000, 22000)
    per = {}
    for runner in ("gen:p_cheap", "hand:cheap", "handchk:cheap"):
        a, b = instructions(exe, runner, n1), instructions(exe, runner, n2)
        per[runner] = (b - a) / (n2 - n1)
        detail(f"{runner}: {per[runner]:.1f} instructions per tick (callgrind, {n2} - {n1} ticks)")
    figure("1a in instructions: executive vs hand-written loop (move_to, cheap plant)",
           per["gen:p_cheap"] / per["hand:cheap"], 1.05)
    detail(f"against the hand loop with the runtime's NaN/Inf check: "
           f"{per['gen:p_cheap'] / per['handchk:cheap']:.3f}; the executive's own instructions per tick: "
           f"{per['gen:p_cheap'] - per['hand:cheap']:.1f}")


def fig2(exe, q, tasks):
    reps, nc, nm = (1, 200, 100) if q else (21, 20000, 4000)
    print("\n== 2. Idle tasks are free", flush=True)
    ra, rb = harness(exe, reps, nc, ["gen:p_cheap_idle32", "gen:p_cheap"])
    check_rc(ra + rb)
    names = tasks["p_cheap_idle32"]
    idle = [i for i, t in enumerate(names) if t.startswith("ws")]
    cyc = ra[0]["cycles"]
    if len(idle) != 32 or any(cyc[i] for i in idle) or not all(cyc[i] for i in range(len(names)) if i not in idle):
        raise SystemExit(f"bench: the 32 idle tasks are not what was meant: {list(zip(names, cyc))}")
    sa, sb = samples(ra), samples(rb)
    r = statistics.median(sa) / statistics.median(sb)
    detail(f"move_to (cheap plant) + 32 created, off tasks: median {us(statistics.median(sa))}; "
           f"without them: {us(statistics.median(sb))} ({len(sa)}, {len(sb)} ticks)")
    figure("2a 32 idle tasks vs none (move_to, cheap plant)", r, 1.02)
    detail_per_process(ra, rb)
    detail(f"cost of the 32 idle tasks per tick: {us(statistics.median(sa) - statistics.median(sb))}")
    r2, ma, mb = compare_cycles(exe, reps, nm, "gen:p_arm3_idle32", "gen:p_arm3", "MuJoCo arm3 + 32 idle tasks",
                                "MuJoCo arm3 alone")
    detail(f"with MuJoCo arm3 instead: ratio {r2:.3f} (goal <= 1.02 {'PASS' if r2 <= 1.02 else 'MISS'})")
    r, ma, mb = compare_cycles(exe, reps, nc, "gen:p_ring64", "gen:p_ring4", "64 active tasks", "4 active tasks",
                               per_a=64, per_b=4)
    figure("2b per-task cost at 64 active tasks vs at 4", r, 1.2)


def fig3(exe, q, tasks, n_switches):
    reps = 1 if q else 9
    print("\n== 3. Job switch", flush=True)
    (recs,) = harness(exe, reps, 0, ["gen:p_switch"])
    check_rc(recs, (0,))
    names = tasks["p_switch"]
    n_jobs = n_switches + 1
    len_a, len_b = 5, 6                       # gen.switch_job counts
    want_ticks = sum(len_a if j % 2 == 0 else len_b for j in range(n_jobs))
    want_marks, t = [], -1
    for j in range(n_jobs):
        t += len_a if j % 2 == 0 else len_b
        want_marks.append(t)
    sw, other = [], []
    for r in recs:
        cyc = dict(zip(names, r["cycles"]))
        ring = [cyc[f"xs{i}"] for i in range(4)]
        counters = cyc["cnt"] + cyc["cnt@bsw_b"]
        if r["ticks"] != want_ticks or r["marks"] != want_marks or ring != [want_ticks] * 4 or counters != want_ticks:
            raise SystemExit(f"bench: cycles lost through the switches: ticks {r['ticks']} (want {want_ticks}), "
                             f"ring cycles {ring}, counters {counters}, transitions {len(r['marks'])}")
        marks = set(r["marks"][:-1])          # the last one is "-> done"
        for i, x in enumerate(r["d"]):
            if i < SKIP:
                continue
            (sw if i in marks else other).append(x)
    detail(f"{n_switches} dynamic switches x {reps} runs: {want_ticks} ticks each, every task cycled on every "
           f"tick of its jobs (ring {want_ticks} cycles, the two counters {want_ticks} together): no cycle lost")
    med = statistics.median(other)
    ms = statistics.median(sw)
    figure("3 switch cycle vs median cycle (median of the switch cycles)", ms / med, 1.5)
    detail(f"median cycle {us(med)}; switch cycle median {us(ms)}, p99 {us(pct(sw, 99))}, max {us(max(sw))} "
           f"({len(sw)} switches); p99 switch / median cycle = {pct(sw, 99) / med:.2f}")
    detail(f"for comparison: a ros2_control controller switch has been reported to block a 1 kHz loop for "
           f"{ROS2_SWITCH_MS[0]}-{ROS2_SWITCH_MS[1]} ms; the longest switch cycle here is {max(sw) / 1e6:.4f} ms")


def fig4(exe, q):
    reps, n = (1, 20) if q else (16, 500)
    print("\n== 4. Real-time mode (wake-up lateness)", flush=True)
    ra, rb = harness(exe, reps, n, ["rt:p_cheap", "sleep:2000000"])
    check_rc(ra + rb)
    la = [x for r in ra for x in r["late"]]
    lb = [x for r in rb for x in r["late"]]
    pa, pb = pct(la, 99), pct(lb, 99)
    figure("4 p99 wake-up lateness, executive vs bare clock_nanosleep loop (2 ms period)", pa / pb, 1.10)
    for lab, l in (("executive --realtime", la), ("bare clock_nanosleep loop", lb)):
        detail(f"{lab}: {len(l)} wake-ups, mean {us(statistics.mean(l))}, median {us(statistics.median(l))}, "
               f"p99 {us(pct(l, 99))}, max {us(max(l))}")
    detail(f"the runtime's own statistics (last run): {ra[-1]['rtline']}")
    detail("no goal on the absolute lateness: this machine has no real-time kernel")


def fig7(exe, q):
    """The operator's connection (issue 14): the same program through
    onk_main, with --serve and a client (20 variables at 100 Hz, 10 sets a
    second) against without --serve, alternately in one process.  7a: the
    median tick with the simulated clock, flat out (the client's rates are
    then of the program's time, far heavier than of the wall clock's).  In
    real time (2 ms tick): the wake-ups' lateness (7b), the sets' latency
    (7c), and each tick's work as a detail."""
    print("\n== 7. The operator's connection (a client subscribed to 20 variables at 100 Hz, 10 sets/s)", flush=True)
    reps, n = (1, 300) if q else (12, 20000)
    sa_, sb_, si_ = harness(exe, reps, n, ["serve:p_arm3", "main:p_arm3", "idle:p_arm3"])
    check_rc(sa_ + sb_ + si_)
    sa, sb, si = samples(sa_), samples(sb_), samples(si_)
    msa, msb, msi = statistics.median(sa), statistics.median(sb), statistics.median(si)
    figure("7a median tick, client attached vs no endpoint (arm3, MuJoCo, simulated clock)", msa / msb, 1.02)
    detail(f"with the client: median {us(msa)}, p90 {us(pct(sa, 90))} ({len(sa)} ticks); without --serve: median "
           f"{us(msb)}, p90 {us(pct(sb, 90))}; the endpoint with no client: median {us(msi)}, ratio {msi / msb:.3f}")
    detail_per_process(sa_, sb_)
    ops = [r["op"] for r in sa_]
    detail(f"client: {ops[0]['vars']} variables at 100 Hz and 10 sets/s of the program's time (which runs "
           f"{statistics.mean(r['ticks'] * 2e6 / r['wall_ns'] for r in sb_):.0f} times the wall clock here): "
           f"{sum(o['samples'] for o in ops)} samples received, {sum(o['dropped'] for o in ops)} dropped by the server "
           f"(the client could not keep up), {sum(len(o['lat_ticks']) for o in ops)} sets answered")
    reps, n = (1, 100) if q else (6, 3000)
    ra, rb, ri = harness(exe, reps, n, ["rtserve:p_arm3", "rtmain:p_arm3", "rtidle:p_arm3"])
    check_rc(ra + rb + ri)
    for r in ra + sa_:
        if not r["op"]["connected"]:
            raise SystemExit("bench: figure 7: the client never connected to the program's socket")
    la = [x for r in ra for x in r["late"]]
    lb = [x for r in rb for x in r["late"]]
    pa, pb = pct(la, 99), pct(lb, 99)
    figure("7b real-time p99 lateness, client attached vs no endpoint (arm3, 2 ms tick)", pa / pb, 1.10)
    detail(f"with the client: p99 {us(pa)}, median {us(statistics.median(la))}, max {us(max(la))} ({len(la)} wake-ups); "
           f"without: p99 {us(pb)}, median {us(statistics.median(lb))}, max {us(max(lb))} ({len(lb)})")
    lpp = []
    for k in sorted({r["proc"] for r in ra}):
        x = [v for r in ra if r["proc"] == k for v in r["late"]]
        y = [v for r in rb if r["proc"] == k for v in r["late"]]
        lpp.append(pct(x, 99) / pct(y, 99))
    if len(lpp) > 1:
        detail("per process: " + ", ".join(f"{v:.3f}" for v in lpp))
    ops = [r["op"] for r in ra]
    detail(f"client: {sum(o['samples'] for o in ops)} samples received, {sum(o['dropped'] for o in ops)} dropped, "
           f"{sum(len(o['lat_ticks']) for o in ops)} sets answered, {sum(o['errors'] for o in ops)} error replies")
    wa = [x for r in ra for x in r["work"][SKIP:]]
    wb = [x for r in rb for x in r["work"][SKIP:]]
    wi = [x for r in ri for x in r["work"][SKIP:]]
    detail(f"each real-time tick's work (its first Cycle to its sleep): median {us(statistics.median(wa))} with the "
           f"client, {us(statistics.median(wb))} without --serve (ratio {statistics.median(wa) / statistics.median(wb):.3f}), "
           f"{us(statistics.median(wi))} with the endpoint and no client (ratio "
           f"{statistics.median(wi) / statistics.median(wb):.3f}); after each 2 ms sleep the caches are cold, and the "
           f"endpoint's and the client's threads wake on the same two cores")
    detail_per_process([dict(r, d=r["work"]) for r in ra], [dict(r, d=r["work"]) for r in rb])
    tick_ns = 2_000_000
    wall = [w / tick_ns for r in ra for w in r["op"]["lat_wall_ns"]]
    ticks = [x for r in ra for x in r["op"]["lat_ticks"]]
    if not wall:
        raise SystemExit("bench: figure 7c: no set was answered")
    med, p99 = statistics.median(wall), pct(wall, 99)
    figure("7c command latency, from the request sent to its reply (applied at a tick boundary), median ticks",
           med, 2.0)
    detail(f"median {med:.2f} ticks, p99 {p99:.2f} ticks of 2 ms ({len(wall)} sets); ticks from queued to applied "
           f"(0: at the next tick boundary): median {statistics.median(ticks):.0f}, p99 {pct(ticks, 99):.0f}, "
           f"max {max(ticks)}")
    detail("a set is applied at the start of the subsystem's next tick; its reply is sent after that, "
           "so the time to the reply bounds the time to the first tick that sees it")


def fig5(exe, q):
    reps, n = (1, 100) if q else (21, 5000)
    print("\n== 5. Simulated mode (steps per second)", flush=True)
    for robot in ("arm3", "arm6"):
        # B replays the joint forces A applied before each mj_step: the same motion, so the same physics
        # work, with nothing around mj_step.  (A floating arm, as in mjstep:, does less physics than an
        # arm that moves: see the second comparison.)  Recording costs A one copy of nv doubles per mj_step.
        ra, rb, rc = harness(exe, reps, n, [f"gen:p_{robot}", f"replay:{ARM[robot]}", f"mjstep:{ARM[robot]}"],
                             record_forces=True)
        check_rc(ra + rb + rc)
        # steps per second = 1 / the median step (tick) time, as the other figures take medians of ticks;
        # the runs' wall-clock steps/s are printed too (a run of 10 ms is one sample there: noisier)
        ma, mb, mc = (1e9 / statistics.median(samples(rs)) for rs in (ra, rb, rc))
        wa, wb = (statistics.median(r["ticks"] / r["wall_ns"] * 1e9 for r in rs) for rs in (ra, rb))
        figure(f"5 steps/s of the generated move_to vs bare mj_step, same forces ({robot}, {gen.NDOF[robot]} DOF)",
               ma / mb, 0.95, ">=")
        detail(f"generated: {ma:,.0f} steps/s; bare mj_step replaying its forces: {mb:,.0f} steps/s (from the "
               f"median step of {reps} runs of {n} steps)")
        detail_per_process(rb, ra)  # steps/s A / B = median step B / A
        detail(f"whole runs (median of {reps} runs' steps / wall time): {wa:,.0f} vs {wb:,.0f} steps/s, "
               f"ratio {wa / wb:.3f}")
        detail(f"against a bare mj_step loop whose arm floats still (gravity cancelled, less physics): "
               f"{mc:,.0f} steps/s, ratio {ma / mc:.3f}")
        # Where the difference is: the same runs again with every mj_step call timed.
        ta, tb = harness(exe, max(1, reps // 2), n, [f"gen:p_{robot}", f"replay:{ARM[robot]}"], time_mjstep=True,
                         record_forces=True)
        mja = statistics.median(r["mj_ns"] / r["mj_n"] for r in ta)
        mjb = statistics.median(r["mj_ns"] / r["mj_n"] for r in tb)
        per_a = statistics.median(r["wall_ns"] / r["ticks"] for r in ta)
        per_b = statistics.median(r["wall_ns"] / r["ticks"] for r in tb)
        detail(f"with each mj_step timed (a second, separate run): mj_step itself {us(mja)} in the generated "
               f"program, {us(mjb)} in the replay; the rest of a step {us(per_a - mja)} vs {us(per_b - mjb)} "
               f"(the executive, joint_traj, joint_pid and robot_mujoco's own work)")


def time_compile(path: Path, build: Path) -> float:
    t0 = time.perf_counter()
    ws, app = load_app(path, build)
    plan = make_plan(app, ws.shown(path.resolve()), str(build / "compiler_out"), ws.rep)
    text = program_c(plan)
    dt = time.perf_counter() - t0
    assert plan is not None and len(text) > 0
    return dt


def fig6(build, q):
    reps = 1 if q else 7
    print("\n== 6. Compiler", flush=True)
    comp = gen.write_documents(build / "docs")["compiler"]
    keys = ["job100", "job1000", "icons"]
    ts = {k: [] for k in keys}
    from onika.cli import tune_gc
    tune_gc()  # as the onika command runs (cli.main)
    time_compile(comp["job100"], build)   # warm-up (imports, schema caches)
    for _ in range(reps):
        for k in keys:
            ts[k].append(time_compile(comp[k], build))
    t100, t1000, ticons = (statistics.median(ts[k]) for k in keys)
    figure("6a check+generate, 1000-task job vs 100-task job", t1000 / t100, 12)
    detail("the garbage collector set as the onika command sets it (onika.cli.tune_gc)")
    detail(f"100 tasks: {t100 * 1000:.0f} ms; 1000 tasks: {t1000 * 1000:.0f} ms; "
           f"application of 1000 icons: {ticons * 1000:.0f} ms (medians of {reps}, in process: "
           f"Workspace.check_file, make_plan, program_c)")
    figure("6b check+generate of the 1000-task job, seconds", t1000, 1.0)
    # Compile time of the generated C vs a hand-written file of the same tables (the tour).
    tour = ROOT / "examples/apps/tour.app.yaml"
    ws = Workspace([tour])
    app = ws.check_file(tour)
    plan = make_plan(app, "tour.app.yaml", str(build / "compile"), ws.rep)
    gen_c = build / "compile" / "tour.c"
    write_if_changed(gen_c, program_c(plan))
    hand_c = BENCH / "hand" / "tour_tables.c"
    tg, th = [], []
    for _ in range(reps if not q else 1):
        for src, acc in ((gen_c, tg), (hand_c, th)):
            t0 = time.perf_counter()
            run([CC, *C_FLAGS, "-I", str(RUNTIME / "include"), "-c", str(src), "-o", str(build / "compile" / "t.o")])
            acc.append(time.perf_counter() - t0)
    mg, mh = statistics.median(tg), statistics.median(th)
    figure("6c compile time of the generated tour.c vs the hand-written tables (no goal)", mg / mh, float("inf"))
    detail(f"generated {gen_c.relative_to(ROOT)} ({gen_c.stat().st_size} bytes): {mg * 1000:.0f} ms; "
           f"hand-written {hand_c.relative_to(ROOT)} ({hand_c.stat().st_size} bytes): {mh * 1000:.0f} ms "
           f"({CC} -O2 -c, medians of {len(tg)})")


def fig8_project(build: Path) -> tuple[Path, Path]:
    """A project of its own holding copies of the Simbody reach application
    (reach_arm6) and its job, the robot models named by absolute path:
    (the application file, the job file, whose traj duration the rebuild
    changes)."""
    proj = build / "fig8" / "project"
    if proj.exists():
        shutil.rmtree(proj)
    proj.mkdir(parents=True)
    robots = ROOT / "examples" / "robots"
    (proj / "onika.yaml").write_text("kind: project\nsearch: [.]\n")
    job = (ROOT / "examples/jobs/reach.job.yaml").read_text()
    app = (ROOT / "examples/apps/reach_arm6.app.yaml").read_text()
    assert "../robots/arm3.urdf" in job and "../robots/arm6.urdf" in app and "duration: 1.5" in job
    (proj / "reach.job.yaml").write_text(job.replace("../robots/arm3.urdf", str(robots / "arm3.urdf")))
    (proj / "reach_arm6.app.yaml").write_text(app.replace("../robots/arm6.urdf", str(robots / "arm6.urdf")))
    return proj / "reach_arm6.app.yaml", proj / "reach.job.yaml"


def onika_build(app: Path, out: Path, cache: Path, **extra) -> tuple[float, str]:
    """One `onika build` as a user runs it (a process of its own): (wall seconds, what it says it did)."""
    env = {**os.environ, "ONIKA_CACHE": str(cache), **extra}
    env.pop("ONIKA_PATH", None)
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "onika.cli", "build", str(app), "-o", str(out)], cwd=app.parent,
                       env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"bench: onika build {app} failed:\n{r.stderr}")
    m = re.search(r"onika: built \S+ \((.*)\)", r.stderr)
    return dt, m.group(1) if m else "?"


def fig8(build, q):
    """Figure 8: the Simbody reach application's cold build (an empty
    object cache, a new output folder) against a rebuild after one modifier
    value of its job changed, against a no-op rebuild; in one run, the
    rebuilds and no-ops alternating."""
    print("\n== 8. Building fast: cold build, rebuild after a modifier change, no-op", flush=True)
    app, job = fig8_project(build)
    run(["make", "-s", "-C", str(RUNTIME)])   # the runtime's library is not part of any of the three
    n_cold, n_re = (1, 1) if q else (3, 7)
    colds, rebuilds, noops, full_noops, said = [], [], [], [], {}
    for i in range(n_cold):
        cache, out = build / "fig8" / f"cache{i}", build / "fig8" / f"out{i}"
        for d in (cache, out):
            if d.exists():
                shutil.rmtree(d)
        dt, said["cold"] = onika_build(app, out, cache)
        colds.append(dt)
    text = job.read_text()
    for i in range(n_re):
        value = "1.6" if i % 2 == 0 else "1.5"
        job.write_text(text.replace("duration: 1.5", f"duration: {value}"))
        dt, said["rebuild"] = onika_build(app, out, cache)
        rebuilds.append(dt)
        dt, said["no-op"] = onika_build(app, out, cache)
        noops.append(dt)
        dt, said["full no-op"] = onika_build(app, out, cache, ONIKA_NO_FAST="1")  # checked again
        full_noops.append(dt)
    # where a no-op's time goes: ninja alone, and onika check alone (the documents and the robot model)
    t0 = time.perf_counter()
    run(["ninja", "-C", str(out)])
    t_ninja = time.perf_counter() - t0
    t0 = time.perf_counter()
    run([sys.executable, "-m", "onika.cli", "check", str(app)], cwd=app.parent)
    t_check = time.perf_counter() - t0
    cold, re_, noop = statistics.median(colds), statistics.median(rebuilds), statistics.median(noops)
    figure("8a rebuild after one modifier changed vs cold build", re_ / cold, 0.1)
    detail(f"cold {cold:.2f} s (median of {len(colds)}: {', '.join(f'{x:.2f}' for x in colds)}; "
           f"onika said: {said['cold']}); rebuild {re_:.2f} s (median of {len(rebuilds)}; {said['rebuild']}); "
           f"no-op {noop:.3f} s (median of {len(noops)}; {said['no-op']})")
    figure("8b rebuild after one modifier changed, seconds", re_, 1.0)
    figure("8c no-op rebuild, seconds", noop, 0.3)
    detail(f"a no-op takes the short way (fastbuild.py: the last build's inputs unchanged, not checked "
           f"again); with ONIKA_NO_FAST=1, the full no-op (checked again, ninja finds nothing to do): "
           f"{statistics.median(full_noops):.3f} s (median of {len(full_noops)}; {said['full no-op']})")
    detail(f"of a full no-op: ninja alone {t_ninja * 1000:.0f} ms, `onika check` of the application alone "
           f"{t_check * 1000:.0f} ms (loading the documents and the robot model)")
    detail(f"each an `onika build` process, wall time; the modifier is traj's duration in the job "
           f"({job.relative_to(build)}), 1.5 and 1.6 in turn")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="tiny sizes: checks that every benchmark works")
    ap.add_argument("--build", default=str(BENCH / "build"), help="build folder (default tests/bench/build)")
    ap.add_argument("--only", default="12345678", help="figures to run, e.g. 13")
    args = ap.parse_args(argv)
    build = Path(args.build).resolve()
    n_switches = 1000   # also in quick mode: the no-cycle-lost check is the point of figure 3
    t0 = time.perf_counter()
    print(f"Onika benchmarks{' (quick: sizes too small for the ratios to mean anything)' if args.quick else ''}; "
          f"{platform.machine()}, {os.cpu_count()} cores, {platform.release()}", flush=True)
    exe, tasks = build_harness(build, n_switches)
    if "1" in args.only: fig1(exe, args.quick)
    if "2" in args.only: fig2(exe, args.quick, tasks)
    if "3" in args.only: fig3(exe, args.quick, tasks, n_switches)
    if "4" in args.only: fig4(exe, args.quick)
    if "5" in args.only: fig5(exe, args.quick)
    if "6" in args.only: fig6(build, args.quick)
    if "7" in args.only: fig7(exe, args.quick)
    if "8" in args.only: fig8(build, args.quick)
    print(f"\n== Summary ({time.perf_counter() - t0:.0f} s{', quick: ratios not meaningful' if args.quick else ''})")
    for name, v, g, op in FIGURES:
        ok = v <= g if op == "<=" else v >= g
        verdict = "    " if g == float("inf") else "PASS" if ok else "MISS"
        goal = "no goal" if g == float("inf") else f"goal {op} {g:g}"
        print(f"  {verdict}  {name}: {v:.3f} ({goal})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
