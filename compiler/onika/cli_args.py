"""The command line's grammar: every command, option and argument of
`onika`, as an argparse parser (cli.py reads the arguments with it, runs the
command, prints and exits).  Usage errors exit 2 with the usage line."""

from __future__ import annotations

import argparse
import sys

from . import __version__

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # usage errors exit 2, with the usage line
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"onika: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="onika", description="Check Onika documents (modules, types, jobs, applications).")
    p.add_argument("--version", action="version", version=f"onika {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    c = sub.add_parser("check", help="check documents and everything they use")
    c.add_argument("files", nargs="+", metavar="FILE", help="documents, or folders of documents")
    c.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    c.add_argument("--explain-transitions", action="store_true",
                   help="for each application, print each job switch: the tasks that go off, come on and carry on")
    c.add_argument("--emit-headers", metavar="DIR",
                   help="write NAME.ports.h of every module the documents use into DIR (for editors; no build)")
    e = sub.add_parser("explain", help="explain a diagnostic code")
    e.add_argument("code", nargs="?", metavar="CODE", help="for example E030; without it, list every code")
    lx = sub.add_parser("lexicon", help="list the modules that can be added to a job")
    lx.add_argument("job", metavar="JOB", help="a job file, or a job name on the search path")
    dr = sub.add_parser("draw", help="draw a module, job or application as icons (SVG, PNG or PDF)",
                        description="Draw DOC as the paper's icons, laid out by Graphviz: a module as a block "
                                    "icon, a job as its canvas of wired tasks, an application as its rows of "
                                    "icons. A document with errors is drawn as far as it can be, the icons at "
                                    "fault in red with the diagnostics beside them.")
    dr.add_argument("doc", metavar="DOC", help="a document file, or a job or application name on the search path")
    dr.add_argument("-o", "--output", required=True, metavar="FILE", help="the picture: FILE.svg, FILE.png or FILE.pdf")
    dr.add_argument("--lexicon", action="store_true",
                    help="DOC is a job: draw every module on the search path, those that cannot join it dimmed")
    dr.add_argument("--with-stills", metavar="DIR",
                    help="DOC is an application: under each action icon, the still of that job from a run's "
                         "--render DIR --render-at-transitions")
    dr.add_argument("--expand", action="store_true",
                    help="open each nested application in place, its gaps filled by the object after it")
    b = sub.add_parser("build", help="generate C for a complete application and build the program")
    b.add_argument("app", metavar="APP", help="an application file, or an application name on the search path")
    b.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the sources and the executable")
    b.add_argument("--sanitize", choices=("address", "thread"),
                   help="build everything with AddressSanitizer+UndefinedBehaviorSanitizer, or ThreadSanitizer")
    r = sub.add_parser("run", help="build an application, then run it",
                       description="Build APP (into build/APP unless -o is given), then run the program with "
                                   "the arguments after '--' (see the program's --help).")
    r.add_argument("app", metavar="APP", help="an application file, or an application name on the search path")
    r.add_argument("-o", "--output", metavar="DIR", help="folder for the build (default: build/APP)")
    ct = sub.add_parser("ctl", help="send one request to a running program (started with --serve)",
                        description="Send one request to a running program's operator endpoint and print its "
                                    "JSON reply: the result (exit 0) or the error object (exit 1). ARGS are "
                                    "key=value (values are JSON when they parse, else strings), or the "
                                    "method's words: set TASK.MOD VALUE..., on|off|clear TASK, read VAR..., "
                                    "subscribe VAR... [rate=HZ], unsubscribe N, step [N].")
    ct.add_argument("socket", metavar="SOCKET", help="the socket (or unix:PATH, tcp:HOST:PORT), or the program")
    ct.add_argument("method", metavar="METHOD", help="status, describe, read, set, on, off, clear, pause, resume, "
                                                     "step, stop, subscribe, unsubscribe")
    ct.add_argument("args", nargs=argparse.REMAINDER, metavar="ARGS", help="key=value, or the method's words")
    ct.add_argument("--token", metavar="FILE", help="the token file given to the program's --serve-token")
    ct.add_argument("--samples", type=int, metavar="N",
                    help="subscribe: stop after N samples (default: until Ctrl-C or the program ends)")
    ct.add_argument("--timeout", type=float, default=10.0, metavar="SECONDS",
                    help="how long to wait for the reply (default 10; step waits for ever)")
    at = sub.add_parser("attach", help="the operator's console on a running program (started with --serve)",
                        description="An interactive console on a running program: commands as in 'onika ctl' "
                                    "('help' lists them), completion of task, modifier and variable names, "
                                    "history, and 'watch VAR...': a live table. Without a terminal it reads "
                                    "commands line by line and prints each reply.")
    at.add_argument("target", metavar="PROGRAM|SOCKET",
                    help="the program (its socket is found), or the socket it printed at start")
    at.add_argument("--token", metavar="FILE", help="the token file given to the program's --serve-token")
    vd = sub.add_parser("video", help="assemble a program's --render frames into a video (ffmpeg)",
                        description="Assemble the frames that a program rendered with --render DIR into an "
                                    "MP4 or a GIF, at the rate they were rendered unless --fps is given.")
    vd.add_argument("folder", metavar="DIR", help="the folder given to the program's --render")
    vd.add_argument("-o", "--output", required=True, metavar="FILE", help="the video: FILE.mp4 or FILE.gif")
    vd.add_argument("--fps", type=float, metavar="HZ", help="frames per second (default: the rendering rate)")
    pl = sub.add_parser("plot", help="draw a run log (RUN.csv and RUN.csv.json) as a figure",
                        description="Draw a run log as a figure: without VAR, measured against reference "
                                    "joint positions, joint torques with their limits and the tracking error, "
                                    "with the job transitions; with VARs, one panel per variable. Several runs "
                                    "are overlaid. Warnings (a torque at its limit on more than 10%% of a job, "
                                    "chatter, an error growing at the end of a job) are printed on stderr.")
    pl.add_argument("args", nargs="+", metavar="RUN.csv|VAR",
                    help="run logs (ending in .csv) and the variables or columns to draw")
    pl.add_argument("-o", "--output", required=True, metavar="FILE", help="the figure: .png, .svg or .pdf")
    vw = sub.add_parser("view", help="the workbench: documents, a running program or a run log, in a browser",
                        description="Serve the workbench on 127.0.0.1 and print its address. FOLDER (default: "
                                    "the current one) or APP: the project's modules, jobs and applications as "
                                    "pictures, with their diagnostics, redrawn when a file changes. --attach: "
                                    "also a running program (started with --serve): its current jobs, task "
                                    "states, plots and commands. RUN.csv: a finished run's plots, transitions "
                                    "and operator actions (with --frames, its rendered frames).")
    vw.add_argument("target", nargs="?", default=".", metavar="FOLDER|APP|RUN.csv",
                    help="a project folder, an application, or a run log (default: the current folder)")
    vw.add_argument("--attach", metavar="PROGRAM|SOCKET", help="attach to a program's operator endpoint at start")
    vw.add_argument("--token", metavar="FILE", help="the token file given to the program's --serve-token")
    vw.add_argument("--frames", metavar="DIR", help="with RUN.csv: the folder of the run's --render frames")
    vw.add_argument("--port", type=int, default=0, metavar="N", help="the port on 127.0.0.1 (default: any free one)")
    fe = sub.add_parser("fetch", help="retrieve the project's libraries into the cache and write onika.lock",
                        description="Retrieve each library of onika.yaml's 'libraries' with git into the cache "
                                    "(ONIKA_CACHE, else $XDG_CACHE_HOME/onika/libraries) and write onika.lock: "
                                    "each library's URL, revision, commit and content hash. A library already "
                                    "locked stays at its commit; a revision that moved upstream is refused "
                                    "(E184) until --update.")
    fe.add_argument("dir", nargs="?", default=".", metavar="DIR", help="the project (default: the current folder)")
    fe.add_argument("--update", action="store_true", help="lock the commits the revisions name now")
    li = sub.add_parser("libraries", help="the project's libraries, or where each part of an application comes from")
    li.add_argument("target", nargs="?", default=".", metavar="APP|DIR",
                    help="an application (file or name), or a project folder (default: the current one)")
    rb = sub.add_parser("robot", help="a robot's URDF as the robot interface will use it; --crosscheck N",
                        description="Check a URDF as onika check does, and print what the robot interface "
                                    "(robot_mujoco) will use: the driven joints root to tip with their limits, "
                                    "effort and velocity, NDOF, the tip, the joints held off the chain. With "
                                    "--crosscheck N: build (once, in $XDG_CACHE_HOME/onika or ~/.cache/onika) and "
                                    "run modules/common/tools/crosscheck.cpp, which compares Simbody and Onika's "
                                    "forward kinematics, both built from Onika's URDF conversion, with MuJoCo "
                                    "2.2's own import at N random configurations: gravity, bias forces, mass "
                                    "matrix, body positions, tool point, Jacobian. Each must agree to 1e-6 "
                                    "relative; exit 1 if one does not.")
    rb.add_argument("urdf", metavar="URDF", help="the robot's URDF file")
    rb.add_argument("--tip", default="", metavar="LINK",
                    help="the link the driven chain ends at (robot_mujoco's modifier tip; default: the end of "
                         "the URDF's only chain)")
    rb.add_argument("--q0", type=_floats, default=None, metavar="V,V,...",
                    help="the start pose to judge (robot.q0: one value per driven joint, rad or m; default: the "
                         "zero pose): within the limits, and singular or not")
    rb.add_argument("--crosscheck", type=_positive_int, metavar="N", help="compare with MuJoCo at N random "
                    "configurations")
    rb.add_argument("--seed", type=_seed, default=None, metavar="S",
                    help="the random configurations' seed (default 20240611)")
    rb.add_argument("--tolerance", action="append", default=[], metavar="QUANTITY=X",
                    help="allow a relative error X for one quantity (gravity, bias, mass, bodies, tool, jacobian) "
                         "instead of 1e-6, shown in the table: only for a disagreement you have explained, such "
                         "as MuJoCo 2.2's diagonalization of the published Panda's inertias (mass, bias: 1e-3, "
                         "tests/models/test_crosscheck.py)")
    _new_parsers(sub)
    return p


def _new_parsers(sub) -> None:
    """onika init, onika new, onika test (new.py)."""
    it = sub.add_parser("init", help="write onika.yaml (if missing) and the editor setting for the schemas",
                        description="Write onika.yaml if the folder has none, and merge into .vscode/settings.json "
                                    "the 'yaml.schemas' setting (read by yaml-language-server) that maps "
                                    "*.module.yaml, *.job.yaml, *.app.yaml, *.types.yaml and onika.yaml to this "
                                    "installation's schemas: documents then need no schema line.")
    it.add_argument("dir", nargs="?", default=".", metavar="DIR", help="the project's folder (default: here)")
    nw = sub.add_parser("new", help="write the skeleton of a module, a job or an application",
                        description="Write a skeleton that passes onika check and builds as it is, into the "
                                    "current folder (or -C DIR); never overwrites a file. Without an onika.yaml "
                                    "here or above, also does what onika init does.")
    nsub = nw.add_subparsers(dest="what", metavar="WHAT", parser_class=_Parser, required=True)
    nm = nsub.add_parser("module", help="NAME/NAME.module.yaml, NAME/NAME.c (or .cpp) and its unit test")
    nm.add_argument("--lang", choices=("c", "c++"), default="c", help="the source's language (default: c)")
    nj = nsub.add_parser("job", help="NAME.job.yaml: a module's task and the library's timer")
    nj.add_argument("--module", metavar="MODULE", help="a module for the job's first task (say, one made with "
                    "onika new module)")
    na = nsub.add_parser("app", help="NAME.app.yaml: one subsystem running a job")
    na.add_argument("--job", required=True, metavar="JOB", help="the job it runs")
    for q in (nm, nj, na):
        q.add_argument("name", metavar="NAME", help="its name: a letter, then letters, digits or '_'")
        q.add_argument("-C", dest="dir", default=".", metavar="DIR", help="write into DIR (default: here)")
    ts = sub.add_parser("test", help="build and run a module's unit test (test_NAME.c beside its descriptor)",
                        description="Generate the module's NAME.ports.h, compile its sources and test_NAME.c (or "
                                    ".cpp) with onika_fake.h (the runtime's include folder) into the module's "
                                    "build/test folder, and run it: exit 0 when every check passed.")
    ts.add_argument("module", metavar="MODULE", help="a descriptor (NAME.module.yaml), its folder, or a module name")


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"N must be a positive integer, not {text!r}")
    return n


def _floats(text: str) -> list[float]:
    try:
        return [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas, not {text!r}") from None


def _seed(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = -1
    if not 0 <= n < 2 ** 64:
        raise argparse.ArgumentTypeError(f"S must be an integer from 0 to 2^64-1, not {text!r}")
    return n
