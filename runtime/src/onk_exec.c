/*
 * onk_exec.c - the executive's threads and instants (onika.h, CLOCKS and
 * THREADS; STEP API: onk_rt_step, onk_rt_run, onk_rt_shutdown): lockstep
 * instants under the simulated clock, the free run of every subsystem in
 * real time, stop requests and signals, the run log's rows, and the
 * orderly shutdown.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_exec.h"
#include "onk_clock.h"
#include "onk_job.h"
#include "onk_op.h"
#include "onk_say.h"
#include "onk_task.h"
#include "onk_watchdog.h"

#include <string.h>

/* The rows of one instant or tick: the table at its end, where a
 * subsystem whose job ended shows its values from before the switch. */
static void fill_steps(const onk_rt *rt, int32_t *steps)
{
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        steps[s] = atomic_load_explicit(&rt->ss[s].shown_step, memory_order_relaxed);
}

static void row_done(onk_ss_rt *ss)
{
    ss->pre_valid = 0;
    if (ss->done) atomic_store_explicit(&ss->shown_step, (int32_t)ss->def->n_steps, memory_order_relaxed);
}

/* Is the row of instant (tick) `cycle` at t_ns wanted: every `every`th,
 * and those a sampling consumer asks for (onk_observer.row_due_ns)? */
static inline int row_due(const onk_rt *rt, uint64_t cycle, uint64_t t_ns)
{
    uint32_t every = rt->sink.every;
    if (rt->sink.row_due_ns) {
        if (t_ns >= atomic_load_explicit(rt->sink.row_due_ns, memory_order_relaxed)) return 1;
    } else if (every == 0) {
        return 1;
    }
    return every == 1 || (every && cycle % every == 0); /* (no division for every row) */
}

/* Threads idle (the end of an instant): its row to the sink, when due. */
static void emit_row(onk_rt *rt, uint64_t t_ns)
{
    const onk_program *p = rt->prog;
    /* one thread counts instants (the others are idle): no read-modify-write */
    uint64_t cycle = atomic_load_explicit(&rt->steps, memory_order_relaxed);
    atomic_store_explicit(&rt->steps, cycle + 1, memory_order_relaxed);
    if (rt->sink.row) {
        int ended = 0;
        for (uint32_t s = 0; s < p->n_subsystems; s++) ended |= rt->ss[s].pre_valid;
        if (ended || row_due(rt, cycle, t_ns)) {
            const uint8_t *table = rt->global;
            if (ended) {
                memcpy(rt->row_buf, rt->global, p->table_size);
                for (uint32_t s = 0; s < p->n_subsystems; s++) {
                    const onk_ss_rt *ss = &rt->ss[s];
                    if (!ss->pre_valid) continue;
                    for (uint32_t i = 0; i < ss->n_own; i++)
                        memcpy(rt->row_buf + ss->own[i].offset, ss->pre + ss->own[i].offset, ss->own[i].bytes);
                }
                table = rt->row_buf;
            }
            fill_steps(rt, rt->ss[0].row_steps);
            onk_row row = { .t_ns = t_ns, .cycle = cycle, .table = table, .step = rt->ss[0].row_steps,
                            .ended = ended };
            rt->sink.row(rt->sink.user, &row);
        }
    }
    for (uint32_t s = 0; s < p->n_subsystems; s++) row_done(&rt->ss[s]);
}

/* Real time, on ss's thread after its tick: that tick's row. */
static void emit_tick_row(onk_rt *rt, onk_ss_rt *ss, uint64_t t_ns)
{
    uint64_t cycle = atomic_fetch_add_explicit(&rt->steps, 1, memory_order_relaxed);
    if (rt->sink.row && (ss->pre_valid || row_due(rt, cycle, t_ns))) {
        onk_table_lock(rt);
        memcpy(ss->row_buf, rt->global, rt->prog->table_size);
        onk_table_unlock(rt);
        if (ss->pre_valid)
            for (uint32_t i = 0; i < ss->n_own; i++)
                memcpy(ss->row_buf + ss->own[i].offset, ss->pre + ss->own[i].offset, ss->own[i].bytes);
        fill_steps(rt, ss->row_steps);
        onk_row row = { .t_ns = t_ns, .cycle = cycle, .table = ss->row_buf, .step = ss->row_steps,
                        .ended = ss->pre_valid };
        rt->sink.row(rt->sink.user, &row);
    }
    row_done(ss);
}

/* Threads idle, after an instant: what the subsystems read of each other
 * at the next one. */
static void cross_update(onk_rt *rt)
{
    for (uint32_t i = 0; i < rt->n_cross; i++)
        memcpy(rt->prev + rt->cross[i].offset, rt->global + rt->cross[i].offset, rt->cross[i].bytes);
}


static int sig_exit_code(int sig)
{
    return sig == SIGINT ? ONK_EXIT_SIGINT : sig == SIGTERM ? ONK_EXIT_SIGTERM : 128 + sig;
}

static int signal_code(onk_rt *rt)
{
    int sig = atomic_load(&onk_signal_received);
    onk_out_sync(rt);
    fprintf(rt->err, "onika: stopped by %s at t=%.6f s\n", onk_signal_name(sig), onk_ns_to_s(rt->now_ns));
    return sig_exit_code(sig);
}

/* A signal, or a stop request, came between instants. */
static int stop_code(onk_rt *rt)
{
    if (atomic_load(&onk_signal_received)) return signal_code(rt);
    return atomic_load(&rt->ext_stop);
}

/* Every subsystem that is not a service subsystem has completed its steps. */
static int main_done(const onk_rt *rt)
{
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (!rt->ss[s].def->service && !rt->ss[s].done) return 0;
    return 1;
}

static uint64_t duration_ns(const onk_rt *rt)
{
    return rt->dur_ns; /* computed once, in onk_rt_new */
}

/* Threads idle: every ss field is stable. */
static int duration_code(onk_rt *rt)
{
    onk_out_sync(rt);
    flockfile(rt->err);
    fprintf(rt->err, "onika: --duration %g s elapsed before the application completed:", rt->cfg.duration_s);
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (!rt->ss[s].done && !rt->ss[s].def->service)
            fprintf(rt->err, " %s in job %s;", rt->ss[s].def->name, onk_cur_job(&rt->ss[s])->name);
    fputc('\n', rt->err);
    funlockfile(rt->err);
    return ONK_EXIT_DURATION;
}

/* Time of the next tick of any running subsystem; UINT64_MAX if all done. */
static uint64_t next_time(const onk_rt *rt)
{
    uint64_t t = UINT64_MAX;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        if (!ss->done && ss->tick * ss->def->tick_ns < t)
            t = ss->tick * ss->def->tick_ns;
    }
    return t;
}

/* One tick of ss on its own thread; in real time, first sleep until its
 * scheduled time (ONK_STOPPED if a stop or a signal came first). */
static int ss_run_tick(onk_rt *rt, onk_ss_rt *ss)
{
    if (rt->cfg.realtime && onk_ss_wait(rt, ss, ss->tick * ss->def->tick_ns))
        return ONK_STOPPED;
    int rc = onk_ss_tick(rt, ss);
    if (rt->cfg.realtime)
        onk_ss_after_tick(rt, ss, ss->tick * ss->def->tick_ns); /* ss->tick is now the next tick */
    return rc;
}

/* Under sync, all threads idle: start the instant t = the earliest next
 * tick of the running subsystems; wake each subsystem due at t.  Returns
 * ONK_RUNNING, or the code that ends the sequence before it starts. */
/* The checks before an instant (signal, completion, --duration); sets
 * rt->now_ns to the instant's time.  Returns ONK_RUNNING or the code. */
static int instant_time(onk_rt *rt)
{
    if (atomic_load(&onk_signal_received)) return signal_code(rt);
    int x = atomic_load_explicit(&rt->ext_stop, memory_order_relaxed);
    if (x) return x;
    if (main_done(rt)) return ONK_EXIT_DONE;
    uint64_t t = next_time(rt);
    if (t == UINT64_MAX) return ONK_EXIT_DONE;
    if (t >= duration_ns(rt)) return duration_code(rt);
    rt->now_ns = t;
    return ONK_RUNNING;
}

static int begin_instant(onk_rt *rt)
{
    int rc = instant_time(rt);
    if (rc != ONK_RUNNING) return rc;
    uint64_t t = rt->now_ns;
    uint32_t n = 0;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->ran = !ss->done && ss->tick * ss->def->tick_ns == t;
        ss->due = ss->ran;
        ss->rc = ONK_RUNNING;
        n += (uint32_t)ss->ran;
    }
    rt->arrive_left = n;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (rt->ss[s].due)
            pthread_cond_signal(&rt->ss[s].go);
    return ONK_RUNNING;
}

/* Under sync, by the last subsystem thread to finish its tick of the
 * instant (the barrier): judge the instant, write its log row, and start
 * the next instant or hand the result to the caller of run_instants. */
static void end_instant(onk_rt *rt)
{
    int rc = ONK_RUNNING, stopped = 0;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) { /* first failing subsystem in index order */
        const onk_ss_rt *ss = &rt->ss[s];
        if (!ss->ran) continue;
        if (ss->rc == ONK_STOPPED) stopped = 1;
        else if (rc == ONK_RUNNING && ss->rc != ONK_RUNNING) rc = ss->rc;
    }
    if (!stopped)
        emit_row(rt, rt->now_ns);
    cross_update(rt);
    if (!rt->wd_ok) onk_out_sync(rt); /* else the watchdog thread flushes */
    if (rc == ONK_RUNNING && stopped) rc = signal_code(rt);
    if (rc == ONK_RUNNING && main_done(rt)) rc = ONK_EXIT_DONE;
    if (rc == ONK_RUNNING && atomic_load(&onk_signal_received)) rc = signal_code(rt);
    if (rc == ONK_RUNNING && atomic_load_explicit(&rt->ext_stop, memory_order_relaxed))
        rc = atomic_load(&rt->ext_stop);
    if (rc == ONK_RUNNING && --rt->budget > 0) {
        if (onk_op_wants_main(rt)) rc = ONK_YIELD; /* the operator's: between instants */
        else if ((rc = begin_instant(rt)) == ONK_RUNNING) return; /* the next instant is under way */
    }
    rt->result = rc;
    rt->busy = 0;
    pthread_cond_signal(&rt->main_cv);
}

/* Free run (real-time clock): tick at this subsystem's own absolute times
 * until its steps are done, --duration is reached, or the application
 * stops.  Returns ONK_EXIT_DONE, ONK_EXIT_DURATION, ONK_STOPPED or the
 * code of a failed tick. */
static int free_run(onk_rt *rt, onk_ss_rt *ss)
{
    uint64_t dur = duration_ns(rt);
    for (;;) {
        if (atomic_load(&rt->stop) != ONK_RUNNING) return ONK_STOPPED;
        if (ss->done) return ONK_EXIT_DONE;
        uint64_t t = ss->tick * ss->def->tick_ns;
        if (t >= dur) return ONK_EXIT_DURATION;
        int rc = ss_run_tick(rt, ss);
        if (rc == ONK_STOPPED) break;
        emit_tick_row(rt, ss, t);
        if (!rt->wd_ok) onk_out_sync(rt); /* else the watchdog thread flushes */
        if (rc != ONK_RUNNING) {
            onk_request_stop(rt, rc);
            return rc;
        }
        if (atomic_load(&onk_signal_received)) break;
    }
    int sig = atomic_load(&onk_signal_received);
    if (sig) onk_request_stop(rt, sig_exit_code(sig));
    return ONK_STOPPED;
}

/* A subsystem's thread: waits (under sync) for a tick of an instant, a
 * free run, or the order to quit. */
static void *ss_thread(void *arg)
{
    onk_ss_rt *ss = arg;
    onk_rt *rt = ss->rt;
    onk_tls_ss = ss;
    pthread_mutex_lock(&rt->sync);
    for (;;) {
        while (!ss->due && !ss->free_run && !rt->quit)
            pthread_cond_wait(&ss->go, &rt->sync);
        if (rt->quit) break;
        if (ss->free_run) {
            ss->free_run = 0;
            pthread_mutex_unlock(&rt->sync);
            int r = free_run(rt, ss);
            pthread_mutex_lock(&rt->sync);
            ss->exit_rc = r;
            ss->exited = 1;
            sem_post(&rt->doorbell);
            continue;
        }
        ss->due = 0;
        pthread_mutex_unlock(&rt->sync);
        int rc = ss_run_tick(rt, ss);
        pthread_mutex_lock(&rt->sync);
        ss->rc = rc;
        if (--rt->arrive_left == 0)
            end_instant(rt); /* may make this subsystem due again */
    }
    pthread_mutex_unlock(&rt->sync);
    return NULL;
}

/* After start-up: one thread per subsystem. */
int onk_exec_start_threads(onk_rt *rt)
{
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        if (pthread_create(&ss->thread, NULL, ss_thread, ss) != 0) {
            fprintf(rt->err, "onika: cannot start the thread of subsystem %s\n", ss->def->name);
            return ONK_EXIT_STARTUP;
        }
        ss->thread_ok = 1;
    }
    rt->threads_started = 1;
    return ONK_RUNNING;
}

static void stop_threads(onk_rt *rt)
{
    pthread_mutex_lock(&rt->sync);
    rt->quit = 1;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (rt->ss[s].go_ok)
            pthread_cond_broadcast(&rt->ss[s].go);
    pthread_mutex_unlock(&rt->sync);
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (rt->ss[s].thread_ok) {
            pthread_join(rt->ss[s].thread, NULL);
            rt->ss[s].thread_ok = 0;
        }
    rt->threads_started = 0;
}

/* One subsystem, simulated clock: an instant is that subsystem's tick, so
 * the calling thread runs it (the subsystem's thread stays idle) with the
 * same checks and log row as begin_instant and end_instant, without the
 * hand-over through condition variables. */
static int run_direct(onk_rt *rt, uint64_t budget)
{
    onk_ss_rt *ss = &rt->ss[0];
    onk_tls_ss = ss; /* its ticks run on this thread */
    int rc = instant_time(rt);
    while (rc == ONK_RUNNING) {
        if (rt->ops && onk_op_between_due(rt) && onk_op_between(rt) == ONK_STOPPED) {
            rc = stop_code(rt);
            break;
        }
        rc = onk_ss_tick(rt, ss);
        if (rt->sink.row) emit_row(rt, rt->now_ns);
        else {
            if (rt->ops) /* the operator's cycle: counted all the same */
                atomic_store_explicit(&rt->steps, atomic_load_explicit(&rt->steps, memory_order_relaxed) + 1,
                                      memory_order_relaxed);
            if (ss->done) row_done(ss); /* (no row to count: the tick path stays short) */
        }
        if (!rt->wd_ok) onk_out_sync(rt); /* else the watchdog thread flushes */
        if (rc == ONK_RUNNING && (ss->def->service || ss->done)) rc = ONK_EXIT_DONE; /* main_done */
        if (rc == ONK_RUNNING && atomic_load(&onk_signal_received)) rc = signal_code(rt);
        if (rc == ONK_RUNNING && atomic_load_explicit(&rt->ext_stop, memory_order_relaxed))
            rc = atomic_load(&rt->ext_stop);
        if (rc != ONK_RUNNING || --budget == 0) break;
        /* instant_time, whose other checks were just made */
        uint64_t t = ss->tick * ss->def->tick_ns;
        if (t >= rt->dur_ns) rc = duration_code(rt);
        else rt->now_ns = t;
    }
    return rc;
}

/* Run up to `budget` lockstep instants; returns ONK_RUNNING or the code.
 * The lines printed on `out` are flushed before it returns. */
static int run_instants(onk_rt *rt, uint64_t budget)
{
    if (!rt->threads_started) return ONK_EXIT_STARTUP;
    if (rt->prog->n_subsystems == 1 && !rt->cfg.realtime) {
        int rc = run_direct(rt, budget);
        onk_out_sync(rt);
        return rc;
    }
    pthread_mutex_lock(&rt->sync);
    if (rt->cfg.realtime && !rt->t0_set) onk_rt_set_t0(rt);
    int rc;
    for (;;) {
        if (rt->ops && onk_op_between_due(rt)) { /* the operator's commands, between instants (threads idle) */
            pthread_mutex_unlock(&rt->sync);
            int st = onk_op_between(rt);
            pthread_mutex_lock(&rt->sync);
            if (st == ONK_STOPPED) {
                rc = stop_code(rt);
                break;
            }
        }
        rt->budget = budget;
        rt->busy = 1;
        rc = begin_instant(rt);
        if (rc == ONK_RUNNING) {
            while (rt->busy)
                pthread_cond_wait(&rt->main_cv, &rt->sync);
            rc = rt->result;
        }
        rt->busy = 0;
        if (rc != ONK_YIELD) break;
        budget = rt->budget; /* the instants still to run */
    }
    pthread_mutex_unlock(&rt->sync);
    onk_out_sync(rt);
    return rc;
}

int onk_rt_step(onk_rt *rt)
{
    return run_instants(rt, 1);
}

/* Real-time clock: every subsystem free-runs on its thread; this thread
 * waits for them (and for signals), then stops the services. */
static int run_free(onk_rt *rt)
{
    if (!rt->threads_started) return ONK_EXIT_STARTUP;
    const onk_program *p = rt->prog;
    pthread_mutex_lock(&rt->sync);
    if (!rt->t0_set) onk_rt_set_t0(rt);
    atomic_store(&rt->stop, ONK_RUNNING);
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->exited = ss->done;
        ss->exit_rc = ss->done ? ONK_EXIT_DONE : ONK_RUNNING;
        if (!ss->done) {
            ss->free_run = 1;
            pthread_cond_signal(&ss->go);
        }
    }
    pthread_mutex_unlock(&rt->sync);
    int all_main = 0;
    for (;;) {
        int all_exited = 1;
        all_main = 1;
        pthread_mutex_lock(&rt->sync);
        for (uint32_t s = 0; s < p->n_subsystems; s++) {
            const onk_ss_rt *ss = &rt->ss[s];
            all_exited &= ss->exited;
            if (!ss->def->service && !(ss->exited && ss->exit_rc == ONK_EXIT_DONE)) all_main = 0;
        }
        pthread_mutex_unlock(&rt->sync);
        if (all_main) onk_request_stop(rt, ONK_EXIT_DONE); /* stops the service subsystems */
        int sig = atomic_load(&onk_signal_received);
        if (sig) onk_request_stop(rt, sig_exit_code(sig));
        if (all_exited) break;
        sem_wait(&rt->doorbell); /* a thread ended, or EINTR: a signal */
    }
    /* Threads idle from here on.  The application's time: the last tick
     * run by a non-service subsystem. */
    rt->now_ns = 0;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        if (!ss->def->service && ss->tick && (ss->tick - 1) * ss->def->tick_ns > rt->now_ns)
            rt->now_ns = (ss->tick - 1) * ss->def->tick_ns;
    }
    int rc = atomic_load(&rt->stop);
    int x = atomic_load(&rt->ext_stop);
    if (x && (rc == ONK_RUNNING || rc == x)) rc = x;
    else if (rc == ONK_RUNNING) rc = all_main ? ONK_EXIT_DONE : duration_code(rt);
    else if (rc >= 128) rc = signal_code(rt);
    return rc;
}

int onk_rt_run(onk_rt *rt)
{
    return rt->cfg.realtime ? run_free(rt) : run_instants(rt, UINT64_MAX);
}

void onk_rt_shutdown(onk_rt *rt)
{
    if (!rt || rt->shut) return;
    rt->shut = 1;
    stop_threads(rt);
    const onk_program *p = rt->prog;
    for (uint32_t i = p->n_tasks; i-- > 0;)
        onk_task_off(rt, &rt->tasks[p->init_order[i]]);
    for (uint32_t i = p->n_tasks; i-- > 0;)
        onk_task_kill(rt, &rt->tasks[p->init_order[i]]);
    atomic_store(&rt->reconfiguring, 0);
    onk_watchdog_stop(rt);
    onk_out_sync(rt);
    if (rt->cfg.realtime) onk_rt_stats(rt);
    fflush(rt->out);
    fflush(rt->err);
}
