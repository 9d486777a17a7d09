/*
 * onk_internal.h - the runtime's mutable data (private to src/): the
 * records of tasks, subsystems and the runtime itself.  The functions
 * that work on them are declared in each file's own header (onk_task.h,
 * onk_job.h, ...; see runtime/README.md for the table of files).
 *
 * Everything here is allocated by onk_rt_new (start-up) and freed by
 * onk_rt_free; the tick path only reads and writes it.
 */
#ifndef ONK_INTERNAL_H
#define ONK_INTERNAL_H

#include "onika.h"
#include "onk_ring.h"

#include <pthread.h>
#include <semaphore.h>
#include <signal.h>
#include <stdatomic.h>
#include <time.h>

/* One entry of a flat copy list between the global and a local table.
 * The addresses are absolute (both tables are allocated once, at start-up),
 * so that a copy on the tick path is one memcpy with nothing to add. */
typedef struct {
    uint8_t *g;      /* in the global table (set at start-up)                */
    uint8_t *l;      /* in the local table (set at start-up)                 */
    uint32_t bytes;  /* bytes to copy (set when the task is created, from the
                        resolved element count)                              */
    uint32_t port;   /* port index, used only to compute `bytes`             */
} onk_copy;

/* The four copy lists of a task, as ranges of onk_task_rt.copies. */
enum { ONK_L_INIT_IN = 0, ONK_L_INIT_OUT, ONK_L_CYC_IN, ONK_L_CYC_OUT, ONK_L_N };

/* One float slot of a copy list, for the non-finite check before a
 * copy-out (built when the task is created, from the resolved lengths).
 * In each list the double slots come first, then the float ones, so that
 * the check runs two branch-free loops. */
typedef struct {
    const uint8_t *p; /* the slot in the local table                         */
    uint32_t n;       /* elements                                            */
} onk_fchk;

/* A task as the cycle pass needs it: everything the pass reads, gathered
 * when the task is created (set_copy_bytes), so that the pass follows no
 * task tables. */
struct onk_task_rt;
typedef struct {
    struct onk_task_rt *ts;
    onk_fn cycle;                   /* its Cycle routine; NULL: call() it
                                       (none, or the real-time clock times it) */
    const onk_copy *in, *in_end;    /* its cycle copy-in list                 */
    const onk_copy *out, *out_end;  /* its cycle copy-out list                */
    const onk_fchk *f64, *f32, *f_end; /* its copy-out list's float slots    */
    uint32_t divisor;               /* 1: every tick; 0: aperiodic; else N    */
    int critical;
} onk_run;

/* What a control thread publishes of a task for the operator (OPERATOR,
 * onk_rt_task_status): relaxed atomics, each written by the task's thread. */
typedef struct {
    _Atomic int state;              /* onk_task_state (every change)          */
    _Atomic uint64_t cycles;        /* at the end of each of its ticks        */
    _Atomic uint64_t timed, last_ns, max_ns, sum_ns, overruns; /* timed Cycles */
} onk_task_pub;

/* Mutable data of one task. */
typedef struct onk_task_rt {
    /* what a Cycle touches comes first, in as few cache lines as it can */
    const onk_task *def;            /* table row                              */
    onk_task_state state;           /* while running                          */
    int cycled_in_job;              /* has cycled since its job started (read
                                       only for the job's post-condition
                                       writer; a planned switch resets it for
                                       that writer and the tasks turned on) */
    int pending;                    /* aperiodic: woken, cycles next tick     */
    uint64_t cycles;                /* Cycle calls so far                     */
    _Atomic uint64_t wd;            /* watchdog: (entry number << 3) | ONK_R_*
                                       while one of the task's routines runs,
                                       else 0 (relaxed stores, no clock)     */
    uint64_t wd_entries;            /* routine entries so far (the task's
                                       running thread only)                  */
    onk_run run;                    /* for the cycle pass (set at creation)   */
    onk_ctx ctx;                    /* passed to every routine                */
    uint8_t *local;                 /* local state variable table (bytes:
                                       local_size), start-up                  */
    uint32_t local_size;            /* bytes                                  */
    void **port_ptr;                /* [n_ports] into `local`, start-up       */
    uint32_t *port_len;             /* [n_ports] elements, set at creation    */
    const double **mod_ptr;         /* [n_modifiers] into rt->mod_values      */
    uint32_t *mod_len;              /* [n_modifiers] elements; symbolic
                                       lengths resolved at creation          */
    const char **mod_str;           /* [n_modifiers] string slots, else NULL  */
    char **mod_own;                 /* [n_modifiers] path defaults resolved
                                       at start-up (owned), else NULL        */
    uint32_t *mod_given;            /* [n_modifiers] values last given by
                                       --set or an object (0: defaults)      */
    onk_copy *copies;               /* [<= 2 * n_ports], start-up             */
    uint32_t list_start[ONK_L_N];   /* first entry of each list in `copies`   */
    uint32_t list_len[ONK_L_N];     /* entries of each list                   */
    onk_fchk *fchk;                 /* [<= 2 * n_ports]: the F32/F64 entries of
                                       each copy list (set at creation)       */
    uint32_t fchk_start[ONK_L_N];   /* first entry of each list in `fchk`     */
    uint32_t fchk_n64[ONK_L_N];     /* its double entries (first)             */
    uint32_t fchk_n32[ONK_L_N];     /* its float entries (after them)         */
    uint8_t *snapshot;              /* ONK_EV_VAR_CHANGE: capacity bytes of
                                       event_var as of the last check         */
    uint32_t snapshot_bytes;        /* bytes of snapshot                      */
    int report;                     /* entered ERROR; job control not told yet */
    int init_failed;                /* the last creation failed in Init        */
    uint64_t wd_seen;               /* watchdog thread only: last `wd` seen  */
    uint64_t wd_since_ns;           /* watchdog thread only: when it first saw
                                       wd_seen (its own clock)                */
    uint64_t overruns;              /* real time: Cycles longer than the
                                       task's period                          */
    uint64_t cycle_max_ns;          /* real time: longest Cycle               */
    int32_t *log_steps;             /* [n_subsystems] a row of its run log   */
    onk_task_pub pub;               /* for the operator                       */
    uint32_t *pend_n;               /* [n_modifiers] values of an operator's
                                       SET kept for the next On (0: none), or
                                       NULL without an operator              */
    uint32_t n_pend;                /* slots with a kept SET                  */
} onk_task_rt;

/* What a dynamic switch from job `from` to job `to` touches (with an
 * object: its sinks are turned off and on again), worked out once at
 * start-up for every pair of consecutive jobs of a subsystem's steps.
 * Ranges of onk_ss_rt.plan_tasks. */
typedef struct {
    uint32_t from, to;
    int object;
    uint32_t off, n_off;            /* ON tasks to turn off, reverse init order */
    uint32_t on, n_on;              /* tasks to turn on, init order           */
    uint32_t clr, n_clr;            /* needed by `from` only                  */
    uint32_t set, n_set;            /* needed by `to` only                    */
    uint32_t ap, n_ap;              /* aperiodic tasks of `to`: woken         */
} onk_plan;

/* Routines, as recorded for the watchdog (3 bits). */
enum { ONK_R_NONE = 0, ONK_R_INIT, ONK_R_ON, ONK_R_CYCLE, ONK_R_OFF, ONK_R_KILL, ONK_R_ERROR, ONK_R_CLEAR };

/* Internal tick result: the tick did not run (stop requested or a signal
 * arrived during the real-time sleep). */
#define ONK_STOPPED (-2)

#define ONK_MAX_MODLOGS 16          /* run logs opened by tasks at once       */
#define ONK_LINE_MAX (ONK_ERRMSG_MAX + 512) /* one line of output             */

/* One job transition of a subsystem, recorded on its tick path and
 * formatted into a line of `out` by whoever flushes (onk_out_sync). */
typedef struct {
    uint64_t tick;                  /* the subsystem's tick at the transition */
    int32_t from;                   /* step index, or -1: "start"             */
    int32_t to;                     /* step index, or n_steps: "done"         */
} onk_trans;

#define ONK_TRANS_CAP 4096u         /* records per subsystem before the
                                       producer formats them itself          */

/* A byte range of the global table. */
typedef struct {
    uint32_t offset, bytes;
} onk_span;

/* Mutable data of one subsystem.  Everything but the fields marked "sync"
 * is touched only by the subsystem's own thread while threads run (and by
 * the main thread before they start and after they stopped). */
typedef struct onk_ss_rt {
    struct onk_rt *rt;              /* back pointer (thread argument)          */
    const onk_subsystem *def;       /* table row                              */
    uint32_t index;                 /* index in prog->subsystems              */
    uint32_t step;                  /* current step; def->n_steps when done   */
    uint64_t tick;                  /* ticks run so far = index of next tick  */
    uint64_t job_start_tick;        /* first tick of the current job          */
    int reconfig_pending;           /* static: reconfigure at the next tick   */
    int in_reconfig;                /* this tick is a reconfiguration tick    */
    int in_hold;                    /* this tick is a hold tick (a needed task
                                       suspended, policy CLEAR)               */
    int done;                       /* every step completed                   */
    uint8_t *need;                  /* [n_tasks] 1 if the current job needs
                                       the task (recomputed at boundaries)    */
    int32_t need_job;               /* the job whose tasks `need` marks; -1:
                                       none, -2: any set (cleared in full)   */
    onk_task_rt **job_tasks;        /* every job's tasks in init order, job
                                       after job (start-up)                   */
    uint32_t *job_first;            /* [def->n_jobs] job j's first in it      */
    const onk_run **job_run;        /* the same tasks' `run`                  */
    onk_plan *plans;                /* [n_plans] dynamic switches (start-up)  */
    uint32_t n_plans;
    int32_t *step_plan;             /* [def->n_steps] plan of the switch into
                                       step k (k >= 1), or -1                 */
    onk_task_rt **plan_tasks;       /* the plans' task lists                  */
    uint64_t timeout_ns;            /* the current job's timeout_s in ns (0:
                                       none), set when the job starts         */
    uint64_t *job_timeout_ns;       /* [def->n_jobs] each job's, start-up     */
    double time_s;                  /* tick * tick_ns in seconds, for `tick`  */
    uint64_t time_tick;             /* the tick time_s is for                 */
    _Atomic int32_t shown_step;     /* the step the last tick ran (n_steps:
                                       done before it), for run log rows;
                                       relaxed, read by any thread           */

    /* the run log's row of a tick that ended a job: the values at the end
     * of that tick, before the switch (Off may write its outputs) */
    const onk_span *own;            /* [n_own] the bytes its tasks write      */
    uint32_t n_own;
    uint8_t *pre;                   /* table_size bytes: `own` before the
                                       switch (NULL: no row sink)            */
    int pre_valid;                  /* `pre` holds this tick's values        */
    uint8_t *row_buf;               /* real time: table_size bytes, this
                                       subsystem's row snapshot               */
    int32_t *row_steps;             /* [n_subsystems] the steps of its rows   */

    /* the subsystem's tasks, for the tick path (owned like the fields above) */
    onk_task_rt **order;            /* [n_order] its tasks in init order      */
    uint32_t n_order;
    onk_task_rt **on;               /* [n_on] those ON, in init order: on_buf
                                       (rebuilt when on_dirty), or a job's
                                       part of job_tasks when all its tasks
                                       are ON                                 */
    const onk_run **run;            /* [n_on] their `run`, for the cycle pass:
                                       run_buf or a part of job_run           */
    onk_task_rt **on_buf;           /* [its tasks]                            */
    const onk_run **run_buf;        /* [its tasks]                            */
    uint32_t n_on;
    int on_dirty;                   /* a task's state changed since          */
    onk_task_rt **ev;               /* [n_ev] its ONK_EV_VAR_CHANGE tasks     */
    uint32_t n_ev;
    uint32_t n_err;                 /* its tasks in ERROR                     */
    int report_any;                 /* some task has `report` set            */

    /* transitions not yet written to `out`: a single-producer (the
     * subsystem's ticking thread), single-consumer (the holder of
     * rt->out_lock) ring */
    onk_trans trans[ONK_TRANS_CAP];
    _Atomic uint64_t trans_head;    /* records pushed (producer)              */
    _Atomic uint64_t trans_tail;    /* records written (consumer)             */

    /* thread */
    pthread_t thread;               /* the subsystem's pthread                */
    int thread_ok;                  /* created (joined at shutdown)           */
    pthread_cond_t go;              /* sync: wakes the thread                 */
    int go_ok;                      /* condition variable initialized         */
    int due;                        /* sync: run one tick in this instant     */
    int ran;                        /* sync: ticked in the current instant    */
    int rc;                         /* sync: result of that tick              */
    int free_run;                   /* sync: start free-running (real time)   */
    int exited;                     /* sync: free run ended                   */
    int exit_rc;                    /* sync: why (ONK_EXIT_DONE when its steps
                                       completed, ONK_STOPPED, or a code)     */

    /* the operator (onk_op.c): commands queued by onk_rt_command (ring of
     * onk_op_slot, single consumer: this thread), actions to replay */
    ring cmdq;
    int cmdq_ok;
    const onk_replay_item *rp, *rp_end; /* replayed actions not applied yet */
    int waiting;                    /* holding for the operator's clear       */
    _Atomic uint64_t pub_tick;      /* published: ticks run                   */
    _Atomic int pub_done, pub_waiting;
    _Atomic uint64_t pub_lat_n, pub_lat_sum, pub_lat_max, pub_overruns;

    /* real-time statistics of this subsystem's ticks */
    uint32_t *hist;                 /* [ONK_HIST_BINS + 1] lateness, 1 us bins */
    uint64_t lat_n, lat_sum_ns, lat_max_ns; /* lateness samples, sum, max    */
    uint64_t overruns;              /* ticks that ended after the next tick's
                                       scheduled time                         */
} onk_ss_rt;

struct onk_rt {
    const onk_program *prog;        /* constant model                         */
    onk_config cfg;                 /* copy of the options                    */
    FILE *out, *err;                /* transitions / errors and statistics    */

    pthread_mutex_t lock;           /* protects `global` (one per table)      */
    int table_shared;               /* several subsystems: `lock` is taken.
                                       With one, a single thread at a time
                                       touches the table (start-up, its
                                       ticks, shutdown, in that order), so
                                       the lock is skipped                    */
    uint64_t dur_ns;                /* --duration in ns (UINT64_MAX: none)    */
    pthread_mutex_t out_lock;       /* held while transition records are
                                       written to `out` (onk_out_sync)       */
    atomic_int out_pending;         /* transition lines in `out`'s buffer,
                                       not flushed yet                        */
    int lock_ok;                    /* lock initialized                       */
    pthread_mutex_t life_lock;      /* serializes Init and Kill routines      */
    pthread_mutex_t sync;           /* protects the "sync" fields             */
    pthread_cond_t main_cv;         /* sync: an instant sequence ended        */
    sem_t doorbell;                 /* free run: a thread ended (posted)      */
    int sync_ok;                    /* the five above initialized             */
    uint8_t *global;                /* global state variable table, table_size */
    uint32_t *var_count;            /* [n_vars] resolved element counts       */

    onk_task_rt *tasks;             /* [n_tasks]                              */
    onk_ss_rt *ss;                  /* [n_subsystems]                         */
    double *mod_values;             /* all modifier values of all tasks       */
    atomic_int reconfiguring;       /* subsystems in a multi-tick
                                       reconfiguration (flag = nonzero)      */

    _Atomic uint64_t steps;         /* instants run (simulated), ticks of any
                                       subsystem (real time): the run log's
                                       "cycle" column                        */
    uint64_t now_ns;                /* time of the current step, ns           */

    /* threads (lockstep instants and free run), all "sync" */
    int threads_started;            /* every subsystem thread created         */
    int quit;                       /* threads must exit                      */
    int busy;                       /* a sequence of instants is running      */
    uint64_t budget;                /* instants still to start in it          */
    uint32_t arrive_left;           /* due subsystems still ticking           */
    int result;                     /* the sequence's result                  */
    atomic_int stop;                /* free run: ONK_RUNNING, or the exit code
                                       that stops every thread                */
    atomic_int ext_stop;            /* 0, or the code of onk_rt_request_stop
                                       (any thread)                           */

    /* what the executive reports to the layer above (onk_rt_set_sink):
     * rows at the end of instants, notes (transitions, messages) */
    onk_observer sink;
    uint8_t *row_buf;               /* table_size bytes: a row with some
                                       subsystems' pre-switch values         */
    uint64_t next_row;              /* simulated: the next instant to log     */
    int force_row;                  /* a job ended in this instant: log it    */
    struct onk_runlog *modlogs[ONK_MAX_MODLOGS]; /* run logs opened by tasks:
                                       they get the notes too                 */
    atomic_int n_modlogs;
    char (**elem_names)[ONK_NAME_MAX]; /* [n_vars] per length variable (NDOF):
                                       names of the elements of the vectors
                                       of that length, or NULL               */

    /* deterministic data crossing subsystems (simulated clock, several
     * subsystems): a task reads what another subsystem writes from `prev`,
     * the table as it was at the end of the previous instant */
    uint8_t *prev;                  /* table_size bytes, or NULL (= global)   */
    int32_t *var_wss;               /* [n_vars] the subsystem whose tasks
                                       write the variable, or -1            */
    onk_span *cross;                /* [n_cross] variables read across        */
    uint32_t n_cross;

    /* real-time clock (per-subsystem statistics in onk_ss_rt) */
    struct timespec t0;             /* CLOCK_MONOTONIC at the first step, set
                                       before threads are released            */
    int t0_set;

    /* watchdog */
    pthread_t wd_thread;            /* the monitor thread                      */
    int wd_ok;                      /* started (joined at shutdown)            */
    atomic_int wd_quit;             /* the monitor thread must exit            */

    /* the operator (onk_op.c) */
    int ops;                        /* command queues exist (onk_op_prepare)  */
    ring gq;                        /* the program's commands (pause, ...)    */
    _Atomic uint64_t gq_pushed;     /* commands published in gq               */
    uint64_t gq_taken;              /* commands taken (the calling thread)    */
    atomic_int paused;              /* no instant starts                      */
    atomic_int op_stopped;          /* the operator's STOP was applied         */
    uint64_t step_left;             /* STEP: instants still to run            */
    int stepping;                   /* a STEP's result is owed                */
    onk_cmd_result step_res;        /* its result, sent after the last one    */
    double *mod_pending;            /* like mod_values: kept SET values       */
    onk_replay_item *replay;        /* [n_replay] actions to replay, sorted   */
    uint32_t n_replay;
    const onk_replay_item *grp, *grp_end; /* the program's, not applied yet  */

    onk_render_req render;          /* --render: what modules are asked (dir
                                       NULL: none)                            */

    int started;                    /* onk_rt_start called                    */
    int shut;                       /* onk_rt_shutdown done                   */
};

/* Signal flag set by the handler installed in onk_main (0: none).  A
 * lock-free atomic (async-signal-safe, C11 7.14.1.1), read by every thread. */
extern atomic_int onk_signal_received;

/* The subsystem whose thread this is, or NULL (onk_util.c). */
extern _Thread_local struct onk_ss_rt *onk_tls_ss;

/* Where subsystem s reads variable v: the global table, or, for a variable
 * another subsystem writes under the simulated clock, the table as it was
 * at the end of the previous instant (onika.h, THREADS, "Data crossing
 * subsystems"). */
static inline const uint8_t *onk_read_base(const onk_rt *rt, uint32_t s, uint32_t v)
{
    return rt->prev && rt->var_wss[v] >= 0 && (uint32_t)rt->var_wss[v] != s ? rt->prev : rt->global;
}

/* First stop request wins (free run, watchdog). */
static inline void onk_request_stop(onk_rt *rt, int code)
{
    int expected = ONK_RUNNING;
    atomic_compare_exchange_strong(&rt->stop, &expected, code);
}

/* The table lock, taken only when several subsystem threads may touch the
 * table (rt->table_shared). */
static inline void onk_table_lock(onk_rt *rt)
{
    if (rt->table_shared) pthread_mutex_lock(&rt->lock);
}
static inline void onk_table_unlock(onk_rt *rt)
{
    if (rt->table_shared) pthread_mutex_unlock(&rt->lock);
}

#endif
