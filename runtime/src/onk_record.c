/*
 * onk_record.c - what a run log records of a running program (onika.h,
 * RUN LOG and MODULE SERVICES): the columns and constants of the
 * program's --log, taken from the tables and the lengths resolved at
 * start-up; the run logs of tasks (the logger module), whose columns are
 * the task's inputs; and the element names that robot interfaces give.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_record.h"
#include "onk_log.h"
#include "onk_util.h"

#include <stdlib.h>
#include <string.h>

int onk_find_var(const onk_program *p, const char *s, size_t len)
{
    for (uint32_t v = 0; v < p->n_vars; v++)
        if (strlen(p->vars[v].name) == len && strncmp(p->vars[v].name, s, len) == 0) return (int)v;
    return -1;
}

int onk_name_elements(onk_ctx *ctx, uint32_t port, const char *const *names, uint32_t n)
{
    onk_rt *rt = ctx->rt;
    if (!rt) return ONK_OK;
    const onk_task *tk = ctx->task;
    if (port >= tk->n_ports || tk->ports[port].dir != ONK_OUT_CONST)
        return onk_fail(ctx, "onk_name_elements: port %u is not an out-const port of task %s", port, tk->name);
    uint32_t lv = tk->ports[port].var, cap = 0;
    for (uint32_t v = 0; v < rt->prog->n_vars; v++) /* the longest vector of that length */
        if (rt->prog->vars[v].len_var == (int32_t)lv && rt->prog->vars[v].capacity > cap) cap = rt->prog->vars[v].capacity;
    if (!cap) return ONK_OK;
    char (*tab)[ONK_NAME_MAX] = calloc(cap, sizeof *tab);
    if (!tab) return onk_fail(ctx, "out of memory");
    for (uint32_t e = 0; e < n && e < cap; e++) {
        const char *s = names[e];
        if (!s || !s[0] || strlen(s) >= ONK_NAME_MAX) continue;
        int dup = 0;
        for (uint32_t k = 0; k < e && !dup; k++) dup = strcmp(tab[k], s) == 0;
        if (!dup) memcpy(tab[e], s, strlen(s) + 1);
    }
    free(rt->elem_names[lv]);
    rt->elem_names[lv] = tab;
    return ONK_OK;
}

static const char *clock_name(const onk_rt *rt) { return rt->cfg.realtime ? "real-time" : "simulated"; }
static const char *mode_name(const onk_rt *rt) { return rt->cfg.mode == ONK_MODE_DYNAMIC ? "dynamic" : "static"; }

/* The modifiers of every task as they are after start-up. */
static onk_logmod *modifiers(const onk_rt *rt, uint32_t *n_out)
{
    const onk_program *p = rt->prog;
    uint32_t n = 0;
    for (uint32_t t = 0; t < p->n_tasks; t++) n += p->tasks[t].n_modifiers;
    onk_logmod *m = calloc(n ? n : 1, sizeof *m);
    if (!m) return NULL;
    n = 0;
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        const onk_task_rt *ts = &rt->tasks[t];
        for (uint32_t i = 0; i < p->tasks[t].n_modifiers; i++) {
            const onk_modifier *md = &p->tasks[t].modifiers[i];
            int text = md->kind == ONK_MOD_STRING || md->kind == ONK_MOD_PATH;
            m[n++] = (onk_logmod){ p->tasks[t].name, md->name, md->unit, text ? (ts->mod_str[i] ? ts->mod_str[i] : "") : NULL,
                                   ts->mod_ptr[i], text ? 0 : ts->mod_len[i] };
        }
    }
    *n_out = n;
    return m;
}

/* Element names of variable v (count entries) or NULL. */
static const char **elem_names(const onk_rt *rt, uint32_t v, uint32_t count)
{
    int32_t lv = rt->prog->vars[v].len_var;
    if (lv < 0 || !rt->elem_names[lv]) return NULL;
    const char **n = calloc(count ? count : 1, sizeof *n);
    if (!n) return NULL;
    for (uint32_t e = 0; e < count; e++) n[e] = onk_rt_elem_name(rt, v, e);
    return n;
}

/* Columns and constants for the variables vars[n] (values at base_of). */
typedef struct {
    onk_logcol *cols;
    uint32_t n_cols;
    onk_logconst *consts;
    uint32_t n_consts;
    const char ***names;          /* to free */
    uint32_t n_names;
} lists;

static void lists_free(lists *L)
{
    for (uint32_t i = 0; i < L->n_names; i++) free((void *)L->names[i]);
    free(L->names);
    free(L->cols);
    free(L->consts);
}

/* Variable v (count elements) as columns at offset `at`, or as a constant
 * with its values at `values`. */
static int add_var(const onk_rt *rt, lists *L, uint32_t v, uint32_t count, uint32_t at, const void *values, int constant)
{
    const onk_var *var = &rt->prog->vars[v];
    const char **names = elem_names(rt, v, count);
    if (names) L->names[L->n_names++] = names;
    if (constant) {
        L->consts[L->n_consts++] = (onk_logconst){ var->name, var->type, var->unit, count, var->capacity > 1, values, names };
        return 0;
    }
    uint32_t es = onk_type_size(var->type);
    for (uint32_t e = 0; e < count; e++)
        L->cols[L->n_cols++] = (onk_logcol){ var->name, var->capacity > 1 ? (int32_t)e : -1, names ? names[e] : NULL,
                                             var->type, var->unit, at + e * es };
    return 0;
}

static int lists_alloc(lists *L, uint32_t n_cols, uint32_t n_vars)
{
    memset(L, 0, sizeof *L);
    L->cols = calloc(n_cols ? n_cols : 1, sizeof *L->cols);
    L->consts = calloc(n_vars ? n_vars : 1, sizeof *L->consts);
    L->names = calloc(n_vars ? n_vars : 1, sizeof *L->names);
    return L->cols && L->consts && L->names ? 0 : -1;
}

static onk_runlog *open_with(onk_rt *rt, const char *path, const char *writer, int special,
                             void (*failed)(void *, const char *), void *failed_user, lists *L, char *why, size_t n)
{
    uint32_t n_mods = 0;
    onk_logmod *mods = modifiers(rt, &n_mods);
    onk_logspec spec = { .path = path, .prog = rt->prog, .writer = writer, .mode = mode_name(rt),
                         .clock = clock_name(rt), .every = rt->cfg.log_every, .drop_when_full = rt->cfg.realtime,
                         .allow_special = special, .failed = failed, .failed_user = failed_user,
                         .cols = L->cols, .n_cols = L->n_cols, .consts = L->consts, .n_consts = L->n_consts,
                         .mods = mods, .n_mods = mods ? n_mods : 0 };
    onk_runlog *log = onk_runlog_open(&spec, why, n);
    free(mods);
    lists_free(L);
    return log;
}

onk_runlog *onk_record_open(onk_rt *rt, const char *path, const char *vars, void (*failed)(void *, const char *),
                            void *failed_user, char *why, size_t n)
{
    const onk_program *p = rt->prog;
    /* the columns in the order of --log-vars (each once), else the table's */
    uint32_t *order = calloc(p->n_vars ? p->n_vars : 1, sizeof *order), n_order = 0;
    uint8_t *seen = calloc(p->n_vars ? p->n_vars : 1, 1);
    uint32_t n_cols = 0;
    for (uint32_t v = 0; v < p->n_vars; v++) n_cols += rt->var_count[v];
    lists L;
    if (!order || !seen || lists_alloc(&L, n_cols, p->n_vars)) {
        free(order);
        free(seen);
        snprintf(why, n, "out of memory");
        return NULL;
    }
    for (const char *s = vars; s && *s;) {
        size_t len = strcspn(s, ",");
        int v = onk_find_var(p, s, len);
        if (v >= 0 && !seen[v] && !onk_rt_var_constant(rt, (uint32_t)v)) order[n_order++] = (uint32_t)v, seen[v] = 1;
        s += len;
        if (*s == ',') s++;
    }
    for (uint32_t v = 0; !vars && v < p->n_vars; v++)
        if (!onk_rt_var_constant(rt, v)) order[n_order++] = v;
    for (uint32_t i = 0; i < n_order; i++) {
        uint32_t v = order[i];
        add_var(rt, &L, v, rt->var_count[v], p->vars[v].offset, NULL, 0);
    }
    for (uint32_t v = 0; v < p->n_vars; v++) /* every constant, once, in the metadata */
        if (onk_rt_var_constant(rt, v))
            add_var(rt, &L, v, rt->var_count[v], p->vars[v].offset, rt->global + p->vars[v].offset, 1);
    free(order);
    free(seen);
    return open_with(rt, path, "--log", rt->cfg.log_special, failed, failed_user, &L, why, n);
}

/* ---- run logs of tasks (the logger module) ---------------------------------- */

onk_runlog *onk_log_open_inputs(onk_ctx *ctx, const char *path)
{
    onk_rt *rt = ctx->rt;
    if (!rt) { onk_fail(ctx, "a run log needs the runtime (this context was made by hand)"); return NULL; }
    onk_task_rt *ts = &rt->tasks[ctx->task - rt->prog->tasks];
    const onk_task *tk = ctx->task;
    if (!ts->log_steps) ts->log_steps = calloc(rt->prog->n_subsystems, sizeof *ts->log_steps);
    uint32_t n_cols = 0;
    for (uint32_t i = 0; i < tk->n_ports; i++) n_cols += ctx->port_len[i];
    lists L;
    if (!ts->log_steps || lists_alloc(&L, n_cols, tk->n_ports)) { onk_fail(ctx, "out of memory"); return NULL; }
    for (uint32_t i = 0; i < tk->n_ports; i++) {
        onk_dir d = tk->ports[i].dir;
        if (d != ONK_IN_CONST && d != ONK_IN_VAR && d != ONK_IN_BOTH) continue;
        uint32_t at = (uint32_t)((const uint8_t *)ctx->port[i] - ts->local);
        add_var(rt, &L, tk->ports[i].var, ctx->port_len[i], at, ctx->port[i], d == ONK_IN_CONST);
    }
    char writer[ONK_NAME_MAX + 16], why[ONK_ERRMSG_MAX];
    snprintf(writer, sizeof writer, "task %s", tk->name);
    onk_runlog *log = open_with(rt, path, writer, 0, NULL, NULL, &L, why, sizeof why);
    if (!log) { onk_fail(ctx, "%s", why); return NULL; }
    pthread_mutex_lock(&rt->out_lock); /* notes are sent to run logs under it */
    int k = atomic_load(&rt->n_modlogs), slot = -1;
    for (int i = 0; i < k && slot < 0; i++)
        if (!rt->modlogs[i]) slot = i;
    if (slot < 0 && k < ONK_MAX_MODLOGS) atomic_store(&rt->n_modlogs, (slot = k) + 1);
    if (slot >= 0) rt->modlogs[slot] = log;
    pthread_mutex_unlock(&rt->out_lock);
    return log;
}

int onk_log_inputs(onk_ctx *ctx, onk_runlog *log)
{
    onk_rt *rt = ctx->rt;
    if (!rt || !log) return ONK_OK;
    if (onk_runlog_failed(log)) /* a full disk: an error of the task (its job's on_error decides) */
        return onk_fail(ctx, "its run log cannot be written (the metadata file says from which row)");
    onk_task_rt *ts = &rt->tasks[ctx->task - rt->prog->tasks];
    for (uint32_t s = 0; s < rt->prog->n_subsystems; s++)
        ts->log_steps[s] = atomic_load_explicit(&rt->ss[s].shown_step, memory_order_relaxed);
    uint64_t tick_ns = rt->prog->subsystems[ctx->task->subsystem].tick_ns;
    onk_runlog_row(log, ctx->tick * tick_ns, ctx->tick, ts->log_steps, ts->local);
    return ONK_OK;
}

int onk_log_close_inputs(onk_ctx *ctx, onk_runlog *log)
{
    onk_rt *rt = ctx->rt;
    if (!rt || !log) return ONK_OK;
    pthread_mutex_lock(&rt->out_lock);
    for (int i = 0; i < atomic_load(&rt->n_modlogs); i++)
        if (rt->modlogs[i] == log) rt->modlogs[i] = NULL;
    pthread_mutex_unlock(&rt->out_lock);
    char why[ONK_ERRMSG_MAX];
    if (onk_runlog_close(log, -1, "task killed", onk_ns_to_s(ctx->tick * rt->prog->subsystems[ctx->task->subsystem].tick_ns),
                         why, sizeof why))
        return onk_fail(ctx, "%s", why);
    return ONK_OK;
}
