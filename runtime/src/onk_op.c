/*
 * onk_op.c - the operator's commands inside the executive (onika.h,
 * OPERATOR): the bounded lock-free queues that onk_rt_command fills, their
 * application at tick boundaries (set, on, off, clear) and between instants
 * (pause, resume, step, stop), the checks that refuse a command that would
 * break the running job, what the control threads publish for status, and
 * the replay of recorded actions.
 *
 * A control thread never waits here: it takes what is queued, applies it,
 * hands the result to the observer, and goes on.  Nothing is allocated
 * after start-up (onk_op_prepare).
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_op.h"
#include "onk_say.h"
#include "onk_task.h"
#include "onk_util.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CMDQ_CAP 64u               /* commands queued per subsystem           */

typedef struct {
    onk_cmd cmd;
    uint64_t queued;               /* the subsystem's ticks (instants) then   */
} onk_op_slot;

static const char *const CMD_NAME[] = { "set", "on", "off", "clear", "pause", "resume", "step", "stop" };

int onk_op_prepare(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    if (!rt->sink.result && !rt->n_replay) return 0;
    if (onk_ring_init(&rt->gq, sizeof(onk_op_slot), CMDQ_CAP)) return -1;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        if (onk_ring_init(&rt->ss[s].cmdq, sizeof(onk_op_slot), CMDQ_CAP)) return -1;
        rt->ss[s].cmdq_ok = 1;
    }
    uint32_t n_mod_values = 0;
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        onk_task_rt *ts = &rt->tasks[t];
        ts->pend_n = calloc(ts->def->n_modifiers ? ts->def->n_modifiers : 1, sizeof *ts->pend_n);
        if (!ts->pend_n) return -1;
        for (uint32_t i = 0; i < ts->def->n_modifiers; i++) n_mod_values += ts->def->modifiers[i].count;
    }
    rt->mod_pending = calloc(n_mod_values ? n_mod_values : 1, sizeof *rt->mod_pending);
    if (!rt->mod_pending) return -1;
    /* replayed actions: the program's ones, then each subsystem's range */
    const onk_replay_item *it = rt->replay, *end = rt->replay + rt->n_replay;
    rt->grp = rt->grp_end = it;
    while (it < end && it->subsystem < 0) it++;
    rt->grp_end = it;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        rt->ss[s].rp = it;
        while (it < end && it->subsystem == (int32_t)s) it++;
        rt->ss[s].rp_end = it;
    }
    rt->ops = 1;
    return 0;
}

void onk_op_free(onk_rt *rt)
{
    free(rt->gq.slots);
    for (uint32_t s = 0; rt->ss && s < rt->prog->n_subsystems; s++) free(rt->ss[s].cmdq.slots);
    for (uint32_t t = 0; rt->tasks && t < rt->prog->n_tasks; t++) free(rt->tasks[t].pend_n);
    free(rt->mod_pending);
    free(rt->replay);
}

int onk_rt_replay(onk_rt *rt, const onk_replay_item *items, uint32_t n)
{
    free(rt->replay);
    rt->replay = NULL;
    rt->n_replay = 0;
    if (!n) return 0;
    rt->replay = malloc(n * sizeof *items);
    if (!rt->replay) return -1;
    memcpy(rt->replay, items, n * sizeof *items);
    rt->n_replay = n;
    return 0;
}

/* ---- results ---------------------------------------------------------------- */

/* The action in words, for the run log's metadata ("set pid.kp = 50"). */
static void describe(const onk_rt *rt, const onk_cmd *c, char *buf, size_t size)
{
    const onk_program *p = rt->prog;
    if (c->kind == ONK_CMD_SET) {
        const onk_task *tk = &p->tasks[c->task];
        int n = snprintf(buf, size, "set %s.%s =", tk->name, tk->modifiers[c->modifier].name);
        for (uint32_t i = 0; i < c->n_values && n > 0 && (size_t)n < size; i++)
            n += snprintf(buf + n, size - (size_t)n, "%s %.17g", i ? "," : "", c->values[i]);
    } else if (c->kind <= ONK_CMD_CLEAR) {
        snprintf(buf, size, "%s %s", CMD_NAME[c->kind], p->tasks[c->task].name);
    } else if (c->kind == ONK_CMD_STEP) {
        snprintf(buf, size, "step %llu", (unsigned long long)c->n);
    } else {
        snprintf(buf, size, "%s", CMD_NAME[c->kind]);
    }
}

/* To the observer, and (decided by a control thread) a note for the logs. */
static void deliver(onk_rt *rt, onk_cmd_result *r, int note)
{
    if (rt->sink.result) rt->sink.result(rt->sink.user, r);
    if (!note) return;
    char text[ONK_WHY_MAX + 64];
    describe(rt, &r->cmd, text, sizeof text);
    onk_note n = { .kind = ONK_NOTE_OPERATOR, .subsystem = r->subsystem < 0 ? 0 : (uint32_t)r->subsystem,
                   .tick = r->tick, .t_ns = r->t_ns, .from = -1, .to = -1, .text = text, .result = r };
    onk_notify(rt, &n);
}

static void refuse(onk_cmd_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void refuse(onk_cmd_result *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->why, sizeof r->why, fmt, ap);
    va_end(ap);
    r->status = ONK_CMDR_REFUSED;
}

/* ---- queueing (any thread) ---------------------------------------------------- */

/* (Here rather than in onk_exec.c, which calls this file.) */
void onk_rt_request_stop(onk_rt *rt, int code)
{
    int expected = 0;
    atomic_compare_exchange_strong(&rt->ext_stop, &expected, code);
    onk_request_stop(rt, code); /* the free run's threads */
    if (rt->sync_ok) sem_post(&rt->doorbell);
}

static int refuse_now(onk_rt *rt, const onk_cmd *cmd, int32_t s, const char *why)
{
    onk_cmd_result r;
    memset(&r, 0, sizeof r);
    r.cmd = *cmd;
    r.subsystem = s;
    r.status = ONK_CMDR_REFUSED;
    r.tick = r.queued_tick = s >= 0 ? atomic_load_explicit(&rt->ss[s].pub_tick, memory_order_relaxed)
                                    : atomic_load_explicit(&rt->steps, memory_order_relaxed);
    r.state = cmd->kind <= ONK_CMD_CLEAR
        ? (onk_task_state)atomic_load_explicit(&rt->tasks[cmd->task].pub.state, memory_order_relaxed) : 0;
    snprintf(r.why, sizeof r.why, "%s", why);
    deliver(rt, &r, 0);
    return 1;
}

static int push(ring *q, const onk_cmd *cmd, uint64_t queued)
{
    uint64_t pos;
    onk_op_slot *sl = (onk_op_slot *)onk_ring_claim(q, &pos);
    if (!sl) return -1;
    sl->cmd = *cmd;
    sl->queued = queued;
    onk_ring_publish(q, pos);
    return 0;
}

int onk_rt_command(onk_rt *rt, const onk_cmd *cmd)
{
    const onk_program *p = rt->prog;
    if (!rt->ops) return refuse_now(rt, cmd, -1, "the program takes no commands (it was started without --serve)");
    if ((unsigned)cmd->kind > ONK_CMD_STOP) return refuse_now(rt, cmd, -1, "unknown command");
    if (cmd->kind <= ONK_CMD_CLEAR) {
        if (cmd->task >= p->n_tasks) return refuse_now(rt, cmd, -1, "no such task");
        uint32_t s = p->tasks[cmd->task].subsystem;
        if (cmd->kind == ONK_CMD_SET && (cmd->modifier >= p->tasks[cmd->task].n_modifiers ||
                                         cmd->n_values < 1 || cmd->n_values > ONK_CMD_VALUES))
            return refuse_now(rt, cmd, (int32_t)s, "no such modifier, or no values");
        if (atomic_load_explicit(&rt->ss[s].pub_done, memory_order_relaxed))
            return refuse_now(rt, cmd, (int32_t)s, "its subsystem has completed its steps: its tasks are off");
        return push(&rt->ss[s].cmdq, cmd, atomic_load_explicit(&rt->ss[s].pub_tick, memory_order_relaxed));
    }
    if (rt->cfg.realtime && cmd->kind != ONK_CMD_STOP)
        return refuse_now(rt, cmd, -1, "pause, resume and step need the simulated clock (a real robot cannot be "
                                       "paused): this program runs with --realtime");
    if (rt->cfg.realtime) { /* STOP: no thread of this clock waits between instants */
        onk_cmd_result r;
        memset(&r, 0, sizeof r);
        r.cmd = *cmd;
        r.subsystem = -1;
        r.tick = r.queued_tick = atomic_load_explicit(&rt->steps, memory_order_relaxed);
        for (uint32_t s = 0; s < p->n_subsystems; s++) { /* the latest tick of any subsystem */
            uint64_t ts = atomic_load_explicit(&rt->ss[s].pub_tick, memory_order_relaxed) * p->subsystems[s].tick_ns;
            if (ts > r.t_ns) r.t_ns = ts;
        }
        r.status = ONK_CMDR_DONE;
        deliver(rt, &r, 1);
        fprintf(rt->err, "onika: stopped by the operator at t=%.6f s\n", onk_ns_to_s(r.t_ns));
        atomic_store(&rt->op_stopped, 1);
        onk_rt_request_stop(rt, ONK_EXIT_SIGTERM);
        return 1;
    }
    if (push(&rt->gq, cmd, atomic_load_explicit(&rt->steps, memory_order_relaxed))) return -1;
    atomic_fetch_add_explicit(&rt->gq_pushed, 1, memory_order_release);
    return 0;
}

int onk_rt_check_set(const onk_rt *rt, uint32_t task, uint32_t modifier, const double *values, uint32_t n,
                     char *why)
{
    const onk_program *p = rt->prog;
    if (task >= p->n_tasks || modifier >= p->tasks[task].n_modifiers) {
        snprintf(why, ONK_WHY_MAX, "no such task or modifier");
        return -1;
    }
    const onk_task *tk = &p->tasks[task];
    const onk_modifier *md = &tk->modifiers[modifier];
    if (md->kind == ONK_MOD_STRING || md->kind == ONK_MOD_PATH) {
        snprintf(why, ONK_WHY_MAX, "a %s: it is given at start-up only (--set)",
                 md->kind == ONK_MOD_PATH ? "path" : "string");
        return -1;
    }
    if (n < 1 || n > md->count || n > ONK_CMD_VALUES || (md->len_var < 0 && n != 1 && n != md->count)) {
        snprintf(why, ONK_WHY_MAX, "it takes %s%u value(s) (or 1 for all), got %u",
                 md->len_var >= 0 ? "at most " : "", md->count, n);
        return -1;
    }
    for (uint32_t i = 0; i < n; i++) {
        double v = values[i];
        if (!isfinite(v)) {
            snprintf(why, ONK_WHY_MAX, "%g is not a finite number", v);
            return -1;
        }
        if ((md->kind == ONK_MOD_INT || md->kind == ONK_MOD_BOOL) && v != floor(v)) {
            snprintf(why, ONK_WHY_MAX, "it takes integers, got %.17g", v);
            return -1;
        }
        if (md->kind == ONK_MOD_BOOL && v != 0 && v != 1) {
            snprintf(why, ONK_WHY_MAX, "it is a bool (0, 1, true or false), got %.17g", v);
            return -1;
        }
        if (!(v >= md->min && v <= md->max)) {
            snprintf(why, ONK_WHY_MAX, "value %.17g is out of its range [%g, %g]", v, md->min, md->max);
            return -1;
        }
    }
    return 0;
}

/* ---- task commands (the subsystem's thread, start of its tick) ----------------- */

static onk_task_state state_of(const onk_ss_rt *ss, const onk_task_rt *u)
{
    if (u->def->subsystem == ss->index) return u->state;
    return (onk_task_state)atomic_load_explicit(&u->pub.state, memory_order_relaxed); /* another thread's */
}

/* Would turning ts off break the running job?  The reason, or 0. */
static int off_breaks(onk_rt *rt, onk_ss_rt *ss, onk_task_rt *ts, onk_cmd_result *r)
{
    const onk_program *p = rt->prog;
    uint32_t t = onk_task_index(rt, ts);
    const onk_job *j = onk_cur_job(ss);
    if (ts->def->critical) {
        refuse(r, "task %s is critical: it holds the robot during reconfigurations, so it stays on", ts->def->name);
        return 1;
    }
    for (uint32_t k = 0; k <= j->n_post_terms; k++) { /* post, then a compound condition's terms */
        const onk_postcond *pc = k < j->n_post_terms ? &j->post_terms[k] : &j->post;
        if (pc->writer != (int32_t)t) continue;
        refuse(r, "task %s writes %s, the post-condition of job %s: the job could never end", ts->def->name,
               p->vars[pc->var].name, j->name);
        return 1;
    }
    for (uint32_t i = 0; i < ts->def->n_ports; i++) {
        onk_dir d = ts->def->ports[i].dir;
        if (d != ONK_OUT_VAR && d != ONK_OUT_BOTH) continue;
        uint32_t v = ts->def->ports[i].var;
        for (uint32_t u = 0; u < p->n_tasks; u++) {
            if (u == t) continue;
            const onk_task *tu = &p->tasks[u];
            for (uint32_t k = 0; k < tu->n_ports; k++) {
                if (tu->ports[k].var != v || (tu->ports[k].dir != ONK_IN_VAR && tu->ports[k].dir != ONK_IN_BOTH))
                    continue;
                if (state_of(ss, &rt->tasks[u]) != ONK_TS_ON) continue;
                refuse(r, "task %s reads %s, which %s writes: it would go on with a stale value", tu->name,
                       p->vars[v].name, ts->def->name);
                return 1;
            }
        }
    }
    return 0;
}

static void wake_if_aperiodic(onk_task_rt *ts)
{
    if (ts->state == ONK_TS_ON && ts->def->divisor == 0) ts->pending = 1;
}

static void apply_set(onk_rt *rt, onk_task_rt *ts, const onk_cmd *c, onk_cmd_result *r)
{
    const onk_modifier *md = &ts->def->modifiers[c->modifier];
    uint32_t m = c->modifier, len = ts->mod_len[m], n = c->n_values;
    if (md->kind == ONK_MOD_STRING || md->kind == ONK_MOD_PATH) {
        refuse(r, "%s.%s is a string: it is given at start-up only (--set)", ts->def->name, md->name);
        return;
    }
    if (n != 1 && n != len) {
        refuse(r, "%s.%s has %u elements: give 1 value (for all) or %u, not %u", ts->def->name, md->name, len, len,
               n);
        return;
    }
    double *slot = (double *)ts->mod_ptr[m];
    double *dst = slot;
    if (ts->state == ONK_TS_ON && !md->live) {
        dst = rt->mod_pending + (slot - rt->mod_values);
        if (!ts->pend_n[m]) ts->n_pend++;
        ts->pend_n[m] = n;
        r->status = ONK_CMDR_DEFERRED;
    } else {
        ts->mod_given[m] = n;
        if (ts->pend_n[m]) { /* a value kept for the next On is overtaken */
            ts->pend_n[m] = 0;
            ts->n_pend--;
        }
    }
    for (uint32_t e = 0; e < md->count; e++)
        dst[e] = c->values[n == 1 ? 0 : (e < n ? e : n - 1)];
}

static void apply_task(onk_rt *rt, onk_ss_rt *ss, const onk_cmd *c, onk_cmd_result *r)
{
    onk_task_rt *ts = &rt->tasks[c->task];
    const char *name = ts->def->name;
    if (ss->step >= ss->def->n_steps) {
        refuse(r, "subsystem %s has completed its steps", ss->def->name);
        return;
    }
    const onk_job *j = onk_cur_job(ss);
    switch (c->kind) {
    case ONK_CMD_SET:
        apply_set(rt, ts, c, r);
        break;
    case ONK_CMD_OFF:
        if (ts->state != ONK_TS_ON) {
            refuse(r, "task %s is not on (it is %s)", name, onk_task_state_name(ts->state));
            break;
        }
        if (off_breaks(rt, ss, ts, r)) break;
        onk_task_off(rt, ts);
        break;
    case ONK_CMD_ON:
        if (!onk_task_in_job(j, c->task)) {
            refuse(r, "task %s is not part of job %s, which runs now", name, j->name);
            break;
        }
        if (ts->state == ONK_TS_ERROR) {
            refuse(r, "task %s is in error: clear it first", name);
            break;
        }
        if (ts->state == ONK_TS_ON) break; /* already: done */
        onk_task_on(rt, ts);
        wake_if_aperiodic(ts);
        break;
    case ONK_CMD_CLEAR:
        if (ts->state != ONK_TS_ERROR) {
            refuse(r, "task %s is not in error (it is %s)", name, onk_task_state_name(ts->state));
            break;
        }
        if (!onk_task_clear(rt, ts)) {
            r->status = ONK_CMDR_FAILED;
            snprintf(r->why, sizeof r->why, "Clear did not pass: %.200s", ts->ctx.errmsg);
            break;
        }
        if (ss->need[c->task]) {
            onk_task_on(rt, ts);
            wake_if_aperiodic(ts);
        }
        break;
    default:
        refuse(r, "not a task command");
    }
}

static void apply_one(onk_rt *rt, onk_ss_rt *ss, const onk_cmd *c, uint64_t queued)
{
    onk_cmd_result r;
    memset(&r, 0, sizeof r);
    r.cmd = *c;
    r.subsystem = (int32_t)ss->index;
    r.tick = ss->tick;
    r.t_ns = ss->tick * ss->def->tick_ns;
    r.queued_tick = queued;
    r.status = ONK_CMDR_DONE;
    apply_task(rt, ss, c, &r);
    r.state = rt->tasks[c->task].state;
    deliver(rt, &r, 1);
}

void onk_op_tick(onk_rt *rt, onk_ss_rt *ss)
{
    while (ss->rp < ss->rp_end && ss->rp->tick <= ss->tick) {
        if (ss->rp->tick == ss->tick) apply_one(rt, ss, &ss->rp->cmd, ss->tick);
        ss->rp++;
    }
    const uint8_t *rec;
    while ((rec = onk_ring_peek(&ss->cmdq))) {
        onk_op_slot sl;
        memcpy(&sl, rec, sizeof sl);
        onk_ring_pop(&ss->cmdq);
        apply_one(rt, ss, &sl.cmd, sl.queued);
    }
}

void onk_op_publish(onk_rt *rt, onk_ss_rt *ss)
{
    (void)rt;
    atomic_store_explicit(&ss->pub_tick, ss->tick, memory_order_relaxed);
    atomic_store_explicit(&ss->pub_done, ss->done, memory_order_relaxed);
    atomic_store_explicit(&ss->pub_waiting, ss->waiting, memory_order_relaxed);
    if (ss->tick % 16 == 0 || ss->done) /* the tasks' counts: status needs no more */
        for (uint32_t i = 0; i < ss->n_order; i++)
            atomic_store_explicit(&ss->order[i]->pub.cycles, ss->order[i]->cycles, memory_order_relaxed);
    if (rt->cfg.realtime) {
        atomic_store_explicit(&ss->pub_lat_n, ss->lat_n, memory_order_relaxed);
        atomic_store_explicit(&ss->pub_lat_sum, ss->lat_sum_ns, memory_order_relaxed);
        atomic_store_explicit(&ss->pub_lat_max, ss->lat_max_ns, memory_order_relaxed);
        atomic_store_explicit(&ss->pub_overruns, ss->overruns, memory_order_relaxed);
    }
}

/* ---- the program's commands (the calling thread, between instants) ------------ */

static void apply_program(onk_rt *rt, const onk_cmd *c, uint64_t queued)
{
    uint64_t cycle = atomic_load_explicit(&rt->steps, memory_order_relaxed);
    onk_cmd_result r;
    memset(&r, 0, sizeof r);
    r.cmd = *c;
    r.subsystem = -1;
    r.tick = cycle;
    r.t_ns = rt->now_ns;
    r.queued_tick = queued;
    r.status = ONK_CMDR_DONE;
    switch (c->kind) {
    case ONK_CMD_PAUSE:
        atomic_store(&rt->paused, 1);
        break;
    case ONK_CMD_RESUME:
        atomic_store(&rt->paused, 0);
        rt->step_left = 0;
        break;
    case ONK_CMD_STEP:
        if (!atomic_load(&rt->paused)) {
            refuse(&r, "the program is not paused: pause it first");
            break;
        }
        if (rt->stepping) {
            refuse(&r, "a step is under way");
            break;
        }
        rt->step_left = c->n ? c->n : 1;
        rt->stepping = 1;
        rt->step_res = r;
        return; /* its result after the last instant */
    case ONK_CMD_STOP:
        onk_out_sync(rt);
        fprintf(rt->err, "onika: stopped by the operator at t=%.6f s\n", onk_ns_to_s(rt->now_ns));
        atomic_store(&rt->op_stopped, 1);
        onk_rt_request_stop(rt, ONK_EXIT_SIGTERM);
        break;
    default:
        refuse(&r, "not a program command");
    }
    deliver(rt, &r, 1);
}

static void take_program_commands(onk_rt *rt)
{
    uint64_t cycle = atomic_load_explicit(&rt->steps, memory_order_relaxed);
    while (rt->grp < rt->grp_end && rt->grp->tick <= cycle) {
        if (rt->grp->tick == cycle) apply_program(rt, &rt->grp->cmd, cycle);
        rt->grp++;
    }
    while (rt->gq_taken != atomic_load_explicit(&rt->gq_pushed, memory_order_acquire)) {
        const uint8_t *rec = onk_ring_peek(&rt->gq);
        if (!rec) break; /* counted before it is visible: next time */
        onk_op_slot sl;
        memcpy(&sl, rec, sizeof sl);
        onk_ring_pop(&rt->gq);
        rt->gq_taken++;
        apply_program(rt, &sl.cmd, sl.queued);
    }
}

int onk_op_wants_main(onk_rt *rt)
{
    if (!rt->ops) return 0;
    if (atomic_load(&rt->paused) || rt->stepping) return 1;
    if (rt->gq_taken != atomic_load_explicit(&rt->gq_pushed, memory_order_acquire)) return 1;
    return rt->grp < rt->grp_end && rt->grp->tick <= atomic_load_explicit(&rt->steps, memory_order_relaxed);
}

/* Paused, every control thread idle: the table as the last instant left
 * it, to the observer. */
static void tell_paused(onk_rt *rt)
{
    if (!rt->sink.paused) return;
    const onk_program *p = rt->prog;
    uint64_t cycle = atomic_load_explicit(&rt->steps, memory_order_relaxed), t_ns = 0;
    int32_t *steps = rt->ss[0].row_steps;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        steps[s] = atomic_load_explicit(&ss->shown_step, memory_order_relaxed);
        if (ss->tick && (ss->tick - 1) * ss->def->tick_ns > t_ns) t_ns = (ss->tick - 1) * ss->def->tick_ns;
    }
    onk_row row = { .t_ns = t_ns, .cycle = cycle ? cycle - 1 : 0, .table = rt->global, .step = steps };
    rt->sink.paused(rt->sink.user, &row);
}

int onk_op_between(onk_rt *rt)
{
    if (!rt->ops) return ONK_RUNNING;
    if (rt->stepping && rt->step_left == 0) { /* a step's instants have run */
        rt->stepping = 0;
        rt->step_res.tick = atomic_load_explicit(&rt->steps, memory_order_relaxed);
        rt->step_res.t_ns = rt->now_ns;
        deliver(rt, &rt->step_res, 1);
    }
    take_program_commands(rt);
    if (atomic_load(&rt->paused) && rt->step_left == 0) { /* status shows the exact counts while paused */
        for (uint32_t t = 0; t < rt->prog->n_tasks; t++)
            atomic_store_explicit(&rt->tasks[t].pub.cycles, rt->tasks[t].cycles, memory_order_relaxed);
        if (atomic_load_explicit(&rt->steps, memory_order_relaxed)) tell_paused(rt);
    }
    while (atomic_load(&rt->paused) && rt->step_left == 0) {
        if (atomic_load(&onk_signal_received) || atomic_load_explicit(&rt->ext_stop, memory_order_relaxed))
            return ONK_STOPPED;
        onk_out_sync(rt);
        struct timespec ms = { 0, 1000000 };
        nanosleep(&ms, NULL); /* paused by the operator: this thread may wait */
        take_program_commands(rt);
    }
    if (atomic_load(&onk_signal_received) || atomic_load_explicit(&rt->ext_stop, memory_order_relaxed))
        return ONK_STOPPED;
    if (rt->step_left) rt->step_left--;
    return ONK_RUNNING;
}

/* ---- status (any thread) ------------------------------------------------------- */

void onk_rt_task_status(const onk_rt *rt, uint32_t task, onk_task_status *st)
{
    const onk_task_rt *ts = &rt->tasks[task];
    st->state = (onk_task_state)atomic_load_explicit(&ts->pub.state, memory_order_relaxed);
    st->cycles = atomic_load_explicit(&ts->pub.cycles, memory_order_relaxed);
    st->period_ns = onk_period_ns(rt, ts);
    st->timed = atomic_load_explicit(&ts->pub.timed, memory_order_relaxed);
    st->last_ns = atomic_load_explicit(&ts->pub.last_ns, memory_order_relaxed);
    st->max_ns = atomic_load_explicit(&ts->pub.max_ns, memory_order_relaxed);
    st->sum_ns = atomic_load_explicit(&ts->pub.sum_ns, memory_order_relaxed);
    st->overruns = atomic_load_explicit(&ts->pub.overruns, memory_order_relaxed);
}

void onk_rt_ss_status(const onk_rt *rt, uint32_t subsystem, onk_ss_status *st)
{
    const onk_ss_rt *ss = &rt->ss[subsystem];
    st->tick = atomic_load_explicit(&ss->pub_tick, memory_order_relaxed);
    st->step = atomic_load_explicit(&ss->shown_step, memory_order_relaxed);
    st->done = atomic_load_explicit(&ss->pub_done, memory_order_relaxed);
    if (st->done) st->step = (int32_t)ss->def->n_steps;
    st->waiting = atomic_load_explicit(&ss->pub_waiting, memory_order_relaxed);
    st->lat_n = atomic_load_explicit(&ss->pub_lat_n, memory_order_relaxed);
    uint64_t sum = atomic_load_explicit(&ss->pub_lat_sum, memory_order_relaxed);
    st->lat_mean_ns = st->lat_n ? sum / st->lat_n : 0;
    st->lat_max_ns = atomic_load_explicit(&ss->pub_lat_max, memory_order_relaxed);
    st->overruns = atomic_load_explicit(&ss->pub_overruns, memory_order_relaxed);
    /* p99 from the histogram (1 us bins), each bin read whole */
    st->lat_p99_ns = 0;
    if (rt->cfg.realtime && ss->hist) {
        uint64_t n = 0, cum = 0;
        for (uint32_t b = 0; b <= ONK_HIST_BINS; b++) n += __atomic_load_n(&ss->hist[b], __ATOMIC_RELAXED);
        for (uint32_t b = 0; b <= ONK_HIST_BINS && n; b++) {
            cum += __atomic_load_n(&ss->hist[b], __ATOMIC_RELAXED);
            if (cum * 100 >= n * 99) {
                st->lat_p99_ns = (uint64_t)(b + 1) * 1000u;
                break;
            }
        }
    }
}

uint64_t onk_rt_cycle(const onk_rt *rt) { return atomic_load_explicit(&rt->steps, memory_order_relaxed); }
int onk_rt_paused(const onk_rt *rt) { return atomic_load(&rt->paused); }
int onk_rt_operator_stopped(const onk_rt *rt) { return atomic_load(&rt->op_stopped); }
