/*
 * joint_home.c - move to the robot's start pose (module joint_home).
 *
 * On     the move starts from the measured position q at the On time,
 *        towards q_home (the robot interface's start pose, an in-const),
 *        clamped to [q_min, q_max], in `duration` seconds.
 * Cycle  q_ref, qd_ref of the quintic move (modules/common/onika_move.h);
 *        traj_done once its time has elapsed.
 * Off    clears traj_done (a stale true must not end the next job).
 */
#include "joint_home.ports.h"

#include "../common/onika_move.h"

int joint_home_init(onk_ctx *ctx)
{
    uint32_t n = joint_home_q_len(ctx);
    if ((uint32_t)joint_home_NDOF(ctx)[0] != n || joint_home_q_home_len(ctx) != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements and q_home %u", joint_home_NDOF(ctx)[0], n,
                        joint_home_q_home_len(ctx));
    ctx->state = onk_move_new(n);
    return ctx->state ? ONK_OK : onk_fail(ctx, "out of memory");
}

int joint_home_on(onk_ctx *ctx)
{
    double duration = onk_mod(ctx, joint_home_MOD_duration, 0);
    if (!(duration > 0))
        return onk_fail(ctx, "duration %g s is not positive", duration);
    onk_move_begin(ctx->state, ctx->time_s, duration, joint_home_q(ctx), joint_home_q_home(ctx),
                   joint_home_q_min(ctx), joint_home_q_max(ctx));
    return ONK_OK;
}

int joint_home_cycle(onk_ctx *ctx)
{
    joint_home_traj_done(ctx)[0] =
        (uint8_t)onk_move_sample(ctx->state, ctx->time_s, joint_home_q_ref(ctx), joint_home_qd_ref(ctx));
    return ONK_OK;
}

int joint_home_off(onk_ctx *ctx)
{
    joint_home_traj_done(ctx)[0] = 0;
    return ONK_OK;
}

int joint_home_kill(onk_ctx *ctx)
{
    onk_move_free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int joint_home_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* bad duration: not recovered */
int joint_home_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }  /* On checks the duration again */
