/*
 * cart_error.c - Cartesian errors of the tool point (module cart_error).
 *
 * Cycle  x_err = |x_goal - x_ee|, x_track_err = |x_ref - x_ee| (Euclidean
 *        norms, m).  No state.
 */
#include "cart_error.ports.h"

#include <math.h>

static double distance(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

int cart_error_init(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int cart_error_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int cart_error_cycle(onk_ctx *ctx)
{
    const double *x_ee = cart_error_x_ee(ctx);
    cart_error_x_err(ctx)[0] = distance(cart_error_x_goal(ctx), x_ee);
    cart_error_x_track_err(ctx)[0] = distance(cart_error_x_ref(ctx), x_ee);
    return ONK_OK;
}

int cart_error_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int cart_error_kill(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int cart_error_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int cart_error_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
