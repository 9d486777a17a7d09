/*
 * dls_ik.cpp - damped least-squares inverse kinematics on Eigen (module
 * dls_ik).
 *
 * The task integrates its own joint reference q_ik (closed-loop IK on the
 * reference, so the arm's tracking errors do not feed back into it):
 * On     q_ik = the measured q; the previous velocity is zero.
 * Cycle  x, J = forward kinematics of q_ik (kin, onk::forward_kinematics);
 *        v = xd_ref + gain (x_ref - x);
 *        qd = J^T (J J^T + damping^2 I3)^-1 v  (the damped least-squares
 *             solution: minimizes |J qd - v|^2 + damping^2 |qd|^2);
 *        each qd_j is limited to the joint's velocity limit from kin (when
 *        given); q_ik += qd dt, clamped to [q_min, q_max];
 *        q_ref = q_ik, qd_ref = qd, qdd_ref = (qd - qd_prev) / dt.
 * Eigen matrices have fixed maximum sizes (ONK_KIN_MAX_JOINTS columns):
 * nothing is allocated in Cycle.
 */
#include "dls_ik.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_kin_math.h"

#include <Eigen/Dense>

#include <cmath>

namespace {
typedef Eigen::Matrix<double, Eigen::Dynamic, 1, 0, ONK_KIN_MAX_JOINTS, 1> VecN;
typedef Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, ONK_KIN_MAX_JOINTS> Jac;

struct State {
    int n;
    VecN q_ik, qd_prev, qd_max;
    bool first;
};
} /* namespace */

int dls_ik_init(onk_ctx *ctx)
{
    const double *kin = dls_ik_kin(ctx);
    char err[ONK_ERRMSG_MAX];
    int n = onk_kin_check(kin, dls_ik_kin_len(ctx), dls_ik_NDOF(ctx)[0], err,
                          sizeof err);
    if (n < 0) return onk_fail(ctx, "%s", err);
    State *s = new State();
    ctx->state = s;
    s->n = n;
    s->q_ik.setZero(n);
    s->qd_prev.setZero(n);
    s->qd_max.resize(n);
    for (int j = 0; j < n; j++) {
        double v = kin[ONK_KIN_JOINT(j) + ONK_KJ_VELOCITY];
        s->qd_max[j] = v > 0 ? v : INFINITY;
    }
    return ONK_OK;
}

int dls_ik_on(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    const double *q = dls_ik_q(ctx);
    for (int j = 0; j < s->n; j++) s->q_ik[j] = q[j];
    s->qd_prev.setZero();
    s->first = true;
    return ONK_OK;
}

int dls_ik_cycle(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    const int n = s->n;
    const double *x_ref = dls_ik_x_ref(ctx);
    const double *xd_ref = dls_ik_xd_ref(ctx);
    const double *q_min = dls_ik_q_min(ctx);
    const double *q_max = dls_ik_q_max(ctx);
    double lambda = onk_mod(ctx, dls_ik_MOD_damping, 0), gain = onk_mod(ctx, dls_ik_MOD_gain, 0);
    double dt = ctx->dt_s;

    Jac J(3, n);
    onk::Pose tool;
    onk::forward_kinematics(dls_ik_kin(ctx), s->q_ik.data(), nullptr, &tool, J.data());
    Eigen::Vector3d v;
    for (int i = 0; i < 3; i++) v[i] = xd_ref[i] + gain * (x_ref[i] - tool.p[i]);
    Eigen::Matrix3d A = J * J.transpose();
    A.diagonal().array() += lambda * lambda;
    VecN qd = J.transpose() * A.ldlt().solve(v);

    double *q_ref = dls_ik_q_ref(ctx);
    double *qd_ref = dls_ik_qd_ref(ctx);
    double *qdd_ref = dls_ik_qdd_ref(ctx);
    for (int j = 0; j < n; j++) {
        qd[j] = std::fmax(-s->qd_max[j], std::fmin(s->qd_max[j], qd[j]));
        double qn = s->q_ik[j] + qd[j] * dt;
        if (qn < q_min[j] || qn > q_max[j]) { /* at a limit: stop there */
            qn = std::fmax(q_min[j], std::fmin(q_max[j], qn));
            qd[j] = (qn - s->q_ik[j]) / dt;
        }
        s->q_ik[j] = qn;
        q_ref[j] = qn;
        qd_ref[j] = qd[j];
        qdd_ref[j] = s->first ? 0.0 : (qd[j] - s->qd_prev[j]) / dt;
        s->qd_prev[j] = qd[j];
    }
    s->first = false;
    return ONK_OK;
}

int dls_ik_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int dls_ik_kill(onk_ctx *ctx)
{
    delete static_cast<State *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int dls_ik_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int dls_ik_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
