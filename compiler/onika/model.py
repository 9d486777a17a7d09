"""The model: frozen dataclasses for documents as written (…Decl, Module,
ObjectType) and for the checked model that the back end consumes (Job,
Application and their parts). Every element keeps its source position.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Optional, Union

from .diagnostics import Pos

# --- port modes (seed 4.3.2) -----------------------------------------------

MODES = ("in-const", "out-const", "in-var", "out-var", "in-both", "out-both")
INPUTS = frozenset({"in-const", "in-var", "in-both"})
OUTPUTS = frozenset({"out-const", "out-var", "out-both"})
# Inputs that read a value at Init and so need one there: in-const reads
# only then; in-both reads an initial value then, and every cycle after.
NEEDS_INITIAL = frozenset({"in-const", "in-both"})
# Outputs that write a value at Init: out-const (once) and out-both (at Init,
# then every cycle). out-var writes only after its first Cycle.
GIVES_INITIAL = frozenset({"out-const", "out-both"})

ELEMENTS = ("double", "float", "int32", "int64", "uint32", "bool")
INTEGER_ELEMENTS = frozenset({"int32", "int64", "uint32"})
NUMERIC_ELEMENTS = frozenset({"double", "float", "int32", "int64", "uint32"})

Scalar = Union[float, int, bool, str]


@dataclass(frozen=True)
class Shape:
    """scalar; fixed (length); or symbolic (length given at start-up by the
    integer const state variable named symbol, such as NDOF)."""

    kind: str = "scalar"
    length: int = 1
    symbol: str = ""

    def __str__(self) -> str:
        if self.kind == "scalar":
            return "scalar"
        if self.kind == "fixed":
            return f"[{self.length}]"
        return f"[{self.symbol}]"


SCALAR = Shape()


@dataclass(frozen=True)
class Value:
    """A value written in a document: a scalar or a tuple of scalars."""

    data: Union[Scalar, tuple]
    pos: Pos


# --- module descriptors and object types ------------------------------------

@dataclass(frozen=True)
class Port:
    var: str
    type: str
    shape: Shape
    mode: str
    summary: str
    pos: Pos
    capacity: Optional[int] = None  # symbolic shapes: most elements (None: the default)
    unit: str = ""            # for people ("rad", "N*m"); "" when none
    from_model: str = ""      # out-const ports: "joint_count" when the robot model gives its value
    from_model_pos: Optional[Pos] = None


@dataclass(frozen=True)
class Modifier:
    name: str
    type: str                 # element type, or "string"; for object modifiers, the object's element
    shape: Shape
    default: Optional[Value]
    min: Optional[float]
    max: Optional[float]
    unit: str
    object_type: Optional[str]  # filled by an application object of this type
    summary: str
    pos: Pos                  # the name
    object_pos: Optional[Pos] = None  # the object type's name
    object_file: str = ""     # object modifiers: the types file of the object type (absolute)
    live: bool = False        # read in every Cycle: the operator may change it while the task is on
    live_pos: Optional[Pos] = None  # the 'live' key, when written
    format: str = ""          # path modifiers: the model format of the file it names ("urdf"), read at check time
    format_pos: Optional[Pos] = None
    from_model: str = ""      # "start_pose": joint positions judged against the model's limits (E162)
    from_model_pos: Optional[Pos] = None


@dataclass(frozen=True)
class Module:
    name: str
    summary: str
    timing: str               # "periodic" or "aperiodic"
    frequency: Optional[float]  # default, Hz (periodic only)
    event: Optional[str]      # aperiodic: the in port whose change wakes it
    event_pos: Optional[Pos]
    critical: bool
    ports: tuple[Port, ...]
    modifiers: tuple[Modifier, ...]
    resources: tuple[tuple[str, str], ...]
    sources: tuple[str, ...]
    libraries: tuple[str, ...]
    pkg_config: tuple[str, ...]
    path: str                 # descriptor file, as shown in diagnostics
    dir: str                  # the descriptor's folder (absolute): sources and path defaults are relative to it
    pos: Pos                  # the 'name' value
    sources_outside: tuple[str, ...] = ()  # sources the descriptor says lie outside its folder
    source_pos: tuple = field(default=(), compare=False)  # where each of sources, then sources_outside, is written
    flags: tuple[str, ...] = ()    # build: flags, after the default compile flags
    defines: tuple[str, ...] = ()  # build: defines, NAME or NAME=VALUE
    include: tuple[str, ...] = ()  # build: include, as written (relative to dir, or absolute)
    std: str = ""                  # build: std ("" = the default of each source's language)
    omit: tuple[str, ...] = ()     # build: omit, the routines left out (the runtime's defaults)
    flags_pos: tuple = field(default=(), compare=False)  # where each flag is written
    omit_pos: tuple = field(default=(), compare=False)   # where each omitted routine is written

    def port(self, var: str) -> Optional[Port]:
        return next((p for p in self.ports if p.var == var), None)

    def modifier(self, name: str) -> Optional[Modifier]:
        return next((m for m in self.modifiers if m.name == name), None)


@dataclass(frozen=True)
class ObjectType:
    name: str
    summary: str
    element: str
    shape: Shape
    unit: str
    min: Optional[float]
    max: Optional[float]
    pos: Pos
    file: str = ""            # the types file that defines it (absolute)


# --- jobs and applications as written ----------------------------------------

@dataclass(frozen=True)
class Setting:
    modifier: str
    value: Value
    pos: Pos                  # the key


@dataclass(frozen=True)
class Rename:
    port: str
    var: str
    pos: Pos                  # the key (port)
    var_pos: Pos


@dataclass(frozen=True)
class TaskDecl:
    name: str
    module: str
    frequency: Optional[float]
    settings: tuple[Setting, ...]
    renames: tuple[Rename, ...]
    pos: Pos                  # the instance name
    module_pos: Pos
    frequency_pos: Optional[Pos]


@dataclass(frozen=True)
class Condition:
    """The post-condition: var (a bool) holds, or var OP number; or such
    terms joined by and, or, not and parentheses (postcond.py)."""

    var: str                  # "" when never; a compound condition's first term
    op: Optional[str]         # None, "==", "!=", "<", "<=", ">", ">="
    value: Optional[Union[float, bool]]
    text: str
    pos: Pos                  # the variable inside the 'until' string
    never: bool = False       # 'until: never': the job runs until the application ends
    terms: tuple["Condition", ...] = ()  # a compound condition's comparisons, in the text's order; () for one
    rpn: tuple[Union[int, str], ...] = ()  # a compound condition in postfix: term indices, "and", "or", "not"

    def all_terms(self) -> tuple["Condition", ...]:
        return self.terms or (self,)


@dataclass(frozen=True)
class JobDecl:
    name: str
    summary: str
    tasks: tuple[TaskDecl, ...]
    until: Optional[Condition]   # None when 'until' could not be read
    timeout: float
    path: str                 # as shown in diagnostics
    dir: str                  # the job's folder (absolute): path settings are relative to it
    pos: Pos                  # the 'name' value
    until_pos: Pos
    external: tuple[tuple[str, Pos], ...] = ()  # variables another subsystem writes
    on_error: str = "fail"    # job control's policy for a suspended task: "fail", "clear" or "wait"


@dataclass(frozen=True)
class IconDecl:
    kind: str                 # "job", "app" or "object"
    name: str                 # job, application or object type name
    value: Optional[Value]    # objects only
    pos: Pos                  # the name


@dataclass(frozen=True)
class SubsystemDecl:
    name: str
    icons: tuple[IconDecl, ...]
    pos: Pos
    settings: tuple[Setting, ...] = ()  # TASK.MODIFIER: VALUE for every job of the subsystem
    renames: tuple[Rename, ...] = ()    # JOB_VARIABLE: TABLE_VARIABLE for every job of the subsystem
    service: bool = False


@dataclass(frozen=True)
class AppDecl:
    name: str
    summary: str
    subsystems: tuple[SubsystemDecl, ...]
    path: str
    dir: str                  # the application's folder (absolute): path settings are relative to it
    pos: Pos


# --- the checked model -------------------------------------------------------

@dataclass(frozen=True)
class Endpoint:
    """One port of one task, connected to a state variable."""

    task: str
    port: Port
    pos: Pos                  # where the connection is made in the job (task or rename)


@dataclass(frozen=True)
class StateVar:
    name: str
    type: str
    shape: Shape
    writer: Endpoint
    readers: tuple[Endpoint, ...]

    @property
    def is_const(self) -> bool:
        return self.writer.port.mode == "out-const"


@dataclass(frozen=True)
class ModifierValue:
    modifier: Modifier
    value: Optional[Value]    # None for an object modifier filled by the application
    origin: str               # "job", "default" or "object"
    path: Optional[str] = None  # path modifiers: the file, resolved against the document that gave it
    model: Optional[object] = field(default=None, compare=False)  # a 'format' modifier: its robot_model.RobotModel


@dataclass(frozen=True)
class Task:
    name: str
    module: Module
    frequency: Optional[float]  # Hz; None for aperiodic tasks
    modifiers: tuple[ModifierValue, ...]
    ports: tuple[tuple[Port, str], ...]  # each port with its state variable
    pos: Pos


@dataclass(frozen=True)
class External:
    """A variable a job reads that another subsystem writes."""

    name: str
    type: str
    shape: Shape
    readers: tuple[Endpoint, ...]


@dataclass(frozen=True)
class Job:
    decl: JobDecl
    name: str
    tasks: tuple[Task, ...]            # in declaration order
    variables: tuple[StateVar, ...]    # sorted by name
    init_order: tuple[str, ...]        # task names: const producers before their readers
    init_deps: tuple[tuple[str, str, str], ...]  # (before, after, why): the constraints behind init_order
    object_type: Optional[str]         # an action requiring an object of this type, or None
    object_slots: tuple[tuple[str, str], ...]  # (task, modifier) pairs the object fills
    until: Condition
    timeout: float
    base_tick: Fraction                # Hz: the least common multiple of the periodic rates
    external: tuple[External, ...] = ()  # read here, written by another subsystem

    def task(self, name: str) -> Optional[Task]:
        return next((t for t in self.tasks if t.name == name), None)

    def var(self, name: str) -> Optional[StateVar]:
        return next((v for v in self.variables if v.name == name), None)


@dataclass(frozen=True)
class ObjectValue:
    type: ObjectType
    value: Value


@dataclass(frozen=True)
class Gap:
    """A missing object: the action at pos needs an object of this type."""

    type: str
    pos: Pos
    action: str               # the job or application that needs the object


@dataclass(frozen=True)
class Step:
    """One icon of a subsystem with the object it receives (or None)."""

    kind: str                          # "job" or "app"
    job: Optional[Job]
    app: Optional["Application"]
    object: Optional[ObjectValue]
    pos: Pos


@dataclass(frozen=True)
class Subsystem:
    name: str
    steps: tuple[Step, ...]
    gaps: tuple[Gap, ...]
    base_tick: Fraction                # Hz, over every job the subsystem may run
    pos: Pos
    settings: tuple[tuple[str, ModifierValue], ...] = ()  # (task, value) overriding every job's modifier
    renames: tuple[tuple[str, str], ...] = ()  # (job variable, table variable) for every job
    service: bool = False
    # Every job it may run, nested applications included, each with its
    # variables' renaming into the table, once each, in the order they are
    # first met (rules/apps.py: subsystem_jobs). Worked out once, when the
    # application is checked, from its nested applications' own lists: an
    # application used many times is never walked again.
    jobs: tuple = field(default=(), compare=False, repr=False)


@dataclass(frozen=True)
class Application:
    decl: AppDecl
    name: str
    subsystems: tuple[Subsystem, ...]
    gaps: tuple[Gap, ...]
    size: int = field(default=0, compare=False)   # its steps, nested applications expanded (at most MAX_STEPS)
    depth: int = field(default=1, compare=False)  # applications in its longest chain of nested ones, itself included

    @property
    def complete(self) -> bool:
        return not self.gaps

    @property
    def gap_types(self) -> tuple[str, ...]:
        return tuple(sorted({g.type for g in self.gaps}))
