"""Stage 3: schema-valid Node trees -> document declarations (model.py).

The schema has already checked the structure, so reading here is direct.
What the schema cannot say is checked by the rules (rules/); the only checks
here are the ones about reading itself: the file name (E008) and the
post-condition's syntax (E070).
"""

from __future__ import annotations

import dataclasses

import math
import os
import re
from typing import Optional

from .diagnostics import Pos, Reporter
from .model import (SCALAR, AppDecl, Condition, IconDecl, JobDecl, Modifier, Module,
                    ObjectType, Port, Rename, Setting, Shape, SubsystemDecl, TaskDecl, Value)
from .schema import KINDS
from .source import Node


def shape_of(node: Optional[Node]) -> Shape:
    if node is None or node.value == "scalar":
        return SCALAR
    if isinstance(node.value, int) and not isinstance(node.value, bool):
        return Shape("fixed", node.value)
    return Shape("symbolic", 1, node.value)


def value_of(node: Node) -> Value:
    if node.is_seq:
        return Value(tuple(n.value for n in node.value), node.pos)
    return Value(node.value, node.pos)


def _text(node: Optional[Node]) -> str:
    return node.value if node is not None and isinstance(node.value, str) else ""


def _num(node: Optional[Node]) -> Optional[float]:
    if node is None or isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
        return None
    return node.value


def expected_file_name(kind: str, name: str) -> str:
    return name + KINDS[kind][1]


def check_file_name(kind: str, name_node: Node, path: str, rep: Reporter) -> None:
    """E008: a module, job or application is found by name, so its file is NAME.<kind>.yaml."""
    want = expected_file_name(kind, name_node.value)
    base = os.path.basename(path)
    if base != want and base != want[:-5] + ".yml":
        rep.error("E008", name_node.pos,
                  f"{'application' if kind == 'application' else kind} '{name_node.value}' is in a file named '{base}'",
                  help=f"rename the file to '{want}' (documents are found by name), or change 'name' to match the file")


def read_module(root: Node, path: str, folder: str, rep: Reporter) -> Module:
    ports = tuple(Port(var=p.get("var").value, type=p.get("type").value, shape=shape_of(p.get("shape")),
                       mode=p.get("mode").value, summary=_text(p.get("summary")), pos=p.get("var").pos,
                       capacity=p.get("capacity").value if p.get("capacity") else None, unit=_text(p.get("unit")),
                       from_model=_text(p.get("from_model")),
                       from_model_pos=p.get("from_model").pos if p.get("from_model") else None)
                  for p in root.get("ports").value)
    mods = []
    for m in (root.get("modifiers").value if root.get("modifiers") else ()):
        d = m.get("default")
        mods.append(Modifier(name=m.get("name").value, type=_text(m.get("type")), shape=shape_of(m.get("shape")),
                             default=value_of(d) if d is not None else None,
                             min=_num(m.get("min")), max=_num(m.get("max")), unit=_text(m.get("unit")),
                             object_type=m.get("object").value if m.get("object") else None,
                             summary=_text(m.get("summary")), pos=m.get("name").pos,
                             object_pos=m.get("object").pos if m.get("object") else None,
                             live=bool(m.get("live").value) if m.get("live") else False,
                             live_pos=m.key_pos("live") if m.get("live") else None,
                             format=_text(m.get("format")),
                             format_pos=m.get("format").pos if m.get("format") else None,
                             from_model=_text(m.get("from_model")),
                             from_model_pos=m.get("from_model").pos if m.get("from_model") else None))
    build = root.get("build")

    def strings(key: str) -> tuple[str, ...]:
        n = build.get(key) if build else None
        return tuple(x.value for x in n.value) if n else ()

    def places(key: str) -> tuple[Pos, ...]:
        n = build.get(key) if build else None
        return tuple(x.pos for x in n.value) if n else ()

    res = root.get("resources")
    return Module(name=root.get("name").value, summary=_text(root.get("summary")), timing=root.get("timing").value,
                  frequency=_num(root.get("frequency")),
                  event=root.get("event").value if root.get("event") else None,
                  event_pos=root.get("event").pos if root.get("event") else None,
                  critical=bool(root.get("critical").value) if root.get("critical") else False,
                  ports=ports, modifiers=tuple(mods),
                  resources=tuple((r.get("name").value, _text(r.get("summary"))) for r in res.value) if res else (),
                  sources=strings("sources"), libraries=strings("libraries"), pkg_config=strings("pkg-config"),
                  path=path, dir=folder, pos=root.get("name").pos, sources_outside=strings("sources_outside"),
                  source_pos=places("sources") + places("sources_outside"),
                  flags=strings("flags"), defines=strings("defines"), include=strings("include"),
                  std=_text(build.get("std")) if build else "", omit=strings("omit"),
                  flags_pos=places("flags"), omit_pos=places("omit"))


def read_types(root: Node, file: str = "") -> tuple[ObjectType, ...]:
    return tuple(ObjectType(name=t.get("name").value, summary=_text(t.get("summary")), element=t.get("element").value,
                            shape=shape_of(t.get("shape")), unit=_text(t.get("unit")),
                            min=_num(t.get("min")), max=_num(t.get("max")), pos=t.get("name").pos, file=file)
                 for t in root.get("types").value)




def _inner_pos(node: Node, line_of, offset: int, length: int) -> Pos:
    """The position of text[offset:offset+length] of a string node in the
    source. The string may be quoted or a block scalar, so the fragment is
    looked for in the source lines from the node on (its k-th occurrence if
    it occurs k times before offset in the value); failing that, the node's
    own position is used."""
    text = node.value
    frag = text[offset:offset + max(1, length)]
    if not frag.strip():
        return node.pos
    k = text[:offset].count(frag)
    seen = 0
    for ln in range(node.pos.line, node.pos.line + text.count("\n") + 3):
        src = line_of(ln)
        if src is None:
            break
        i = src.find(frag, node.pos.col - 1 if ln == node.pos.line else 0)
        while i != -1:
            if seen == k:
                return Pos(node.pos.file, ln, i + 1, len(frag))
            seen += 1
            i = src.find(frag, i + 1)
    return node.pos


def read_condition(node: Node, line_of, rep: Reporter) -> Optional[Condition]:
    """E070: 'until' is never, or a condition of postcond.py's grammar: VAR,
    VAR OP NUMBER, VAR == true|false, joined by and, or, not, parentheses."""
    from . import postcond
    text = node.value
    if text.strip() == "never":
        return Condition(var="", op=None, value=None, text="never", pos=node.pos, never=True)
    try:
        parsed = postcond.parse(text)
    except postcond.ParseError as e:
        end = len(text.rstrip())
        if e.at >= end and end:   # at the end: just after the last character
            last = _inner_pos(node, line_of, end - 1, 1)
            where = Pos(last.file, last.line, last.col + 1) if last != node.pos else node.pos
        else:
            where = _inner_pos(node, line_of, e.at, 1)
        rep.error("E070", where, e.message,
                  help="write 'until: VAR' for a bool state variable, or 'until: VAR OP NUMBER' with OP one of "
                       "== != < <= > >= (for example 'until: err < 0.01'), joined by and, or, not and "
                       "parentheses ('until: traj_done and err < 0.01'), or 'until: never'")
        return None
    terms = []
    for t in parsed.terms:
        val: Optional[float | bool] = None
        end = t.var_at + len(t.var)
        if t.op is not None:
            if isinstance(t.value, bool):
                val = t.value
                end = t.value_at + len(str(t.value).lower())
            else:
                raw = t.value
                end = t.value_at + len(raw)
                val = float(raw)
                why = ("is beyond the range of a double (about 1.8e308)" if math.isinf(val) else
                       "is too small for a double: it would be read as 0"
                       if val == 0.0 and re.match(r"[-+]?[0.]*[1-9]", raw) else None)
                if why:
                    shown = raw if len(raw) <= 40 else f"{raw[:20]}...({len(raw)} characters)"
                    rep.error("E070", _inner_pos(node, line_of, t.value_at, len(raw)),
                              f"post-condition compares with {shown}, which {why}",
                              help="compare with a number that a double holds: 0, or between about 4.9e-324 and "
                                   "1.8e308 in size")
                    return None
        terms.append(Condition(var=t.var, op=t.op, value=val, text=text[t.var_at:end],
                               pos=_inner_pos(node, line_of, t.var_at, len(t.var))))
    if len(terms) == 1:
        return dataclasses.replace(terms[0], text=text.strip())
    first = terms[0]
    return Condition(var=first.var, op=first.op, value=first.value, text=" ".join(text.split()), pos=first.pos,
                     terms=tuple(terms), rpn=parsed.rpn)


def read_job(root: Node, path: str, folder: str, line_of, rep: Reporter) -> JobDecl:
    tasks = []
    for t in root.get("tasks").value:
        s = t.get("set")
        r = t.get("rename")
        tasks.append(TaskDecl(
            name=t.get("task").value, module=t.get("module").value,
            frequency=_num(t.get("frequency")),
            settings=tuple(Setting(k, value_of(v), s.key_pos(k)) for k, v in s.value.items()) if s else (),
            renames=tuple(Rename(k, v.value, r.key_pos(k), v.pos) for k, v in r.value.items()) if r else (),
            pos=t.get("task").pos, module_pos=t.get("module").pos,
            frequency_pos=t.get("frequency").pos if t.get("frequency") else None))
    post = root.get("post")
    until = post.get("until")
    cond = read_condition(until, line_of, rep)
    ext = root.get("external")
    return JobDecl(name=root.get("name").value, summary=_text(root.get("summary")), tasks=tuple(tasks),
                   until=cond, timeout=float(post.get("timeout").value), path=path, dir=folder,
                   pos=root.get("name").pos, until_pos=until.pos,
                   external=tuple((n.value, n.pos) for n in ext.value) if ext else (),
                   on_error=root.get("on_error").value if root.get("on_error") else "fail")


def read_app(root: Node, path: str, folder: str) -> AppDecl:
    subs = []
    for s in root.get("subsystems").value:
        icons = []
        for i in s.get("icons").value:
            for kind in ("job", "app", "object"):
                n = i.get(kind)
                if n is not None:
                    v = i.get("value")
                    icons.append(IconDecl(kind, n.value, value_of(v) if v is not None else None, n.pos))
                    break
        st = s.get("set")
        settings = tuple(Setting(k, value_of(v), st.key_pos(k)) for k, v in st.value.items()) if st else ()
        rn = s.get("rename")
        renames = tuple(Rename(k, v.value, rn.key_pos(k), v.pos) for k, v in rn.value.items()) if rn else ()
        service = bool(s.get("service").value) if s.get("service") else False
        subs.append(SubsystemDecl(s.get("name").value, tuple(icons), s.get("name").pos, settings, renames, service))
    return AppDecl(name=root.get("name").value, summary=_text(root.get("summary")),
                   subsystems=tuple(subs), path=path, dir=folder, pos=root.get("name").pos)
