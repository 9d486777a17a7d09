/*
 * gravity_comp.cpp - gravity compensation on Simbody (module gravity_comp).
 *
 * Init   checks kin (modules/common/onika_kin.h) and builds the Simbody
 *        model of the chain from it (onk::SimbodyArm).
 * Cycle  tau_g = g(q): the joint torques that hold the arm still at the
 *        measured q (Simbody's residual forces at zero velocity and
 *        acceleration).  Nothing is allocated.
 */
#include "gravity_comp.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_simbody.h"

#include <new>
#include <cmath>
#include <stdexcept>

int gravity_comp_init(onk_ctx *ctx)
{
    const double *kin = gravity_comp_kin(ctx);
    int ndof = gravity_comp_NDOF(ctx)[0];
    char err[ONK_ERRMSG_MAX];
    if (onk_kin_check(kin, gravity_comp_kin_len(ctx), ndof, err, sizeof err) < 0)
        return onk_fail(ctx, "%s", err);
    try {
        ctx->state = new onk::SimbodyArm(kin);
    } catch (const std::exception &e) {
        return onk_fail(ctx, "cannot build the Simbody model: %s", e.what());
    }
    return ONK_OK;
}

int gravity_comp_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int gravity_comp_cycle(onk_ctx *ctx)
{
    onk::SimbodyArm *arm = static_cast<onk::SimbodyArm *>(ctx->state);
    const double *q = gravity_comp_q(ctx);
    /* Simbody throws on a non-finite configuration; an exception must never
     * cross this C interface, so refuse the input here and catch the rest. */
    for (int j = 0; j < arm->ndof(); j++)
        if (!std::isfinite(q[j])) return onk_fail(ctx, "q[%d] is not finite (%g): no gravity torque", j, q[j]);
    try {
        arm->gravity(q, gravity_comp_tau_g(ctx));
    } catch (const std::exception &e) {
        return onk_fail(ctx, "Simbody: %s", e.what());
    }
    return ONK_OK;
}

int gravity_comp_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int gravity_comp_kill(onk_ctx *ctx)
{
    delete static_cast<onk::SimbodyArm *>(ctx->state);
    ctx->state = nullptr;
    return ONK_OK;
}

int gravity_comp_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* no routine fails after Init */
int gravity_comp_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
