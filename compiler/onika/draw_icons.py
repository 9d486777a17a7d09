"""The pieces of `onika draw`'s pictures (draw.py): the dot graph as text,
and the HTML-like labels of the icons: a module's block with its pins, the
mode legend, the red notes of diagnostics.
"""

from __future__ import annotations

import html
import re
import textwrap
from dataclasses import dataclass, field
from typing import Optional

from .diagnostics import Diagnostic
from .model import INPUTS, OUTPUTS, Module, Port

FONT = "DejaVu Sans"
RED = "#c00000"
DIM = "#a0a0a0"
HEAD = "#34495e"
CRITICAL = "#b35900"
FORMATS = ("svg", "png", "pdf")

# The six modes (seed 4.3.2): the side says the direction, the marker and the
# pin's fill say const, var or both.
MARK = {"const": "\u25a0", "var": "\u25b6", "both": "\u25c6"}          # ■ ▶ ◆
FILL = {"const": "#e3e3e3", "var": "#ffffff", "both": "#dcebf9"}
MODE_WORDS = {"const": "const: once, at Init", "var": "var: every cycle",
              "both": "both: at Init, then every cycle"}


def esc(text) -> str:
    return html.escape(str(text), quote=True)


def wrap(text: str, width: int = 46) -> str:
    """Text for an HTML-like label: escaped, wrapped, lines left-aligned."""
    lines = textwrap.wrap(" ".join(str(text).split()), width) or [""]
    return '<BR ALIGN="LEFT"/>'.join(esc(l) for l in lines) + '<BR ALIGN="LEFT"/>'


def kind_of(mode: str) -> str:
    return mode.split("-", 1)[1]


def fmt_value(data) -> str:
    if isinstance(data, tuple):
        return "[" + ", ".join(fmt_value(d) for d in data) + "]"
    if isinstance(data, bool):
        return "true" if data else "false"
    if isinstance(data, float) and data.is_integer() and abs(data) < 1e15:
        return str(int(data))
    return str(data)


def port_text(p: Port) -> str:
    shape = "" if p.shape.kind == "scalar" else str(p.shape)
    unit = f" {p.unit}" if p.unit else ""
    return f"{p.type}{shape}{unit}"


def pid(name: str) -> str:
    """A port name for dot: letters, digits and '_' only."""
    return "p_" + re.sub(r"[^A-Za-z0-9_]", "_", name)


# --- the graph as text --------------------------------------------------------

def q(s: str) -> str:
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def attrs(**kw) -> str:
    parts = []
    for k, v in kw.items():
        if v is None:
            continue
        k = k.rstrip("_")
        v = str(v)
        parts.append(f"{k}=<{v[1:-1]}>" if v.startswith("<") and v.endswith(">") else f"{k}={q(v)}")
    return "[" + ", ".join(parts) + "]" if parts else ""


@dataclass
class Graph:
    lines: list[str] = field(default_factory=list)

    def add(self, line: str) -> None:
        self.lines.append(line)

    def node(self, name: str, **kw) -> None:
        self.add(f"{q(name)} {attrs(**kw)}")

    def edge(self, a: str, b: str, **kw) -> None:
        self.add(f"{a} -> {b} {attrs(**kw)}")

    def source(self, name: str, **kw) -> str:
        head = [f"digraph {q(name)} {{",
                f"graph {attrs(fontname=FONT, fontsize=12, pad='0.25', **kw)}",
                f"node [fontname={q(FONT)}, fontsize=10, shape=plaintext, margin=0]",
                f"edge [fontname={q(FONT)}, fontsize=9]"]
        return "\n".join(head + self.lines + ["}"]) + "\n"


def end(node: str, port: Optional[str] = None, side: Optional[str] = None) -> str:
    out = q(node)
    if port:
        out += ":" + q(port)
    if side:
        out += ":" + side
    return out


# --- diagnostics ----------------------------------------------------------------

def problem_lines(diags: list[Diagnostic]) -> str:
    def text(d: Diagnostic) -> str:
        return f"{d.code} {d.pos}: {d.message}" if d.pos else f"{d.code}: {d.message}"
    return "".join(f'<TR><TD ALIGN="LEFT"><FONT COLOR="{RED}">{wrap(text(d), 70)}</FONT></TD></TR>' for d in diags)


def note(g: Graph, name: str, diags: list[Diagnostic], near: Optional[str] = None) -> None:
    """The diagnostics at fault, in red, beside the icon (near) or alone."""
    if not diags:
        return
    g.node(name, label=f'<<TABLE BORDER="1" COLOR="{RED}" CELLBORDER="0" CELLPADDING="3">'
                       f"{problem_lines(diags)}</TABLE>>")
    if near:
        g.edge(q(near), q(name), style="dotted", color=RED, arrowhead="none", constraint="false")


# --- icons ------------------------------------------------------------------------

def pin_cell(p: Port, side: str, var: Optional[str] = None, dim: bool = False, red: bool = False) -> str:
    k = kind_of(p.mode)
    name = p.var if not var or var == p.var else f"{p.var} \u2192 {var}"  # a rename: port → variable
    text = f"{MARK[k]} {name}" if side == "in" else f"{name} {MARK[k]}"
    color = RED if red else (DIM if dim else "black")
    al = "LEFT" if side == "in" else "RIGHT"
    return (f'<TD PORT="{pid(p.var)}" BORDER="1" COLOR="{color}" BGCOLOR="{FILL[k]}" '
            f'ALIGN="{"LEFT" if side == "in" else "RIGHT"}" TOOLTIP="{esc(p.mode)}">'
            f'<FONT COLOR="{color}">{esc(text)}<BR ALIGN="{al}"/><FONT POINT-SIZE="8">{esc(port_text(p))}</FONT>'
            f'<BR ALIGN="{al}"/></FONT></TD>')


def module_table(m: Module, *, title: Optional[str] = None, lines: tuple = (), renames: Optional[dict] = None,
                 modifiers: bool = True, dim: bool = False, red: bool = False, critical_mark: bool = True,
                 extra: str = "", source: str = "") -> str:
    """A module's block icon: a title bar, its summary, its pins (inputs on the
    left, outputs on the right), then lines (rate, set:) and its modifiers.
    source: where the module comes from when it is not the project or Onika
    ('library NAME at COMMIT'), a small label under the title."""
    renames = renames or {}
    border = RED if red else (DIM if dim else (CRITICAL if (m.critical and critical_mark) else "black"))
    head = DIM if dim else (RED if red else HEAD)
    txt = DIM if dim else "black"
    ins = [p for p in m.ports if p.mode in INPUTS]
    outs = [p for p in m.ports if p.mode in OUTPUTS]
    under = ([f"module {m.name}"] if title and title != m.name else []) + \
        (["\u2605 critical"] if m.critical and critical_mark else []) + \
        ([f"\u2913 {source}"] if source else [])
    sep = "  \u00b7  "
    sub_title = f'<BR/><FONT POINT-SIZE="8">{esc(sep.join(under))}</FONT>' if under else ""
    rows = [f'<TR><TD COLSPAN="3" BGCOLOR="{head}"><FONT COLOR="white"><B>{esc(title or m.name)}</B>'
            + sub_title + "</FONT></TD></TR>"]
    if m.summary.strip():
        rows.append(f'<TR><TD COLSPAN="3" ALIGN="LEFT"><FONT COLOR="{txt}" POINT-SIZE="9">'
                    f"{wrap(m.summary, 52)}</FONT></TD></TR>")
    for i in range(max(len(ins), len(outs))):
        left = pin_cell(ins[i], "in", renames.get(ins[i].var), dim) if i < len(ins) else "<TD></TD>"
        right = pin_cell(outs[i], "out", renames.get(outs[i].var), dim) if i < len(outs) else "<TD></TD>"
        rows.append(f"<TR>{left}<TD WIDTH=\"16\"></TD>{right}</TR>")
    for line in lines:
        rows.append(f'<TR><TD COLSPAN="3" ALIGN="LEFT"><FONT COLOR="{txt}">{esc(line)}</FONT></TD></TR>')
    if modifiers and m.modifiers:
        rows.append(f'<TR><TD COLSPAN="3" ALIGN="LEFT" SIDES="T"><FONT COLOR="{txt}" POINT-SIZE="9">'
                    "<I>modifiers</I></FONT></TD></TR>")
        for mod in m.modifiers:
            shape = "" if mod.shape.kind == "scalar" else str(mod.shape)
            t = f"{mod.name} : {mod.object_type + ' object' if mod.object_type else mod.type + shape}"
            if mod.default is not None:
                t += f" = {fmt_value(mod.default.data)}"
            if mod.unit:
                t += f" {mod.unit}"
            if mod.live:
                t += "  [live]"
            rows.append(f'<TR><TD COLSPAN="3" ALIGN="LEFT"><FONT COLOR="{txt}" POINT-SIZE="9">{esc(t)}'
                        "</FONT></TD></TR>")
    bg = "#f4f4f4" if dim else "white"
    return (f'<<TABLE BORDER="{3 if m.critical and critical_mark and not dim else 2}" CELLBORDER="0" '
            f'CELLSPACING="2" CELLPADDING="3" COLOR="{border}" BGCOLOR="{bg}">{"".join(rows)}{extra}</TABLE>>')


def legend(g: Graph) -> None:
    rows = "".join(f'<TR><TD BORDER="1" BGCOLOR="{FILL[kind_of(m)]}" ALIGN="{"LEFT" if m in INPUTS else "RIGHT"}">'
                   f'{esc(MARK[kind_of(m)] + " " + m if m in INPUTS else m + " " + MARK[kind_of(m)])}</TD><TD ALIGN="LEFT">'
                   f'{esc(("input, left: " if m in INPUTS else "output, right: ") + MODE_WORDS[kind_of(m)])}'
                   f"</TD></TR>" for m in ("in-const", "out-const", "in-var", "out-var", "in-both", "out-both"))
    g.node("legend", label=f'<<TABLE BORDER="0" CELLSPACING="2" CELLPADDING="2"><TR><TD COLSPAN="2" ALIGN="LEFT">'
                           f"<B>pins</B></TD></TR>{rows}</TABLE>>")


def broken_icon(name: str, what: str) -> str:
    return (f'<<TABLE BORDER="2" COLOR="{RED}" CELLBORDER="0" CELLPADDING="4"><TR><TD BGCOLOR="{RED}">'
            f'<FONT COLOR="white"><B>{esc(name)}</B></FONT></TD></TR><TR><TD>'
            f'<FONT COLOR="{RED}">{esc(what)}</FONT></TD></TR></TABLE>>')


def type_color(name: str) -> str:
    """A pale colour per object type, the same on every run (no hash())."""
    palette = ("#f9e79f", "#aed6f1", "#f5cba7", "#d2b4de", "#a9dfbf", "#f5b7b1")
    return palette[sum(name.encode()) % len(palette)]
