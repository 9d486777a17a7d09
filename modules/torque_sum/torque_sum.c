/*
 * torque_sum.c - sum of two torque vectors (module torque_sum).
 *
 * Cycle  tau = tau_a + tau_b, element by element.  In a job, rename the
 *        sources' outputs and this task's inputs to the same names, e.g.
 *        computed_torque's tau -> tau_ct, gravity_comp's tau_g, and here
 *        rename: {tau_a: tau_ct, tau_b: tau_g}.  No state.
 */
#include "torque_sum.ports.h"

int torque_sum_init(onk_ctx *ctx)
{
    uint32_t n = torque_sum_tau_len(ctx);
    if ((uint32_t)torque_sum_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but tau has %u elements", torque_sum_NDOF(ctx)[0], n);
    return ONK_OK;
}

int torque_sum_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int torque_sum_cycle(onk_ctx *ctx)
{
    const double *a = torque_sum_tau_a(ctx);
    const double *b = torque_sum_tau_b(ctx);
    double *tau = torque_sum_tau(ctx);
    for (uint32_t j = 0; j < torque_sum_tau_len(ctx); j++)
        tau[j] = a[j] + b[j];
    return ONK_OK;
}

int torque_sum_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int torque_sum_kill(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int torque_sum_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int torque_sum_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
