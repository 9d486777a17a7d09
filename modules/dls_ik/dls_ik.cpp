/*
 * dls_ik.cpp - damped least-squares inverse kinematics on Eigen (module
 * dls_ik): the tool point, 3 task rows.
 *
 * The task integrates its own joint reference q_ik (closed-loop IK on the
 * reference, so the arm's tracking errors do not feed back into it):
 * On     q_ik = the measured q; the previous velocity is zero.
 * Cycle  x, J = forward kinematics of q_ik (kin, onk::forward_kinematics);
 *        v = xd_ref + gain (x_ref - x); then the damped least-squares step
 *        of modules/common/onika_dls.h (shared with pose_ik): qd = J^T (J
 *        J^T + damping^2 I3)^-1 v, a joint at its guarded limit whose step
 *        would take it further out fixed for the cycle (the furthest first,
 *        one at a time) and the step solved again, so that the IK does not
 *        stall against the limit; speed limits from kin; q_ik += qd dt within
 *        [q_min + m, q_max - m], m the joint type's margin (`margin` in rad
 *        for a revolute joint, `margin_prismatic` in m for a prismatic one);
 *        q_ref = q_ik, qd_ref = qd, qdd_ref = (qd - qd_prev) / dt.
 * Nothing is allocated in Cycle.
 */
#include "dls_ik.ports.h"

#include "../common/onika_dls.h"
#include "../common/onika_kin.h"
#include "../common/onika_kin_math.h"

namespace {
typedef Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, ONK_KIN_MAX_JOINTS> Jac;
} /* namespace */

int dls_ik_init(onk_ctx *ctx)
{
    const double *kin = dls_ik_kin(ctx);
    char err[ONK_ERRMSG_MAX];
    int n = onk_kin_check(kin, dls_ik_kin_len(ctx), dls_ik_NDOF(ctx)[0], err,
                          sizeof err);
    if (n < 0) return onk_fail(ctx, "%s", err);
    onk::DlsState *s = new onk::DlsState();
    ctx->state = s;
    onk::dls_init(s, kin, n);
    return ONK_OK;
}

int dls_ik_on(onk_ctx *ctx)
{
    onk::dls_start(static_cast<onk::DlsState *>(ctx->state), dls_ik_q(ctx));
    return ONK_OK;
}

int dls_ik_cycle(onk_ctx *ctx)
{
    onk::DlsState *s = static_cast<onk::DlsState *>(ctx->state);
    const double *x_ref = dls_ik_x_ref(ctx);
    const double *xd_ref = dls_ik_xd_ref(ctx);
    double gain = onk_mod(ctx, dls_ik_MOD_gain, 0);

    Jac J(3, s->n);
    onk::Pose tool;
    onk::forward_kinematics(dls_ik_kin(ctx), s->q_ik.data(), nullptr, &tool, J.data());
    Eigen::Vector3d v;
    for (int i = 0; i < 3; i++) v[i] = xd_ref[i] + gain * (x_ref[i] - tool.p[i]);
    onk::dls_step<3>(s, J, v, onk_mod(ctx, dls_ik_MOD_damping, 0), onk_mod(ctx, dls_ik_MOD_margin, 0),
                     onk_mod(ctx, dls_ik_MOD_margin_prismatic, 0), dls_ik_q_min(ctx), dls_ik_q_max(ctx), ctx->dt_s,
                     dls_ik_q_ref(ctx), dls_ik_qd_ref(ctx), dls_ik_qdd_ref(ctx));
    return ONK_OK;
}

int dls_ik_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int dls_ik_kill(onk_ctx *ctx)
{
    delete static_cast<onk::DlsState *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int dls_ik_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int dls_ik_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
