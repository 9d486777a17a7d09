/*
 * joint_hold.c - hold the joint position the arm has when the job starts
 * (module joint_hold).
 *
 * On     captures the measured q (copied in before On) as the hold pose.
 * Cycle  q_ref = hold pose, qd_ref = 0.
 *
 * The typed port accessors come from the generated joint_hold.ports.h.
 */
#include "joint_hold.ports.h"

#include <stdlib.h>

typedef struct {
    uint32_t ndof;
    double *pose;   /* [ndof] pose captured at On */
} hold_state;

int joint_hold_init(onk_ctx *ctx)
{
    uint32_t n = joint_hold_q_len(ctx);
    if ((uint32_t)joint_hold_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", joint_hold_NDOF(ctx)[0], n);
    hold_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->ndof = n;
    s->pose = calloc(n, sizeof *s->pose);
    if (!s->pose) return onk_fail(ctx, "out of memory");
    return ONK_OK;
}

int joint_hold_on(onk_ctx *ctx)
{
    hold_state *s = ctx->state;
    const double *q = joint_hold_q(ctx);
    for (uint32_t j = 0; j < s->ndof; j++)
        s->pose[j] = q[j];
    return ONK_OK;
}

int joint_hold_cycle(onk_ctx *ctx)
{
    hold_state *s = ctx->state;
    double *q_ref = joint_hold_q_ref(ctx);
    double *qd_ref = joint_hold_qd_ref(ctx);
    for (uint32_t j = 0; j < s->ndof; j++) {
        q_ref[j] = s->pose[j];
        qd_ref[j] = 0.0;
    }
    return ONK_OK;
}

int joint_hold_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int joint_hold_kill(onk_ctx *ctx)
{
    hold_state *s = ctx->state;
    if (!s) return ONK_OK;
    free(s->pose);
    free(s);
    ctx->state = NULL;
    return ONK_OK;
}

int joint_hold_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; } /* no routine fails */
int joint_hold_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
