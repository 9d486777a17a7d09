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
 *        given); q_ik += qd dt, kept within [q_min + m, q_max - m], m the
 *        joint type's margin (`margin` in rad for a revolute joint,
 *        `margin_prismatic` in m for a prismatic one: joint_limit_guard's,
 *        so that the guard downstream never has to hold the reference);
 *        q_ref = q_ik, qd_ref = qd, qdd_ref = (qd - qd_prev) / dt.
 *        A joint at its guarded limit whose step would take it further out
 *        is fixed for this cycle (the furthest first, one at a time): its
 *        column of J is taken out and the step solved again (at most NDOF
 *        times), so the other joints do the work
 *        and the IK does not stall against the limit; goals inside the
 *        reachable space are reached.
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
    bool prismatic[ONK_KIN_MAX_JOINTS];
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
        s->prismatic[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_TYPE] == ONK_KIN_PRISMATIC;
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
    double lo[ONK_KIN_MAX_JOINTS], hi[ONK_KIN_MAX_JOINTS];
    for (int j = 0; j < n; j++) {
        double m = onk_mod(ctx, s->prismatic[j] ? dls_ik_MOD_margin_prismatic : dls_ik_MOD_margin, 0);
        lo[j] = q_min[j] + m;
        hi[j] = q_max[j] - m;
        if (lo[j] > hi[j]) lo[j] = hi[j] = 0.5 * (q_min[j] + q_max[j]);
    }
    /* Solve; a joint that the step would push past its guarded limit is
     * fixed (its column out of J) and the step solved again. */
    VecN qd(n);
    bool fixed[ONK_KIN_MAX_JOINTS] = {false};
    for (int round = 0; round <= n; round++) {
        Jac Jf = J;
        for (int j = 0; j < n; j++)
            if (fixed[j]) Jf.col(j).setZero();
        Eigen::Matrix3d A = Jf * Jf.transpose();
        A.diagonal().array() += lambda * lambda;
        qd = Jf.transpose() * A.ldlt().solve(v);
        /* the joint at its limit that the step pushes furthest out is fixed,
         * one a round: once it is out of J, another may no longer need to */
        int worst = -1;
        double worst_out = 0;
        for (int j = 0; j < n; j++) {
            if (fixed[j]) continue;
            double qn = s->q_ik[j] + qd[j] * dt;
            double out = qn > hi[j] && s->q_ik[j] >= hi[j] - 1e-12 ? qn - hi[j]
                       : qn < lo[j] && s->q_ik[j] <= lo[j] + 1e-12 ? lo[j] - qn : 0;
            if (out > worst_out) worst_out = out, worst = j;
        }
        if (worst < 0) break;
        fixed[worst] = true;
    }

    double *q_ref = dls_ik_q_ref(ctx);
    double *qd_ref = dls_ik_qd_ref(ctx);
    double *qdd_ref = dls_ik_qdd_ref(ctx);
    for (int j = 0; j < n; j++) {
        qd[j] = fixed[j] ? 0.0 : std::fmax(-s->qd_max[j], std::fmin(s->qd_max[j], qd[j]));
        double qn = s->q_ik[j] + qd[j] * dt;
        if (qn < lo[j] || qn > hi[j]) { /* reaching a limit: stop there */
            qn = std::fmax(lo[j], std::fmin(hi[j], qn));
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
