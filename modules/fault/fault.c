/*
 * fault.c - test-only fault injection (module fault).
 *
 * Normally a pass-through: every Cycle copies x_in to x_out.  The string
 * modifier `kind` chooses one fault:
 *
 *   none         no fault
 *   init         Init fails ("fault injected: Init fails"): the runtime
 *                calls Kill and the task is not created
 *   hang_init    Init never returns (for the watchdog)
 *   cycle        Cycle fails at the fault's cycles; Error recovers (x_out
 *                has been set to x_in): the task continues
 *   cycle_fatal  Cycle fails; Error does not recover: the task is
 *                suspended and job control applies the job's policy
 *   clear        as cycle_fatal; Clear fails `clear_after` times, then passes
 *   clear_fail   as cycle_fatal; Clear never passes
 *   nan, inf     x_out[elem] = NaN (or +Inf) at the fault's cycles; the
 *                runtime catches it at the copy-out and calls Error, which
 *                recovers (putting x_in back on x_out) only if `recover`
 *   overrun      the Cycle busy-waits `busy` task periods (CLOCK_MONOTONIC)
 *   hang         the Cycle never returns (for the watchdog)
 *   segv, abort  the Cycle crashes: a write through a null pointer
 *                (SIGSEGV), or abort() (SIGABRT)
 *   exit         the Cycle calls exit(0), as a careless library might
 *
 * The fault's cycles: the task's Cycles numbered from 0 since its creation,
 * from `at_cycle` on, `times` of them in a row (times = 0: all of them).
 * An unknown kind, or elem outside x_out, is an Init error.
 *
 * The typed port accessors and the modifier indices come from the
 * generated fault.ports.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "fault.ports.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef enum { F_NONE, F_INIT, F_HANG_INIT, F_CYCLE, F_CYCLE_FATAL, F_CLEAR, F_CLEAR_FAIL, F_NAN, F_INF,
               F_OVERRUN, F_HANG, F_SEGV, F_ABORT, F_EXIT, F_N } fault_kind;

static const char *const KIND[F_N] = { "none", "init", "hang_init", "cycle", "cycle_fatal", "clear",
                                       "clear_fail", "nan", "inf", "overrun", "hang", "segv", "abort", "exit" };

/* A null pointer the compiler cannot see through. */
static volatile double *volatile nowhere = NULL;

typedef struct {
    fault_kind kind;
    uint64_t cycles;    /* Cycle calls so far                     */
    uint32_t clears;    /* Clear calls so far                     */
} fault_state;

static void hang_forever(void)
{
    const struct timespec t = { 1, 0 };
    for (;;)
        nanosleep(&t, NULL);
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* Is the current Cycle (index c) one of the fault's? */
static int active(const onk_ctx *ctx, uint64_t c)
{
    uint64_t at = (uint64_t)onk_mod(ctx, fault_MOD_at_cycle, 0), n = (uint64_t)onk_mod(ctx, fault_MOD_times, 0);
    return c >= at && (n == 0 || c < at + n);
}

static void pass_through(onk_ctx *ctx)
{
    memcpy(fault_x_out(ctx), fault_x_in(ctx), fault_x_out_len(ctx) * sizeof(double));
}

int fault_init(onk_ctx *ctx)
{
    const char *k = onk_mod_str(ctx, fault_MOD_kind);
    fault_kind kind = F_N;
    for (int i = 0; i < F_N; i++)
        if (strcmp(k, KIND[i]) == 0) kind = (fault_kind)i;
    if (kind == F_N)
        return onk_fail(ctx, "unknown kind '%s' (none, init, hang_init, cycle, cycle_fatal, clear, clear_fail, "
                        "nan, inf, overrun, hang, segv, abort, exit)", k);
    if (kind == F_INIT)
        return onk_fail(ctx, "fault injected: Init fails (kind init)");
    if (kind == F_HANG_INIT)
        hang_forever();
    if ((uint32_t)onk_mod(ctx, fault_MOD_elem, 0) >= fault_x_out_len(ctx))
        return onk_fail(ctx, "elem %g is outside x_out (%u elements)", onk_mod(ctx, fault_MOD_elem, 0),
                        fault_x_out_len(ctx));
    fault_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    s->kind = kind;
    ctx->state = s;
    return ONK_OK;
}

int fault_on(onk_ctx *ctx)
{
    (void)ctx;
    return ONK_OK;
}

int fault_cycle(onk_ctx *ctx)
{
    fault_state *s = ctx->state;
    uint64_t c = s->cycles++;
    pass_through(ctx);
    if (!active(ctx, c)) return ONK_OK;
    double *x = fault_x_out(ctx);
    uint32_t e = (uint32_t)onk_mod(ctx, fault_MOD_elem, 0);
    switch (s->kind) {
    case F_CYCLE:
        return onk_fail(ctx, "fault injected: Cycle fails at cycle %llu (recoverable)", (unsigned long long)c);
    case F_CYCLE_FATAL: case F_CLEAR: case F_CLEAR_FAIL:
        return onk_fail(ctx, "fault injected: Cycle fails at cycle %llu", (unsigned long long)c);
    case F_NAN:
        x[e] = NAN;
        return ONK_OK;
    case F_INF:
        x[e] = INFINITY;
        return ONK_OK;
    case F_OVERRUN: {
        double until = now_s() + onk_mod(ctx, fault_MOD_busy, 0) * ctx->dt_s;
        while (now_s() < until) {
        }
        return ONK_OK;
    }
    case F_HANG:
        hang_forever();
        return ONK_OK;
    case F_SEGV:
        *nowhere = 1.0;
        return ONK_OK;
    case F_ABORT:
        abort();
    case F_EXIT:
        exit(0);
    default:
        return ONK_OK;
    }
}

int fault_off(onk_ctx *ctx)
{
    (void)ctx;
    return ONK_OK;
}

int fault_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int fault_error(onk_ctx *ctx)
{
    fault_state *s = ctx->state;
    if (s->kind == F_CYCLE) return ONK_OK;
    if ((s->kind == F_NAN || s->kind == F_INF) && onk_mod(ctx, fault_MOD_recover, 0) != 0) {
        pass_through(ctx);
        return ONK_OK;
    }
    return onk_fail(ctx, "fault injected: not recovered");
}

int fault_clear(onk_ctx *ctx)
{
    fault_state *s = ctx->state;
    s->clears++;
    if (s->kind == F_CLEAR && s->clears > (uint32_t)onk_mod(ctx, fault_MOD_clear_after, 0))
        return ONK_OK;
    if (s->kind == F_CLEAR || s->kind == F_CLEAR_FAIL)
        return onk_fail(ctx, "fault injected: Clear check %u fails", s->clears);
    return ONK_OK;
}
