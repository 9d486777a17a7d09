/*
 * pose_traj.cpp - pose trajectory generator (module pose_traj).
 *
 * On     the start is the tool frame at the measured q (forward kinematics
 *        from kin, as cart_traj); the goal is the cartesian_pose object
 *        [x, y, z, roll, pitch, yaw], its orientation R_goal = Rz(yaw)
 *        Ry(pitch) Rx(roll) (URDF's rpy); the rotation to make is the
 *        rotation vector W = rot_log(R_goal R_start^T) (world frame, angle
 *        <= pi: the shorter way round); t0 = the On time.
 * Cycle  s = (t - t0) / duration, b = onk::smooth_step(s) (cart_traj's
 *        quintic law):
 *        x_ref = start + (goal - start) b, xd_ref = (goal - start) b' / duration,
 *        R_ref = rot_exp(b W) R_start (slerp), w_ref = W b' / duration,
 *        x_goal, R_goal, cart_done = (s >= 1) (with 1e-9 s of slack).
 * Off    clears cart_done, so that a stale true never ends the next job.
 */
#include "pose_traj.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_kin_math.h"

#define POSE_TRAJ_TIME_SLACK 1e-9 /* s */

namespace {
struct State {
    double t0, duration;        /* s                                            */
    double start[3], delta[3];  /* m: the start point and goal - start          */
    double goal[3];             /* m                                            */
    onk::Mat3 R_start, R_goal;  /* orientations at the start and at the goal    */
    onk::Vec3 turn;             /* rot_log(R_goal R_start^T), world frame (rad) */
};
} /* namespace */

int pose_traj_init(onk_ctx *ctx)
{
    const double *kin = pose_traj_kin(ctx);
    char err[ONK_ERRMSG_MAX];
    if (onk_kin_check(kin, pose_traj_kin_len(ctx), pose_traj_NDOF(ctx)[0], err, sizeof err) < 0)
        return onk_fail(ctx, "%s", err);
    ctx->state = new State();
    return ONK_OK;
}

int pose_traj_on(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    if (ctx->mod_len[pose_traj_MOD_goal] != 6)
        return onk_fail(ctx, "goal has %u values, a pose has 6 (x, y, z, roll, pitch, yaw)",
                        ctx->mod_len[pose_traj_MOD_goal]);
    s->duration = onk_mod(ctx, pose_traj_MOD_duration, 0);
    if (!(s->duration > 0)) return onk_fail(ctx, "duration %g s is not positive", s->duration);
    s->t0 = ctx->time_s;
    onk::Pose tool;
    onk::forward_kinematics(pose_traj_kin(ctx), pose_traj_q(ctx), nullptr, &tool, nullptr);
    for (int i = 0; i < 3; i++) {
        s->goal[i] = onk_mod(ctx, pose_traj_MOD_goal, i);
        s->start[i] = tool.p[i];
        s->delta[i] = s->goal[i] - s->start[i];
    }
    s->R_start = tool.R;
    s->R_goal = onk::rpy_to_mat(onk_mod(ctx, pose_traj_MOD_goal, 3), onk_mod(ctx, pose_traj_MOD_goal, 4),
                                onk_mod(ctx, pose_traj_MOD_goal, 5));
    s->turn = onk::rot_error(s->R_goal, s->R_start);
    return ONK_OK;
}

int pose_traj_cycle(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    double sn = (ctx->time_s - s->t0 + POSE_TRAJ_TIME_SLACK) / s->duration, db;
    double b = onk::smooth_step(sn, &db);
    db /= s->duration;
    double *x = pose_traj_x_ref(ctx), *xd = pose_traj_xd_ref(ctx), *g = pose_traj_x_goal(ctx);
    double *w = pose_traj_w_ref(ctx);
    for (int i = 0; i < 3; i++) {
        x[i] = s->start[i] + s->delta[i] * b;
        xd[i] = s->delta[i] * db;
        g[i] = s->goal[i];
        w[i] = s->turn[i] * db;
    }
    onk::store(onk::mul(onk::rot_exp(onk::scale(s->turn, b)), s->R_start), pose_traj_R_ref(ctx));
    onk::store(s->R_goal, pose_traj_R_goal(ctx));
    pose_traj_cart_done(ctx)[0] = sn >= 1.0;
    return ONK_OK;
}

int pose_traj_off(onk_ctx *ctx)
{
    pose_traj_cart_done(ctx)[0] = 0;
    return ONK_OK;
}

int pose_traj_kill(onk_ctx *ctx)
{
    delete static_cast<State *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int pose_traj_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* bad goal/duration: not recovered */
int pose_traj_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }  /* On checks the modifiers again */
