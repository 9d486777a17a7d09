/* bench_count.c - benchmark-only module: count_done at the n-th cycle after On (tests/bench). */
#include "bench_count.ports.h"

#include <stdlib.h>

int bench_count_init(onk_ctx *ctx)
{
    ctx->state = calloc(1, sizeof(uint64_t));
    return ctx->state ? ONK_OK : onk_fail(ctx, "out of memory");
}
int bench_count_on(onk_ctx *ctx) { *(uint64_t *)ctx->state = 0; return ONK_OK; }
int bench_count_cycle(onk_ctx *ctx)
{
    uint64_t *c = ctx->state;
    ONK_PORT(ctx, bench_count_PORT_count_done, uint8_t)[0] = ++*c >= (uint64_t)onk_mod(ctx, bench_count_MOD_n, 0);
    return ONK_OK;
}
int bench_count_off(onk_ctx *ctx) { ONK_PORT(ctx, bench_count_PORT_count_done, uint8_t)[0] = 0; return ONK_OK; }
int bench_count_kill(onk_ctx *ctx) { free(ctx->state); ctx->state = NULL; return ONK_OK; }
int bench_count_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int bench_count_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
