/*
 * joint_traj.c - joint trajectory generator (module joint_traj).
 *
 * On     the move starts from the measured position q (the runtime copies
 *        in-vars before On) at the On time; the goal is the object
 *        modifier `goal` (NDOF values, or one value for every joint),
 *        clamped to [q_min, q_max]; the duration is read from `duration`.
 * Cycle  q_ref, qd_ref of the quintic move (modules/common/onika_move.h);
 *        traj_done once its time has elapsed.
 * Off    clears traj_done: the flag describes the running move, and a stale
 *        true must not end the next job before this task has cycled.
 *
 * The typed port accessors and the modifier indices come from the
 * generated joint_traj.ports.h.
 */
#include "joint_traj.ports.h"

#include "../common/onika_move.h"

typedef struct {
    onk_move *move;
    double *goal; /* [ndof] the goal modifier, expanded (one value: every joint) */
} traj_state;

int joint_traj_init(onk_ctx *ctx)
{
    uint32_t n = joint_traj_q_len(ctx);
    if ((uint32_t)joint_traj_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", joint_traj_NDOF(ctx)[0], n);
    traj_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->move = onk_move_new(n);
    s->goal = calloc(n ? n : 1, sizeof *s->goal);
    if (!s->move || !s->goal) return onk_fail(ctx, "out of memory");
    return ONK_OK;
}

int joint_traj_on(onk_ctx *ctx)
{
    traj_state *s = ctx->state;
    uint32_t n = s->move->ndof, glen = ctx->mod_len[joint_traj_MOD_goal];
    if (glen != 1 && glen != n)
        return onk_fail(ctx, "goal has %u values, the arm has %u joints", glen, n);
    double duration = onk_mod(ctx, joint_traj_MOD_duration, 0);
    if (!(duration > 0))
        return onk_fail(ctx, "duration %g s is not positive", duration);
    for (uint32_t j = 0; j < n; j++) s->goal[j] = onk_mod(ctx, joint_traj_MOD_goal, glen == 1 ? 0 : j);
    onk_move_begin(s->move, ctx->time_s, duration, joint_traj_q(ctx), s->goal, joint_traj_q_min(ctx),
                   joint_traj_q_max(ctx));
    return ONK_OK;
}

int joint_traj_cycle(onk_ctx *ctx)
{
    traj_state *s = ctx->state;
    joint_traj_traj_done(ctx)[0] =
        (uint8_t)onk_move_sample(s->move, ctx->time_s, joint_traj_q_ref(ctx), joint_traj_qd_ref(ctx));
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
    onk_move_free(s->move);
    free(s->goal);
    free(s);
    ctx->state = NULL;
    return ONK_OK;
}

int joint_traj_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* bad goal/duration: not recovered */
int joint_traj_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }  /* On checks the modifiers again */
