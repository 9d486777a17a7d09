/*
 * stamp_writer.c - test-only module: every Cycle writes its cycle count k
 * (1, 2, 3, ...) into every element of port `stamp` (64 doubles).  The
 * runtime copies the whole vector out as one complete set under the table
 * lock, so a reader in another subsystem must always see 64 equal values.
 *
 * Port indices come from the generated stamp_writer.ports.h.
 */
#include "stamp_writer.ports.h"

#include <stdlib.h>

typedef struct { double k; } stamp_writer_state;

int stamp_writer_init(onk_ctx *ctx)
{
    stamp_writer_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    return ONK_OK;
}

int stamp_writer_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int stamp_writer_cycle(onk_ctx *ctx)
{
    stamp_writer_state *s = ctx->state;
    double *stamp = ONK_PORT(ctx, stamp_writer_PORT_stamp, double);
    s->k += 1;
    for (uint32_t i = 0; i < ctx->port_len[stamp_writer_PORT_stamp]; i++)
        stamp[i] = s->k;
    return ONK_OK;
}

int stamp_writer_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int stamp_writer_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}

int stamp_writer_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int stamp_writer_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
