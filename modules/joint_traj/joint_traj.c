/*
 * joint_traj.c - joint trajectory generator (module joint_traj).
 *
 * On     the move starts from the measured position q (the runtime copies
 *        in-vars before On) at t0 = the On time; the goal is the object
 *        modifier `goal` (NDOF values, or one value for every joint),
 *        clamped to [q_min, q_max]; the duration is read from `duration`.
 * Cycle  s = clamp((t - t0) / duration, 0, 1) and the quintic blend
 *            b(s) = 10 s^3 - 15 s^4 + 6 s^5      (b' = b'' = 0 at s = 0, 1)
 *        give q_ref = start + (goal - start) b(s) and
 *        qd_ref = (goal - start) b'(s) / duration;  traj_done = (s >= 1).
 *        (t - t0) gets 1e-9 s of slack so that the last tick of the move,
 *        whose time is computed from integer nanoseconds, counts as done.
 * Off    clears traj_done: the flag describes the running move, and a stale
 *        true must not end the next job before this task has cycled.
 *
 * The typed port accessors and the modifier indices come from the
 * generated joint_traj.ports.h.
 */
#include "joint_traj.ports.h"

#include <stdlib.h>

#define JOINT_TRAJ_TIME_SLACK 1e-9 /* s */

typedef struct {
    uint32_t ndof;
    double t0;          /* time of On (s)                                   */
    double duration;    /* s, > 0                                            */
    double *start;      /* [ndof] position at On                             */
    double *delta;      /* [ndof] clamped goal - start                       */
} traj_state;

int joint_traj_init(onk_ctx *ctx)
{
    uint32_t n = joint_traj_q_len(ctx);
    if ((uint32_t)joint_traj_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", joint_traj_NDOF(ctx)[0], n);
    traj_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->ndof = n;
    s->start = calloc(n, sizeof *s->start);
    s->delta = calloc(n, sizeof *s->delta);
    if (!s->start || !s->delta) return onk_fail(ctx, "out of memory");
    return ONK_OK;
}

int joint_traj_on(onk_ctx *ctx)
{
    traj_state *s = ctx->state;
    const double *q = joint_traj_q(ctx);
    const double *q_min = joint_traj_q_min(ctx);
    const double *q_max = joint_traj_q_max(ctx);
    uint32_t glen = ctx->mod_len[joint_traj_MOD_goal];
    if (glen != 1 && glen != s->ndof)
        return onk_fail(ctx, "goal has %u values, the arm has %u joints", glen, s->ndof);

    s->duration = onk_mod(ctx, joint_traj_MOD_duration, 0);
    if (!(s->duration > 0))
        return onk_fail(ctx, "duration %g s is not positive", s->duration);
    s->t0 = ctx->time_s;
    for (uint32_t j = 0; j < s->ndof; j++) {
        double g = onk_mod(ctx, joint_traj_MOD_goal, glen == 1 ? 0 : j);
        g = g < q_min[j] ? q_min[j] : g > q_max[j] ? q_max[j] : g;
        s->start[j] = q[j];
        s->delta[j] = g - q[j];
    }
    return ONK_OK;
}

int joint_traj_cycle(onk_ctx *ctx)
{
    traj_state *s = ctx->state;
    double *q_ref = joint_traj_q_ref(ctx);
    double *qd_ref = joint_traj_qd_ref(ctx);

    double sn = (ctx->time_s - s->t0 + JOINT_TRAJ_TIME_SLACK) / s->duration;
    sn = sn < 0 ? 0 : sn > 1 ? 1 : sn;
    double s2 = sn * sn, s3 = s2 * sn;
    double b = s3 * (10.0 + sn * (-15.0 + 6.0 * sn));              /* 10s^3 - 15s^4 + 6s^5 */
    double db = s2 * (30.0 + sn * (-60.0 + 30.0 * sn)) / s->duration; /* d b / dt            */
    for (uint32_t j = 0; j < s->ndof; j++) {
        q_ref[j] = s->start[j] + s->delta[j] * b;
        qd_ref[j] = s->delta[j] * db;
    }
    joint_traj_traj_done(ctx)[0] = sn >= 1.0;
    return ONK_OK;
}

int joint_traj_off(onk_ctx *ctx)
{
    joint_traj_traj_done(ctx)[0] = 0;
    return ONK_OK;
}

int joint_traj_kill(onk_ctx *ctx)
{
    traj_state *s = ctx->state;
    if (!s) return ONK_OK;
    free(s->start);
    free(s->delta);
    free(s);
    ctx->state = NULL;
    return ONK_OK;
}

int joint_traj_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* bad goal/duration: not recovered */
int joint_traj_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }  /* On checks the modifiers again */
