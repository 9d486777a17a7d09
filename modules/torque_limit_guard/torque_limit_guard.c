/*
 * torque_limit_guard.c - saturate torques to the robot's effort limits
 * (module torque_limit_guard).
 *
 * Init   checks kin and takes each joint's effort limit from it
 *        (ONK_KJ_EFFORT; 0 = none given = not saturated).
 * Cycle  tau = clamp(tau_cmd, -scale * effort, scale * effort);
 *        tau_saturated = some torque was clamped.  A non-finite tau_cmd is
 *        an error: tau is set to zero for that cycle and Error does not
 *        recover (the job's on_error policy decides).
 */
#include "torque_limit_guard.ports.h"

#include "../common/onika_kin.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
    uint32_t ndof;
    double effort[ONK_KIN_MAX_JOINTS];
} guard_state;

int torque_limit_guard_init(onk_ctx *ctx)
{
    const double *kin = torque_limit_guard_kin(ctx);
    char err[ONK_ERRMSG_MAX];
    int n = onk_kin_check(kin, torque_limit_guard_kin_len(ctx),
                          torque_limit_guard_NDOF(ctx)[0], err, sizeof err);
    if (n < 0) return onk_fail(ctx, "%s", err);
    guard_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->ndof = (uint32_t)n;
    for (int j = 0; j < n; j++)
        s->effort[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT];
    return ONK_OK;
}

int torque_limit_guard_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int torque_limit_guard_cycle(onk_ctx *ctx)
{
    guard_state *s = ctx->state;
    const double *cmd = torque_limit_guard_tau_cmd(ctx);
    double *tau = torque_limit_guard_tau(ctx);
    double scale = onk_mod(ctx, torque_limit_guard_MOD_scale, 0);
    uint8_t sat = 0;
    for (uint32_t j = 0; j < s->ndof; j++) {
        if (!isfinite(cmd[j])) {
            for (uint32_t k = 0; k < s->ndof; k++) tau[k] = 0.0;
            return onk_fail(ctx, "tau_cmd[%u] is not finite (%g): zero torque sent", j, cmd[j]);
        }
        double lim = scale * s->effort[j], u = cmd[j];
        if (s->effort[j] > 0 && (u > lim || u < -lim)) {
            u = u > lim ? lim : -lim;
            sat = 1;
        }
        tau[j] = u;
    }
    torque_limit_guard_tau_saturated(ctx)[0] = sat;
    return ONK_OK;
}

int torque_limit_guard_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int torque_limit_guard_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int torque_limit_guard_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int torque_limit_guard_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
