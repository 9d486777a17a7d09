"""`onika draw DOC -o FILE.svg|.png|.pdf`: documents as the paper's icons
(seed 4.3-4.4, Figures 1 to 4), laid out by Graphviz's dot.

A module is a block icon with its input pins on the left and its outputs on
the right; a job is a canvas of such icons, pins of one state variable wired
together; an application is a workspace of rows of icons, one row per
subsystem, with objects filling the notches of the actions that need them;
`--lexicon JOB` draws every module on the search path, the ones that cannot
join JOB dimmed with the reason.

The drawing is made from the documents as written (the declarations), with
the checked model's diagnostics laid over it: a document with errors still
draws what it can, and the icon at fault is red, with the code and message
beside it. No coordinates are placed by hand: this module writes a dot graph
and Graphviz lays it out. SVG output is made deterministic by dropping the
comments dot writes (its version, the graph's name).
"""

from __future__ import annotations

import os
import re
import textwrap
from pathlib import Path
from typing import Optional

from .diagnostics import Diagnostic
from .draw_icons import (FORMATS, HEAD, RED, Graph, attrs, broken_icon, end, esc, fmt_value, legend,
                         module_table, note, pid, q, type_color, wrap)
from .model import OUTPUTS, AppDecl, JobDecl, Module, Port

__all__ = ["FORMATS", "Drawer", "draw_document", "render"]

# --- the drawings -----------------------------------------------------------------

class Drawer:
    def __init__(self, ws, diags: list[Diagnostic], stills: Optional[list[tuple[str, str]]] = None):
        self.ws = ws
        self.errors = [d for d in diags if d.severity == "error"]
        self.used: set[int] = set()
        # --with-stills: (job, image path) of a run's transitions, in order; each
        # action icon of the strip takes the next one of its job
        self.stills = list(stills or [])

    def take(self, pred) -> list[Diagnostic]:
        out = []
        for i, d in enumerate(self.errors):
            if i not in self.used and pred(d):
                self.used.add(i)
                out.append(d)
        return out

    def rest(self, g: Graph) -> None:
        left = [d for i, d in enumerate(self.errors) if i not in self.used]
        note(g, "problems", left)

    def module_file(self, name: str) -> Optional[Path]:
        return self.ws._only_file("module", name)

    def module(self, name: str) -> Optional[Module]:
        """The checked module, else the module as written (drawn red), else None."""
        p = self.module_file(name)
        if p is None:
            return None
        m = self.ws.module_at(p)
        if m is None:
            loaded = self.ws.load(p)
            m = loaded.decl if loaded.kind == "module" else None
        return m

    # a module document ------------------------------------------------------

    def draw_module(self, m: Optional[Module], name: str) -> str:
        g = Graph()
        legend(g)  # written first, drawn below the icon
        if m is None:
            g.node("module", label=broken_icon(name, "this module could not be read"))
        else:
            g.node("module", label=module_table(m, lines=self.rate_lines(m, None), red=bool(self.errors)))
        note(g, "problems", self.take(lambda d: True), "module")
        return g.source(name, rankdir="LR", label=f"module {name}", labelloc="t")

    @staticmethod
    def rate_lines(m: Module, freq: Optional[float]) -> list[str]:
        if m.timing == "aperiodic":
            return [f"aperiodic: runs when '{m.event}' changes"]
        f = freq if freq is not None else m.frequency
        return [f"rate {fmt_value(float(f))} Hz" + ("" if freq is not None else " (default)")] if f else []

    # a job -------------------------------------------------------------------

    def job_graph(self, job: JobDecl, g: Graph, prefix: str = "") -> None:
        """The job's canvas into g: tasks, wires, externals, notes."""
        lines_of = sorted(t.pos.line for t in job.tasks)

        def task_of(d: Diagnostic):
            if d.pos is None or d.pos.file != job.path:
                return None
            best = None
            for t in job.tasks:
                if t.pos.line <= d.pos.line and (job.until_pos is None or d.pos.line < job.until_pos.line
                                                 or job.until_pos.line < lines_of[0]):
                    best = t
            return best

        writers: dict[str, list[tuple[str, Port]]] = {}
        readers: dict[str, list[tuple[str, Port]]] = {}
        bad_vars: set[str] = set()
        for t in job.tasks:
            node = prefix + t.name
            m = self.module(t.module)
            mfile = self.module_file(t.module)
            shown = self.ws.shown(mfile.resolve()) if mfile else None
            mine = self.take(lambda d, t=t: task_of(d) is t or (shown is not None and d.pos is not None
                                                                  and d.pos.file == shown))
            for d in mine:
                bad_vars.update(re.findall(r"'([^']+)'", d.message))
            if m is None:
                g.node(node, label=broken_icon(t.name, f"module '{t.module}' could not be read"))
                note(g, node + "/problems", mine, node)
                continue
            renames = {r.port: r.var for r in t.renames}
            lines = self.rate_lines(m, t.frequency)
            lines += [f"set {s.modifier} = {fmt_value(s.value.data)}" for s in t.settings]
            g.node(node, label=module_table(m, title=t.name, lines=tuple(lines), renames=renames,
                                            modifiers=False, red=bool(mine)))
            note(g, node + "/problems", mine, node)
            for p in m.ports:
                var = renames.get(p.var, p.var)
                if p.mode in OUTPUTS:
                    writers.setdefault(var, []).append((node, p))
                else:
                    readers.setdefault(var, []).append((node, p))
        external = {name for name, _ in job.external}
        ext_used = sorted(v for v in readers if v not in writers and v in external)
        unwritten = sorted(v for v in readers if v not in writers and v not in external)
        if ext_used:
            rows = "".join(f'<TR><TD PORT="{pid(v)}" BORDER="1" STYLE="dashed" ALIGN="RIGHT">{esc(v)}</TD></TR>'
                           for v in ext_used)
            g.node(prefix + "/external", label=f'<<TABLE BORDER="0" CELLSPACING="4"><TR><TD><I>external</I><BR/>'
                                              f'<FONT POINT-SIZE="8">from another subsystem</FONT></TD></TR>'
                                              f"{rows}</TABLE>>")
            g.add(f"{{rank=min; {q(prefix + '/external')}}}")
        if unwritten:
            rows = "".join(f'<TR><TD PORT="{pid(v)}" BORDER="1" COLOR="{RED}" ALIGN="RIGHT">'
                           f'<FONT COLOR="{RED}">{esc(v)}</FONT></TD></TR>' for v in unwritten)
            g.node(prefix + "/unwritten", label=f'<<TABLE BORDER="0" CELLSPACING="4"><TR><TD>'
                                               f'<FONT COLOR="{RED}">no writer</FONT></TD></TR>{rows}</TABLE>>')
        for var in sorted(readers):
            for node, p in readers[var]:
                if var in writers:
                    srcs = [(end(wn, pid(wp.var), "e"), wp.mode == "out-const") for wn, wp in writers[var]]
                elif var in external:
                    srcs = [(end(prefix + "/external", pid(var), "e"), False)]
                else:
                    srcs = [(end(prefix + "/unwritten", pid(var), "e"), False)]
                red = var in bad_vars or var in unwritten or len(srcs) > 1  # several writers: E030
                for src, const in srcs:
                    g.edge(src, end(node, pid(p.var), "w"), label=var, style="dashed" if const else "solid",
                           color=RED if red else ("#707070" if const else "black"),
                           fontcolor=RED if red else ("#505050" if const else "black"),
                           arrowhead="normal" if not const else "empty")

    def job_label(self, job: JobDecl) -> str:
        until = "?" if job.until is None else ("never" if job.until.never else job.until.text)
        sub = f"until: {until}  \u00b7  timeout: {fmt_value(float(job.timeout))} s"
        if job.on_error != "fail":
            sub += f"  \u00b7  on error: {job.on_error}"
        return (f'<<TABLE BORDER="0" CELLPADDING="2"><TR><TD><B>job {esc(job.name)}</B></TD></TR>'
                f'<TR><TD><FONT POINT-SIZE="10">{esc(job.summary.strip())}</FONT></TD></TR>'
                f"<TR><TD>{esc(sub)}</TD></TR>"
                '<TR><TD><FONT POINT-SIZE="8">pins: inputs left, outputs right; \u25a0 const (at Init), '
                "\u25b6 var (every cycle), \u25c6 both. Wires: solid var, dashed const; "
                "red: at fault</FONT></TD></TR></TABLE>>")

    def draw_job(self, job: JobDecl) -> str:
        g = Graph()
        self.job_graph(job, g)
        self.rest(g)
        return g.source(job.name, rankdir="LR", label=self.job_label(job), labelloc="t", nodesep="0.3",
                        ranksep="1.0")

    # an application ------------------------------------------------------------

    def obj_type(self, name: str):
        found = self.ws.types().get(name, [])
        return found[0][0] if len(found) == 1 else None

    def draw_app(self, app: AppDecl, expand: bool = False) -> str:
        g = Graph()
        chunks: list[list[str]] = []
        for si, sub in enumerate(app.subsystems):
            start = len(g.lines)
            g.add(f"subgraph {q(f'cluster_{si}')} {{")
            self.sub_label(g, sub, "#f7f7f7")
            self.row(g, app, sub.icons, f"s{si}", expand, None, (app.name,))
            g.add("}")
            chunks.append(g.lines[start:])
        # The rows are separate components, which dot stacks from the last
        # laid out at the top: write the subsystems last first, so that the
        # rows read top to bottom in the document's order.
        g.lines = [line for chunk in reversed(chunks) for line in chunk] + g.lines[sum(map(len, chunks)):]
        self.rest(g)
        label = (f'<<B>application {esc(app.name)}</B><BR/><FONT POINT-SIZE="10">{esc(app.summary.strip())}'
                 "</FONT>>")
        return g.source(app.name, rankdir="LR", label=label, labelloc="t", nodesep="0.4", ranksep="0.35")

    @staticmethod
    def sub_label(g: Graph, sub, bg: str, title: Optional[str] = None) -> None:
        title = title or f"subsystem {sub.name}" + (" (service)" if sub.service else "")
        extra = [f"set {s.modifier} = {fmt_value(s.value.data)}" for s in sub.settings]
        if sub.renames:
            extra.append("rename " + ", ".join(f"{r.port} \u2192 {r.var}" for r in sub.renames))
        label = f"<B>{esc(title)}</B>" + "".join(f'<BR/><FONT POINT-SIZE="8">{esc(x)}</FONT>' for x in extra)
        g.add(f"graph {attrs(label='<' + label + '>', labeljust='l', style='rounded,dashed' if sub.service else 'rounded', color='#7f8c8d', bgcolor='#eef5ee' if sub.service else bg)}")

    def row(self, g: Graph, app: AppDecl, icons, prefix: str, expand: bool, fill, seen: tuple):
        """One subsystem's icons as a row, left to right; (first, last) node.
        fill: inside an expanded application, the object that fills its gaps."""
        def here(d: Diagnostic) -> bool:
            return d.pos is not None and d.pos.file == app.path

        first = prev = None

        def link(node: str, tail: Optional[str] = None) -> None:
            nonlocal first, prev
            if prev is not None:
                g.edge(q(prev), q(node), arrowhead="vee", color="#505050", weight="10")
            else:
                first = node
            prev = tail or node

        i = 0
        while i < len(icons):
            icon = icons[i]
            node = f"{prefix}/{i}"
            nxt = icons[i + 1] if i + 1 < len(icons) else None
            if icon.kind == "object":  # an object with no action before it
                self.object_node(g, node, icon, self.take(lambda d, o=icon: here(d) and d.pos.line == o.pos.line))
                link(node)
                i += 1
                continue
            diags = self.take(lambda d, icon=icon: here(d) and d.pos.line == icon.pos.line)
            kind = "job" if icon.kind == "job" else "application"
            p = self.ws._only_file(kind, icon.name)
            if p is not None:  # the icon's own document's errors, beside its (first) icon
                shown = self.ws.shown(p.resolve())
                diags += self.take(lambda d: d.pos is not None and d.pos.file == shown)
            needs = self.needs(icon)
            filled = nxt if nxt is not None and nxt.kind == "object" else None
            loaded = self.ws.load(p) if p is not None and icon.kind == "app" else None
            if expand and loaded is not None and loaded.kind == "application" and loaded.decl is not None \
                    and icon.name not in seen:
                nested = loaded.decl
                g.add(f"subgraph {q('cluster_' + node)} {{")
                g.add(f"graph {attrs(label=f'application {icon.name} (expanded)', labeljust='l', style='rounded,bold', color='#5b3a6a', bgcolor='#f3eef6')}")
                ends = []
                for sj, s2 in enumerate(nested.subsystems):
                    g.add(f"subgraph {q(f'cluster_{node}/{sj}')} {{")
                    self.sub_label(g, s2, "#ffffff")
                    ends.append(self.row(g, nested, s2.icons, f"{node}/{sj}", expand,
                                         (filled if needs else None) or fill, seen + (icon.name,)))
                    g.add("}")
                g.add("}")
                note(g, node + "/problems", diags, ends[0][0] if ends and ends[0][0] else None)
                if ends and ends[0][0]:
                    link(ends[0][0], ends[0][1])
                i += 2 if filled is not None and needs else 1
                continue
            given = filled if filled is not None else (fill if needs else None)
            notch = needs or (filled.name if filled is not None else None)  # unchecked: the object's type
            still = self.next_still(icon.name) if icon.kind == "job" and self.stills else None
            g.node(node, label=self.action_icon(icon, notch, given, bool(diags), still))
            note(g, node + "/problems", diags, node)
            link(node)
            if filled is not None:
                on = node + "/obj"
                od = self.take(lambda d, o=filled: here(d) and d.pos.line == o.pos.line)
                self.object_node(g, on, filled, od)
                g.edge(end(node, "notch", "e"), q(on), arrowhead="none", penwidth="4",
                       color=RED if od else type_color(filled.name), weight="10")
                prev = on
                i += 2
                continue
            if needs and fill is not None:  # the object after the expanded application fills this gap
                on = node + "/obj"
                self.object_node(g, on, fill, [], note_text="(given to the application)")
                g.edge(end(node, "notch", "e"), q(on), arrowhead="none", penwidth="4", color=type_color(fill.name),
                       weight="10")
                prev = on
            elif needs:
                gn = node + "/gap"
                g.node(gn, shape="box", style="dashed,rounded", color=RED, fontcolor=RED, margin="0.2,0.1",
                       label=f"gap: needs a\n{needs} object")
                g.edge(end(node, "notch", "e"), q(gn), arrowhead="none", style="dashed", color=RED, weight="10")
                prev = gn
            i += 1
        return first, prev

    def needs(self, icon) -> Optional[str]:
        """The object type an action icon needs after it, or None."""
        if icon.kind == "job":
            p = self.ws._only_file("job", icon.name)
            job = self.ws.job_at(p) if p else None
            return job.object_type if job else None
        p = self.ws._only_file("application", icon.name)
        app = self.ws.app_at(p) if p else None
        if app is not None and app.gaps:
            return app.gaps[-1].type
        return None

    def next_still(self, job: str) -> Optional[str]:
        """The image of the next still of job (a run's --render-at-transitions), or None."""
        for k, (name, path) in enumerate(self.stills):
            if name == job:
                del self.stills[:k + 1]
                return path
        return None

    def action_icon(self, icon, needs: Optional[str], filled, red: bool, still: Optional[str] = None) -> str:
        if icon.kind == "job":
            p = self.ws._only_file("job", icon.name)
            loaded = self.ws.load(p) if p else None
            decl = loaded.decl if loaded is not None and loaded.kind == "job" else None
            ok = decl is not None and self.ws.job_at(p) is not None
            lines = [decl.summary.strip()] if decl else []
            if decl:
                lines.append(f"{len(decl.tasks)} task{'s' if len(decl.tasks) != 1 else ''}: " + ", ".join(t.name for t in decl.tasks))
                until = "?" if decl.until is None else ("never" if decl.until.never else decl.until.text)
                lines.append(f"until {until}, timeout {fmt_value(float(decl.timeout))} s")
            kind, border = "job", 2
        else:
            p = self.ws._only_file("application", icon.name)
            loaded = self.ws.load(p) if p else None
            decl = loaded.decl if loaded is not None and loaded.kind == "application" else None
            ok = decl is not None and self.ws.app_at(p) is not None
            lines = [decl.summary.strip()] if decl else []
            if decl:
                lines.append("subsystems: " + ", ".join(s.name for s in decl.subsystems))
            kind, border = "application", 4
        if not ok:
            red = True
            if decl is None:
                lines.append(f"no {kind} '{icon.name}' could be read")
        color = RED if red else "black"
        head = RED if red else (HEAD if kind == "job" else "#5b3a6a")
        body = "".join(f'<TR><TD ALIGN="LEFT"><FONT POINT-SIZE="9" COLOR="{color}">{wrap(l, 34)}</FONT></TD></TR>'
                       for l in lines)
        notch = ""
        if needs:
            c = type_color(needs)
            notch = (f'<TD ROWSPAN="{1 + len(lines)}" PORT="notch" BORDER="1" STYLE="{"solid" if filled else "dashed"}" '
                     f'BGCOLOR="{c if filled else "white"}" COLOR="{c if filled else RED}">'
                     f'<FONT POINT-SIZE="8">\u25d6<BR/>{esc(needs)}</FONT></TD>')
        if still:  # the run's still as this job began, under the icon (the strip illustrated by the run)
            body += (f'<TR><TD FIXEDSIZE="TRUE" WIDTH="192" HEIGHT="144"><IMG SRC="{esc(still)}" SCALE="TRUE"/></TD></TR>'
                     f'<TR><TD><FONT POINT-SIZE="8">as it began: {esc(Path(still).name)}</FONT></TD></TR>')
        return (f'<<TABLE BORDER="{border}" CELLBORDER="0" CELLSPACING="0" CELLPADDING="4" COLOR="{color}" '
                f'BGCOLOR="white" STYLE="rounded"><TR><TD BGCOLOR="{head}"><FONT COLOR="white"><B>'
                f"{esc(kind + ' ' + icon.name)}</B></FONT></TD>{notch}</TR>{body}</TABLE>>")

    def object_node(self, g: Graph, node: str, icon, diags: list[Diagnostic], note_text: str = "") -> None:
        t = self.obj_type(icon.name)
        value = fmt_value(icon.value.data) if icon.value is not None else "?"
        unit = f" {t.unit}" if t is not None and t.unit else ""
        red = bool(diags) or t is None
        g.node(node, shape="cds", style="filled", fillcolor=type_color(icon.name), color=RED if red else "black",
               fontcolor=RED if red else "black", margin="0.2,0.05",
               label=f"object {icon.name}\n{value}{unit}" + (f"\n{note_text}" if note_text else ""))
        note(g, node + "/problems", diags, node)

    # a types document: its object types, as the icons that fill notches ---------

    def draw_types(self, types: tuple, shown: str) -> str:
        g = Graph()
        for t in types:
            shape = "" if t.shape.kind == "scalar" else str(t.shape)
            rng = "" if t.min is None and t.max is None else \
                f"\n{fmt_value(t.min) if t.min is not None else '...'} to {fmt_value(t.max) if t.max is not None else '...'}"
            summary = "\n".join(textwrap.wrap(" ".join(t.summary.split()), 40))
            g.node("t/" + t.name, shape="cds", style="filled", fillcolor=type_color(t.name), margin="0.3,0.12",
                   label=f"object {t.name}\n{t.element}{shape}{' ' + t.unit if t.unit else ''}{rng}"
                         + (f"\n{summary}" if summary else ""))
        self.rest(g)
        return g.source(shown, rankdir="TB", label=f"object types of {shown}", labelloc="t")

    # the lexicon -------------------------------------------------------------------

    def draw_lexicon(self, job: JobDecl, entries, columns: int = 4) -> str:
        from .lexicon import module_source
        g = Graph()
        names = []
        for e in entries:
            node = "m/" + e.module.name
            names.append(node)
            extra = ""
            if e.reasons:
                extra = "".join(f'<TR><TD COLSPAN="3" ALIGN="LEFT"><FONT COLOR="{RED}" POINT-SIZE="9">'
                                f"{wrap('dimmed: ' + r, 52)}</FONT></TD></TR>" for r in e.reasons)
            elif e.needs:
                extra = (f'<TR><TD COLSPAN="3" ALIGN="LEFT"><FONT POINT-SIZE="9">'
                         f"{wrap('needs a writer for: ' + ', '.join(e.needs), 52)}</FONT></TD></TR>")
            g.node(node, label=module_table(e.module, modifiers=False, dim=bool(e.reasons), extra=extra,
                                            source=module_source(self.ws, e.module)))
        for i in range(0, len(names), columns):
            g.add("{rank=same; " + " ".join(q(n) for n in names[i:i + columns]) + "}")
            if i + columns < len(names):
                g.edge(q(names[i]), q(names[i + columns]), style="invis")
        self.rest(g)
        can = sum(1 for e in entries if not e.reasons)
        return g.source(f"lexicon {job.name}", rankdir="TB", labelloc="t", nodesep="0.3",
                        label=f"modules for job '{job.name}': {can} of {len(entries)} can be added "
                              "(dimmed: cannot join, with the reason)")


# --- rendering --------------------------------------------------------------------

_COMMENT = re.compile(r"<!--.*?-->\n?", re.S)


def render(source: str, fmt: str) -> bytes:
    """dot's output in fmt; SVG without its comments (the version of dot, the
    graph's name), so that the same documents give the same bytes."""
    import graphviz
    out = graphviz.Source(source).pipe(format=fmt)
    if fmt == "svg":
        out = _COMMENT.sub("", out.decode("utf-8")).encode("utf-8")
    return out


def stills_in(folder: Path) -> list[tuple[str, str]]:
    """A run's stills (--render DIR --render-at-transitions: still_NNN_JOB.png),
    in order, as (job, absolute path: dot reads the images)."""
    out = []
    for f in sorted(folder.glob("still_*.png")):
        m = re.match(r"still_(\d+)_(.+)\.png$", f.name)
        if m:
            out.append((int(m.group(1)), m.group(2), str(f.resolve())))
    return [(job, path) for _, job, path in sorted(out)]


def relative_images(svg: bytes, stills: list[tuple[str, str]], folder: Path) -> bytes:
    """An SVG's references to the stills, made relative to its own folder
    (so that it can be moved with them, and its bytes do not name the
    machine's folders)."""
    text = svg.decode("utf-8")
    for _, path in stills:
        text = text.replace(f'"{esc(path)}"', f'"{esc(os.path.relpath(path, folder.resolve()))}"')
    return text.encode("utf-8")


def draw_document(ws, path: Path, *, lexicon_of: bool = False, expand: bool = False,
                  stills: Optional[list[tuple[str, str]]] = None) -> tuple[Optional[str], str]:
    """(dot source, what) for the document at path, checking it into ws.rep
    first; (None, why) when it cannot be drawn at all."""
    loaded = ws.load(path)
    if loaded.decl is None:
        if loaded.kind == "project":
            return None, "a project file (onika.yaml) has no picture; draw a module, a job or an application"
        return None, "the document could not be read"
    if lexicon_of:
        if loaded.kind != "job":
            return None, f"--lexicon needs a job, and this is {'an' if loaded.kind[0] in 'aeiou' else 'a'} {loaded.kind}"
        from .lexicon import lexicon, search_modules
        ws.check_file(path)
        modules = search_modules(ws)
        entries = lexicon(loaded.decl, modules, ws.module)
        return Drawer(ws, ws.rep.sorted()).draw_lexicon(loaded.decl, entries), "lexicon"
    ws.check_file(path)
    d = Drawer(ws, ws.rep.sorted(), stills)
    if stills is not None and loaded.kind != "application":
        return None, "--with-stills goes with an application (its strip of icons)"
    if loaded.kind == "module":
        return d.draw_module(ws.module_at(ws.real_path(path)) or loaded.decl, loaded.decl.name), "module"
    if loaded.kind == "job":
        return d.draw_job(loaded.decl), "job"
    if loaded.kind == "application":
        return d.draw_app(loaded.decl, expand), "application"
    if loaded.kind == "types":
        return d.draw_types(loaded.decl, ws.shown(ws.real_path(path))), "object types"
    return None, f"{'an' if loaded.kind[0] in 'aeiou' else 'a'} {loaded.kind} document has no picture (draw a module, a job or an application)"
