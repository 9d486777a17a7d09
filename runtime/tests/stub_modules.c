/*
 * stub_modules.c - toy control modules for the runtime's tests.  Each module
 * NAME provides the seven routines NAME_init ... NAME_clear (seed 3.4) and
 * records what it observed in g_probe / g_trace.
 */
#define _POSIX_C_SOURCE 200809L
#include "stub.h"

#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

char g_trace[TRACE_MAX];
const onk_rt *g_rt;
probes_t g_probe;

void probes_reset(void)
{
    memset(&g_probe, 0, sizeof g_probe);
    g_trace[0] = 0;
    g_rt = NULL;
}

/* Subsystem threads may trace at the same time. */
static pthread_mutex_t trace_lock = PTHREAD_MUTEX_INITIALIZER;
static void trace(const onk_ctx *ctx, const char *op)
{
    pthread_mutex_lock(&trace_lock);
    size_t n = strlen(g_trace);
    snprintf(g_trace + n, sizeof g_trace - n, "%s.%s ", ctx->task->name, op);
    pthread_mutex_unlock(&trace_lock);
}

/* Routines that only trace. */
#define TRACE_ONLY(NAME, OP) int NAME##_##OP(onk_ctx *ctx) { trace(ctx, #OP); return ONK_OK; }

/* ---------------- counter: out-var n += step ---------------- */
typedef struct { int64_t n; } counter_state;

int counter_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    counter_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    return ONK_OK;
}
TRACE_ONLY(counter, on)
int counter_cycle(onk_ctx *ctx)
{
    counter_state *s = ctx->state;
    int64_t *n = ONK_PORT(ctx, 0, int64_t);
    s->n += (int64_t)onk_mod(ctx, 0, 0);
    *n = s->n;
    if (g_rt) { /* the global table must not see the new value before copy-out */
        int64_t global;
        memcpy(&global, onk_rt_var(g_rt, ctx->task->ports[0].var), sizeof global);
        __atomic_fetch_add(&g_probe.counter_checks, 1, __ATOMIC_RELAXED); /* counters of several threads */
        if (global == *n) __atomic_fetch_add(&g_probe.counter_violations, 1, __ATOMIC_RELAXED);
    }
    return ONK_OK;
}
TRACE_ONLY(counter, off)
int counter_kill(onk_ctx *ctx)
{
    trace(ctx, "kill");
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}
int counter_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(counter, clear)

/* ---------------- follower: seen = src (in-var) ---------------- */
TRACE_ONLY(follower, init)
TRACE_ONLY(follower, on)
int follower_cycle(onk_ctx *ctx)
{
    int64_t *src = ONK_PORT(ctx, 0, int64_t);
    ONK_PORT(ctx, 1, int64_t)[0] = *src;
    *src = -999; /* scribbling on a local in-var must never reach the global table */
    return ONK_OK;
}
TRACE_ONLY(follower, off)
TRACE_ONLY(follower, kill)
int follower_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(follower, clear)

/* ---------------- cproducer: out-const ndof, gain ---------------- */
int cproducer_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    ONK_PORT(ctx, 0, uint32_t)[0] = (uint32_t)onk_mod(ctx, 0, 0);
    ONK_PORT(ctx, 1, double)[0] = onk_mod(ctx, 1, 0);
    return ONK_OK;
}
TRACE_ONLY(cproducer, on)
int cproducer_cycle(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
TRACE_ONLY(cproducer, off)
TRACE_ONLY(cproducer, kill)
int cproducer_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(cproducer, clear)

/* ---------------- cconsumer: in-const ndof, gain; out-var q[ndof] ---------------- */
int cconsumer_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    g_probe.cons_ndof = (int32_t)ONK_PORT(ctx, 0, uint32_t)[0];
    g_probe.cons_gain = ONK_PORT(ctx, 1, double)[0];
    g_probe.cons_qlen = ctx->port_len[2];
    g_probe.cons_wlen = ctx->mod_len[0];
    for (uint32_t i = 0; i < ctx->mod_len[0]; i++)
        g_probe.cons_wsum += onk_mod(ctx, 0, i);
    return ONK_OK;
}
TRACE_ONLY(cconsumer, on)
int cconsumer_cycle(onk_ctx *ctx)
{
    double gain = ONK_PORT(ctx, 1, double)[0]; /* in-const stays in the local table */
    double *q = ONK_PORT(ctx, 2, double);
    for (uint32_t i = 0; i < ctx->port_len[2]; i++)
        q[i] = gain * (double)(i + 1);
    return ONK_OK;
}
TRACE_ONLY(cconsumer, off)
TRACE_ONLY(cconsumer, kill)
int cconsumer_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(cconsumer, clear)

/* ---------------- badinit: init allocates, then fails ---------------- */
int badinit_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    ctx->state = malloc(64);
    return onk_fail(ctx, "no device on port %d", 3);
}
TRACE_ONLY(badinit, on)
int badinit_cycle(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
TRACE_ONLY(badinit, off)
int badinit_kill(onk_ctx *ctx)
{
    trace(ctx, "kill");
    if (ctx->state) g_probe.badinit_kill_with_state++;
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}
int badinit_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(badinit, clear)

/* ---------------- flaky: modifiers fail_at, recover, clear_after ---------------- */
typedef struct { int clears; } flaky_state;
int flaky_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    ctx->state = calloc(1, sizeof(flaky_state));
    return ctx->state ? ONK_OK : onk_fail(ctx, "out of memory");
}
int flaky_on(onk_ctx *ctx)
{
    trace(ctx, "on");
    if (onk_mod(ctx, 3, 0) != 0)
        return onk_fail(ctx, "cannot enable motor");
    return ONK_OK;
}
int flaky_cycle(onk_ctx *ctx)
{
    ONK_PORT(ctx, 0, int64_t)[0] += 1;
    if ((double)ctx->tick == onk_mod(ctx, 0, 0))
        return onk_fail(ctx, "sensor glitch at tick %llu", (unsigned long long)ctx->tick);
    return ONK_OK;
}
TRACE_ONLY(flaky, off)
int flaky_kill(onk_ctx *ctx)
{
    trace(ctx, "kill");
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}
int flaky_error(onk_ctx *ctx)
{
    trace(ctx, "error");
    g_probe.flaky_errors++;
    return onk_mod(ctx, 1, 0) != 0 ? ONK_OK : ONK_ERR;
}
int flaky_clear(onk_ctx *ctx)
{
    trace(ctx, "clear");
    g_probe.flaky_clears++;
    flaky_state *s = ctx->state;
    if (++s->clears <= (int)onk_mod(ctx, 2, 0))
        return onk_fail(ctx, "still broken (clear %d)", s->clears);
    return ONK_OK;
}

/* ---------------- guard: critical task, out-var count ---------------- */
TRACE_ONLY(guard, init)
TRACE_ONLY(guard, on)
int guard_cycle(onk_ctx *ctx)
{
    ONK_PORT(ctx, 0, int64_t)[0] += 1;
    if (onk_reconfiguring(ctx)) {
        g_probe.guard_flag_cycles++;
        g_probe.guard_flag_tick = ctx->tick;
    }
    return ONK_OK;
}
TRACE_ONLY(guard, off)
TRACE_ONLY(guard, kill)
int guard_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(guard, clear)

/* ---------------- target: modifier goal[2]; out-var pos[2], at_goal ---------------- */
int target_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    g_probe.target_init_goal[0] = onk_mod(ctx, 0, 0);
    g_probe.target_init_goal[1] = onk_mod(ctx, 0, 1);
    return ONK_OK;
}
int target_on(onk_ctx *ctx)
{
    trace(ctx, "on");
    if (g_probe.target_n_on < 8) {
        g_probe.target_on_goal[g_probe.target_n_on][0] = onk_mod(ctx, 0, 0);
        g_probe.target_on_goal[g_probe.target_n_on][1] = onk_mod(ctx, 0, 1);
    }
    g_probe.target_n_on++;
    snprintf(g_probe.target_label, sizeof g_probe.target_label, "%s", onk_mod_str(ctx, 1));
    return ONK_OK;
}
int target_cycle(onk_ctx *ctx)
{
    double *pos = ONK_PORT(ctx, 0, double);
    pos[0] = onk_mod(ctx, 0, 0);
    pos[1] = onk_mod(ctx, 0, 1);
    ONK_PORT(ctx, 1, uint8_t)[0] = 1;
    return ONK_OK;
}
int target_off(onk_ctx *ctx)
{
    trace(ctx, "off");
    ONK_PORT(ctx, 1, uint8_t)[0] = 0; /* final value: not at a goal any more */
    return ONK_OK;
}
TRACE_ONLY(target, kill)
int target_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(target, clear)

/* ---------------- waiter: aperiodic, records its ticks ---------------- */
TRACE_ONLY(waiter, init)
TRACE_ONLY(waiter, on)
int waiter_cycle(onk_ctx *ctx)
{
    if (g_probe.waiter_n < 32) g_probe.waiter_ticks[g_probe.waiter_n] = ctx->tick;
    g_probe.waiter_n++;
    return ONK_OK;
}
TRACE_ONLY(waiter, off)
TRACE_ONLY(waiter, kill)
int waiter_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(waiter, clear)

/* ---------------- sigraiser: modifiers at, sig ---------------- */
TRACE_ONLY(sigraiser, init)
TRACE_ONLY(sigraiser, on)
int sigraiser_cycle(onk_ctx *ctx)
{
    if ((double)ctx->tick == onk_mod(ctx, 0, 0))
        raise((int)onk_mod(ctx, 1, 0));
    return ONK_OK;
}
TRACE_ONLY(sigraiser, off)
TRACE_ONLY(sigraiser, kill)
int sigraiser_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(sigraiser, clear)

/* ---------------- accum: out-both x ---------------- */
int accum_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    ONK_PORT(ctx, 0, int64_t)[0] = (int64_t)onk_mod(ctx, 0, 0); /* initial value */
    return ONK_OK;
}
TRACE_ONLY(accum, on)
int accum_cycle(onk_ctx *ctx) { ONK_PORT(ctx, 0, int64_t)[0] += 1; return ONK_OK; }
TRACE_ONLY(accum, off)
TRACE_ONLY(accum, kill)
int accum_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(accum, clear)

/* ---------------- mirror: in-both x -> out-var y ---------------- */
int mirror_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    g_probe.mirror_init_x = ONK_PORT(ctx, 0, int64_t)[0];
    return ONK_OK;
}
TRACE_ONLY(mirror, on)
int mirror_cycle(onk_ctx *ctx) { ONK_PORT(ctx, 1, int64_t)[0] = ONK_PORT(ctx, 0, int64_t)[0]; return ONK_OK; }
TRACE_ONLY(mirror, off)
TRACE_ONLY(mirror, kill)
int mirror_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(mirror, clear)

/* ---------------- lagcheck: in-var other (i64 tick count of another subsystem) ----------------
 * Modifiers own_ms, other_ms (the two base ticks) and other_total (the other
 * counter's final value).  In lockstep simulated time, at this task's tick
 * time t the other subsystem has run every tick scheduled before t, and
 * maybe (concurrently) the one at t: other in [ceil(t/T), floor(t/T) + 1],
 * both clamped to other_total.  Anything else means one subsystem ran ahead
 * of the other. */
TRACE_ONLY(lagcheck, init)
TRACE_ONLY(lagcheck, on)
int lagcheck_cycle(onk_ctx *ctx)
{
    int64_t seen = ONK_PORT(ctx, 0, int64_t)[0];
    int64_t own = (int64_t)onk_mod(ctx, 0, 0), other = (int64_t)onk_mod(ctx, 1, 0);
    int64_t total = (int64_t)onk_mod(ctx, 2, 0);
    int64_t t = (int64_t)ctx->tick * own;
    int64_t lo = (t + other - 1) / other, hi = t / other + 1;
    lo = lo < total ? lo : total;
    hi = hi < total ? hi : total;
    uint32_t s = ctx->task->subsystem < 2 ? ctx->task->subsystem : 1;
    g_probe.lag_checks[s]++;
    if (seen < lo || seen > hi) g_probe.lag_bad[s]++;
    return ONK_OK;
}
TRACE_ONLY(lagcheck, off)
TRACE_ONLY(lagcheck, kill)
int lagcheck_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(lagcheck, clear)

/* ---------------- where: out-var n += 1; records the threads it runs on ---------------- */
int where_init(onk_ctx *ctx)
{
    trace(ctx, "init");
    uint32_t s = ctx->task->subsystem < 2 ? ctx->task->subsystem : 1;
    g_probe.where_init_thread[s] = pthread_self();
    return ONK_OK;
}
TRACE_ONLY(where, on)
int where_cycle(onk_ctx *ctx)
{
    uint32_t s = ctx->task->subsystem < 2 ? ctx->task->subsystem : 1;
    pthread_t me = pthread_self();
    if (g_probe.where_cycles[s] == 0) g_probe.where_cycle_thread[s] = me;
    else if (!pthread_equal(me, g_probe.where_cycle_thread[s])) g_probe.where_moved[s]++;
    g_probe.where_cycles[s]++;
    ONK_PORT(ctx, 0, int64_t)[0] += 1;
    return ONK_OK;
}
TRACE_ONLY(where, off)
TRACE_ONLY(where, kill)
int where_error(onk_ctx *ctx) { trace(ctx, "error"); return ONK_ERR; }
TRACE_ONLY(where, clear)

/* The module tables, as generated code would emit them. */
const onk_module mod_counter = ONK_MODULE_TABLE(counter);
const onk_module mod_follower = ONK_MODULE_TABLE(follower);
const onk_module mod_cproducer = ONK_MODULE_TABLE(cproducer);
const onk_module mod_cconsumer = ONK_MODULE_TABLE(cconsumer);
const onk_module mod_badinit = ONK_MODULE_TABLE(badinit);
const onk_module mod_flaky = ONK_MODULE_TABLE(flaky);
const onk_module mod_guard = ONK_MODULE_TABLE(guard);
const onk_module mod_target = ONK_MODULE_TABLE(target);
const onk_module mod_waiter = ONK_MODULE_TABLE(waiter);
const onk_module mod_sigraiser = ONK_MODULE_TABLE(sigraiser);
const onk_module mod_accum = ONK_MODULE_TABLE(accum);
const onk_module mod_mirror = ONK_MODULE_TABLE(mirror);
const onk_module mod_lagcheck = ONK_MODULE_TABLE(lagcheck);
const onk_module mod_where = ONK_MODULE_TABLE(where);
/* test-only modules of tests/parallel/modules (compiled in by the Makefile) */
const onk_module mod_stamp_writer = ONK_MODULE_TABLE(stamp_writer);
const onk_module mod_stamp_checker = ONK_MODULE_TABLE(stamp_checker);
const onk_module mod_fault = ONK_MODULE_TABLE(fault);
