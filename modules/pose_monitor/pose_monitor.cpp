/*
 * pose_monitor.cpp - control quality of a pose move (module pose_monitor).
 *
 * As cart_monitor, with two channels (modules/common/onika_monitor.h):
 * the position error x_err against `tol` and the orientation error r_err
 * against `rot_tol`; the move is in the band while both are.  A move is the
 * stretch of cycles with one goal (x_goal and R_goal: a new goal with the
 * same point and another orientation is a new move).
 * On     starts a move with the next cycle.
 * Cycle  a changed goal ends the current move (its line is printed) and
 *        starts a new one; then the errors are followed; settled =
 *        cart_done and both errors in their bands for at least `window` s.
 * Off    ends the current move (prints its line) and clears settled.
 * The line, on stdout:
 *   onika: quality TASK: goal [x, y, z, roll, pitch, yaw] settle_time T s
 *     final_error E m rms_error R m final_rot_error A rad rms_rot_error B rad
 * (one line), the goal's rpy recovered from R_goal (onk::mat_to_rpy);
 * settle_time nan if the errors were not in their bands at the end.
 */
#include "pose_monitor.ports.h"

#include "../common/onika_kin_math.h"
#include "../common/onika_monitor.h"

#include <cstdio>

/* Print the figures of the current move, if it has any cycle. */
static void end_move(const onk_ctx *ctx, onk_move *m)
{
    if (!m->count) return;
    double rpy[3];
    onk::mat_to_rpy(onk::mat3(m->goal + 3), rpy);
    printf("onika: quality %s: goal [%g, %g, %g, %g, %g, %g] settle_time %.4f s final_error %.6g m "
           "rms_error %.6g m final_rot_error %.6g rad rms_rot_error %.6g rad\n",
           ctx->task->name, m->goal[0], m->goal[1], m->goal[2], rpy[0], rpy[1], rpy[2], onk_move_settle_time(m),
           m->last_err[0], onk_move_rms(m, 0), m->last_err[1], onk_move_rms(m, 1));
    fflush(stdout);
    m->count = 0;
}

int pose_monitor_init(onk_ctx *ctx)
{
    ctx->state = new onk_move();
    return ONK_OK;
}

int pose_monitor_on(onk_ctx *ctx)
{
    static_cast<onk_move *>(ctx->state)->count = 0; /* the first Cycle starts a move */
    return ONK_OK;
}

int pose_monitor_cycle(onk_ctx *ctx)
{
    onk_move *m = static_cast<onk_move *>(ctx->state);
    double goal[12];
    for (int i = 0; i < 3; i++) goal[i] = pose_monitor_x_goal(ctx)[i];
    for (int i = 0; i < 9; i++) goal[3 + i] = pose_monitor_R_goal(ctx)[i];
    if (onk_move_is_new(m, goal, 12)) {
        end_move(ctx, m);
        onk_move_start(m, ctx->time_s, goal, 12, 2);
    }
    const double err[2] = {pose_monitor_x_err(ctx)[0], pose_monitor_r_err(ctx)[0]};
    const double track[2] = {pose_monitor_x_track_err(ctx)[0], pose_monitor_r_track_err(ctx)[0]};
    const double tol[2] = {onk_mod(ctx, pose_monitor_MOD_tol, 0), onk_mod(ctx, pose_monitor_MOD_rot_tol, 0)};
    onk_move_sample(m, ctx->time_s, err, track, tol);
    pose_monitor_settled(ctx)[0] = onk_move_settled(m, pose_monitor_cart_done(ctx)[0], ctx->time_s,
                                                    onk_mod(ctx, pose_monitor_MOD_window, 0));
    return ONK_OK;
}

int pose_monitor_off(onk_ctx *ctx)
{
    end_move(ctx, static_cast<onk_move *>(ctx->state));
    pose_monitor_settled(ctx)[0] = 0;
    return ONK_OK;
}

int pose_monitor_kill(onk_ctx *ctx)
{
    delete static_cast<onk_move *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int pose_monitor_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int pose_monitor_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
