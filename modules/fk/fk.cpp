/*
 * fk.cpp - forward kinematics and the tool frame's Jacobians (module fk).
 *
 * Init   checks kin, writes NJAC = 3 NDOF.
 * Cycle  x_ee, R_ee, J and J_w at the measured q (onk::forward_kinematics,
 *        from the joint origins, axes and tool frame of kin).  No state,
 *        nothing allocated.
 */
#include "fk.ports.h"

#include "../common/onika_kin.h"
#include "../common/onika_kin_math.h"

int fk_init(onk_ctx *ctx)
{
    const double *kin = fk_kin(ctx);
    int ndof = fk_NDOF(ctx)[0];
    char err[ONK_ERRMSG_MAX];
    if (onk_kin_check(kin, fk_kin_len(ctx), ndof, err, sizeof err) < 0)
        return onk_fail(ctx, "%s", err);
    if ((uint32_t)(3 * ndof) > fk_J_len(ctx))
        return onk_fail(ctx, "J holds %u values, 3 x %d are needed", fk_J_len(ctx), ndof);
    if ((uint32_t)(3 * ndof) > fk_J_w_len(ctx))
        return onk_fail(ctx, "J_w holds %u values, 3 x %d are needed", fk_J_w_len(ctx), ndof);
    fk_NJAC(ctx)[0] = 3 * ndof;
    return ONK_OK;
}

int fk_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int fk_cycle(onk_ctx *ctx)
{
    onk::Pose tool;
    onk::forward_kinematics(fk_kin(ctx), fk_q(ctx), nullptr, &tool, fk_J(ctx), fk_J_w(ctx));
    double *x = fk_x_ee(ctx);
    for (int i = 0; i < 3; i++) x[i] = tool.p[i];
    onk::store(tool.R, fk_R_ee(ctx));
    return ONK_OK;
}

int fk_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int fk_kill(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int fk_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int fk_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
