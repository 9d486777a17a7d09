/*
 * onika.h - the contract between the Onika compiler, the Onika runtime
 * (libonika_rt.a, a small cyclic executive) and control modules.
 *
 * This is the only public header.  It lists:
 *   1. the constant tables the generated code must define (section "TABLES"),
 *   2. the module interface (section "MODULES"),
 *   3. the functions the generated code calls (section "ENTRY POINTS"),
 *   4. a step-by-step API used by the runtime's own tests (section "STEP API").
 *
 * Model (after Stewart, Gertz & Khosla's Chimera framework and the Onika HMI,
 * 1993, sections 3.3-3.5):
 *   - The compiler emits ONE `const onk_program` describing state variables,
 *     tasks, jobs and each subsystem's icon sequence (steps).  It is never
 *     written to ("constant model").
 *   - The runtime allocates all mutable data ("data") once at start-up, sized
 *     from those tables; nothing is allocated afterwards.
 *
 * Generated code must guard the contract:
 *
 *     #include "onika.h"
 *     #if ONK_ABI_VERSION != 4
 *     #error "this program needs Onika runtime ABI 3: rebuild it with the onika that matches this onika.h"
 *     #endif
 *     ...tables...
 *     const onk_program onk_generated_program = { .abi_version = ONK_ABI_VERSION, ... };
 *     int main(int argc, char **argv) { return onk_main(&onk_generated_program, argc, argv); }
 *
 * ---------------------------------------------------------------------------
 * STATE VARIABLE TABLE (seed 3.3)
 *   One global table per program: a byte buffer of `table_size` bytes laid
 *   out by the compiler (each variable at `offset`, reserving `capacity`
 *   elements, offset aligned to the element size).  It is protected by one
 *   pthread mutex.  Each task has its own local table (a buffer allocated at
 *   start-up, laid out by the runtime: one slot of `capacity` elements per
 *   port, 8-byte aligned).  Transfers between the two are complete sets made
 *   under the global lock, from flat copy lists (global offset, local offset,
 *   bytes) built at start-up:
 *
 *     when                       global -> local          local -> global
 *     before Init (creation)     in-const, in-both        -
 *     after a successful Init    -                        out-const, out-both
 *     before On                  in-var, in-both          -
 *     before every Cycle         in-var, in-both          -
 *     after every Cycle          -                        out-var, out-both
 *     after a successful Off     -                        out-var, out-both
 *
 *   Symbolic lengths (e.g. q[NDOF]): a variable with `len_var >= 0` has as
 *   element count the value of that integer const variable, read from the
 *   global table when a task using it is created (so the producer of NDOF
 *   must precede it in init order, which the compiler guarantees), and must
 *   be 1..capacity (otherwise the creation fails).  The byte counts of the
 *   copy lists are fixed at that moment.  A task that itself gives the
 *   length as an out-const (the robot interface gives NDOF and q[NDOF]) sees
 *   its ports sized by it with port_len = capacity during Init; their
 *   length is then the value its Init wrote (1..capacity, or the creation
 *   fails and Kill is called).
 *
 * TASK STATES AND ERRORS (seed 3.4)
 *   NOT_CREATED --Init ok--> CREATED --On--> ON --Off--> OFF --On--> ON ...
 *   Init error: Kill is called at once, the task stays NOT_CREATED, and
 *   the program stops: during start-up (before the first tick, e.g. a
 *   missing or malformed model file) with ONK_EXIT_STARTUP, before any
 *   transition is printed ("arm: start-up failed: task robot: init failed:
 *   ..."); during a static reconfiguration the job that needed it fails
 *   (ONK_EXIT_ERROR).  A task that cannot be created because a length
 *   disagrees (a symbolic length out of 1..capacity, a list given to a
 *   modifier of symbolic length that is not that length) is treated alike.
 *   Error from On/Cycle/Off: Error is called.  If Error returns ONK_OK the
 *   task is recovered and keeps its state (after a recovered Cycle error the
 *   out-vars are still copied out: Error may have put safe values there);
 *   otherwise it enters ERROR (not cycled, not turned Off) and a message
 *   goes to job control, which at the end of that tick applies the current
 *   job's `on_error` policy:
 *     ONK_ON_ERROR_FAIL  (default) the subsystem's job fails with that
 *                        message; the application shuts down with exit 1.
 *     ONK_ON_ERROR_CLEAR job control calls Clear at the start of every
 *                        following tick (standing in for the operator's
 *                        clear signal).  While Clear fails the task stays in
 *                        ERROR; when it passes the task returns to OFF and,
 *                        if the current job needs it, is turned On again in
 *                        that same tick.  The job timeout bounds the retries.
 *     ONK_ON_ERROR_WAIT  the operator decides: hold ticks (below) until the
 *                        operator's `clear` of the task passes (OPERATOR),
 *                        or a stop.  The message says the subsystem waits.
 *                        The job's timeout does not run while it waits
 *                        (the operator's reaction time is not the job's).
 *   Hold ticks (policies CLEAR and WAIT): while a task the current job needs is in
 *   ERROR, the job is incomplete (that task's outputs are stale), so each
 *   tick of the subsystem is run like a reconfiguration tick: only
 *   critical tasks cycle, they see onk_reconfiguring() true (the robot
 *   interface holds the arm still instead of acting on stale commands),
 *   and the post-condition is not judged (the timeout is).
 *   Kill is called on every created task (also one in ERROR) at shutdown.
 *   Errors during the final shutdown are printed, and do not change the
 *   exit code.
 *   Bad numbers: before a copy-out (after Cycle, after a recovered Error,
 *   after Off; and after Init for out-consts and out-both), every F32/F64
 *   element of the list is checked.  A NaN or an infinity is never copied
 *   to the global table (the whole list is withheld, so the table keeps the
 *   last complete, finite set): it is an error of the task, with the
 *   message "non-finite value tau[1] = nan (not copied to the table)"
 *   (the state variable, and the element for a vector).  After Cycle or
 *   Off, Error is called: if it recovers, the outputs are checked again
 *   and copied if they are now finite, otherwise the task is suspended;
 *   job control then applies the job's policy as for any error.  After
 *   Init it is an Init error (Kill, not created).
 *
 * SCHEDULING
 *   Each subsystem has one base tick (`tick_ns`).  A periodic task
 *   (`divisor` k >= 1) cycles on subsystem ticks n with n % k == 0 (phase 0).
 *   An aperiodic task (`divisor` == 0) cycles only when woken, at most once
 *   per tick, on the next tick of its subsystem after the event:
 *     ONK_EV_JOB_START   a job that includes the task starts (the task has
 *                        just been turned On, or stays On across a boundary);
 *     ONK_EV_VAR_CHANGE  the bytes of state variable `event_var` in the
 *                        global table differ from their value at the end of
 *                        the previous tick (checked after all copy-outs of a
 *                        tick).  Also woken at job start.
 *   Within a tick, tasks run in the program's `init_order` (producers first),
 *   each doing copy-in, Cycle, copy-out.  The tasks of one subsystem run on
 *   that subsystem's thread, one after the other (see THREADS).
 *
 * JOBS, STEPS, RECONFIGURATION (seed 3.5)
 *   A subsystem executes its steps (job + optional object) in order.  After
 *   every tick (except a static reconfiguration tick, see below, and ticks
 *   before the task writing the variable, post.writer, has cycled in this
 *   job) the current job's post-condition is evaluated on the global table, element `elem`
 *   converted to double; when it holds the subsystem moves to the next step
 *   (printed on stdout as
 *   "[t=1.234000 s, cycle 617] arm: move_to -> hold"; t and cycle are those
 *   of the tick where it held; the first line is "arm: start -> move_to",
 *   the last "arm: hold -> done").  After the last step the subsystem is
 *   done: its tasks are turned Off (reverse init order) and it stops
 *   ticking; Kill comes at application end.  The application ends when
 *   every subsystem that is not a service subsystem (onk_subsystem.service)
 *   is done; the service subsystems are then stopped where they are (no
 *   "-> done" line): their tasks are turned Off and Killed by the ordinary
 *   shutdown.  A job whose ticks so far, times tick_ns, exceed its
 *   `timeout_s` is an error (exit 3), checked when its post-condition does
 *   not hold (for a service job that never ends: a watchdog).
 *   A post-condition may read a variable written by another subsystem; its
 *   `writer`, if any, is a task of the job (same subsystem).
 *   Objects: before the tasks of a step are turned On, the step's object
 *   values are written into the modifier slots listed in the job's `sinks`.
 *   A sink task that stays On across the boundary is turned Off and On again
 *   so that its On routine sees the new object.
 *   Modes (chosen with --mode, default `default_mode`):
 *     dynamic  every task of every job of a subsystem is created at start-up
 *              (in init order).  At a boundary (end of tick n) tasks not
 *              needed are turned Off (reverse init order), objects are
 *              delivered, needed tasks are turned On (init order); the new job
 *              cycles at tick n+1: no cycle is lost.
 *     static   only the current job's tasks exist.  A boundary at the end of
 *              tick n raises the global reconfiguring flag.  Tick n+1 is the
 *              reconfiguration tick: tasks not needed are turned Off and
 *              Killed (reverse init order), objects delivered, new tasks
 *              Initialized and turned On (init order); then only tasks with
 *              `critical` set are cycled, and see onk_reconfiguring() true (so
 *              they can hold a locally stable state).  The flag is cleared at
 *              the end of tick n+1; the new job cycles fully from tick n+2.
 *   The reconfiguring flag is global: nonzero while any subsystem is in a
 *   reconfiguration tick.  Other subsystems keep cycling normally (their
 *   tasks see the flag too).
 *
 * CLOCKS
 *   Tick n of a subsystem is at time n * tick_ns.
 *   simulated (default): as fast as possible, in lockstep simulated time.
 *            The plant is assumed to advance by one base tick period per
 *            tick, so time is n * tick_ns.  At each instant t (the earliest
 *            next tick over all running subsystems) every subsystem due at t
 *            runs its tick, concurrently on its own thread; all of them meet
 *            at a barrier before time advances.  So no subsystem ever runs
 *            ahead of another in simulated time, and transitions happen at
 *            the same simulated times as with a sequential executive.  With
 *            one subsystem the run is deterministic, as before.
 *   --realtime: each subsystem's thread sleeps on its own, with
 *            clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), until
 *            t0 + n * tick_ns (t0: one common origin taken when the threads
 *            are released; a sleep is cut in slices of at most 20 ms so that
 *            a stop request is seen).  Per subsystem, lateness (wake-up time
 *            minus scheduled time) is recorded in a fixed histogram (1 us
 *            bins up to ONK_HIST_BINS us, plus overflow); an overrun is a
 *            tick whose work ended after that subsystem's next tick's
 *            scheduled time (that tick then runs at once; no tick is
 *            skipped).  Mean, max and p99 lateness and the overrun count of
 *            all subsystems merged are printed at exit ("onika: realtime: N
 *            ticks, ..."), then, with several subsystems, one such line per
 *            subsystem ("onika: realtime: subsystem arm: ...").  A task
 *            whose Cycle takes longer than its period (tick_ns * divisor)
 *            overruns: the first time it is printed ("arm: task fault:
 *            overrun: its Cycle took 6.002 ms, longer than its period
 *            2.000 ms"), and at exit each such task's count and longest
 *            Cycle ("onika: realtime: task fault: 5 overruns (...),
 *            longest Cycle 6.004 ms").  With the simulated clock an
 *            overrun only costs (wall-clock) time: nothing is counted or
 *            reported, and the run's results are unchanged.  Reported
 *            times (transitions, log, timeouts) are scheduled times; the
 *            final "at t=" is the last tick of a non-service subsystem.
 *   Data crossing subsystems (a variable that a task of one subsystem
 *   writes and a task, post-condition or event of another reads):
 *     simulated clock: at instant t every subsystem reads what the others
 *            wrote at instants before t, that is, their values at the end
 *            of the previous instant (one instant of latency, always).  The
 *            runtime keeps a second table of those values, copied at the
 *            barrier that ends each instant; a var input of another
 *            subsystem is copied in from it.  So a run with several
 *            subsystems is deterministic: the same log, byte for byte,
 *            every run.  Consts are read at creation, as written.
 *     real time: a subsystem sees the writer's latest complete copy-out;
 *            when their ticks overlap it may be from before or after the
 *            writer's tick: at most one tick of latency, not deterministic.
 *   Within a subsystem the init-order rule above stays exact.
 *
 * RUN LOG (--log, and the logger module through onk_log_open_inputs)
 *   One format, written by one piece of code (src/onk_log.c) on a thread of
 *   its own: the control thread copies a row's bytes into a ring and never
 *   formats, writes or allocates.
 *   FILE.csv       a header row, then one row per logged instant (real
 *                  time: per tick of any subsystem, in the order the ticks
 *                  ended): time (s, %.6f), cycle (the instant's number;
 *                  real time: the ticks of any subsystem before it), the
 *                  job each subsystem ran (job[arm]; "done" when done),
 *                  then a column per element of each logged variable:
 *                  "q[shoulder_pan]" where its robot interface named the
 *                  joints (onk_name_elements), else "q[0]", "n" for a
 *                  scalar; bool and integers as integers, f64 %.15g, f32
 *                  %.9g.  Constants (variables only out-const ports write)
 *                  are never columns.  A row shows the values at the end of
 *                  its instant, after the post-conditions were judged: the
 *                  tick whose flag ended a job shows the flag, and the job
 *                  that ran, before the switch to the next one.
 *   FILE.csv.json  the metadata: each column's variable, element, type and
 *                  unit; the constants' values, once; every task's
 *                  modifiers at start-up; the application, its source
 *                  documents with their SHA-256, the mode, the clock, each
 *                  subsystem's base tick and steps; every job transition
 *                  and every message (errors, recoveries, overruns) with
 *                  its time and cycle; the row count, rows dropped, a write
 *                  error and the row it began at; how the run ended; and
 *                  "complete".  Rewritten whole (aside, then renamed) when
 *                  notes arrive and at the end, so it parses at any moment.
 *   --log-every N logs every Nth instant, and every instant in which a job
 *   ended.  Simulated clock: a full ring makes the producer wait (no row is
 *   lost).  Real time: a full ring drops the row, counted in the metadata
 *   ("dropped_rows"), and the log is then not complete.  Rows are whole
 *   after an orderly shutdown, a signal and a watchdog trip (which writes
 *   out what the ring holds): the CSV is written in write(2) calls of
 *   whole rows.  A write that fails (a full disk) is said at once on
 *   stderr by the program, which then stops in order with exit 7
 *   (ONK_EXIT_LOG); the file is cut back to its last whole row, and the
 *   metadata says "complete": false, the error and the row the log is
 *   incomplete from (two files FILE.csv.json.tmp.0/1 keep the space for
 *   it, removed at the end).  A logger task's log that fails is an error
 *   of that task.  The log must be a regular file or a terminal, opened
 *   without blocking; --log-special allows a FIFO or a device.  After SIGKILL, which no program can answer, the last row
 *   may be cut (the kernel may end a write between two pages); the
 *   metadata file still parses.

 * THREADS
 *   One pthread per subsystem, created by onk_rt_start after every task of
 *   start-up has been created (and the first jobs' tasks turned On) on the
 *   calling thread, in the program's init_order, which is global across
 *   subsystems (a task giving a const that a task of another subsystem
 *   reads comes first).  A subsystem's thread runs its job sequence: its
 *   ticks, job control, reconfigurations, post-conditions; its tasks are
 *   never called from two threads at once.  Shutdown (Off then Kill in
 *   reverse init order) runs on the calling thread after every subsystem
 *   thread has stopped and been joined.
 *   With one subsystem and the simulated clock, the ticks run on the
 *   thread that calls onk_rt_step or onk_rt_run (the subsystem's thread
 *   stays idle): an instant is that subsystem's tick, so there is nothing
 *   to hand over or wait for.
 *   Shared data: the global state variable table, under its one mutex.
 *   (With one subsystem only one thread at a time ever touches the table,
 *   start-up, ticks and shutdown one after the other, so the mutex is not
 *   taken; each transfer is still one complete set.)
 *   Every transfer (a task's copy-in or copy-out list, the log snapshot, a
 *   post-condition or event check) is one complete set under the lock,
 *   taken once per copy list, never per variable, so no read can see a
 *   half-written set.  No allocation after start-up.
 *   Module routines: Cycle, On, Off, Error and Clear of tasks of different
 *   subsystems may run at the same time; Init and Kill never run
 *   concurrently with another Init or Kill (a runtime mutex serializes them:
 *   static-mode reconfigurations of two subsystems may coincide).  A module
 *   with global state beyond its ctx->state must protect it in Cycle.
 *   The reconfiguring flag is an atomic int (global: any subsystem's
 *   reconfiguration tick raises it for every task).
 *   Messages: every line (transition, error) is written with one stdio
 *   call, so lines printed by different threads never interleave within a
 *   line; their order between subsystems at one instant is not fixed.
 *   Transition lines are not flushed inside the tick: the watchdog thread
 *   flushes stdout within its 10 ms poll, and it is flushed at the end of
 *   every onk_rt_step and onk_rt_run, at the end of the instant that
 *   printed when the watchdog is off, before any line on stderr (both
 *   streams sent to one file keep their order), at shutdown (also after a
 *   signal) and on a watchdog trip.
 *   Signals: the only global variable of the runtime is the lock-free
 *   atomic int that the SIGINT/SIGTERM handler installed by onk_main sets
 *   (on whichever thread receives the signal); the handler does nothing
 *   else (async-signal-safe).  onk_main installs it, and unblocks both
 *   signals, before anything else (before the options are read), so a
 *   signal at any later point ends in the orderly shutdown; one that
 *   arrives before main (while the dynamic loader runs) has its default
 *   effect, when nothing exists yet.  A signal during start-up is seen
 *   before the first tick (the tasks created so far are turned On, Off and
 *   Killed); one during a tick or a reconfiguration, at the end of that
 *   lockstep instant (real time: of that subsystem's tick), so a
 *   reconfiguration is never cut in half and the log's last row is the
 *   last finished instant.  Simulated: checked after
 *   every instant.  Real time: every thread checks it before and after each
 *   tick and when its sleep is interrupted, and the calling thread waits on
 *   a semaphore that a signal interrupts; the first to see it asks every
 *   thread to stop.  Then the orderly shutdown runs: exit 130 or 143.
 *   The first error or timeout stops the application the same way; in one
 *   simulated instant, the lowest-index subsystem's code wins.
 *
 *   Fatal ends (onk_main): SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT in a
 *   module print, with async-signal-safe calls only, which task and routine
 *   was running (the watchdog's marks, below), at which time and cycle; the
 *   run log's thread writes out the rows it holds, whole; then the signal is
 *   raised again with its default action (standard status, core dump).
 *   exit() called by a module while the application runs is said so and
 *   ends the program with ONK_EXIT_ERROR.  SIGHUP, SIGQUIT, SIGUSR1 and
 *   SIGUSR2 end in the orderly shutdown, as SIGTERM does (exit 128 + sig).
 *
 * WATCHDOG
 *   A monitor thread, started by onk_rt_start before the first Init (and
 *   stopped after the last Kill), checks every 10 ms how long each task has
 *   been in its current routine (Init, On, Cycle, Off, Kill, Error, Clear;
 *   wall-clock time, in both clock modes).  The routine's caller only
 *   stores the number of the entry (a relaxed atomic store on entry and on
 *   return, no clock call); the monitor times how long it sees the same
 *   entry with its own clock, from the poll that first saw it (so the time
 *   is at most one poll short, and a routine is never tripped before its
 *   limit).  Limits: --watchdog SECONDS for
 *   every routine; by default max(1 s, 100 task periods), and 30 s for
 *   Init and Kill (loading a model); --watchdog 0 turns it off.  Past the
 *   limit it prints "onika: watchdog: task fault (subsystem arm) has been
 *   in its Cycle routine for 1.007 s (limit 1.000 s): it does not return",
 *   asks the other subsystem threads to stop, flushes the CSV log (whole
 *   rows only: every row is written under the log lock, which it then
 *   keeps), prints "onika: APP: stopped by the watchdog: task fault hangs
 *   in Cycle; no Off or Kill after a hang, log flushed (exit 6)" and ends
 *   the process at once with _exit(ONK_EXIT_WATCHDOG).  What is not done,
 *   and why: the hung thread can be neither joined nor safely cancelled
 *   (it is inside module code, maybe holding a module's lock), and any
 *   other routine called now (Off or Kill of another task) could run
 *   concurrently with it should it return, so no module routine is called
 *   after a trip: no Off, no Kill, no --stats or --report; the operating
 *   system reclaims memory and files.  A robot interface must therefore
 *   not rely on Off or Kill for safety against a hang (real hardware
 *   needs its own watchdog or brake).
 *
 * COMMAND LINE (parsed by onk_main)
 *   --duration SECONDS    stop after this much (simulated or real) time:
 *                         only ticks scheduled at t < SECONDS run;
 *                         stopping before every non-service subsystem is
 *                         done -> exit 5 (the message lists those)
 *   --realtime            real-time clock (default: simulated)
 *   --mode static|dynamic reconfiguration mode (default from the table)
 *   --log FILE.csv        the run log (see RUN LOG): FILE.csv and
 *                         FILE.csv.json
 *   --log-vars a,b,c      variables to log (default: every variable that is
 *                         not a constant), in this order
 *   --log-every N         a row every Nth instant (and every instant that
 *                         ended a job); default 1
 *   --log-special         the log may be a FIFO, a device or a socket (it is
 *                         opened without blocking, written by the log's
 *                         thread, and has no metadata file); without it
 *                         anything but a regular file or a terminal is
 *                         refused at start-up (exit 4)
 *   Options take their value as "--opt VALUE" or "--opt=VALUE"; an option
 *   may be shortened to a prefix that names one option (getopt_long).
 *   --set TASK.MOD=V[,V]  override a task modifier before start-up; checked
 *                         against the table (name, element count, min/max,
 *                         integer/bool kind); one value is copied to every
 *                         element; a string modifier takes the text as is;
 *                         any error -> exit 2 before any task is
 *                         initialized (a value count that disagrees with a
 *                         symbolic length is found at creation or right
 *                         after start-up: exit 4).
 *                         May be repeated.
 *   --watchdog SECONDS    the watchdog's limit for every routine (see
 *                         WATCHDOG); 0: off
 *   --trace               print every Init, On, Off, Kill, Error and Clear
 *                         call ("onika: trace: task robot: Off") on err
 *   --serve [ADDRESS]     the operator's endpoint (OPERATOR; protocol in
 *                         docs/operator-protocol.md): JSON-RPC 2.0, one
 *                         message per line.  Default: a Unix socket
 *                         $XDG_RUNTIME_DIR/onika-APP-PID.sock, else
 *                         PROGRAM.sock next to the program, mode 0600;
 *                         "tcp:127.0.0.1:PORT"; a non-loopback address needs
 *                         --serve-token FILE.  Its address is printed at
 *                         start ("onika: serving on ...").  A socket that
 *                         exists or cannot be made: exit 4
 *   --render DIR          frames of the robot, rendered offscreen by the robot
 *                         interfaces (onk_render_request), --render-rate HZ
 *                         of the program's time (default 30);
 *                         --render-at-transitions: a still as each job
 *                         begins.  A folder that cannot be made: exit 4
 *   --replay-operator FILE.csv.json   (simulated clock) apply the operator
 *                         actions recorded in a run's metadata at the same
 *                         ticks: the log is the recorded run's, byte for byte
 *
 * START-UP CHECKS (exit ONK_EXIT_STARTUP = 4, before any transition)
 *   invalid tables; out of memory; a log file that cannot be opened
 *   ("onika: cannot open log file X: ..."); an Init that fails during
 *   start-up creation (a missing model: "task robot: init failed: model
 *   file 'X' (modifier model): No such file or directory"); a length that
 *   disagrees at creation; and, right after creation, in both modes:
 *   every step's object, and every list given to a modifier of symbolic
 *   length (--set, defaults), against the lengths now known (a 6-joint
 *   URDF where the application's joint_position objects have 3 values:
 *   "arm: start-up failed: step 1 (job move_to): object joint_position at
 *   tour.app.yaml:10 has 3 values, but traj.goal has NDOF=6 elements").
 *   --stats               at the end, print each subsystem's ticks and each
 *                         task's Cycle count ("onika: stats: task pid: 812
 *                         cycles") on stdout
 *   --report a,b,c        at the end, print the final value of each of
 *                         these state variables ("onika: final q_err =
 *                         0.000223"); an unknown name is a usage error
 *   --help                usage, exit 0
 *
 * EXIT CODES: see ONK_EXIT_* below.
 */
#ifndef ONIKA_H
#define ONIKA_H

#include <stdint.h>
#include <stdio.h>

/* The reconfiguring flag is an atomic int, read by modules in C or C++. */
#ifdef __cplusplus
#include <atomic>
typedef std::atomic<int> onk_atomic_int;
typedef std::atomic<uint64_t> onk_atomic_u64;
#define ONK_ATOMIC_LOAD(p) ((p)->load())
#else
#include <stdatomic.h>
typedef atomic_int onk_atomic_int;
typedef _Atomic uint64_t onk_atomic_u64;
#define ONK_ATOMIC_LOAD(p) atomic_load(p)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Version of this contract.  Bump on any change to the tables or the module
 * interface.  Generated code checks it with #error and also stores it in
 * onk_program.abi_version, which onk_main checks at run time. */
#define ONK_ABI_VERSION 4   /* 2: 2 KiB task messages; units on variables and
                                  modifiers; the program's source documents;
                                  onk_ctx.rt (module services).
                                  3: live modifiers, on_error WAIT, the
                                  operator's commands (OPERATOR).
                                  4: compound post-conditions (onk_post_op) */

/* ===================================================================== */
/* EXIT CODES (returned by onk_main)                                      */
/* ===================================================================== */
#define ONK_EXIT_DONE      0   /* every non-service subsystem completed its
                                  steps                                       */
#define ONK_EXIT_ERROR     1   /* task error (init failure, unrecovered error
                                  under policy FAIL) -> the job failed        */
#define ONK_EXIT_USAGE     2   /* bad command line (incl. --set errors)        */
#define ONK_EXIT_TIMEOUT   3   /* a job exceeded its timeout_s                 */
#define ONK_EXIT_STARTUP   4   /* start-up error, before the first tick:
                                  invalid table, ABI mismatch, out of memory,
                                  cannot open the log, a task whose Init
                                  fails at start-up (e.g. a missing or
                                  malformed model file), a length (NDOF) that
                                  disagrees with an object or a modifier     */
#define ONK_EXIT_DURATION  5   /* --duration elapsed before completion         */
#define ONK_EXIT_WATCHDOG  6   /* a routine did not return within its limit
                                  (see WATCHDOG): the program ended at once  */
#define ONK_EXIT_LOG       7   /* the run log could not be written (a full
                                  disk): reported when it happened, then the
                                  orderly shutdown; its rows stay whole      */
#define ONK_EXIT_SIGINT  130   /* stopped by SIGINT (orderly shutdown)         */
#define ONK_EXIT_SIGTERM 143   /* stopped by SIGTERM (orderly shutdown)        */

/* Return values of module routines. */
#define ONK_OK   0
#define ONK_ERR (-1)

/* Returned by onk_rt_start / onk_rt_step while the application runs. */
#define ONK_RUNNING (-1)

/* Fixed sizes (no allocation while running). */
#define ONK_ERRMSG_MAX 2048    /* bytes of a task's error message, incl. NUL:
                                  room for two paths of 512 bytes and text   */
#define ONK_HIST_BINS 10000    /* real-time lateness histogram: 1 us bins       */

/* ===================================================================== */
/* TABLES (generated code defines these, all const)                       */
/* ===================================================================== */

/* Element type of a state variable. */
typedef enum {
    ONK_BOOL = 0,   /* uint8_t, 0 or 1 */
    ONK_I32  = 1,   /* int32_t */
    ONK_I64  = 2,   /* int64_t */
    ONK_F32  = 3,   /* float   */
    ONK_F64  = 4,   /* double  */
    ONK_U32  = 5    /* uint32_t */
} onk_type;

/* One state variable of the global table. */
typedef struct {
    const char *name;     /* unique name, e.g. "q" (used by --log-vars)       */
    onk_type type;        /* element type                                     */
    uint32_t offset;      /* bytes from the start of the global table; a
                             multiple of the element size                     */
    uint32_t capacity;    /* elements reserved at offset (max count), >= 1    */
    uint32_t count;       /* fixed element count (1..capacity); ignored when
                             len_var >= 0                                     */
    int32_t len_var;      /* -1, or index of an integer (I32/I64/U32)
                             variable of count 1 whose value gives the count
                             (symbolic length like NDOF), read when a user
                             is created                                      */
    const void *init;     /* NULL (zeros) or `capacity` elements of `type`:
                             initial contents of the global table            */
    const char *unit;     /* unit of the values, for people ("rad", "N*m"):
                             NULL or "" when none (run log metadata)         */
} onk_var;

/* Port direction, as declared by the module (seed 4.3.2). */
typedef enum {
    ONK_IN_CONST = 0, ONK_OUT_CONST = 1,
    ONK_IN_VAR   = 2, ONK_OUT_VAR   = 3,
    ONK_IN_BOTH  = 4, ONK_OUT_BOTH  = 5
} onk_dir;

/* One port of a task, bound to a state variable.  A task's ports are listed
 * in the order the module declares them: the module accesses port i as
 * ctx->port[i]. */
typedef struct {
    uint32_t var;         /* index into onk_program.vars                     */
    onk_dir dir;          /* transfer direction and frequency                */
} onk_port;

/* Kind of a modifier value.  Numeric kinds are stored as doubles. */
typedef enum {
    ONK_MOD_REAL   = 0,   /* any double in [min, max]                         */
    ONK_MOD_INT    = 1,   /* integral double in [min, max]                    */
    ONK_MOD_BOOL   = 2,   /* 0 or 1 ("true"/"false" accepted by --set)        */
    ONK_MOD_STRING = 3,   /* a string: onk_mod_str()                          */
    ONK_MOD_PATH   = 4    /* a file name: onk_mod_str().  A relative default
                             (str_dflt) is relative to the executable's folder
                             (resolved at start-up); a --set value is used as
                             given, so it is relative to the current folder  */
} onk_mod_kind;

/* One modifier slot of a task (seed 4.3.1: values in the parameter file,
 * changeable by the user).  A module reads numeric slot i as
 * onk_mod(ctx, i, j) for j < ctx->mod_len[i], string slot i as
 * onk_mod_str(ctx, i).
 * Lengths: with len_var = -1 the slot has exactly `count` elements; with a
 * symbolic length (len_var >= 0, e.g. kp[NDOF]) `count` is the capacity and
 * the length is read from that variable when the task is created (like
 * ports).  A value list given by --set or an object has either 1 element
 * (copied to every element) or exactly the slot's length.
 * A task's modifier values change only while it is not ON (--set before
 * start-up, an object between the Off and the On of the task that needs it,
 * the operator's `set`, kept for the next On), so a module may read them
 * once in On; except a live one (`live`), which the operator's `set` may
 * change at a tick boundary while the task is ON: read it in every Cycle. */
typedef struct {
    const char *name;     /* e.g. "kp" (used by --set TASK.kp=...)            */
    onk_mod_kind kind;
    uint32_t count;       /* elements (capacity if len_var >= 0), >= 1;
                             1 for ONK_MOD_STRING                             */
    int32_t len_var;      /* -1, or scalar integer variable giving the length */
    const double *dflt;   /* default values (NULL: zeros)                     */
    uint32_t n_dflt;      /* values in dflt: 1 (every element gets it), or
                             `count` (0 also means `count`); with a symbolic
                             length, 1..count values, which must equal the
                             length when the task is created                 */
    const char *str_dflt; /* ONK_MOD_STRING: default (NULL: "")               */
    double min, max;      /* inclusive range for every element (numeric)      */
    const char *unit;     /* unit, for people; NULL or "" when none           */
    uint8_t live;         /* 1: the module reads it in every Cycle, so the
                             operator's `set` may change it while the task
                             is ON (at a tick boundary, see OPERATOR); 0:
                             it changes only while the task is not ON      */
} onk_modifier;

/* Module routine: returns ONK_OK or ONK_ERR (after onk_fail()).
 *   init   allocate state (ctx->state), read in-consts, write out-consts
 *   on     put the task in a known state; may read inputs and modifiers
 *   cycle  one period (periodic) or one event (aperiodic)
 *   off    place final values on output ports
 *   kill   free what init allocated (return value only reported)
 *   error  after an error in on/cycle/off: ONK_OK = recovered, else not
 *   clear  check the problem is fixed: ONK_OK = back to OFF, else stays ERROR
 * A NULL routine is the runtime's default: init, on, off and kill do
 * nothing and return ONK_OK (init leaves ctx->state NULL), clear returns
 * ONK_OK (the task goes back to OFF), error returns ONK_ERR (not recovered:
 * the task stays suspended), and cycle does nothing.  A module leaves a
 * routine out by listing it under its descriptor's `build: omit` (all but
 * cycle); the generated table then holds NULL for it. */
struct onk_ctx;
typedef int (*onk_fn)(struct onk_ctx *ctx);

/* The seven routines of a module NAME (seed 3.4).  Generated code emits one
 * `const onk_module` per module, most easily with ONK_MODULE_TABLE(NAME). */
typedef struct {
    const char *name;     /* module name, e.g. "pid"                         */
    onk_fn init, on, cycle, off, kill, error, clear;
} onk_module;

/* The seven routines of module NAME are linked under Onika's own names,
 * onkm_NAME_init ... onkm_NAME_clear, so that no module name can take a C
 * library's or MuJoCo's symbol (a module `sem` defining sem_init, `mju`
 * defining mju_error).  A module's source still writes NAME_init: its
 * generated NAME.ports.h #defines NAME_init as onkm_NAME_init, and so on.
 * (A module whose name begins a function it calls, sem_init for a module
 * `sem`, must #undef that name after including its ports.h.) */
#define ONK_ROUTINE(NAME, R) onkm_##NAME##_##R
/* Declares the seven routines of module NAME (onkm_NAME_init ... onkm_NAME_clear). */
#define ONK_MODULE_DECLARE(NAME)                                              \
    int onkm_##NAME##_init(struct onk_ctx *ctx);  int onkm_##NAME##_on(struct onk_ctx *ctx); \
    int onkm_##NAME##_cycle(struct onk_ctx *ctx); int onkm_##NAME##_off(struct onk_ctx *ctx);\
    int onkm_##NAME##_kill(struct onk_ctx *ctx);  int onkm_##NAME##_error(struct onk_ctx *ctx);\
    int onkm_##NAME##_clear(struct onk_ctx *ctx)
/* Initializer for the module table:  const onk_module m = ONK_MODULE_TABLE(pid); */
#define ONK_MODULE_TABLE(NAME)                                                \
    { #NAME, onkm_##NAME##_init, onkm_##NAME##_on, onkm_##NAME##_cycle, onkm_##NAME##_off, \
      onkm_##NAME##_kill, onkm_##NAME##_error, onkm_##NAME##_clear }

/* Aperiodic wake-up event (used when divisor == 0). */
typedef enum {
    ONK_EV_JOB_START  = 0, /* at the start of each job that includes it      */
    ONK_EV_VAR_CHANGE = 1  /* when event_var changed (and at job start)       */
} onk_event;

/* One task: a module instance. */
typedef struct {
    const char *name;              /* unique task name, e.g. "pid"             */
    const onk_module *module;      /* the module's routines                    */
    uint32_t subsystem;            /* index into onk_program.subsystems         */
    const onk_port *ports;         /* [n_ports], module's declaration order    */
    uint32_t n_ports;
    const onk_modifier *modifiers; /* [n_modifiers], module's order            */
    uint32_t n_modifiers;
    uint32_t divisor;              /* >= 1: periodic, every `divisor` base
                                      ticks (phase 0); 0: aperiodic            */
    onk_event event;               /* aperiodic only: wake-up event            */
    int32_t event_var;             /* ONK_EV_VAR_CHANGE: variable index, else -1 */
    uint8_t critical;              /* 1: cycled during a reconfiguration      */
} onk_task;

/* Post-condition operators: holds when `var[elem] OP value`. */
typedef enum {
    ONK_OP_TRUE = 0,   /* var[elem] != 0 (bool true); value ignored */
    ONK_OP_EQ, ONK_OP_NE, ONK_OP_LT, ONK_OP_LE, ONK_OP_GT, ONK_OP_GE
} onk_op;

typedef struct {
    int32_t var;       /* variable index; -1: never holds (job runs until
                          timeout, --duration or a signal)                    */
    int32_t writer;    /* task that writes var, or -1.  The condition is not
                          judged before that task has cycled in the current
                          job: a value left from the previous job (a done
                          flag, a slow task's output) never ends a job      */
    uint32_t elem;     /* element index (0 for scalars)                       */
    onk_op op;
    double value;      /* constant compared with (element converted to double) */
} onk_postcond;

/* A compound post-condition ('until: traj_done and q_err < 0.005') is a
 * postfix program over terms: TERM pushes whether post_terms[term] holds;
 * AND and OR pop two and push one; NOT negates the top. It is judged only
 * once every term's writer has cycled in the job (as a single condition
 * is), so a value left by the previous job is never read. At most
 * ONK_POST_MAX_OPS steps (the compiler bounds it, onk_validate checks it). */
typedef enum { ONK_POST_TERM = 0, ONK_POST_AND, ONK_POST_OR, ONK_POST_NOT } onk_post_kind;

typedef struct {
    onk_post_kind kind;
    uint32_t term;     /* TERM: index into the job's post_terms */
} onk_post_op;

#define ONK_POST_MAX_OPS 64

/* Where a step's object goes: modifier slot `modifier` of task `task`. */
typedef struct {
    uint32_t task;     /* index into onk_program.tasks (must be in the job)   */
    uint32_t modifier; /* index into that task's modifiers; its count must
                          equal the object's count                           */
} onk_sink;

/* Job control policy for a task suspended after an unrecovered error (see
 * TASK STATES AND ERRORS): FAIL ends the job (exit 1); CLEAR calls Clear
 * at every tick; WAIT holds (only critical tasks cycle, as in CLEAR's hold
 * ticks) until the operator's `clear` (OPERATOR) passes, or a stop. */
typedef enum { ONK_ON_ERROR_FAIL = 0, ONK_ON_ERROR_CLEAR = 1, ONK_ON_ERROR_WAIT = 2 } onk_on_error;

/* A job: the configuration of tasks of one subsystem. */
typedef struct {
    const char *name;          /* e.g. "move_to"                              */
    const uint32_t *tasks;     /* [n_tasks] task indices (any order)          */
    uint32_t n_tasks;
    onk_postcond post;         /* when the job is complete                    */
    double timeout_s;          /* seconds; 0: no timeout                      */
    const onk_sink *sinks;     /* [n_sinks] where the step's object goes      */
    uint32_t n_sinks;
    onk_on_error on_error;     /* job control policy for task errors          */
    const onk_postcond *post_terms;  /* [n_post_terms]: a compound post-condition's
                                        terms; n_post_ops == 0: `post` alone   */
    uint32_t n_post_terms;
    const onk_post_op *post_ops;     /* [n_post_ops] its postfix program      */
    uint32_t n_post_ops;
} onk_job;

/* An object value (seed 4.4.1): modifier values given to a job. */
typedef struct {
    const char *name;          /* e.g. "home" (for messages)                  */
    const double *values;      /* [count]                                     */
    uint32_t count;
} onk_object;

/* One icon of a subsystem's sequence: a job and its optional object. */
typedef struct {
    uint32_t job;              /* index into the subsystem's jobs             */
    int32_t object;            /* index into onk_program.objects, or -1       */
} onk_step;

typedef struct {
    const char *name;          /* e.g. "arm"                                  */
    uint64_t tick_ns;          /* base tick period, ns, > 0 (chosen by compiler) */
    const onk_job *jobs;       /* [n_jobs]                                    */
    uint32_t n_jobs;
    const onk_step *steps;     /* [n_steps] >= 1, executed in order           */
    uint32_t n_steps;
    uint8_t service;           /* 0 (default): the application ends when every
                                  such subsystem is done.  1: a service
                                  subsystem (e.g. the task that owns and steps
                                  a shared world): it runs until the others
                                  are done, then is stopped (its tasks are
                                  turned Off and Killed in the ordinary
                                  shutdown).  Its job may have post.var = -1
                                  (never holds); its timeout_s still applies,
                                  as a watchdog (0: none).  At least one
                                  subsystem must not be a service (table
                                  validation).                               */
} onk_subsystem;

typedef enum { ONK_MODE_STATIC = 0, ONK_MODE_DYNAMIC = 1 } onk_mode;

/* A document the program was generated from (run log metadata). */
typedef struct {
    const char *path;     /* as the compiler names it, relative to the
                             application's folder where it can be           */
    const char *sha256;   /* hex digest of the file's bytes                  */
} onk_source;

/* The whole generated program. */
typedef struct {
    uint32_t abi_version;              /* = ONK_ABI_VERSION                  */
    const char *name;                  /* application name (messages)        */
    const onk_var *vars;               /* [n_vars]                           */
    uint32_t n_vars;
    uint32_t table_size;               /* bytes of the global table          */
    const onk_task *tasks;             /* [n_tasks]                          */
    uint32_t n_tasks;
    const uint32_t *init_order;        /* [n_tasks] permutation of task indices:
                                          creation and cycle order; shutdown
                                          runs it in reverse                 */
    const onk_subsystem *subsystems;   /* [n_subsystems] >= 1                */
    uint32_t n_subsystems;
    const onk_object *objects;         /* [n_objects]                        */
    uint32_t n_objects;
    onk_mode default_mode;             /* mode when --mode is not given      */
    const onk_source *sources;         /* [n_sources] documents it was built
                                          from (NULL: none recorded)         */
    uint32_t n_sources;
} onk_program;

/* ===================================================================== */
/* MODULES: the context passed to every routine                           */
/* ===================================================================== */

typedef enum {
    ONK_TS_NOT_CREATED = 0, /* never initialized, init failed, or killed     */
    ONK_TS_CREATED     = 1, /* Init done, never turned on (behaves as OFF)   */
    ONK_TS_OFF         = 2, /* created, not executing                        */
    ONK_TS_ON          = 3, /* executing                                     */
    ONK_TS_ERROR       = 4  /* suspended after an unrecovered error          */
} onk_task_state;

typedef struct onk_ctx {
    void *state;                    /* module's private state: set by init,
                                       freed by kill; NULL before init       */
    void *const *port;              /* [n_ports] port i in the local table   */
    const uint32_t *port_len;       /* [n_ports] element counts, fixed at
                                       creation (symbolic lengths resolved)  */
    uint32_t n_ports;
    const double *const *mod;       /* [n_mods] modifier slot i values       */
    const uint32_t *mod_len;        /* [n_mods] element counts, fixed at
                                       creation (symbolic lengths resolved) */
    const char *const *mod_str;     /* [n_mods] string slots (else NULL)     */
    uint32_t n_mods;
    const onk_task *task;           /* this task's table row                 */
    const onk_atomic_int *reconfiguring;/* runtime's global flag, see below  */
    uint64_t tick;                  /* subsystem tick of the current call    */
    double time_s;                  /* tick * tick_ns, seconds               */
    double dt_s;                    /* period: tick_ns * divisor, seconds
                                       (tick_ns for aperiodic tasks)         */
    struct onk_rt *rt;              /* the runtime running the task (opaque),
                                       for the module services below; NULL
                                       in a context made by hand (tests)     */
    char errmsg[ONK_ERRMSG_MAX];    /* set by onk_fail; read by job control  */
} onk_ctx;

/* Typed pointer to port i in the local table: ONK_PORT(ctx, 0, double)[k].
 * The older way, kept for existing modules: the type is the caller's word
 * and nothing checks it.  Prefer the accessors that NAME.ports.h generates
 * from the descriptor, NAME_VAR(ctx) (const T * for an input port, T * for
 * an output) and NAME_VAR_len(ctx), with which a wrong element type or a
 * write through an input is a compile error. */
#define ONK_PORT(ctx, i, T) ((T *)(ctx)->port[(i)])

/* Element j of modifier slot i. */
static inline double onk_mod(const onk_ctx *ctx, uint32_t i, uint32_t j)
{
    return ctx->mod[i][j];
}

/* String modifier slot i ("" if unset). */
static inline const char *onk_mod_str(const onk_ctx *ctx, uint32_t i)
{
    return ctx->mod_str[i] ? ctx->mod_str[i] : "";
}

/* Nonzero while a reconfiguration that takes more than one cycle is in
 * progress (static mode): critical tasks should ignore inputs and hold a
 * locally stable state. */
static inline int onk_reconfiguring(const onk_ctx *ctx)
{
    return ONK_ATOMIC_LOAD(ctx->reconfiguring);
}

/* Record an error message (printf format, truncated to ONK_ERRMSG_MAX) and
 * return ONK_ERR, so a routine can `return onk_fail(ctx, "...", ...);`. */
int onk_fail(onk_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* ===================================================================== */
/* MODULE SERVICES: what a routine may ask of the runtime                 */
/* ===================================================================== */

/* Names for the elements of every vector whose length is the integer
 * out-const on port `port` (NDOF): names[i] is element i, for example a
 * robot's joint names, so that a run log's columns read q[shoulder_pan]
 * instead of q[0].  Call it in Init; the runtime copies the names (at most
 * ONK_NAME_MAX - 1 bytes each; longer ones, empty ones and repeated ones
 * keep the index).  Returns ONK_OK, or ONK_ERR when port is not an
 * out-const port of the task.  In a context made by hand (ctx->rt NULL) it
 * does nothing and returns ONK_OK. */
#define ONK_NAME_MAX 64
int onk_name_elements(onk_ctx *ctx, uint32_t port, const char *const *names, uint32_t n);

/* Renders (--render DIR, --render-rate HZ, --render-at-transitions): what
 * the command line asks of a module that can draw its robot (the robot
 * interfaces), or NULL when nothing is to be rendered (or in a context
 * made by hand).  The folder exists (made at start-up).  A module renders
 * on a thread of its own and never makes its Cycle wait for a frame
 * (modules/common/onika_mj_render.h). */
typedef struct {
    const char *dir;           /* the frames' folder                          */
    double rate_hz;            /* frames per second of the program's time     */
    int at_transitions;        /* also a still as each job begins             */
    uint32_t width, height;    /* pixels                                      */
} onk_render_req;
const onk_render_req *onk_render_request(const onk_ctx *ctx);

/* The name of the job that the task's subsystem runs now ("done" after its
 * last step), for a caption; any routine of the task, on its thread. */
const char *onk_job_name(const onk_ctx *ctx);

/* A run log written by a module (the `logger` module): the same CSV and
 * metadata file as the program's --log (see RUN LOG), whose columns are the
 * task's input ports (in-var and in-both; the constants among its inputs go
 * to the metadata).  Open it in Init (NULL on failure, with the reason set
 * as by onk_fail), add a row in each Cycle from the values just copied in
 * (no I/O, no allocation: the row goes to a ring that the runtime's log
 * thread writes out; in real time a full ring drops the row, counted in the
 * metadata), close it in Kill (every row written, the metadata completed;
 * ONK_ERR with a message if writing failed).  The time and cycle columns
 * are the task's ctx->time_s and ctx->tick. */
typedef struct onk_runlog onk_runlog;
onk_runlog *onk_log_open_inputs(onk_ctx *ctx, const char *path);
int onk_log_inputs(onk_ctx *ctx, onk_runlog *log);
int onk_log_close_inputs(onk_ctx *ctx, onk_runlog *log);

/* ===================================================================== */
/* ENTRY POINTS (called by generated code)                                */
/* ===================================================================== */

/* Parse options, build the runtime, run the application, shut down in
 * order; returns an ONK_EXIT_* code.  Messages go to stdout (transitions)
 * and stderr (errors, statistics). */
int onk_main(const onk_program *prog, int argc, char **argv);

/* Same, with explicit output streams (used by the tests). */
int onk_main_io(const onk_program *prog, int argc, char **argv,
                FILE *out, FILE *err);

/* ===================================================================== */
/* STEP API (used by onk_main and by the runtime's tests)                 */
/* ===================================================================== */

#define ONK_MAX_SETS 64        /* max --set options                         */

typedef struct {
    double duration_s;         /* <= 0: unlimited                            */
    int realtime;              /* 0: simulated clock, 1: real-time           */
    onk_mode mode;
    const char *log_path;      /* NULL: no CSV log                           */
    const char *log_vars;      /* comma-separated names; NULL: all variables */
    const char *sets[ONK_MAX_SETS]; /* "TASK.MOD=V[,V...]" strings          */
    uint32_t n_sets;
    int help;                  /* --help given                               */
    int stats;                 /* --stats: print Cycle counts at the end     */
    const char *report_vars;   /* --report a,b: final values to print; NULL */
    double watchdog_s;         /* --watchdog: 0 default limits, > 0 one limit
                                  for every routine, < 0 off (--watchdog 0) */
    int trace;                 /* --trace: print every Init/On/Off/Kill/
                                  Error/Clear call on err                  */
    uint32_t log_every;        /* --log-every N: a row every Nth instant
                                  (0 or 1: every one)                       */
    int log_special;           /* --log-special: the log may be a FIFO or a
                                  device (else a regular file or a terminal) */
    const char *serve;         /* --serve [ADDRESS]: NULL: no endpoint; "":
                                  the default Unix socket; else a socket path
                                  or "tcp:HOST:PORT" (see OPERATOR)          */
    const char *serve_token;   /* --serve-token FILE: every request carries
                                  the token this file holds                 */
    const char *replay_operator; /* --replay-operator FILE.csv.json: apply
                                  the operator actions that run recorded   */
    const char *render_dir;    /* --render DIR: frames of the robot (made at
                                  start-up; see onk_render_request)         */
    double render_rate;        /* --render-rate HZ (0: 30)                   */
    int render_at_transitions; /* --render-at-transitions                    */
} onk_config;

/* Fill *cfg from argv (argv[0] is skipped).  Returns 0 or ONK_EXIT_USAGE
 * with a message on err. */
int onk_parse_args(const onk_program *prog, int argc, char **argv,
                   onk_config *cfg, FILE *err);

typedef struct onk_rt onk_rt;  /* the runtime's mutable data (opaque)       */

/* Validate the tables, allocate everything, apply --set and open the log.
 * No task is initialized yet.  On failure returns NULL and *code gets
 * ONK_EXIT_STARTUP or ONK_EXIT_USAGE (message on err). */
onk_rt *onk_rt_new(const onk_program *prog, const onk_config *cfg,
                   FILE *out, FILE *err, int *code);

/* Ask a running program to stop, from any thread (the run log's, when it
 * cannot write): the orderly shutdown follows, at the end of the current
 * instant (real time: of each subsystem's tick), and onk_rt_run or
 * onk_rt_step returns `code`.  The first request wins. */
void onk_rt_request_stop(onk_rt *rt, int code);

/* What the executive reports as it runs, to the layer above it (the
 * front end's run log; see RUN LOG).  A row is the state of the table at
 * the end of an instant (simulated clock) or of one subsystem's tick (real
 * time), after the post-conditions were judged: a subsystem whose job ended
 * in it shows the values before the switch (so the flag that ended the job
 * shows 1).  Every callback may be NULL. */
typedef struct {
    uint64_t t_ns;             /* time of the instant (or tick)              */
    uint64_t cycle;            /* instants before this one (simulated); ticks
                                  of any subsystem before this one (real time) */
    const uint8_t *table;      /* table_size bytes, valid during the call    */
    const int32_t *step;       /* [n_subsystems] the step each one ran (its
                                  current one if it did not tick; n_steps:
                                  done)                                      */
    int ended;                 /* a job ended in this instant (or tick)      */
} onk_row;

typedef enum { ONK_NOTE_TRANSITION = 0, ONK_NOTE_MESSAGE = 1, ONK_NOTE_OPERATOR = 2 } onk_note_kind;
struct onk_cmd_result;
typedef struct {
    onk_note_kind kind;
    uint32_t subsystem;
    uint64_t tick;             /* the subsystem's tick (its "cycle" in lines) */
    uint64_t t_ns;             /* tick * tick_ns                             */
    int32_t from, to;          /* transition: steps (-1: start; n_steps: done) */
    const char *text;          /* message: what was printed after the
                                  "[t=..., cycle N] arm: " prefix, without
                                  the newline; valid during the call.
                                  operator: the action in words ("set
                                  pid.kp = 50", "off logger")              */
    const struct onk_cmd_result *result; /* operator: the command and what
                                  came of it (valid during the call), else
                                  NULL                                      */
} onk_note;

typedef struct {
    void *user;
    /* start-up is done (every task of start-up created, the lengths known)
     * and nothing has run yet: the moment to lay out a log.  Nonzero ends
     * the start-up (ONK_EXIT_STARTUP) after a message of the observer's. */
    int (*started)(void *user, onk_rt *rt);
    /* rows, on the control thread: must not wait (real time), allocate or
     * do I/O.  Called every `every`th instant (0, 1: each; real time:
     * each tick), and at every instant in which a job ended. */
    void (*row)(void *user, const onk_row *row);
    uint32_t every;
    /* notes, from any thread, in time order for each subsystem */
    void (*note)(void *user, const onk_note *note);
    /* the program ends at once (watchdog): write out what is held */
    void (*flush)(void *user);
    /* the result of an operator's command (OPERATOR), from the thread that
     * applied or refused it (a control thread: must not wait, allocate or
     * do I/O; or the caller of onk_rt_command when refused at once).
     * Applied commands are also notes (ONK_NOTE_OPERATOR). */
    void (*result)(void *user, const struct onk_cmd_result *r);
    /* NULL, or: rows also at the instants (real time: ticks) whose time is
     * >= *row_due_ns (read with a relaxed load on the control thread: 0,
     * now; UINT64_MAX, none), for a consumer that samples (the operator's
     * endpoint); `every` = 0 then means no rows but those (and the ones
     * that end a job).  Without it, `every` = 0 means every instant. */
    const onk_atomic_u64 *row_due_ns;
    /* the program has paused (the operator's pause, or the end of a step;
     * simulated clock): the table as the last instant left it (t_ns and
     * cycle: that instant's), for a consumer that answers reads while
     * nothing runs; not a row of the log.  The calling thread, every
     * control thread idle. */
    void (*paused)(void *user, const onk_row *row);
    /* nonzero: time Cycles for onk_rt_task_status also with the simulated
     * clock, one tick in 64 (real time times every Cycle) */
    int timing;
} onk_observer;

/* Connect an observer (copied), between onk_rt_new and onk_rt_start. */
void onk_rt_observe(onk_rt *rt, const onk_observer *obs);

/* The name given to element e of variable var (onk_name_elements), or
 * NULL: then it is known by its index. */
const char *onk_rt_elem_name(const onk_rt *rt, uint32_t var, uint32_t e);

/* Is variable var a constant: written by out-const ports only (or never)?
 * Constants are written once to a run log's metadata, never as columns. */
int onk_rt_var_constant(const onk_rt *rt, uint32_t var);

/* The program, configuration and error stream of a runtime. */
const onk_program *onk_rt_program(const onk_rt *rt);
const onk_config *onk_rt_config(const onk_rt *rt);

/* Start the watchdog, create (in init order, across subsystems) the tasks,
 * check objects and symbolic lengths (START-UP CHECKS), turn on the first
 * jobs' tasks, write the log header, then start one thread per subsystem
 * (idle until onk_rt_step or onk_rt_run).  Returns ONK_RUNNING, or an
 * ONK_EXIT_* code if start-up failed (ONK_EXIT_STARTUP; then call
 * onk_rt_shutdown). */
int onk_rt_start(onk_rt *rt);

/* Run one lockstep instant (see THREADS): every subsystem whose next tick
 * is the earliest ticks once, concurrently on its own thread, and they meet
 * at a barrier; then one log row is written.  In real-time mode each due
 * subsystem's thread first sleeps until the instant.  Returns ONK_RUNNING,
 * ONK_EXIT_DONE when every non-service subsystem is done, or another
 * ONK_EXIT_* code (error, timeout, duration, signal). */
int onk_rt_step(onk_rt *rt);

/* Run to the end (what onk_main does after onk_rt_start): simulated clock,
 * lockstep instants as onk_rt_step, back to back; real-time clock, every
 * subsystem free-runs at its own absolute tick times until every
 * non-service subsystem is done (then the services are stopped), a task or
 * job error, a timeout, --duration, or a signal.  Returns the exit code. */
int onk_rt_run(onk_rt *rt);

/* Orderly shutdown: stop and join every subsystem thread, then Off and
 * Kill in reverse init order (on the calling thread), stop the watchdog,
 * flush the log, print real-time statistics.  Idempotent. */
void onk_rt_shutdown(onk_rt *rt);

/* Free everything (calls onk_rt_shutdown if needed). */
void onk_rt_free(onk_rt *rt);

/* ===================================================================== */
/* OPERATOR: commands to a running program, and what it publishes         */
/* ===================================================================== */
/* The operator's endpoint (--serve, the front end's onk_serve.c) runs on a
 * thread of its own; these are its only ways into the executive, and none
 * of them makes a control thread wait:
 *   - onk_rt_command() puts a command in a bounded lock-free queue (one per
 *     subsystem for task commands, one for the program's), from any thread;
 *   - a subsystem applies its queued commands at its next tick boundary
 *     (the start of its tick, before any Cycle), in the order queued; the
 *     program's commands (pause, resume, step, stop) are applied between
 *     lockstep instants (simulated clock);
 *   - each command's result goes to the observer's `result` callback, and
 *     each applied one is also an ONK_NOTE_OPERATOR note (the run log's
 *     metadata records it with its time and cycle; --replay-operator);
 *   - onk_rt_task_status / onk_rt_ss_status read what the control threads
 *     publish with relaxed atomic stores (any thread, any time);
 *   - telemetry is the observer's `row` (a complete, consistent table).
 * Semantics:
 *   SET TASK.MOD  values already checked by the caller against the slot's
 *                 kind and range (onk_rt_check_set); the element count is
 *                 checked when applied (a symbolic length is known then).
 *                 A live modifier (onk_modifier.live) of an ON task, or any
 *                 modifier of a task that is not ON: written at the tick
 *                 boundary (DONE).  A modifier that is not live, of an ON
 *                 task: kept, and written just before its next On
 *                 (DEFERRED).  String and path modifiers cannot be set.
 *   OFF TASK      refused (REFUSED, with the reason) when the task is
 *                 critical, writes the current job's post-condition
 *                 variable, or writes a variable that another ON task
 *                 reads (in any subsystem); else the task's Off.
 *   ON TASK       refused when the current job does not include it, or it
 *                 is in ERROR (clear it); else its On.  A task turned off
 *                 by the operator is turned on again by the next job that
 *                 includes it.
 *   CLEAR TASK    refused when the task is not in ERROR; else Clear is
 *                 called: DONE when it passes (the task returns to OFF and,
 *                 if the current job includes it, is turned On in that
 *                 tick), FAILED with Clear's message when it does not.
 *   PAUSE, RESUME, STEP n   simulated clock only (REFUSED in real time):
 *                 no instant starts while paused; STEP runs n instants
 *                 and pauses again, its result comes after the n-th.
 *   STOP          the orderly shutdown, as SIGTERM: exit 143, "stopped by
 *                 the operator".
 * A subsystem that is done applies nothing: its commands are refused at
 * once. */
typedef enum {
    ONK_CMD_SET = 0, ONK_CMD_ON, ONK_CMD_OFF, ONK_CMD_CLEAR,
    ONK_CMD_PAUSE, ONK_CMD_RESUME, ONK_CMD_STEP, ONK_CMD_STOP
} onk_cmd_kind;

#define ONK_CMD_VALUES 64      /* values in one SET (a longer slot: refused) */
#define ONK_WHY_MAX 256        /* bytes of a result's reason, incl. NUL     */

typedef struct {
    uint64_t id;               /* the caller's, echoed in the result         */
    onk_cmd_kind kind;
    uint32_t task;             /* SET, ON, OFF, CLEAR: index in prog->tasks  */
    uint32_t modifier;         /* SET: index in the task's modifiers         */
    uint32_t n_values;         /* SET: 1 (every element) or the slot's length */
    double values[ONK_CMD_VALUES];
    uint64_t n;                /* STEP: instants to run                      */
} onk_cmd;

typedef enum {
    ONK_CMDR_DONE = 0,         /* applied at `tick`                          */
    ONK_CMDR_DEFERRED,         /* SET kept for the task's next On            */
    ONK_CMDR_REFUSED,          /* not applied: `why`                          */
    ONK_CMDR_FAILED            /* CLEAR: Clear did not pass (`why`: its
                                  message); the task stays in ERROR         */
} onk_cmd_status;

typedef struct onk_cmd_result {
    onk_cmd cmd;               /* the command                                */
    onk_cmd_status status;
    int32_t subsystem;         /* where it was applied, -1: the program's    */
    uint64_t tick;             /* that subsystem's tick at whose start it was
                                  applied (the program's: the instant)      */
    uint64_t t_ns;             /* that tick's time                            */
    uint64_t queued_tick;      /* its ticks (instants) when it was queued    */
    onk_task_state state;      /* task commands: the task's state after it   */
    char why[ONK_WHY_MAX];     /* REFUSED, FAILED: one sentence               */
} onk_cmd_result;

/* Queue a command (any thread).  Returns 0 (its result will come through
 * the observer), 1 when it was refused at once (the result has been given
 * to the observer already, on this thread), -1 when the queue is full. */
int onk_rt_command(onk_rt *rt, const onk_cmd *cmd);

/* Check SET values against a slot's kind and range (any thread, tables
 * only): 0, or -1 with the reason in why[ONK_WHY_MAX] (a sentence about
 * the values, to follow "TASK.MOD: "). */
int onk_rt_check_set(const onk_rt *rt, uint32_t task, uint32_t modifier,
                     const double *values, uint32_t n, char *why);

/* What the control threads publish (relaxed atomics: each field is whole,
 * the set is not one instant's). */
typedef struct {
    onk_task_state state;
    uint64_t cycles;           /* Cycle calls (published every 16 ticks of
                                  its subsystem, and exactly while paused)  */
    uint64_t period_ns;        /* tick_ns * divisor (aperiodic: tick_ns)    */
    uint64_t timed;            /* Cycles timed (real time: all; simulated,
                                  with the observer's timing: 1 tick in 64) */
    uint64_t last_ns, max_ns;  /* the last and the longest timed Cycle       */
    uint64_t sum_ns;           /* of all timed Cycles (mean = sum / timed)   */
    uint64_t overruns;         /* real time                                  */
} onk_task_status;

typedef struct {
    uint64_t tick;             /* ticks run                                   */
    int32_t step;              /* current step (n_steps: done)               */
    int done;
    int waiting;               /* holding for the operator (on_error WAIT)   */
    uint64_t lat_n, lat_mean_ns, lat_max_ns, overruns; /* real time          */
    uint64_t lat_p99_ns;       /* real time: from the lateness histogram     */
} onk_ss_status;

void onk_rt_task_status(const onk_rt *rt, uint32_t task, onk_task_status *st);
void onk_rt_ss_status(const onk_rt *rt, uint32_t subsystem, onk_ss_status *st);
/* Instants run (the run log's cycle), and whether the program is paused. */
uint64_t onk_rt_cycle(const onk_rt *rt);
int onk_rt_paused(const onk_rt *rt);
/* Did the operator's STOP end the run (exit 143, as SIGTERM)? */
int onk_rt_operator_stopped(const onk_rt *rt);

/* Operator actions to replay (--replay-operator): each is applied as if it
 * had been queued just before tick `tick` of its subsystem (the program's:
 * before instant `tick`).  Sorted by (subsystem, tick) by the caller;
 * copied; call between onk_rt_new and onk_rt_start.  0, or -1 (memory). */
typedef struct {
    int32_t subsystem;         /* -1: the program's                          */
    uint64_t tick;
    onk_cmd cmd;
} onk_replay_item;
int onk_rt_replay(onk_rt *rt, const onk_replay_item *items, uint32_t n);

/* Inspection (read-only, for tests and tools; call between steps or after
 * onk_rt_run, when every subsystem thread is idle). */
onk_task_state onk_rt_task_state(const onk_rt *rt, uint32_t task);
const onk_ctx *onk_rt_task_ctx(const onk_rt *rt, uint32_t task);
const void *onk_rt_var(const onk_rt *rt, uint32_t var);   /* in global table */
uint32_t onk_rt_var_count(const onk_rt *rt, uint32_t var); /* resolved count */
uint64_t onk_rt_ticks(const onk_rt *rt, uint32_t subsystem); /* ticks run   */
int32_t onk_rt_step_index(const onk_rt *rt, uint32_t subsystem); /* current
                                         step; n_steps when done            */
uint64_t onk_rt_cycles(const onk_rt *rt, uint32_t task);  /* Cycle calls     */
int onk_rt_reconfiguring(const onk_rt *rt);
uint64_t onk_rt_now_ns(const onk_rt *rt);  /* the time of the last instant  */
int onk_postcond_holds(const onk_postcond *pc, double v);  /* pure helper  */
const char *onk_task_state_name(onk_task_state s);

#ifdef __cplusplus
}
#endif
#endif /* ONIKA_H */
