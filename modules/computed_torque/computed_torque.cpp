/*
 * computed_torque.cpp - computed torque control on Simbody (module
 * computed_torque).
 *
 * Init   checks kin and builds the Simbody model (onk::SimbodyArm).
 * Cycle  a = qdd_ref + kp (q_ref - q) + kd (qd_ref - qd);
 *        tau = M(q) a + C(q, qd) qd [+ g(q)] + D qd
 *        (Simbody's residual-force operator: inverse dynamics at the
 *        measured state with acceleration a; D = the joint damping from
 *        kin, which the simulated arm has and the rigid-body model lacks).
 *        With an exact model the joint errors obey e'' + kd e' + kp e = 0.
 *        q_err = max_j |q_ref_j - q_j|.  Nothing is allocated.
 */
#include "computed_torque.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_simbody.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {
struct State {
    onk::SimbodyArm arm;
    std::vector<double> a;       /* [n] commanded acceleration */
    std::vector<double> damping; /* [n] joint damping from kin */
    explicit State(const double *kin) : arm(kin), a(arm.ndof()), damping(arm.ndof())
    {
        for (int j = 0; j < arm.ndof(); j++) damping[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_DAMPING];
    }
};
} /* namespace */

int computed_torque_init(onk_ctx *ctx)
{
    const double *kin = computed_torque_kin(ctx);
    int ndof = computed_torque_NDOF(ctx)[0];
    char err[ONK_ERRMSG_MAX];
    if (onk_kin_check(kin, computed_torque_kin_len(ctx), ndof, err, sizeof err) < 0)
        return onk_fail(ctx, "%s", err);
    try {
        ctx->state = new State(kin);
    } catch (const std::exception &e) {
        return onk_fail(ctx, "cannot build the Simbody model: %s", e.what());
    }
    return ONK_OK;
}

int computed_torque_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int computed_torque_cycle(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    const double *q = computed_torque_q(ctx);
    const double *qd = computed_torque_qd(ctx);
    const double *q_ref = computed_torque_q_ref(ctx);
    const double *qd_ref = computed_torque_qd_ref(ctx);
    const double *qdd_ref = computed_torque_qdd_ref(ctx);
    double *tau = computed_torque_tau(ctx);
    double kp = onk_mod(ctx, computed_torque_MOD_kp, 0), kd = onk_mod(ctx, computed_torque_MOD_kd, 0);
    bool with_gravity = onk_mod(ctx, computed_torque_MOD_gravity, 0) != 0;
    int n = s->arm.ndof();
    double err_max = 0;
    for (int j = 0; j < n; j++) {
        double e = q_ref[j] - q[j];
        s->a[j] = qdd_ref[j] + kp * e + kd * (qd_ref[j] - qd[j]);
        if (std::fabs(e) > err_max || std::isnan(e)) err_max = std::fabs(e);
    }
    computed_torque_q_err(ctx)[0] = err_max;
    /* Simbody throws on a non-finite state; an exception must never cross
     * this C interface, so refuse the input here and catch the rest. */
    for (int j = 0; j < n; j++)
        if (!std::isfinite(q[j]) || !std::isfinite(qd[j]) || !std::isfinite(s->a[j]))
            return onk_fail(ctx, "joint %d: q %g, qd %g, reference acceleration %g: not finite, no torque", j, q[j],
                            qd[j], s->a[j]);
    try {
        s->arm.inverse_dynamics(q, qd, s->a.data(), with_gravity, tau);
    } catch (const std::exception &e) {
        return onk_fail(ctx, "Simbody: %s", e.what());
    }
    for (int j = 0; j < n; j++) tau[j] += s->damping[j] * qd[j];
    computed_torque_q_err(ctx)[0] = err_max;
    return ONK_OK;
}

int computed_torque_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int computed_torque_kill(onk_ctx *ctx)
{
    delete static_cast<State *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int computed_torque_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int computed_torque_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
