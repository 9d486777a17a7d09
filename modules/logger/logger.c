/*
 * logger.c - write joint positions, references and torques to a CSV file
 * (module logger).
 *
 * Init   opens (truncates) the file named by the string modifier `file` and
 *        writes the header  t,q[0],..,q[n-1],q_ref[0],..,tau[0],..,tau[n-1].
 * Cycle  appends one row: the task's time (s) and the values, all %.9g.
 * Off    flushes the file (a job boundary is a good moment for that).
 * Kill   closes it.
 * The stream gets a buffer allocated in Init, so Cycle does not allocate
 * (stdio writes into that buffer and flushes it when full).
 *
 * Port and modifier indices come from the generated logger.ports.h.
 */
#include "logger.ports.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define LOGGER_BUFSIZE 65536

typedef struct {
    uint32_t ndof;
    FILE *f;
    char *buf;          /* stdio buffer of f (LOGGER_BUFSIZE bytes) */
    char name[];        /* file name, for messages (copied in Init)   */
} logger_state;

/* Write one group of header columns: ",name[0],name[1],..." */
static void header_group(FILE *f, const char *name, uint32_t n)
{
    for (uint32_t j = 0; j < n; j++)
        fprintf(f, ",%s[%u]", name, j);
}

/* Write one group of values: ",v0,v1,..." */
static void row_group(FILE *f, const double *v, uint32_t n)
{
    for (uint32_t j = 0; j < n; j++)
        fprintf(f, ",%.9g", v[j]);
}

int logger_init(onk_ctx *ctx)
{
    uint32_t n = ctx->port_len[logger_PORT_q];
    if ((uint32_t)ONK_PORT(ctx, logger_PORT_NDOF, int32_t)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", ONK_PORT(ctx, logger_PORT_NDOF, int32_t)[0], n);
    const char *name = onk_mod_str(ctx, logger_MOD_file);
    if (!name[0]) return onk_fail(ctx, "modifier 'file' is empty: give the CSV file name");

    size_t len = strlen(name);
    logger_state *s = calloc(1, sizeof *s + len + 1);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s;
    s->ndof = n;
    memcpy(s->name, name, len + 1);
    s->buf = malloc(LOGGER_BUFSIZE);
    if (!s->buf) return onk_fail(ctx, "out of memory");
    s->f = fopen(name, "w");
    if (!s->f) return onk_fail(ctx, "cannot open log file '%s': %s", name, strerror(errno));
    setvbuf(s->f, s->buf, _IOFBF, LOGGER_BUFSIZE);

    fputs("t", s->f);
    header_group(s->f, "q", n);
    header_group(s->f, "q_ref", n);
    header_group(s->f, "tau", n);
    fputc('\n', s->f);
    if (ferror(s->f)) return onk_fail(ctx, "cannot write log file '%s'", name);
    return ONK_OK;
}

int logger_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int logger_cycle(onk_ctx *ctx)
{
    logger_state *s = ctx->state;
    fprintf(s->f, "%.9g", ctx->time_s);
    row_group(s->f, ONK_PORT(ctx, logger_PORT_q, double), s->ndof);
    row_group(s->f, ONK_PORT(ctx, logger_PORT_q_ref, double), s->ndof);
    row_group(s->f, ONK_PORT(ctx, logger_PORT_tau, double), s->ndof);
    fputc('\n', s->f);
    if (ferror(s->f)) return onk_fail(ctx, "cannot write log file '%s'", s->name);
    return ONK_OK;
}

int logger_off(onk_ctx *ctx)
{
    logger_state *s = ctx->state;
    if (fflush(s->f) != 0) return onk_fail(ctx, "cannot write log file '%s': %s", s->name, strerror(errno));
    return ONK_OK;
}

int logger_kill(onk_ctx *ctx)
{
    logger_state *s = ctx->state;
    int rc = ONK_OK;
    if (!s) return ONK_OK;
    if (s->f && fclose(s->f) != 0)
        rc = onk_fail(ctx, "cannot close log file '%s': %s", s->name, strerror(errno));
    free(s->buf); /* after fclose: it was the stream's buffer */
    free(s);
    ctx->state = NULL;
    return rc;
}

/* A write error (disk full...) does not go away by itself: not recovered. */
int logger_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }

/* Clear: try to flush again; the error indicator is reset first. */
int logger_clear(onk_ctx *ctx)
{
    logger_state *s = ctx->state;
    clearerr(s->f);
    if (fflush(s->f) != 0 || ferror(s->f)) return onk_fail(ctx, "log file '%s' still not writable", s->name);
    return ONK_OK;
}
