/* bench_plant.c - benchmark-only plant: NDOF unit-inertia double
 * integrators, q'' = tau - 2 q' (damped), one explicit Euler step per
 * cycle.  Same first six ports as robot_mujoco (tests/bench). */
#include "bench_plant.ports.h"

#include <stdlib.h>

typedef struct { uint32_t n; double q[32], qd[32]; } plant_state;

int bench_plant_init(onk_ctx *ctx)
{
    uint32_t n = (uint32_t)onk_mod(ctx, bench_plant_MOD_ndof, 0);
    if (n < 1 || n > ctx->port_len[bench_plant_PORT_q]) return onk_fail(ctx, "ndof %u does not fit", n);
    plant_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->n = n;
    ONK_PORT(ctx, bench_plant_PORT_NDOF, int32_t)[0] = (int32_t)n;
    for (uint32_t j = 0; j < n; j++) {
        ONK_PORT(ctx, bench_plant_PORT_q_min, double)[j] = -3.0;
        ONK_PORT(ctx, bench_plant_PORT_q_max, double)[j] = 3.0;
        ONK_PORT(ctx, bench_plant_PORT_q, double)[j] = 0.0;
    }
    return ONK_OK;
}

int bench_plant_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int bench_plant_cycle(onk_ctx *ctx)
{
    plant_state *s = ctx->state;
    const double *tau = ONK_PORT(ctx, bench_plant_PORT_tau, double);
    double *q = ONK_PORT(ctx, bench_plant_PORT_q, double), *qd = ONK_PORT(ctx, bench_plant_PORT_qd, double);
    double dt = ctx->dt_s;
    for (uint32_t j = 0; j < s->n; j++) {
        s->qd[j] += (tau[j] - 2.0 * s->qd[j]) * dt;
        s->q[j] += s->qd[j] * dt;
        q[j] = s->q[j];
        qd[j] = s->qd[j];
    }
    return ONK_OK;
}

int bench_plant_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int bench_plant_kill(onk_ctx *ctx) { free(ctx->state); ctx->state = NULL; return ONK_OK; }
int bench_plant_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int bench_plant_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
