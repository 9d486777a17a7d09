"""The robot model, read at check time: a path modifier with `format: urdf`
names a robot description, which is parsed here with yourdfpy (the URDF
package of Python users) and judged by the rules the program applies at
start-up (modules/common/onika_kin_urdf.cpp, urdfdom; MuJoCo's import;
modules/common/onika_mj_load.h for the meshes), so that `onika check` and
the program agree on which models they refuse.

lxml is used only to find positions: each element's line (sourceline, the
line where its start tag ends) and a column on it, the element's `<tag` or
an attribute's value. Nothing here parses URDF itself.

A file whose root element is <mujoco> is an MJCF model, which robot_mujoco
also loads: it is only checked to be well-formed XML, and gives no joint
count at check time (MuJoCo counts its actuators at start-up). So is a
<robot> file not named *.urdf: the program (robot_mujoco.c, onika_mj_load.h)
parses only *.urdf files with urdfdom and resolves only their meshes, and
leaves the rest to MuJoCo's import.

read_model() is pure: it returns the frozen RobotModel, or the problems
found (codes E150-E159), each with a line and column in the file.
"""

from __future__ import annotations

import logging
import math
import os
import re
from dataclasses import dataclass
from typing import Optional

FORMATS = ("urdf",)
MOVING = ("revolute", "continuous", "prismatic")
PACKAGE_PATH_VAR = "ROS_PACKAGE_PATH"  # folders that hold ROS packages, ':'-separated (as in ROS)


@dataclass(frozen=True)
class ModelJoint:
    """A moving joint, in the order the program drives them (root to tip)."""

    name: str
    type: str                 # revolute, continuous or prismatic
    lower: float              # -inf / inf for a continuous joint
    upper: float
    effort: float
    velocity: float
    line: int
    col: int


@dataclass(frozen=True)
class RobotModel:
    path: str                 # absolute
    format: str               # "urdf" or "mjcf"
    name: str                 # the robot's name ("" for MJCF)
    joints: tuple[ModelJoint, ...]  # the moving joints, root to tip (empty for MJCF)
    tip: str = ""             # the chain's end link: the modifier tip, or the end of the only chain
    held: tuple[str, ...] = ()  # moving joints off the chain (a hand's fingers): held by the program, not driven

    @property
    def ndof(self) -> Optional[int]:
        """The joint count the program computes at start-up; None when it is
        not known at check time (an MJCF model)."""
        return len(self.joints) if self.format == "urdf" else None

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)


@dataclass(frozen=True)
class Problem:
    code: str
    line: int
    col: int
    message: str
    help: str
    notes: tuple[tuple[int, int, str], ...] = ()  # (line, col, text) in the same file


# --- positions (lxml) -------------------------------------------------------

class _Places:
    """Columns of elements and attribute values, found in the file's text.
    Comments, CDATA sections and processing instructions are blanked out
    first (newlines kept), so that the k-th '<joint' of the text is the
    k-th <joint> element, in the document order lxml gives."""

    _HIDDEN = re.compile(r"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>", re.S)

    def __init__(self, text: str):
        self.lines = text.splitlines()
        self.text = self._HIDDEN.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
        starts = [0]
        for m in re.finditer(r"\n", self.text):
            starts.append(m.end())
        self._starts = starts
        self._tags: dict[str, list[int]] = {}

    def _where(self, offset: int) -> tuple[int, int]:
        import bisect
        i = bisect.bisect_right(self._starts, offset) - 1
        return i + 1, offset - self._starts[i] + 1

    def _offset(self, el) -> Optional[int]:
        name = el.tag if isinstance(el.tag, str) else ""
        if name not in self._tags:
            pat = re.compile(r"<" + re.escape(name) + r"(?=[\s/>])")
            self._tags[name] = [m.start() for m in pat.finditer(self.text)]
        found = self._tags[name]
        k = next((i for i, e in enumerate(el.getroottree().getroot().iter(name)) if e is el), None)
        return found[k] if k is not None and k < len(found) else None

    def tag(self, el) -> tuple[int, int]:
        """The line and column of the element's '<tag'."""
        off = self._offset(el)
        return self._where(off) if off is not None else (el.sourceline or 1, 1)

    def attr(self, el, name: str) -> tuple[int, int]:
        """The line and column of the first character of an attribute's value
        (after its opening quote), in the element's start tag."""
        off = self._offset(el)
        if off is None:
            return el.sourceline or 1, 1
        end = self.text.find(">", off)
        pat = re.compile(r"(?<![\w:.-])" + re.escape(name) + r"\s*=\s*([\"'])")
        m = pat.search(self.text, off, end if end >= 0 else len(self.text))
        return self._where(m.end()) if m else self._where(off)

    def value(self, text: str) -> Optional[tuple[int, int]]:
        """The first attribute value written exactly as text."""
        for quote in ('"', "'"):
            for i, line in enumerate(self.lines):
                k = line.find("=" + quote + text + quote)
                if k < 0:
                    k = line.find("= " + quote + text + quote)
                    k = k + 1 if k >= 0 else k
                if k >= 0:
                    return i + 1, k + 3
        return None

    def _line(self, n: int) -> str:
        return self.lines[n - 1] if 0 < n <= len(self.lines) else ""


# --- meshes ------------------------------------------------------------------

def package_path(env: Optional[dict] = None) -> list[str]:
    env = os.environ if env is None else env
    return [p for p in (env.get(PACKAGE_PATH_VAR) or "").split(os.pathsep) if p]


def mesh_candidates(urdf: str, filename: str, env: Optional[dict] = None) -> list[str]:
    """Where a <mesh filename> is looked for, in order (the same places as
    modules/common/onika_mj_load.h): a relative name in the URDF's folder
    (with its subfolders as written, 'meshes/link0.stl'); 'file://PATH' at
    PATH; 'package://PKG/REST' as DIR/PKG/REST for each DIR of
    ROS_PACKAGE_PATH, then as REST in the URDF's folder and the one and two
    folders above it (where a ROS package keeps urdf/ and meshes/)."""
    here = os.path.dirname(os.path.abspath(urdf))
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        pkg, sep, rel = rest.partition("/")
        if not sep:  # 'package://REST': no package name (as onika_mj_load.h reads it)
            pkg, rel = "", rest
        out = [os.path.join(d, pkg, rel) for d in package_path(env)]
        for up in ("", "..", os.path.join("..", "..")):
            out.append(os.path.normpath(os.path.join(here, up, rel)))
        return out
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    return [os.path.normpath(os.path.join(here, filename))]


def find_mesh(urdf: str, filename: str, env: Optional[dict] = None) -> tuple[Optional[str], list[str]]:
    looked = mesh_candidates(urdf, filename, env)
    return next((p for p in looked if os.path.isfile(p)), None), looked


# --- reading -----------------------------------------------------------------

def _num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


MJ_MINVAL = 1e-15  # MuJoCo's mjMINVAL: the least mass and principal inertia of a moving body


def _inertia_problem(inertia) -> Optional[str]:
    """Why MuJoCo 2.2 refuses this inertia tensor of a moving body (its
    principal moments: each above mjMINVAL, and the triangle inequality A +
    B >= C), or None."""
    import numpy as np
    try:
        moments = sorted(float(x) for x in np.linalg.eigvalsh(np.asarray(inertia, dtype=float)))
    except (ValueError, np.linalg.LinAlgError):
        return "it is not a 3x3 matrix of numbers"
    a, b, c = moments
    text = ", ".join(f"{x:g}" for x in moments)
    if not all(math.isfinite(x) for x in moments) or a < MJ_MINVAL:
        return f"its principal moments ({text}) are not all positive"
    if a + b < c:
        return f"its principal moments ({text}) break the triangle inequality A + B >= C"
    return None


TIP_MODIFIER = "tip"  # a string modifier of this name, beside a 'format: urdf' one, names the chain's end link


def read_model(path: str, env: Optional[dict] = None, tip: str = "") -> tuple[Optional[RobotModel],
                                                                             tuple[Problem, ...]]:
    """The model in this file, or None with the problems that the program
    would refuse it for at start-up. tip: the link the driven chain ends at
    (robot_mujoco's modifier tip; "": the URDF's only chain)."""
    from lxml import etree

    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        return None, (Problem("E150", 1, 1, f"cannot read the model file: {e.strerror or e}",
                              "make the file readable"),)
    try:
        root = etree.fromstring(data, etree.XMLParser(remove_comments=False, resolve_entities=False,
                                                      no_network=True, huge_tree=False))
    except etree.XMLSyntaxError as e:
        line, col = e.position if e.position else (1, 1)
        return None, (Problem("E150", max(line, 1), max(col, 1), f"the model file is not well-formed XML: {e.msg}",
                              "fix the XML; the position is where the XML parser gave up (the mistake is often "
                              "just before it)"),)
    text = data.decode("utf-8", errors="replace")
    places = _Places(text)
    tag = root.tag if isinstance(root.tag, str) else ""
    if tag == "mujoco":
        return RobotModel(os.path.abspath(path), "mjcf", "", ()), ()
    if tag == "robot" and not path.lower().endswith(".urdf"):
        # MuJoCo loads it as a URDF, but the program parses only *.urdf files with urdfdom (and resolves only
        # their meshes): judge it as the program does, as well-formed XML only
        return RobotModel(os.path.abspath(path), "mjcf", "", ()), ()
    if tag != "robot":
        line, col = places.tag(root)
        return None, (Problem("E150", line, col, f"the model file's root element is <{tag}>, not <robot> (a URDF) "
                              "or <mujoco> (an MJCF model)",
                              "give the robot's URDF file (or an MJCF file with one motor per joint)"),)
    return _read_urdf(path, root, places, env, tip)


def _read_urdf(path: str, root, places: _Places, env, tip: str = "") -> tuple[Optional[RobotModel],
                                                                             tuple[Problem, ...]]:
    import yourdfpy

    log = logging.getLogger("yourdfpy")
    level = log.level
    log.setLevel(logging.CRITICAL)  # its messages are ours to give, with a position
    try:
        robot = yourdfpy.URDF.load(path, build_scene_graph=False, build_collision_scene_graph=False,
                                   load_meshes=False, load_collision_meshes=False).robot
    except Exception as e:  # yourdfpy raises ValueError, KeyError, ... for a value it cannot read
        line, col = places.tag(root)
        quoted = re.search(r"'([^']*)'", str(e))  # the value it could not read: its first place in the file
        if quoted:
            line, col = places.value(quoted.group(1)) or (line, col)
        return None, (Problem("E150", line, col, f"yourdfpy cannot read this URDF: {type(e).__name__}: {e}",
                              "fix the value it names (numbers in xyz, rpy, limit, mass, inertia), as urdfdom "
                              "would refuse it too"),)
    finally:
        log.setLevel(level)
    link_els = root.findall("link")
    joint_els = root.findall("joint")
    problems: list[Problem] = []

    def add(code, el, msg, help, attr=None, notes=()):
        line, col = places.attr(el, attr) if attr else places.tag(el)
        problems.append(Problem(code, line, col, msg, help, tuple(notes)))

    if len(robot.links) != len(link_els) or len(robot.joints) != len(joint_els):
        line, col = places.tag(root)
        return None, (Problem("E150", line, col, "yourdfpy and the XML disagree on the links and joints",
                              "give each <link> and <joint> directly under <robot>"),)
    links = {}
    for lk, el in zip(robot.links, link_els):
        if lk.name in links:
            first = places.tag(links[lk.name][1])
            add("E152", el, f"two links are named '{lk.name}'", "give each link its own name (urdfdom refuses "
                "the file)", attr="name", notes=[(*first, "the first is here")])
            continue
        links[lk.name] = (lk, el)
    joints = {}
    for jt, el in zip(robot.joints, joint_els):
        if jt.name in joints:
            first = places.tag(joints[jt.name][1])
            add("E152", el, f"two joints are named '{jt.name}'", "give each joint its own name (urdfdom refuses "
                "the file)", attr="name", notes=[(*first, "the first is here")])
            continue
        joints[jt.name] = (jt, el)
    # E151: the links a joint names exist
    for jt, el in joints.values():
        for which, name in (("parent", jt.parent), ("child", jt.child)):
            sub = el.find(which)
            if name not in links:
                from .diagnostics import did_you_mean
                best = did_you_mean(name or "", links)
                add("E151", sub if sub is not None else el,
                    f"joint '{jt.name}' names {which} link '{name}', which the URDF does not define"
                    f"{f'; did you mean {best!r}?' if best else ''}",
                    f"add <link name=\"{name}\"> or name one of the links: {', '.join(sorted(links)) or '(none)'}",
                    attr="link" if sub is not None else None)
    if problems:
        return None, tuple(problems)
    # E152: one root, each link the child of at most one joint (a tree)
    parent_of: dict[str, tuple] = {}
    children: dict[str, list] = {n: [] for n in links}
    for jt, el in joints.values():
        if jt.child in parent_of:
            other = parent_of[jt.child]
            add("E152", el.find("child"), f"link '{jt.child}' is the child of two joints, '{other[0].name}' and "
                f"'{jt.name}': the links and joints do not form a tree", "a link has at most one parent joint; "
                "a closed chain cannot be described in URDF", attr="link",
                notes=[(*places.tag(other[1]), f"joint '{other[0].name}' is its parent")])
            continue
        parent_of[jt.child] = (jt, el)
        children[jt.parent].append((jt, el))
    roots = [n for n in links if n not in parent_of]
    if not problems and len(roots) != 1:
        if not roots:
            add("E152", root, "every link is the child of a joint: the joints form a loop, so there is no root link",
                "a URDF is a tree: one link (the base) is the child of no joint")
        else:
            second = links[roots[1]][1]
            add("E152", second, f"the URDF has {len(roots)} root links ({', '.join(repr(r) for r in roots)}): "
                "links that are the child of no joint", "connect every link to the base with a joint "
                "(a 'fixed' joint for a rigid attachment); urdfdom refuses several roots",
                notes=[(*places.tag(links[roots[0]][1]), f"'{roots[0]}' is a root too")])
    if not problems:
        # a loop that leaves one root: some link is not reachable from it
        seen, todo = set(), [roots[0]]
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                todo.extend(jt.child for jt, _ in children[n])
        cut = [n for n in links if n not in seen]
        if cut:
            add("E152", links[cut[0]][1], f"link '{cut[0]}' is on a loop of joints, not reachable from the root "
                f"'{roots[0]}'", "a URDF is a tree: remove the joint that closes the loop")
    if problems:
        return None, tuple(problems)

    # per joint: types, axes, limits, masses
    for jt, el in joints.values():
        if jt.type in ("floating", "planar"):
            add("E154", el, f"joint '{jt.name}' is {jt.type}: robot_mujoco drives only revolute, continuous and "
                "prismatic joints (one degree of freedom each, one torque each), and a "
                f"{jt.type} joint has {'six' if jt.type == 'floating' else 'three'}",
                "use 'fixed' for a base welded to the world, or split the motion into one-axis joints",
                attr="type")
            continue
        if jt.type not in MOVING:
            continue
        axis = jt.axis if jt.axis is not None else (1.0, 0.0, 0.0)
        ax = [_num(a) for a in axis]
        if not all(math.isfinite(a) for a in ax) or not math.sqrt(sum(a * a for a in ax)) > 0:
            a_el = el.find("axis")
            add("E155", a_el if a_el is not None else el, f"joint '{jt.name}' has a zero axis "
                f"({' '.join(f'{a:g}' for a in ax)}): it moves about no direction",
                "give the axis as a nonzero vector, for example <axis xyz=\"0 0 1\"/>",
                attr="xyz" if a_el is not None else None)
        lim_el = el.find("limit")
        if jt.type in ("revolute", "prismatic"):
            if lim_el is None or jt.limit is None:
                add("E156", el, f"{jt.type} joint '{jt.name}' has no <limit>: urdfdom refuses it, and the program "
                    "needs its range and effort", "add <limit lower=\"..\" upper=\"..\" effort=\"..\" "
                    "velocity=\"..\"/> (or make it 'continuous', which has no range)")
            else:
                lo, hi = _num(jt.limit.lower if jt.limit.lower is not None else 0.0), \
                    _num(jt.limit.upper if jt.limit.upper is not None else 0.0)
                if not lo < hi:
                    add("E156", lim_el, f"joint '{jt.name}' has lower limit {lo:g} "
                        f"{'above' if lo > hi else 'equal to'} its upper limit {hi:g}"
                        f"{' (both 0 when not written)' if lim_el.get('lower') is None and lim_el.get('upper') is None else ''}"
                        ": the program refuses an empty range (MuJoCo's import reads it as no limit)",
                        "give lower < upper (swap them, or fix the one that is wrong); a joint without a range "
                        "is 'continuous'", attr="lower" if lim_el.get("lower") is not None else None)
        if lim_el is not None and jt.limit is not None:
            for key in ("effort", "velocity"):
                if lim_el.get(key) is None:
                    add("E156", lim_el, f"the <limit> of joint '{jt.name}' has no {key}: urdfdom refuses it",
                        f"add {key}=\"..\" to the <limit>")
                    break
        child, child_el = links[jt.child]
        mass = _num(child.inertial.mass) if child.inertial is not None and child.inertial.mass is not None else None
        if mass is None or not mass > 0:
            inert = child_el.find("inertial")
            m_el = inert.find("mass") if inert is not None else None
            what = "no <inertial>" if inert is None else "no <mass>" if m_el is None else f"mass {mass:g}"
            add("E157", m_el if m_el is not None else child_el,
                f"link '{jt.child}', moved by joint '{jt.name}', has {what}: MuJoCo refuses a moving body "
                "without mass, and the model-based modules would divide by it",
                "give the link an <inertial> with a positive <mass value> and <inertia>",
                attr="value" if m_el is not None else None,
                notes=[(*places.tag(el), f"joint '{jt.name}' moves it")])
        elif child.inertial.inertia is not None and not any(k.type == "fixed" for k, _ in children[jt.child]):
            # (a link with fixed children may be fused with them by MuJoCo's import: its body's inertia is
            # theirs together, left to MuJoCo at start-up)
            why = _inertia_problem(child.inertial.inertia)
            if why:
                inert = child_el.find("inertial")
                i_el = inert.find("inertia") if inert is not None else None
                add("E157", i_el if i_el is not None else child_el,
                    f"link '{jt.child}', moved by joint '{jt.name}', has an inertia MuJoCo refuses: {why}",
                    "give the link's <inertia> of a real body (ixx, iyy, izz positive; each principal moment at "
                    "most the sum of the other two)", notes=[(*places.tag(el), f"joint '{jt.name}' moves it")])
    # E153: the chain (onika_kin_urdf.cpp): from the root to the tip link; without a tip, the only chain (at a
    # link with several child joints, the one with moving joints below it; several such: a tip is needed)
    def moving_below(jt) -> bool:
        return jt.type in MOVING or any(moving_below(k) for k, _ in children.get(jt.child, ()))

    chain: list = []
    if tip and not problems:
        if tip not in links:
            from .diagnostics import did_you_mean
            best = did_you_mean(tip, links)
            add("E153", root, f"the tip '{tip}' (modifier {TIP_MODIFIER}) is not a link of robot '{robot.name}'"
                f"{f'; did you mean {best!r}?' if best else ''}", "name the link the driven chain ends at (its "
                f"flange, hand or tool frame); the links are: {', '.join(links)}")
        else:
            n = tip
            while n in parent_of:
                chain.insert(0, parent_of[n])
                n = parent_of[n][0].parent
    elif not problems:
        n = roots[0]
        while True:
            kids = children[n]
            with_moving = [k for k in kids if moving_below(k[0])]
            if len(with_moving) > 1:
                first = with_moving[0]
                jt, el = with_moving[1]
                add("E153", el, f"link '{n}' has {len(with_moving)} child joints with moving joints below them "
                    f"('{first[0].name}' and '{jt.name}'{', ...' if len(with_moving) > 2 else ''}), and no tip is "
                    f"given: robot_mujoco drives one chain", f"name the link the driven chain ends at with the "
                    f"modifier {TIP_MODIFIER} (for a hand's fingers, the hand or the flange): the moving joints off "
                    "the chain are then held by the robot interface, not driven; fixed branches need no tip",
                    notes=[(*places.tag(first[1]), f"joint '{first[0].name}' is the first of them")])
                break
            nxt = with_moving[0] if with_moving else kids[0] if len(kids) == 1 else None
            if nxt is None:
                break
            chain.append(nxt)
            n = nxt[0].child
    # E158: every mesh can be found where the program looks for it
    for el in root.iter("mesh"):
        fn = el.get("filename")
        if fn is None:
            continue
        found, looked = find_mesh(path, fn, env)
        if found is None:
            pkg = fn.startswith("package://")
            add("E158", el, f"mesh '{fn}' not found (looked for {', '.join(looked)})",
                "put the mesh there, or fix the file name: a relative name is relative to the URDF's folder; "
                f"a package:// name is looked for in the folders of {PACKAGE_PATH_VAR}, then in the URDF's "
                "folder and the two above it" if pkg else
                "put the mesh there, or fix the file name (relative to the URDF's folder)", attr="filename")
    if problems:
        return None, tuple(problems)

    order: list[ModelJoint] = []
    for jt, el in chain:
        if jt.type in MOVING:
            line, col = places.tag(el)
            lim = jt.limit
            if jt.type == "continuous":
                lo, hi = -math.inf, math.inf
            else:
                lo, hi = _num(lim.lower if lim.lower is not None else 0.0), _num(lim.upper if lim.upper is not None
                                                                                 else 0.0)
            order.append(ModelJoint(jt.name, jt.type, lo, hi, _num(lim.effort) if lim and lim.effort is not None
                                    else 0.0, _num(lim.velocity) if lim and lim.velocity is not None else 0.0,
                                    line, col))
    if not order:
        line, col = places.tag(root)
        between = f" between its root and the tip '{tip}'" if tip else ""
        return None, (Problem("E159", line, col, f"robot '{robot.name}' has no moving joint (revolute, continuous "
                              f"or prismatic){between}: there is nothing to drive",
                              "give the arm at least one moving joint" + (", or name a tip further out" if tip
                                                                          else "")),)
    on = {jt.name for jt, _ in chain}
    held = tuple(jt.name for jt, _ in joints.values() if jt.type in MOVING and jt.name not in on)
    end = chain[-1][0].child if chain else roots[0]
    return RobotModel(os.path.abspath(path), "urdf", robot.name or "", tuple(order), end, held), ()
