"""`onika ctl` and `onika attach`: the operator's commands as words, and
their replies as text. Part of the command-line layer (with cli.py).

The pure part, tested on its own: parse_command() turns the words a user
types (`set pid.kp 50`, `off logger`, `read q q_err`, `step 10`, or any
`METHOD key=value ...`) into a method and its params; complete() gives the
completion candidates from what `describe` said; format_status(),
format_result() and format_error() write replies for people.

Console is `onika attach`: a prompt_toolkit prompt with history and
completion on a terminal, or commands read line by line from a pipe (each
reply printed), and `watch VAR...`: a live table of the variables, from a
subscription, until Enter or Ctrl-C.
"""

from __future__ import annotations

import json
import math
import os
import queue
import re
import sys
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Optional, TextIO

from prompt_toolkit.completion import Completer as _PTCompleter
from prompt_toolkit.completion import Completion

from .client import METHODS, Client, NoConnection, OperatorError, Sample, Subscription

CONSOLE_ONLY = ("help", "watch", "quit", "exit")   # attach's own commands, never sent

USAGE = {
    "describe": "describe                      the program: subsystems, jobs, tasks, modifiers, variables",
    "status": "status                        the running program: jobs, tasks, timing, the monitor",
    "read": "read VAR...                   one sample of these variables",
    "subscribe": "subscribe VAR... [rate=HZ]    (ctl) samples of these variables, printed as they come",
    "unsubscribe": "unsubscribe N                 end subscription N",
    "set": "set TASK.MODIFIER VALUE...    change a modifier (one value for every element, or one each)",
    "on": "on TASK                       turn a task on",
    "off": "off TASK                      turn a task off",
    "clear": "clear TASK                    the clear signal to a task in error",
    "pause": "pause                         stop before the next instant (simulated clock)",
    "resume": "resume                        go on after a pause",
    "step": "step [N]                      run N instants (default 1), then pause",
    "stop": "stop                          the orderly shutdown (as SIGTERM)",
    "watch": "watch VAR... [rate=HZ] [samples=N]   a live table of these variables; Enter or Ctrl-C ends it",
    "help": "help [COMMAND]                these lines",
    "quit": "quit                          leave (the program goes on); also exit, Ctrl-D",
}

_KEY = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)=(.*)$", re.S)
_NUMBER = re.compile(r"^[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?$")


class UsageError(ValueError):
    """Words that do not make a request; the message says the form."""


def parse_value(text: str) -> Any:
    """JSON when it parses (50, 2.5, true, [1, 2], "x", null), a list of
    numbers for `1,2,3` (as --set writes them), else the text itself."""
    try:
        v = json.loads(text)
    except ValueError:
        v = text
    else:
        if isinstance(v, float) and not math.isfinite(v):   # NaN, Infinity: not JSON a program reads
            return text
        return v
    parts = [p.strip() for p in text.split(",")]
    if len(parts) > 1 and all(_NUMBER.match(p) for p in parts):
        return [int(p) if re.fullmatch(r"[-+]?\d+", p) else float(p) for p in parts]
    return text


def _names(words: Iterable[str]) -> list[str]:
    """`q q_err` or `q,q_err`: the names."""
    return [n for w in words for n in w.split(",") if n]


def parse_command(words: list[str]) -> tuple[str, dict]:
    """The words of one command -> (method, params).

    `key=value` words are params (values as parse_value reads them); the
    rest are positional, with a shape for each method:
        set TASK.MOD VALUE...   (or set TASK.MOD=VALUE)    on|off|clear TASK
        read VAR...   subscribe VAR... [rate=HZ]   unsubscribe N   step [N]
    Raises UsageError."""
    if not words:
        raise UsageError("no command ('help' lists them)")
    method, args = words[0], words[1:]
    params: dict = {}
    pos: list[str] = []
    for a in args:
        m = _KEY.match(a)
        if m:
            params[m.group(1)] = parse_value(m.group(2))
        else:
            pos.append(a)
    usage = USAGE.get(method, "").split("  ")[0]
    if method == "set":
        if len(pos) == 1 and "=" in pos[0] and "value" not in params:
            target, _, value = pos[0].partition("=")
            pos = [target, value]
        if pos and "target" not in params:
            params["target"], pos = pos[0], pos[1:]
        if pos:
            if "value" in params:
                raise UsageError(f"set: a value both as value= and as {pos[0]!r}; usage: {usage}")
            values = [parse_value(p) for p in pos]
            params["value"] = values[0] if len(values) == 1 else values
        if "target" not in params or "value" not in params:
            raise UsageError(f"set needs a modifier and a value; usage: {usage} (for example set pid.kp 50)")
    elif method in ("on", "off", "clear"):
        if pos:
            if len(pos) > 1 or "task" in params:
                raise UsageError(f"{method} takes one task; usage: {usage}")
            params["task"] = pos[0]
        if "task" not in params:
            raise UsageError(f"{method} needs a task; usage: {usage}")
    elif method in ("read", "subscribe", "watch"):
        if pos:
            if "vars" in params:
                raise UsageError(f"{method}: variables both as vars= and as words; usage: {usage}")
            params["vars"] = _names(pos)
        if isinstance(params.get("vars"), str):
            params["vars"] = _names([params["vars"]])
        if not params.get("vars"):
            raise UsageError(f"{method} needs one variable or more; usage: {usage}")
    elif method in ("unsubscribe", "step"):
        key = "subscription" if method == "unsubscribe" else "n"
        if pos:
            if len(pos) > 1 or key in params:
                raise UsageError(f"{method} takes one number; usage: {usage}")
            params[key] = parse_value(pos[0])
        if method == "unsubscribe" and key not in params:
            raise UsageError(f"unsubscribe needs the subscription's number; usage: {usage}")
        if key in params and (isinstance(params[key], bool) or not isinstance(params[key], int)):
            raise UsageError(f"{method}: {params[key]!r} is not a whole number; usage: {usage}")
    elif pos:
        shown = usage or f"{method} key=value..."
        raise UsageError(f"{method} takes no words other than key=value ({' '.join(pos)!r}); usage: {shown}")
    return method, params


# --- names, from describe, for completion ------------------------------------------

@dataclass(frozen=True)
class Names:
    """What can be completed: the program's names, as `describe` gives them."""

    tasks: tuple = ()        # names a command may use (qualified where two subsystems share one)
    modifiers: tuple = ()    # TASK.MODIFIER
    live: frozenset = frozenset()  # the live ones among them
    variables: tuple = ()
    elements: dict = field(default_factory=dict)   # variable -> element names (when the program gives them)
    units: dict = field(default_factory=dict)      # variable -> unit
    application: str = ""


def names_from_describe(d: Optional[dict]) -> Names:
    if not isinstance(d, dict):
        return Names()
    tasks = [t for t in d.get("tasks") or () if isinstance(t, dict) and t.get("name")]
    count: dict = {}
    for t in tasks:
        count[t["name"]] = count.get(t["name"], 0) + 1
    task_names, mods, live = [], [], set()
    for t in tasks:
        shared = count[t["name"]] > 1
        q = t.get("qualified") or (f"{t.get('subsystem')}/{t['name']}" if t.get("subsystem") else t["name"])
        names = [q] if shared else [t["name"]]
        if not shared and q != t["name"]:
            names.append(q)
        for n in names:
            task_names.append(n)
            for m in t.get("modifiers") or ():
                if isinstance(m, dict) and m.get("name"):
                    mods.append(f"{n}.{m['name']}")
                    if m.get("live"):
                        live.add(f"{n}.{m['name']}")
    variables = [v for v in d.get("variables") or () if isinstance(v, dict) and v.get("name")]
    return Names(tasks=tuple(dict.fromkeys(task_names)), modifiers=tuple(dict.fromkeys(mods)), live=frozenset(live),
                 variables=tuple(v["name"] for v in variables),
                 elements={v["name"]: tuple(v["elements"]) for v in variables if v.get("elements")},
                 units={v["name"]: v["unit"] for v in variables if v.get("unit")},
                 application=str(d.get("application") or ""))


def complete(text: str, names: Names) -> list[str]:
    """The words that may follow `text` (the line up to the cursor), each
    starting with its last, unfinished word."""
    words = text.split()
    current = "" if not words or text[-1:].isspace() else words[-1]
    before = words if current == "" else words[:-1]
    if not before:
        pool: Iterable[str] = (*METHODS, *CONSOLE_ONLY)
    else:
        cmd = before[0]
        n = len(before)   # the position of the word being completed
        if cmd == "set":
            pool = names.modifiers if n == 1 else ()
        elif cmd in ("on", "off", "clear"):
            pool = names.tasks if n == 1 else ()
        elif cmd in ("read", "subscribe", "watch"):
            pool = [v for v in names.variables if v not in before[1:]]
        elif cmd == "help":
            pool = (*METHODS, *CONSOLE_ONLY) if n == 1 else ()
        else:
            pool = ()
    return [w for w in pool if w.startswith(current)]


# --- replies as text ------------------------------------------------------------------

def _num(x: Any) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        return f"{x:.6g}"
    if isinstance(x, list):
        return "[" + ", ".join(_num(v) for v in x) + "]"
    return "-" if x is None else str(x)


def _dur(s: Any) -> str:
    """Seconds for people: 2 ms, 3.1 us."""
    if not isinstance(s, (int, float)) or isinstance(s, bool):
        return "-"
    a = abs(s)
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if a >= f or unit == "ns":
            return f"{s / f:.3g} {unit}"
    return str(s)


def table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    out = []
    for r in [header, *rows]:
        out.append("  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip())
    return "\n".join(out)


def format_status(st: dict) -> str:
    """`status` as tables: the program, its subsystems, its tasks, the monitor."""
    if not isinstance(st, dict):
        return json.dumps(st)
    head = [str(st.get("application", "?")), str(st.get("mode", "")), f"{st.get('clock', '')} clock"]
    if isinstance(st.get("time"), (int, float)):
        head.append(f"t={st['time']:.6f} s")
    if st.get("cycle") is not None:
        head.append(f"cycle {st['cycle']}")
    if st.get("paused"):
        head.append("PAUSED")
    parts = ["  ".join(h for h in head if h)]
    subs = [s for s in st.get("subsystems") or () if isinstance(s, dict)]
    if subs:
        rows = []
        for s in subs:
            lat = s.get("lateness")
            state = "done" if s.get("done") else ("WAITING for clear" if s.get("waiting") else "running")
            rows.append([str(s.get("name", "")), _num(s.get("job")), _num(s.get("step")), _num(s.get("tick")),
                         state, f"{_dur(lat.get('mean'))} / {_dur(lat.get('max'))}" if isinstance(lat, dict) else "-",
                         _num(s.get("overruns"))])
        parts.append(table(["subsystem", "job", "step", "tick", "state", "lateness mean / max", "overruns"], rows))
    tasks = [t for t in st.get("tasks") or () if isinstance(t, dict)]
    if tasks:
        rows = []
        for t in tasks:
            ct = t.get("cycle_time")
            rows.append([str(t.get("name", "")), str(t.get("subsystem", "")), str(t.get("state", "")).upper()
                         if t.get("state") == "error" else str(t.get("state", "")), _num(t.get("cycles")),
                         _dur(t.get("period")),
                         " / ".join(_dur(ct.get(k)) for k in ("last", "mean", "max")) if isinstance(ct, dict) else "-",
                         _num(t.get("overruns"))])
        parts.append(table(["task", "subsystem", "state", "cycles", "period", "cycle time last / mean / max",
                            "overruns"], rows))
    mon = st.get("monitor")
    if isinstance(mon, dict):
        parts.append(f"monitor: {_num(mon.get('clients'))} client(s), {_num(mon.get('samples'))} samples "
                     f"({_num(mon.get('dropped'))} dropped), {_num(mon.get('commands'))} commands "
                     f"({_num(mon.get('commands_dropped'))} dropped)")
    return "\n".join(parts)


def format_command(r: dict) -> str:
    """A command's result in one line."""
    what = r.get("command", "?")
    target = r.get("target") or r.get("task")
    if target:
        what += f" {target}"
    status = r.get("status", "?")
    if status in ("refused", "failed"):
        line = f"{what}: {status}: {r.get('why') or 'no reason given'}"
        return line + (f" (the task is {r['state']})" if r.get("state") else "")
    line = f"{what}: {status}"
    if status == "deferred":
        line += " (not live: it takes effect at the task's next On)"
    elif r.get("applied") and r.get("applied") != "now":
        line += f" ({r['applied']})"
    where = []
    if r.get("subsystem"):
        where.append(f"in {r['subsystem']}")
    if r.get("cycle") is not None:
        where.append(f"at cycle {r['cycle']}")
    if isinstance(r.get("time"), (int, float)):
        where.append(f"t={r['time']:.6f} s")
    if isinstance(r.get("cycle"), int) and isinstance(r.get("queued_cycle"), int):
        n = r["cycle"] - r["queued_cycle"]
        where.append(f"{n} tick{'s' if n != 1 else ''} after it was queued")
    if where:
        line += ", " + ", ".join(where)
    if r.get("state"):
        line += f"; the task is {r['state']}"
    return line


def format_describe(d: dict) -> str:
    """`describe` for people: subsystems, tasks with their modifiers (* live), variables."""
    parts = [f"{d.get('application', '?')}: {d.get('mode', '')} mode, {d.get('clock', '')} clock"]
    for s in d.get("subsystems") or ():
        if isinstance(s, dict):
            parts.append(f"subsystem {s.get('name')}: tick {_dur(s.get('tick'))}"
                         f"{', a service' if s.get('service') else ''}; jobs {', '.join(map(str, s.get('jobs') or ()))}")
    rows = []
    for t in d.get("tasks") or ():
        if isinstance(t, dict):
            mods = ", ".join(f"{m.get('name')}{'*' if m.get('live') else ''}={_num(m.get('value'))}"
                             for m in t.get("modifiers") or () if isinstance(m, dict))
            rows.append([str(t.get("name")), str(t.get("subsystem", "")), str(t.get("module", "")),
                         _dur(t.get("period")), "critical" if t.get("critical") else "", mods or "-"])
    if rows:
        parts.append(table(["task", "subsystem", "module", "period", "", "modifiers (* live: set while on)"], rows))
    vs = []
    for v in d.get("variables") or ():
        if isinstance(v, dict):
            shape = f"[{v['count']}]" if isinstance(v.get("count"), int) and v["count"] != 1 else ""
            vs.append(f"{v.get('name')}{shape}" + (f" {v['unit']}" if v.get("unit") else ""))
    if vs:
        parts.append("variables: " + ", ".join(vs))
    return "\n".join(parts)


def format_sample(r: dict, names: Names = Names()) -> str:
    lines = [f"t={r.get('time', 0):.6f} s, cycle {r.get('cycle')}"] if isinstance(r.get("time"), (int, float)) \
        else []
    for k, v in (r.get("values") or {}).items():
        unit = names.units.get(k)
        lines.append(f"  {k} = {_num(v)}" + (f" {unit}" if unit else ""))
    return "\n".join(lines)


def format_result(method: str, result: Any, names: Names = Names()) -> str:
    """A reply for people: status and describe as tables, a command's
    result in one line, a sample by variable, anything else as indented
    JSON."""
    if method == "status" and isinstance(result, dict):
        return format_status(result)
    if method == "describe" and isinstance(result, dict):
        return format_describe(result)
    if isinstance(result, dict) and "command" in result and "status" in result:
        return format_command(result)
    if method == "read" and isinstance(result, dict):
        return format_sample(result, names)
    return json.dumps(result, indent=2)


def format_error(e: OperatorError) -> str:
    data = e.data if isinstance(e.data, dict) else {}
    if e.code == -32001 and data:
        return format_command(data)
    line = f"error {e.code}: {e.message}"
    valid = data.get("valid")
    if isinstance(valid, list) and valid and not any(str(v) in e.message for v in valid[:3]):
        shown = ", ".join(map(str, valid[:30])) + (", ..." if len(valid) > 30 else "")
        line += f" (valid: {shown})"
    return line


def help_text(topic: Optional[str] = None) -> str:
    if topic:
        if topic not in USAGE:
            return f"no command '{topic}'; 'help' lists them"
        return USAGE[topic]
    order = ["status", "describe", "read", "watch", "set", "on", "off", "clear", "pause", "resume", "step", "stop",
             "help", "quit"]
    return ("commands (Tab completes methods, tasks, TASK.MODIFIER and variables):\n" +
            "\n".join("  " + USAGE[c] for c in order) +
            "\nany other METHOD key=value... is sent as it is (values are JSON when they parse)")


def history_path() -> Path:
    """$XDG_STATE_HOME/onika/history (~/.local/state by default), else ~/.onika_history."""
    state = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local", "state")
    d = Path(state) / "onika"
    try:
        d.mkdir(parents=True, exist_ok=True)
        return d / "history"
    except OSError:
        return Path(os.path.expanduser("~")) / ".onika_history"


# --- the watch view -----------------------------------------------------------------

def watch_columns(vars: list[str], sample: Sample, names: Names) -> list[tuple[str, str]]:
    """(column, value) for each element of each variable of a sample."""
    out = []
    for v in vars:
        val = sample.values.get(v)
        if isinstance(val, list):
            el = names.elements.get(v)
            for i, x in enumerate(val):
                label = el[i] if el and len(el) == len(val) else str(i)
                out.append((f"{v}[{label}]", _num(x)))
        else:
            out.append((v, _num(val)))
    return out


def watch_table(vars: list[str], sample: Optional[Sample], names: Names, note: str = "") -> str:
    """The live table: one row per element, its value and unit."""
    if sample is None:
        return f"waiting for the first sample of {', '.join(vars)} ...{note}"
    rows = []
    for col, val in watch_columns(vars, sample, names):
        rows.append([col, val, names.units.get(col.split("[")[0], "")])
    head = f"t={sample.time:.6f} s  cycle {sample.cycle}  dropped {sample.dropped}{note}"
    return head + "\n" + table(["variable", "value", "unit"], rows)


class Console:
    """`onika attach`: commands to one program, replies as text."""

    def __init__(self, client: Client, out: TextIO = sys.stdout, err: TextIO = sys.stderr):
        self.client = client
        self.out = out
        self.err = err
        self.stopped = False        # the program was told to stop: its connection ending is no failure
        try:
            self.describe = client.describe()
        except OperatorError as e:
            self.describe = None
            self.err.write(f"onika: describe failed ({format_error(e)}): no completion of names\n")
        self.names = names_from_describe(self.describe)

    def say(self, text: str) -> None:
        self.out.write(text + "\n")
        self.out.flush()

    # --- one command --------------------------------------------------------------
    def execute(self, line: str, lines: Optional["_Lines"] = None) -> bool:
        """Run one command line; False when the console should end."""
        try:
            words = _split(line)
        except ValueError as e:
            self.say(f"error: {e}")
            return True
        if not words or words[0].startswith("#"):
            return True
        cmd = words[0]
        if cmd in ("quit", "exit"):
            return False
        if cmd == "help":
            self.say(help_text(words[1] if len(words) > 1 else None))
            return True
        try:
            method, params = parse_command(words)
        except UsageError as e:
            self.say(f"error: {e}")
            return True
        if method == "watch":
            return self.watch(params, lines)
        if method == "subscribe":
            self.say("error: in the console, 'watch VAR... [rate=HZ]' subscribes and shows the samples")
            return True
        try:
            result = self.client.request(method, params, timeout=None if method == "step" else "default")
        except OperatorError as e:
            self.say(format_error(e))
            return True
        if method == "stop":
            self.stopped = True
        self.say(format_result(method, result, self.names))
        return True

    # --- watch ----------------------------------------------------------------------
    def watch(self, params: dict, lines: Optional["_Lines"]) -> bool:
        vars = list(params.pop("vars"))
        rate = params.pop("rate", 10)
        limit = params.pop("samples", None)
        if params:
            self.say(f"error: watch takes rate= and samples=, not {', '.join(params)}")
            return True
        if not isinstance(rate, (int, float)) or isinstance(rate, bool) or rate <= 0:
            self.say("error: watch: rate is a number of samples a second, above 0")
            return True
        if limit is not None and (not isinstance(limit, int) or isinstance(limit, bool) or limit < 1):
            self.say("error: watch: samples is a whole number, at least 1")
            return True
        try:
            sub = self.client.subscribe(vars, rate)
        except OperatorError as e:
            self.say(format_error(e))
            return True
        with sub:
            if lines is None:
                self._watch_terminal(sub, vars, limit)
            else:
                self._watch_rows(sub, vars, limit, lines)
        return not self.client.closed

    def _watch_rows(self, sub: Subscription, vars: list[str], limit: Optional[int], lines: "_Lines") -> None:
        """Without a terminal: a header, then a row a sample, until `limit`
        samples, the next line of input, Ctrl-C, or the end of the connection."""
        try:
            self._rows(sub, vars, limit, lines)
        except KeyboardInterrupt:
            pass

    def _rows(self, sub: Subscription, vars: list[str], limit: Optional[int], lines: "_Lines") -> None:
        header = None
        n = 0
        while limit is None or n < limit:
            if limit is None and lines.has_line():
                if lines.peek() == "":
                    lines.get()   # an empty line (Enter) only ends the watch
                return
            try:
                s = sub.get(timeout=0.05)
            except queue.Empty:
                continue
            except NoConnection:
                return
            cols = watch_columns(vars, s, self.names)
            if header is None:
                header = ["time", "cycle", *[c for c, _ in cols]]
                self.say(" ".join(header))
            self.say(" ".join([f"{s.time:.6f}", str(s.cycle), *[v for _, v in cols]]))
            n += 1

    def _watch_terminal(self, sub: Subscription, vars: list[str], limit: Optional[int]) -> None:
        from prompt_toolkit.application import Application
        from prompt_toolkit.key_binding import KeyBindings
        from prompt_toolkit.layout import Layout, Window
        from prompt_toolkit.layout.controls import FormattedTextControl

        state = {"last": None, "n": 0, "note": "   (Enter or Ctrl-C: back to the prompt)"}
        kb = KeyBindings()

        @kb.add("enter")
        @kb.add("c-c")
        @kb.add("q")
        def _leave(event):
            event.app.exit()

        app = Application(layout=Layout(Window(FormattedTextControl(
            lambda: watch_table(vars, state["last"], self.names, state["note"])))),
            key_bindings=kb, refresh_interval=0.1, full_screen=False)

        def feed():
            for s in sub:
                state["last"] = s
                state["n"] += 1
                if limit is not None and state["n"] >= limit:
                    break
            else:
                state["note"] = "   (the subscription ended)"
            if app.is_running:
                app.loop.call_soon_threadsafe(app.exit)

        threading.Thread(target=feed, daemon=True).start()
        app.run()

    # --- the loops ----------------------------------------------------------------
    def run_terminal(self) -> int:
        from prompt_toolkit import PromptSession
        from prompt_toolkit.history import FileHistory, InMemoryHistory
        try:
            history = FileHistory(str(history_path()))
        except OSError:
            history = InMemoryHistory()
        session = PromptSession(history=history, completer=Completer(self), complete_while_typing=False)
        name = self.names.application or "onika"
        self.say(f"connected to {self.client.address} ({name}); 'help' lists the commands, Ctrl-D leaves")
        while True:
            try:
                line = session.prompt(f"{name}> ")
            except KeyboardInterrupt:
                continue
            except EOFError:
                return 0
            status = self._one(line, None)
            if status is not None:
                return status

    def run_lines(self, stream: TextIO) -> int:
        lines = _Lines(stream)
        while True:
            line = lines.get()
            if line is None:
                return 0
            status = self._one(line, lines)
            if status is not None:
                return status

    def _one(self, line: str, lines: Optional["_Lines"]) -> Optional[int]:
        """Run a line; an exit status when the console ends, else None."""
        try:
            go_on = self.execute(line, lines)
        except NoConnection as e:
            if self.stopped:
                self.say("the program has stopped")
                return 0
            self.err.write(f"onika: {e}\n")
            return 1
        if not go_on:
            if self.client.closed and not self.stopped:
                self.err.write(f"onika: the connection to {self.client.address} ended\n")
                return 1
            return 0
        return None


def _split(line: str) -> list[str]:
    """Words as a shell splits them (quotes keep spaces, e.g. value='[1, 2]')."""
    import shlex
    return shlex.split(line, comments=False)


class _Lines:
    """Lines of a stream, read by a thread, so that a watch can see the next
    one coming without waiting for it."""

    def __init__(self, stream: TextIO):
        self._q: queue.Queue = queue.Queue()
        self._next: Any = _NOTHING
        threading.Thread(target=self._read, args=(stream,), daemon=True).start()

    def _read(self, stream: TextIO) -> None:
        for line in stream:
            self._q.put(line.rstrip("\r\n"))
        self._q.put(None)

    def _fill(self, timeout: Optional[float]) -> bool:
        if self._next is _NOTHING:
            try:
                self._next = self._q.get(timeout=timeout) if timeout != 0 else self._q.get_nowait()
            except queue.Empty:
                return False
        return True

    def has_line(self) -> bool:
        """A line (not the end) is waiting."""
        return self._fill(0) and self._next is not None

    def peek(self) -> Optional[str]:
        self._fill(None)
        return self._next

    def get(self) -> Optional[str]:
        """The next line, None at the end."""
        self._fill(None)
        line, self._next = self._next, _NOTHING
        if line is None:
            self._next = None   # the end stays the end
        return line


_NOTHING = object()


class Completer(_PTCompleter):
    """prompt_toolkit's side of complete()."""

    def __init__(self, console: Console):
        self.console = console

    def get_completions(self, document, complete_event):
        text = document.text_before_cursor
        words = text.split()
        current = "" if not words or text[-1:].isspace() else words[-1]
        for w in complete(text, self.console.names):
            meta = "live" if w in self.console.names.live else None
            yield Completion(w, start_position=-len(current), display_meta=meta)
