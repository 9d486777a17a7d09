/*
 * onk_rt.c - the cyclic executive: table validation, start-up allocation,
 * task life cycle, state variable transfers, job sequencing and
 * reconfiguration.  See include/onika.h for the semantics.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A path from the tables: absolute as is, else relative to the folder of
 * the running executable (so a program finds its model wherever it is run
 * from).  Allocated (at start-up only); NULL when out of memory. */
static char *exe_relative(const char *path)
{
    char exe[4096];
    ssize_t n = path[0] == '/' ? -1 : readlink("/proc/self/exe", exe, sizeof exe - 1);
    size_t dir = 0;
    if (n > 0) {
        exe[n] = 0;
        char *slash = strrchr(exe, '/');
        dir = slash ? (size_t)(slash - exe) + 1 : 0;
    }
    char *out = malloc(dir + strlen(path) + 1);
    if (!out) return NULL;
    memcpy(out, exe, dir);
    strcpy(out + dir, path);
    return out;
}

/* ------------------------------------------------------------------ */
/* small helpers                                                       */
/* ------------------------------------------------------------------ */

uint32_t onk_type_size(onk_type t)
{
    switch (t) {
    case ONK_BOOL: return 1;
    case ONK_I32: return 4;
    case ONK_I64: return 8;
    case ONK_F32: return 4;
    case ONK_F64: return 8;
    case ONK_U32: return 4;
    }
    return 0;
}

double onk_elem_as_double(onk_type t, const void *p, uint32_t i)
{
    switch (t) {
    case ONK_BOOL: { uint8_t v; memcpy(&v, (const uint8_t *)p + i, 1); return v; }
    case ONK_I32: { int32_t v; memcpy(&v, (const uint8_t *)p + 4u * i, 4); return v; }
    case ONK_I64: { int64_t v; memcpy(&v, (const uint8_t *)p + 8u * i, 8); return (double)v; }
    case ONK_F32: { float v; memcpy(&v, (const uint8_t *)p + 4u * i, 4); return v; }
    case ONK_F64: { double v; memcpy(&v, (const uint8_t *)p + 8u * i, 8); return v; }
    case ONK_U32: { uint32_t v; memcpy(&v, (const uint8_t *)p + 4u * i, 4); return v; }
    }
    return 0.0;
}

int onk_fail(onk_ctx *ctx, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, ap);
    va_end(ap);
    return ONK_ERR;
}

int onk_postcond_holds(const onk_postcond *pc, double v)
{
    switch (pc->op) {
    case ONK_OP_TRUE: return v != 0.0;
    case ONK_OP_EQ: return v == pc->value;
    case ONK_OP_NE: return v != pc->value;
    case ONK_OP_LT: return v < pc->value;
    case ONK_OP_LE: return v <= pc->value;
    case ONK_OP_GT: return v > pc->value;
    case ONK_OP_GE: return v >= pc->value;
    }
    return 0;
}

const char *onk_task_state_name(onk_task_state s)
{
    switch (s) {
    case ONK_TS_NOT_CREATED: return "not-created";
    case ONK_TS_CREATED: return "created";
    case ONK_TS_OFF: return "off";
    case ONK_TS_ON: return "on";
    case ONK_TS_ERROR: return "error";
    }
    return "?";
}

static double ns_to_s(uint64_t ns) { return (double)ns / 1e9; }

/* Decimal digits of v at p; returns their count. */
static size_t put_u64(char *p, uint64_t v)
{
    char tmp[20];
    size_t n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    for (size_t i = 0; i < n; i++) p[i] = tmp[n - 1 - i];
    return n;
}

/* The prefix "[t=1.234000 s, cycle 617] arm: " of a line of subsystem ss
 * at its current tick into line[cap]; returns its length (< cap), or -1.
 * A whole number of microseconds below 1e17 ns is written with integer
 * arithmetic: the same digits as "%.6f" of ns / 1e9 (the double is then
 * within 1e-8 s of the decimal value), without the cost of printf. */
static int say_prefix_at(char *line, size_t cap, const onk_ss_rt *ss, uint64_t tick)
{
    uint64_t ns = tick * ss->def->tick_ns;
    const char *name = ss->def->name;
    size_t nl = strlen(name);
    if (ns % 1000u == 0 && ns < 100000000000000000ull && nl + 80 < cap) {
        char *p = line;
        memcpy(p, "[t=", 3);
        p += 3;
        p += put_u64(p, ns / 1000000000u);
        *p++ = '.';
        uint64_t us = (ns / 1000u) % 1000000u;
        for (int d = 5; d >= 0; d--) {
            p[d] = (char)('0' + us % 10u);
            us /= 10u;
        }
        p += 6;
        memcpy(p, " s, cycle ", 10);
        p += 10;
        p += put_u64(p, tick);
        *p++ = ']';
        *p++ = ' ';
        memcpy(p, name, nl);
        p += nl;
        *p++ = ':';
        *p++ = ' ';
        return (int)(p - line);
    }
    int n = snprintf(line, cap, "[t=%.6f s, cycle %llu] %s: ", ns_to_s(ns), (unsigned long long)tick, name);
    if (n < 0) return -1;
    return (size_t)n < cap ? n : (int)cap - 1; /* truncated: ss_say still ends the line */
}

static int say_prefix(char *line, size_t cap, const onk_ss_rt *ss)
{
    return say_prefix_at(line, cap, ss, ss->tick);
}

/* Job transitions are recorded on the tick path as small records (see
 * print_transition) and formatted into lines of `out` by whoever flushes:
 * the watchdog thread within its poll period, the end of every
 * onk_rt_step / onk_rt_run, the end of the instant that recorded them when
 * no watchdog thread runs, any line to `err` first (so that both streams
 * sent to one file keep their order), shutdown and a watchdog trip.  Other
 * lines to `out` are written at once, after the records before them (one
 * stdio call per line, under out_lock, so lines of different threads never
 * interleave within a line). */
static void write_transitions(onk_rt *rt);

static void out_line(onk_rt *rt, const char *line, size_t len)
{
    pthread_mutex_lock(&rt->out_lock);
    write_transitions(rt); /* the lines recorded before this one first */
    fwrite(line, 1, len, rt->out);
    atomic_store_explicit(&rt->out_pending, 1, memory_order_relaxed);
    pthread_mutex_unlock(&rt->out_lock);
}

/* Write out the recorded transitions and flush `out`, under out_lock
 * (held by the caller).  out_pending is set after every record pushed and
 * every line written, and cleared here before the records are read: a
 * record pushed meanwhile leaves it set for the next flush. */
static void out_flush_locked(onk_rt *rt)
{
    if (!atomic_exchange(&rt->out_pending, 0)) return;
    write_transitions(rt);
    fflush(rt->out);
}

void onk_out_sync(onk_rt *rt)
{
    if (!atomic_load_explicit(&rt->out_pending, memory_order_relaxed)) return;
    pthread_mutex_lock(&rt->out_lock);
    out_flush_locked(rt);
    pthread_mutex_unlock(&rt->out_lock);
}

/* One line "[t=1.234000 s, cycle 617] arm: ..." for subsystem ss at its
 * current tick (fmt ends with a newline), on rt->out or rt->err.
 * Formatted on the stack and written with one stdio call, so that lines
 * printed by different subsystem threads never interleave within a line. */
static void ss_say(FILE *f, const onk_ss_rt *ss, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void ss_say(FILE *f, const onk_ss_rt *ss, const char *fmt, ...)
{
    char line[1024];
    int n = say_prefix(line, sizeof line, ss);
    if (n < 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line + n, sizeof line - (size_t)n, fmt, ap);
    va_end(ap);
    size_t len = strlen(line);
    if (len == sizeof line - 1) line[len - 1] = '\n'; /* truncated: still one line */
    onk_rt *rt = ss->rt;
    if (f == rt->out) {
        out_line(rt, line, len);
    } else {
        if (f == rt->err) onk_out_sync(rt);
        fputs(line, f);
    }
}

static uint32_t task_index(const onk_rt *rt, const onk_task_rt *ts) { return (uint32_t)(ts - rt->tasks); }

static const onk_job *cur_job(const onk_ss_rt *ss)
{
    return &ss->def->jobs[ss->def->steps[ss->step].job];
}

/* ------------------------------------------------------------------ */
/* validation of the constant tables                                   */
/* ------------------------------------------------------------------ */

#define VFAIL(...) do { fprintf(err, "onika: invalid program table: " __VA_ARGS__); \
                        fputc('\n', err); return -1; } while (0)

static int valid_type(onk_type t) { return onk_type_size(t) != 0; }

/* A variable usable as a symbolic length: scalar integer, fixed count 1. */
static int is_len_var(const onk_program *p, int32_t v)
{
    if (v < 0 || (uint32_t)v >= p->n_vars) return 0;
    const onk_var *lv = &p->vars[v];
    return (lv->type == ONK_I32 || lv->type == ONK_I64 || lv->type == ONK_U32) && lv->len_var < 0 &&
           lv->count == 1;
}

static int task_in_job(const onk_job *j, uint32_t t)
{
    for (uint32_t i = 0; i < j->n_tasks; i++)
        if (j->tasks[i] == t)
            return 1;
    return 0;
}

static int validate_vars(const onk_program *p, FILE *err)
{
    for (uint32_t v = 0; v < p->n_vars; v++) {
        const onk_var *var = &p->vars[v];
        if (!var->name) VFAIL("variable %u has no name", v);
        if (!valid_type(var->type)) VFAIL("variable %s: bad type %d", var->name, (int)var->type);
        uint32_t es = onk_type_size(var->type);
        if (var->capacity < 1) VFAIL("variable %s: capacity 0", var->name);
        if (var->offset % es) VFAIL("variable %s: offset %u not aligned to %u", var->name, var->offset, es);
        if ((uint64_t)var->offset + (uint64_t)var->capacity * es > p->table_size)
            VFAIL("variable %s: bytes %u..%llu outside table of %u bytes", var->name, var->offset,
                  (unsigned long long)var->offset + (unsigned long long)var->capacity * es, p->table_size);
        if (var->len_var < 0) {
            if (var->count < 1 || var->count > var->capacity)
                VFAIL("variable %s: count %u not in 1..%u", var->name, var->count, var->capacity);
        } else {
            if (!is_len_var(p, var->len_var))
                VFAIL("variable %s: len_var %d is not a scalar integer variable", var->name, var->len_var);
        }
        for (uint32_t w = 0; w < v; w++)
            if (strcmp(p->vars[w].name, var->name) == 0) VFAIL("variable %s defined twice", var->name);
    }
    return 0;
}

static int validate_tasks(const onk_program *p, FILE *err)
{
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        const onk_task *tk = &p->tasks[t];
        if (!tk->name) VFAIL("task %u has no name", t);
        if (!tk->module) VFAIL("task %s: no module", tk->name);
        if (tk->subsystem >= p->n_subsystems) VFAIL("task %s: subsystem %u out of range", tk->name, tk->subsystem);
        if (tk->n_ports && !tk->ports) VFAIL("task %s: ports missing", tk->name);
        for (uint32_t i = 0; i < tk->n_ports; i++) {
            if (tk->ports[i].var >= p->n_vars) VFAIL("task %s: port %u: variable out of range", tk->name, i);
            if ((unsigned)tk->ports[i].dir > ONK_OUT_BOTH) VFAIL("task %s: port %u: bad direction", tk->name, i);
        }
        if (tk->n_modifiers && !tk->modifiers) VFAIL("task %s: modifiers missing", tk->name);
        for (uint32_t i = 0; i < tk->n_modifiers; i++) {
            const onk_modifier *m = &tk->modifiers[i];
            if (!m->name) VFAIL("task %s: modifier %u has no name", tk->name, i);
            if (m->count < 1) VFAIL("task %s: modifier %s: count 0", tk->name, m->name);
            if ((unsigned)m->kind > ONK_MOD_PATH) VFAIL("task %s: modifier %s: bad kind", tk->name, m->name);
            if (m->kind == ONK_MOD_STRING || m->kind == ONK_MOD_PATH) {
                if (m->count != 1 || m->len_var >= 0) VFAIL("task %s: modifier %s: a string has count 1", tk->name, m->name);
                continue;
            }
            if (m->len_var >= 0 && !is_len_var(p, m->len_var))
                VFAIL("task %s: modifier %s: len_var %d is not a scalar integer variable", tk->name, m->name, m->len_var);
            if (!(m->min <= m->max)) VFAIL("task %s: modifier %s: min > max", tk->name, m->name);
            if (m->n_dflt > m->count || (m->len_var < 0 && m->n_dflt > 1 && m->n_dflt != m->count))
                VFAIL("task %s: modifier %s: %u defaults for %u elements", tk->name, m->name, m->n_dflt, m->count);
            for (uint32_t j = 0; m->dflt && j < (m->n_dflt ? m->n_dflt : m->count); j++)
                if (!(m->dflt[j] >= m->min && m->dflt[j] <= m->max))
                    VFAIL("task %s: modifier %s: default %g outside [%g, %g]", tk->name, m->name,
                          m->dflt[j], m->min, m->max);
        }
        if (tk->divisor == 0) {
            if ((unsigned)tk->event > ONK_EV_VAR_CHANGE) VFAIL("task %s: bad event", tk->name);
            if (tk->event == ONK_EV_VAR_CHANGE && (tk->event_var < 0 || (uint32_t)tk->event_var >= p->n_vars))
                VFAIL("task %s: event_var out of range", tk->name);
        }
        for (uint32_t u = 0; u < t; u++)
            if (strcmp(p->tasks[u].name, tk->name) == 0) VFAIL("task %s defined twice", tk->name);
    }
    if (p->n_tasks && !p->init_order) VFAIL("init_order missing");
    for (uint32_t i = 0; i < p->n_tasks; i++) {
        if (p->init_order[i] >= p->n_tasks) VFAIL("init_order[%u] out of range", i);
        for (uint32_t k = 0; k < i; k++)
            if (p->init_order[k] == p->init_order[i]) VFAIL("init_order lists task %u twice", p->init_order[i]);
    }
    return 0;
}

static int validate_subsystems(const onk_program *p, FILE *err)
{
    if (p->n_subsystems < 1 || !p->subsystems) VFAIL("no subsystem");
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        const onk_subsystem *ss = &p->subsystems[s];
        if (!ss->name) VFAIL("subsystem %u has no name", s);
        if (ss->tick_ns == 0) VFAIL("subsystem %s: tick_ns 0", ss->name);
        if (ss->n_steps < 1 || !ss->steps) VFAIL("subsystem %s: no step", ss->name);
        if (ss->n_jobs < 1 || !ss->jobs) VFAIL("subsystem %s: no job", ss->name);
        for (uint32_t j = 0; j < ss->n_jobs; j++) {
            const onk_job *job = &ss->jobs[j];
            if (!job->name) VFAIL("subsystem %s: job %u has no name", ss->name, j);
            if (job->n_tasks && !job->tasks) VFAIL("job %s: tasks missing", job->name);
            if (job->n_sinks && !job->sinks) VFAIL("job %s: sinks missing", job->name);
            for (uint32_t i = 0; i < job->n_tasks; i++) {
                if (job->tasks[i] >= p->n_tasks) VFAIL("job %s: task %u out of range", job->name, job->tasks[i]);
                if (p->tasks[job->tasks[i]].subsystem != s)
                    VFAIL("job %s: task %s belongs to another subsystem", job->name, p->tasks[job->tasks[i]].name);
            }
            const onk_postcond *pc = &job->post;
            if (pc->var >= 0) {
                if ((uint32_t)pc->var >= p->n_vars) VFAIL("job %s: post-condition variable out of range", job->name);
                if (pc->elem >= p->vars[pc->var].capacity) VFAIL("job %s: post-condition element out of range", job->name);
                if ((unsigned)pc->op > ONK_OP_GE) VFAIL("job %s: bad post-condition operator", job->name);
                int in_job = 0;
                for (uint32_t i = 0; i < job->n_tasks; i++) in_job |= (int32_t)job->tasks[i] == pc->writer;
                if (pc->writer >= 0 && !in_job) VFAIL("job %s: post-condition writer is not a task of the job", job->name);
                if (pc->writer < -1) VFAIL("job %s: bad post-condition writer", job->name);
            }
            if (!(job->timeout_s >= 0)) VFAIL("job %s: negative timeout", job->name);
            if ((unsigned)job->on_error > ONK_ON_ERROR_CLEAR) VFAIL("job %s: bad on_error policy", job->name);
            for (uint32_t k = 0; k < job->n_sinks; k++) {
                const onk_sink *sk = &job->sinks[k];
                if (sk->task >= p->n_tasks || !task_in_job(job, sk->task))
                    VFAIL("job %s: object sink %u: task not in the job", job->name, k);
                if (sk->modifier >= p->tasks[sk->task].n_modifiers)
                    VFAIL("job %s: object sink %u: modifier out of range", job->name, k);
            }
        }
        for (uint32_t i = 0; i < ss->n_steps; i++) {
            const onk_step *st = &ss->steps[i];
            if (st->job >= ss->n_jobs) VFAIL("subsystem %s: step %u: job out of range", ss->name, i);
            if (st->object < 0) continue;
            if ((uint32_t)st->object >= p->n_objects) VFAIL("subsystem %s: step %u: object out of range", ss->name, i);
            const onk_object *ob = &p->objects[st->object];
            const onk_job *job = &ss->jobs[st->job];
            if (job->n_sinks == 0) VFAIL("subsystem %s: step %u: job %s takes no object", ss->name, i, job->name);
            for (uint32_t k = 0; k < job->n_sinks; k++) {
                const onk_modifier *m = &p->tasks[job->sinks[k].task].modifiers[job->sinks[k].modifier];
                if (m->kind == ONK_MOD_STRING || m->kind == ONK_MOD_PATH)
                    VFAIL("step %u: object sink %s.%s is a string modifier", i, p->tasks[job->sinks[k].task].name, m->name);
                if (ob->count < 1 || (ob->count != 1 && (m->len_var < 0 ? ob->count != m->count : ob->count > m->count)))
                    VFAIL("step %u: object %s has %u values, modifier %s.%s takes %s%u", i, ob->name ? ob->name : "?",
                          ob->count, p->tasks[job->sinks[k].task].name, m->name, m->len_var < 0 ? "" : "at most ",
                          m->count);
                for (uint32_t e = 0; e < ob->count; e++)
                    if (!(ob->values[e] >= m->min && ob->values[e] <= m->max))
                        VFAIL("step %u: object value %g outside [%g, %g] of %s.%s", i, ob->values[e], m->min,
                              m->max, p->tasks[job->sinks[k].task].name, m->name);
            }
        }
    }
    uint32_t n_main = 0;
    for (uint32_t s = 0; s < p->n_subsystems; s++)
        n_main += !p->subsystems[s].service;
    if (n_main == 0) VFAIL("every subsystem is a service subsystem: the application could never end");
    for (uint32_t o = 0; o < p->n_objects; o++)
        if (p->objects[o].count && !p->objects[o].values) VFAIL("object %u has no values", o);
    return 0;
}

int onk_validate(const onk_program *p, FILE *err)
{
    if (!p) { fprintf(err, "onika: no program table\n"); return -1; }
    if (p->abi_version != ONK_ABI_VERSION)
        VFAIL("generated for runtime ABI %u, this runtime is ABI %d", p->abi_version, ONK_ABI_VERSION);
    if (p->n_vars && !p->vars) VFAIL("vars missing");
    if (p->n_tasks && !p->tasks) VFAIL("tasks missing");
    if (validate_vars(p, err) || validate_tasks(p, err) || validate_subsystems(p, err))
        return -1;
    return 0;
}

/* ------------------------------------------------------------------ */
/* start-up allocation                                                 */
/* ------------------------------------------------------------------ */

static uint32_t align8(uint32_t x) { return (x + 7u) & ~7u; }

static int list_of_in_init(onk_dir d) { return d == ONK_IN_CONST || d == ONK_IN_BOTH; }
static int list_of_out_init(onk_dir d) { return d == ONK_OUT_CONST || d == ONK_OUT_BOTH; }
static int list_of_in_cyc(onk_dir d) { return d == ONK_IN_VAR || d == ONK_IN_BOTH; }
static int list_of_out_cyc(onk_dir d) { return d == ONK_OUT_VAR || d == ONK_OUT_BOTH; }

/* Allocate a task's local table, port pointers and copy lists. */
static int task_alloc(onk_rt *rt, uint32_t t, uint32_t mod_base)
{
    const onk_program *p = rt->prog;
    onk_task_rt *ts = &rt->tasks[t];
    const onk_task *tk = &p->tasks[t];
    uint32_t np = tk->n_ports, nm = tk->n_modifiers;
    uint32_t *lofs = calloc(np ? np : 1, sizeof *lofs);
    if (!lofs) return -1;

    ts->def = tk;
    uint32_t size = 0;
    for (uint32_t i = 0; i < np; i++) {
        const onk_var *v = &p->vars[tk->ports[i].var];
        lofs[i] = size;
        size = align8(size + v->capacity * onk_type_size(v->type));
    }
    ts->local_size = size;
    ts->local = calloc(size ? size : 8, 1);
    ts->port_ptr = calloc(np ? np : 1, sizeof *ts->port_ptr);
    ts->port_len = calloc(np ? np : 1, sizeof *ts->port_len);
    ts->copies = calloc(np ? 2 * np : 1, sizeof *ts->copies);
    ts->fchk = calloc(np ? 2 * np : 1, sizeof *ts->fchk);
    ts->mod_ptr = calloc(nm ? nm : 1, sizeof *ts->mod_ptr);
    ts->mod_len = calloc(nm ? nm : 1, sizeof *ts->mod_len);
    ts->mod_str = calloc(nm ? nm : 1, sizeof *ts->mod_str);
    ts->mod_given = calloc(nm ? nm : 1, sizeof *ts->mod_given);
    ts->mod_own = calloc(nm ? nm : 1, sizeof *ts->mod_own);
    if (!ts->local || !ts->port_ptr || !ts->port_len || !ts->copies || !ts->fchk || !ts->mod_ptr || !ts->mod_len ||
        !ts->mod_str || !ts->mod_given || !ts->mod_own) {
        free(lofs);
        return -1;
    }
    for (uint32_t i = 0; i < np; i++)
        ts->port_ptr[i] = ts->local + lofs[i];

    /* The four flat copy lists, one after the other. */
    int (*const sel[ONK_L_N])(onk_dir) = { list_of_in_init, list_of_out_init, list_of_in_cyc, list_of_out_cyc };
    uint32_t n = 0;
    for (int l = 0; l < ONK_L_N; l++) {
        ts->list_start[l] = n;
        for (uint32_t i = 0; i < np; i++) {
            if (!sel[l](tk->ports[i].dir)) continue;
            ts->copies[n].g = rt->global + p->vars[tk->ports[i].var].offset;
            ts->copies[n].l = ts->local + lofs[i];
            ts->copies[n].bytes = 0; /* set at creation */
            ts->copies[n].port = i;
            n++;
        }
        ts->list_len[l] = n - ts->list_start[l];
    }
    free(lofs);

    /* Modifier slots point into the shared value array; defaults first. */
    uint32_t off = mod_base;
    for (uint32_t i = 0; i < nm; i++) {
        const onk_modifier *m = &tk->modifiers[i];
        double *dst = rt->mod_values + off;
        for (uint32_t j = 0; j < m->count; j++) {
            if (!m->dflt) dst[j] = 0.0;
            else if (m->n_dflt == 1) dst[j] = m->dflt[0];
            else dst[j] = (m->n_dflt == 0 || j < m->n_dflt) ? m->dflt[j] : 0.0;
        }
        /* a list default of a symbolic length must match it: checked at creation, like --set values */
        ts->mod_given[i] = m->n_dflt > 1 ? m->n_dflt : 0;
        ts->mod_ptr[i] = dst;
        ts->mod_len[i] = m->count;
        if (m->kind == ONK_MOD_STRING)
            ts->mod_str[i] = m->str_dflt ? m->str_dflt : "";
        if (m->kind == ONK_MOD_PATH) {
            ts->mod_own[i] = exe_relative(m->str_dflt ? m->str_dflt : "");
            if (!ts->mod_own[i]) return -1;
            ts->mod_str[i] = ts->mod_own[i];
        }
        off += m->count;
    }

    if (tk->divisor == 0 && tk->event == ONK_EV_VAR_CHANGE) {
        const onk_var *v = &p->vars[tk->event_var];
        ts->snapshot_bytes = v->capacity * onk_type_size(v->type);
        ts->snapshot = calloc(ts->snapshot_bytes, 1);
        if (!ts->snapshot) return -1;
    }

    onk_ctx *c = &ts->ctx;
    c->port = ts->port_ptr;
    c->port_len = ts->port_len;
    c->n_ports = np;
    c->mod = ts->mod_ptr;
    c->mod_len = ts->mod_len;
    c->mod_str = ts->mod_str;
    c->n_mods = nm;
    c->task = tk;
    c->reconfiguring = &rt->reconfiguring;
    uint64_t tick_ns = p->subsystems[tk->subsystem].tick_ns;
    c->dt_s = ns_to_s(tick_ns * (tk->divisor ? tk->divisor : 1));
    ts->state = ONK_TS_NOT_CREATED;
    return 0;
}

/* A task list of plan_tasks being built: append ts. */
static int plan_push(onk_ss_rt *ss, uint32_t *n, uint32_t *cap, onk_task_rt *ts)
{
    if (*n == *cap) {
        uint32_t c = *cap ? 2 * *cap : 64;
        onk_task_rt **p = realloc(ss->plan_tasks, c * sizeof *p);
        if (!p) return -1;
        ss->plan_tasks = p;
        *cap = c;
    }
    ss->plan_tasks[(*n)++] = ts;
    return 0;
}

/* Dynamic mode: the plan of every switch between consecutive steps of
 * subsystem ss (one per distinct pair of jobs and object or not, found
 * through a hash of the pairs).  need[] is scratch here (left all zero).
 * Returns 0, or -1 when out of memory. */
static int build_plans(onk_rt *rt, onk_ss_rt *ss)
{
    const onk_subsystem *d = ss->def;
    uint32_t n_steps = d->n_steps, n_tasks = rt->prog->n_tasks;
    ss->step_plan = malloc((n_steps ? n_steps : 1) * sizeof *ss->step_plan);
    uint32_t hcap = 16;
    while (hcap < 2 * n_steps) hcap *= 2;
    int32_t *hash = malloc(hcap * sizeof *hash);
    uint8_t *mark = calloc(n_tasks ? n_tasks : 1, 1); /* 1: in from, 2: in to, 4: sink of to */
    ss->plans = malloc((n_steps ? n_steps : 1) * sizeof *ss->plans);
    if (!ss->step_plan || !hash || !mark || !ss->plans) {
        free(hash);
        free(mark);
        return -1;
    }
    for (uint32_t i = 0; i < hcap; i++) hash[i] = -1;
    uint32_t n = 0, cap = 0;
    int rc = 0;
    if (n_steps) ss->step_plan[0] = -1;
    for (uint32_t k = 1; k < n_steps && !rc; k++) {
        uint32_t from = d->steps[k - 1].job, to = d->steps[k].job;
        int object = d->steps[k].object >= 0;
        uint64_t key = ((uint64_t)from << 32) | ((uint64_t)to << 1) | (uint64_t)object;
        uint32_t h = (uint32_t)((key * 0x9e3779b97f4a7c15ull) >> 32) & (hcap - 1);
        while (hash[h] >= 0) {
            const onk_plan *q = &ss->plans[hash[h]];
            if (q->from == from && q->to == to && q->object == object) break;
            h = (h + 1) & (hcap - 1);
        }
        if (hash[h] >= 0) {
            ss->step_plan[k] = hash[h];
            continue;
        }
        onk_plan *pl = &ss->plans[ss->n_plans];
        memset(pl, 0, sizeof *pl);
        pl->from = from;
        pl->to = to;
        pl->object = object;
        onk_task_rt **fb = ss->job_tasks + ss->job_first[from], **fe = ss->job_tasks + ss->job_first[from + 1];
        onk_task_rt **tb = ss->job_tasks + ss->job_first[to], **te = ss->job_tasks + ss->job_first[to + 1];
        for (onk_task_rt **t = fb; t < fe; t++) mark[task_index(rt, *t)] |= 1;
        for (onk_task_rt **t = tb; t < te; t++) mark[task_index(rt, *t)] |= 2;
        if (object)
            for (uint32_t i = 0; i < d->jobs[to].n_sinks; i++) mark[d->jobs[to].sinks[i].task] |= 4;
#define PUSH(ts) do { if (plan_push(ss, &n, &cap, (ts))) rc = -1; } while (0)
        pl->off = n;
        for (onk_task_rt **t = fe; t-- > fb;) {
            uint8_t m = mark[task_index(rt, *t)];
            if (!(m & 2) || (m & 4)) PUSH(*t);
        }
        pl->n_off = n - pl->off;
        pl->on = n;
        for (onk_task_rt **t = tb; t < te; t++) {
            uint8_t m = mark[task_index(rt, *t)];
            if (!(m & 1) || (m & 4)) PUSH(*t);
        }
        pl->n_on = n - pl->on;
        pl->clr = n;
        for (onk_task_rt **t = fb; t < fe; t++)
            if (!(mark[task_index(rt, *t)] & 2)) PUSH(*t);
        pl->n_clr = n - pl->clr;
        pl->set = n;
        for (onk_task_rt **t = tb; t < te; t++)
            if (!(mark[task_index(rt, *t)] & 1)) PUSH(*t);
        pl->n_set = n - pl->set;
        pl->ap = n;
        for (onk_task_rt **t = tb; t < te; t++)
            if ((*t)->def->divisor == 0) PUSH(*t);
        pl->n_ap = n - pl->ap;
#undef PUSH
        for (onk_task_rt **t = fb; t < fe; t++) mark[task_index(rt, *t)] = 0;
        for (onk_task_rt **t = tb; t < te; t++) mark[task_index(rt, *t)] = 0;
        if (object)
            for (uint32_t i = 0; i < d->jobs[to].n_sinks; i++) mark[d->jobs[to].sinks[i].task] = 0;
        hash[h] = (int32_t)ss->n_plans;
        ss->step_plan[k] = (int32_t)ss->n_plans++;
    }
    free(hash);
    free(mark);
    return rc;
}

onk_rt *onk_rt_new(const onk_program *prog, const onk_config *cfg, FILE *out, FILE *err, int *code)
{
    *code = ONK_EXIT_STARTUP;
    if (onk_validate(prog, err))
        return NULL;
    onk_rt *rt = calloc(1, sizeof *rt);
    if (!rt) { fprintf(err, "onika: out of memory\n"); return NULL; }
    rt->prog = prog;
    if (cfg)
        rt->cfg = *cfg;
    else
        rt->cfg.mode = prog->default_mode;
    rt->out = out;
    rt->err = err;
    atomic_init(&rt->reconfiguring, 0);
    if (pthread_mutex_init(&rt->lock, NULL) != 0) {
        fprintf(err, "onika: cannot create the state variable table lock\n");
        free(rt);
        return NULL;
    }
    rt->lock_ok = 1;
    rt->table_shared = prog->n_subsystems > 1;
    rt->dur_ns = rt->cfg.duration_s > 0 ? (uint64_t)llround(rt->cfg.duration_s * 1e9) : UINT64_MAX;
    atomic_init(&rt->out_pending, 0);
    if (pthread_mutex_init(&rt->life_lock, NULL) != 0 || pthread_mutex_init(&rt->log_lock, NULL) != 0 ||
        pthread_mutex_init(&rt->sync, NULL) != 0 || pthread_cond_init(&rt->main_cv, NULL) != 0 ||
        pthread_mutex_init(&rt->out_lock, NULL) != 0 || sem_init(&rt->doorbell, 0, 0) != 0) {
        fprintf(err, "onika: cannot create the runtime's locks\n");
        pthread_mutex_destroy(&rt->lock);
        free(rt);
        return NULL;
    }
    rt->sync_ok = 1;
    atomic_init(&rt->stop, ONK_RUNNING);
    rt->result = ONK_RUNNING;
    rt->shut = 1; /* nothing to shut down until started */

    uint32_t n_mod_values = 0;
    for (uint32_t t = 0; t < prog->n_tasks; t++)
        for (uint32_t i = 0; i < prog->tasks[t].n_modifiers; i++)
            n_mod_values += prog->tasks[t].modifiers[i].count;

    rt->global = calloc(prog->table_size ? prog->table_size : 8, 1);
    rt->var_count = calloc(prog->n_vars ? prog->n_vars : 1, sizeof *rt->var_count);
    rt->tasks = calloc(prog->n_tasks ? prog->n_tasks : 1, sizeof *rt->tasks);
    rt->ss = calloc(prog->n_subsystems, sizeof *rt->ss);
    rt->mod_values = calloc(n_mod_values ? n_mod_values : 1, sizeof *rt->mod_values);
    if (!rt->global || !rt->var_count || !rt->tasks || !rt->ss || !rt->mod_values)
        goto oom;

    for (uint32_t v = 0; v < prog->n_vars; v++) {
        const onk_var *var = &prog->vars[v];
        if (var->init)
            memcpy(rt->global + var->offset, var->init, var->capacity * onk_type_size(var->type));
        rt->var_count[v] = var->len_var < 0 ? var->count : var->capacity;
    }
    uint32_t mod_base = 0;
    for (uint32_t t = 0; t < prog->n_tasks; t++) {
        if (task_alloc(rt, t, mod_base))
            goto oom;
        for (uint32_t i = 0; i < prog->tasks[t].n_modifiers; i++)
            mod_base += prog->tasks[t].modifiers[i].count;
    }
    for (uint32_t s = 0; s < prog->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->rt = rt;
        atomic_init(&ss->trans_head, 0);
        atomic_init(&ss->trans_tail, 0);
        ss->def = &prog->subsystems[s];
        ss->index = s;
        ss->rc = ONK_RUNNING;
        ss->need = calloc(prog->n_tasks ? prog->n_tasks : 1, 1);
        ss->job_timeout_ns = calloc(ss->def->n_jobs ? ss->def->n_jobs : 1, sizeof *ss->job_timeout_ns);
        if (ss->job_timeout_ns)
            for (uint32_t j = 0; j < ss->def->n_jobs; j++) {
                double to = ss->def->jobs[j].timeout_s;
                ss->job_timeout_ns[j] = to > 0 ? (uint64_t)llround(to * 1e9) : 0;
            }
        ss->hist = calloc(ONK_HIST_BINS + 1, sizeof *ss->hist);
        uint32_t n_own = 0, n_ev = 0;
        for (uint32_t t = 0; t < prog->n_tasks; t++)
            if (prog->tasks[t].subsystem == s) {
                n_own++;
                n_ev += rt->tasks[t].snapshot != NULL;
            }
        ss->order = calloc(n_own ? n_own : 1, sizeof *ss->order);
        ss->on = ss->on_buf = calloc(n_own ? n_own : 1, sizeof *ss->on);
        ss->run = ss->run_buf = calloc(n_own ? n_own : 1, sizeof *ss->run);
        ss->ev = calloc(n_ev ? n_ev : 1, sizeof *ss->ev);
        if (!ss->need || !ss->job_timeout_ns || !ss->hist || !ss->order || !ss->on || !ss->run || !ss->ev)
            goto oom;
        for (uint32_t i = 0; i < prog->n_tasks; i++) {
            onk_task_rt *ts = &rt->tasks[prog->init_order[i]];
            if (ts->def->subsystem != s) continue;
            ss->order[ss->n_order++] = ts;
            if (ts->snapshot) ss->ev[ss->n_ev++] = ts;
        }
        ss->on_dirty = 1;
        /* each job's tasks in init order (the order of its On calls) */
        uint32_t n_jt = 0;
        for (uint32_t j = 0; j < ss->def->n_jobs; j++) n_jt += ss->def->jobs[j].n_tasks;
        ss->job_tasks = calloc(n_jt ? n_jt : 1, sizeof *ss->job_tasks);
        ss->job_first = calloc(ss->def->n_jobs + 1, sizeof *ss->job_first);
        ss->job_run = calloc(n_jt ? n_jt : 1, sizeof *ss->job_run);
        if (!ss->job_tasks || !ss->job_first || !ss->job_run) goto oom;
        n_jt = 0;
        for (uint32_t j = 0; j < ss->def->n_jobs; j++) {
            const onk_job *jb = &ss->def->jobs[j];
            ss->job_first[j] = n_jt;
            for (uint32_t k = 0; k < jb->n_tasks; k++) ss->need[jb->tasks[k]] = 1;
            for (uint32_t i = 0; i < ss->n_order; i++)
                if (ss->need[task_index(rt, ss->order[i])]) {
                    ss->job_run[n_jt] = &ss->order[i]->run;
                    ss->job_tasks[n_jt++] = ss->order[i];
                }
            for (uint32_t k = 0; k < jb->n_tasks; k++) ss->need[jb->tasks[k]] = 0;
        }
        ss->job_first[ss->def->n_jobs] = n_jt;
        ss->need_job = -1;
        if (rt->cfg.mode == ONK_MODE_DYNAMIC && build_plans(rt, ss)) goto oom;
        if (pthread_cond_init(&ss->go, NULL) != 0) {
            fprintf(err, "onika: cannot create the runtime's locks\n");
            onk_rt_free(rt);
            return NULL;
        }
        ss->go_ok = 1;
    }

    for (uint32_t i = 0; i < rt->cfg.n_sets; i++) {
        if (onk_apply_set(rt, rt->cfg.sets[i])) {
            *code = ONK_EXIT_USAGE;
            onk_rt_free(rt);
            return NULL;
        }
    }
    int lrc = onk_log_open(rt);
    if (lrc) {
        *code = lrc;
        onk_rt_free(rt);
        return NULL;
    }
    *code = 0;
    return rt;

oom:
    fprintf(err, "onika: out of memory at start-up\n");
    onk_rt_free(rt);
    return NULL;
}

void onk_rt_free(onk_rt *rt)
{
    if (!rt) return;
    onk_rt_shutdown(rt);
    onk_log_close(rt);
    if (rt->tasks) {
        for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
            onk_task_rt *ts = &rt->tasks[t];
            free(ts->local);
            free(ts->port_ptr);
            free(ts->port_len);
            free(ts->copies);
            free(ts->fchk);
            free(ts->mod_ptr);
            free(ts->mod_len);
            free(ts->mod_str);
            free(ts->mod_given);
            for (uint32_t i = 0; ts->mod_own && i < ts->def->n_modifiers; i++)
                free(ts->mod_own[i]);
            free(ts->mod_own);
            free(ts->snapshot);
        }
    }
    if (rt->ss)
        for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
            free(rt->ss[s].need);
            free(rt->ss[s].job_timeout_ns);
            free(rt->ss[s].job_tasks);
            free(rt->ss[s].job_first);
            free(rt->ss[s].order);
            free(rt->ss[s].on_buf);
            free(rt->ss[s].run_buf);
            free(rt->ss[s].job_run);
            free(rt->ss[s].plans);
            free(rt->ss[s].step_plan);
            free(rt->ss[s].plan_tasks);
            free(rt->ss[s].ev);
            free(rt->ss[s].hist);
            if (rt->ss[s].go_ok)
                pthread_cond_destroy(&rt->ss[s].go);
        }
    free(rt->global);
    free(rt->var_count);
    free(rt->tasks);
    free(rt->ss);
    free(rt->mod_values);
    if (rt->lock_ok)
        pthread_mutex_destroy(&rt->lock);
    if (rt->sync_ok) {
        pthread_mutex_destroy(&rt->life_lock);
        pthread_mutex_destroy(&rt->log_lock);
        pthread_mutex_destroy(&rt->sync);
        pthread_mutex_destroy(&rt->out_lock);
        pthread_cond_destroy(&rt->main_cv);
        sem_destroy(&rt->doorbell);
    }
    free(rt);
}

/* ------------------------------------------------------------------ */
/* --set TASK.MOD=V[,V...]  (start-up only)                            */
/* ------------------------------------------------------------------ */

int onk_apply_set(onk_rt *rt, const char *spec)
{
    const onk_program *p = rt->prog;
    FILE *err = rt->err;
    const char *dot = strchr(spec, '.');
    const char *eq = strchr(spec, '=');
    if (!dot || !eq || dot > eq || dot == spec || eq == dot + 1) {
        fprintf(err, "onika: --set %s: expected TASK.MODIFIER=VALUE\n", spec);
        return -1;
    }
    size_t tlen = (size_t)(dot - spec), mlen = (size_t)(eq - dot - 1);
    uint32_t t;
    for (t = 0; t < p->n_tasks; t++)
        if (strlen(p->tasks[t].name) == tlen && strncmp(p->tasks[t].name, spec, tlen) == 0)
            break;
    if (t == p->n_tasks) {
        fprintf(err, "onika: --set %s: unknown task '%.*s' (tasks:", spec, (int)tlen, spec);
        for (uint32_t u = 0; u < p->n_tasks; u++)
            fprintf(err, " %s", p->tasks[u].name);
        fprintf(err, ")\n");
        return -1;
    }
    const onk_task *tk = &p->tasks[t];
    uint32_t m;
    for (m = 0; m < tk->n_modifiers; m++)
        if (strlen(tk->modifiers[m].name) == mlen && strncmp(tk->modifiers[m].name, dot + 1, mlen) == 0)
            break;
    if (m == tk->n_modifiers) {
        fprintf(err, "onika: --set %s: task '%s' has no modifier '%.*s' (modifiers:", spec, tk->name,
                (int)mlen, dot + 1);
        for (uint32_t u = 0; u < tk->n_modifiers; u++)
            fprintf(err, " %s", tk->modifiers[u].name);
        fprintf(err, ")\n");
        return -1;
    }
    const onk_modifier *md = &tk->modifiers[m];
    onk_task_rt *ts = &rt->tasks[t];
    if (md->kind == ONK_MOD_STRING || md->kind == ONK_MOD_PATH) {
        ts->mod_str[m] = eq + 1; /* argv outlives the runtime; a path is relative to the current folder */
        ts->mod_given[m] = 1;
        return 0;
    }
    double *dst = (double *)ts->mod_ptr[m];
    uint32_t n = 0;
    const char *s = eq + 1;
    for (;;) {
        if (n == md->count) {
            fprintf(err, "onika: --set %s: %s.%s takes %s%u value(s)\n", spec, tk->name, md->name,
                    md->len_var >= 0 ? "at most " : "", md->count);
            return -1;
        }
        double v;
        char *end;
        if (md->kind == ONK_MOD_BOOL && strncmp(s, "true", 4) == 0 && (s[4] == ',' || s[4] == 0)) {
            v = 1; end = (char *)s + 4;
        } else if (md->kind == ONK_MOD_BOOL && strncmp(s, "false", 5) == 0 && (s[5] == ',' || s[5] == 0)) {
            v = 0; end = (char *)s + 5;
        } else {
            v = strtod(s, &end);
            if (end == s || (*end != ',' && *end != 0) || !isfinite(v)) {
                fprintf(err, "onika: --set %s: '%.*s' is not a number\n", spec, (int)strcspn(s, ","), s);
                return -1;
            }
        }
        if ((md->kind == ONK_MOD_INT || md->kind == ONK_MOD_BOOL) && v != floor(v)) {
            fprintf(err, "onika: --set %s: %s.%s takes integers, got %g\n", spec, tk->name, md->name, v);
            return -1;
        }
        if (md->kind == ONK_MOD_BOOL && v != 0 && v != 1) {
            fprintf(err, "onika: --set %s: %s.%s is a bool (0/1/true/false)\n", spec, tk->name, md->name);
            return -1;
        }
        if (!(v >= md->min && v <= md->max)) {
            fprintf(err, "onika: --set %s: value %g out of range [%g, %g] for %s.%s\n", spec, v, md->min, md->max,
                    tk->name, md->name);
            return -1;
        }
        dst[n++] = v;
        if (*end == 0) break;
        s = end + 1;
    }
    if (n != 1 && md->len_var < 0 && n != md->count) {
        fprintf(err, "onika: --set %s: %s.%s takes %u value(s) (or 1 for all), got %u\n", spec, tk->name, md->name,
                md->count, n);
        return -1;
    }
    for (uint32_t j = 1; n == 1 && j < md->count; j++)
        dst[j] = dst[0];
    ts->mod_given[m] = n;
    return 0;
}

/* ------------------------------------------------------------------ */
/* state variable transfers                                            */
/* ------------------------------------------------------------------ */

/* The copy entries [c, end) in (global -> local, in = 1) or out, as one
 * complete set under the table lock; `shared` is rt->table_shared (read
 * once by the caller: it does not change after start-up). */
static inline void copy_range(onk_rt *rt, const onk_copy *c, const onk_copy *end, int in, int shared)
{
    if (c == end) return;
    if (shared) pthread_mutex_lock(&rt->lock);
    if (in)
        for (; c < end; c++) memcpy(c->l, c->g, c->bytes);
    else
        for (; c < end; c++) memcpy(c->g, c->l, c->bytes);
    if (shared) pthread_mutex_unlock(&rt->lock);
}

/* Copy list l of task ts in or out (copy_range). */
static inline void copy_in(onk_rt *rt, const onk_task_rt *ts, int l, int shared)
{
    const onk_copy *c = ts->copies + ts->list_start[l];
    copy_range(rt, c, c + ts->list_len[l], 1, shared);
}

static inline void copy_out(onk_rt *rt, const onk_task_rt *ts, int l, int shared)
{
    const onk_copy *c = ts->copies + ts->list_start[l];
    copy_range(rt, c, c + ts->list_len[l], 0, shared);
}

static void xfer(onk_rt *rt, onk_task_rt *ts, int l)
{
    if (l == ONK_L_INIT_IN || l == ONK_L_CYC_IN) copy_in(rt, ts, l, rt->table_shared);
    else copy_out(rt, ts, l, rt->table_shared);
}

/* Current value of the length variable lv in the global table. */
static int64_t len_value(onk_rt *rt, int32_t lv)
{
    const onk_var *v = &rt->prog->vars[lv];
    onk_table_lock(rt);
    double d = onk_elem_as_double(v->type, rt->global + v->offset, 0);
    onk_table_unlock(rt);
    return (int64_t)d;
}

/* Element count of variable v now (symbolic lengths read from the table). */
static int64_t var_len_now(onk_rt *rt, uint32_t v)
{
    const onk_var *var = &rt->prog->vars[v];
    return var->len_var < 0 ? var->count : len_value(rt, var->len_var);
}

/* Values given to modifier slot m (1 = all elements) fit its length. */
static int mod_len_ok(const onk_task_rt *ts, uint32_t m)
{
    return ts->mod_given[m] <= 1 || ts->mod_given[m] == ts->mod_len[m];
}

/* ------------------------------------------------------------------ */
/* task life cycle                                                     */
/* ------------------------------------------------------------------ */

/* The subsystem's current time in seconds (computed once per tick). */
static double ss_time_s(onk_ss_rt *ss)
{
    if (ss->time_tick != ss->tick + 1) {
        ss->time_s = ns_to_s(ss->tick * ss->def->tick_ns);
        ss->time_tick = ss->tick + 1;
    }
    return ss->time_s;
}

static void set_time(onk_rt *rt, onk_task_rt *ts)
{
    onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
    ts->ctx.tick = ss->tick;
    ts->ctx.time_s = ss_time_s(ss);
}

/* Every change of a task's state goes through here: the subsystem's list
 * of ON tasks is rebuilt before its next cycle pass, and its count of
 * tasks in ERROR kept (job control's passes run only when it is > 0). */
static void set_state(onk_rt *rt, onk_task_rt *ts, onk_task_state st)
{
    onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
    if (ts->state == ONK_TS_ERROR) ss->n_err--;
    if (st == ONK_TS_ERROR) ss->n_err++;
    ts->state = st;
    ss->on_dirty = 1;
}

/* The task entered ERROR: job control is told at the end of the tick. */
static void set_report(onk_rt *rt, onk_task_rt *ts)
{
    ts->report = 1;
    rt->ss[ts->def->subsystem].report_any = 1;
}

static const char *const routine_name[] = { "?", "Init", "On", "Cycle", "Off", "Kill", "Error", "Clear" };

static uint64_t mono_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* A task's period in ns (aperiodic: its subsystem's tick). */
static uint64_t period_ns(const onk_rt *rt, const onk_task_rt *ts)
{
    return rt->prog->subsystems[ts->def->subsystem].tick_ns * (ts->def->divisor ? ts->def->divisor : 1);
}

/* Call routine r of task ts (ONK_R_*): a NULL routine returns ONK_OK, or
 * ONK_ERR for Error (not recovered).  While it runs, ts->wd holds the
 * number of this entry and the routine (the watchdog thread times how long
 * it stays the same with its own clock: no clock call here); with --trace every call but Cycle is printed; in
 * real time a Cycle longer than the task's period is an overrun. */
/* Routine f (routine r) of task ts, between the watchdog's marks. */
static inline int call_marked(onk_task_rt *ts, int r, onk_fn f)
{
    ts->ctx.errmsg[0] = 0;
    /* the watchdog samples this: the same entry seen for too long is a hang */
    atomic_store_explicit(&ts->wd, (++ts->wd_entries << 3) | (uint64_t)r, memory_order_relaxed);
    int rc = f(&ts->ctx) == ONK_OK ? ONK_OK : ONK_ERR;
    atomic_store_explicit(&ts->wd, 0, memory_order_relaxed);
    return rc;
}

/* A Cycle in real time: timed, and an overrun reported. */
static __attribute__((noinline)) int call_timed(onk_rt *rt, onk_task_rt *ts, onk_fn f)
{
    uint64_t t0 = mono_ns();
    int rc = call_marked(ts, ONK_R_CYCLE, f);
    uint64_t d = mono_ns() - t0, per = period_ns(rt, ts);
    if (d > ts->cycle_max_ns) ts->cycle_max_ns = d;
    if (d > per && ts->overruns++ == 0)
        ss_say(rt->err, &rt->ss[ts->def->subsystem],
               "task %s: overrun: its Cycle took %.3f ms, longer than its period %.3f ms (the count is "
               "printed at the end)\n", ts->def->name, (double)d / 1e6, (double)per / 1e6);
    return rc;
}

static __attribute__((noinline)) void trace_call(onk_rt *rt, const onk_task_rt *ts, int r)
{
    fprintf(rt->err, "onika: trace: task %s: %s\n", ts->def->name, routine_name[r]);
}

static inline int call_fn(onk_rt *rt, onk_task_rt *ts, int r, onk_fn f)
{
    if (rt->cfg.trace && r != ONK_R_CYCLE) trace_call(rt, ts, r);
    if (!f) return r == ONK_R_ERROR ? ONK_ERR : ONK_OK;
    if (r == ONK_R_CYCLE && rt->cfg.realtime) return call_timed(rt, ts, f);
    return call_marked(ts, r, f);
}

static int call(onk_rt *rt, onk_task_rt *ts, int r)
{
    const onk_module *m = ts->def->module;
    onk_fn f = r == ONK_R_INIT ? m->init : r == ONK_R_ON ? m->on : r == ONK_R_CYCLE ? m->cycle :
               r == ONK_R_OFF ? m->off : r == ONK_R_KILL ? m->kill : r == ONK_R_ERROR ? m->error : m->clear;
    return call_fn(rt, ts, r, f);
}

static const char *msg_of(const onk_ctx *c) { return c->errmsg[0] ? c->errmsg : "(no message)"; }

/* After an error in on/cycle/off: call Error; return 1 if recovered. */
static int task_error(onk_rt *rt, onk_task_rt *ts, const char *where)
{
    onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
    char msg[ONK_ERRMSG_MAX];
    snprintf(msg, sizeof msg, "%s", msg_of(&ts->ctx));
    int rec = call(rt, ts, ONK_R_ERROR) == ONK_OK;
    ss_say(rt->err, ss, "task %s: %s error: %s (%s)\n", ts->def->name, where, msg,
            rec ? "recovered" : "not recovered, task suspended");
    if (!rec) {
        set_state(rt, ts, ONK_TS_ERROR);
        set_report(rt, ts);
        snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s", msg);
    }
    return rec;
}

/* Port index of task tk's out-const port on variable v, or -1. */
static int32_t own_out_const(const onk_task *tk, uint32_t v)
{
    for (uint32_t i = 0; i < tk->n_ports; i++)
        if (tk->ports[i].var == v && tk->ports[i].dir == ONK_OUT_CONST) return (int32_t)i;
    return -1;
}

/* Byte counts of the task's copy lists from its resolved port lengths. */
static void set_copy_bytes(onk_rt *rt, onk_task_rt *ts)
{
    uint32_t n_copies = ts->list_start[ONK_L_CYC_OUT] + ts->list_len[ONK_L_CYC_OUT];
    for (uint32_t k = 0; k < n_copies; k++) {
        onk_copy *c = &ts->copies[k];
        const onk_var *var = &rt->prog->vars[ts->def->ports[c->port].var];
        c->bytes = ts->port_len[c->port] * onk_type_size(var->type);
    }
    /* the float slots of each list, for the check before a copy-out:
     * doubles first, then floats */
    uint32_t n = 0;
    for (int l = 0; l < ONK_L_N; l++) {
        ts->fchk_start[l] = n;
        const onk_copy *c = ts->copies + ts->list_start[l];
        for (int pass = 0; pass < 2; pass++) {
            onk_type want = pass == 0 ? ONK_F64 : ONK_F32;
            uint32_t first = n;
            for (uint32_t i = 0; i < ts->list_len[l]; i++) {
                if (rt->prog->vars[ts->def->ports[c[i].port].var].type != want || ts->port_len[c[i].port] == 0)
                    continue;
                ts->fchk[n].p = c[i].l;
                ts->fchk[n].n = ts->port_len[c[i].port];
                n++;
            }
            if (pass == 0) ts->fchk_n64[l] = n - first;
            else ts->fchk_n32[l] = n - first;
        }
    }
    /* the cycle pass's view of the task */
    onk_run *r = &ts->run;
    r->ts = ts;
    r->cycle = rt->cfg.realtime ? NULL : ts->def->module->cycle;
    r->in = ts->copies + ts->list_start[ONK_L_CYC_IN];
    r->in_end = r->in + ts->list_len[ONK_L_CYC_IN];
    r->out = ts->copies + ts->list_start[ONK_L_CYC_OUT];
    r->out_end = r->out + ts->list_len[ONK_L_CYC_OUT];
    r->f64 = ts->fchk + ts->fchk_start[ONK_L_CYC_OUT];
    r->f32 = r->f64 + ts->fchk_n64[ONK_L_CYC_OUT];
    r->f_end = r->f32 + ts->fchk_n32[ONK_L_CYC_OUT];
    r->divisor = ts->def->divisor;
    r->critical = ts->def->critical;
}


/* Does a float slot in [f, f32) (doubles) or [f32, end) (floats) hold a
 * NaN or an infinity (every exponent bit set)?  No branch per element:
 * (bits & EXP) + the exponent's lowest bit carries into the sign bit
 * exactly when every exponent bit is set; every slot has n >= 1. */
static inline int run_nonfinite(const onk_fchk *f, const onk_fchk *f32, const onk_fchk *end)
{
    const uint64_t E = 0x7ff0000000000000ull, L = 0x0010000000000000ull;
    uint64_t bad = 0;
    for (; f < f32; f++) {
        const uint8_t *p = f->p, *pe = p + 8u * (f->n & ~1u);
        for (; p < pe; p += 16) {
            uint64_t b[2];
            memcpy(b, p, 16);
            bad |= ((b[0] & E) + L) | ((b[1] & E) + L);
        }
        if (f->n & 1u) {
            uint64_t b;
            memcpy(&b, p, 8);
            bad |= (b & E) + L;
        }
    }
    uint32_t bad32 = 0;
    for (; f < end; f++) {
        const uint8_t *p = f->p, *pe = p + 4u * f->n;
        do {
            uint32_t b;
            memcpy(&b, p, 4);
            bad32 |= (b & 0x7f800000u) + 0x00800000u;
        } while ((p += 4) < pe);
    }
    return ((bad >> 63) | (bad32 >> 31)) != 0;
}

/* Quick test: does a float slot of copy list l hold a NaN or an infinity?
 * (run_nonfinite; nonfinite() then names the first one) */
static inline int any_nonfinite(const onk_task_rt *ts, int l)
{
    const onk_fchk *f = ts->fchk + ts->fchk_start[l];
    return run_nonfinite(f, f + ts->fchk_n64[l], f + ts->fchk_n64[l] + ts->fchk_n32[l]);
}

/* Is a float or double element of copy list l of task ts (in its local
 * table) NaN or infinite?  Then why[] names the first one ("non-finite
 * value tau[1] = nan") and 1 is returned. */
static int nonfinite(const onk_rt *rt, const onk_task_rt *ts, int l, char *why, size_t n)
{
    const onk_copy *c = ts->copies + ts->list_start[l];
    for (uint32_t i = 0; i < ts->list_len[l]; i++) {
        const onk_var *v = &rt->prog->vars[ts->def->ports[c[i].port].var];
        if (v->type != ONK_F64 && v->type != ONK_F32) continue;
        uint32_t es = onk_type_size(v->type);
        for (uint32_t e = 0; e < c[i].bytes / es; e++) {
            double x = onk_elem_as_double(v->type, c[i].l, e);
            if (isfinite(x)) continue;
            char idx[16] = "";
            if (v->capacity > 1) snprintf(idx, sizeof idx, "[%u]", e);
            snprintf(why, n, "non-finite value %s%s = %s (not copied to the table)", v->name, idx,
                     isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
            return 1;
        }
    }
    return 0;
}

/* Copy out list ONK_L_CYC_OUT of task ts after its `where` routine, unless
 * it holds a non-finite float: that is an error of the task (Error is
 * called; if it recovers, the outputs are checked again).  Returns 1 when
 * copied; 0 when not, and then the task is in ERROR (job control told). */
static int checked_out(onk_rt *rt, onk_task_rt *ts, const char *where)
{
    char why[ONK_ERRMSG_MAX];
    if (!any_nonfinite(ts, ONK_L_CYC_OUT) || !nonfinite(rt, ts, ONK_L_CYC_OUT, why, sizeof why)) {
        xfer(rt, ts, ONK_L_CYC_OUT);
        return 1;
    }
    snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s", why);
    if (task_error(rt, ts, where)) {
        if (!nonfinite(rt, ts, ONK_L_CYC_OUT, why, sizeof why)) {
            xfer(rt, ts, ONK_L_CYC_OUT);
            return 1;
        }
        ss_say(rt->err, &rt->ss[ts->def->subsystem], "task %s: still a %s after Error (task suspended)\n",
               ts->def->name, why);
        set_state(rt, ts, ONK_TS_ERROR);
        set_report(rt, ts);
        snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s", why);
    }
    return 0;
}

/* Create (Init) task t: resolve lengths, in-consts in, Init, out-consts out.
 * Returns 0, or -1 after printing why (Kill already called if Init failed).
 * Called under life_lock (task_create). */
static int task_create_locked(onk_rt *rt, uint32_t t)
{
    onk_task_rt *ts = &rt->tasks[t];
    const onk_task *tk = ts->def;
    onk_ss_rt *ss = &rt->ss[tk->subsystem];
    if (ts->state != ONK_TS_NOT_CREATED) return 0;
    ts->init_failed = 0;
    for (uint32_t i = 0; i < tk->n_ports; i++) {
        uint32_t v = tk->ports[i].var;
        const onk_var *var = &rt->prog->vars[v];
        if (var->len_var >= 0 && own_out_const(tk, (uint32_t)var->len_var) >= 0) {
            ts->port_len[i] = var->capacity; /* fixed after Init, from the value Init gives */
            continue;
        }
        int64_t n = var_len_now(rt, v);
        if (n < 1 || n > var->capacity) {
            snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "variable %s has length %s=%lld, not in 1..%u",
                     var->name, rt->prog->vars[var->len_var].name, (long long)n, var->capacity);
            ss_say(rt->err, ss, "task %s: cannot create: %s\n", tk->name, ts->ctx.errmsg);
            return -1;
        }
        ts->port_len[i] = (uint32_t)n;
        rt->var_count[v] = (uint32_t)n;
    }
    for (uint32_t i = 0; i < tk->n_modifiers; i++) {
        const onk_modifier *md = &tk->modifiers[i];
        if (md->len_var >= 0) {
            int64_t n = len_value(rt, md->len_var);
            if (n < 1 || n > md->count) {
                snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "modifier %s has length %s=%lld, not in 1..%u",
                         md->name, rt->prog->vars[md->len_var].name, (long long)n, md->count);
                ss_say(rt->err, ss, "task %s: cannot create: %s\n", tk->name, ts->ctx.errmsg);
                return -1;
            }
            ts->mod_len[i] = (uint32_t)n;
        }
        if (!mod_len_ok(ts, i)) {
            snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "modifier %s was given %u values, but %s=%u",
                     md->name, ts->mod_given[i], rt->prog->vars[md->len_var].name, ts->mod_len[i]);
            ss_say(rt->err, ss, "task %s: cannot create: %s\n", tk->name, ts->ctx.errmsg);
            return -1;
        }
    }
    set_copy_bytes(rt, ts);
    memset(ts->local, 0, ts->local_size);
    ts->ctx.state = NULL;
    set_time(rt, ts);
    xfer(rt, ts, ONK_L_INIT_IN);
    char bad[ONK_ERRMSG_MAX] = "";
    int init_rc = call(rt, ts, ONK_R_INIT);
    if (init_rc == ONK_OK && any_nonfinite(ts, ONK_L_INIT_OUT) && nonfinite(rt, ts, ONK_L_INIT_OUT, bad, sizeof bad)) {
        snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s", bad);
        init_rc = ONK_ERR;
    }
    if (init_rc != ONK_OK) {
        ts->init_failed = 1;
        char msg[ONK_ERRMSG_MAX];
        snprintf(msg, sizeof msg, "%s", msg_of(&ts->ctx));
        call(rt, ts, ONK_R_KILL);
        ts->ctx.state = NULL;
        ss_say(rt->err, ss, "task %s: init failed: %s (killed, not created)\n", tk->name, msg);
        snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s", msg);
        return -1;
    }
    /* Ports sized by a length this task gives itself (the robot interface's
     * q[NDOF]): their length is the value its Init wrote. */
    for (uint32_t i = 0; i < tk->n_ports; i++) {
        const onk_var *var = &rt->prog->vars[tk->ports[i].var];
        int32_t j = var->len_var >= 0 ? own_out_const(tk, (uint32_t)var->len_var) : -1;
        if (j < 0) continue;
        const onk_var *lv = &rt->prog->vars[var->len_var];
        int64_t n = (int64_t)onk_elem_as_double(lv->type, ts->ctx.port[j], 0);
        if (n < 1 || n > var->capacity) {
            call(rt, ts, ONK_R_KILL);
            ts->ctx.state = NULL;
            ss_say(rt->err, ss, "task %s: init gave %s=%lld, but %s holds 1..%u elements (killed, not created)\n",
                    tk->name, lv->name, (long long)n, var->name, var->capacity);
            ts->init_failed = 1;
            snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s=%lld out of range 1..%u", lv->name,
                     (long long)n, var->capacity);
            return -1;
        }
        ts->port_len[i] = (uint32_t)n;
        rt->var_count[tk->ports[i].var] = (uint32_t)n;
    }
    set_copy_bytes(rt, ts);
    xfer(rt, ts, ONK_L_INIT_OUT);
    set_state(rt, ts, ONK_TS_CREATED);
    return 0;
}

/* Init and Kill routines never run concurrently (MuJoCo's XML loader, for
 * one, keeps global state): subsystem threads may create and kill tasks at
 * the same time in static mode. */
static int task_create(onk_rt *rt, uint32_t t)
{
    pthread_mutex_lock(&rt->life_lock);
    int r = task_create_locked(rt, t);
    pthread_mutex_unlock(&rt->life_lock);
    return r;
}

static void task_on(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state != ONK_TS_CREATED && ts->state != ONK_TS_OFF) return;
    set_time(rt, ts);
    copy_in(rt, ts, ONK_L_CYC_IN, rt->table_shared);
    set_state(rt, ts, ONK_TS_ON);
    if (call_fn(rt, ts, ONK_R_ON, ts->def->module->on) != ONK_OK)
        task_error(rt, ts, "on");
    if (ts->state == ONK_TS_ON && ts->snapshot) {
        const onk_var *v = &rt->prog->vars[ts->def->event_var];
        onk_table_lock(rt);
        memcpy(ts->snapshot, rt->global + v->offset, ts->snapshot_bytes);
        onk_table_unlock(rt);
    }
}

static void task_off(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state != ONK_TS_ON) return;
    set_time(rt, ts);
    ts->pending = 0;
    if (call_fn(rt, ts, ONK_R_OFF, ts->def->module->off) == ONK_OK) {
        const onk_run *r = &ts->run;
        if (!run_nonfinite(r->f64, r->f32, r->f_end)) {
            copy_out(rt, ts, ONK_L_CYC_OUT, rt->table_shared);
            set_state(rt, ts, ONK_TS_OFF);
        } else if (checked_out(rt, ts, "off")) { /* else: suspended (ERROR) */
            set_state(rt, ts, ONK_TS_OFF);
        }
    } else if (task_error(rt, ts, "off")) {
        set_state(rt, ts, ONK_TS_OFF);
    }
}

static void task_kill(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state == ONK_TS_NOT_CREATED) return;
    set_time(rt, ts);
    pthread_mutex_lock(&rt->life_lock);
    int krc = call(rt, ts, ONK_R_KILL);
    pthread_mutex_unlock(&rt->life_lock);
    if (krc != ONK_OK) {
        onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
        ss_say(rt->err, ss, "task %s: kill error: %s\n", ts->def->name, msg_of(&ts->ctx));
    }
    set_state(rt, ts, ONK_TS_NOT_CREATED);
    ts->pending = 0;
    ts->report = 0;
}

/* After a Cycle that failed (rc) or left a non-finite output: Error, and
 * the checked copy-out if it recovered (Error may have put safe outputs;
 * non-finite ones never reach the table). */
static __attribute__((noinline)) void task_cycle_trouble(onk_rt *rt, onk_task_rt *ts, int rc)
{
    if ((rc == ONK_OK || task_error(rt, ts, "cycle")) && checked_out(rt, ts, "cycle"))
        ts->cycled_in_job = 1;
}

/* Copy-in, Cycle, copy-out of the ON task of run entry r at its
 * subsystem's tick `tick` (time_s seconds).  The common case (Cycle
 * returns ONK_OK with finite outputs) stays on this short path. */
static inline void task_cycle(onk_rt *rt, const onk_run *r, uint64_t tick, double time_s, int shared)
{
    onk_task_rt *ts = r->ts;
    ts->ctx.tick = tick;
    ts->ctx.time_s = time_s;
    copy_range(rt, r->in, r->in_end, 1, shared);
    ts->cycles++;
    int rc;
    if (r->cycle) {
        rc = call_marked(ts, ONK_R_CYCLE, r->cycle);
    } else {
        rc = call(rt, ts, ONK_R_CYCLE);
    }
    if (rc == ONK_OK && !run_nonfinite(r->f64, r->f32, r->f_end)) {
        copy_range(rt, r->out, r->out_end, 0, shared);
        ts->cycled_in_job = 1;
    } else {
        task_cycle_trouble(rt, ts, rc);
    }
}

/* Clear a task in ERROR; returns 1 if it went back to OFF. */
static int task_clear(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state != ONK_TS_ERROR) return 0;
    set_time(rt, ts);
    if (call(rt, ts, ONK_R_CLEAR) != ONK_OK)
        return 0;
    set_state(rt, ts, ONK_TS_OFF);
    ts->report = 0;
    onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
    ss_say(rt->err, ss, "task %s: error cleared\n", ts->def->name);
    return 1;
}

/* ------------------------------------------------------------------ */
/* jobs and reconfiguration                                            */
/* ------------------------------------------------------------------ */

/* need[] for the current step's job (none when done): only the marks of
 * the job it last held are cleared, unless anything else was set. */
static void compute_need(onk_rt *rt, onk_ss_rt *ss)
{
    if (ss->need_job == -2) {
        memset(ss->need, 0, rt->prog->n_tasks ? rt->prog->n_tasks : 1);
    } else if (ss->need_job >= 0) {
        const onk_job *o = &ss->def->jobs[ss->need_job];
        for (uint32_t i = 0; i < o->n_tasks; i++)
            ss->need[o->tasks[i]] = 0;
    }
    ss->need_job = -1;
    if (ss->step >= ss->def->n_steps) return;
    const onk_job *j = cur_job(ss);
    for (uint32_t i = 0; i < j->n_tasks; i++)
        ss->need[j->tasks[i]] = 1;
    ss->need_job = (int32_t)ss->def->steps[ss->step].job;
}

/* Is task t a sink of the current step's object? */
static int is_sink(const onk_ss_rt *ss, uint32_t t)
{
    const onk_step *st = &ss->def->steps[ss->step];
    if (st->object < 0) return 0;
    const onk_job *j = cur_job(ss);
    for (uint32_t k = 0; k < j->n_sinks; k++)
        if (j->sinks[k].task == t) return 1;
    return 0;
}

/* Write the step's object into its sinks (1 value fills every element).
 * Returns 0, or -1 with a message in why[] if a created task's symbolic
 * length disagrees (tasks not created yet are checked at creation). */
static int deliver_object(onk_rt *rt, onk_ss_rt *ss, char *why, size_t why_size)
{
    const onk_step *st = &ss->def->steps[ss->step];
    if (st->object < 0) return 0;
    const onk_object *ob = &rt->prog->objects[st->object];
    const onk_job *j = cur_job(ss);
    for (uint32_t k = 0; k < j->n_sinks; k++) {
        onk_task_rt *ts = &rt->tasks[j->sinks[k].task];
        uint32_t m = j->sinks[k].modifier;
        double *dst = (double *)ts->mod_ptr[m];
        uint32_t cap = ts->def->modifiers[m].count;
        if (ob->count == 1)
            for (uint32_t e = 0; e < cap; e++) dst[e] = ob->values[0];
        else
            memcpy(dst, ob->values, ob->count * sizeof(double));
        ts->mod_given[m] = ob->count;
        if (ts->state != ONK_TS_NOT_CREATED && !mod_len_ok(ts, m)) {
            snprintf(why, why_size, "object %s has %u values, modifier %s.%s has %u", ob->name ? ob->name : "?",
                     ob->count, ts->def->name, ts->def->modifiers[m].name, ts->mod_len[m]);
            return -1;
        }
    }
    return 0;
}

/* Iterate the tasks of subsystem ss in init order (or reverse).  The body
 * may use `continue`, `return` and `goto`, but not `break`. */
#define FOR_INIT_ORDER(rt, ts, ss_)                                                      \
    for (uint32_t i_ = 0; i_ < (ss_)->n_order; i_++)                                     \
        for (onk_task_rt *ts = (ss_)->order[i_]; ts; ts = NULL)
#define FOR_REVERSE_ORDER(rt, ts, ss_)                                                   \
    for (uint32_t i_ = (ss_)->n_order; i_-- > 0;)                                        \
        for (onk_task_rt *ts = (ss_)->order[i_]; ts; ts = NULL)


/* Turn On the needed tasks of the current step (init order) and wake the
 * aperiodic ones (job start event). */
/* Turn on the current job's tasks in init order (those ON stay ON).  The
 * tasks no longer needed are OFF or killed by now, so when every task of
 * the job is ON they are the subsystem's ON list: the job's prepared
 * lists become the cycle pass's view, without a rebuild. */
static void start_job_tasks(onk_rt *rt, onk_ss_rt *ss)
{
    if (ss->step >= ss->def->n_steps) return;
    uint32_t j = ss->def->steps[ss->step].job, first = ss->job_first[j], n = ss->job_first[j + 1] - first, on = 0;
    for (onk_task_rt **tp = ss->job_tasks + first, **end = tp + n; tp < end; tp++) {
        onk_task_rt *ts = *tp;
        ts->cycled_in_job = 0;
        task_on(rt, ts);
        if (ts->state == ONK_TS_ON) {
            on++;
            if (ts->def->divisor == 0) ts->pending = 1;
        }
    }
    if (on == n) {
        ss->on = ss->job_tasks + first;
        ss->run = ss->job_run + first;
        ss->n_on = n;
        ss->on_dirty = 0;
    }
}

/* Create needed tasks that do not exist yet (init order). */
static int create_needed(onk_rt *rt, onk_ss_rt *ss)
{
    FOR_INIT_ORDER(rt, ts, ss) {
        if (ss->need[task_index(rt, ts)] && ts->state == ONK_TS_NOT_CREATED)
            if (task_create(rt, task_index(rt, ts)))
                return -1;
    }
    return 0;
}

/* The line "[t=..., cycle N] arm: from -> to" of record r of subsystem
 * ss, into line[cap] (cap >= 64); returns its length, newline included. */
static size_t transition_line(char *line, size_t cap, const onk_ss_rt *ss, const onk_trans *r)
{
    const onk_subsystem *d = ss->def;
    const char *from = r->from < 0 ? "start" : d->jobs[d->steps[r->from].job].name;
    const char *to = (uint32_t)r->to >= d->n_steps ? "done" : d->jobs[d->steps[r->to].job].name;
    int n = say_prefix_at(line, cap, ss, r->tick);
    size_t lf = strlen(from), lt = strlen(to);
    if (n < 0) n = 0;
    if ((size_t)n + lf + lt + 6 > cap - 1) { /* a long name: cut, still one line */
        int m = snprintf(line + n, cap - (size_t)n, "%s -> %s", from, to);
        size_t len = m < 0 ? (size_t)n : (size_t)n + (size_t)m;
        if (len > cap - 2) len = cap - 2;
        line[len++] = '\n';
        return len;
    }
    char *p = line + n;
    memcpy(p, from, lf);
    p += lf;
    memcpy(p, " -> ", 4);
    p += 4;
    memcpy(p, to, lt);
    p += lt;
    *p++ = '\n';
    return (size_t)(p - line);
}

/* Under out_lock: every recorded transition of every subsystem, in the
 * order of their times (then subsystem index), as lines on `out`. */
static void write_transitions(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    for (;;) {
        onk_ss_rt *best = NULL;
        uint64_t best_ns = 0;
        for (uint32_t s = 0; s < p->n_subsystems; s++) {
            onk_ss_rt *ss = &rt->ss[s];
            uint64_t tail = atomic_load_explicit(&ss->trans_tail, memory_order_relaxed);
            if (tail == atomic_load_explicit(&ss->trans_head, memory_order_acquire)) continue;
            uint64_t ns = ss->trans[tail % ONK_TRANS_CAP].tick * ss->def->tick_ns;
            if (!best || ns < best_ns) best = ss, best_ns = ns;
        }
        if (!best) return;
        uint64_t tail = atomic_load_explicit(&best->trans_tail, memory_order_relaxed);
        char line[1024];
        size_t len = transition_line(line, sizeof line, best, &best->trans[tail % ONK_TRANS_CAP]);
        fwrite(line, 1, len, rt->out);
        atomic_store_explicit(&best->trans_tail, tail + 1, memory_order_release);
    }
}

/* The transition from step `from` (-1: start) to step `to` (n_steps:
 * done) at this tick: recorded here, on the tick path, and written to
 * `out` by whoever flushes it next (see out_line); a full ring is written
 * out first, so no line is ever dropped. */
static void print_transition(onk_rt *rt, onk_ss_rt *ss, int32_t from, int32_t to)
{
    uint64_t head = atomic_load_explicit(&ss->trans_head, memory_order_relaxed);
    if (head - atomic_load_explicit(&ss->trans_tail, memory_order_acquire) >= ONK_TRANS_CAP) {
        pthread_mutex_lock(&rt->out_lock);
        write_transitions(rt); /* flushed with the next flush: out_pending is set below */
        pthread_mutex_unlock(&rt->out_lock);
    }
    onk_trans *r = &ss->trans[head % ONK_TRANS_CAP];
    r->tick = ss->tick;
    r->from = from;
    r->to = to;
    atomic_store_explicit(&ss->trans_head, head + 1, memory_order_release);
    atomic_store_explicit(&rt->out_pending, 1, memory_order_relaxed);
}

/* The current job starts at tick `start`: its timeout in ns, once. */
static void job_begins(onk_ss_rt *ss, uint64_t start)
{
    ss->job_start_tick = start;
    if (ss->step >= ss->def->n_steps) return;
    ss->timeout_ns = ss->job_timeout_ns[ss->def->steps[ss->step].job];
}

static int job_failed(onk_rt *rt, onk_ss_rt *ss, const char *why)
{
    ss_say(rt->err, ss, "job %s failed: %s\n", cur_job(ss)->name, why);
    return ONK_EXIT_ERROR;
}

static int start_threads(onk_rt *rt);

/* A start-up error of subsystem ss (before any transition is printed). */
static int startup_failed(onk_rt *rt, onk_ss_rt *ss, const char *why)
{
    ss_say(rt->err, ss, "start-up failed: %s\n", why);
    return ONK_EXIT_STARTUP;
}

/* Length of symbolic length variable lv now, or -1 if it has no valid value
 * yet (its producer not created: checked when it is). */
static int64_t known_len(onk_rt *rt, int32_t lv, uint32_t cap)
{
    int64_t n = len_value(rt, lv);
    return n >= 1 && n <= (int64_t)cap ? n : -1;
}

/* Right after start-up creation, before the first tick: every step's object
 * and every list given to a modifier of a symbolic length (NDOF) must fit
 * the lengths now known, so that a robot with another number of joints
 * than the application was written for stops the program before anything
 * moves.  Returns 0, or ONK_EXIT_STARTUP after a message. */
static int check_lengths(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        const onk_subsystem *sd = &p->subsystems[s];
        for (uint32_t i = 0; i < sd->n_steps; i++) {
            const onk_step *st = &sd->steps[i];
            if (st->object < 0) continue;
            const onk_object *ob = &p->objects[st->object];
            const onk_job *job = &sd->jobs[st->job];
            for (uint32_t k = 0; k < job->n_sinks; k++) {
                const onk_task *tk = &p->tasks[job->sinks[k].task];
                const onk_modifier *md = &tk->modifiers[job->sinks[k].modifier];
                if (md->len_var < 0 || ob->count == 1) continue;
                int64_t n = known_len(rt, md->len_var, md->count);
                if (n < 0 || n == ob->count) continue;
                char why[ONK_ERRMSG_MAX + 256];
                snprintf(why, sizeof why, "step %u (job %s): object %s has %u values, but %s.%s has %s=%lld elements",
                         i + 1, job->name, ob->name ? ob->name : "?", ob->count, tk->name, md->name,
                         p->vars[md->len_var].name, (long long)n);
                return startup_failed(rt, &rt->ss[s], why);
            }
        }
    }
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        onk_task_rt *ts = &rt->tasks[t];
        for (uint32_t m = 0; m < ts->def->n_modifiers; m++) {
            const onk_modifier *md = &ts->def->modifiers[m];
            if (md->len_var < 0 || ts->mod_given[m] <= 1) continue;
            int64_t n = known_len(rt, md->len_var, md->count);
            if (n < 0 || n == ts->mod_given[m]) continue;
            char why[ONK_ERRMSG_MAX + 256];
            snprintf(why, sizeof why, "task %s: modifier %s was given %u values, but %s=%lld", ts->def->name,
                     md->name, ts->mod_given[m], p->vars[md->len_var].name, (long long)n);
            return startup_failed(rt, &rt->ss[ts->def->subsystem], why);
        }
    }
    return 0;
}

int onk_rt_start(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    rt->started = 1;
    rt->shut = 0;
    onk_watchdog_start(rt); /* Init may hang too */
    int dynamic = rt->cfg.mode == ONK_MODE_DYNAMIC;
    /* What to create: static = first job's tasks; dynamic = union of jobs. */
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->step = 0;
        compute_need(rt, ss);
        if (dynamic) {
            for (uint32_t j = 0; j < ss->def->n_jobs; j++)
                for (uint32_t i = 0; i < ss->def->jobs[j].n_tasks; i++)
                    ss->need[ss->def->jobs[j].tasks[i]] = 1;
            ss->need_job = -2;
        }
        char why[ONK_ERRMSG_MAX + 64];
        if (!dynamic && deliver_object(rt, ss, why, sizeof why)) /* static: Init sees the object */
            return startup_failed(rt, ss, why);
    }
    /* Creation in program init order across subsystems (consts may cross). */
    for (uint32_t i = 0; i < p->n_tasks; i++) {
        uint32_t t = p->init_order[i];
        onk_ss_rt *ss = &rt->ss[p->tasks[t].subsystem];
        if (ss->need[t] && task_create(rt, t)) {
            char why[ONK_ERRMSG_MAX + 64];
            snprintf(why, sizeof why, "task %s: %s%s", p->tasks[t].name,
                     rt->tasks[t].init_failed ? "init failed: " : "cannot create: ", rt->tasks[t].ctx.errmsg);
            return startup_failed(rt, ss, why);
        }
    }
    int lrc = check_lengths(rt);
    if (lrc) return lrc;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        compute_need(rt, ss);
        char why[ONK_ERRMSG_MAX + 64];
        if (dynamic && deliver_object(rt, ss, why, sizeof why))
            return startup_failed(rt, ss, why);
    }
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        print_transition(rt, ss, -1, (int32_t)ss->step);
        job_begins(ss, 0);
        start_job_tasks(rt, ss);
    }
    onk_log_header(rt);
    return start_threads(rt); /* every task above was created before any thread started */
}

/* Static mode, first tick of a new job: Off+Kill what is not needed
 * (reverse init order), deliver the object, Init and On the new tasks. */
static int static_reconfigure(onk_rt *rt, onk_ss_rt *ss)
{
    compute_need(rt, ss);
    FOR_REVERSE_ORDER(rt, ts, ss) {
        uint32_t t = task_index(rt, ts);
        if (!ss->need[t]) {
            task_off(rt, ts);
            task_kill(rt, ts);
        } else if (is_sink(ss, t)) {
            task_off(rt, ts);
        }
    }
    char why[ONK_ERRMSG_MAX + 64];
    if (deliver_object(rt, ss, why, sizeof why))
        return job_failed(rt, ss, why);
    if (create_needed(rt, ss)) {
        for (uint32_t t = 0; t < rt->prog->n_tasks; t++)
            if (ss->need[t] && rt->tasks[t].state == ONK_TS_NOT_CREATED) {
                snprintf(why, sizeof why, "task %s: init failed: %s", rt->tasks[t].def->name,
                         rt->tasks[t].ctx.errmsg);
                return job_failed(rt, ss, why);
            }
    }
    start_job_tasks(rt, ss);
    return ONK_RUNNING;
}

/* Dynamic mode, end of tick n: Off what is not needed (and object sinks),
 * deliver the object, On the needed tasks; they cycle at tick n+1. */
static void rebuild_on(onk_ss_rt *ss);

/* A dynamic switch by its plan, when the ON tasks are exactly those of the
 * plan's `from` job (its prepared view is the ON list): the same calls, in
 * the same order, as the general switch below, on the tasks that change
 * only.  Only the new job's post-condition writer has its cycled_in_job
 * reset for the tasks that stay ON (postcond_now reads no other). */
static int planned_switch(onk_rt *rt, onk_ss_rt *ss, const onk_plan *pl)
{
    onk_task_rt *const *pt = ss->plan_tasks;
    for (uint32_t i = 0; i < pl->n_off; i++)
        task_off(rt, pt[pl->off + i]);
    for (uint32_t i = 0; i < pl->n_clr; i++)
        ss->need[task_index(rt, pt[pl->clr + i])] = 0;
    for (uint32_t i = 0; i < pl->n_set; i++)
        ss->need[task_index(rt, pt[pl->set + i])] = 1;
    ss->need_job = (int32_t)pl->to;
    if (pl->object) {
        char why[ONK_ERRMSG_MAX + 64];
        if (deliver_object(rt, ss, why, sizeof why))
            return job_failed(rt, ss, why);
    }
    const onk_job *j = &ss->def->jobs[pl->to];
    if (j->post.writer >= 0) rt->tasks[j->post.writer].cycled_in_job = 0;
    uint32_t on = 0;
    for (uint32_t i = 0; i < pl->n_on; i++) {
        onk_task_rt *ts = pt[pl->on + i];
        ts->cycled_in_job = 0;
        task_on(rt, ts);
        on += ts->state == ONK_TS_ON;
    }
    for (uint32_t i = 0; i < pl->n_ap; i++)
        if (pt[pl->ap + i]->state == ONK_TS_ON) pt[pl->ap + i]->pending = 1;
    if (on == pl->n_on) { /* every task of `to` is ON: its prepared view */
        uint32_t first = ss->job_first[pl->to];
        ss->on = ss->job_tasks + first;
        ss->run = ss->job_run + first;
        ss->n_on = ss->job_first[pl->to + 1] - first;
        ss->on_dirty = 0;
    }
    return ONK_RUNNING;
}

static int dynamic_switch(onk_rt *rt, onk_ss_rt *ss)
{
    int32_t pi = ss->step_plan ? ss->step_plan[ss->step] : -1;
    if (pi >= 0 && !ss->on_dirty) {
        const onk_plan *pl = &ss->plans[pi];
        uint32_t first = ss->job_first[pl->from];
        if (ss->on == ss->job_tasks + first && ss->n_on == ss->job_first[pl->from + 1] - first)
            return planned_switch(rt, ss, pl);
    }
    compute_need(rt, ss);
    /* only tasks that are ON can be switched off: the ON list, reversed */
    if (ss->on_dirty) rebuild_on(ss);
    int object = ss->def->steps[ss->step].object >= 0;
    for (uint32_t i = ss->n_on; i-- > 0;) {
        onk_task_rt *ts = ss->on[i];
        uint32_t t = task_index(rt, ts);
        if (!ss->need[t] || (object && is_sink(ss, t)))
            task_off(rt, ts);
    }
    char why[ONK_ERRMSG_MAX + 64];
    if (deliver_object(rt, ss, why, sizeof why))
        return job_failed(rt, ss, why);
    start_job_tasks(rt, ss);
    return ONK_RUNNING;
}

/* The current job's post-condition holds at the end of this tick. */
static int advance(onk_rt *rt, onk_ss_rt *ss)
{
    int32_t from = (int32_t)ss->step;
    ss->step++;
    if (ss->step >= ss->def->n_steps) {
        print_transition(rt, ss, from, (int32_t)ss->step);
        FOR_REVERSE_ORDER(rt, ts, ss)
            task_off(rt, ts);
        compute_need(rt, ss);
        ss->done = 1;
        return ONK_RUNNING;
    }
    print_transition(rt, ss, from, (int32_t)ss->step);
    job_begins(ss, ss->tick + 1);
    if (rt->cfg.mode == ONK_MODE_DYNAMIC)
        return dynamic_switch(rt, ss);
    ss->reconfig_pending = 1;
    atomic_fetch_add(&rt->reconfiguring, 1);
    return ONK_RUNNING;
}

static inline int postcond_now(onk_rt *rt, const onk_postcond *pc)
{
    if (pc->var < 0) return 0;
    if (pc->writer >= 0 && !rt->tasks[pc->writer].cycled_in_job) return 0; /* not this job's value yet */
    const onk_var *v = &rt->prog->vars[pc->var];
    if (v->type == ONK_BOOL && pc->op == ONK_OP_TRUE && !rt->table_shared) /* "until: flag", one thread */
        return rt->global[v->offset + pc->elem] != 0;
    onk_table_lock(rt);
    double x = onk_elem_as_double(v->type, rt->global + v->offset, pc->elem);
    onk_table_unlock(rt);
    return onk_postcond_holds(pc, x);
}

/* The subsystem's ON tasks in init order (after a state change). */
static void rebuild_on(onk_ss_rt *ss)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < ss->n_order; i++) {
        onk_task_rt *ts = ss->order[i];
        if (ts->state != ONK_TS_ON) continue;
        ss->on_buf[n] = ts;
        ss->run_buf[n++] = &ts->run;
    }
    ss->on = ss->on_buf;
    ss->run = ss->run_buf;
    ss->n_on = n;
    ss->on_dirty = 0;
}

/* One base tick of subsystem ss.  Returns ONK_RUNNING or an exit code. */
static int ss_tick(onk_rt *rt, onk_ss_rt *ss)
{
    int rc = ONK_RUNNING;
    if (ss->reconfig_pending) {
        ss->reconfig_pending = 0;
        ss->in_reconfig = 1;
        rc = static_reconfigure(rt, ss);
        if (rc != ONK_RUNNING) goto out;
    }
    const onk_job *job = cur_job(ss);

    /* Job control, policy CLEAR: try to clear suspended tasks (none in
     * ERROR: nothing to do). */
    if (job->on_error == ONK_ON_ERROR_CLEAR && ss->n_err) {
        FOR_INIT_ORDER(rt, ts, ss) {
            if (ss->need[task_index(rt, ts)] && ts->state == ONK_TS_ERROR && task_clear(rt, ts)) {
                task_on(rt, ts);
                if (ts->state == ONK_TS_ON && ts->def->divisor == 0)
                    ts->pending = 1;
            }
        }
    }

    /* A needed task still suspended under policy CLEAR: a hold tick.  The
     * job is incomplete (its outputs are stale), so, as in a
     * reconfiguration tick, only critical tasks cycle and they see the
     * reconfiguring flag (the robot interface holds the arm still). */
    if (job->on_error == ONK_ON_ERROR_CLEAR && !ss->in_reconfig && ss->n_err) {
        FOR_INIT_ORDER(rt, ts, ss) {
            if (!ss->in_hold && ss->need[task_index(rt, ts)] && ts->state == ONK_TS_ERROR) {
                ss->in_hold = 1;
                atomic_fetch_add(&rt->reconfiguring, 1);
            }
        }
    }

    /* Cycles: copy-in, Cycle, copy-out, in init order, over the tasks that
     * are ON (a task may leave ON during the pass, none can enter it). */
    if (ss->on_dirty) rebuild_on(ss);
    int only_critical = ss->in_reconfig || ss->in_hold;
    uint64_t tick = ss->tick;
    double time_s = ss_time_s(ss);
    int shared = rt->table_shared;
    for (const onk_run *const *rp = ss->run, *const *end = rp + ss->n_on; rp < end; rp++) {
        const onk_run *r = *rp;
        onk_task_rt *ts = r->ts;
        if (ts->state != ONK_TS_ON) continue; /* left ON earlier in this pass */
        if (only_critical && !r->critical) continue;
        uint32_t div = r->divisor;
        if (div != 1) {
            if (div ? (tick % div) != 0 : !ts->pending) continue;
            ts->pending = 0;
        }
        task_cycle(rt, r, tick, time_s, shared);
    }

    /* Aperiodic wake-ups on variable change (after all copy-outs). */
    for (uint32_t i = 0; i < ss->n_ev; i++) {
        onk_task_rt *ts = ss->ev[i];
        if (ts->state != ONK_TS_ON) continue;
        const onk_var *v = &rt->prog->vars[ts->def->event_var];
        onk_table_lock(rt);
        if (memcmp(ts->snapshot, rt->global + v->offset, ts->snapshot_bytes) != 0) {
            memcpy(ts->snapshot, rt->global + v->offset, ts->snapshot_bytes);
            ts->pending = 1;
        }
        onk_table_unlock(rt);
    }

    /* Job control: tasks that entered ERROR (since the last tick). */
    if (ss->report_any) {
        ss->report_any = 0;
        FOR_INIT_ORDER(rt, ts, ss) {
            if (!ts->report) continue;
            ts->report = 0;
            if (job->on_error == ONK_ON_ERROR_FAIL) {
                char why[ONK_ERRMSG_MAX + 64];
                snprintf(why, sizeof why, "task %s: %s", ts->def->name, ts->ctx.errmsg);
                ss->report_any = 1; /* later tasks may still have theirs */
                rc = job_failed(rt, ss, why);
                goto out;
            }
        }
    }

    /* Post-condition (not in a reconfiguration tick: the configuration is
     * incomplete), then timeout. */
    if (!ss->in_reconfig && !ss->in_hold && postcond_now(rt, &job->post)) {
        rc = advance(rt, ss);
    } else if (job->timeout_s > 0) {
        uint64_t ran_ns = (ss->tick + 1 - ss->job_start_tick) * ss->def->tick_ns;
        if (ran_ns > ss->timeout_ns) {
            ss_say(rt->err, ss, "job %s timed out after %.6f s (timeout %.6f s)\n", job->name,
                    ns_to_s(ran_ns), job->timeout_s);
            rc = ONK_EXIT_TIMEOUT;
        }
    }
out:
    if (ss->in_reconfig) {
        ss->in_reconfig = 0;
        atomic_fetch_sub(&rt->reconfiguring, 1);
    }
    if (ss->in_hold) {
        ss->in_hold = 0;
        atomic_fetch_sub(&rt->reconfiguring, 1);
    }
    ss->tick++;
    return rc;
}

/* ------------------------------------------------------------------ */
/* threads: lockstep instants (simulated clock) and the free run       */
/* ------------------------------------------------------------------ */

static int sig_exit_code(int sig)
{
    return sig == SIGINT ? ONK_EXIT_SIGINT : sig == SIGTERM ? ONK_EXIT_SIGTERM : 128 + sig;
}

static int signal_code(onk_rt *rt)
{
    int sig = atomic_load(&onk_signal_received);
    onk_out_sync(rt);
    fprintf(rt->err, "onika: stopped by %s at t=%.6f s\n",
            sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal", ns_to_s(rt->now_ns));
    return sig_exit_code(sig);
}

/* First stop request wins (free run). */
static void request_stop(onk_rt *rt, int code)
{
    int expected = ONK_RUNNING;
    atomic_compare_exchange_strong(&rt->stop, &expected, code);
}

/* Every subsystem that is not a service subsystem has completed its steps. */
static int main_done(const onk_rt *rt)
{
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (!rt->ss[s].def->service && !rt->ss[s].done) return 0;
    return 1;
}

static uint64_t duration_ns(const onk_rt *rt)
{
    return rt->dur_ns; /* computed once, in onk_rt_new */
}

/* Threads idle: every ss field is stable. */
static int duration_code(onk_rt *rt)
{
    onk_out_sync(rt);
    flockfile(rt->err);
    fprintf(rt->err, "onika: --duration %g s elapsed before the application completed:", rt->cfg.duration_s);
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (!rt->ss[s].done && !rt->ss[s].def->service)
            fprintf(rt->err, " %s in job %s;", rt->ss[s].def->name, cur_job(&rt->ss[s])->name);
    fputc('\n', rt->err);
    funlockfile(rt->err);
    return ONK_EXIT_DURATION;
}

/* Time of the next tick of any running subsystem; UINT64_MAX if all done. */
static uint64_t next_time(const onk_rt *rt)
{
    uint64_t t = UINT64_MAX;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        if (!ss->done && ss->tick * ss->def->tick_ns < t)
            t = ss->tick * ss->def->tick_ns;
    }
    return t;
}

/* One tick of ss on its own thread; in real time, first sleep until its
 * scheduled time (ONK_STOPPED if a stop or a signal came first). */
static int ss_run_tick(onk_rt *rt, onk_ss_rt *ss)
{
    if (rt->cfg.realtime && onk_ss_wait(rt, ss, ss->tick * ss->def->tick_ns))
        return ONK_STOPPED;
    int rc = ss_tick(rt, ss);
    if (rt->cfg.realtime)
        onk_ss_after_tick(rt, ss, ss->tick * ss->def->tick_ns); /* ss->tick is now the next tick */
    return rc;
}

/* Under sync, all threads idle: start the instant t = the earliest next
 * tick of the running subsystems; wake each subsystem due at t.  Returns
 * ONK_RUNNING, or the code that ends the sequence before it starts. */
/* The checks before an instant (signal, completion, --duration); sets
 * rt->now_ns to the instant's time.  Returns ONK_RUNNING or the code. */
static int instant_time(onk_rt *rt)
{
    if (atomic_load(&onk_signal_received)) return signal_code(rt);
    if (main_done(rt)) return ONK_EXIT_DONE;
    uint64_t t = next_time(rt);
    if (t == UINT64_MAX) return ONK_EXIT_DONE;
    if (t >= duration_ns(rt)) return duration_code(rt);
    rt->now_ns = t;
    return ONK_RUNNING;
}

static int begin_instant(onk_rt *rt)
{
    int rc = instant_time(rt);
    if (rc != ONK_RUNNING) return rc;
    uint64_t t = rt->now_ns;
    uint32_t n = 0;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->ran = !ss->done && ss->tick * ss->def->tick_ns == t;
        ss->due = ss->ran;
        ss->rc = ONK_RUNNING;
        n += (uint32_t)ss->ran;
    }
    rt->arrive_left = n;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (rt->ss[s].due)
            pthread_cond_signal(&rt->ss[s].go);
    return ONK_RUNNING;
}

/* Under sync, by the last subsystem thread to finish its tick of the
 * instant (the barrier): judge the instant, write its log row, and start
 * the next instant or hand the result to the caller of run_instants. */
static void end_instant(onk_rt *rt)
{
    int rc = ONK_RUNNING, stopped = 0;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) { /* first failing subsystem in index order */
        const onk_ss_rt *ss = &rt->ss[s];
        if (!ss->ran) continue;
        if (ss->rc == ONK_STOPPED) stopped = 1;
        else if (rc == ONK_RUNNING && ss->rc != ONK_RUNNING) rc = ss->rc;
    }
    if (!stopped)
        onk_log_row(rt, rt->now_ns);
    if (!rt->wd_ok) onk_out_sync(rt); /* else the watchdog thread flushes */
    if (rc == ONK_RUNNING && stopped) rc = signal_code(rt);
    if (rc == ONK_RUNNING && main_done(rt)) rc = ONK_EXIT_DONE;
    if (rc == ONK_RUNNING && atomic_load(&onk_signal_received)) rc = signal_code(rt);
    if (rc == ONK_RUNNING && --rt->budget > 0 && (rc = begin_instant(rt)) == ONK_RUNNING)
        return; /* the next instant is under way */
    rt->result = rc;
    rt->busy = 0;
    pthread_cond_signal(&rt->main_cv);
}

/* Free run (real-time clock): tick at this subsystem's own absolute times
 * until its steps are done, --duration is reached, or the application
 * stops.  Returns ONK_EXIT_DONE, ONK_EXIT_DURATION, ONK_STOPPED or the
 * code of a failed tick. */
static int free_run(onk_rt *rt, onk_ss_rt *ss)
{
    uint64_t dur = duration_ns(rt);
    for (;;) {
        if (atomic_load(&rt->stop) != ONK_RUNNING) return ONK_STOPPED;
        if (ss->done) return ONK_EXIT_DONE;
        uint64_t t = ss->tick * ss->def->tick_ns;
        if (t >= dur) return ONK_EXIT_DURATION;
        int rc = ss_run_tick(rt, ss);
        if (rc == ONK_STOPPED) break;
        onk_log_row(rt, t);
        if (!rt->wd_ok) onk_out_sync(rt); /* else the watchdog thread flushes */
        if (rc != ONK_RUNNING) {
            request_stop(rt, rc);
            return rc;
        }
        if (atomic_load(&onk_signal_received)) break;
    }
    int sig = atomic_load(&onk_signal_received);
    if (sig) request_stop(rt, sig_exit_code(sig));
    return ONK_STOPPED;
}

/* A subsystem's thread: waits (under sync) for a tick of an instant, a
 * free run, or the order to quit. */
static void *ss_thread(void *arg)
{
    onk_ss_rt *ss = arg;
    onk_rt *rt = ss->rt;
    pthread_mutex_lock(&rt->sync);
    for (;;) {
        while (!ss->due && !ss->free_run && !rt->quit)
            pthread_cond_wait(&ss->go, &rt->sync);
        if (rt->quit) break;
        if (ss->free_run) {
            ss->free_run = 0;
            pthread_mutex_unlock(&rt->sync);
            int r = free_run(rt, ss);
            pthread_mutex_lock(&rt->sync);
            ss->exit_rc = r;
            ss->exited = 1;
            sem_post(&rt->doorbell);
            continue;
        }
        ss->due = 0;
        pthread_mutex_unlock(&rt->sync);
        int rc = ss_run_tick(rt, ss);
        pthread_mutex_lock(&rt->sync);
        ss->rc = rc;
        if (--rt->arrive_left == 0)
            end_instant(rt); /* may make this subsystem due again */
    }
    pthread_mutex_unlock(&rt->sync);
    return NULL;
}

/* After start-up: one thread per subsystem. */
static int start_threads(onk_rt *rt)
{
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        if (pthread_create(&ss->thread, NULL, ss_thread, ss) != 0) {
            fprintf(rt->err, "onika: cannot start the thread of subsystem %s\n", ss->def->name);
            return ONK_EXIT_STARTUP;
        }
        ss->thread_ok = 1;
    }
    rt->threads_started = 1;
    return ONK_RUNNING;
}

static void stop_threads(onk_rt *rt)
{
    pthread_mutex_lock(&rt->sync);
    rt->quit = 1;
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (rt->ss[s].go_ok)
            pthread_cond_broadcast(&rt->ss[s].go);
    pthread_mutex_unlock(&rt->sync);
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        if (rt->ss[s].thread_ok) {
            pthread_join(rt->ss[s].thread, NULL);
            rt->ss[s].thread_ok = 0;
        }
    rt->threads_started = 0;
}

/* One subsystem, simulated clock: an instant is that subsystem's tick, so
 * the calling thread runs it (the subsystem's thread stays idle) with the
 * same checks and log row as begin_instant and end_instant, without the
 * hand-over through condition variables. */
static int run_direct(onk_rt *rt, uint64_t budget)
{
    onk_ss_rt *ss = &rt->ss[0];
    int rc = instant_time(rt);
    while (rc == ONK_RUNNING) {
        rc = ss_tick(rt, ss);
        if (rt->log) onk_log_row(rt, rt->now_ns);
        if (!rt->wd_ok) onk_out_sync(rt); /* else the watchdog thread flushes */
        if (rc == ONK_RUNNING && (ss->def->service || ss->done)) rc = ONK_EXIT_DONE; /* main_done */
        if (rc == ONK_RUNNING && atomic_load(&onk_signal_received)) rc = signal_code(rt);
        if (rc != ONK_RUNNING || --budget == 0) break;
        /* instant_time, whose other checks were just made */
        uint64_t t = ss->tick * ss->def->tick_ns;
        if (t >= rt->dur_ns) rc = duration_code(rt);
        else rt->now_ns = t;
    }
    return rc;
}

/* Run up to `budget` lockstep instants; returns ONK_RUNNING or the code.
 * The lines printed on `out` are flushed before it returns. */
static int run_instants(onk_rt *rt, uint64_t budget)
{
    if (!rt->threads_started) return ONK_EXIT_STARTUP;
    if (rt->prog->n_subsystems == 1 && !rt->cfg.realtime) {
        int rc = run_direct(rt, budget);
        onk_out_sync(rt);
        return rc;
    }
    pthread_mutex_lock(&rt->sync);
    if (rt->cfg.realtime && !rt->t0_set) onk_rt_set_t0(rt);
    rt->budget = budget;
    rt->busy = 1;
    int rc = begin_instant(rt);
    if (rc == ONK_RUNNING) {
        while (rt->busy)
            pthread_cond_wait(&rt->main_cv, &rt->sync);
        rc = rt->result;
    }
    rt->busy = 0;
    pthread_mutex_unlock(&rt->sync);
    onk_out_sync(rt);
    return rc;
}

int onk_rt_step(onk_rt *rt)
{
    return run_instants(rt, 1);
}

/* Real-time clock: every subsystem free-runs on its thread; this thread
 * waits for them (and for signals), then stops the services. */
static int run_free(onk_rt *rt)
{
    if (!rt->threads_started) return ONK_EXIT_STARTUP;
    const onk_program *p = rt->prog;
    pthread_mutex_lock(&rt->sync);
    if (!rt->t0_set) onk_rt_set_t0(rt);
    atomic_store(&rt->stop, ONK_RUNNING);
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->exited = ss->done;
        ss->exit_rc = ss->done ? ONK_EXIT_DONE : ONK_RUNNING;
        if (!ss->done) {
            ss->free_run = 1;
            pthread_cond_signal(&ss->go);
        }
    }
    pthread_mutex_unlock(&rt->sync);
    int all_main = 0;
    for (;;) {
        int all_exited = 1;
        all_main = 1;
        pthread_mutex_lock(&rt->sync);
        for (uint32_t s = 0; s < p->n_subsystems; s++) {
            const onk_ss_rt *ss = &rt->ss[s];
            all_exited &= ss->exited;
            if (!ss->def->service && !(ss->exited && ss->exit_rc == ONK_EXIT_DONE)) all_main = 0;
        }
        pthread_mutex_unlock(&rt->sync);
        if (all_main) request_stop(rt, ONK_EXIT_DONE); /* stops the service subsystems */
        int sig = atomic_load(&onk_signal_received);
        if (sig) request_stop(rt, sig_exit_code(sig));
        if (all_exited) break;
        sem_wait(&rt->doorbell); /* a thread ended, or EINTR: a signal */
    }
    /* Threads idle from here on.  The application's time: the last tick
     * run by a non-service subsystem. */
    rt->now_ns = 0;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        if (!ss->def->service && ss->tick && (ss->tick - 1) * ss->def->tick_ns > rt->now_ns)
            rt->now_ns = (ss->tick - 1) * ss->def->tick_ns;
    }
    int rc = atomic_load(&rt->stop);
    if (rc == ONK_RUNNING) rc = all_main ? ONK_EXIT_DONE : duration_code(rt);
    else if (rc >= 128) rc = signal_code(rt);
    return rc;
}

/* ------------------------------------------------------------------ */
/* watchdog: a monitor thread                                          */
/* ------------------------------------------------------------------ */

#define ONK_WD_POLL_NS 10000000u                /* checks every 10 ms           */
#define ONK_WD_SLOW_NS (30ull * 1000000000u)    /* default limit of Init, Kill  */
#define ONK_WD_MIN_NS 1000000000u               /* default: at least 1 s        */

/* How long routine r of task ts may run. */
static uint64_t wd_limit_ns(const onk_rt *rt, const onk_task_rt *ts, int r)
{
    if (rt->cfg.watchdog_s > 0) return (uint64_t)llround(rt->cfg.watchdog_s * 1e9);
    if (r == ONK_R_INIT || r == ONK_R_KILL) return ONK_WD_SLOW_NS;
    uint64_t l = 100u * period_ns(rt, ts);
    return l < ONK_WD_MIN_NS ? ONK_WD_MIN_NS : l;
}

/* One line on the error stream, even if the hung thread holds its lock. */
static void wd_say(onk_rt *rt, const char *line)
{
    if (ftrylockfile(rt->err) == 0) {
        fputs(line, rt->err);
        fflush(rt->err);
        funlockfile(rt->err);
    } else {
        ssize_t w = write(2, line, strlen(line));
        (void)w;
    }
}

/* A routine does not return.  Its thread can be neither joined nor safely
 * cancelled, and any other routine called now could race with it should it
 * return, so no more module code runs: stop the other threads' ticking,
 * flush the log (whole rows: each is written under log_lock), say why, and
 * end the process with ONK_EXIT_WATCHDOG (no Off, no Kill). */
static void watchdog_trip(onk_rt *rt, const onk_task_rt *ts, int r, uint64_t in_ns, uint64_t limit_ns)
{
    request_stop(rt, ONK_EXIT_WATCHDOG);
    char line[768];
    snprintf(line, sizeof line,
             "onika: watchdog: task %s (subsystem %s) has been in its %s routine for %.3f s (limit %.3f s): "
             "it does not return\n",
             ts->def->name, rt->prog->subsystems[ts->def->subsystem].name, routine_name[r], (double)in_ns / 1e9,
             (double)limit_ns / 1e9);
    wd_say(rt, line);
    if (rt->log) {
        struct timespec dl;
        clock_gettime(CLOCK_REALTIME, &dl);
        dl.tv_sec += 1;
        if (pthread_mutex_timedlock(&rt->log_lock, &dl) == 0)
            fflush(rt->log); /* kept locked: no row after this one */
    }
    if (pthread_mutex_trylock(&rt->out_lock) == 0) { /* no module code runs under it */
        out_flush_locked(rt);
        pthread_mutex_unlock(&rt->out_lock);
    }
    snprintf(line, sizeof line,
             "onika: %s: stopped by the watchdog: task %s hangs in %s; no Off or Kill after a hang, log flushed "
             "(exit %d)\n",
             rt->prog->name ? rt->prog->name : "application", ts->def->name, routine_name[r], ONK_EXIT_WATCHDOG);
    wd_say(rt, line);
    _exit(ONK_EXIT_WATCHDOG);
}

/* The monitor thread.  Each poll it samples every task's `wd` (the number
 * of the routine entry in progress, or 0): an entry seen again is timed
 * from the poll that first saw it, with this thread's clock, so the tick
 * path calls no clock for the watchdog.  The time is at most one poll
 * short of the truth, never longer: a routine is never said to hang before
 * it has run for its limit.  It also flushes the lines waiting in `out`
 * (never waiting for its lock: a hung routine may hold it). */
static void *wd_main(void *arg)
{
    onk_rt *rt = arg;
    const struct timespec poll = { 0, ONK_WD_POLL_NS };
    while (!atomic_load(&rt->wd_quit)) {
        nanosleep(&poll, NULL); /* EINTR (a signal): just an earlier check */
        uint64_t now = mono_ns();
        for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
            onk_task_rt *ts = &rt->tasks[t];
            uint64_t w = atomic_load_explicit(&ts->wd, memory_order_relaxed);
            if (w != ts->wd_seen) {
                ts->wd_seen = w;
                ts->wd_since_ns = now;
                continue;
            }
            if (!w) continue;
            int r = (int)(w & 7u);
            uint64_t limit = wd_limit_ns(rt, ts, r);
            if (now - ts->wd_since_ns > limit)
                watchdog_trip(rt, ts, r, now - ts->wd_since_ns, limit);
        }
        if (atomic_load_explicit(&rt->out_pending, memory_order_relaxed) &&
            pthread_mutex_trylock(&rt->out_lock) == 0) {
            out_flush_locked(rt);
            pthread_mutex_unlock(&rt->out_lock);
        }
    }
    return NULL;
}

void onk_watchdog_start(onk_rt *rt)
{
    if (rt->wd_ok || rt->cfg.watchdog_s < 0) return;
    atomic_store(&rt->wd_quit, 0);
    for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
        rt->tasks[t].wd_seen = 0;
        rt->tasks[t].wd_since_ns = 0;
    }
    if (pthread_create(&rt->wd_thread, NULL, wd_main, rt) != 0) {
        fprintf(rt->err, "onika: warning: cannot start the watchdog thread: running without it\n");
        return;
    }
    rt->wd_ok = 1;
}

void onk_watchdog_stop(onk_rt *rt)
{
    if (!rt->wd_ok) return;
    atomic_store(&rt->wd_quit, 1);
    pthread_join(rt->wd_thread, NULL);
    rt->wd_ok = 0;
}

int onk_rt_run(onk_rt *rt)
{
    return rt->cfg.realtime ? run_free(rt) : run_instants(rt, UINT64_MAX);
}

void onk_rt_shutdown(onk_rt *rt)
{
    if (!rt || rt->shut) return;
    rt->shut = 1;
    stop_threads(rt);
    const onk_program *p = rt->prog;
    for (uint32_t i = p->n_tasks; i-- > 0;)
        task_off(rt, &rt->tasks[p->init_order[i]]);
    for (uint32_t i = p->n_tasks; i-- > 0;)
        task_kill(rt, &rt->tasks[p->init_order[i]]);
    atomic_store(&rt->reconfiguring, 0);
    onk_watchdog_stop(rt);
    if (rt->log) fflush(rt->log);
    onk_out_sync(rt);
    if (rt->cfg.realtime) onk_rt_stats(rt);
    fflush(rt->out);
    fflush(rt->err);
}

/* ------------------------------------------------------------------ */
/* inspection                                                          */
/* ------------------------------------------------------------------ */

onk_task_state onk_rt_task_state(const onk_rt *rt, uint32_t task) { return rt->tasks[task].state; }
const onk_ctx *onk_rt_task_ctx(const onk_rt *rt, uint32_t task) { return &rt->tasks[task].ctx; }
/* No lock: for single-threaded inspection between steps. */
const void *onk_rt_var(const onk_rt *rt, uint32_t var) { return rt->global + rt->prog->vars[var].offset; }
uint32_t onk_rt_var_count(const onk_rt *rt, uint32_t var) { return rt->var_count[var]; }
uint64_t onk_rt_ticks(const onk_rt *rt, uint32_t subsystem) { return rt->ss[subsystem].tick; }
int32_t onk_rt_step_index(const onk_rt *rt, uint32_t subsystem) { return (int32_t)rt->ss[subsystem].step; }
uint64_t onk_rt_cycles(const onk_rt *rt, uint32_t task) { return rt->tasks[task].cycles; }
int onk_rt_reconfiguring(const onk_rt *rt) { return atomic_load(&rt->reconfiguring) != 0; }
