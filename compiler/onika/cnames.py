"""The C names that a module's generated NAME.ports.h defines (onika.emit
writes them; the checker warns, W004, where a port's accessor cannot have
its name). Pure: no files, no other stage."""

from __future__ import annotations

from typing import Optional

from .model import Module

ROUTINES = ("init", "on", "cycle", "off", "kill", "error", "clear")   # seed 3.4, in onk_module's order


def port_accessors(m: Module) -> list[tuple[str, Optional[str], Optional[str]]]:
    """(port var, accessor name, length accessor name) for each port, in
    order; a name is None where it would collide with another name of
    NAME.ports.h (a port called 'init' or 'N_PORTS', 'PORT_x' or 'MOD_x'
    when x is a port or a modifier, 'x_len' beside a port 'x'): that port
    has no accessor (or no length accessor) and is read with ONK_PORT."""
    taken = {f"{m.name}_PORT_{p.var}" for p in m.ports} | {f"{m.name}_MOD_{mod.name}" for mod in m.modifiers}
    taken |= {f"{m.name}_N_PORTS", f"{m.name}_N_MODS"} | {f"{m.name}_{r}" for r in ROUTINES}
    access = [f"{m.name}_{p.var}" for p in m.ports]
    length = [f"{m.name}_{p.var}_len" for p in m.ports]
    out: list[tuple[str, Optional[str], Optional[str]]] = []
    for p, a, n in zip(m.ports, access, length):
        clash_a = a in taken or a in length
        clash_n = n in taken or n in access
        out.append((p.var, None if clash_a else a, None if clash_n else n))
    return out
