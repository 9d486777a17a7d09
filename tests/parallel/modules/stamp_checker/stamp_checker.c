/*
 * stamp_checker.c - test-only module: every Cycle reads port `stamp` (the
 * 64 doubles of stamp_writer, written by a task of another subsystem) and
 * counts the cycles in which not all elements are equal.  Such a vector
 * could only come from a read that overlapped a write: a torn transfer.
 * Outputs: torn (cycles seen torn; must stay 0) and checked (cycles).
 *
 * Port indices come from the generated stamp_checker.ports.h.
 */
#include "stamp_checker.ports.h"

#include <stdlib.h>

typedef struct { int32_t torn, checked; } stamp_checker_state;

int stamp_checker_init(onk_ctx *ctx)
{
    stamp_checker_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    return ONK_OK;
}

int stamp_checker_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int stamp_checker_cycle(onk_ctx *ctx)
{
    stamp_checker_state *s = ctx->state;
    const double *stamp = ONK_PORT(ctx, stamp_checker_PORT_stamp, double);
    uint32_t n = ctx->port_len[stamp_checker_PORT_stamp];
    for (uint32_t i = 1; i < n; i++)
        if (stamp[i] != stamp[0]) {
            s->torn++;
            break;
        }
    s->checked++;
    ONK_PORT(ctx, stamp_checker_PORT_torn, int32_t)[0] = s->torn;
    ONK_PORT(ctx, stamp_checker_PORT_checked, int32_t)[0] = s->checked;
    return ONK_OK;
}

int stamp_checker_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int stamp_checker_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int stamp_checker_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int stamp_checker_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
