/*
 * logger.c - a run log of the joint positions, references and torques
 * (module logger), in the format of the program's --log: a CSV file with a
 * header row and one row per Cycle (time, cycle, the job of each
 * subsystem, q[joint]..., q_ref[joint]..., tau[joint]...), and beside it
 * FILE.json, the metadata (columns and units, NDOF, transitions, messages).
 * The runtime writes both (onika.h, MODULE SERVICES: onk_log_open_inputs);
 * this module only says when.
 *
 * Init   opens (truncates) the file named by the string modifier `file`.
 * Cycle  adds a row of the values just copied in: no I/O, no allocation
 *        (the runtime's log thread writes it).
 * Kill   closes the log: every row written, the metadata completed.
 *
 * The typed port accessors and the modifier indices come from the
 * generated logger.ports.h.
 */
#include "logger.ports.h"

int logger_init(onk_ctx *ctx)
{
    uint32_t n = logger_q_len(ctx);
    if ((uint32_t)logger_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", logger_NDOF(ctx)[0], n);
    const char *name = onk_mod_str(ctx, logger_MOD_file);
    if (!name[0]) return onk_fail(ctx, "modifier 'file' is empty: give the CSV file name");
    ctx->state = onk_log_open_inputs(ctx, name);
    return ctx->state ? ONK_OK : ONK_ERR;
}

int logger_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int logger_cycle(onk_ctx *ctx) { return onk_log_inputs(ctx, ctx->state); }

int logger_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int logger_kill(onk_ctx *ctx)
{
    int rc = onk_log_close_inputs(ctx, ctx->state);
    ctx->state = NULL;
    return rc;
}

/* Nothing fails after Init; an error of another kind is not this module's to recover. */
int logger_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }

int logger_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
