/*
 * timer.c - raise timer_done once a duration has passed since the job
 * started (module timer).
 *
 * On     t0 = the On time; the duration (object modifier) is read each cycle.
 * Cycle  timer_done = (t - t0 + 1e-9 >= duration); the 1e-9 s slack absorbs
 *        the rounding of tick times computed from integer nanoseconds.
 * Off    clears timer_done.  This matters: the timer cycles at its own rate
 *        (e.g. every 5th base tick), so after the next On the job's
 *        post-condition may be evaluated before the timer's first Cycle; it
 *        must then see false, not the previous job's true.
 *
 * Port and modifier indices come from the generated timer.ports.h.  No
 * state is needed beyond t0, kept in a small struct.
 */
#include "timer.ports.h"

#include <stdlib.h>

#define TIMER_TIME_SLACK 1e-9 /* s */

typedef struct {
    double t0;  /* time of On (s) */
} timer_state;

int timer_init(onk_ctx *ctx)
{
    timer_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    return ONK_OK;
}

int timer_on(onk_ctx *ctx)
{
    timer_state *s = ctx->state;
    s->t0 = ctx->time_s;
    return ONK_OK;
}

int timer_cycle(onk_ctx *ctx)
{
    timer_state *s = ctx->state;
    double duration = onk_mod(ctx, timer_MOD_duration, 0);
    timer_timer_done(ctx)[0] = ctx->time_s - s->t0 + TIMER_TIME_SLACK >= duration;
    return ONK_OK;
}

int timer_off(onk_ctx *ctx)
{
    timer_timer_done(ctx)[0] = 0;
    return ONK_OK;
}

int timer_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int timer_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* no routine fails */
int timer_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
