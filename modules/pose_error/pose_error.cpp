/*
 * pose_error.cpp - orientation errors of the tool frame (module pose_error).
 *
 * Cycle  r_err = angle of R_goal R_ee^T, r_track_err = angle of R_ref
 *        R_ee^T (onk::rot_distance: the norm of the log map, in [0, pi],
 *        rad).  No state.
 */
#include "pose_error.ports.h"

#include "../common/onika_kin_math.h"

int pose_error_init(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int pose_error_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int pose_error_cycle(onk_ctx *ctx)
{
    onk::Mat3 R = onk::mat3(pose_error_R_ee(ctx));
    pose_error_r_err(ctx)[0] = onk::rot_distance(onk::mat3(pose_error_R_goal(ctx)), R);
    pose_error_r_track_err(ctx)[0] = onk::rot_distance(onk::mat3(pose_error_R_ref(ctx)), R);
    return ONK_OK;
}

int pose_error_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int pose_error_kill(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int pose_error_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int pose_error_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
