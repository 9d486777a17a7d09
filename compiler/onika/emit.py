"""Stage 6: Plan -> C text. Pure: these functions return strings.

Nothing is decided here (the plan has decided everything); emission only
prints, through templates/program.c.j2, with every string escaped for C
and every comment made safe.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import jinja2

from . import __version__
from .model import INPUTS, Module
from .plan import C_TYPE, Plan

# The version of the runtime's contract (ONK_ABI_VERSION in
# runtime/include/onika.h) that the generated C is written for; the program
# refuses to compile against any other.
ABI_VERSION = 3


def c_str(s: str) -> str:
    """A C string literal meaning exactly s (as UTF-8 bytes). Octal escapes
    for everything outside printable ASCII, and '?' escaped against
    trigraphs."""
    out = ['"']
    for b in s.encode("utf-8"):
        c = chr(b)
        if c == '"' or c == "\\":
            out.append("\\" + c)
        elif c == "?":
            out.append("\\?")
        elif 0x20 <= b < 0x7F:
            out.append(c)
        else:
            out.append(f"\\{b:03o}")
    out.append('"')
    return "".join(out)


def c_comment(s) -> str:
    """Text safe inside /* */: printable ASCII only, no comment terminator,
    no trigraph."""
    text = str(s)
    if not (text.isascii() and text.isprintable()):  # printable ASCII is exactly 0x20-0x7e
        text = "".join(c if 0x20 <= ord(c) < 0x7F else "?" for c in text)
    while "*/" in text or "/*" in text or "??" in text:
        text = text.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")
    return text


def c_num(x) -> str:
    """A C double literal that reads back as exactly the same double."""
    f = float(x)
    r = repr(f)
    if "inf" in r or "nan" in r:  # the checker refuses these; never emit them silently
        raise ValueError(f"non-finite number {r} reached emission")
    return r if ("." in r or "e" in r) else r + ".0"


def c_hz(q: Fraction) -> str:
    f = float(q)
    return f"{f:g}" if f == int(f) else f"{f:.6g}"


def _environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(Path(__file__).parent / "templates")),
                             autoescape=False, trim_blocks=True, lstrip_blocks=True,
                             keep_trailing_newline=True, undefined=jinja2.StrictUndefined)
    env.filters.update(c_str=c_str, c_comment=c_comment, c_num=c_num, c_hz=c_hz)
    return env


def program_c(plan: Plan) -> str:
    """The generated program: the constant tables and main()."""
    env = _environment()
    env.filters["task_name"] = lambda i: plan.tasks[i].name
    try:
        return env.get_template("program.c.j2").render(plan=plan, version=__version__, types=C_TYPE, abi=ABI_VERSION)
    finally:
        # The environment and its template refer to each other, so they are
        # freed by the cycle collector, whenever it next runs; the filter
        # must not keep the plan (every task, variable and module) alive
        # with them until then.
        del env.filters["task_name"]


ROUTINES = ("init", "on", "cycle", "off", "kill", "error", "clear")   # seed 3.4, in onk_module's order

# The C element type of a port as the module sees it in the local table:
# the runtime's onk_type (onika.h, "Element type of a state variable"),
# whose bool is one byte, 0 or 1 (uint8_t, not C's bool).
C_ELEMENT = {"double": "double", "float": "float", "int32": "int32_t", "int64": "int64_t",
             "uint32": "uint32_t", "bool": "uint8_t"}


def port_accessors(m: Module) -> list[tuple[str, str, str]]:
    """(port var, accessor name, length accessor name) for each port, or
    None for a name that would collide with another name of NAME.ports.h
    (a port called 'init' or 'N_PORTS', 'PORT_x' or 'MOD_x' when x is a
    port or a modifier, 'x_len' beside a port 'x'): that port has no
    accessor (or no length accessor) and is read with ONK_PORT."""
    taken = {f"{m.name}_PORT_{p.var}" for p in m.ports} | {f"{m.name}_MOD_{mod.name}" for mod in m.modifiers}
    taken |= {f"{m.name}_N_PORTS", f"{m.name}_N_MODS"} | {f"{m.name}_{r}" for r in ROUTINES}
    access = [f"{m.name}_{p.var}" for p in m.ports]
    length = [f"{m.name}_{p.var}_len" for p in m.ports]
    out = []
    for p, a, n in zip(m.ports, access, length):
        clash_a = a in taken or a in length
        clash_n = n in taken or n in access
        out.append((p.var, None if clash_a else a, None if clash_n else n))
    return out


def module_header(m: Module) -> str:
    """NAME.ports.h: the index of each of a module's ports and modifiers, as
    its C source uses them (ctx->port[NAME_PORT_q], onk_mod(ctx, NAME_MOD_kp, j)),
    and a typed accessor for each port: NAME_VAR(ctx), a pointer to its
    elements in the local table (to const for an input), and
    NAME_VAR_len(ctx), its element count. VAR is the module's name of the
    port (a job that renames the variable does not change it)."""
    guard = f"{m.name.upper()}_PORTS_H"
    lines = [f"/* {m.name}.ports.h - generated by onika {__version__} from {m.name}.module.yaml; do not edit */",
             f"#ifndef {guard}", f"#define {guard}", '#include "onika.h"',
             "#ifdef __cplusplus", 'extern "C" {', "#endif", "enum {"]
    for i, p in enumerate(m.ports):
        lines.append(f"    {m.name}_PORT_{p.var} = {i}, /* {p.mode} {p.type} {c_comment(p.shape)} */")
    lines.append(f"    {m.name}_N_PORTS = {len(m.ports)}")
    lines.append("};")
    lines.append("enum {")
    for i, mod in enumerate(m.modifiers):
        lines.append(f"    {m.name}_MOD_{mod.name} = {i}, /* {mod.type} {c_comment(mod.shape)} */")
    lines.append(f"    {m.name}_N_MODS = {len(m.modifiers)}")
    lines.append("};")
    lines.append("/* the routines are linked as onkm_NAME_*: a module name never takes a library's symbol */")
    for r in ROUTINES:
        lines.append(f"#define {m.name}_{r} onkm_{m.name}_{r}")
    lines.append(f"ONK_MODULE_DECLARE({m.name});")
    if m.ports:
        lines.append("/* the ports, typed: a pointer to the port's elements in the task's local table (to const")
        lines.append(" * for an input), a scalar's being element [0]; _len is the element count, fixed at creation */")
    for p, (var, access, length) in zip(m.ports, port_accessors(m)):
        t = C_ELEMENT[p.type]
        unit = f" {c_comment(p.unit)}" if p.unit else ""
        lines.append(f"/* {var}: {p.mode} {p.type} {c_comment(p.shape)}{unit} */")
        if access is None:
            lines.append(f"/* no accessor {m.name}_{c_comment(var)}: the name is taken in this header; "
                         f"use ONK_PORT(ctx, {m.name}_PORT_{var}, {t}) */")
        elif p.mode in INPUTS:
            lines.append(f"static inline const {t} *{access}(const onk_ctx *ctx) "
                         f"{{ return (const {t} *)ctx->port[{m.name}_PORT_{var}]; }}")
        else:
            lines.append(f"static inline {t} *{access}(onk_ctx *ctx) "
                         f"{{ return ({t} *)ctx->port[{m.name}_PORT_{var}]; }}")
        if length is None:
            lines.append(f"/* no accessor {m.name}_{c_comment(var)}_len: the name is taken in this header; "
                         f"use ctx->port_len[{m.name}_PORT_{var}] */")
        else:
            lines.append(f"static inline uint32_t {length}(const onk_ctx *ctx) "
                         f"{{ return ctx->port_len[{m.name}_PORT_{var}]; }}")
    lines += ["#ifdef __cplusplus", "}", "#endif", "#endif"]
    return "\n".join(lines) + "\n"
