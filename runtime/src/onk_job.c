/*
 * onk_job.c - job control of one subsystem (onika.h, JOBS, STEPS,
 * RECONFIGURATION and SCHEDULING): its tick (the cycle pass over the ON
 * tasks, aperiodic wake-ups, the job's on_error policy, the post-condition
 * and the timeout), and the switch to the next step in both modes.
 */
#include "onk_job.h"
#include "onk_op.h"
#include "onk_say.h"
#include "onk_task.h"

#include <string.h>


/* need[] for the current step's job (none when done): only the marks of
 * the job it last held are cleared, unless anything else was set. */
void onk_compute_need(onk_rt *rt, onk_ss_rt *ss)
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
    const onk_job *j = onk_cur_job(ss);
    for (uint32_t i = 0; i < j->n_tasks; i++)
        ss->need[j->tasks[i]] = 1;
    ss->need_job = (int32_t)ss->def->steps[ss->step].job;
}

/* Is task t a sink of the current step's object? */
static int is_sink(const onk_ss_rt *ss, uint32_t t)
{
    const onk_step *st = &ss->def->steps[ss->step];
    if (st->object < 0) return 0;
    const onk_job *j = onk_cur_job(ss);
    for (uint32_t k = 0; k < j->n_sinks; k++)
        if (j->sinks[k].task == t) return 1;
    return 0;
}

/* Write the step's object into its sinks (1 value fills every element).
 * Returns 0, or -1 with a message in why[] if a created task's symbolic
 * length disagrees (tasks not created yet are checked at creation). */
int onk_deliver_object(onk_rt *rt, onk_ss_rt *ss, char *why, size_t why_size)
{
    const onk_step *st = &ss->def->steps[ss->step];
    if (st->object < 0) return 0;
    const onk_object *ob = &rt->prog->objects[st->object];
    const onk_job *j = onk_cur_job(ss);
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
        if (ts->state != ONK_TS_NOT_CREATED && !onk_mod_len_ok(ts, m)) {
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
void onk_start_job_tasks(onk_rt *rt, onk_ss_rt *ss)
{
    if (ss->step >= ss->def->n_steps) return;
    uint32_t j = ss->def->steps[ss->step].job, first = ss->job_first[j], n = ss->job_first[j + 1] - first, on = 0;
    for (onk_task_rt **tp = ss->job_tasks + first, **end = tp + n; tp < end; tp++) {
        onk_task_rt *ts = *tp;
        ts->cycled_in_job = 0;
        onk_task_on(rt, ts);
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
        if (ss->need[onk_task_index(rt, ts)] && ts->state == ONK_TS_NOT_CREATED)
            if (onk_task_create(rt, onk_task_index(rt, ts)))
                return -1;
    }
    return 0;
}

/* The current job starts at tick `start`: its timeout in ns, once. */
void onk_job_begins(onk_ss_rt *ss, uint64_t start)
{
    ss->job_start_tick = start;
    if (ss->step >= ss->def->n_steps) return;
    ss->timeout_ns = ss->job_timeout_ns[ss->def->steps[ss->step].job];
}

static int job_failed(onk_rt *rt, onk_ss_rt *ss, const char *why)
{
    onk_ss_say(rt->err, ss, "job %s failed: %s\n", onk_cur_job(ss)->name, why);
    return ONK_EXIT_ERROR;
}

/* Static mode, first tick of a new job: Off+Kill what is not needed
 * (reverse init order), deliver the object, Init and On the new tasks. */
static int static_reconfigure(onk_rt *rt, onk_ss_rt *ss)
{
    onk_compute_need(rt, ss);
    FOR_REVERSE_ORDER(rt, ts, ss) {
        uint32_t t = onk_task_index(rt, ts);
        if (!ss->need[t]) {
            onk_task_off(rt, ts);
            onk_task_kill(rt, ts);
        } else if (is_sink(ss, t)) {
            onk_task_off(rt, ts);
        }
    }
    char why[ONK_LINE_MAX];
    if (onk_deliver_object(rt, ss, why, sizeof why))
        return job_failed(rt, ss, why);
    if (create_needed(rt, ss)) {
        for (uint32_t t = 0; t < rt->prog->n_tasks; t++)
            if (ss->need[t] && rt->tasks[t].state == ONK_TS_NOT_CREATED) {
                snprintf(why, sizeof why, "task %s: init failed: %s", rt->tasks[t].def->name,
                         rt->tasks[t].ctx.errmsg);
                return job_failed(rt, ss, why);
            }
    }
    onk_start_job_tasks(rt, ss);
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
/* A job begins: its post-condition's writers have not cycled in it yet. */
static void post_writers_reset(onk_rt *rt, const onk_job *j)
{
    if (j->post.writer >= 0) rt->tasks[j->post.writer].cycled_in_job = 0;
    for (uint32_t i = 0; i < j->n_post_terms; i++)
        if (j->post_terms[i].writer >= 0) rt->tasks[j->post_terms[i].writer].cycled_in_job = 0;
}

static int planned_switch(onk_rt *rt, onk_ss_rt *ss, const onk_plan *pl)
{
    onk_task_rt *const *pt = ss->plan_tasks;
    for (uint32_t i = 0; i < pl->n_off; i++)
        onk_task_off(rt, pt[pl->off + i]);
    for (uint32_t i = 0; i < pl->n_clr; i++)
        ss->need[onk_task_index(rt, pt[pl->clr + i])] = 0;
    for (uint32_t i = 0; i < pl->n_set; i++)
        ss->need[onk_task_index(rt, pt[pl->set + i])] = 1;
    ss->need_job = (int32_t)pl->to;
    if (pl->object) {
        char why[ONK_LINE_MAX];
        if (onk_deliver_object(rt, ss, why, sizeof why))
            return job_failed(rt, ss, why);
    }
    const onk_job *j = &ss->def->jobs[pl->to];
    post_writers_reset(rt, j);
    uint32_t on = 0;
    for (uint32_t i = 0; i < pl->n_on; i++) {
        onk_task_rt *ts = pt[pl->on + i];
        ts->cycled_in_job = 0;
        onk_task_on(rt, ts);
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
    onk_compute_need(rt, ss);
    /* only tasks that are ON can be switched off: the ON list, reversed */
    if (ss->on_dirty) rebuild_on(ss);
    int object = ss->def->steps[ss->step].object >= 0;
    for (uint32_t i = ss->n_on; i-- > 0;) {
        onk_task_rt *ts = ss->on[i];
        uint32_t t = onk_task_index(rt, ts);
        if (!ss->need[t] || (object && is_sink(ss, t)))
            onk_task_off(rt, ts);
    }
    char why[ONK_LINE_MAX];
    if (onk_deliver_object(rt, ss, why, sizeof why))
        return job_failed(rt, ss, why);
    onk_start_job_tasks(rt, ss);
    return ONK_RUNNING;
}

/* The current job's post-condition holds at the end of this tick. */
static int advance(onk_rt *rt, onk_ss_rt *ss)
{
    int32_t from = (int32_t)ss->step;
    ss->step++;
    if (ss->step >= ss->def->n_steps) {
        onk_record_transition(rt, ss, from, (int32_t)ss->step);
        FOR_REVERSE_ORDER(rt, ts, ss)
            onk_task_off(rt, ts);
        onk_compute_need(rt, ss);
        ss->done = 1;
        return ONK_RUNNING;
    }
    onk_record_transition(rt, ss, from, (int32_t)ss->step);
    onk_job_begins(ss, ss->tick + 1);
    if (rt->cfg.mode == ONK_MODE_DYNAMIC)
        return dynamic_switch(rt, ss);
    ss->reconfig_pending = 1;
    atomic_fetch_add(&rt->reconfiguring, 1);
    return ONK_RUNNING;
}

static inline int postcond_now(onk_rt *rt, const onk_ss_rt *ss, const onk_postcond *pc)
{
    if (pc->var < 0) return 0;
    if (pc->writer >= 0 && !rt->tasks[pc->writer].cycled_in_job) return 0; /* not this job's value yet */
    const onk_var *v = &rt->prog->vars[pc->var];
    if (v->type == ONK_BOOL && pc->op == ONK_OP_TRUE && !rt->table_shared) /* "until: flag", one thread */
        return rt->global[v->offset + pc->elem] != 0;
    const uint8_t *base = onk_read_base(rt, ss->index, (uint32_t)pc->var);
    onk_table_lock(rt);
    double x = onk_elem_as_double(v->type, base + v->offset, pc->elem);
    onk_table_unlock(rt);
    return onk_postcond_holds(pc, x);
}

/* A job's post-condition: `post`, or its compound program, judged only
 * when every term's writer has cycled in the job (so that `not done` is not
 * read from the previous job's flag). */
static int job_done(onk_rt *rt, const onk_ss_rt *ss, const onk_job *job)
{
    if (!job->n_post_ops) return postcond_now(rt, ss, &job->post);
    for (uint32_t i = 0; i < job->n_post_terms; i++) {
        const onk_postcond *pc = &job->post_terms[i];
        if (pc->var < 0 || (pc->writer >= 0 && !rt->tasks[pc->writer].cycled_in_job)) return 0;
    }
    uint8_t stack[ONK_POST_MAX_OPS];
    uint32_t top = 0;
    for (uint32_t i = 0; i < job->n_post_ops && i < ONK_POST_MAX_OPS; i++) {
        const onk_post_op *op = &job->post_ops[i];
        switch (op->kind) {
        case ONK_POST_TERM: stack[top++] = (uint8_t)postcond_now(rt, ss, &job->post_terms[op->term]); break;
        case ONK_POST_NOT: stack[top - 1] = !stack[top - 1]; break;
        case ONK_POST_AND: top--; stack[top - 1] = stack[top - 1] && stack[top]; break;
        case ONK_POST_OR: top--; stack[top - 1] = stack[top - 1] || stack[top]; break;
        }
    }
    return top == 1 && stack[0];   /* onk_validate checked the program's shape */
}

/* A job of ss ends in this tick: keep the values its tasks wrote, for the
 * run log's row of this tick, before the switch changes them (an Off may
 * write its outputs: joint_traj clears its done flag). */
static void keep_row_values(onk_rt *rt, onk_ss_rt *ss)
{
    if (!rt->sink.row || !ss->pre) return;
    onk_table_lock(rt);
    for (uint32_t i = 0; i < ss->n_own; i++)
        memcpy(ss->pre + ss->own[i].offset, rt->global + ss->own[i].offset, ss->own[i].bytes);
    onk_table_unlock(rt);
    ss->pre_valid = 1;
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
int onk_ss_tick(onk_rt *rt, onk_ss_rt *ss)
{
    int rc = ONK_RUNNING;
    atomic_store_explicit(&ss->shown_step, (int32_t)ss->step, memory_order_relaxed);
    if (ss->reconfig_pending) {
        ss->reconfig_pending = 0;
        ss->in_reconfig = 1;
        rc = static_reconfigure(rt, ss);
        if (rc != ONK_RUNNING) goto out;
    }
    /* The operator's commands, at this tick boundary (the job as it now is). */
    if (rt->ops && onk_op_tick_due(ss)) onk_op_tick(rt, ss);
    const onk_job *job = onk_cur_job(ss);

    /* Job control, policy CLEAR: try to clear suspended tasks (none in
     * ERROR: nothing to do). */
    if (job->on_error == ONK_ON_ERROR_CLEAR && ss->n_err) {
        FOR_INIT_ORDER(rt, ts, ss) {
            if (ss->need[onk_task_index(rt, ts)] && ts->state == ONK_TS_ERROR && onk_task_clear(rt, ts)) {
                onk_task_on(rt, ts);
                if (ts->state == ONK_TS_ON && ts->def->divisor == 0)
                    ts->pending = 1;
            }
        }
    }

    /* A needed task still suspended under policy CLEAR: a hold tick.  The
     * job is incomplete (its outputs are stale), so, as in a
     * reconfiguration tick, only critical tasks cycle and they see the
     * reconfiguring flag (the robot interface holds the arm still). */
    if (job->on_error != ONK_ON_ERROR_FAIL && !ss->in_reconfig && ss->n_err) {
        FOR_INIT_ORDER(rt, ts, ss) {
            if (!ss->in_hold && ss->need[onk_task_index(rt, ts)] && ts->state == ONK_TS_ERROR) {
                ss->in_hold = 1;
                atomic_fetch_add(&rt->reconfiguring, 1);
            }
        }
    }
    /* Policy WAIT: the operator's reaction time is not the job's. */
    if (ss->in_hold && job->on_error == ONK_ON_ERROR_WAIT) ss->job_start_tick++;
    if (ss->waiting && !ss->n_err) ss->waiting = 0;

    /* Cycles: copy-in, Cycle, copy-out, in init order, over the tasks that
     * are ON (a task may leave ON during the pass, none can enter it). */
    if (ss->on_dirty) rebuild_on(ss);
    int only_critical = ss->in_reconfig || ss->in_hold;
    uint64_t tick = ss->tick;
    double time_s = onk_ss_time_s(ss);
    int shared = rt->table_shared;
    /* the operator's status: with the simulated clock, Cycles are timed one
     * tick in ONK_TIME_EVERY (real time times every one) */
    int timed = rt->sink.timing && !rt->cfg.realtime && tick % ONK_TIME_EVERY == 0;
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
        if (timed) onk_task_cycle_timed(rt, r, tick, time_s, shared);
        else onk_task_cycle(rt, r, tick, time_s, shared);
    }

    /* Aperiodic wake-ups on variable change (after all copy-outs). */
    for (uint32_t i = 0; i < ss->n_ev; i++) {
        onk_task_rt *ts = ss->ev[i];
        if (ts->state != ONK_TS_ON) continue;
        const onk_var *v = &rt->prog->vars[ts->def->event_var];
        const uint8_t *now = onk_read_base(rt, ss->index, (uint32_t)ts->def->event_var) + v->offset;
        onk_table_lock(rt);
        if (memcmp(ts->snapshot, now, ts->snapshot_bytes) != 0) {
            memcpy(ts->snapshot, now, ts->snapshot_bytes);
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
                char why[ONK_LINE_MAX];
                snprintf(why, sizeof why, "task %s: %s", ts->def->name, ts->ctx.errmsg);
                ss->report_any = 1; /* later tasks may still have theirs */
                rc = job_failed(rt, ss, why);
                goto out;
            }
            if (job->on_error == ONK_ON_ERROR_WAIT && ts->state == ONK_TS_ERROR) {
                ss->waiting = 1;
                onk_ss_say(rt->err, ss, "job %s waits for the operator (on_error: wait): task %s is suspended; "
                           "%s\n", job->name, ts->def->name, rt->sink.result
                           ? "clear it once the problem is fixed (onika ctl SOCKET clear TASK), or stop the program"
                           : "this program has no operator endpoint (start it with --serve): stop it with Ctrl-C");
            }
        }
    }

    /* Post-condition (not in a reconfiguration tick: the configuration is
     * incomplete), then timeout. */
    if (!ss->in_reconfig && !ss->in_hold && job_done(rt, ss, job)) {
        keep_row_values(rt, ss);
        rc = advance(rt, ss);
    } else if (job->timeout_s > 0) {
        uint64_t ran_ns = (ss->tick + 1 - ss->job_start_tick) * ss->def->tick_ns;
        if (ran_ns > ss->timeout_ns) {
            onk_ss_say(rt->err, ss, "job %s timed out after %.6f s (timeout %.6f s)\n", job->name,
                    onk_ns_to_s(ran_ns), job->timeout_s);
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
    if (rt->ops) onk_op_publish(rt, ss); /* for the operator's status */
    return rc;
}
