/*
 * pose_ik.cpp - damped least-squares inverse kinematics of the tool frame,
 * position and orientation, on Eigen (module pose_ik): 6 task rows.
 *
 * The task integrates its own joint reference q_ik (closed-loop IK on the
 * reference, as dls_ik):
 * Init   refuses a robot of fewer than 6 joints, which cannot choose the
 *        tool's point and orientation independently.
 * On     q_ik = the measured q; the previous velocity is zero.
 * Cycle  x, R, J (position rows), J_w (angular rows) = forward kinematics
 *        of q_ik (onk::forward_kinematics);
 *        v = (xd_ref + gain (x_ref - x), w_ref + gain rot_log(R_ref R^T)):
 *        the orientation error is the rotation vector (world frame) that
 *        turns R into R_ref, so that the angular rows J_w qd close it;
 *        then the damped least-squares step of modules/common/onika_dls.h,
 *        shared with dls_ik (a joint at its guarded limit fixed, the
 *        furthest first, one at a time; speed limits; the margins).
 * Nothing is allocated in Cycle.
 */
#include "pose_ik.ports.h"

#include "../common/onika_dls.h"
#include "../common/onika_kin.h"
#include "../common/onika_kin_math.h"

namespace {
typedef Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor, 6, ONK_KIN_MAX_JOINTS> Jac6;
} /* namespace */

int pose_ik_init(onk_ctx *ctx)
{
    const double *kin = pose_ik_kin(ctx);
    char err[ONK_ERRMSG_MAX];
    int n = onk_kin_check(kin, pose_ik_kin_len(ctx), pose_ik_NDOF(ctx)[0], err, sizeof err);
    if (n < 0) return onk_fail(ctx, "%s", err);
    if (n < 6)
        return onk_fail(ctx, "the robot has %d joints: a pose (position and orientation) needs at least 6 "
                        "(for a point, use dls_ik and a cartesian_point)", n);
    onk::DlsState *s = new onk::DlsState();
    ctx->state = s;
    onk::dls_init(s, kin, n);
    return ONK_OK;
}

int pose_ik_on(onk_ctx *ctx)
{
    onk::dls_start(static_cast<onk::DlsState *>(ctx->state), pose_ik_q(ctx));
    return ONK_OK;
}

int pose_ik_cycle(onk_ctx *ctx)
{
    onk::DlsState *s = static_cast<onk::DlsState *>(ctx->state);
    const int n = s->n;
    const double *x_ref = pose_ik_x_ref(ctx), *xd_ref = pose_ik_xd_ref(ctx), *w_ref = pose_ik_w_ref(ctx);
    double gain = onk_mod(ctx, pose_ik_MOD_gain, 0);

    /* the position rows, then the angular rows, of one row-major 6 x n matrix */
    Jac6 J(6, n);
    onk::Pose tool;
    onk::forward_kinematics(pose_ik_kin(ctx), s->q_ik.data(), nullptr, &tool, J.data(), J.data() + 3 * n);
    onk::Vec3 e_r = onk::rot_error(onk::mat3(pose_ik_R_ref(ctx)), tool.R);
    Eigen::Matrix<double, 6, 1> v;
    for (int i = 0; i < 3; i++) {
        v[i] = xd_ref[i] + gain * (x_ref[i] - tool.p[i]);
        v[3 + i] = w_ref[i] + gain * e_r[i];
    }
    onk::dls_step<6>(s, J, v, onk_mod(ctx, pose_ik_MOD_damping, 0), onk_mod(ctx, pose_ik_MOD_margin, 0),
                     onk_mod(ctx, pose_ik_MOD_margin_prismatic, 0), pose_ik_q_min(ctx), pose_ik_q_max(ctx),
                     ctx->dt_s, pose_ik_q_ref(ctx), pose_ik_qd_ref(ctx), pose_ik_qdd_ref(ctx));
    return ONK_OK;
}

int pose_ik_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int pose_ik_kill(onk_ctx *ctx)
{
    delete static_cast<onk::DlsState *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int pose_ik_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int pose_ik_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
