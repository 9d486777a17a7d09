/*
 * onk_watchdog.c - the monitor thread (onika.h, WATCHDOG): how long each
 * task has been in its current routine, the trip that ends a program whose
 * routine does not return (exit 6), and the periodic flush of `out`.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_watchdog.h"
#include "onk_say.h"
#include "onk_task.h"

#include <math.h>
#include <string.h>
#include <unistd.h>


#define ONK_WD_POLL_NS 10000000u                /* checks every 10 ms           */
#define ONK_WD_SLOW_NS (30ull * 1000000000u)    /* default limit of Init, Kill  */
#define ONK_WD_MIN_NS 1000000000u               /* default: at least 1 s        */

/* How long routine r of task ts may run. */
static uint64_t wd_limit_ns(const onk_rt *rt, const onk_task_rt *ts, int r)
{
    if (rt->cfg.watchdog_s > 0) return (uint64_t)llround(rt->cfg.watchdog_s * 1e9);
    if (r == ONK_R_INIT || r == ONK_R_KILL) return ONK_WD_SLOW_NS;
    uint64_t l = 100u * onk_period_ns(rt, ts);
    return l < ONK_WD_MIN_NS ? ONK_WD_MIN_NS : l;
}

/* One line on the error stream, even if the hung thread holds its lock. */
static void wd_say(onk_rt *rt, const char *line)
{
    if (ftrylockfile(rt->err) == 0) {
        fputs(line, rt->err);
        fflush(rt->err);
        funlockfile(rt->err);
    } else {
        ssize_t w = write(2, line, strlen(line));
        (void)w;
    }
}

/* A routine does not return.  Its thread can be neither joined nor safely
 * cancelled, and any other routine called now could race with it should it
 * return, so no more module code runs: stop the other threads' ticking,
 * flush the log (whole rows: each is written under log_lock), say why, and
 * end the process with ONK_EXIT_WATCHDOG (no Off, no Kill). */
static void watchdog_trip(onk_rt *rt, const onk_task_rt *ts, int r, uint64_t in_ns, uint64_t limit_ns)
{
    onk_request_stop(rt, ONK_EXIT_WATCHDOG);
    char line[768];
    snprintf(line, sizeof line,
             "onika: watchdog: task %s (subsystem %s) has been in its %s routine for %.3f s (limit %.3f s): "
             "it does not return\n",
             ts->def->name, rt->prog->subsystems[ts->def->subsystem].name, onk_routine_name[r], (double)in_ns / 1e9,
             (double)limit_ns / 1e9);
    wd_say(rt, line);
    if (rt->sink.flush) rt->sink.flush(rt->sink.user); /* the run log: whole rows */
    if (pthread_mutex_trylock(&rt->out_lock) == 0) { /* no module code runs under it */
        onk_out_flush_locked(rt);
        pthread_mutex_unlock(&rt->out_lock);
    }
    snprintf(line, sizeof line,
             "onika: %s: stopped by the watchdog: task %s hangs in %s; no Off or Kill after a hang, log flushed "
             "(exit %d)\n",
             rt->prog->name ? rt->prog->name : "application", ts->def->name, onk_routine_name[r], ONK_EXIT_WATCHDOG);
    wd_say(rt, line);
    _exit(ONK_EXIT_WATCHDOG);
}

/* The monitor thread.  Each poll it samples every task's `wd` (the number
 * of the routine entry in progress, or 0): an entry seen again is timed
 * from the poll that first saw it, with this thread's clock, so the tick
 * path calls no clock for the watchdog.  The time is at most one poll
 * short of the truth, never longer: a routine is never said to hang before
 * it has run for its limit.  It also flushes the lines waiting in `out`
 * (never waiting for its lock: a hung routine may hold it). */
static void *wd_main(void *arg)
{
    onk_rt *rt = arg;
    const struct timespec poll = { 0, ONK_WD_POLL_NS };
    while (!atomic_load(&rt->wd_quit)) {
        nanosleep(&poll, NULL); /* EINTR (a signal): just an earlier check */
        uint64_t now = onk_mono_ns();
        for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
            onk_task_rt *ts = &rt->tasks[t];
            uint64_t w = atomic_load_explicit(&ts->wd, memory_order_relaxed);
            if (w != ts->wd_seen) {
                ts->wd_seen = w;
                ts->wd_since_ns = now;
                continue;
            }
            if (!w) continue;
            int r = (int)(w & 7u);
            uint64_t limit = wd_limit_ns(rt, ts, r);
            if (now - ts->wd_since_ns > limit)
                watchdog_trip(rt, ts, r, now - ts->wd_since_ns, limit);
        }
        if (atomic_load_explicit(&rt->out_pending, memory_order_relaxed) &&
            pthread_mutex_trylock(&rt->out_lock) == 0) {
            onk_out_flush_locked(rt);
            pthread_mutex_unlock(&rt->out_lock);
        }
    }
    return NULL;
}

void onk_watchdog_start(onk_rt *rt)
{
    if (rt->wd_ok || rt->cfg.watchdog_s < 0) return;
    atomic_store(&rt->wd_quit, 0);
    for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
        rt->tasks[t].wd_seen = 0;
        rt->tasks[t].wd_since_ns = 0;
    }
    if (pthread_create(&rt->wd_thread, NULL, wd_main, rt) != 0) {
        fprintf(rt->err, "onika: warning: cannot start the watchdog thread: running without it\n");
        return;
    }
    rt->wd_ok = 1;
}

void onk_watchdog_stop(onk_rt *rt)
{
    if (!rt->wd_ok) return;
    atomic_store(&rt->wd_quit, 1);
    pthread_join(rt->wd_thread, NULL);
    rt->wd_ok = 0;
}

size_t onk_rt_where(const onk_rt *rt, char *buf, size_t cap)
{
    const onk_ss_rt *mine = onk_tls_ss;
    const onk_task_rt *ts = NULL;
    int r = 0;
    for (uint32_t t = 0; t < rt->prog->n_tasks && !ts; t++) {
        const onk_task_rt *c = &rt->tasks[t];
        if (mine && c->def->subsystem != mine->index) continue;
        uint64_t w = atomic_load_explicit(&c->wd, memory_order_relaxed);
        if (w) ts = c, r = (int)(w & 7u);
    }
    size_t n = 0;
    const onk_ss_rt *ss = ts ? &rt->ss[ts->def->subsystem] : mine;
    if (ts) {
        n += onk_put_str(buf + n, cap - n, "in task ");
        n += onk_put_str(buf + n, cap - n, ts->def->name);
        n += onk_put_str(buf + n, cap - n, " (subsystem ");
        n += onk_put_str(buf + n, cap - n, ss->def->name);
        n += onk_put_str(buf + n, cap - n, "), in its ");
        n += onk_put_str(buf + n, cap - n, onk_routine_name[r]);
        n += onk_put_str(buf + n, cap - n, " routine");
    } else {
        n += onk_put_str(buf + n, cap - n, "outside every task's routine");
    }
    if (ss && cap - n > 64) {
        n += onk_put_str(buf + n, cap - n, ", at t=");
        n += onk_put_time(buf + n, cap - n, ss->tick * ss->def->tick_ns);
        n += onk_put_str(buf + n, cap - n, " s, cycle ");
        n += onk_put_u64(buf + n, ss->tick);
    }
    buf[n < cap ? n : cap - 1] = 0;
    return n;
}
