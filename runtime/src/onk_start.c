/*
 * onk_start.c - start-up (onika.h, STEP API: onk_rt_start; START-UP
 * CHECKS: the creation of the tasks and the lengths checked right after
 * it), the inspection functions of the STEP API, and two MODULE SERVICES
 * (onk_render_request, onk_job_name).
 */
#include "onk_op.h"
#include "onk_exec.h"
#include "onk_job.h"
#include "onk_say.h"
#include "onk_task.h"
#include "onk_watchdog.h"

#include <string.h>

/* A start-up error of subsystem ss (before any transition is printed). */
static int startup_failed(onk_rt *rt, onk_ss_rt *ss, const char *why)
{
    onk_ss_say(rt->err, ss, "start-up failed: %s\n", why);
    return ONK_EXIT_STARTUP;
}

/* Length of symbolic length variable lv now, or -1 if it has no valid value
 * yet (its producer not created: checked when it is). */
static int64_t known_len(onk_rt *rt, int32_t lv, uint32_t cap)
{
    int64_t n = onk_len_value(rt, lv);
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
                char why[ONK_LINE_MAX];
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
            char why[ONK_LINE_MAX];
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
    if (onk_op_prepare(rt)) { /* the operator's queues, before any thread */
        fprintf(rt->err, "onika: out of memory for the operator's command queues\n");
        return ONK_EXIT_STARTUP;
    }
    onk_watchdog_start(rt); /* Init may hang too */
    int dynamic = rt->cfg.mode == ONK_MODE_DYNAMIC;
    /* What to create: static = first job's tasks; dynamic = union of jobs. */
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        ss->step = 0;
        onk_compute_need(rt, ss);
        if (dynamic) {
            for (uint32_t j = 0; j < ss->def->n_jobs; j++)
                for (uint32_t i = 0; i < ss->def->jobs[j].n_tasks; i++)
                    ss->need[ss->def->jobs[j].tasks[i]] = 1;
            ss->need_job = -2;
        }
        char why[ONK_LINE_MAX];
        if (!dynamic && onk_deliver_object(rt, ss, why, sizeof why)) /* static: Init sees the object */
            return startup_failed(rt, ss, why);
    }
    /* Creation in program init order across subsystems (consts may cross). */
    for (uint32_t i = 0; i < p->n_tasks; i++) {
        uint32_t t = p->init_order[i];
        onk_ss_rt *ss = &rt->ss[p->tasks[t].subsystem];
        if (ss->need[t] && onk_task_create(rt, t)) {
            char why[ONK_LINE_MAX];
            snprintf(why, sizeof why, "task %s: %s%s", p->tasks[t].name,
                     rt->tasks[t].init_failed ? "init failed: " : "cannot create: ", rt->tasks[t].ctx.errmsg);
            return startup_failed(rt, ss, why);
        }
    }
    int lrc = check_lengths(rt);
    if (lrc) return lrc;
    if (rt->prev) /* what the subsystems read of each other at the first instant */
        memcpy(rt->prev, rt->global, p->table_size);
    if (rt->sink.started && rt->sink.started(rt->sink.user, rt) != 0)
        return ONK_EXIT_STARTUP;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        onk_compute_need(rt, ss);
        char why[ONK_LINE_MAX];
        if (dynamic && onk_deliver_object(rt, ss, why, sizeof why))
            return startup_failed(rt, ss, why);
    }
    /* Every task of start-up was created before any thread started; the
     * threads stay idle until onk_rt_step or onk_rt_run.  No subsystem is
     * said to start before all of them can. */
    int rc = onk_exec_start_threads(rt);
    if (rc != ONK_RUNNING) return rc;
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        onk_ss_rt *ss = &rt->ss[s];
        onk_record_transition(rt, ss, -1, (int32_t)ss->step);
        onk_job_begins(ss, 0);
        onk_start_job_tasks(rt, ss);
    }
    return ONK_RUNNING;
}


void onk_rt_observe(onk_rt *rt, const onk_observer *obs)
{
    rt->sink = *obs;
}

/* ---- inspection (read-only, for tests and tools) -------------------------- */

onk_task_state onk_rt_task_state(const onk_rt *rt, uint32_t task) { return rt->tasks[task].state; }
const onk_ctx *onk_rt_task_ctx(const onk_rt *rt, uint32_t task) { return &rt->tasks[task].ctx; }
/* No lock: for single-threaded inspection between steps. */
const void *onk_rt_var(const onk_rt *rt, uint32_t var) { return rt->global + rt->prog->vars[var].offset; }
uint32_t onk_rt_var_count(const onk_rt *rt, uint32_t var) { return __atomic_load_n(&rt->var_count[var], __ATOMIC_RELAXED); }
uint64_t onk_rt_ticks(const onk_rt *rt, uint32_t subsystem) { return rt->ss[subsystem].tick; }
int32_t onk_rt_step_index(const onk_rt *rt, uint32_t subsystem) { return (int32_t)rt->ss[subsystem].step; }
uint64_t onk_rt_cycles(const onk_rt *rt, uint32_t task) { return rt->tasks[task].cycles; }
int onk_rt_reconfiguring(const onk_rt *rt) { return atomic_load(&rt->reconfiguring) != 0; }
uint64_t onk_rt_now_ns(const onk_rt *rt) { return rt->now_ns; }
const onk_program *onk_rt_program(const onk_rt *rt) { return rt->prog; }
const onk_config *onk_rt_config(const onk_rt *rt) { return &rt->cfg; }

const char *onk_rt_elem_name(const onk_rt *rt, uint32_t var, uint32_t e)
{
    int32_t lv = rt->prog->vars[var].len_var;
    if (lv < 0 || !rt->elem_names[lv] || e >= rt->prog->vars[var].capacity || !rt->elem_names[lv][e][0])
        return NULL;
    return rt->elem_names[lv][e];
}

int onk_rt_var_constant(const onk_rt *rt, uint32_t var)
{
    const onk_program *p = rt->prog;
    for (uint32_t t = 0; t < p->n_tasks; t++)
        for (uint32_t i = 0; i < p->tasks[t].n_ports; i++)
            if (p->tasks[t].ports[i].var == var &&
                (p->tasks[t].ports[i].dir == ONK_OUT_VAR || p->tasks[t].ports[i].dir == ONK_OUT_BOTH))
                return 0;
    return 1;
}

/* ---- module services: renders and the job's name ------------------------------ */

const onk_render_req *onk_render_request(const onk_ctx *ctx)
{
    return ctx->rt && ctx->rt->render.dir ? &ctx->rt->render : NULL;
}

const char *onk_job_name(const onk_ctx *ctx)
{
    if (!ctx->rt || !ctx->task) return "";
    const onk_ss_rt *ss = &ctx->rt->ss[ctx->task->subsystem];
    return ss->step < ss->def->n_steps ? onk_cur_job(ss)->name : "done";
}
