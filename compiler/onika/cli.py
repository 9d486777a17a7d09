"""The command line: the only layer that reads arguments, prints and exits
(cli_args.py holds the parser; console.py, onika attach's console, prints too).

    onika check FILE|DIR...   check documents and everything they use;
                              --emit-headers DIR: also write the modules' NAME.ports.h there
    onika explain [CODE]      what a diagnostic code means, and how to fix it
    onika lexicon JOB         the modules that can be added to a job, and why not the others
    onika draw DOC -o FILE    a module, job or application as the paper's icons (.svg, .png, .pdf);
                              --lexicon JOB: the lexicon of a job, the modules that cannot join dimmed
    onika build APP -o DIR    generate C for a complete application and build the program
    onika run APP [-- ARGS]   build, then run the program with ARGS
    onika ctl SOCKET METHOD [ARGS...]   one request to a running program (--serve);
                              its JSON reply on stdout, exit 0 (a result) or 1
    onika attach PROGRAM|SOCKET         the operator's console on a running program
    onika plot RUN.csv [VAR...] -o FILE.png|.svg|.pdf [RUN2.csv...]   a run log as a figure,
                              with warnings (saturation, chatter, a growing error) on stderr
    onika fetch [DIR] [--update]   retrieve onika.yaml's libraries (git) into the cache, and
                              write onika.lock; --update: take revisions that moved upstream
    onika libraries [APP|DIR] the project's libraries and their state; for APP, every module,
                              job, application and object type it uses, and where it comes from
    onika robot URDF [--tip LINK] [--crosscheck N [--seed S] [--tolerance QUANTITY=X]]
                              the joints, limits, NDOF and tip the robot interface will use;
                              --crosscheck: Simbody and Onika's kinematics against MuJoCo's
                              import on N random configurations (exit 1 on a disagreement)

Exit status: 0 valid (warnings allowed), 1 errors found (ctl, attach: an
error reply, or no connection), 2 usage error,
3 internal error (a bug in Onika: it is reported in one paragraph, never as
a traceback, unless ONIKA_DEBUG=1 is set).
"""

from __future__ import annotations

import gc
import os
import stat
import sys
import traceback
from pathlib import Path
from typing import Optional

from .cli_args import _parser  # the grammar of every command; this file runs them
from . import fastbuild        # standard library only: the no-op build's short way

# The checker, imported by _load() once the short way of a no-op build
# (fastbuild.py) is not taken: jsonschema, the rules and the rest are most
# of a no-op build's time.
CODES = explain = render_text = short_path = summary = to_json = did_you_mean = None
Workspace = collect_inputs = None


def _load() -> None:
    global CODES, explain, render_text, short_path, summary, to_json, did_you_mean, Workspace, collect_inputs
    from .codes import CODES, explain
    from .diagnostics import render_text, short_path, summary, to_json, did_you_mean
    from .check import Workspace, collect_inputs

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3


def cmd_robot(args) -> int:
    from . import robot_cmd as rc
    if args.crosscheck is None and (args.seed is not None or args.tolerance):
        sys.stderr.write("onika: error: --seed and --tolerance go with --crosscheck N\n")
        return EXIT_USAGE
    tolerances = {}
    for t in args.tolerance:
        try:
            name, value = rc.parse_tolerance(t)
        except ValueError as e:
            sys.stderr.write(f"onika: error: {e}\n")
            return EXIT_USAGE
        tolerances[name] = value
    model, diags, not_urdf = rc.read(args.urdf, args.tip)
    if not_urdf:
        sys.stderr.write(f"onika: error: {not_urdf}\n")
        return EXIT_ERRORS
    if diags or model is None:
        sys.stderr.write(rc.diagnostics_text(args.urdf, diags))
        return EXIT_ERRORS
    sys.stdout.write(rc.describe(model, args.tip, rc.held_ranges(model)))
    from . import robot_pose
    if args.q0 is not None and len(args.q0) != len(model.joints):
        sys.stderr.write(f"onika: error: --q0 has {len(args.q0)} values, the chain has {len(model.joints)} driven "
                         "joints\n")
        return EXIT_USAGE
    sys.stdout.write("\n" + robot_pose.text(model, robot_pose.analyse(model, args.q0), args.q0 is not None))
    if args.crosscheck is None:
        return EXIT_OK
    sys.stdout.write("\n")
    sys.stdout.flush()
    try:
        h = rc.harness()
        if not h.built:
            sys.stderr.write(f"onika: building the cross-check harness into {h.exe.parent} (once)\n")
            rc.build(h)
        result = rc.run(h, model, args.crosscheck, rc.DEFAULT_SEED if args.seed is None else args.seed)
    except rc.RobotError as e:
        sys.stderr.write(f"onika: error: {e}\n")
        return EXIT_ERRORS
    text, failed = rc.report(result, tolerances)
    sys.stdout.write(text)
    if failed:
        sys.stderr.write("".join(f"onika: error: crosscheck: {f}\n" for f in failed))
        sys.stderr.write("help: a disagreement is a bug in Onika's URDF conversion (modules/common/"
                         "onika_kin_urdf.cpp) or a model MuJoCo reads otherwise; mass and bias alone, on a URDF "
                         "whose inertias have products, can be MuJoCo 2.2's mju_eig3 (see tests/models/"
                         "test_crosscheck.py): allow that with --tolerance only once measured\n")
        return EXIT_ERRORS
    sys.stderr.write(f"onika: crosscheck passed: {len(result.findings)} quantities within tolerance\n")
    return EXIT_OK


def cmd_fetch(args) -> int:
    from .libraries import cache_root, fetch, lock_text
    what, why = _what_is(args.dir)
    if why or what != "folder":
        sys.stderr.write(f"onika: error: {why or f'{args.dir} is not a folder'}\n")
        return EXIT_USAGE
    ws = Workspace([Path(args.dir)], use_lock=False)
    if ws.project_file is None:
        sys.stderr.write(f"onika: error: no onika.yaml in {args.dir} or above it\n")
        return EXIT_USAGE
    lock = ws.read_lock()
    if ws.rep.error_count:
        return _print_diagnostics(ws, "text")
    lock_file = ws.lock_file()
    if not ws.library_entries and lock is None:
        sys.stderr.write(f"onika: {ws.shown(ws.project_file)} lists no libraries: nothing to fetch\n")
        return EXIT_OK
    entries = fetch(ws.library_entries, lock, ws.shown(lock_file), cache_root(os.environ), args.update, ws.rep,
                    lambda m: sys.stderr.write(f"onika: {m}\n"))
    text = lock_text(entries)
    try:
        if not lock_file.exists() or lock_file.read_text(encoding="utf-8") != text:
            lock_file.write_text(text, encoding="utf-8")
    except OSError as e:
        sys.stderr.write(f"onika: error: cannot write {ws.shown(lock_file)}: {e.strerror}\n")
        return EXIT_ERRORS
    status = _print_diagnostics(ws, "text")
    sys.stderr.write(f"onika: {ws.shown(lock_file)}: {len(entries)} librar{'y' if len(entries) == 1 else 'ies'} "
                     "locked\n")
    return status


def cmd_libraries(args) -> int:
    from .libraries_cmd import describe_app, describe_project
    what, why = _what_is(args.target)
    if why:
        sys.stderr.write(f"onika: error: {why}\n")
        return EXIT_USAGE
    p = Path(args.target)
    ws = Workspace([p] if what else [])
    if what == "folder":
        status = _print_diagnostics(ws, "text")
        sys.stdout.write(describe_project(ws))
        return status
    path = p if what == "file" else ws.resolve("application", args.target, None)
    app = ws.app_at(path) if path is not None else None
    status = _print_diagnostics(ws, "text")
    if app is None:
        return status or EXIT_ERRORS
    sys.stdout.write(describe_app(ws, path, app))
    return status


def cmd_plot(args) -> int:
    try:
        from .plot import plot, split_arguments, PlotError
    except ImportError as e:  # matplotlib is a dependency; say so rather than trace
        sys.stderr.write(f"onika: plot: error: {e} (pip install matplotlib)\n")
        return EXIT_USAGE
    runs, names = split_arguments(args.args)
    try:
        _, warnings = plot(runs, names, args.output)
    except PlotError as e:
        sys.stderr.write(f"onika: plot: error: {e}\n")
        return EXIT_USAGE
    for w in warnings:
        sys.stderr.write(f"onika: plot: warning: {w}\n")
    sys.stderr.write(f"onika: plot: wrote {args.output}"
                     + (f" ({len(warnings)} warning{'s' if len(warnings) != 1 else ''})" if warnings else "") + "\n")
    return EXIT_OK


def cmd_video(args) -> int:
    from .video import VideoError, make_video
    try:
        n, rate = make_video(Path(args.folder), Path(args.output), args.fps)
    except VideoError as e:
        sys.stderr.write(f"onika: error: {e}\n")
        return EXIT_USAGE
    sys.stderr.write(f"onika: wrote {args.output} ({n} frames at {rate:g} a second)\n")
    return EXIT_OK


def _print_diagnostics(ws: Workspace, fmt: str) -> int:
    diags = ws.rep.sorted()
    if fmt == "json":
        sys.stdout.write(to_json(diags))
    else:
        sys.stderr.write(render_text(diags, ws.line))
        s = summary(diags, ws.rep.dropped)
        if s:
            sys.stderr.write(f"onika: {s}\n")
    return EXIT_ERRORS if ws.rep.error_count else EXIT_OK


def cmd_check(args) -> int:
    files, problems = collect_inputs(args.files)
    if problems:
        sys.stderr.write("".join(f"onika: error: {m}\n" for m in problems))
        return EXIT_USAGE
    if not files:
        sys.stderr.write("onika: error: no Onika documents (*.module.yaml, *.types.yaml, *.job.yaml, *.app.yaml) "
                         "in the folders given\n")
        return EXIT_USAGE
    ws = Workspace(files)
    ws.index()  # the whole search path, so that a folder that cannot be searched is said even if unused
    for f in files:
        ws.check_file(f)
    status = _print_diagnostics(ws, args.format)
    if status == EXIT_OK and args.format == "text":
        sys.stderr.write(f"onika: {len(files)} document{'s' if len(files) != 1 else ''} checked, no errors\n")
    if args.emit_headers is not None:
        written = _emit_headers(Path(args.emit_headers), ws.checked_modules())
        if written is None:
            return EXIT_ERRORS
        sys.stderr.write(f"onika: {written} ports header{'s' if written != 1 else ''} in {args.emit_headers}\n")
    if status == EXIT_OK and args.explain_transitions:
        from .plan import check_program
        from .rules.program import transitions_text
        from .diagnostics import Reporter
        apps = [f for f in files if ws.load(f).kind == "application"]
        if not apps:
            sys.stderr.write("onika: error: --explain-transitions needs an application (APP.app.yaml)\n")
            return EXIT_USAGE
        for f in apps:
            app = ws.app_at(f)
            plan = check_program(app, Reporter()) if app is not None else None
            if plan is not None:
                sys.stdout.write(transitions_text(plan))
    return status


def _emit_headers(folder: Path, modules) -> Optional[int]:
    """NAME.ports.h of each module into folder, each written only when its
    bytes change; the count, or None after saying why not."""
    from .emit import module_header
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for m in modules:
            target = folder / f"{m.name}.ports.h"
            text = module_header(m)
            if target.is_file() and not target.is_symlink() and target.read_text(encoding="utf-8") == text:
                continue
            tmp = folder / f".{m.name}.ports.h.onika-tmp"
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, target)
    except (OSError, UnicodeDecodeError) as e:
        sys.stderr.write(f"onika: error: cannot write the ports headers into {short_path(folder)}: "
                         f"{getattr(e, 'strerror', None) or e}\n")
        return None
    return len(modules)


def _normal_code(text: str) -> str:
    """'e30', 'E3O' and ' e030 ' all mean E030."""
    t = text.strip().upper()
    if len(t) >= 2 and t[0] in "EW":
        digits = t[1:].replace("O", "0")
        if digits.isdigit() and len(digits) <= 3:
            return t[0] + digits.zfill(3)
    return t


def cmd_explain(args) -> int:
    if args.code is None:
        width = max(len(c) for c in CODES)
        sys.stdout.write("".join(f"{c.code.ljust(width)}  {c.title}\n" for c in CODES.values()))
        return EXIT_OK
    code = _normal_code(args.code)
    if code not in CODES:
        m = did_you_mean(code, CODES)
        sys.stderr.write(f"onika: error: no code '{args.code}'{f'; did you mean {m}?' if m else ''} "
                         "('onika explain' lists them)\n")
        return EXIT_USAGE
    sys.stdout.write(explain(code))
    return EXIT_OK


def _what_is(arg: str) -> tuple[Optional[str], Optional[str]]:
    """("file" or "folder", None) for an argument naming something on disk,
    (None, None) for one that names nothing (a name on the search path),
    (None, why) for one that cannot be used as a path (too long, say)."""
    try:
        st = os.stat(arg)
    except (FileNotFoundError, NotADirectoryError):
        return None, None
    except (OSError, ValueError) as e:
        return None, f"cannot use {short_path(arg)}: {getattr(e, 'strerror', None) or e}"
    return ("folder" if stat.S_ISDIR(st.st_mode) else "file"), None


def cmd_lexicon(args) -> int:
    from .lexicon import lexicon, module_source, render, search_modules
    p = Path(args.job)
    what, why = _what_is(args.job)
    if why:
        sys.stderr.write(f"onika: error: {why}\n")
        return EXIT_USAGE
    ws = Workspace([p] if what else [])
    if what == "file":
        path: Optional[Path] = p
    elif what:
        sys.stderr.write(f"onika: error: {args.job} is a folder; give a job file or a job name\n")
        return EXIT_USAGE
    else:
        path = ws.resolve("job", args.job, None)
    loaded = ws.load(path) if path else None
    if loaded is None or loaded.kind != "job" or loaded.decl is None:
        if loaded is not None and loaded.kind not in (None, "job"):
            sys.stderr.write(f"onika: error: {args.job} is a {loaded.kind}, not a job\n")
            return EXIT_USAGE
        return _print_diagnostics(ws, "text") or EXIT_ERRORS
    modules = search_modules(ws)
    entries = lexicon(loaded.decl, modules, ws.module)
    sys.stdout.write(render(loaded.decl.name, entries, {m.name: module_source(ws, m) for m in modules}))
    return EXIT_OK


def cmd_draw(args) -> int:
    from .draw import FORMATS, draw_document, render
    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        sys.stderr.write(f"onika: error: -o {args.output}: give a file ending in .svg, .png or .pdf\n")
        return EXIT_USAGE
    p = Path(args.doc)
    what, why = _what_is(args.doc)
    if why:
        sys.stderr.write(f"onika: error: {why}\n")
        return EXIT_USAGE
    if what == "folder":
        sys.stderr.write(f"onika: error: {args.doc} is a folder; give a document file or name\n")
        return EXIT_USAGE
    ws = Workspace([p] if what else [])
    path: Optional[Path] = p
    if not what:
        kinds = [k for k in ("job", "application", "module") if ws._only_file(k, args.doc)]
        path = ws.resolve(kinds[0] if kinds else ("job" if args.lexicon else "application"), args.doc, None)
    stills = None
    if args.with_stills:
        from .draw import stills_in
        folder = Path(args.with_stills)
        stills = stills_in(folder) if folder.is_dir() else []
        if not stills:
            sys.stderr.write(f"onika: error: --with-stills {args.with_stills}: no stills (still_NNN_JOB.png) there; "
                             "make them with PROGRAM --render DIR --render-at-transitions\n")
            return EXIT_USAGE
    source, said = (draw_document(ws, path, lexicon_of=args.lexicon, expand=args.expand, stills=stills)
                    if path else (None, ""))
    if source is None:
        status = _print_diagnostics(ws, "text")
        if said and not ws.rep.error_count:
            sys.stderr.write(f"onika: error: cannot draw {args.doc}: {said}\n")
            return EXIT_USAGE
        return status or EXIT_ERRORS
    try:
        data = render(source, fmt)
        if stills and fmt == "svg":
            from .draw import relative_images
            data = relative_images(data, stills, out.parent)
    except Exception as e:  # dot missing, or failing: say so in one line
        sys.stderr.write(f"onika: error: Graphviz could not draw the picture: {str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__} "
                         "(is Debian's graphviz installed? make setup installs it)\n")
        return EXIT_ERRORS
    try:
        out.write_bytes(data)
    except OSError as e:
        sys.stderr.write(f"onika: error: cannot write {args.output}: {e.strerror}\n")
        return EXIT_ERRORS
    status = _print_diagnostics(ws, "text")
    sys.stderr.write(f"onika: drew {said} {args.doc} into {args.output}"
                     f"{' (with its errors in red)' if status else ''}\n")
    return status


def _build(app_arg: str, out_arg: Optional[str], sanitize: Optional[str] = None) -> tuple[int, Optional[Path]]:
    """Check, plan and build an application; (status, executable)."""
    from .build import BuildStats, build
    from .plan import make_plan
    p = Path(app_arg)
    what, why = _what_is(app_arg)
    if why:
        sys.stderr.write(f"onika: error: {why}\n")
        return EXIT_USAGE, None
    ws = Workspace([p] if what else [])
    if what == "file":
        path: Optional[Path] = p
    elif what:
        sys.stderr.write(f"onika: error: {app_arg} is a folder; give an application file or name\n")
        return EXIT_USAGE, None
    else:
        path = ws.resolve("application", app_arg, None)
    app = None
    if path is not None:
        loaded = ws.load(path)
        if loaded.kind not in (None, "application"):
            sys.stderr.write(f"onika: error: {app_arg} is a {loaded.kind}, not an application\n")
            return EXIT_USAGE, None
        app = ws.app_at(path)
    exe = None
    done = BuildStats()
    if app is not None:
        name = app.name
        out = Path(out_arg) if out_arg else Path("build") / name
        plan = make_plan(app, ws.shown(path.resolve()), str(out.resolve()), ws.rep)
        if plan is not None and not ws.rep.error_count:
            from . import resources
            inp = fastbuild.inputs(app_arg, out, sanitize, [(str(d.path), d.recursive) for d in ws.search_dirs],
                                   [os.path.normpath(os.path.join(path.resolve().parent, s.path))
                                    for s in plan.sources],
                                   str(ws.project_file) if ws.project_file else None,
                                   str(resources.runtime_build(sanitize) / "libonika_rt.a"))
            exe = build(plan, out, ws.rep, sanitize, done, fast=lambda: fastbuild.record(inp, plan.name))
    status = _print_diagnostics(ws, "text")
    if exe is None:
        return (status or EXIT_ERRORS), None
    what = ("up to date" if done.up_to_date else
            f"{done.compiled} compiled, {done.cached} from the object cache{', linked' if done.linked else ''}")
    sys.stderr.write(f"onika: built {ws.shown(exe.resolve())} ({what})\n")
    return EXIT_OK, exe


def cmd_build(args) -> int:
    return _build(args.app, args.output, args.sanitize)[0]


def cmd_run(args) -> int:
    status, exe = _build(args.app, args.output)
    if exe is None:
        return status
    rest = args.program_args
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(str(exe), [str(exe), *rest])
    return EXIT_INTERNAL  # not reached: execv replaces this process


def _connect(target: str, token_file: Optional[str], timeout: Optional[float]):
    """(client, None), or (None, exit status) after saying why not."""
    from .client import Client, NoConnection, find_socket, read_token
    try:
        token = read_token(token_file) if token_file else None
    except OSError as e:
        sys.stderr.write(f"onika: error: cannot read the token file {token_file}: {e.strerror}\n")
        return None, EXIT_USAGE
    try:
        address = find_socket(target)
        return Client(address, token=token, timeout=timeout), None
    except ValueError as e:
        sys.stderr.write(f"onika: error: {e}\n")
        return None, EXIT_USAGE
    except NoConnection as e:
        sys.stderr.write(f"onika: {e}\n")
        return None, EXIT_ERRORS


_CTL_OPTIONS = {"--token": "token", "--samples": "samples", "--timeout": "timeout"}


def _ctl_options_after(args) -> Optional[str]:
    """ctl's own options may also follow METHOD (`ctl SOCK subscribe q
    --samples 3`): take them out of ARGS. A problem, or None."""
    rest, words = [], list(args.args)
    while words:
        w = words.pop(0)
        name, eq, value = w.partition("=")
        if name in _CTL_OPTIONS:
            if not eq:
                if not words:
                    return f"{name} needs a value"
                value = words.pop(0)
            try:
                conv = {"samples": int, "timeout": float}.get(_CTL_OPTIONS[name], str)
                setattr(args, _CTL_OPTIONS[name], conv(value))
            except ValueError:
                return f"{name}: {value!r} is not a number"
        else:
            rest.append(w)
    args.args = rest
    return None


def cmd_ctl(args) -> int:
    import json
    from .client import NoConnection, OperatorError
    from .console import UsageError, parse_command
    problem = _ctl_options_after(args)
    if problem:
        sys.stderr.write(f"onika: error: {problem}\n")
        return EXIT_USAGE
    try:
        method, params = parse_command([args.method, *args.args])
    except UsageError as e:
        sys.stderr.write(f"onika: error: {e}\n")
        return EXIT_USAGE
    if method in ("watch", "help", "quit", "exit"):
        sys.stderr.write(f"onika: error: '{method}' is a command of the console (onika attach), not a method\n")
        return EXIT_USAGE
    client, status = _connect(args.socket, args.token, args.timeout)
    if client is None:
        return status
    with client:
        try:
            if method == "subscribe":
                sub = client.subscribe(params.pop("vars"), **params)
                print(json.dumps(sub.reply), flush=True)
                n = 0
                try:
                    for s in sub:
                        print(json.dumps({"subscription": s.subscription, "time": s.time, "cycle": s.cycle,
                                          "values": s.values, "dropped": s.dropped}), flush=True)
                        n += 1
                        if args.samples is not None and n >= args.samples:
                            break
                except KeyboardInterrupt:
                    pass
                sub.close()
                return EXIT_OK
            result = client.request(method, params, timeout=None if method == "step" else args.timeout)
        except OperatorError as e:
            print(json.dumps(e.as_json()))
            return EXIT_ERRORS
        except TypeError as e:   # subscribe with a param the client does not take
            sys.stderr.write(f"onika: error: {method}: {e}\n")
            return EXIT_USAGE
        except NoConnection as e:
            sys.stderr.write(f"onika: {e}\n")
            return EXIT_ERRORS
    print(json.dumps(result))
    return EXIT_OK


def cmd_attach(args) -> int:
    from .client import NoConnection
    from .console import Console
    client, status = _connect(args.target, args.token, 10.0)
    if client is None:
        return status
    with client:
        try:
            console = Console(client)
        except NoConnection as e:
            sys.stderr.write(f"onika: {e}\n")
            return EXIT_ERRORS
        if sys.stdin.isatty() and sys.stdout.isatty():
            return console.run_terminal()
        return console.run_lines(sys.stdin)


def cmd_view(args) -> int:
    try:
        from .view.server import Workbench, serve
        from .view.project import Project
    except ImportError as e:
        sys.stderr.write(f"onika: error: the workbench needs {e.name}, which is not installed: "
                         "run 'make setup' (or pip install the project again)\n")
        return EXIT_USAGE
    what, why = _what_is(args.target)
    if why or what is None:
        sys.stderr.write(f"onika: error: {why or f'no such file or folder: {args.target}'}\n")
        return EXIT_USAGE
    if not 0 <= args.port <= 65535:
        sys.stderr.write(f"onika: error: --port {args.port}: give 0 to 65535\n")
        return EXIT_USAGE
    run = frames = None
    target = Path(args.target)
    if what == "file" and target.suffix == ".csv":
        from .plot import PlotError, load_run
        try:
            load_run(target)
        except PlotError as e:
            sys.stderr.write(f"onika: error: {e}\n")
            return EXIT_USAGE
        run, target = target.resolve(), Path(".")
    if args.frames:
        if run is None:
            sys.stderr.write("onika: error: --frames goes with a run log: onika view RUN.csv --frames DIR\n")
            return EXIT_USAGE
        frames = Path(args.frames)
        if not frames.is_dir():
            sys.stderr.write(f"onika: error: --frames {args.frames}: not a folder (give the program's --render DIR)\n")
            return EXIT_USAGE
    address = token = None
    if args.attach:
        from .client import find_socket, read_token
        try:
            token = read_token(args.token) if args.token else None
            address = find_socket(args.attach)
        except OSError as e:
            sys.stderr.write(f"onika: error: cannot read the token file {args.token}: {e.strerror}\n")
            return EXIT_USAGE
        except ValueError as e:
            sys.stderr.write(f"onika: error: {e}\n")
            return EXIT_USAGE
    bench = Workbench(Project(target), attach=address, attach_token=token, run=run, frames=frames)
    return serve(bench, args.port)


def _said(paths) -> None:
    for p in paths:
        sys.stderr.write(f"onika: wrote {p}\n")


def cmd_init(args) -> int:
    from .new import NewError, init_files, write
    folder = Path(args.dir)
    if not folder.is_dir():
        sys.stderr.write(f"onika: error: {args.dir} is not a folder\n")
        return EXIT_USAGE
    try:
        files = init_files(folder)
        _said(write(folder, files, replace=tuple(files)))
    except (NewError, OSError) as e:
        sys.stderr.write(f"onika: error: {e}\n")
        return EXIT_ERRORS
    if not files:
        sys.stderr.write(f"onika: {folder} is set up already\n")
    return EXIT_OK


def cmd_new(args) -> int:
    from .new import NewError, app_files, init_files, job_files, module_files, write
    from .search import find_project_file
    folder = Path(args.dir)
    if not folder.is_dir():
        sys.stderr.write(f"onika: error: {args.dir} is not a folder\n")
        return EXIT_USAGE
    try:
        files = (module_files(args.name, args.lang) if args.what == "module" else
                 job_files(args.name, args.module) if args.what == "job" else app_files(args.name, args.job))
        setup = init_files(folder) if find_project_file(folder) is None else {}
        _said(write(folder, {**setup, **files}, replace=tuple(setup)))
    except (NewError, OSError) as e:
        sys.stderr.write(f"onika: error: {e}\n")
        return EXIT_ERRORS
    here = folder.resolve()
    dirs = [d.path for d in Workspace([], cwd=here).search_dirs if d.recursive and d.origin != "library"]
    if not any(here == d or d in here.parents for d in dirs):
        project = find_project_file(here)
        sys.stderr.write(f"onika: note: {args.dir} is not on the search path of {project}: add it to its "
                         "'search' list, or the documents here will not find each other\n")
    if args.what == "module":
        sys.stderr.write(f"onika: use it in a job: onika new job JOB --module {args.name}; "
                         f"run its unit test: onika test {Path(args.dir) / args.name}\n")
    return EXIT_OK


def cmd_test(args) -> int:
    import subprocess
    from .new import build_unit_test, unit_test_source
    p = Path(args.module)
    if p.is_dir():
        found = sorted(p.glob("*.module.yaml"))
        if len(found) != 1:
            sys.stderr.write(f"onika: error: {p} holds {len(found)} module descriptors; name one\n")
            return EXIT_USAGE
        p = found[0]
    ws = Workspace([p] if p.exists() else [])
    path = p if p.exists() else ws.resolve("module", args.module, None)
    m = ws.module_at(path) if path is not None else None
    if m is None:
        return _print_diagnostics(ws, "text") or EXIT_ERRORS
    test = unit_test_source(Path(m.dir), m.name)
    if test is None:
        sys.stderr.write(f"onika: error: module '{m.name}' has no unit test: no test_{m.name}.c or "
                         f"test_{m.name}.cpp in {ws.shown(Path(m.dir))}\n")
        return EXIT_ERRORS
    exe, why = build_unit_test(m, test, Path(m.dir) / "build" / "test")
    if exe is None:
        sys.stderr.write(f"onika: error: building the unit test of module '{m.name}' failed:\n{why}\n")
        return EXIT_ERRORS
    sys.stdout.flush()
    r = subprocess.run([str(exe)], cwd=m.dir)
    return EXIT_OK if r.returncode == 0 else EXIT_ERRORS


def tune_gc() -> None:
    """A run is short and builds many objects without cycles (a node per YAML
    value): collect cycles less often. On a 1000-task job this saves about
    15% of the CPU time (tests/bench, figure 6; a third while the per-document
    loaders and the plan were still freed by the cycle collector)."""
    gc.set_threshold(100_000, 50, 100)


def main(argv: Optional[list[str]] = None) -> int:
    tune_gc()
    argv = sys.argv[1:] if argv is None else list(argv)
    program_args: list[str] = []
    if argv[:1] == ["run"] and "--" in argv:  # `onika run APP -- ARGS`: ARGS are the program's
        i = argv.index("--")
        argv, program_args = argv[:i], argv[i + 1:]
    args = _parser().parse_args(argv)
    args.program_args = program_args
    if args.command is None:
        _parser().print_help(sys.stderr)
        return EXIT_USAGE
    if args.command in ("build", "run"):
        exe = fastbuild.up_to_date(args.app, args.output, getattr(args, "sanitize", None))
        if exe is not None:
            if os.environ.get("ONIKA_FAST_REPORT") == "1":
                sys.stderr.write("onika: the last build's inputs are unchanged: not checked again (fastbuild.py)\n")
            sys.stderr.write(f"onika: built {fastbuild.shown(exe)} (up to date)\n")
            if args.command == "build":
                return EXIT_OK
            sys.stdout.flush()
            sys.stderr.flush()
            os.execv(str(exe), [str(exe), *program_args])
    _load()
    try:
        return {"check": cmd_check, "explain": cmd_explain, "lexicon": cmd_lexicon, "draw": cmd_draw,
                "build": cmd_build, "run": cmd_run, "ctl": cmd_ctl, "attach": cmd_attach, "plot": cmd_plot,
                "video": cmd_video, "view": cmd_view, "robot": cmd_robot, "fetch": cmd_fetch,
                "libraries": cmd_libraries, "init": cmd_init, "new": cmd_new, "test": cmd_test}[args.command](args)
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        sys.stderr.write("onika: interrupted\n")
        return 130
    except Exception as e:  # the last line of defence: a bug must not look like a user's mistake
        if os.environ.get("ONIKA_DEBUG") == "1":
            raise
        where = traceback.extract_tb(e.__traceback__)[-1]
        sys.stderr.write(f"onika: internal error: {type(e).__name__}: {e}\n"
                         f"  at {os.path.basename(where.filename)}:{where.lineno} ({where.name})\n"
                         "  This is a bug in Onika, not in your documents. Please report it with the command "
                         "you ran; ONIKA_DEBUG=1 shows the full trace.\n")
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
