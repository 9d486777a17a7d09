/*
 * onk_task.c - the task life cycle (onika.h, TASK STATES AND ERRORS, and
 * the transfers of STATE VARIABLE TABLE): routine calls, copy lists, the
 * non-finite check before every copy-out, creation with its symbolic
 * lengths, On, Off, Kill, Error and Clear.  The cycle pass's own path is
 * inline in onk_task.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_task.h"
#include "onk_say.h"

#include <math.h>
#include <stdio.h>

/* ---- state variable transfers (STATE VARIABLE TABLE: the table of when) -- */

/* Copy list l of task ts in or out (copy_range). */
static inline void copy_in(onk_rt *rt, const onk_task_rt *ts, int l, int shared)
{
    const onk_copy *c = ts->copies + ts->list_start[l];
    onk_copy_range(rt, c, c + ts->list_len[l], 1, shared);
}

static inline void copy_out(onk_rt *rt, const onk_task_rt *ts, int l, int shared)
{
    const onk_copy *c = ts->copies + ts->list_start[l];
    onk_copy_range(rt, c, c + ts->list_len[l], 0, shared);
}

static void xfer(onk_rt *rt, onk_task_rt *ts, int l)
{
    if (l == ONK_L_INIT_IN || l == ONK_L_CYC_IN) copy_in(rt, ts, l, rt->table_shared);
    else copy_out(rt, ts, l, rt->table_shared);
}

/* Current value of the length variable lv in the global table. */
int64_t onk_len_value(onk_rt *rt, int32_t lv)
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
    return var->len_var < 0 ? var->count : onk_len_value(rt, var->len_var);
}

/* Values given to modifier slot m (1 = all elements) fit its length. */
int onk_mod_len_ok(const onk_task_rt *ts, uint32_t m)
{
    return ts->mod_given[m] <= 1 || ts->mod_given[m] == ts->mod_len[m];
}

/* ---- the life cycle (TASK STATES AND ERRORS) ----------------------------- */

static void set_time(onk_rt *rt, onk_task_rt *ts)
{
    onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
    ts->ctx.tick = ss->tick;
    ts->ctx.time_s = onk_ss_time_s(ss);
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
    atomic_store_explicit(&ts->pub.state, (int)st, memory_order_relaxed); /* for the operator */
}

/* The task entered ERROR: job control is told at the end of the tick. */
static void set_report(onk_rt *rt, onk_task_rt *ts)
{
    ts->report = 1;
    rt->ss[ts->def->subsystem].report_any = 1;
}

const char *const onk_routine_name[8] = { "?", "Init", "On", "Cycle", "Off", "Kill", "Error", "Clear" };

/* A task's period in ns (aperiodic: its subsystem's tick). */
uint64_t onk_period_ns(const onk_rt *rt, const onk_task_rt *ts)
{
    return rt->prog->subsystems[ts->def->subsystem].tick_ns * (ts->def->divisor ? ts->def->divisor : 1);
}

/* A timed Cycle, for the operator's status (relaxed stores: only this
 * thread writes them). */
static void publish_time(onk_task_rt *ts, uint64_t d)
{
    onk_task_pub *pb = &ts->pub;
    atomic_store_explicit(&pb->timed, atomic_load_explicit(&pb->timed, memory_order_relaxed) + 1, memory_order_relaxed);
    atomic_store_explicit(&pb->last_ns, d, memory_order_relaxed);
    atomic_store_explicit(&pb->sum_ns, atomic_load_explicit(&pb->sum_ns, memory_order_relaxed) + d,
                          memory_order_relaxed);
    if (d > atomic_load_explicit(&pb->max_ns, memory_order_relaxed))
        atomic_store_explicit(&pb->max_ns, d, memory_order_relaxed);
}

/* A Cycle in real time (or with the observer's timing): timed; in real
 * time an overrun is reported. */
static __attribute__((noinline)) int call_timed(onk_rt *rt, onk_task_rt *ts, onk_fn f)
{
    uint64_t t0 = onk_mono_ns();
    int rc = onk_call_marked(ts, ONK_R_CYCLE, f);
    uint64_t d = onk_mono_ns() - t0, per = onk_period_ns(rt, ts);
    publish_time(ts, d);
    if (!rt->cfg.realtime) return rc;
    if (d > ts->cycle_max_ns) ts->cycle_max_ns = d;
    if (d > per) atomic_store_explicit(&ts->pub.overruns, ts->overruns + 1, memory_order_relaxed);
    if (d > per && ts->overruns++ == 0)
        onk_ss_say(rt->err, &rt->ss[ts->def->subsystem],
               "task %s: overrun: its Cycle took %.3f ms, longer than its period %.3f ms (the count is "
               "printed at the end)\n", ts->def->name, (double)d / 1e6, (double)per / 1e6);
    return rc;
}

static __attribute__((noinline)) void trace_call(onk_rt *rt, const onk_task_rt *ts, int r)
{
    fprintf(rt->err, "onika: trace: task %s: %s\n", ts->def->name, onk_routine_name[r]);
}

static inline int call_fn(onk_rt *rt, onk_task_rt *ts, int r, onk_fn f)
{
    if (rt->cfg.trace && r != ONK_R_CYCLE) trace_call(rt, ts, r);
    if (!f) return r == ONK_R_ERROR ? ONK_ERR : ONK_OK;
    if (r == ONK_R_CYCLE && rt->cfg.realtime) return call_timed(rt, ts, f);
    return onk_call_marked(ts, r, f);
}

int onk_task_call(onk_rt *rt, onk_task_rt *ts, int r)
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
    int rec = onk_task_call(rt, ts, ONK_R_ERROR) == ONK_OK;
    onk_ss_say(rt->err, ss, "task %s: %s error: %s (%s)\n", ts->def->name, where, msg,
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


/* Quick test: does a float slot of copy list l hold a NaN or an infinity?
 * (run_nonfinite; nonfinite() then names the first one) */
static inline int any_nonfinite(const onk_task_rt *ts, int l)
{
    const onk_fchk *f = ts->fchk + ts->fchk_start[l];
    return onk_run_nonfinite(f, f + ts->fchk_n64[l], f + ts->fchk_n64[l] + ts->fchk_n32[l]);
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
        onk_ss_say(rt->err, &rt->ss[ts->def->subsystem], "task %s: still a %s after Error (task suspended)\n",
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
            onk_ss_say(rt->err, ss, "task %s: cannot create: %s\n", tk->name, ts->ctx.errmsg);
            return -1;
        }
        ts->port_len[i] = (uint32_t)n;
        __atomic_store_n(&rt->var_count[v], (uint32_t)n, __ATOMIC_RELAXED); /* the operator reads it */
    }
    for (uint32_t i = 0; i < tk->n_modifiers; i++) {
        const onk_modifier *md = &tk->modifiers[i];
        if (md->len_var >= 0 && own_out_const(tk, (uint32_t)md->len_var) >= 0) {
            /* sized by a length this task gives itself (the robot interface's
             * q0[NDOF]): its capacity during Init, the value Init writes after */
            ts->mod_len[i] = ts->mod_given[i] > 1 ? ts->mod_given[i] : md->count;
            continue;
        }
        if (md->len_var >= 0) {
            int64_t n = onk_len_value(rt, md->len_var);
            if (n < 1 || n > md->count) {
                snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "modifier %s has length %s=%lld, not in 1..%u",
                         md->name, rt->prog->vars[md->len_var].name, (long long)n, md->count);
                onk_ss_say(rt->err, ss, "task %s: cannot create: %s\n", tk->name, ts->ctx.errmsg);
                return -1;
            }
            ts->mod_len[i] = (uint32_t)n;
        }
        if (!onk_mod_len_ok(ts, i)) {
            snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "modifier %s was given %u values, but %s=%u",
                     md->name, ts->mod_given[i], rt->prog->vars[md->len_var].name, ts->mod_len[i]);
            onk_ss_say(rt->err, ss, "task %s: cannot create: %s\n", tk->name, ts->ctx.errmsg);
            return -1;
        }
    }
    set_copy_bytes(rt, ts);
    memset(ts->local, 0, ts->local_size);
    ts->ctx.state = NULL;
    set_time(rt, ts);
    xfer(rt, ts, ONK_L_INIT_IN);
    char bad[ONK_ERRMSG_MAX] = "";
    int init_rc = onk_task_call(rt, ts, ONK_R_INIT);
    if (init_rc == ONK_OK && any_nonfinite(ts, ONK_L_INIT_OUT) && nonfinite(rt, ts, ONK_L_INIT_OUT, bad, sizeof bad)) {
        snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s", bad);
        init_rc = ONK_ERR;
    }
    if (init_rc != ONK_OK) {
        ts->init_failed = 1;
        char msg[ONK_ERRMSG_MAX];
        snprintf(msg, sizeof msg, "%s", msg_of(&ts->ctx));
        onk_task_call(rt, ts, ONK_R_KILL);
        ts->ctx.state = NULL;
        onk_ss_say(rt->err, ss, "task %s: init failed: %s (killed, not created)\n", tk->name, msg);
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
            onk_task_call(rt, ts, ONK_R_KILL);
            ts->ctx.state = NULL;
            onk_ss_say(rt->err, ss, "task %s: init gave %s=%lld, but %s holds 1..%u elements (killed, not created)\n",
                    tk->name, lv->name, (long long)n, var->name, var->capacity);
            ts->init_failed = 1;
            snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "%s=%lld out of range 1..%u", lv->name,
                     (long long)n, var->capacity);
            return -1;
        }
        ts->port_len[i] = (uint32_t)n;
        __atomic_store_n(&rt->var_count[tk->ports[i].var], (uint32_t)n, __ATOMIC_RELAXED);
    }
    /* Modifiers sized by a length this task gives itself: that length now,
     * and a value list given with another length is refused. */
    for (uint32_t i = 0; i < tk->n_modifiers; i++) {
        const onk_modifier *md = &tk->modifiers[i];
        int32_t j = md->len_var >= 0 ? own_out_const(tk, (uint32_t)md->len_var) : -1;
        if (j < 0) continue;
        const onk_var *lv = &rt->prog->vars[md->len_var];
        int64_t n = (int64_t)onk_elem_as_double(lv->type, ts->ctx.port[j], 0);
        if (n < 1 || n > md->count || (ts->mod_given[i] > 1 && ts->mod_given[i] != n)) {
            onk_task_call(rt, ts, ONK_R_KILL);
            ts->ctx.state = NULL;
            onk_ss_say(rt->err, ss, "task %s: modifier %s was given %u values, but init gave %s=%lld (killed, not "
                       "created)\n", tk->name, md->name, ts->mod_given[i], lv->name, (long long)n);
            ts->init_failed = 1;
            snprintf(ts->ctx.errmsg, sizeof ts->ctx.errmsg, "modifier %s has %u values, %s=%lld", md->name,
                     ts->mod_given[i], lv->name, (long long)n);
            return -1;
        }
        ts->mod_len[i] = (uint32_t)n;
    }
    set_copy_bytes(rt, ts);
    xfer(rt, ts, ONK_L_INIT_OUT);
    set_state(rt, ts, ONK_TS_CREATED);
    return 0;
}

/* Init and Kill routines never run concurrently (MuJoCo's XML loader, for
 * one, keeps global state): subsystem threads may create and kill tasks at
 * the same time in static mode. */
int onk_task_create(onk_rt *rt, uint32_t t)
{
    pthread_mutex_lock(&rt->life_lock);
    int r = task_create_locked(rt, t);
    pthread_mutex_unlock(&rt->life_lock);
    return r;
}

/* The operator's SET values kept for this On (onk_op.c), now written. */
static void take_pending(onk_rt *rt, onk_task_rt *ts)
{
    for (uint32_t m = 0; m < ts->def->n_modifiers; m++) {
        if (!ts->pend_n[m]) continue;
        double *slot = (double *)ts->mod_ptr[m];
        memcpy(slot, rt->mod_pending + (slot - rt->mod_values), ts->def->modifiers[m].count * sizeof *slot);
        ts->mod_given[m] = ts->pend_n[m];
        ts->pend_n[m] = 0;
    }
    ts->n_pend = 0;
}

void onk_task_on(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state != ONK_TS_CREATED && ts->state != ONK_TS_OFF) return;
    if (ts->n_pend) take_pending(rt, ts);
    set_time(rt, ts);
    copy_in(rt, ts, ONK_L_CYC_IN, rt->table_shared);
    set_state(rt, ts, ONK_TS_ON);
    if (call_fn(rt, ts, ONK_R_ON, ts->def->module->on) != ONK_OK)
        task_error(rt, ts, "on");
    if (ts->state == ONK_TS_ON && ts->snapshot) {
        const onk_var *v = &rt->prog->vars[ts->def->event_var];
        onk_table_lock(rt);
        memcpy(ts->snapshot, onk_read_base(rt, ts->def->subsystem, (uint32_t)ts->def->event_var) + v->offset,
               ts->snapshot_bytes);
        onk_table_unlock(rt);
    }
}

void onk_task_off(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state != ONK_TS_ON) return;
    set_time(rt, ts);
    ts->pending = 0;
    if (call_fn(rt, ts, ONK_R_OFF, ts->def->module->off) == ONK_OK) {
        const onk_run *r = &ts->run;
        if (!onk_run_nonfinite(r->f64, r->f32, r->f_end)) {
            copy_out(rt, ts, ONK_L_CYC_OUT, rt->table_shared);
            set_state(rt, ts, ONK_TS_OFF);
        } else if (checked_out(rt, ts, "off")) { /* else: suspended (ERROR) */
            set_state(rt, ts, ONK_TS_OFF);
        }
    } else if (task_error(rt, ts, "off")) {
        set_state(rt, ts, ONK_TS_OFF);
    }
}

void onk_task_kill(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state == ONK_TS_NOT_CREATED) return;
    set_time(rt, ts);
    pthread_mutex_lock(&rt->life_lock);
    int krc = onk_task_call(rt, ts, ONK_R_KILL);
    pthread_mutex_unlock(&rt->life_lock);
    if (krc != ONK_OK) {
        onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
        onk_ss_say(rt->err, ss, "task %s: kill error: %s\n", ts->def->name, msg_of(&ts->ctx));
    }
    set_state(rt, ts, ONK_TS_NOT_CREATED);
    ts->pending = 0;
    ts->report = 0;
}

/* A sampled tick with the observer's timing (simulated clock): the same
 * as onk_task_cycle, with the Cycle timed for the operator's status. */
void onk_task_cycle_timed(onk_rt *rt, const onk_run *r, uint64_t tick, double time_s, int shared)
{
    onk_task_rt *ts = r->ts;
    ts->ctx.tick = tick;
    ts->ctx.time_s = time_s;
    onk_copy_range(rt, r->in, r->in_end, 1, shared);
    ts->cycles++;
    const onk_fn f = ts->def->module->cycle;
    int rc = f ? call_timed(rt, ts, f) : ONK_OK;
    if (rc == ONK_OK && !onk_run_nonfinite(r->f64, r->f32, r->f_end)) {
        onk_copy_range(rt, r->out, r->out_end, 0, shared);
        ts->cycled_in_job = 1;
    } else {
        onk_task_cycle_trouble(rt, ts, rc);
    }
}

/* After a Cycle that failed (rc) or left a non-finite output: Error, and
 * the checked copy-out if it recovered (Error may have put safe outputs;
 * non-finite ones never reach the table). */
void onk_task_cycle_trouble(onk_rt *rt, onk_task_rt *ts, int rc)
{
    if ((rc == ONK_OK || task_error(rt, ts, "cycle")) && checked_out(rt, ts, "cycle"))
        ts->cycled_in_job = 1;
}

/* Clear a task in ERROR; returns 1 if it went back to OFF. */
int onk_task_clear(onk_rt *rt, onk_task_rt *ts)
{
    if (ts->state != ONK_TS_ERROR) return 0;
    set_time(rt, ts);
    if (onk_task_call(rt, ts, ONK_R_CLEAR) != ONK_OK)
        return 0;
    set_state(rt, ts, ONK_TS_OFF);
    ts->report = 0;
    onk_ss_rt *ss = &rt->ss[ts->def->subsystem];
    onk_ss_say(rt->err, ss, "task %s: error cleared\n", ts->def->name);
    return 1;
}
