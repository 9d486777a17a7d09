/*
 * onk_clock.c - the real-time clock (onika.h, CLOCKS, "--realtime"):
 * absolute sleeps on CLOCK_MONOTONIC from one common origin, cut in slices
 * so that a stop is seen, the lateness histogram and overruns of each
 * subsystem, and the statistics printed at exit.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_clock.h"

#include <time.h>


static struct timespec ts_add(struct timespec a, uint64_t ns)
{
    uint64_t total = (uint64_t)a.tv_nsec + ns % 1000000000u;
    a.tv_sec += (time_t)(ns / 1000000000u + total / 1000000000u);
    a.tv_nsec = (long)(total % 1000000000u);
    return a;
}

static int64_t ts_diff_ns(struct timespec a, struct timespec b) /* a - b */
{
    return (int64_t)(a.tv_sec - b.tv_sec) * 1000000000 + (a.tv_nsec - b.tv_nsec);
}

/* The common time origin of every subsystem's ticks (threads idle). */
void onk_rt_set_t0(onk_rt *rt)
{
    clock_gettime(CLOCK_MONOTONIC, &rt->t0);
    rt->t0_set = 1;
}

/* Longest single sleep: a stop request (another subsystem failed or ended
 * the application) is seen within this time even by a slow subsystem. */
#define ONK_SLEEP_SLICE_NS 20000000u

/* Sleep until t0 + t_ns (absolute, CLOCK_MONOTONIC); record subsystem ss's
 * lateness.  Returns -1, without recording, if a signal arrived or a stop
 * was requested first. */
int onk_ss_wait(onk_rt *rt, onk_ss_rt *ss, uint64_t t_ns)
{
    struct timespec target = ts_add(rt->t0, t_ns), now;
    for (;;) {
        if (atomic_load(&onk_signal_received) || atomic_load(&rt->stop) != ONK_RUNNING) return -1;
        clock_gettime(CLOCK_MONOTONIC, &now);
        int64_t left = ts_diff_ns(target, now);
        if (left <= 0) break;
        struct timespec wake = left > (int64_t)ONK_SLEEP_SLICE_NS ? ts_add(now, ONK_SLEEP_SLICE_NS) : target;
        int r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, NULL);
        if (r == 0 && left <= (int64_t)ONK_SLEEP_SLICE_NS) {
            clock_gettime(CLOCK_MONOTONIC, &now);
            break;
        }
        /* EINTR (a signal: checked above) or a slice ended: loop */
    }
    int64_t late = ts_diff_ns(now, target);
    if (late < 0) late = 0;
    uint64_t bin = (uint64_t)late / 1000u;
    uint32_t *h = &ss->hist[bin < ONK_HIST_BINS ? bin : ONK_HIST_BINS];
    __atomic_store_n(h, *h + 1, __ATOMIC_RELAXED); /* the operator's status reads it from its thread */
    ss->lat_n++;
    ss->lat_sum_ns += (uint64_t)late;
    if ((uint64_t)late > ss->lat_max_ns) ss->lat_max_ns = (uint64_t)late;
    return 0;
}

/* After a tick: an overrun if the work ended after the next tick's time. */
void onk_ss_after_tick(onk_rt *rt, onk_ss_rt *ss, uint64_t next_ns)
{
    struct timespec now, next = ts_add(rt->t0, next_ns);
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (ts_diff_ns(now, next) > 0) ss->overruns++;
}

/* "N ticks, M overruns, lateness mean ..., p99 ..., max ..." for the
 * subsystems s0 .. s1-1 together. */
static void stats_line(onk_rt *rt, const char *what, uint32_t s0, uint32_t s1)
{
    uint64_t n = 0, sum = 0, max = 0, over = 0;
    for (uint32_t s = s0; s < s1; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        n += ss->lat_n;
        sum += ss->lat_sum_ns;
        if (ss->lat_max_ns > max) max = ss->lat_max_ns;
        over += ss->overruns;
    }
    if (n == 0) {
        fprintf(rt->err, "onika: realtime:%s no tick run\n", what);
        return;
    }
    uint64_t want = (n * 99 + 99) / 100, cum = 0; /* ceil(0.99 n) */
    uint32_t b;
    for (b = 0; b < ONK_HIST_BINS; b++) {
        for (uint32_t s = s0; s < s1; s++) cum += rt->ss[s].hist[b];
        if (cum >= want) break;
    }
    char p99[48];
    if (b < ONK_HIST_BINS)
        snprintf(p99, sizeof p99, "%u us", b + 1);
    else
        snprintf(p99, sizeof p99, ">%u us", ONK_HIST_BINS);
    fprintf(rt->err, "onika: realtime:%s %llu ticks, %llu overruns, lateness mean %.1f us, p99 %s, max %.1f us\n",
            what, (unsigned long long)n, (unsigned long long)over, (double)sum / (double)n / 1e3, p99,
            (double)max / 1e3);
}

/* At shutdown (threads stopped): every subsystem's ticks together, then,
 * with several subsystems, each one's. */
void onk_rt_stats(onk_rt *rt)
{
    uint32_t n = rt->prog->n_subsystems;
    stats_line(rt, "", 0, n);
    for (uint32_t s = 0; n > 1 && s < n; s++) {
        char what[128];
        snprintf(what, sizeof what, " subsystem %s:", rt->ss[s].def->name);
        stats_line(rt, what, s, s + 1);
    }
    /* Tasks whose Cycle took longer than their period. */
    for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
        const onk_task_rt *ts = &rt->tasks[t];
        if (!ts->overruns) continue;
        uint64_t per = rt->prog->subsystems[ts->def->subsystem].tick_ns * (ts->def->divisor ? ts->def->divisor : 1);
        fprintf(rt->err, "onika: realtime: task %s: %llu overruns (Cycle longer than its period %.3f ms), "
                "longest Cycle %.3f ms\n", ts->def->name, (unsigned long long)ts->overruns, (double)per / 1e6,
                (double)ts->cycle_max_ns / 1e6);
    }
}

