/*
 * onk_serve_json.c - the program in JSON, for the operator's endpoint
 * (onika.h, OPERATOR: onk_rt_task_status, onk_rt_ss_status, onk_rt_cycle,
 * onk_rt_paused; docs/operator-protocol.md, `describe`, `status`, samples
 * and command results).  Built on the server's thread from the constant
 * tables, what the control threads publish, and what the endpoint took at
 * start-up; never from the mutable data of the executive.
 */
#include "onk_serve_impl.h"

#include <math.h>
#include <string.h>

json_t *onk_json_real(double d) { return isfinite(d) ? json_real(d) : json_null(); }

json_t *onk_json_str(const char *text)
{
    json_t *j = json_string(text);
    if (j) return j;
    char buf[ONK_ERRMSG_MAX]; /* not UTF-8 (a module's message, a joint's name): its other bytes as '?' */
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)text; *p && n < sizeof buf - 1; p++)
        buf[n++] = *p < 0x80 ? (char)*p : '?';
    buf[n] = 0;
    return json_string(buf);
}
double onk_json_secs(uint64_t ns) { return (double)ns / 1e9; }

const char *onk_json_cmd_name(onk_cmd_kind k)
{
    static const char *const names[] = { "set", "on", "off", "clear", "pause", "resume", "step", "stop" };
    return (unsigned)k < sizeof names / sizeof names[0] ? names[k] : "?";
}

static const char *type_name(onk_type t)
{
    switch (t) {
    case ONK_BOOL: return "bool";
    case ONK_I32: return "i32";
    case ONK_I64: return "i64";
    case ONK_F32: return "f32";
    case ONK_F64: return "f64";
    case ONK_U32: return "u32";
    }
    return "?";
}

static const char *kind_name(onk_mod_kind k)
{
    switch (k) {
    case ONK_MOD_REAL: return "real";
    case ONK_MOD_INT: return "int";
    case ONK_MOD_BOOL: return "bool";
    case ONK_MOD_STRING: return "string";
    case ONK_MOD_PATH: return "path";
    }
    return "?";
}

static const char *state_name(onk_task_state st)
{
    switch (st) {
    case ONK_TS_NOT_CREATED: return "not_created";
    case ONK_TS_CREATED: return "created";
    case ONK_TS_OFF: return "off";
    case ONK_TS_ON: return "on";
    case ONK_TS_ERROR: return "error";
    }
    return "?";
}

static const char *unit_of(const char *u) { return u && *u ? u : NULL; }

/* A task's name as a client may give it: bare when no other task has it. */
static int name_shared(const onk_program *p, uint32_t t)
{
    for (uint32_t u = 0; u < p->n_tasks; u++)
        if (u != t && strcmp(p->tasks[u].name, p->tasks[t].name) == 0) return 1;
    return 0;
}

static json_t *qualified(const onk_program *p, uint32_t t)
{
    return json_sprintf("%s/%s", p->subsystems[p->tasks[t].subsystem].name, p->tasks[t].name);
}

json_t *onk_json_task_names(const onk_serve *s)
{
    json_t *a = json_array();
    for (uint32_t t = 0; t < s->prog->n_tasks; t++)
        json_array_append_new(a, name_shared(s->prog, t) ? qualified(s->prog, t) : json_string(s->prog->tasks[t].name));
    return a;
}

json_t *onk_json_mod_names(const onk_serve *s, uint32_t task)
{
    json_t *a = json_array();
    const onk_task *tk = &s->prog->tasks[task];
    for (uint32_t m = 0; m < tk->n_modifiers; m++) json_array_append_new(a, json_string(tk->modifiers[m].name));
    return a;
}

json_t *onk_json_var_names(const onk_serve *s)
{
    json_t *a = json_array();
    for (uint32_t v = 0; v < s->prog->n_vars; v++) json_array_append_new(a, json_string(s->prog->vars[v].name));
    return a;
}

static json_t *elem(onk_type t, const uint8_t *p, uint32_t i)
{
    switch (t) {
    case ONK_BOOL: return json_boolean(p[i] != 0);
    case ONK_I32: { int32_t x; memcpy(&x, p + 4 * i, 4); return json_integer(x); }
    case ONK_U32: { uint32_t x; memcpy(&x, p + 4 * i, 4); return json_integer(x); }
    case ONK_I64: { int64_t x; memcpy(&x, p + 8 * i, 8); return json_integer(x); }
    case ONK_F32: { float x; memcpy(&x, p + 4 * i, 4); return onk_json_real(x); }
    case ONK_F64: { double x; memcpy(&x, p + 8 * i, 8); return onk_json_real(x); }
    }
    return json_null();
}

json_t *onk_json_values(const onk_serve *s, const uint8_t *table, const uint32_t *vars, uint32_t n)
{
    json_t *o = json_object();
    for (uint32_t i = 0; i < n; i++) {
        const onk_var *v = &s->prog->vars[vars[i]];
        const uint8_t *p = table + v->offset;
        if (v->capacity <= 1) {
            json_object_set_new(o, v->name, elem(v->type, p, 0));
            continue;
        }
        json_t *a = json_array();
        for (uint32_t e = 0; e < s->var_count[vars[i]]; e++) json_array_append_new(a, elem(v->type, p, e));
        json_object_set_new(o, v->name, a);
    }
    return o;
}

static json_t *mod_values(const onk_modifier *m, const double *val, uint32_t n)
{
    if (m->count <= 1 && m->len_var < 0) {
        if (m->kind == ONK_MOD_BOOL) return json_boolean(val[0] != 0);
        return m->kind == ONK_MOD_INT ? json_integer((json_int_t)val[0]) : onk_json_real(val[0]);
    }
    json_t *a = json_array();
    for (uint32_t j = 0; j < n; j++)
        json_array_append_new(a, m->kind == ONK_MOD_BOOL  ? json_boolean(val[j] != 0)
                                 : m->kind == ONK_MOD_INT ? json_integer((json_int_t)val[j])
                                                          : onk_json_real(val[j]));
    return a;
}

static json_t *describe_modifier(const onk_serve *s, uint32_t t, uint32_t i)
{
    const onk_modifier *m = &s->prog->tasks[t].modifiers[i];
    const onk_modval *mv = &s->mods[s->mod_base[t] + i];
    json_t *o = json_pack("{s:s, s:s, s:I, s:o, s:o, s:s?, s:b}", "name", m->name, "kind", kind_name(m->kind),
                          "count", (json_int_t)mv->len, "min", onk_json_real(m->min), "max", onk_json_real(m->max),
                          "unit", unit_of(m->unit), "live", m->live != 0);
    if (m->kind == ONK_MOD_STRING || m->kind == ONK_MOD_PATH) {
        json_object_set_new(o, "value", onk_json_str(mv->str ? mv->str : ""));
        json_object_del(o, "min");
        json_object_del(o, "max");
        return o;
    }
    json_object_set_new(o, "value", mod_values(m, mv->val, mv->len));
    if (mv->n_pend) json_object_set_new(o, "pending", mod_values(m, mv->pend, mv->len));
    return o;
}

json_t *onk_json_describe(const onk_serve *s)
{
    const onk_program *p = s->prog;
    const onk_config *cfg = onk_rt_config(s->rt);
    json_t *subs = json_array(), *tasks = json_array(), *vars = json_array();
    for (uint32_t k = 0; k < p->n_subsystems; k++) {
        const onk_subsystem *ss = &p->subsystems[k];
        json_t *jobs = json_array(), *steps = json_array();
        for (uint32_t j = 0; j < ss->n_jobs; j++) json_array_append_new(jobs, json_string(ss->jobs[j].name));
        for (uint32_t i = 0; i < ss->n_steps; i++) {
            int32_t ob = ss->steps[i].object;
            json_array_append_new(steps, json_pack("{s:s, s:s?}", "job", ss->jobs[ss->steps[i].job].name, "object",
                                                   ob >= 0 ? p->objects[ob].name : NULL));
        }
        json_array_append_new(subs, json_pack("{s:s, s:b, s:o, s:o, s:o}", "name", ss->name, "service",
                                              ss->service != 0, "tick", onk_json_real(onk_json_secs(ss->tick_ns)),
                                              "jobs", jobs, "steps", steps));
    }
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        const onk_task *tk = &p->tasks[t];
        const onk_subsystem *ss = &p->subsystems[tk->subsystem];
        json_t *mods = json_array();
        for (uint32_t i = 0; i < tk->n_modifiers; i++) json_array_append_new(mods, describe_modifier(s, t, i));
        json_t *period = tk->divisor ? onk_json_real(onk_json_secs(ss->tick_ns * tk->divisor)) : json_null();
        json_array_append_new(tasks, json_pack("{s:s, s:o, s:s, s:s, s:o, s:b, s:o}", "name", tk->name, "qualified",
                                               qualified(p, t), "subsystem", ss->name, "module",
                                               tk->module && tk->module->name ? tk->module->name : "?", "period",
                                               period, "critical", tk->critical != 0, "modifiers", mods));
    }
    for (uint32_t v = 0; v < p->n_vars; v++) {
        const onk_var *var = &p->vars[v];
        json_t *o = json_pack("{s:s, s:s, s:I, s:I, s:s?, s:b}", "name", var->name, "type", type_name(var->type),
                              "count", (json_int_t)s->var_count[v], "capacity", (json_int_t)var->capacity, "unit",
                              unit_of(var->unit), "constant", onk_rt_var_constant(s->rt, v) != 0);
        const char *const *names = s->elem_names + s->elem_base[v];
        int named = 0;
        for (uint32_t e = 0; e < s->var_count[v]; e++) named |= names[e] != NULL;
        if (named) {
            json_t *a = json_array();
            for (uint32_t e = 0; e < s->var_count[v]; e++)
                json_array_append_new(a, names[e] ? onk_json_str(names[e]) : json_null());
            json_object_set_new(o, "elements", a);
        }
        json_array_append_new(vars, o);
    }
    return json_pack("{s:s, s:s, s:s, s:i, s:o, s:o, s:o}", "application", p->name ? p->name : "?", "mode",
                     cfg->mode == ONK_MODE_DYNAMIC ? "dynamic" : "static", "clock",
                     s->realtime ? "realtime" : "simulated", "abi", ONK_ABI_VERSION, "subsystems", subs, "tasks",
                     tasks, "variables", vars);
}

static json_t *ss_status(const onk_serve *s, uint32_t k, uint64_t *time_ns)
{
    const onk_subsystem *ss = &s->prog->subsystems[k];
    onk_ss_status st;
    memset(&st, 0, sizeof st);
    onk_rt_ss_status(s->rt, k, &st);
    uint64_t t = st.tick * ss->tick_ns;
    if (!ss->service && t > *time_ns) *time_ns = t;
    int live = !st.done && st.step >= 0 && (uint32_t)st.step < ss->n_steps;
    json_t *job = json_null(), *icon = json_null();
    if (live) {
        const onk_step *sp = &ss->steps[st.step];
        job = json_string(ss->jobs[sp->job].name);
        icon = json_pack("{s:s, s:s?}", "job", ss->jobs[sp->job].name, "object",
                         sp->object >= 0 ? s->prog->objects[sp->object].name : NULL);
    }
    json_t *lat = json_null();
    if (s->realtime && st.lat_n)
        lat = json_pack("{s:o, s:o, s:o}", "mean", onk_json_real(onk_json_secs(st.lat_mean_ns)), "max",
                        onk_json_real(onk_json_secs(st.lat_max_ns)), "p99",
                        onk_json_real(onk_json_secs(st.lat_p99_ns)));
    return json_pack("{s:s, s:b, s:o, s:I, s:o, s:I, s:o, s:b, s:b, s:o, s:I}", "name", ss->name, "service",
                     ss->service != 0, "job", job, "step", (json_int_t)st.step, "icon", icon, "tick",
                     (json_int_t)st.tick, "time", onk_json_real(onk_json_secs(t)), "done", st.done != 0, "waiting",
                     st.waiting != 0, "lateness", lat, "overruns", (json_int_t)st.overruns);
}

static json_t *task_status(const onk_serve *s, uint32_t t)
{
    onk_task_status st;
    memset(&st, 0, sizeof st);
    onk_rt_task_status(s->rt, t, &st);
    json_t *ct = json_null();
    if (st.timed)
        ct = json_pack("{s:o, s:o, s:o}", "last", onk_json_real(onk_json_secs(st.last_ns)), "mean",
                       onk_json_real((double)st.sum_ns / (double)st.timed / 1e9), "max",
                       onk_json_real(onk_json_secs(st.max_ns)));
    const onk_task *tk = &s->prog->tasks[t];
    return json_pack("{s:s, s:s, s:s, s:I, s:o, s:o, s:I}", "name", tk->name, "subsystem",
                     s->prog->subsystems[tk->subsystem].name, "state", state_name(st.state), "cycles",
                     (json_int_t)st.cycles, "period", onk_json_real(onk_json_secs(st.period_ns)), "cycle_time", ct,
                     "overruns", (json_int_t)st.overruns);
}

json_t *onk_json_status(const onk_serve *s)
{
    const onk_program *p = s->prog;
    const onk_config *cfg = onk_rt_config(s->rt);
    json_t *subs = json_array(), *tasks = json_array();
    uint64_t time_ns = 0;
    for (uint32_t k = 0; k < p->n_subsystems; k++) json_array_append_new(subs, ss_status(s, k, &time_ns));
    for (uint32_t t = 0; t < p->n_tasks; t++) json_array_append_new(tasks, task_status(s, t));
    uint64_t ring = atomic_load_explicit(&s->tap.rows_dropped, memory_order_relaxed);
    json_t *mon = json_pack("{s:I, s:I, s:I, s:I, s:I, s:I}", "clients", (json_int_t)s->n_conns, "subscriptions",
                            (json_int_t)s->n_subs, "samples", (json_int_t)s->samples_sent, "dropped",
                            (json_int_t)(s->samples_dropped + ring), "commands", (json_int_t)s->commands,
                            "commands_dropped", (json_int_t)s->commands_dropped);
    return json_pack("{s:s, s:s, s:s, s:b, s:o, s:I, s:o, s:o, s:o}", "application", p->name ? p->name : "?",
                     "mode", cfg->mode == ONK_MODE_DYNAMIC ? "dynamic" : "static", "clock",
                     s->realtime ? "realtime" : "simulated", "paused", onk_rt_paused(s->rt) != 0, "time",
                     onk_json_real(onk_json_secs(time_ns)), "cycle", (json_int_t)onk_rt_cycle(s->rt), "subsystems",
                     subs, "tasks", tasks, "monitor", mon);
}

static const char *status_name(onk_cmd_status st)
{
    switch (st) {
    case ONK_CMDR_DONE: return "done";
    case ONK_CMDR_DEFERRED: return "deferred";
    case ONK_CMDR_REFUSED: return "refused";
    case ONK_CMDR_FAILED: return "failed";
    }
    return "?";
}

json_t *onk_json_result(const onk_serve *s, const onk_cmd_result *r, const char *target)
{
    const onk_program *p = s->prog;
    int sub = r->subsystem >= 0 && (uint32_t)r->subsystem < p->n_subsystems;
    json_t *o = json_pack("{s:s, s:s, s:s?, s:I, s:o, s:I}", "command", onk_json_cmd_name(r->cmd.kind), "status",
                          status_name(r->status), "subsystem", sub ? p->subsystems[r->subsystem].name : NULL, "cycle",
                          (json_int_t)r->tick, "time", onk_json_real(onk_json_secs(r->t_ns)), "queued_cycle",
                          (json_int_t)r->queued_tick);
    if (target && *target) json_object_set_new(o, "target", onk_json_str(target));
    int task_cmd = r->cmd.kind <= ONK_CMD_CLEAR && r->cmd.task < p->n_tasks;
    if (r->cmd.kind == ONK_CMD_SET && (r->status == ONK_CMDR_DONE || r->status == ONK_CMDR_DEFERRED))
        json_object_set_new(o, "applied", json_string(r->status == ONK_CMDR_DONE ? "now" : "next_on"));
    if (task_cmd) json_object_set_new(o, "state", json_string(state_name(r->state)));
    if (r->cmd.kind == ONK_CMD_STEP) json_object_set_new(o, "n", json_integer((json_int_t)r->cmd.n));
    if (r->status == ONK_CMDR_REFUSED || r->status == ONK_CMDR_FAILED) {
        char why[ONK_WHY_MAX];
        memcpy(why, r->why, sizeof why);
        why[sizeof why - 1] = 0;
        json_object_set_new(o, "why", onk_json_str(why));
    }
    return o;
}
