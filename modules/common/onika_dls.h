/*
 * onika_dls.h - the damped least-squares step of the closed-loop IK modules
 * (dls_ik: the tool point, 3 rows; pose_ik: the tool frame, 6 rows), on
 * Eigen, with the joint limits guarded.
 *
 * The IK integrates its own joint reference q_ik.  One cycle, given the
 * task Jacobian J (M x n, at q_ik) and the commanded task velocity v (M):
 *   qd = J^T (J J^T + damping^2 I_M)^-1 v  (minimizes |J qd - v|^2 +
 *        damping^2 |qd|^2);
 *   a joint at its guarded limit whose step would take it further out is
 *   fixed for this cycle (the furthest first, one at a time): its column of
 *   J is taken out and the step solved again (at most n times), so the
 *   other joints do the work and the IK does not stall against the limit;
 *   each qd_j is limited to the joint's velocity limit (when given);
 *   q_ik += qd dt, kept within the guarded limits [lo, hi]; q_ref = q_ik,
 *   qd_ref = qd, qdd_ref = (qd - qd_prev) / dt (0 on the first cycle).
 * Guarded limits: [q_min + m, q_max - m], m the joint type's margin (rad
 * for a revolute joint, m for a prismatic one: joint_limit_guard's, so that
 * the guard downstream never has to hold the reference).
 * Eigen matrices have fixed maximum sizes (ONK_KIN_MAX_JOINTS columns):
 * nothing is allocated in Cycle.
 */
#ifndef ONIKA_DLS_H
#define ONIKA_DLS_H

#include "onika_kin.h"

#include <Eigen/Dense>

#include <cmath>

namespace onk {

typedef Eigen::Matrix<double, Eigen::Dynamic, 1, 0, ONK_KIN_MAX_JOINTS, 1> VecN;

/* The IK's state: its reference and the joints' constants from kin. */
struct DlsState {
    int n;                                /* joints                          */
    VecN q_ik, qd_prev, qd_max;           /* rad (m), rad/s (m/s); qd_max inf: none given */
    bool prismatic[ONK_KIN_MAX_JOINTS];   /* the joint's type, from kin      */
    bool first;                           /* no previous qd yet (On)         */
};

/* At Init: the constants of the n joints of kin. */
inline void dls_init(DlsState *s, const double *kin, int n)
{
    s->n = n;
    s->q_ik.setZero(n);
    s->qd_prev.setZero(n);
    s->qd_max.resize(n);
    for (int j = 0; j < n; j++) {
        double v = kin[ONK_KIN_JOINT(j) + ONK_KJ_VELOCITY];
        s->qd_max[j] = v > 0 ? v : INFINITY;
        s->prismatic[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_TYPE] == ONK_KIN_PRISMATIC;
    }
    s->first = true;
}

/* At On: the reference starts at the measured q, at rest. */
inline void dls_start(DlsState *s, const double *q)
{
    for (int j = 0; j < s->n; j++) s->q_ik[j] = q[j];
    s->qd_prev.setZero();
    s->first = true;
}

/* One cycle (see the top of this file): J is M x n row-major at q_ik, v the
 * task velocity; margin / margin_prismatic the guard's margins; writes
 * q_ref, qd_ref, qdd_ref (n each). */
template <int M>
void dls_step(DlsState *s, const Eigen::Matrix<double, M, Eigen::Dynamic, Eigen::RowMajor, M, ONK_KIN_MAX_JOINTS> &J,
              const Eigen::Matrix<double, M, 1> &v, double lambda, double margin, double margin_prismatic,
              const double *q_min, const double *q_max, double dt, double *q_ref, double *qd_ref, double *qdd_ref)
{
    typedef Eigen::Matrix<double, M, Eigen::Dynamic, Eigen::RowMajor, M, ONK_KIN_MAX_JOINTS> Jac;
    const int n = s->n;
    double lo[ONK_KIN_MAX_JOINTS], hi[ONK_KIN_MAX_JOINTS];
    for (int j = 0; j < n; j++) {
        double m = s->prismatic[j] ? margin_prismatic : margin;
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
        Eigen::Matrix<double, M, M> A = Jf * Jf.transpose();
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
}

} /* namespace onk */

#endif /* ONIKA_DLS_H */
