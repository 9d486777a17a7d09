"""Every diagnostic code: its title, and what it means and how to fix it.

`onika explain CODE` prints these. Codes are stable: a code is never reused
for another rule. The rule that reports a code is found by grepping for it
under compiler/onika/.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Code:
    code: str
    title: str
    explanation: str
    stage: str = "check"   # "build": reported by onika build, not by onika check


_CODES = [
    Code("E001", "YAML syntax error", """
The file is not valid YAML: a bracket is not closed, indentation is off, a
quote is unterminated, or the file holds more than one document ('---').
The position is where the YAML parser gave up; the mistake is often just
before it. Fix the YAML; an editor with yaml-language-server shows these
as you type."""),
    Code("E002", "unknown document kind", """
Every Onika document is a YAML mapping whose 'kind' key says what it is:
  kind: module        a module descriptor (NAME.module.yaml)
  kind: types         a type file of object types (NAME.types.yaml)
  kind: job           a job (NAME.job.yaml)
  kind: application   an application (NAME.app.yaml)
Add or correct the 'kind' key."""),
    Code("E003", "unknown key", """
The mapping has a key its schema does not define, often a misspelling.
Onika refuses unknown keys rather than ignoring them, so that a typo such as
'frequncy' is not silently dropped. The message suggests the nearest
valid key; the schemas in schemas/ list them all."""),
    Code("E004", "missing required key", """
A key that this kind of mapping must have is missing, for example a task
without 'module', or a job without 'post'. Add it; the help line
describes what it holds."""),
    Code("E005", "wrong type or value", """
A value has the wrong type or form: a string where a number belongs, a
negative frequency, a name that is not a valid identifier, a YAML tag, a
non-string key, or a number that the program could not hold: a non-finite
one (.nan, .inf), an integer beyond the range of a double (about 1.8e308,
the type every value reaches the program in) or a nonzero number too small
for one (1e-999, which would be read as 0). A string may not hold a NUL
character (a \\0 escape): the program's C strings would end there. Names
must start with a letter and contain only letters, digits and '_' (they
become C identifiers). Frequencies are from 0.001 Hz (a period of 1000 s)
to 1 MHz."""),
    Code("E006", "duplicate key", """
A mapping has the same key twice. YAML parsers usually keep the last one
and drop the first without a word; Onika refuses the document instead.
Remove one of the two (the note shows the first)."""),
    Code("E007", "unreadable file", """
The file cannot be read as a document: it cannot be opened, is not a
regular file (a FIFO, a device or a socket named like a document: Onika
never opens one, since reading it could wait for ever), is not UTF-8
text, contains NUL bytes (binary data), is larger than 4 MiB, is nested more
than 64 levels deep, or expands (through YAML aliases) to more than 200000
values. Onika documents are small, so these limits only catch accidents
and attacks. Remove or replace the file, or give the document a file of
its own."""),
    Code("E008", "file name does not match the name", """
Modules, jobs and applications are found by name along the search path, by
their file names: module M is in M.module.yaml, job J in J.job.yaml and
application A in A.app.yaml. Rename the file, or change its 'name'."""),
    Code("E010", "unknown name", """
A module, object type, job or application is named but is not on the search
path. The search path is: the folder of each file given to onika, the
folders listed under 'search' in the project's onika.yaml, the folders of
the ONIKA_PATH environment variable (':'-separated, searched with their
subfolders), and Onika's own modules/. The message says where Onika
looked and suggests a near name. Fix the name, or add the folder that
holds the document to onika.yaml or ONIKA_PATH."""),
    Code("E011", "ambiguous name", """
Two files on the search path define the same name, so Onika cannot tell
which one is meant. Nothing on the search path silently shadows anything
else. Rename one of them, or take one folder off the search path."""),
    Code("E014", "unknown modifier", """
A task sets a modifier that its module does not declare. The message lists
the module's modifiers and suggests the nearest one."""),
    Code("E015", "rename of an unknown port", """
A task's 'rename' maps PORT: VARIABLE, and PORT must be the state variable
name of one of the module's ports (as written in its descriptor)."""),
    Code("E016", "modifier value of the wrong type or shape", """
A value under 'set:' does not have the modifier's element type or shape:
for example a string for a double, or 2 values for a modifier of length 3.
A single number may fill a modifier whose length is symbolic (such as
[NDOF]): every element gets that number."""),
    Code("E017", "modifier value out of range", """
A value under 'set:' is below the modifier's 'min' or above its 'max', as
declared in the module descriptor (the note points there)."""),
    Code("E018", "modifier not set", """
A modifier without a default must be set by every job that uses the module
(under the task's 'set:'), unless an application object fills it
('object:' in the descriptor)."""),
    Code("E019", "file not found", """
A modifier of type 'path' names a file, relative to the document that gives
the value: the module descriptor for a default, the job for a value under
'set:'. The file must exist when the document is checked, so that a program
never starts without its model or data. The message gives the full path
that was tried. (A path given at run time with --set is relative to the
current folder.)"""),
    Code("E020", "two ports on one state variable in a module", """
A module descriptor declares two ports on the same state variable. A value
read at Init and every cycle is one port of mode in-both (or out-both for
one that is written at Init and every cycle)."""),
    Code("E021", "duplicate modifier", """
A module descriptor declares two modifiers with the same name."""),
    Code("E022", "invalid modifier declaration", """
A modifier is either typed ('type', with an optional 'shape', 'default',
'min', 'max' and 'unit') or filled by an object ('object: TYPE', which gives
its type and shape, with no default). This reports a modifier without a
type, with both 'object' and a type or default, with min above max, or with
a default of the wrong type, shape or range."""),
    Code("E023", "reserved module name", """
A module's name prefixes its C functions (NAME_init, NAME_cycle, ...) in the
generated program, so it cannot be a C keyword or 'main', and cannot start
with 'onk', the runtime's prefix. Rename the module (and its folder and
functions)."""),
    Code("E024", "inconsistent timing", """
A periodic module is woken by the clock: it has a default 'frequency' and
no 'event'. An aperiodic module is woken by an event: it has an 'event'
naming one of its in-var or in-both ports, whose change of value wakes the
task, and no frequency. (seed 3.1)"""),
    Code("E025", "invalid object type", """
A type file defines the same object type twice, or a type whose 'min' is
above its 'max'."""),
    Code("E026", "module source not found", """
A module descriptor's 'build: sources' lists C or C++ files, relative to the
descriptor's folder, and each must exist (so must each file under
'sources_outside'). Fix the name, or add the file."""),
    Code("E027", "string or path modifier marked live", """
'live: true' on a modifier says that the module reads it in every Cycle,
so the operator's connection (onika attach, onika ctl ... set TASK.MOD V)
may change it while the task is on, at the next tick boundary; a modifier
that is not live changes at the task's next On. Only numeric and bool
modifiers can be live: a string or a path is read once (a file opened in
Init, a prefix matched against names) and the operator cannot set it at
all; only --set changes it, before start-up. Remove 'live: true' from the
modifier, or make it a number if the module really reads it every cycle."""),
    Code("E030", "two writers of one state variable", """
No output may share a state variable with another output (seed 4.3.2): with
two writers, the value in the table would depend on which task ran last.
This holds for every pair of output modes (out-const, out-var, out-both).
Inputs of any mode may share a variable, and one output may feed any number
of inputs. To combine two sources, add a task that reads both and writes
the sum (for torques: a summer module), or rename one output with
'rename:'."""),
    Code("E031", "input needs an initial value that its writer does not give", """
An in-const input reads its value once, at Init, so it needs a writer that
gives one then: an out-const, or an out-both (which writes an initial value
at Init and changes it later). An out-var writes nothing until its first
Cycle, so it cannot feed an in-const (seed 4.3.2).

in-both follows the same rule: it also reads an initial value at Init
(seed 4.3.2: 'both' reads an initial value, then changes), so it cannot be
fed by an out-var either. in-var reads only in Cycle and may take any writer.

The full table, reader (rows) by writer (columns):
              out-const  out-var  out-both
  in-const    ok         E031     ok
  in-var      ok         ok       ok
  in-both     ok         E031     ok
Two outputs on one variable are E030; two inputs are always fine."""),
    Code("E032", "a task connected to itself", """
Two ports of one task are connected (through 'rename:') to the same state
variable. A task does not talk to itself through the table; use a port of
mode in-both or out-both, or rename one port to another variable."""),
    Code("E033", "input not connected", """
Every state variable used in a job has exactly one writer (seed 4.3.3): an
input whose variable no task in the job writes would read nothing. Add a
task whose module writes the variable, or rename the port (or the writer's
port) so that the names meet; connection is by state variable name."""),
    Code("E034", "element types disagree", """
All ports on one state variable must have the same element type (double,
float, int32, int64, uint32 or bool). The message names the two ports that
disagree."""),
    Code("E035", "shapes disagree", """
All ports on one state variable must have the same shape: all scalar, all
the same fixed length, or all the same symbolic length (such as [NDOF])."""),
    Code("E036", "symbolic length not provided", """
A port whose length is symbolic, such as [NDOF], takes its length at
start-up from the state variable of that name. Some task in the job must
provide it as a scalar integer out-const (seed 3.4: the robot interface
supplies NDOF); it is then initialized before every task that uses the
length."""),
    Code("E040", "duplicate task name", """
Task (instance) names identify tasks, so they are unique within a job
(seed 4.3.2: a task with a name conflict is 'unplaceable')."""),
    Code("E041", "module used twice", """
A module appears at most once in a job (seed 4.3.2): running it twice
concurrently would be redundant. One task can feed any number of readers."""),
    Code("E042", "const ordering cycle", """
Tasks initialize in an order that follows from their consts (seed 3.4): a
task that gives an initial value (out-const, out-both) initializes before
every task that reads it at Init (in-const, in-both), and a task that
provides a symbolic length (such as NDOF) before every task with a port of
that length. Where this leaves a choice, tasks initialize in the order the
job lists them. A cycle in these dependencies means no task can go first;
the message prints the cycle and each note gives one dependency. Break it
by making one of the inputs an in-var."""),
    Code("E051", "rates admit no common base tick", """
All periodic tasks of a subsystem run on one base tick. Onika chooses the
base tick as the least common multiple of the task frequencies (taken as
exact decimals), so every task runs every (tick / frequency) ticks. The
base tick must be at most 10000 Hz (a period of at least 100 us): 500 and
333 Hz, whose common multiple is 166500 Hz, are refused. Choose rates that
divide a common rate, such as 1000, 500, 250 and 100 Hz. All tasks of every
job in a subsystem count, since a dynamic reconfiguration creates them all.
Frequencies are from 0.001 Hz to 1 MHz (E005)."""),
    Code("E052", "frequency for an aperiodic task", """
An aperiodic task is woken by its event, not by the clock, so a job cannot
give it a frequency."""),
    Code("E060", "job needs objects of several types", """
A job whose tasks have modifiers filled by objects is an 'action requiring
an object' (seed 4.3.3), and in an application it is followed by exactly one
object, which fills all of those modifiers. So they must all be of one
type. Set the others in the job ('set:'), or split the job."""),
    Code("E061", "misplaced object", """
An object icon must directly follow an action that requires an object
(seed 4.4.1): a job with object modifiers, or an incomplete application
used as an icon. An object at the start of a subsystem, after an action
that requires none, or after another object, is an error."""),
    Code("E062", "object of the wrong type", """
The object after an action requiring an object must be of the type that
the action requires. The note shows the action."""),
    Code("E063", "object value does not fit its type", """
An object's value must have its type's element type and shape (as declared
in the type file), and lie within its min and max. A symbolic length (such
as NDOF) is checked when the program starts, against the robot."""),
    Code("E064", "incomplete application with gaps of several types", """
An incomplete application (one with gaps) can be used as an icon in another
application, where it acts as an action requiring an object; the object
that follows fills every gap. This works only when all of its gaps are of
one type (seed 4.4.2). Fill gaps in the inner application until they are."""),
    Code("E066", "application contains itself", """
An application used as an icon is expanded in place, so an application
that contains itself, directly or through others, would never end. The
message prints the chain."""),
    Code("E067", "subsystem setting names no task", """
A subsystem's 'set:' gives modifier values for every job of the subsystem,
as TASK.MODIFIER: VALUE (for example 'robot.model: ../robots/arm6.urdf'):
this is how one application chooses the robot while the job files are
shared. TASK must be the name of a task in at least one of the subsystem's
jobs, MODIFIER one of its modifiers (E014), and the value must fit it (E016,
E017). A path is relative to the application's file."""),
    Code("E068", "duplicate subsystem name", """
Subsystem names are unique within an application."""),
    Code("E070", "unreadable post-condition", """
A job's 'until' is one of:
  until: done              a bool state variable becomes true
  until: err < 0.01        a scalar state variable compared with a number
  until: ready == false    a bool compared with true or false
with the operators == != < <= > >=, or such comparisons joined by 'and',
'or', 'not' and parentheses:
  until: traj_done and q_err < 0.005
  until: not (busy or err > 1) and timer_done
('and' binds tighter than 'or'; a long condition may be written over
several lines with a YAML block, 'until: >-'). A compound condition is
judged only once every variable in it has been written in the job, so a
value left by the previous job never ends the next one. At most 16
comparisons. The number is one a double holds: 0, or between about
4.9e-324 and 1.8e308 in size (1e999 is refused, not read as infinity, and
1e-999 is refused, not read as 0). The message says where the condition
could not be read and what was expected there. The job ends when it holds;
'timeout' (seconds) bounds how long that may take. 'until: never' runs until
the application ends (a service subsystem)."""),
    Code("E071", "post-condition on an unknown variable", """
The post-condition (or one of its comparisons) names a state variable that
no task of the job writes; the error is at that name."""),
    Code("E072", "post-condition of the wrong type", """
A bare name in 'until' must be a scalar bool; a comparison with a number
needs a scalar number; a bool compares only with == or != and true or
false."""),
    Code("E037", "misused external variable", """
A job's 'external:' lists the state variables it reads that another
subsystem of the application writes (resource connections, seed 3.2): the
job's own tasks read them (inputs need no writer in the job) and none of
them writes one. Remove the name from 'external', or rename the output."""),
    Code("E069", "service subsystems", """
A service subsystem ('service: true', for example the one that steps a world
shared by several arms) serves the others: the application ends when every
subsystem that is not a service is done, and then stops the services. A job
that runs 'until: never' belongs in a service subsystem; and an application
needs at least one subsystem that is not a service, or nothing would end
it."""),
    Code("E091", "two subsystems write one variable", """
Parallel subsystems share one state variable table, so the single-writer
rule holds across them: no two subsystems may have jobs that write the same
variable, even if they would never run at the same time. The message names
both subsystems and the notes show both writers. Rename the variable in one
subsystem ('rename: {q_ref: q_ref_left}' on the subsystem), or let one of
them read it as 'external'."""),
    Code("E093", "external variable of the wrong type", """
A variable that one subsystem reads from another must have, for the reader,
the element type and shape that the writing subsystem gives it."""),
    Code("E094", "invalid subsystem rename", """
A subsystem's 'rename: {JOB_VARIABLE: TABLE_VARIABLE}' renames a state
variable in every job of the subsystem. It must name a variable the jobs
use, and may not merge two variables into one."""),
    Code("W001", "gap: missing object", """
An action requiring an object is not followed by an object of its type: the
application has a gap (seed 4.4.2). An application with gaps is a valid
document and can be used as an icon in another application, where the
object that follows it fills every gap (if they are all of one type), but it
cannot be built into a program. Add an object of the named type after the
action."""),
]

_CODES.append(Code("W002", "external variable that no subsystem writes", """
A subsystem reads a variable as 'external' (from another subsystem), but no
other subsystem of this application writes it. The application is a valid
document and can be used as an icon where another subsystem provides the
variable, but it cannot be built (E092)."""))

_CODES.append(Code("W003", "units disagree", """
The ports on one state variable give different units in their module
descriptors ('unit:' on a port), for example a writer in rad and a reader
in deg: the table holds one value, so one of the modules reads it in a unit
it does not expect. It is a warning, since units are written for people and
Onika converts nothing; the program's run log records the variable in its
writer's unit. Connect ports of the same unit (a task between them can
convert), or rename one of them to another variable. If the two are one
unit spelled two ways (N*m and Nm), spell it alike. A port without a unit
(a flag, a count, a generic module) agrees with any unit."""))

_CODES.append(Code("W004", "port without a typed accessor", """
The generated NAME.ports.h gives each port of module NAME two typed
accessors, NAME_VAR(ctx) (a pointer to its elements, to const for an input)
and NAME_VAR_len(ctx) (its element count). Where such a name is already
another name of that header, the port gets none: a port called 'init' (or
another routine: on, cycle, off, kill, error, clear), 'N_PORTS' or
'N_MODS', 'PORT_x' or 'MOD_x' while x is a port or a modifier, or 'x_len'
beside a port 'x'. The module still builds; its source reads that port
with ONK_PORT(ctx, NAME_PORT_VAR, T), whose type nothing checks. Rename the
port (its variable can keep its name in a job, with 'rename')."""))

_CODES += [
    Code("E080", "incomplete application", """
An application with gaps (objects missing after actions that need them) is a
valid document but cannot be built into a program: onika build lists each
gap. Add the objects, or use the application as an icon in another one,
followed by the object that fills its gaps.""", "build"),
    Code("E081", "one variable, two types across jobs", """
A program has one state variable table for all its jobs, so a variable must
have the same element type and shape in every job the program may run, in
every subsystem. onika check reports it at the icon of the job that brings
the second type, with notes at the place in each job where the variable is
made and at the icon of the first job. Rename the variable in one of the
jobs, or in the application with 'rename:' on a subsystem."""),
    Code("E082", "no init order for all the jobs", """
In dynamic mode every task of every job is created at start-up, so the const
dependencies of all the jobs together must admit one order (and a const read
from another subsystem is given before it is read). Each job alone may be
fine while their union has a cycle. The message names the cycle, each step
with the job that needs it and why (the const that the later task reads),
and a note marks each job's icon. Rename a task in one job so that it
becomes a task of its own, or read the value as in-var."""),
    Code("E083", "application with parallel subsystems used as an icon", """
An application used as an icon is expanded into the subsystem that uses it;
one with several parallel subsystems cannot be expanded into one sequence.
Use an application with one subsystem there. Reported at the icon."""),
    Code("E084", "the C compiler failed", """
Compiling a module, the generated program or linking failed; the message
shows the compiler's output and the command. A module source with a warning
fails too (warnings are errors). A missing package (for example MuJoCo's
libmujoco-dev) shows up here: make run installs the packages the library
needs.""", "build"),
    Code("E085", "one job, two configurations in a subsystem", """
A subsystem runs each job with one set of tasks. If nested applications give
the same job different settings or renames in different places of one
subsystem, copy the job under another name. Reported at the second icon,
with a note at the first."""),
    Code("E092", "external variable without a writer", """
A job lists a variable under 'external:' (another subsystem writes it), but
no other subsystem of the application writes it. An application of several
subsystems cannot be an icon, so onika check refuses it. An application of
one subsystem gets warning W002 instead: it may be used inside another
application whose other subsystems write the variable, but it cannot be
built on its own (onika build reports E092), as an application with gaps."""),
    Code("E086", "in-const read across subsystems from an out-var", """
A task reads a variable of another subsystem (listed under 'external:') as
in-const or in-both, so it takes its value once, at its Init; but the other
subsystem writes it as out-var, which gives no value until its first Cycle.
The paper forbids this connection (section 4.3.2) wherever it is made, as
within one job (E031). Reported at the reader, with a note at the writer.
Make the writer out-const or out-both, or the reader in-var."""),
    Code("E087", "a value read at Init with two writers in a subsystem", """
A variable that some task reads at its Init (in-const or in-both) is written
by one task in one job of a subsystem and by another task in another job.
Every task reads its consts once, at Init. In dynamic mode every task is
created at start-up, so whichever writer's Init comes last gives its value
to all the jobs; and a reader that both jobs share keeps one job's value in
the other in static mode too, since it carries on through the switch. Onika
does not deliver a value that may be the wrong job's: the application is
refused, in either mode (the mode is chosen when the program starts). The
error is at the second writer, with notes at the first writer, at a reader
(a shared one when there is one) and at the icon. Give the value one writer
in the subsystem (a task that both jobs share), read it as in-var, or give
each job its value through a modifier (set in the job, or by an object)."""),
    Code("E088", "a critical task configured two ways in a subsystem", """
A critical task (a robot interface, or a world) holds the robot through
every reconfiguration, so a subsystem has one of it. Two jobs of the
subsystem give it different configurations (another model file, other
gains, other connections): that would be a second task, a second simulation
of the same arm, with the state of the first lost at the switch. The error
is at the second job's task and lists what differs; notes show the first
job's task and both icons. Two spellings of one path (../robots/arm3.urdf
and ../robots/./arm3.urdf) are the same setting. Give the task one
configuration in every job (setting it on the subsystem in the application
sets it for all its jobs), or run the other robot in a subsystem of its
own."""),
    Code("E089", "a critical task does not carry on into the next job", """
At a switch from one job to the next in a subsystem (nested applications
expanded), every critical task of the first job must carry on into the
second: it is what holds the robot still while the tasks change, so without
it the arm would be let go. Reported at the icon of the second job, with
notes at the task in the first job and its icon. Add the task to the second
job, with the same configuration."""),
    Code("E090", "a resource closed and opened again at a switch", """
At a switch from one job to the next, a task that holds a resource (its
module's 'resources:', for example a log file or a simulation) goes off and
another task of the same module, on the same files, comes on: the resource
would be closed and opened again (a log file started anew, its first job's
rows lost; a model loaded twice). Reported at the task of the second job,
with notes at the first job's task and the icon. Configure the task alike
in both jobs, so that it is one task that carries on and keeps its resource
open, or give the second one another file."""),
]

# Notes: what the user should see, not faults.
_CODES += [
    Code("N001", "a task split between jobs", """
A task of a job is named like a task of an earlier job of the same
subsystem but is configured otherwise (other modifier values, frequency or
connections), so it is a task of its own, named TASK@JOB in the program: in
dynamic mode both are created at start-up, and the state of one (a PID's
integral, say) is not carried into the other. That is what you want when
the jobs need different settings (the tour's 'home' moves with its own
duration); the note lists what differs. Give the task the same settings in
both jobs, or set them on the subsystem, to make it one task that carries
on. A critical task split this way is an error (E088)."""),
]

# Limits on what the checker reads and expands (issue 13).
_CODES += [
    Code("E120", "applications nested too deeply", """
An application used as an icon is expanded in place, and may itself use
applications: one chain of nested applications, the outer one included, is
at most 64 long. The message names the chain (abbreviated when long) and a
note shows each 'app:' icon on it, from the application where the limit is
passed down to the innermost. A chain that long is almost always generated
by mistake; use fewer levels, for example by listing the icons of an inner
application in the one that uses it. The limit belongs to the application
alone: it holds wherever the application is used."""),
    Code("E121", "application expands to too many steps", """
A nested application is expanded in place each time it is used, so its
steps are repeated: an application used twice inside one used twice runs
four times, and twenty such levels would make a program of a million
steps. An application, its nested applications expanded, has at most
100000 steps. The message names the chain of the largest nested
applications, and a note shows each 'app:' icon on it with the steps it
stands for. Use the nested applications fewer times, or split the work into
several programs."""),
    Code("E122", "symbolic link loop on the search path", """
A file named like a document (NAME.job.yaml, ...) or a search folder is a
symbolic link that leads back to itself, directly or through other links
(a -> b -> a), so there is nothing to read. The message names the link and
the help says how it is on the search path. Remove the link, or point it at
the document or folder meant ('ls -l' shows where each link points).
Linked folders inside a search folder are not entered, so a loop of them
is harmless and not reported."""),
    Code("E123", "folder on the search path cannot be read", """
A folder on the search path, or one of its subfolders, cannot be listed
(permission denied, say). A document in it would not be found, so a name
defined there would be reported unknown (E010), or one defined there and
elsewhere would not be seen as ambiguous (E011): Onika refuses to guess.
Make the folder readable and searchable (chmod a+rx FOLDER), take the
search folder that holds it off the search path (onika.yaml, ONIKA_PATH),
or rename the folder to start with '.': folders starting with '.', and
those named build, __pycache__ or node_modules, are not searched."""),
    Code("E124", "search path too large", """
The search path holds more than 100000 documents, or more than 1000000
files and folders in all: its folders are searched with all their
subfolders, so this is almost always a search folder too high up (the
home or the root folder), and the search stops there instead of taking
minutes. The message names the folder where it stopped. List the folders
that hold the documents, in onika.yaml ('search:') or ONIKA_PATH."""),
]

_CODES += [
    Code("E130", "module source outside its folder", """
A module is a folder: the sources listed under 'build: sources' lie inside
it, once links are resolved, so that a descriptor cannot make the build
compile (and print, when it fails) a file elsewhere without saying so:
'../../x.c', '/abs/x.c' and a link x.c -> /etc/passwd are refused. A source
that is meant to be elsewhere (code shared by several modules) is listed
under 'build: sources_outside' instead, relative to the descriptor's folder
or absolute, where a reader sees it. The modules of Onika's own library
(modules/) may use the library's shared code (modules/common) from
'sources'."""),
    Code("E131", "module source is not a regular file", """
A source listed under 'build: sources' or 'sources_outside' is a folder, a
FIFO, a socket or a device (or a link to one), not a C or C++ file. List
only source files."""),
    Code("E132", "module source listed twice", """
A module lists one file twice (as 'x.c' and './x.c', say, or through a
link): it would be compiled twice and define its functions twice. List
each source once."""),
    Code("E133", "application named like a build folder", """
onika build writes the program of application APP as DIR/APP, beside its
own folders DIR/include (the ports headers) and DIR/obj (the objects), so
an application cannot be named 'include' or 'obj' (in any case). Rename it
and its file."""),
    Code("E134", "unusable search folder", """
A folder on the search path cannot be used: an entry of 'search' in
onika.yaml or of ONIKA_PATH holds a NUL character, is too long for the file
system, or cannot be looked at (permission denied). Fix or remove the
entry. (A folder that does not exist is skipped; one that can be entered
but not listed is E123.)"""),
    Code("E140", "unusable output folder", """
The folder given to onika build -o (or onika run -o) cannot hold the build:
it is a file or a device (/dev/null), it cannot be created, or it cannot be
written (permission denied, a read-only or full file system). Give a
folder that can be created and written, such as build/APP.""", "build"),
    Code("E141", "output folder holds files onika did not write", """
onika build writes only into a folder of its own: a new or empty one, or
one it made before, where its manifest (.onika-build) lists every file it
wrote with the SHA-256 of its bytes. It refuses a folder that is not empty
and has no manifest (a module's folder, a project, a build of an older
onika), one that holds documents or C sources that it did not write, or a
file it would write that it did not write (or that was changed since, or
was replaced by a link). So a build never writes over a file that it did
not generate. Give -o a new or empty folder, or move the file away.""", "build"),
    # --- the robot model, read at check time (robot_model.py) --------------
    Code("E150", "robot model file cannot be read", """
A path modifier with 'format: urdf' (robot_mujoco's 'model') names a file
that onika check reads as the program will at start-up, and this one cannot
be read: it is not well-formed XML (the position is where lxml's parser gave
up), its root element is neither <robot> (a URDF) nor <mujoco> (an MJCF
model, which is only checked to be well-formed, as is a <robot> file not
named *.urdf: the program leaves both to MuJoCo's import), or yourdfpy
cannot read a value in it (a number that is not one). urdfdom and MuJoCo would refuse it
at start-up. Fix the file; the note shows the setting that names it."""),
    Code("E151", "joint names a link that does not exist", """
A joint's <parent link> or <child link> names a link the URDF does not
define (reported at the link name). urdfdom refuses such a file. Fix the
name, or add the <link>."""),
    Code("E152", "links and joints do not form a tree", """
A URDF describes a tree: one root link (the base), every other link the
child of exactly one joint, each name used once. Reported at the second
of two links or joints with one name, at a link that is the child of two
joints, at a second root link, or at a link on a loop of joints. urdfdom
refuses these. Connect every link to the base (a 'fixed' joint for a rigid
attachment) and give each element its own name."""),
    Code("E153", "no one chain to drive: a moving branch without a tip, or a tip that is not a link", """
robot_mujoco drives the moving joints of one chain, in order from the base
to the tip: its kinematic table (modules/common/onika_kin.h), from which
fk, dls_ik, gravity_comp and computed_torque build their models, holds one
chain. A URDF tree is cut to the chain from its root to the link named by
robot_mujoco's modifier 'tip'; without a tip, to its only chain: at a link
with several child joints, the one with moving joints below it (fixed
branches, such as a camera, a sensor frame or a gripper fixed to the
flange, need no tip). Everything off the chain hangs rigidly from it; its
moving joints (a hand's fingers) are held at their zero by the robot
interface, not driven, not part of NDOF. Reported at the second child joint
with moving joints below it when no tip is given (name the hand or the
flange as the tip), or at the <robot> element when the tip names no link.
The program refuses both at start-up. Two arms: two robots, or one MJCF
world with world_mujoco."""),
    Code("E154", "floating or planar joint", """
A joint is 'floating' (six degrees of freedom) or 'planar' (three).
robot_mujoco drives one-axis joints only (revolute, continuous, prismatic),
one torque per joint, and the program refuses the others at start-up.
Reported at the joint's type. Use 'fixed' for a base welded to the world,
or one-axis joints in series."""),
    Code("E155", "zero joint axis", """
A moving joint's <axis xyz> is the zero vector (or not finite): the joint
moves about no direction, and the program refuses it at start-up.
Reported at the axis value. Give a nonzero axis, such as xyz="0 0 1"."""),
    Code("E156", "joint limits missing or inverted", """
A revolute or prismatic joint has no <limit> (urdfdom refuses it; a joint
without a range is 'continuous'), its <limit> lacks effort or velocity
(urdfdom refuses it), or its lower limit is not below its upper limit
(the program refuses it at start-up: MuJoCo's import reads an empty range,
such as a <limit> without lower and upper, both 0, as no limit at all).
Reported at the joint, or at the limit. Give <limit lower upper effort
velocity> with lower < upper."""),
    Code("E157", "moving link without mass", """
A link moved by a joint (the child of a revolute, continuous or prismatic
joint) has no <inertial>, no <mass>, a mass that is not positive, or an
inertia MuJoCo 2.2 refuses for a moving body (a principal moment not
above mjMINVAL, or moments that break the triangle inequality A + B >= C).
The model-based modules divide by them too; the program refuses them at
start-up. Reported at the mass value or the <inertia>, or at the link.
Give the link an <inertial> with a positive mass and a real body's
inertia."""),
    Code("E158", "mesh file not found", """
A <mesh filename> of the URDF cannot be found where the program will look
for it (modules/common/onika_mj_load.h): a relative name relative to the
URDF's folder (subfolders as written, 'meshes/link0.stl'); 'file://PATH' at
PATH; 'package://PKG/REST' as DIR/PKG/REST for each folder DIR of
ROS_PACKAGE_PATH, then as REST in the URDF's folder and the one and two
folders above it (a ROS package's urdf/ and meshes/). The message lists
the places looked at. Put the mesh there, fix its name, or set
ROS_PACKAGE_PATH (when checking and when running)."""),
    Code("E159", "robot model without a moving joint", """
The URDF has no revolute, continuous or prismatic joint: there is nothing
for robot_mujoco to drive, and the program refuses it at start-up.
Reported at <robot>. Give the robot at least one moving joint."""),
    Code("E160", "length does not match the robot model", """
A list whose length is a count the robot model gives (NDOF, written by a
port 'from_model: joint_count', such as robot_mujoco's) has another number
of values: an object after a job (a 'joint_position' of 3 values for a
robot with 6 joints), or a modifier value set by a job or a subsystem.
onika check reads the model (the URDF named by the robot task's model
modifier, with the subsystem's 'set:' applied), so it knows the count; the
program would refuse the value at start-up or when the object arrives.
Reported at the value, with a note at the setting that names the model.
Also a robot with more joints than a variable of that length holds (32
elements, unless a port on it declares a larger 'capacity'), which the
program refuses at start-up: reported at the setting that names the model.
Give one value per joint, in the model's joint order (the message lists
them)."""),
    Code("E161", "from_model port without its model", """
A module descriptor's port says 'from_model: joint_count', but it is not a
scalar integer out-const, or the module does not have exactly one path
modifier with a 'format' (the model file the count comes from). Make the
port 'type: int32, mode: out-const' without a shape, and give one modifier
'type: path, format: urdf'. Likewise a modifier 'from_model: start_pose'
(joint positions, E162) must be 'type: double' with the shape of the joint
count, in a module with exactly one such model modifier."""),
    Code("E162", "start pose outside the joint limits", """
A modifier that holds the robot's start pose ('from_model: start_pose' in its
descriptor: robot_mujoco's q0) gives a joint a position outside that joint's
limits in the robot model (the URDF named by the same task's model
modifier). The program would refuse it at start-up (exit 4); onika check
says so first, naming each joint, its value and its limits. All zeros is
the model's own initial pose and is not judged. Give each joint a position
within its limits (onika robot URDF --q0 V,V,... judges a pose, and says
whether it is singular)."""),
    Code("E170", "a module routine is missing", """
The program could not be linked because a module's sources do not define one
of its routines (NAME_init, _on, _cycle, _off, _kill, _error, _clear) and its
descriptor does not list that routine under 'build: omit'. onika build finds
which one by reading the module's objects (nm), and names the module and the
routine. Define the routine in the module's source, or, if it has nothing to
do, list it under 'build: omit' (all but cycle), and the runtime's default
runs instead: init, on, off and kill succeed doing nothing, clear succeeds
(the task goes back to OFF) and error does not recover (the task stays
suspended).""", "build"),
    Code("E171", "cycle cannot be omitted", """
A module descriptor lists 'cycle' under 'build: omit'. Cycle is what a task
runs each period (or at each event, for an aperiodic module); a module
without one has nothing to do in a job. Define NAME_cycle (it may just return
ONK_OK); only init, on, off, kill, error and clear may be omitted."""),
    Code("E172", "a library module turns warnings as errors off", """
A module of Onika's own library (modules/) lists a flag under 'build: flags'
that turns warnings off or stops them being errors (-w, -Wno-error,
-Wno-error=...). The library's modules are built with -Wall -Wextra -Werror,
and -Werror is put after their flags. Fix the warning in the source instead.
A module of your own (outside modules/) may turn -Werror off: its flags come
after the defaults.""", "build"),
    Code("E180", "library entry cannot be fetched", """
An entry of onika.yaml's 'libraries' names something Onika will not fetch:
a URL that is not https://, ssh://, git:// or file:// (git's other
transports, such as ext::, can run programs), a revision that git would
read as an option or a range (a leading '-', '..', spaces), or a library
name given twice. Reported at the value. Give a git repository URL and a
branch, tag or commit, and each library once."""),
    Code("E181", "library not locked", """
onika.yaml lists a library, but onika.lock (beside it) does not lock it:
there is no onika.lock, it has no entry of that name, or its entry is for
another URL or revision than onika.yaml now asks for. check, build and run
never contact a site: they use the commit that onika.lock names. Run
'onika fetch', which retrieves the libraries into the cache and writes
onika.lock; commit onika.lock with the project, so that everyone builds
the same commits."""),
    Code("E182", "locked library not in the cache", """
onika.lock names a commit of the library that the cache (ONIKA_CACHE,
else $XDG_CACHE_HOME/onika/libraries, else ~/.cache/onika/libraries) does
not hold: a fresh machine, or a cleared cache. Run 'onika fetch': it
retrieves exactly the locked commits (it does not move them)."""),
    Code("E183", "cached library does not match its lock", """
The files of a library in the cache are not those that onika.lock
locked: their content hash (SHA-256 over the files' paths, kinds and
bytes, in sorted order of the paths) differs from the lock's. A file in
the cache was edited, added or removed, or the lock was edited. Onika
refuses to use it, naming both hashes. Run 'onika fetch', which checks the
locked commit out again and compares it with the lock; change a library
in its own repository, never in the cache. At 'onika fetch' this is
also the error for a locked commit whose files do not have the locked
hash (the lock, or the repository, was changed by hand)."""),
    Code("E184", "library revision moved upstream", """
'onika fetch' found that a library's revision (a branch, or a tag that
was moved) now names another commit than the one onika.lock locked. The
new commit is not taken without a word: the library stays at its locked
commit, and check, build and run go on using it. Read what changed, then
run 'onika fetch --update' to lock the new commits. (check, build and run
do not see this: they work offline, from the lock.) A commit given as the
revision never moves."""),
    Code("E185", "library cannot be fetched", """
'onika fetch' could not retrieve a library: git failed (the site cannot
be reached, the repository does not exist, access was refused: the
message gives git's words), the repository has no branch, tag or commit of
the revision's name, or the cache cannot be written. The lock keeps its
entry for the library. Check the URL with 'git ls-remote URL', and the
revision."""),
    Code("E186", "onika.lock cannot be read", """
onika.lock, beside onika.yaml, is not a lock that this Onika reads: it
does not start with 'kind: lock', its version is another, or an entry
lacks its name, url, revision, commit (40 hex digits) or content
('sha256:' and 64 hex digits). onika.lock is written by 'onika fetch':
remove it and run 'onika fetch' again."""),
]

CODES: dict[str, Code] = {c.code: c for c in _CODES}


def explain(code: str) -> str:
    c = CODES[code]
    return f"{c.code}: {c.title}\n{c.explanation.rstrip()}\n"
