"""Checking a written value against an element type, a shape and a range.

Used for modifier defaults (E022), modifier settings in jobs (E016, E017)
and object values in applications (E063).
"""

from __future__ import annotations

from typing import Optional

from ..model import INTEGER_ELEMENTS, Shape, Value

INT_RANGE = {"int32": (-2**31, 2**31 - 1), "int64": (-2**63, 2**63 - 1), "uint32": (0, 2**32 - 1)}


def _element_problem(x, element: str) -> Optional[str]:
    if element in ("string", "path"):
        return None if isinstance(x, str) else "a string"
    if element == "bool":
        return None if isinstance(x, bool) else "true or false"
    if element in INTEGER_ELEMENTS:
        if isinstance(x, bool) or not isinstance(x, int):
            return f"an integer ({element})"
        lo, hi = INT_RANGE[element]
        return None if lo <= x <= hi else f"an integer that fits {element}"
    # double, float
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return f"a number ({element})"
    if element == "float" and abs(x) > 3.4028234663852886e38:
        return "a number that fits a float"
    return None


def type_problem(value: Value, element: str, shape: Shape, *, broadcast: bool) -> Optional[str]:
    """Why the value does not have this element type and shape, or None.

    broadcast: a single value may fill a list whose length is symbolic
    (used for modifiers such as a gain per joint)."""
    data = value.data
    if shape.kind == "scalar":
        if isinstance(data, tuple):
            return f"expected a single value ({element}), not a list of {len(data)}"
        bad = _element_problem(data, element)
        return f"expected {bad}, not {data!r}" if bad else None
    if not isinstance(data, tuple):
        if shape.kind == "symbolic" and broadcast:
            bad = _element_problem(data, element)
            return f"expected {bad}, not {data!r}" if bad else None
        return f"expected a list of {shape.length if shape.kind == 'fixed' else shape.symbol} values ({element}), not {data!r}"
    if shape.kind == "fixed" and len(data) != shape.length:
        return f"expected a list of {shape.length} values, not {len(data)}"
    for i, x in enumerate(data):
        bad = _element_problem(x, element)
        if bad:
            return f"element {i + 1} is {x!r}; expected {bad}"
    return None


def range_problem(value: Value, lo: Optional[float], hi: Optional[float]) -> Optional[str]:
    """Why some element of a (type-correct) value is outside [lo, hi], or None."""
    items = value.data if isinstance(value.data, tuple) else (value.data,)
    for i, x in enumerate(items):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            continue
        where = f"element {i + 1} ({x!r})" if isinstance(value.data, tuple) else repr(x)
        if lo is not None and x < lo:
            return f"{where} is below the minimum {lo!r}"
        if hi is not None and x > hi:
            return f"{where} is above the maximum {hi!r}"
    return None
