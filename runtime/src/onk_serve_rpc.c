/*
 * onk_serve_rpc.c - the operator's methods (onika.h, OPERATOR: onk_cmd,
 * onk_rt_command, onk_rt_check_set; docs/operator-protocol.md, "Requests
 * and replies", "Methods", "Errors"), on the server's thread: a request
 * line parsed (Jansson) and checked (its form, the token, the method),
 * answered at once (describe, status; read, subscribe and unsubscribe in
 * onk_serve_sub.c) or turned into a command for the executive, answered
 * when its result comes back through the tap (or -32004 when none comes);
 * what the endpoint knows of the modifiers' values kept up to date.
 */
#include "onk_serve_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void send_cmd(const onk_req *q, onk_cmd *cmd, const char *target, uint64_t now)
{
    onk_serve *s = q->s;
    onk_pend *pd = onk_rpc_pend_add(s, q);
    if (!pd) {
        s->commands_dropped++;
        ONK_FAIL(q, ONK_RPC_FULL, NULL, "too many commands awaiting their result: try again");
        return;
    }
    cmd->id = s->next_cmd++;
    pd->kind = ONK_PEND_CMD;
    pd->cmd_id = cmd->id;
    snprintf(pd->target, sizeof pd->target, "%s", target ? target : "");
    pd->deadline_ns = cmd->kind == ONK_CMD_STEP ? 0 : now + ONK_SRV_TIMEOUT_NS;
    int r = onk_rt_command(s->rt, cmd); /* 1: refused at once, its result already in the tap */
    if (r < 0) {
        onk_rpc_pend_remove(s, pd);
        s->commands_dropped++;
        ONK_FAIL(q, ONK_RPC_FULL, NULL, "the command queue is full: try again");
        return;
    }
    s->commands++;
}

static void m_task_cmd(const onk_req *q, onk_cmd_kind kind)
{
    int t = onk_rpc_task_param(q, "task");
    if (t < 0) return;
    onk_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.kind = kind;
    cmd.task = (uint32_t)t;
    send_cmd(q, &cmd, json_string_value(json_object_get(q->params, "task")), q->s->now);
}
static void m_on(const onk_req *q) { m_task_cmd(q, ONK_CMD_ON); }
static void m_off(const onk_req *q) { m_task_cmd(q, ONK_CMD_OFF); }
static void m_clear(const onk_req *q) { m_task_cmd(q, ONK_CMD_CLEAR); }

static void m_program_cmd(const onk_req *q, onk_cmd_kind kind, uint64_t n)
{
    if (!q->s->realtime && (kind == ONK_CMD_PAUSE || kind == ONK_CMD_STEP)) {
        atomic_store(&q->s->tap.keep_latest, 1); /* from now on: the last row before it pauses */
        onk_tap_wake(&q->s->tap);
    }
    onk_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.kind = kind;
    cmd.n = n;
    send_cmd(q, &cmd, NULL, q->s->now);
}
static void m_pause(const onk_req *q) { m_program_cmd(q, ONK_CMD_PAUSE, 0); }
static void m_resume(const onk_req *q) { m_program_cmd(q, ONK_CMD_RESUME, 0); }
static void m_stop(const onk_req *q) { m_program_cmd(q, ONK_CMD_STOP, 0); }
static void m_step(const onk_req *q)
{
    json_t *n = json_object_get(q->params, "n");
    if (n && (!json_is_integer(n) || json_integer_value(n) < 1)) {
        ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "'n' must be a whole number of instants, 1 or more");
        return;
    }
    m_program_cmd(q, ONK_CMD_STEP, n ? (uint64_t)json_integer_value(n) : 1);
}

/* One value of a SET for modifier m: 0, or -1 (answered). */
static int set_value(const onk_req *q, const onk_modifier *m, json_t *j, double *out)
{
    if (json_is_boolean(j) && m->kind == ONK_MOD_BOOL) {
        *out = json_is_true(j);
        return 0;
    }
    if (json_is_number(j)) {
        *out = json_number_value(j);
        return 0;
    }
    ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "modifier %s takes %s, not %s", m->name,
             m->kind == ONK_MOD_BOOL ? "true or false" : m->kind == ONK_MOD_INT ? "integers" : "numbers",
             json_is_string(j)    ? "a string"
             : json_is_boolean(j) ? "a bool"
             : json_is_null(j)    ? "null"
                                  : "a list or object");
    return -1;
}

static void m_set(const onk_req *q)
{
    onk_serve *s = q->s;
    json_t *jt = json_object_get(q->params, "target"), *jv = json_object_get(q->params, "value");
    const char *target = json_string_value(jt);
    const char *dot = target ? strrchr(target, '.') : NULL;
    if (!dot) {
        ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "'target' must be TASK.MODIFIER (for example pid.kp)");
        return;
    }
    int t = onk_rpc_find_task(q, target, (size_t)(dot - target));
    if (t < 0) return;
    const onk_task *tk = &s->prog->tasks[t];
    uint32_t mi = 0;
    while (mi < tk->n_modifiers && strcmp(tk->modifiers[mi].name, dot + 1) != 0) mi++;
    if (mi == tk->n_modifiers) {
        json_t *names = json_array();
        for (uint32_t i = 0; i < tk->n_modifiers; i++)
            json_array_append_new(names, json_sprintf("%.*s.%s", (int)(dot - target), target, tk->modifiers[i].name));
        ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(names), "task %s has no modifier '%.200s'", tk->name, dot + 1);
        return;
    }
    const onk_modifier *m = &tk->modifiers[mi];
    if (m->kind == ONK_MOD_STRING || m->kind == ONK_MOD_PATH) {
        ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "%s is a %s modifier: only --set changes it, before start-up", target,
                 m->kind == ONK_MOD_STRING ? "string" : "path");
        return;
    }
    onk_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.kind = ONK_CMD_SET;
    cmd.task = (uint32_t)t;
    cmd.modifier = mi;
    size_t n = json_is_array(jv) ? json_array_size(jv) : 1;
    const onk_modval *mv = &s->mods[s->mod_base[t] + mi];
    uint32_t len = mv->len;
    if (!jv || n == 0 || n > ONK_CMD_VALUES || (n > 1 && mv->resolved && n != len) || n > m->count) {
        if (m->count <= 1 && m->len_var < 0)
            ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "%s takes one value", target);
        else
            ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "%s takes one value (for every element) or %u%s", target, len,
                     m->len_var >= 0 ? " (its length)" : "");
        return;
    }
    for (size_t i = 0; i < n; i++)
        if (set_value(q, m, json_is_array(jv) ? json_array_get(jv, i) : jv, &cmd.values[i]) != 0) return;
    cmd.n_values = (uint32_t)n;
    char why[ONK_WHY_MAX] = "";
    if (onk_rt_check_set(s->rt, cmd.task, mi, cmd.values, cmd.n_values, why) != 0) {
        why[sizeof why - 1] = 0;
        ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "%s: %s", target, why);
        return;
    }
    send_cmd(q, &cmd, target, q->s->now);
}

static void m_describe(const onk_req *q) { onk_rpc_reply(q->s, q->ci, q->gen, q->id, onk_json_describe(q->s)); }
static void m_status(const onk_req *q) { onk_rpc_reply(q->s, q->ci, q->gen, q->id, onk_json_status(q->s)); }

static const struct {
    const char *name;
    void (*fn)(const onk_req *q);
} methods[] = {
    { "describe", m_describe }, { "status", m_status }, { "read", onk_sub_read }, { "subscribe", onk_sub_subscribe },
    { "unsubscribe", onk_sub_unsubscribe }, { "set", m_set }, { "on", m_on }, { "off", m_off }, { "clear", m_clear },
    { "pause", m_pause }, { "resume", m_resume }, { "step", m_step }, { "stop", m_stop },
};
#define N_METHODS (sizeof methods / sizeof methods[0])

/* ---- a line ---------------------------------------------------------------- */

/* The same token, in a time that does not depend on where they differ. */
static int token_ok(const char *want, json_t *got)
{
    const char *g = json_string_value(got);
    if (!g) return 0;
    size_t wl = strlen(want), gl = json_string_length(got);
    unsigned diff = wl != gl;
    for (size_t i = 0; i < gl; i++) diff |= (unsigned char)g[i] ^ (unsigned char)want[i % wl];
    return diff == 0;
}

void onk_rpc_line(void *srv, onk_conn *c, const char *line, size_t n)
{
    onk_serve *s = srv;
    int ci = (int)(c - s->conns);
    if (!line) {
        onk_rpc_fail(s, ci, c->gen, NULL, 1, ONK_RPC_LONG, NULL,
              "a line longer than %u bytes (1 MiB): it is skipped up to its end", ONK_SRV_LINE);
        return;
    }
    json_error_t e;
    json_t *m = json_loadb(line, n, JSON_REJECT_DUPLICATES | JSON_DECODE_ANY, &e);
    if (!m) {
        onk_rpc_fail(s, ci, c->gen, NULL, 1, ONK_RPC_PARSE, NULL, "not JSON: %s (at byte %d)", e.text, e.position);
        return;
    }
    onk_req q = { s, ci, c->gen, NULL, NULL };
    json_t *id = json_object_get(m, "id"), *method = json_object_get(m, "method");
    json_t *params = json_object_get(m, "params"), *ver = json_object_get(m, "jsonrpc");
    int bad_id = id && !json_is_string(id) && !json_is_number(id) && !json_is_null(id);
    if (!json_is_object(m) || bad_id) {
        onk_rpc_fail(s, ci, c->gen, NULL, 1, ONK_RPC_INVALID, NULL, "%s",
              json_is_array(m) ? "a batch (a JSON array) is not taken: send one request per line"
              : bad_id         ? "'id' must be a number, a string or null"
                               : "a request is a JSON object");
        goto done;
    }
    q.id = id;
    if (!json_is_string(ver) || strcmp(json_string_value(ver), "2.0") != 0 || !json_is_string(method) ||
        (params && !json_is_object(params))) {
        onk_rpc_fail(s, ci, c->gen, id, 1, ONK_RPC_INVALID, NULL, "%s",
              !json_is_string(ver) || strcmp(json_string_value(ver), "2.0") != 0
                  ? "not a JSON-RPC 2.0 request: \"jsonrpc\": \"2.0\" is missing"
              : !json_is_string(method) ? "'method' must be a string"
                                        : "'params' must be an object");
        goto done;
    }
    json_t *empty = params ? NULL : json_object();
    q.params = params ? params : empty;
    if (s->token[0] && !token_ok(s->token, json_object_get(q.params, "token"))) {
        ONK_FAIL(&q, ONK_RPC_TOKEN, NULL, "%s", json_object_get(q.params, "token") ? "wrong token" : "no token "
                 "(params.token): this endpoint needs the one in its --serve-token file");
        json_decref(empty);
        goto done;
    }
    const char *name = json_string_value(method);
    size_t k = 0;
    while (k < N_METHODS && strcmp(methods[k].name, name) != 0) k++;
    if (k == N_METHODS) {
        json_t *names = json_array();
        for (size_t i = 0; i < N_METHODS; i++) json_array_append_new(names, json_string(methods[i].name));
        ONK_FAIL(&q, ONK_RPC_METHOD, onk_rpc_valid(names), "no method '%.200s'", name);
    } else {
        methods[k].fn(&q);
    }
    json_decref(empty);
done:
    json_decref(m);
}

/* ---- what the tap brings ------------------------------------------------------- */

static onk_modval *modval(onk_serve *s, uint32_t t, uint32_t m) { return &s->mods[s->mod_base[t] + m]; }

static void put_values(onk_modval *mv, const double *v, uint32_t n)
{
    for (uint32_t j = 0; j < mv->len; j++) mv->val[j] = v[n == 1 ? 0 : j < n ? j : n - 1];
}

static void apply_pending(onk_modval *mv)
{
    if (!mv->n_pend) return;
    put_values(mv, mv->pend, mv->n_pend);
    mv->n_pend = 0;
}

/* A result: what it changed, then its answer. */
static void result(onk_serve *s, const onk_cmd_result *r)
{
    const onk_cmd *c = &r->cmd;
    if (s->started && c->kind == ONK_CMD_SET && c->task < s->prog->n_tasks &&
        c->modifier < s->prog->tasks[c->task].n_modifiers && c->n_values >= 1 && c->n_values <= ONK_CMD_VALUES) {
        onk_modval *mv = modval(s, c->task, c->modifier);
        if (r->status == ONK_CMDR_DONE) {
            put_values(mv, c->values, c->n_values);
            mv->n_pend = 0;
        } else if (r->status == ONK_CMDR_DEFERRED) {
            for (uint32_t j = 0; j < c->n_values; j++) mv->pend[j] = c->values[j];
            mv->n_pend = c->n_values;
        }
    }
    if (c->kind == ONK_CMD_RESUME && r->status == ONK_CMDR_DONE && !s->replaying) {
        int pausing = 0; /* a command asked for since (a pause, a step?) */
        for (uint32_t i = 0; i < s->n_pend; i++)
            pausing |= s->pend[i].kind == ONK_PEND_CMD && s->pend[i].cmd_id > c->id;
        if (!pausing) {
            atomic_store(&s->tap.keep_latest, 0);
            onk_tap_wake(&s->tap);
        }
    }
    if (s->started && c->kind == ONK_CMD_ON && r->status == ONK_CMDR_DONE && c->task < s->prog->n_tasks)
        for (uint32_t m = 0; m < s->prog->tasks[c->task].n_modifiers; m++) apply_pending(modval(s, c->task, m));
    for (uint32_t i = 0; i < s->n_pend; i++) {
        onk_pend *pd = &s->pend[i];
        if (pd->kind != ONK_PEND_CMD || pd->cmd_id != c->id) continue;
        json_t *res = onk_json_result(s, r, pd->target);
        if (r->status == ONK_CMDR_DONE || r->status == ONK_CMDR_DEFERRED) {
            onk_rpc_reply(s, pd->conn, pd->gen, pd->id, res);
        } else {
            char why[ONK_WHY_MAX];
            memcpy(why, r->why, sizeof why);
            why[sizeof why - 1] = 0;
            onk_rpc_fail(s, pd->conn, pd->gen, pd->id, 0, ONK_RPC_REFUSED, res, "%s", why[0] ? why : "refused");
        }
        onk_rpc_pend_remove(s, pd);
        return;
    }
}

/* A job transition: the new step's object in its sinks, and the values
 * deferred for the tasks it turns on. */
static void transition(onk_serve *s, uint32_t k, int32_t from, int32_t to)
{
    const onk_program *p = s->prog;
    if (!s->started || k >= p->n_subsystems || to < 0 || (uint32_t)to >= p->subsystems[k].n_steps) return;
    const onk_subsystem *ss = &p->subsystems[k];
    const onk_step *st = &ss->steps[to];
    const onk_job *job = &ss->jobs[st->job];
    const onk_job *old = from >= 0 && (uint32_t)from < ss->n_steps ? &ss->jobs[ss->steps[from].job] : NULL;
    for (uint32_t i = 0; i < job->n_tasks; i++) {
        uint32_t t = job->tasks[i], j = 0, sink = 0;
        while (old && j < old->n_tasks && old->tasks[j] != t) j++;
        for (uint32_t x = 0; x < job->n_sinks; x++) sink |= job->sinks[x].task == t && st->object >= 0;
        if (!old || j == old->n_tasks || sink) /* turned on (again) */
            for (uint32_t m = 0; m < p->tasks[t].n_modifiers; m++) apply_pending(modval(s, t, m));
    }
    if (st->object < 0 || (uint32_t)st->object >= p->n_objects) return;
    const onk_object *ob = &p->objects[st->object];
    for (uint32_t x = 0; x < job->n_sinks; x++) {
        const onk_sink *sk = &job->sinks[x];
        if (sk->task < p->n_tasks && sk->modifier < p->tasks[sk->task].n_modifiers && ob->count)
            put_values(modval(s, sk->task, sk->modifier), ob->values, ob->count);
    }
}

/* A sample: to the reads waiting, and to each subscription due. */

void onk_rpc_pump(onk_serve *s, uint64_t now)
{
    const uint8_t *slot;
    while ((slot = onk_ring_peek(&s->tap.events))) {
        const onk_tapev *ev = (const onk_tapev *)slot;
        if (ev->kind == ONK_TAP_RESULT) result(s, &ev->r);
        else transition(s, ev->subsystem, ev->from, ev->to);
        onk_ring_pop(&s->tap.events);
    }
    /* at most 64 samples a turn: a simulation far faster than its clients
     * loses samples (counted) rather than take this thread's core */
    for (int k = 0; k < 64 && (slot = onk_ring_peek(&s->tap.samples)); k++) {
        onk_sub_sample(s, (const onk_sample *)slot);
        onk_ring_pop(&s->tap.samples);
    }
    int paused = onk_rt_paused(s->rt); /* a command waits for the next instant, as long as it takes */
    if (paused) onk_sub_paused(s);
    for (uint32_t i = 0; i < s->n_pend;) {
        onk_pend *pd = &s->pend[i];
        if (paused && pd->kind == ONK_PEND_CMD && pd->deadline_ns) pd->deadline_ns = now + ONK_SRV_TIMEOUT_NS;
        if (!pd->deadline_ns || now < pd->deadline_ns) {
            i++;
            continue;
        }
        onk_rpc_fail(s, pd->conn, pd->gen, pd->id, 0, ONK_RPC_ENDING, NULL,
              pd->kind == ONK_PEND_READ ? "no sample came within 5 s (the program is ending, or stopped)"
                                        : "no result came within 5 s (the program is ending, or stopped)");
        onk_rpc_pend_remove(s, pd);
    }
    s->now = now;
}

int onk_rpc_busy(const onk_serve *s) { return s->n_pend > 0 || s->n_subs > 0; }

void onk_rpc_forget(onk_serve *s, int conn)
{
    onk_sub_forget(s, conn);
    for (uint32_t i = 0; i < s->n_pend; i++)
        if (s->pend[i].conn == conn) s->pend[i].conn = -1; /* its result is still taken, and answers nobody */
}

void onk_rpc_ending(onk_serve *s)
{
    while (s->n_pend) {
        onk_pend *pd = &s->pend[0];
        onk_rpc_fail(s, pd->conn, pd->gen, pd->id, 0, ONK_RPC_ENDING, NULL, "the program is ending");
        onk_rpc_pend_remove(s, pd);
    }
}
