"""onika robot URDF: what the robot interface will use of a model, and a
cross-check of Onika's URDF conversion against MuJoCo's own import.

Without --crosscheck, the model is read and judged as `onika check` does
(robot_model.py: the same rules, E150-E159, the same rendering with
file:line:col and carets), and described: the driven joints root to tip,
their limits, effort and velocity, NDOF, the tip, and the moving joints
held off the chain.

With --crosscheck N, the harness modules/common/tools/crosscheck.cpp (its
header says what it compares and how) is built once into a cache folder
keyed by the content of its sources and its compile command, and run on N
random configurations; its findings are parsed here into a table.

Functions here return text or values; only cli.py prints and exits.
Failures a user can meet (no compiler, no Simbody, a model MuJoCo
refuses) are RobotError, one line for cli.py to print.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from .diagnostics import Diagnostic, Note, Pos, render_text, summary
from .robot_model import TIP_MODIFIER, Problem, RobotModel, read_model
from . import resources

COMMON = resources.COMMON
HARNESS = COMMON / "tools" / "crosscheck.cpp"
SOURCES = (HARNESS, COMMON / "onika_kin_urdf.cpp", COMMON / "onika_kin.h", COMMON / "onika_kin_math.h",
           COMMON / "onika_simbody.h")
PACKAGES = ("simbody", "urdfdom")
QUANTITIES = ("gravity", "bias", "mass", "bodies", "tool", "jacobian")
TOL = 1e-6                 # crosscheck.cpp's TOL: every quantity, unless --tolerance says otherwise
DEFAULT_SEED = 20240611
UNITS = {"revolute": ("rad", "N m", "rad/s"), "continuous": ("rad", "N m", "rad/s"),
         "prismatic": ("m", "N", "m/s")}


class RobotError(Exception):
    """Something onika robot cannot do, said in one line."""


# --- reading and describing the model ------------------------------------------

def read(path: str, tip: str = "") -> tuple[Optional[RobotModel], list[Diagnostic], Optional[str]]:
    """The model, or the diagnostics that refuse it (as onika check gives
    them), or a one-line reason it is not a URDF at all."""
    model, problems = read_model(path, None, tip)
    shown = _shown(path)
    diags = [_diagnostic(shown, pr) for pr in problems]
    if model is not None and model.format != "urdf":
        if _xml_root(path).tag == "robot":  # a URDF not named *.urdf
            return None, [], (f"{shown} is not named *.urdf: onika robot reads a URDF (as the robot interface "
                              "does, which leaves other files to MuJoCo's import)")
        return None, [], (f"{shown} is an MJCF model (<mujoco>): onika robot reads a URDF (the robot interface "
                          "counts an MJCF model's actuators at start-up)")
    return model, diags, None


def _xml_root(path: str):
    """The root element, parsed as robot_model.py parses it (no entities, no network)."""
    from lxml import etree
    return etree.parse(path, etree.XMLParser(resolve_entities=False, no_network=True)).getroot()


def _shown(path: str) -> str:
    rel = os.path.relpath(path)
    return rel if not rel.startswith("..") else os.path.abspath(path)


def _diagnostic(shown: str, pr: Problem) -> Diagnostic:
    """robot_model's problem as a diagnostic; its tip is --tip here, not robot_mujoco's modifier."""
    def here(text: str) -> str:
        return text.replace(f"(modifier {TIP_MODIFIER})", "(--tip)").replace(f"the modifier {TIP_MODIFIER}", "--tip")
    notes = tuple(Note(Pos(shown, line, col), here(text)) for line, col, text in pr.notes)
    return Diagnostic("error", pr.code, here(pr.message), Pos(shown, pr.line, pr.col), notes, here(pr.help))


def diagnostics_text(path: str, diags: list[Diagnostic]) -> str:
    """The diagnostics as onika check prints them: location, message, the
    line of the file with a caret."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
    except OSError:
        lines = []

    def line(_file: str, n: int) -> Optional[str]:
        return lines[n - 1] if 0 < n <= len(lines) else None
    diags = sorted(diags, key=Diagnostic.sort_key)
    return render_text(diags, line) + f"onika: {summary(diags)}\n"


def hold_position(lower: float, upper: float) -> float:
    """onk_kin_hold_position (onika_kin.h): 0 clamped into the range."""
    return lower if 0.0 < lower else upper if 0.0 > upper else 0.0


def _num(x: float) -> str:
    return "none" if math.isinf(x) else f"{x:g}"


def _table(header: list[str], rows: list[list[str]], right: set[int] = frozenset()) -> list[str]:
    widths = [max(len(r[i]) for r in [header] + rows) for i in range(len(header))]

    def fmt(r):
        return "  " + "  ".join(c.rjust(w) if i in right else c.ljust(w)
                                for i, (c, w) in enumerate(zip(r, widths))).rstrip()
    return [fmt(header)] + [fmt(r) for r in rows]


def describe(model: RobotModel, tip_given: str, held_ranges: dict[str, tuple[str, float, float]]) -> str:
    """What the robot interface (modules/robot_mujoco) will use of the model."""
    out = [f"robot '{model.name}' ({_shown(model.path)}): NDOF {model.ndof}, driven root to tip "
           f"'{model.tip}' ({'--tip' if tip_given else 'the end of its only chain'})", ""]
    rows = []
    for i, j in enumerate(model.joints):
        pos, force, speed = UNITS[j.type]
        rows.append([str(i), j.name, j.type, _num(j.lower), _num(j.upper), pos, f"{j.effort:g}", force,
                     f"{j.velocity:g}", speed])
    out += _table(["#", "joint", "type", "lower", "upper", "", "effort", "", "velocity", ""], rows,
                  right={0, 3, 4, 6, 8})
    if model.held:
        out += ["", f"held off the chain, not driven: {len(model.held)} joint{'s' if len(model.held) != 1 else ''} "
                    "at their hold position (0 clamped into",
                "their range), their links rigid with the chain's link they hang from"]
        rows = []
        for name in model.held:
            typ, lo, hi = held_ranges.get(name, ("?", -math.inf, math.inf))
            unit = UNITS.get(typ, ("",))[0]
            rows.append([name, typ, f"{hold_position(lo, hi):g} {unit}".rstrip()])
        out += _table(["joint", "type", "held at"], rows)
    else:
        out += ["", "held off the chain: none (every moving joint is driven)"]
    return "\n".join(out) + "\n"


def held_ranges(model: RobotModel) -> dict[str, tuple[str, float, float]]:
    """The type and range of each held joint (read from the URDF: RobotModel
    keeps only their names)."""
    if not model.held:
        return {}
    out = {}
    for el in _xml_root(model.path).findall("joint"):
        name = el.get("name")
        if name in model.held:
            lim = el.find("limit")
            limited = el.get("type") != "continuous" and lim is not None
            lo = float(lim.get("lower", 0)) if limited else -math.inf
            hi = float(lim.get("upper", 0)) if limited else math.inf
            out[name] = (el.get("type"), lo, hi)
    return out


# --- the harness ------------------------------------------------------------

def cache_root(env: Optional[dict] = None) -> Path:
    env = os.environ if env is None else env
    base = env.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "onika"


def _pkg(flag: str) -> list[str]:
    try:
        r = subprocess.run(["pkg-config", flag, *PACKAGES], capture_output=True, text=True)
    except FileNotFoundError:
        raise RobotError("pkg-config is not installed: the cross-check harness needs it to find "
                         + " and ".join(PACKAGES)) from None
    if r.returncode != 0:
        raise RobotError(f"pkg-config {flag} {' '.join(PACKAGES)} failed: {r.stderr.strip()}")
    return r.stdout.split()


@dataclass(frozen=True)
class Harness:
    exe: Path               # the executable, in the cache folder
    command: tuple[str, ...]  # how it is compiled (OUT standing for its output)

    @property
    def built(self) -> bool:
        return self.exe.is_file() and os.access(self.exe, os.X_OK)


def harness(env: Optional[dict] = None) -> Harness:
    """Where the harness is (or will be) in the cache: the folder is named by
    a hash of its sources and its compile command (and the compiler's
    version), so that a change to any rebuilds it."""
    cmd = ("c++", "-std=c++17", "-Wall", "-Wextra", "-Werror", "-O2", "-I", str(COMMON), *_pkg("--cflags"),
           str(HARNESS), str(COMMON / "onika_kin_urdf.cpp"), "-o", "OUT", *_pkg("--libs"), "-lmujoco")
    h = hashlib.sha256()
    for src in SOURCES:
        try:
            h.update(src.read_bytes())
        except OSError as e:
            raise RobotError(f"cannot read the harness's source {src}: {e.strerror or e}") from None
    h.update("\0".join(cmd).encode())
    try:
        h.update(subprocess.run(["c++", "--version"], capture_output=True).stdout)
    except FileNotFoundError:
        raise RobotError("no C++ compiler (c++) to build the cross-check harness: install g++") from None
    return Harness(cache_root(env) / f"crosscheck-{h.hexdigest()[:16]}" / "crosscheck", cmd)


def build(h: Harness) -> None:
    """Compile the harness into its cache folder (written under a temporary
    name, then renamed: two runs at once do not see half an executable)."""
    folder = h.exe.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".crosscheck-", dir=folder)
        os.close(fd)
    except OSError as e:
        raise RobotError(f"cannot write the cache folder {folder}: {e.strerror or e} (set XDG_CACHE_HOME to a "
                         "writable folder)") from None
    cmd = [tmp if c == "OUT" else c for c in h.command]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            first = next((ln for ln in r.stderr.splitlines() if "error" in ln), r.stderr.strip()[:300])
            raise RobotError(f"cannot build the cross-check harness {HARNESS}: {first}")
        os.chmod(tmp, 0o755)
        os.replace(tmp, h.exe)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


# --- running it, and its findings -----------------------------------------------

@dataclass(frozen=True)
class Finding:
    quantity: str
    max_rel: float
    config: int
    element: str
    onika: float
    mujoco: float
    floor: float


@dataclass(frozen=True)
class Crosscheck:
    robot: str
    configs: int
    seed: int
    tip: str
    tip_body: str            # MuJoCo's body the tip is, or is fused into
    tip_offset: tuple[float, float, float]
    findings: tuple[Finding, ...]
    fusion: dict = field(default_factory=dict)   # quantity -> (max_rel, config): MuJoCo fused vs kept
    q: dict = field(default_factory=dict)        # config -> the joint positions


_FINDING = re.compile(r"^crosscheck (\S+) (\w+) max_rel (\S+) at config (-?\d+) element (.*) onika (\S+) "
                      r"mujoco (\S+) floor (\S+)$")
_FUSION = re.compile(r"^fusion (\w+) max_rel (\S+) at config (-?\d+)$")
_TIP = re.compile(r"^tip (\S+) body (\S+) offset (\S+) (\S+) (\S+)$")


def run(h: Harness, model: RobotModel, configs: int, seed: int) -> Crosscheck:
    try:
        r = subprocess.run([str(h.exe), model.path, str(configs), str(seed), model.tip], capture_output=True,
                           text=True)
    except OSError as e:
        raise RobotError(f"cannot run the cross-check harness {h.exe}: {e.strerror or e}") from None
    if r.returncode not in (0, 1):
        why = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit status {r.returncode}"
        raise RobotError(why)
    findings, fusion, q = [], {}, {}
    robot, tip_body, offset = "", model.tip, (0.0, 0.0, 0.0)
    for line in r.stdout.splitlines():
        if m := _FINDING.match(line):
            robot = m.group(1)
            findings.append(Finding(m.group(2), float(m.group(3)), int(m.group(4)), m.group(5), float(m.group(6)),
                                    float(m.group(7)), float(m.group(8))))
        elif m := _FUSION.match(line):
            fusion[m.group(1)] = (float(m.group(2)), int(m.group(3)))
        elif m := _TIP.match(line):
            tip_body, offset = m.group(2), (float(m.group(3)), float(m.group(4)), float(m.group(5)))
        elif line.startswith("config "):
            k, *vals = line.split()[1:]
            q[int(k)] = tuple(float(v) for v in vals)
    if sorted(f.quantity for f in findings) != sorted(QUANTITIES):
        raise RobotError(f"the cross-check harness gave no finding for every quantity: {r.stdout[-300:]!r}")
    return Crosscheck(robot, configs, seed, model.tip, tip_body, offset, tuple(findings), fusion, q)


def parse_tolerance(text: str) -> tuple[str, float]:
    """'mass=1e-3' -> ('mass', 1e-3); ValueError with the reason."""
    name, sep, value = text.partition("=")
    if not sep or name not in QUANTITIES:
        from .diagnostics import did_you_mean
        best = did_you_mean(name, QUANTITIES) if sep else None
        raise ValueError(f"--tolerance takes QUANTITY=VALUE, QUANTITY one of {', '.join(QUANTITIES)}"
                         f"{f' (did you mean {best!r}?)' if best else ''}, not {text!r}")
    try:
        v = float(value)
    except ValueError:
        v = float("nan")
    if not (v > 0 and math.isfinite(v)):
        raise ValueError(f"the tolerance of {name} must be a positive number, not {value!r}")
    return name, v


def report(c: Crosscheck, tolerances: dict[str, float]) -> tuple[str, list[str]]:
    """The table, and one line per quantity that disagrees (empty: passed)."""
    out = [f"crosscheck of '{c.robot}' at tip '{c.tip}': {c.configs} random configuration"
           f"{'s' if c.configs != 1 else ''} (seed {c.seed})",
           "Simbody and Onika's kinematics, both built from Onika's URDF conversion, against MuJoCo 2.2's own "
           "import", ""]
    rows, failed = [], []
    for f in c.findings:
        tol = tolerances.get(f.quantity, TOL)
        ok = f.max_rel <= tol
        rows.append([f.quantity, f"{f.max_rel:.3g}", f"{tol:g}" + (" (--tolerance)" if f.quantity in tolerances
                                                                    else ""),
                     str(f.config), f.element, f"{f.onika:.9g}", f"{f.mujoco:.9g}", "ok" if ok else "FAILED"])
        if not ok:
            failed.append(f"{f.quantity} disagrees: relative error {f.max_rel:.3g} > {tol:g} at configuration "
                          f"{f.config}, {f.element}: Onika {f.onika:.9g}, MuJoCo {f.mujoco:.9g}")
    out += _table(["quantity", "max rel. error", "tolerance", "config", "element", "Onika", "MuJoCo", ""], rows,
                  right={1, 3, 5, 6})
    out.append("")
    out.append("relative error per element |a - b| / max(|b|, floor); floors 1e-3 N m, m, m/rad, "
               "1e-6 kg m^2 (mass)")
    if c.tip_body != c.tip:
        x, y, z = c.tip_offset
        out.append(f"tip: MuJoCo fused '{c.tip}' into body '{c.tip_body}': compared at that body plus the fixed "
                   f"offset ({x:.6g}, {y:.6g}, {z:.6g}) m")
    fused = {k: v for k, v in c.fusion.items() if v[1] >= 0 and v[0] > 0}
    if fused:
        parts = ", ".join(f"{k} by up to {v[0]:.3g} (config {v[1]})" for k, v in sorted(fused.items()))
        out.append(f"fusion: MuJoCo's import fuses static links here; its fused model differs from the one with "
                   f"them kept in {parts}:")
        out.append("  MuJoCo's own round-off (mju_eig3 on the fused inertia), not compared: the dynamics above "
                   "are against the kept model")
    for k in sorted(c.q):
        if any(f.config == k for f in c.findings):
            out.append(f"config {k}: q = ({', '.join(f'{v:.6g}' for v in c.q[k])})")
    return "\n".join(out) + "\n", failed
