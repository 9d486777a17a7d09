/*
 * joint_pid.c - joint-space PID controller with torque saturation
 * (module joint_pid).
 *
 * For each joint j, with e = q_ref - q:
 *     tau = kp e + kd (qd_ref - qd) + I,   saturated to [-tau_max, tau_max]
 * where I, the integral term (N*m), sums ki e dt.  Anti-windup
 * (conditional integration): I grows only in cycles where tau is not
 * saturated.  q_err = max_j |e_j|.  On resets I.
 * Each gain may have one value (used for every joint) or NDOF values:
 * joint j uses element min(j, len - 1).  dt is the task period ctx->dt_s.
 * The gains are live (joint_pid.module.yaml): the operator may change them
 * while the task is on, so Cycle reads them from the modifier slots every
 * time (a few loads per joint; nothing is copied).  Summing ki e dt, rather
 * than multiplying the integral of e by ki, makes a change of ki bumpless:
 * the torque the integral already gives stays, and only its growth rate
 * changes (ki = 0 holds it; the next On resets it).
 *
 * Stability (joint_pid.module.yaml says more): with I the joint's
 * effective inertia (kg*m^2; M(q)_jj from the robot's kin), the discrete PD
 * needs kd dt / I < 2 and the PID ki < kp kd / I (Routh).  The gains are
 * torques per error, so they are right for one robot only: joint_ctpd
 * (model-based, omega and zeta) is the robot-independent controller.
 *
 * The typed port accessors and the modifier indices come from the
 * generated joint_pid.ports.h.
 */
#include "joint_pid.ports.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
    uint32_t ndof;
    double *integral;   /* [ndof] the integral term, ki e dt summed (N*m) */
} pid_state;

/* Element j of modifier slot i, the last element standing for the rest. */
static double gain(const onk_ctx *ctx, uint32_t i, uint32_t j)
{
    uint32_t n = ctx->mod_len[i];
    return onk_mod(ctx, i, j < n ? j : n - 1);
}

int joint_pid_init(onk_ctx *ctx)
{
    uint32_t n = joint_pid_q_len(ctx);
    if ((uint32_t)joint_pid_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", joint_pid_NDOF(ctx)[0], n);
    pid_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->ndof = n;
    s->integral = calloc(n ? n : 1, sizeof *s->integral);
    if (!s->integral) return onk_fail(ctx, "out of memory");
    return ONK_OK;
}

int joint_pid_on(onk_ctx *ctx)
{
    pid_state *s = ctx->state;
    for (uint32_t j = 0; j < s->ndof; j++) s->integral[j] = 0.0;
    return ONK_OK;
}

int joint_pid_cycle(onk_ctx *ctx)
{
    pid_state *s = ctx->state;
    const double *q = joint_pid_q(ctx);
    const double *qd = joint_pid_qd(ctx);
    const double *q_ref = joint_pid_q_ref(ctx);
    const double *qd_ref = joint_pid_qd_ref(ctx);
    double *tau = joint_pid_tau(ctx);
    double err_max = 0.0, dt = ctx->dt_s;

    for (uint32_t j = 0; j < s->ndof; j++) {
        double e = q_ref[j] - q[j];
        double u = gain(ctx, joint_pid_MOD_kp, j) * e + gain(ctx, joint_pid_MOD_kd, j) * (qd_ref[j] - qd[j]) +
                   s->integral[j];
        double lim = gain(ctx, joint_pid_MOD_tau_max, j);
        if (u > lim)
            u = lim;
        else if (u < -lim)
            u = -lim;
        else
            s->integral[j] += gain(ctx, joint_pid_MOD_ki, j) * e * dt; /* not saturated: integrate */
        tau[j] = u;
        if (fabs(e) > err_max || isnan(e)) err_max = fabs(e); /* a NaN error shows as NaN */
    }
    joint_pid_q_err(ctx)[0] = err_max;
    return ONK_OK;
}

int joint_pid_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; } /* last tau stays on the port */

int joint_pid_kill(onk_ctx *ctx)
{
    pid_state *s = ctx->state;
    if (!s) return ONK_OK;
    free(s->integral);
    free(s);
    ctx->state = NULL;
    return ONK_OK;
}

int joint_pid_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* no routine fails */
int joint_pid_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
