/*
 * cart_monitor.c - control quality of a Cartesian move (module
 * cart_monitor).
 *
 * A move is the stretch of cycles with one goal x_goal.  The task stays
 * On across jobs that share it (it is no object sink), so a new move is
 * recognized by a change of x_goal (two moves in a row to the same point
 * count as one).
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

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
    double t0;          /* time of On (s)                                   */
    double t_in;        /* time of the first cycle of the current stay in the band */
    int in_band;        /* x_err < tol since t_in                           */
    double sum_sq;      /* sum of x_track_err^2                             */
    unsigned long count;/* cycles                                           */
    double last_err;    /* last x_err                                       */
    double goal[3];     /* x_goal of the current move                       */
} monitor_state;

/* Start a move at time t towards goal. */
static void start_move(monitor_state *s, double t, const double *goal)
{
    s->t0 = t;
    s->t_in = t;
    s->in_band = 0;
    s->sum_sq = 0;
    s->count = 0;
    s->last_err = NAN;
    for (int i = 0; i < 3; i++) s->goal[i] = goal[i];
}

/* Print the figures of the current move, if it has any cycle. */
static void end_move(const onk_ctx *ctx, monitor_state *s)
{
    if (!s->count) return;
    double rms = sqrt(s->sum_sq / (double)s->count);
    double settle = s->in_band ? s->t_in - s->t0 : NAN; /* nan: not settled */
    printf("onika: quality %s: goal [%g, %g, %g] settle_time %.4f s final_error %.6g m rms_error %.6g m\n",
           ctx->task->name, s->goal[0], s->goal[1], s->goal[2], settle, s->last_err, rms);
    fflush(stdout);
    s->count = 0;
}

int cart_monitor_init(onk_ctx *ctx)
{
    monitor_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    return ONK_OK;
}

int cart_monitor_on(onk_ctx *ctx)
{
    monitor_state *s = ctx->state;
    s->count = 0; /* the first Cycle starts a move */
    return ONK_OK;
}

int cart_monitor_cycle(onk_ctx *ctx)
{
    monitor_state *s = ctx->state;
    double err = cart_monitor_x_err(ctx)[0];
    double track = cart_monitor_x_track_err(ctx)[0];
    const double *goal = cart_monitor_x_goal(ctx);
    double tol = onk_mod(ctx, cart_monitor_MOD_tol, 0), window = onk_mod(ctx, cart_monitor_MOD_window, 0);
    if (!s->count || goal[0] != s->goal[0] || goal[1] != s->goal[1] || goal[2] != s->goal[2]) {
        end_move(ctx, s);
        start_move(s, ctx->time_s, goal);
    }
    s->sum_sq += track * track;
    s->count++;
    s->last_err = err;
    if (err < tol) {
        if (!s->in_band) s->t_in = ctx->time_s;
        s->in_band = 1;
    } else {
        s->in_band = 0; /* NaN is outside, too */
    }
    uint8_t done = cart_monitor_cart_done(ctx)[0];
    cart_monitor_settled(ctx)[0] =
        done && s->in_band && ctx->time_s - s->t_in + 1e-9 >= window;
    return ONK_OK;
}

int cart_monitor_off(onk_ctx *ctx)
{
    monitor_state *s = ctx->state;
    end_move(ctx, s);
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
