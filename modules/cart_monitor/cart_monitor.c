/*
 * cart_monitor.c - control quality of a Cartesian move (module
 * cart_monitor).
 *
 * A move is the stretch of cycles with one goal x_goal.  The task stays
 * On across jobs that share it (it is no object sink), so a new move is
 * recognized by a change of x_goal (two moves in a row to the same point
 * count as one).  The bookkeeping is modules/common/onika_monitor.h's
 * (shared with pose_monitor), on one channel: x_err against `tol`.
 * On     starts a move with the next cycle.
 * Cycle  a changed x_goal ends the current move (its line is printed, see
 *        below) and starts a new one at this cycle's time t0.  Then it
 *        accumulates x_track_err^2 (for the RMS over the move) and follows
 *        x_err against the band `tol`: the settle time is from t0 to the
 *        first cycle of the last entry into the band (the error has stayed
 *        in it since).  settled = cart_done and in the band for at least
 *        `window` s.
 * Off    ends the current move (prints its line) and clears settled.
 * The line, on stdout:
 *   onika: quality TASK: goal [x, y, z] settle_time T s final_error E m rms_error R m
 * final_error = the last x_err; rms_error = RMS of x_track_err over the
 * move's cycles; settle_time nan if the error was not in the band at the
 * end.  Printing happens once per move (no allocation).
 */
#include "cart_monitor.ports.h"

#include "../common/onika_monitor.h"

#include <stdio.h>
#include <stdlib.h>

/* Print the figures of the current move, if it has any cycle. */
static void end_move(const onk_ctx *ctx, onk_move *m)
{
    if (!m->count) return;
    printf("onika: quality %s: goal [%g, %g, %g] settle_time %.4f s final_error %.6g m rms_error %.6g m\n",
           ctx->task->name, m->goal[0], m->goal[1], m->goal[2], onk_move_settle_time(m), m->last_err[0],
           onk_move_rms(m, 0));
    fflush(stdout);
    m->count = 0;
}

int cart_monitor_init(onk_ctx *ctx)
{
    onk_move *m = calloc(1, sizeof *m);
    if (!m) return onk_fail(ctx, "out of memory");
    ctx->state = m;
    return ONK_OK;
}

int cart_monitor_on(onk_ctx *ctx)
{
    onk_move *m = ctx->state;
    m->count = 0; /* the first Cycle starts a move */
    return ONK_OK;
}

int cart_monitor_cycle(onk_ctx *ctx)
{
    onk_move *m = ctx->state;
    const double *goal = cart_monitor_x_goal(ctx);
    double tol = onk_mod(ctx, cart_monitor_MOD_tol, 0), window = onk_mod(ctx, cart_monitor_MOD_window, 0);
    if (onk_move_is_new(m, goal, 3)) {
        end_move(ctx, m);
        onk_move_start(m, ctx->time_s, goal, 3, 1);
    }
    onk_move_sample(m, ctx->time_s, cart_monitor_x_err(ctx), cart_monitor_x_track_err(ctx), &tol);
    cart_monitor_settled(ctx)[0] = onk_move_settled(m, cart_monitor_cart_done(ctx)[0], ctx->time_s, window);
    return ONK_OK;
}

int cart_monitor_off(onk_ctx *ctx)
{
    end_move(ctx, ctx->state);
    cart_monitor_settled(ctx)[0] = 0;
    return ONK_OK;
}

int cart_monitor_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int cart_monitor_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int cart_monitor_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
