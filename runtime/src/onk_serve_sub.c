/*
 * onk_serve_sub.c - the operator's telemetry (onika.h, OPERATOR: "telemetry
 * is the observer's row"; docs/operator-protocol.md, `read`, `subscribe`,
 * `unsubscribe`): on the server's thread, each sample from the tap to the
 * reads waiting for one and to each subscription due at its own rate, the
 * tap asked for rows at the fastest subscription's period, and the samples
 * each subscription lost counted.
 */
#include "onk_serve_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- reading ---------------------------------------------------------------- */

static json_t *sample_json(const onk_serve *s, const onk_sample *sm, const uint32_t *vars, uint32_t n)
{
    uint64_t t = sm->t_ns == ONK_SAMPLE_START ? 0 : sm->t_ns;
    return json_pack("{s:o, s:I, s:o}", "time", onk_json_real(onk_json_secs(t)), "cycle", (json_int_t)sm->cycle,
                     "values", onk_json_values(s, sm->table, vars, n));
}

/* Paused (simulated clock): the row of the last instant that ran, when the
 * tap kept it, else NULL. */
static const onk_sample *paused_row(onk_serve *s)
{
    if (s->realtime || !onk_rt_paused(s->rt)) return NULL;
    const onk_sample *l = onk_tap_latest(&s->tap);
    uint64_t ran = onk_rt_cycle(s->rt);
    if (!l) return NULL;
    return (l->t_ns == ONK_SAMPLE_START ? ran == 0 : l->cycle + 1 == ran) ? l : NULL;
}

void onk_sub_paused(onk_serve *s)
{
    const onk_sample *l = NULL;
    for (uint32_t i = 0; i < s->n_pend;) {
        onk_pend *pd = &s->pend[i];
        if (pd->kind != ONK_PEND_READ || (!l && !(l = paused_row(s)))) {
            if (pd->kind == ONK_PEND_READ) return;
            i++;
            continue;
        }
        onk_rpc_reply(s, pd->conn, pd->gen, pd->id, sample_json(s, l, pd->vars, pd->n_vars));
        onk_rpc_pend_remove(s, pd);
    }
}

void onk_sub_read(const onk_req *q)
{
    onk_serve *s = q->s;
    uint32_t n, *vars = onk_rpc_vars_param(q, &n);
    if (!vars) return;
    const onk_sample *latest = paused_row(s); /* else the next row */
    if (latest || !q->id) {
        if (latest) onk_rpc_reply(s, q->ci, q->gen, q->id, sample_json(s, latest, vars, n));
        free(vars);
        return;
    }
    onk_pend *pd = onk_rpc_pend_add(s, q); /* the next row */
    if (!pd) {
        free(vars);
        ONK_FAIL(q, ONK_RPC_FULL, NULL, "too many requests awaiting an answer: try again");
        return;
    }
    pd->kind = ONK_PEND_READ;
    pd->vars = vars;
    pd->n_vars = n;
    pd->deadline_ns = q->s->now + ONK_SRV_TIMEOUT_NS;
    atomic_store(&s->tap.want_one, 1);
    onk_tap_wake(&s->tap);
}

/* The tap's period: the fastest subscription's (0: none). */
static void tap_period(onk_serve *s)
{
    uint64_t p = 0;
    for (uint32_t i = 0; i < s->n_subs; i++)
        if (!p || s->subs[i].period_ns < p) p = s->subs[i].period_ns;
    atomic_store(&s->tap.period_ns, p);
    atomic_store(&s->tap.next_due, 0); /* the next row */
    onk_tap_wake(&s->tap);
}

void onk_sub_subscribe(const onk_req *q)
{
    onk_serve *s = q->s;
    json_t *jr = json_object_get(q->params, "rate");
    if (jr && (!json_is_number(jr) || !(json_number_value(jr) > 0) || !isfinite(json_number_value(jr)))) {
        ONK_FAIL(q, ONK_RPC_PARAMS, NULL, "'rate' must be a number of samples a second, more than 0");
        return;
    }
    if (s->n_subs == ONK_SRV_SUBS) {
        ONK_FAIL(q, ONK_RPC_FULL, NULL, "%d subscriptions already: unsubscribe one first", ONK_SRV_SUBS);
        return;
    }
    uint32_t n, *vars = onk_rpc_vars_param(q, &n);
    if (!vars) return;
    double max = 0, rate = jr ? json_number_value(jr) : 10;
    for (uint32_t k = 0; k < s->prog->n_subsystems; k++) {
        double r = 1e9 / (double)s->prog->subsystems[k].tick_ns;
        if (r > max) max = r;
    }
    int lowered = rate > max;
    if (lowered) rate = max;
    onk_sub *sb = &s->subs[s->n_subs++];
    memset(sb, 0, sizeof *sb);
    sb->id = s->next_sub++;
    sb->conn = q->ci;
    sb->gen = q->gen;
    sb->vars = vars;
    sb->n_vars = n;
    sb->period_ns = (uint64_t)llround(1e9 / rate);
    if (!sb->period_ns) sb->period_ns = 1;
    sb->ring_drops_seen = atomic_load(&s->tap.rows_dropped);
    tap_period(s);
    json_t *r = json_pack("{s:I, s:o}", "subscription", (json_int_t)sb->id, "rate", onk_json_real(rate));
    if (lowered) {
        json_object_set_new(r, "lowered", json_true());
        json_object_set_new(r, "requested", onk_json_real(json_number_value(jr)));
    }
    onk_rpc_reply(s, q->ci, q->gen, q->id, r);
}

static void sub_remove(onk_serve *s, uint32_t i)
{
    free(s->subs[i].vars);
    s->subs[i] = s->subs[--s->n_subs];
}

void onk_sub_unsubscribe(const onk_req *q)
{
    onk_serve *s = q->s;
    json_t *j = json_object_get(q->params, "subscription");
    for (uint32_t i = 0; json_is_integer(j) && i < s->n_subs; i++) {
        onk_sub *sb = &s->subs[i];
        if (sb->conn != q->ci || sb->gen != q->gen || (json_int_t)sb->id != json_integer_value(j)) continue;
        json_t *r = json_pack("{s:I, s:I, s:I}", "subscription", (json_int_t)sb->id, "samples",
                              (json_int_t)sb->samples, "dropped", (json_int_t)sb->dropped);
        sub_remove(s, i);
        tap_period(s);
        onk_rpc_reply(s, q->ci, q->gen, q->id, r);
        return;
    }
    json_t *ids = json_array();
    for (uint32_t i = 0; i < s->n_subs; i++)
        if (s->subs[i].conn == q->ci && s->subs[i].gen == q->gen)
            json_array_append_new(ids, json_integer(s->subs[i].id));
    ONK_FAIL(q, ONK_RPC_PARAMS, onk_rpc_valid(ids), "'subscription' must be the number of one of your subscriptions");
}

void onk_sub_sample(onk_serve *s, const onk_sample *sm)
{
    for (uint32_t i = 0; i < s->n_pend;) {
        onk_pend *pd = &s->pend[i];
        if (pd->kind != ONK_PEND_READ) {
            i++;
            continue;
        }
        onk_rpc_reply(s, pd->conn, pd->gen, pd->id, sample_json(s, sm, pd->vars, pd->n_vars));
        onk_rpc_pend_remove(s, pd);
    }
    uint64_t ring = atomic_load(&s->tap.rows_dropped);
    for (uint32_t i = 0; i < s->n_subs; i++) {
        onk_sub *sb = &s->subs[i];
        if (sm->t_ns < sb->next_ns) continue;
        if (ring != sb->ring_drops_seen && sb->samples && sm->t_ns >= sb->next_ns + sb->period_ns)
            sb->dropped += (sm->t_ns - sb->next_ns) / sb->period_ns; /* the rows the full ring lost it */
        sb->ring_drops_seen = ring;
        uint64_t next = sb->next_ns + sb->period_ns; /* on its grid, from its first sample */
        sb->next_ns = sb->samples && next > sm->t_ns ? next : sm->t_ns + sb->period_ns;
        const onk_conn *c = &s->conns[sb->conn];
        if (c->out_len - c->out_head >= ONK_SRV_OUT_SAMPLES) { /* it would be dropped: not even written */
            sb->dropped++;
            s->samples_dropped++;
            continue;
        }
        json_t *pr = sample_json(s, sm, sb->vars, sb->n_vars);
        json_object_set_new(pr, "subscription", json_integer(sb->id));
        json_object_set_new(pr, "dropped", json_integer((json_int_t)sb->dropped));
        json_t *msg = json_pack("{s:s, s:s, s:o}", "jsonrpc", "2.0", "method", "sample", "params", pr);
        int r = msg ? onk_rpc_send(s, sb->conn, sb->gen, msg, 1) : -3;
        json_decref(msg);
        if (r == 0) {
            sb->samples++;
            s->samples_sent++;
        } else if (r == -1) {
            sb->dropped++;
            s->samples_dropped++;
        }
    }
}

void onk_sub_forget(onk_serve *s, int conn)
{
    int had = 0;
    for (uint32_t i = 0; i < s->n_subs;) {
        if (s->subs[i].conn == conn) {
            sub_remove(s, i);
            had = 1;
        } else {
            i++;
        }
    }
    if (had) tap_period(s);
}
