/*
 * onk_serve_reply.c - the operator's endpoint's replies and names (onika.h,
 * OPERATOR; docs/operator-protocol.md, "Requests and replies", "Names",
 * "Errors"): a message queued for a client (a sample dropped, never a
 * reply: a client that cannot take a reply is closed), results and
 * JSON-RPC errors, the task and variable names of a request resolved (the
 * valid ones listed when one is not), and the requests awaiting a result.
 */
#include "onk_serve_impl.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---- replies ---------------------------------------------------------------- */

int onk_rpc_send(onk_serve *s, int conn, uint32_t gen, json_t *msg, int sample)
{
    if (conn < 0 || conn >= ONK_SRV_CLIENTS) return -3;
    onk_conn *c = &s->conns[conn];
    if (c->fd < 0 || c->gen != gen || c->dead) return -3;
    size_t room;
    char *p = onk_conn_out_room(c, &room, sample);
    size_t n = json_dumpb(msg, p, room, JSON_COMPACT | JSON_REAL_PRECISION(15));
    if (n > room) { /* did not fit: make all of the buffer usable, and once more */
        onk_conn_compact(c);
        p = onk_conn_out_room(c, &room, sample);
        n = json_dumpb(msg, p, room, JSON_COMPACT | JSON_REAL_PRECISION(15));
    }
    if (n == 0) return -3; /* cannot be written (no memory) */
    if (n > room) {
        if (sample) return -1;
        c->dead = 1; /* a client that does not read its replies */
        return -2;
    }
    onk_conn_out_commit(c, n);
    return 0;
}

/* Reply to a request (id NULL: a notification, no reply); takes result. */
void onk_rpc_reply(onk_serve *s, int ci, uint32_t gen, json_t *id, json_t *result)
{
    if (id && result) {
        json_t *m = json_pack("{s:s, s:O, s:O}", "jsonrpc", "2.0", "id", id, "result", result);
        if (m) onk_rpc_send(s, ci, gen, m, 0);
        json_decref(m);
    }
    json_decref(result);
}

/* An error (id NULL: a notification, no reply, unless always); takes data. */
void onk_rpc_fail(onk_serve *s, int ci, uint32_t gen, json_t *id, int always, int code, json_t *data,
                  const char *fmt, ...)
{
    if (id || always) {
        char msg[1024];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
        json_t *e = json_pack("{s:i, s:o}", "code", code, "message", onk_json_str(msg));
        if (e && data) json_object_set(e, "data", data);
        json_t *m = e ? json_pack("{s:s, s:o, s:o}", "jsonrpc", "2.0", "id", id ? json_incref(id) : json_null(),
                                  "error", e)
                      : NULL;
        if (m) onk_rpc_send(s, ci, gen, m, 0);
        json_decref(m);
    }
    json_decref(data);
}

json_t *onk_rpc_valid(json_t *names) { return json_pack("{s:o}", "valid", names); }

/* ---- names ---------------------------------------------------------------- */

/* TASK or SUBSYSTEM/TASK (n bytes): its index, or -1 (answered). */
int onk_rpc_find_task(const onk_req *q, const char *name, size_t n)
{
    const onk_program *p = q->s->prog;
    const char *slash = memchr(name, '/', n);
    int found = -1, matches = 0;
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        const onk_task *tk = &p->tasks[t];
        const char *ss = p->subsystems[tk->subsystem].name, *tn = name;
        size_t tl = n;
        if (slash) {
            size_t sl = (size_t)(slash - name);
            if (strlen(ss) != sl || strncmp(ss, name, sl) != 0) continue;
            tn = slash + 1;
            tl = n - sl - 1;
        }
        if (strlen(tk->name) == tl && strncmp(tk->name, tn, tl) == 0) {
            found = (int)t;
            matches++;
        }
    }
    if (matches == 1) return found;
    if (matches > 1) {
        json_t *names = json_array();
        for (uint32_t t = 0; t < p->n_tasks; t++)
            if (strlen(p->tasks[t].name) == n && strncmp(p->tasks[t].name, name, n) == 0)
                json_array_append_new(names, json_sprintf("%s/%s", p->subsystems[p->tasks[t].subsystem].name,
                                                          p->tasks[t].name));
        ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(names),
                 "task '%.*s' is in several subsystems: name it SUBSYSTEM/TASK",
                 (int)n, name);
        return -1;
    }
    ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(onk_json_task_names(q->s)), "no task '%.*s'",
             (int)(n > 200 ? 200 : n), name);
    return -1;
}

/* params[key], a string naming a task: its index, or -1 (answered). */
int onk_rpc_task_param(const onk_req *q, const char *key)
{
    json_t *j = json_object_get(q->params, key);
    if (!json_is_string(j)) {
        ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(onk_json_task_names(q->s)), "'%s' must name a task", key);
        return -1;
    }
    return onk_rpc_find_task(q, json_string_value(j), json_string_length(j));
}

/* params.vars (a list of names, or one name): indices, *n; NULL (answered). */
uint32_t *onk_rpc_vars_param(const onk_req *q, uint32_t *n)
{
    json_t *j = json_object_get(q->params, "vars");
    json_t *one = json_is_string(j) ? json_pack("[O]", j) : NULL;
    json_t *list = one ? one : j;
    size_t k = json_is_array(list) ? json_array_size(list) : 0;
    if (!k) {
        ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(onk_json_var_names(q->s)),
                 "'vars' must be a list of state variables");
        json_decref(one);
        return NULL;
    }
    uint32_t *out = calloc(k, sizeof *out);
    for (size_t i = 0; out && i < k; i++) {
        json_t *e = json_array_get(list, i);
        const char *name = json_string_value(e);
        uint32_t v = 0;
        while (name && v < q->s->prog->n_vars && strcmp(q->s->prog->vars[v].name, name) != 0) v++;
        if (!name || v == q->s->prog->n_vars) {
            ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(onk_json_var_names(q->s)), "no state variable %s%.200s%s",
                     name ? "'" : "", name ? name : "(not a string)", name ? "'" : "");
            free(out);
            json_decref(one);
            return NULL;
        }
        out[i] = v;
    }
    json_decref(one);
    *n = (uint32_t)k;
    return out;
}

/* ---- requests awaiting a result ---------------------------------------------- */

onk_pend *onk_rpc_pend_add(onk_serve *s, const onk_req *q)
{
    if (s->n_pend == ONK_SRV_PENDING) return NULL;
    onk_pend *pd = &s->pend[s->n_pend++];
    memset(pd, 0, sizeof *pd);
    pd->conn = q->id ? q->ci : -1;
    pd->gen = q->gen;
    pd->id = q->id ? json_incref(q->id) : NULL;
    if (q->id) s->conns[q->ci].waiting++;
    return pd;
}

void onk_rpc_pend_remove(onk_serve *s, onk_pend *pd)
{
    if (pd->conn >= 0 && s->conns[pd->conn].fd >= 0 && s->conns[pd->conn].gen == pd->gen &&
        s->conns[pd->conn].waiting)
        s->conns[pd->conn].waiting--;
    json_decref(pd->id);
    free(pd->vars);
    *pd = s->pend[--s->n_pend]; /* the order of the others does not matter */
}
