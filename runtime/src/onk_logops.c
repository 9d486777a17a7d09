/*
 * onk_logops.c - the operator's actions in the run log's metadata
 * (onika.h, RUN LOG and OPERATOR): each applied or refused command, with
 * the subsystem, the time and the cycle (tick) at which it was applied,
 * in the list "operator_actions" of FILE.csv.json, next to the job
 * transitions.  --replay-operator reads them back (onk_replay.c).
 *
 * The control threads put each action in a bounded lock-free ring (never
 * waiting: a full ring loses the action, counted as a lost note); the
 * log's thread keeps them all.  This file also holds the small JSON
 * writers and the growing arrays that the log's thread uses.
 */
#include "onk_log_impl.h"
#include "onk_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers of the run log's thread (also onk_log.c's and onk_logmeta.c's) ---- */

/* A JSON string and a JSON number (null when not finite). */
void onk_log_jstr(FILE *f, const char *s)
{
    if (!s) { fputs("null", f); return; }
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c == '\n') fputs("\\n", f);
        else if (*c == '\t') fputs("\\t", f);
        else if (*c < 0x20 || *c == 0x7f) fprintf(f, "\\u%04x", *c);
        else fputc(*c, f);
    }
    fputc('"', f);
}

void onk_log_jnum(FILE *f, double x)
{
    if (isfinite(x)) fprintf(f, "%.17g", x);
    else fputs("null", f);
}

/* Append a record of `size` bytes to the growing array *arr (the log's
 * thread keeps every note for the metadata).  0, or -1 when out of memory. */
int onk_log_keep(void *arr, size_t *n, size_t *cap, const void *rec, size_t size)
{
    void **a = arr;
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 64;
        void *grown = realloc(*a, c * size);
        if (!grown) return -1;
        *a = grown;
        *cap = c;
    }
    memcpy((uint8_t *)*a + *n * size, rec, size);
    (*n)++;
    return 0;
}

/* ---- the operator's actions ---------------------------------------------------- */


int onk_logops_init(onk_runlog *l) { return onk_ring_init(&l->ops, sizeof(op_rec), OPS_CAP); }

void onk_logops_free(onk_runlog *l)
{
    free(l->ops.slots);
    free(l->ol);
}

void onk_logops_note(onk_runlog *l, const onk_note *note)
{
    uint64_t pos;
    if (!note->result) return;
    op_rec *o = (op_rec *)onk_ring_claim(&l->ops, &pos);
    if (!o) {
        atomic_fetch_add(&l->lost_notes, 1);
        return;
    }
    o->r = *note->result;
    snprintf(o->text, sizeof o->text, "%s", note->text ? note->text : "");
    onk_ring_publish(&l->ops, pos);
}

int onk_logops_take(onk_runlog *l)
{
    int any = 0;
    const uint8_t *rec;
    while ((rec = onk_ring_peek(&l->ops)) && onk_log_keep(&l->ol, &l->n_ol, &l->cap_ol, rec, sizeof(op_rec)) == 0) {
        onk_ring_pop(&l->ops);
        any = 1;
    }
    return any;
}

static const char *const ACTION[] = { "set", "on", "off", "clear", "pause", "resume", "step", "stop" };
static const char *const STATUS[] = { "done", "deferred", "refused", "failed" };

static void write_one(onk_runlog *l, FILE *f, const op_rec *o)
{
    const onk_program *p = l->spec.prog;
    const onk_cmd_result *r = &o->r;
    const onk_cmd *c = &r->cmd;
    fputs("{\"subsystem\": ", f);
    if (r->subsystem >= 0 && (uint32_t)r->subsystem < p->n_subsystems) onk_log_jstr(f, p->subsystems[r->subsystem].name);
    else fputs("null", f);
    fprintf(f, ", \"time\": %.6f, \"cycle\": %llu, \"queued_cycle\": %llu, \"action\": \"%s\"", onk_ns_to_s(r->t_ns),
            (unsigned long long)r->tick, (unsigned long long)r->queued_tick,
            (unsigned)c->kind <= ONK_CMD_STOP ? ACTION[c->kind] : "?");
    if (c->kind <= ONK_CMD_CLEAR && c->task < p->n_tasks) {
        fputs(", \"task\": ", f);
        onk_log_jstr(f, p->tasks[c->task].name);
    }
    if (c->kind == ONK_CMD_SET && c->task < p->n_tasks && c->modifier < p->tasks[c->task].n_modifiers) {
        fputs(", \"modifier\": ", f);
        onk_log_jstr(f, p->tasks[c->task].modifiers[c->modifier].name);
        fputs(", \"values\": [", f);
        for (uint32_t i = 0; i < c->n_values && i < ONK_CMD_VALUES; i++) {
            if (i) fputs(", ", f);
            fprintf(f, "%.17g", c->values[i]); /* exact: replayed as given */
        }
        fputc(']', f);
    }
    if (c->kind == ONK_CMD_STEP) fprintf(f, ", \"n\": %llu", (unsigned long long)c->n);
    fprintf(f, ", \"status\": \"%s\"", (unsigned)r->status <= ONK_CMDR_FAILED ? STATUS[r->status] : "?");
    if (r->why[0]) {
        fputs(", \"why\": ", f);
        onk_log_jstr(f, r->why);
    }
    fputs(", \"text\": ", f);
    onk_log_jstr(f, o->text);
    fputc('}', f);
}

void onk_logops_write(onk_runlog *l, FILE *f)
{
    fputs("  \"operator_actions\": [", f);
    for (size_t i = 0; i < l->n_ol; i++) {
        fputs(i ? ",\n    " : "\n    ", f);
        write_one(l, f, &l->ol[i]);
    }
    fputs(l->n_ol ? "\n  ],\n" : "],\n", f);
}
