/*
 * joint_ctpd.cpp - robot-independent joint controller: a model-based PD
 * (computed torque) on Simbody with torque saturation at the URDF's effort
 * limits (module joint_ctpd).
 *
 * Init   checks kin, builds the Simbody model (onk::SimbodyArm) and reads
 *        each joint's damping, friction and effort limit from kin.
 * On     forgets the previous qd_ref (the first Cycle has no feed-forward).
 * Cycle  a = qdd_ref + Kd (qd_ref - qd) + Kp (q_ref - q),
 *            Kp = omega^2, Kd = 2 zeta omega,
 *            qdd_ref = (qd_ref - qd_ref of the previous Cycle) / dt;
 *        tau = M(q) a + C(q, qd) qd + g(q) + D (qd + dt a) (Simbody's
 *        inverse dynamics at the measured state; D the URDF's joint
 *        damping; the dt D a term only with implicit_damping, for a plant
 *        that integrates the damping implicitly over the period dt, as
 *        MuJoCo's Euler integrator does: its acceleration is
 *        (M + dt D)^-1 (tau - h - D qd), so without the term a light joint
 *        with much damping, arm6's wrist_roll with dt D / I = 0.4, gets
 *        only 1 / 1.4 of the commanded acceleration), plus the joint's
 *        dry friction f (kin, the URDF's <dynamics friction>: MuJoCo's
 *        frictionloss) as f tanh(v / friction_band), v = qd_ref + omega e:
 *        the velocity the error dynamics ask for, so the compensation
 *        pushes through the friction the way the error must go, in motion
 *        and at rest, and is smooth through v = 0 (the Panda's 0.2 N*m on
 *        a 0.01 kg*m^2 wrist is ten times its inertial torque); each
 *        clamped to [-effort_scale * effort, +effort_scale * effort]
 *        (effort 0 in kin: none given, no clamp).  q_err = max_j |e_j|.
 *        Nothing is allocated.
 *
 * The gains act on accelerations, so the same omega and zeta give every
 * joint of every robot the same error dynamics, e'' + 2 zeta omega e' +
 * omega^2 e = 0: a light wrist and a heavy shoulder alike.  (joint_pid's
 * torque gains instead meet each joint's inertia I: see its descriptor.)
 */
#include "joint_ctpd.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_simbody.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {
struct State {
    onk::SimbodyArm arm;
    std::vector<double> a, damping, friction, effort, qd_ref_prev;
    bool have_prev = false;
    explicit State(const double *kin)
        : arm(kin), a(arm.ndof()), damping(arm.ndof()), friction(arm.ndof()), effort(arm.ndof()),
          qd_ref_prev(arm.ndof())
    {
        for (int j = 0; j < arm.ndof(); j++) {
            damping[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_DAMPING];
            friction[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_FRICTION];
            effort[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT];
        }
    }
};
} /* namespace */

int joint_ctpd_init(onk_ctx *ctx)
{
    const double *kin = joint_ctpd_kin(ctx);
    int ndof = joint_ctpd_NDOF(ctx)[0];
    char err[ONK_ERRMSG_MAX];
    if (onk_kin_check(kin, joint_ctpd_kin_len(ctx), ndof, err, sizeof err) < 0) return onk_fail(ctx, "%s", err);
    if ((uint32_t)ndof != joint_ctpd_q_len(ctx))
        return onk_fail(ctx, "NDOF=%d but q has %u elements", ndof, joint_ctpd_q_len(ctx));
    try {
        ctx->state = new State(kin);
    } catch (const std::exception &e) {
        return onk_fail(ctx, "cannot build the Simbody model: %s", e.what());
    }
    return ONK_OK;
}

int joint_ctpd_on(onk_ctx *ctx)
{
    static_cast<State *>(ctx->state)->have_prev = false;
    return ONK_OK;
}

int joint_ctpd_cycle(onk_ctx *ctx)
{
    State *s = static_cast<State *>(ctx->state);
    const double *q = joint_ctpd_q(ctx);
    const double *qd = joint_ctpd_qd(ctx);
    const double *q_ref = joint_ctpd_q_ref(ctx);
    const double *qd_ref = joint_ctpd_qd_ref(ctx);
    double *tau = joint_ctpd_tau(ctx);
    double omega = onk_mod(ctx, joint_ctpd_MOD_omega, 0), zeta = onk_mod(ctx, joint_ctpd_MOD_zeta, 0);
    double kp = omega * omega, kd = 2 * zeta * omega;
    bool ff = onk_mod(ctx, joint_ctpd_MOD_feedforward, 0) != 0 && s->have_prev && ctx->dt_s > 0;
    double scale = onk_mod(ctx, joint_ctpd_MOD_effort_scale, 0);
    int n = s->arm.ndof();
    double err_max = 0;
    for (int j = 0; j < n; j++) {
        double e = q_ref[j] - q[j];
        double qdd_ref = ff ? (qd_ref[j] - s->qd_ref_prev[j]) / ctx->dt_s : 0.0;
        s->a[j] = qdd_ref + kp * e + kd * (qd_ref[j] - qd[j]);
        s->qd_ref_prev[j] = qd_ref[j];
        if (std::fabs(e) > err_max || std::isnan(e)) err_max = std::fabs(e); /* a NaN error shows as NaN */
    }
    s->have_prev = true;
    joint_ctpd_q_err(ctx)[0] = err_max;
    /* Simbody throws on a non-finite state; an exception must never cross
     * this C interface, so refuse the input here and catch the rest. */
    for (int j = 0; j < n; j++)
        if (!std::isfinite(q[j]) || !std::isfinite(qd[j]) || !std::isfinite(s->a[j]))
            return onk_fail(ctx, "joint %d: q %g, qd %g, commanded acceleration %g: not finite, no torque", j, q[j],
                            qd[j], s->a[j]);
    try {
        s->arm.inverse_dynamics(q, qd, s->a.data(), true, tau);
    } catch (const std::exception &e) {
        return onk_fail(ctx, "Simbody: %s", e.what());
    }
    double dt_d = onk_mod(ctx, joint_ctpd_MOD_implicit_damping, 0) != 0 ? ctx->dt_s : 0.0;
    double band = onk_mod(ctx, joint_ctpd_MOD_friction_band, 0);
    for (int j = 0; j < n; j++) {
        double u = tau[j] + s->damping[j] * (qd[j] + dt_d * s->a[j]), lim = scale * s->effort[j];
        if (s->friction[j] > 0 && band > 0) /* dry friction, in the way the error dynamics want to go */
            u += s->friction[j] * std::tanh((qd_ref[j] + omega * (q_ref[j] - q[j])) / band);
        if (lim > 0) u = u > lim ? lim : u < -lim ? -lim : u;
        tau[j] = u;
    }
    return ONK_OK;
}

int joint_ctpd_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; } /* last tau stays on the port */

int joint_ctpd_kill(onk_ctx *ctx)
{
    delete static_cast<State *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int joint_ctpd_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int joint_ctpd_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
