"""Rules for module descriptors (E020-E024, E026, E027, E130-E132, E171) and type files (E025)."""

from __future__ import annotations

import os

from .. import search
from ..cnames import port_accessors
from ..diagnostics import Note, Reporter
from ..model import INPUTS, INTEGER_ELEMENTS, Module, ObjectType
from .values import range_problem, type_problem


def unique_ports(m: Module, rep: Reporter) -> None:
    """E020: a module has at most one port on each state variable."""
    seen = {}
    for p in m.ports:
        if p.var in seen:
            rep.error("E020", p.pos, f"module '{m.name}' has two ports on state variable '{p.var}'",
                      notes=[Note(seen[p.var].pos, "the first port is here")],
                      help="use one port with mode in-both or out-both if the value is read at Init and every cycle")
        else:
            seen[p.var] = p


def unique_modifiers(m: Module, rep: Reporter) -> None:
    """E021: modifier names are unique in a module."""
    seen = {}
    for mod in m.modifiers:
        if mod.name in seen:
            rep.error("E021", mod.pos, f"module '{m.name}' has two modifiers named '{mod.name}'",
                      notes=[Note(seen[mod.name].pos, "the first one is here")])
        else:
            seen[mod.name] = mod


def modifier_declarations(m: Module, rep: Reporter) -> None:
    """E022: each modifier is either typed (with a valid default, inside its
    range) or filled by an object (with no type or default of its own)."""
    for mod in m.modifiers:
        if mod.object_type:
            if mod.type or mod.default is not None:
                rep.error("E022", mod.pos, f"modifier '{mod.name}' is filled by an object of type "
                          f"'{mod.object_type}', so it takes its type and value from the object",
                          help="remove 'type', 'shape' and 'default' from this modifier")
            continue
        if not mod.type:
            rep.error("E022", mod.pos, f"modifier '{mod.name}' has no type",
                      help="add 'type: double' (or float, int32, int64, uint32, bool, string), "
                           "or 'object: TYPE' if an application object fills it")
            continue
        if mod.min is not None and mod.max is not None and mod.min > mod.max:
            rep.error("E022", mod.pos, f"modifier '{mod.name}' has min {mod.min!r} above max {mod.max!r}")
            continue
        if mod.default is not None:
            why = type_problem(mod.default, mod.type, mod.shape, broadcast=True) or \
                range_problem(mod.default, mod.min, mod.max)
            if why:
                rep.error("E022", mod.default.pos, f"default of modifier '{mod.name}': {why}")


def live_modifiers(m: Module, rep: Reporter) -> None:
    """E027: only a numeric or bool modifier may be live. A live modifier is
    written into the task's slot while it runs (the operator's set); a
    string or path is read once (a file opened in Init, a name), and the
    operator's set cannot change it."""
    for mod in m.modifiers:
        if mod.live and mod.type in ("string", "path"):
            rep.error("E027", mod.live_pos or mod.pos, f"{mod.type} modifier '{mod.name}' cannot be live",
                      notes=[Note(mod.pos, f"modifier '{mod.name}' is declared here")] if mod.live_pos else [],
                      help="remove 'live: true': a string or path changes only with --set, before start-up")


def timing(m: Module, rep: Reporter) -> None:
    """E024: a periodic module has a default frequency and no event; an
    aperiodic one has an event, naming one of its in-var or in-both ports, and no frequency."""
    if m.timing == "periodic":
        if m.frequency is None:
            rep.error("E024", m.pos, f"periodic module '{m.name}' has no default frequency",
                      help="add 'frequency: HZ' (a job may still override it per task)")
        if m.event:
            rep.error("E024", m.pos, f"periodic module '{m.name}' names a wake-up event",
                      help="remove 'event', or make the module 'timing: aperiodic'")
        return
    if m.frequency is not None:
        rep.error("E024", m.pos, f"aperiodic module '{m.name}' has a frequency",
                  help="an aperiodic task is woken by its event, not by the clock; remove 'frequency'")
    if not m.event:
        rep.error("E024", m.pos, f"aperiodic module '{m.name}' has no wake-up event",
                  help="add 'event: VAR', naming the in-var port whose change wakes the task")
        return
    p = m.port(m.event)
    if p is None or p.mode not in INPUTS or p.mode == "in-const":
        rep.error("E024", m.event_pos or m.pos, f"the event '{m.event}' of module '{m.name}' is not one of its in-var or in-both ports",
                  help="the event is the name of an input port that changes while the task runs")


C_KEYWORDS = frozenset("""auto break case char const continue default do double else enum extern float for goto
if inline int long register restrict return short signed sizeof static struct switch typedef union unsigned
void volatile while _Alignas _Alignof _Atomic _Bool _Complex _Generic _Imaginary _Noreturn _Static_assert
_Thread_local main""".split())


def module_name(m: Module, rep: Reporter) -> None:
    """E023: a module's name prefixes its C functions (NAME_init ...), so it
    is not a C keyword and does not use the runtime's prefix 'onk'."""
    if m.name in C_KEYWORDS or m.name.lower().startswith("onk"):
        rep.error("E023", m.pos, f"'{m.name}' is reserved and cannot name a module",
                  help="module names become C function prefixes; C keywords, 'main' and names "
                       "starting with 'onk' are taken")


def _inside(path: str, folder: str) -> bool:
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def locate_sources(m: Module) -> tuple[list[tuple[str, str]], list[tuple[str, object, str, str]]]:
    """The module's sources, as ([(source as written, its real path)],
    [(code, position, message, help)]): E026 a source that is not there,
    E130 one of 'sources' outside the module's folder once links are
    resolved (a module of Onika's own library may use the library's shared
    code, modules/common), E131 one that is not a regular file, E132 one
    file listed twice. The build compiles the real paths, checked again."""
    folder = os.path.realpath(m.dir)
    library = os.path.realpath(search.ONIKA_HOME / "modules")
    allowed = library if _inside(folder, library) else folder
    found: list[tuple[str, str]] = []
    problems: list[tuple[str, object, str, str]] = []
    seen: dict[str, str] = {}
    written = [(src, False) for src in m.sources] + [(src, True) for src in m.sources_outside]
    for i, (src, outside) in enumerate(written):
        pos = m.source_pos[i] if i < len(m.source_pos) else m.pos
        path = os.path.join(m.dir, src)
        real = os.path.realpath(path)
        key = "sources_outside" if outside else "sources"
        if not os.path.exists(path):
            problems.append(("E026", m.pos, f"module '{m.name}' builds from '{src}', which does not exist",
                             f"sources are relative to the descriptor's folder ({os.path.dirname(m.path) or '.'})"))
            continue
        link = f"a link to {real}" if os.path.islink(path) or os.path.normpath(path) != real else real
        if not outside and not _inside(real, allowed):
            problems.append(("E130", pos, f"source '{src}' of module '{m.name}' lies outside the module's folder "
                             f"({link})", "a module builds from the files in its own folder: move the file there, "
                             "or, if it is meant, list it under 'build: sources_outside', where readers see it"))
            continue
        if not os.path.isfile(real):
            problems.append(("E131", pos, f"source '{src}' of module '{m.name}' is not a regular file "
                             f"({'a folder' if os.path.isdir(real) else 'a FIFO, a socket or a device'}: {link})",
                             f"list only C or C++ files under '{key}'"))
            continue
        if real in seen:
            problems.append(("E132", pos, f"module '{m.name}' lists the file '{src}' twice (also as '{seen[real]}')",
                             "list each source once: a file compiled twice defines its functions twice"))
            continue
        seen[real] = src
        found.append((src, real))
    return found, problems


def sources_placed(m: Module, rep: Reporter) -> None:
    """E026, E130, E131, E132: the sources a module builds from exist, are
    regular files, are each listed once, and lie inside the module's folder
    unless listed under 'sources_outside' (see locate_sources)."""
    for code, pos, message, help in locate_sources(m)[1]:
        rep.error(code, pos, message, help=help)


def port_accessor_names(m: Module, rep: Reporter) -> None:
    """W004: each port gets its typed accessors in NAME.ports.h, NAME_VAR(ctx)
    and NAME_VAR_len(ctx), unless a name is taken there already (a routine,
    an enum constant, another port's accessor): that port has none."""
    for p, (var, access, length) in zip(m.ports, port_accessors(m)):
        missing = [n for n, got in ((f"{m.name}_{var}", access), (f"{m.name}_{var}_len", length)) if got is None]
        if missing:
            rep.warning("W004", p.pos, f"port '{var}' of module '{m.name}' gets no typed accessor "
                        f"{' or '.join(missing)}: the name is taken in {m.name}.ports.h",
                        help=f"rename the port (a job's 'rename' can keep its variable's name); until then "
                             f"the source reads it with ONK_PORT(ctx, {m.name}_PORT_{var}, T), unchecked")


def model_ports(m: Module, rep: Reporter) -> None:
    """E022: 'format' only on a path modifier. E161: a port 'from_model' is
    a scalar integer out-const, and the module has exactly one modifier
    with a 'format' (the model it comes from)."""
    for mod in m.modifiers:
        if mod.format and mod.type != "path":
            rep.error("E022", mod.format_pos or mod.pos, f"modifier '{mod.name}' has 'format: {mod.format}', but it "
                      f"is not a path ({mod.type or 'an object'})",
                      help="only a path modifier names a model file: remove 'format', or make it 'type: path'")
    models = [mod for mod in m.modifiers if mod.format and mod.type == "path"]
    for mod in m.modifiers:
        if not mod.from_model:
            continue
        if mod.type != "double" or mod.shape.kind != "symbolic":
            rep.error("E161", mod.from_model_pos or mod.pos, f"modifier '{mod.name}' is 'from_model: {mod.from_model}', "
                      f"but it is {mod.type or 'an object'} {mod.shape}, not joint positions",
                      help="joint positions are 'type: double' with the shape of the joint count (shape: NDOF)")
        elif len(models) != 1:
            rep.error("E161", mod.from_model_pos or mod.pos, f"modifier '{mod.name}' is 'from_model: {mod.from_model}', "
                      f"but module '{m.name}' has {len(models) or 'no'} modifier{'s' if len(models) != 1 else ''} "
                      "with a 'format', so the model it comes from is "
                      f"{'ambiguous' if models else 'unknown'}",
                      help="give exactly one path modifier 'format: urdf' (the robot's model file)")
    for p in m.ports:
        if not p.from_model:
            continue
        if p.mode != "out-const" or p.type not in INTEGER_ELEMENTS or p.shape.kind != "scalar":
            rep.error("E161", p.from_model_pos or p.pos, f"port '{p.var}' is 'from_model: {p.from_model}', but it "
                      f"is {p.mode} {p.type} {p.shape}, not a scalar integer out-const",
                      help="a count the model gives is written once, at Init: make the port "
                           "'type: int32, mode: out-const' with no shape")
        elif len(models) != 1:
            rep.error("E161", p.from_model_pos or p.pos, f"port '{p.var}' is 'from_model: {p.from_model}', but "
                      f"module '{m.name}' has {len(models) or 'no'} modifier{'s' if len(models) != 1 else ''} "
                      "with a 'format', so the model it comes from is "
                      f"{'ambiguous' if models else 'unknown'}",
                      notes=[Note(x.pos, "a model modifier") for x in models],
                      help="give exactly one path modifier 'format: urdf' (the robot's model file)")


def omitted_routines(m: Module, rep: Reporter) -> None:
    """E171: 'build: omit' may leave out every routine but Cycle, which is
    what a task does each period (or at each event): a module without one
    has nothing to run."""
    for r, pos in zip(m.omit, m.omit_pos):
        if r == "cycle":
            rep.error("E171", pos, f"module '{m.name}' omits its cycle routine, which every task runs",
                      help=f"define {m.name}_cycle (it may just return ONK_OK); only init, on, off, kill, "
                           "error and clear can be omitted")


MODULE_RULES = (module_name, unique_ports, unique_modifiers, modifier_declarations, live_modifiers, timing,
                sources_placed, port_accessor_names, model_ports, omitted_routines)


def object_types(types: tuple[ObjectType, ...], rep: Reporter) -> None:
    """E025: type names are unique within a type file, and min <= max."""
    seen = {}
    for t in types:
        if t.name in seen:
            rep.error("E025", t.pos, f"object type '{t.name}' is defined twice in this file",
                      notes=[Note(seen[t.name].pos, "the first definition is here")])
        else:
            seen[t.name] = t
        if t.min is not None and t.max is not None and t.min > t.max:
            rep.error("E025", t.pos, f"object type '{t.name}' has min {t.min!r} above max {t.max!r}")
