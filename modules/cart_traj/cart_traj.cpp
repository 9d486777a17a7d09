/*
 * cart_traj.cpp - Cartesian trajectory generator (module cart_traj).
 *
 * On     the start is the tool point at the measured q (forward kinematics
 *        from kin: at the first job the fk task has not cycled yet, but q
 *        holds the robot's initial pose); the goal is the cartesian_point
 *        object; t0 = the On time.
 * Cycle  s = clamp((t - t0) / duration, 0, 1), b(s) = 10 s^3 - 15 s^4 + 6 s^5
 *        (onk::smooth_step, shared with pose_traj):
 *        x_ref = start + (goal - start) b, xd_ref = (goal - start) b' / duration,
 *        x_goal = goal, cart_done = (s >= 1) (with 1e-9 s of slack, as
 *        joint_traj).
 * Off    clears cart_done, so that a stale true never ends the next job.
 */
#include "cart_traj.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_kin_math.h"

#define CART_TRAJ_TIME_SLACK 1e-9 /* s */

namespace {
struct State {
    double t0, duration;
    double start[3], delta[3], goal[3];
};
} /* namespace */

int cart_traj_init(onk_ctx *ctx)
{
    const double *kin = cart_traj_kin(ctx);
    char err[ONK_ERRMSG_MAX];
    if (onk_kin_check(kin, cart_traj_kin_len(ctx), cart_traj_NDOF(ctx)[0], err,
                      sizeof err) < 0)
        return onk_fail(ctx, "%s", err);
    ctx->state = new State();
    return ONK_OK;
}

int cart_traj_on(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    if (ctx->mod_len[cart_traj_MOD_goal] != 3)
        return onk_fail(ctx, "goal has %u values, a point has 3", ctx->mod_len[cart_traj_MOD_goal]);
    s->duration = onk_mod(ctx, cart_traj_MOD_duration, 0);
    if (!(s->duration > 0)) return onk_fail(ctx, "duration %g s is not positive", s->duration);
    s->t0 = ctx->time_s;
    onk::Pose tool;
    onk::forward_kinematics(cart_traj_kin(ctx), cart_traj_q(ctx),
                            nullptr, &tool, nullptr);
    for (int i = 0; i < 3; i++) {
        s->goal[i] = onk_mod(ctx, cart_traj_MOD_goal, i);
        s->start[i] = tool.p[i];
        s->delta[i] = s->goal[i] - s->start[i];
    }
    return ONK_OK;
}

int cart_traj_cycle(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    double sn = (ctx->time_s - s->t0 + CART_TRAJ_TIME_SLACK) / s->duration, db;
    double b = onk::smooth_step(sn, &db);
    db /= s->duration;
    double *x = cart_traj_x_ref(ctx), *xd = cart_traj_xd_ref(ctx);
    double *g = cart_traj_x_goal(ctx);
    for (int i = 0; i < 3; i++) {
        x[i] = s->start[i] + s->delta[i] * b;
        xd[i] = s->delta[i] * db;
        g[i] = s->goal[i];
    }
    cart_traj_cart_done(ctx)[0] = sn >= 1.0;
    return ONK_OK;
}

int cart_traj_off(onk_ctx *ctx)
{
    cart_traj_cart_done(ctx)[0] = 0;
    return ONK_OK;
}

int cart_traj_kill(onk_ctx *ctx)
{
    delete static_cast<State *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int cart_traj_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* bad goal/duration: not recovered */
int cart_traj_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }  /* On checks the modifiers again */
