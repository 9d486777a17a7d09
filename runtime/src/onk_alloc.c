/*
 * onk_alloc.c - start-up allocation (onika.h, STATE VARIABLE TABLE: the
 * global and local tables and their copy lists; JOBS, STEPS,
 * RECONFIGURATION: the plans of dynamic switches; STEP API: onk_rt_new and
 * onk_rt_free).  Everything the tick path touches is allocated here, once.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_op.h"
#include "onk_set.h"
#include "onk_task.h"
#include "onk_validate.h"

#include <errno.h>
#include <math.h>
#include <sys/stat.h>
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
            uint32_t v = tk->ports[i].var;
            /* a var input another subsystem writes: from `prev` (simulated
             * clock).  Consts are read at creation, under life_lock, as their
             * producer wrote them under it. */
            uint8_t *base = l == ONK_L_CYC_IN && rt->prev && rt->var_wss[v] >= 0 &&
                                    (uint32_t)rt->var_wss[v] != tk->subsystem ? rt->prev : rt->global;
            ts->copies[n].g = base + p->vars[v].offset;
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
    c->rt = rt;
    uint64_t tick_ns = p->subsystems[tk->subsystem].tick_ns;
    c->dt_s = onk_ns_to_s(tick_ns * (tk->divisor ? tk->divisor : 1));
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
        for (onk_task_rt **t = fb; t < fe; t++) mark[onk_task_index(rt, *t)] |= 1;
        for (onk_task_rt **t = tb; t < te; t++) mark[onk_task_index(rt, *t)] |= 2;
        if (object)
            for (uint32_t i = 0; i < d->jobs[to].n_sinks; i++) mark[d->jobs[to].sinks[i].task] |= 4;
#define PUSH(ts) do { if (plan_push(ss, &n, &cap, (ts))) rc = -1; } while (0)
        pl->off = n;
        for (onk_task_rt **t = fe; t-- > fb;) {
            uint8_t m = mark[onk_task_index(rt, *t)];
            if (!(m & 2) || (m & 4)) PUSH(*t);
        }
        pl->n_off = n - pl->off;
        pl->on = n;
        for (onk_task_rt **t = tb; t < te; t++) {
            uint8_t m = mark[onk_task_index(rt, *t)];
            if (!(m & 1) || (m & 4)) PUSH(*t);
        }
        pl->n_on = n - pl->on;
        pl->clr = n;
        for (onk_task_rt **t = fb; t < fe; t++)
            if (!(mark[onk_task_index(rt, *t)] & 2)) PUSH(*t);
        pl->n_clr = n - pl->clr;
        pl->set = n;
        for (onk_task_rt **t = tb; t < te; t++)
            if (!(mark[onk_task_index(rt, *t)] & 1)) PUSH(*t);
        pl->n_set = n - pl->set;
        pl->ap = n;
        for (onk_task_rt **t = tb; t < te; t++)
            if ((*t)->def->divisor == 0) PUSH(*t);
        pl->n_ap = n - pl->ap;
#undef PUSH
        for (onk_task_rt **t = fb; t < fe; t++) mark[onk_task_index(rt, *t)] = 0;
        for (onk_task_rt **t = tb; t < te; t++) mark[onk_task_index(rt, *t)] = 0;
        if (object)
            for (uint32_t i = 0; i < d->jobs[to].n_sinks; i++) mark[d->jobs[to].sinks[i].task] = 0;
        hash[h] = (int32_t)ss->n_plans;
        ss->step_plan[k] = (int32_t)ss->n_plans++;
    }
    free(hash);
    free(mark);
    return rc;
}

/* Which subsystem writes each variable, the spans read across subsystems
 * and, under the simulated clock with several subsystems, the table of the
 * previous instant they are read from (onika.h, THREADS). */
static int alloc_crossing(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    rt->var_wss = malloc((p->n_vars ? p->n_vars : 1) * sizeof *rt->var_wss);
    rt->elem_names = calloc(p->n_vars ? p->n_vars : 1, sizeof *rt->elem_names);
    rt->row_buf = calloc(p->table_size ? p->table_size : 8, 1);
    if (!rt->var_wss || !rt->elem_names || !rt->row_buf) return -1;
    for (uint32_t v = 0; v < p->n_vars; v++) rt->var_wss[v] = -1;
    for (uint32_t t = 0; t < p->n_tasks; t++)
        for (uint32_t i = 0; i < p->tasks[t].n_ports; i++) {
            onk_dir d = p->tasks[t].ports[i].dir;
            if (d == ONK_OUT_CONST || d == ONK_OUT_VAR || d == ONK_OUT_BOTH)
                rt->var_wss[p->tasks[t].ports[i].var] = (int32_t)p->tasks[t].subsystem;
        }
    if (rt->cfg.realtime || p->n_subsystems < 2) return 0;
    uint8_t *read_across = calloc(p->n_vars ? p->n_vars : 1, 1);
    if (!read_across) return -1;
    uint32_t n = 0;
    for (uint32_t t = 0; t < p->n_tasks; t++)
        for (uint32_t i = 0; i < p->tasks[t].n_ports; i++) {
            uint32_t v = p->tasks[t].ports[i].var;
            if (rt->var_wss[v] >= 0 && (uint32_t)rt->var_wss[v] != p->tasks[t].subsystem && !read_across[v]) {
                read_across[v] = 1;
                n++;
            }
        }
    for (uint32_t s = 0; s < p->n_subsystems; s++) /* post-conditions may read across too */
        for (uint32_t j = 0; j < p->subsystems[s].n_jobs; j++) {
            const onk_job *job = &p->subsystems[s].jobs[j];
            for (uint32_t k = 0; k <= job->n_post_terms; k++) {
                int32_t v = k < job->n_post_terms ? job->post_terms[k].var : job->post.var;
                if (v >= 0 && rt->var_wss[v] >= 0 && (uint32_t)rt->var_wss[v] != s && !read_across[v]) {
                    read_across[v] = 1;
                    n++;
                }
            }
        }
    rt->prev = calloc(p->table_size ? p->table_size : 8, 1);
    rt->cross = calloc(n ? n : 1, sizeof *rt->cross);
    if (!rt->prev || !rt->cross) {
        free(read_across);
        return -1;
    }
    for (uint32_t v = 0; v < p->n_vars; v++)
        if (read_across[v])
            rt->cross[rt->n_cross++] = (onk_span){ p->vars[v].offset,
                                                   p->vars[v].capacity * onk_type_size(p->vars[v].type) };
    free(read_across);
    return 0;
}


/* --render DIR: the folder, made with its parents (a module's render
 * thread writes the frames there); the request modules get. */
static int make_render_dir(onk_rt *rt, FILE *err)
{
    char path[1024];
    if (strlen(rt->cfg.render_dir) >= sizeof path) {
        fprintf(err, "onika: --render %s: the folder's name is too long\n", rt->cfg.render_dir);
        return -1;
    }
    snprintf(path, sizeof path, "%s", rt->cfg.render_dir);
    for (char *c = path + 1;; c++) {
        int end = *c == 0;
        if (*c == '/' || end) {
            *c = 0;
            struct stat st;
            if (mkdir(path, 0777) != 0 && errno != EEXIST) {
                fprintf(err, "onika: --render %s: cannot make the folder %s: %s\n", rt->cfg.render_dir, path,
                        strerror(errno));
                return -1;
            }
            if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
                fprintf(err, "onika: --render %s: %s is not a folder\n", rt->cfg.render_dir, path);
                return -1;
            }
            if (end) break;
            *c = '/';
        }
    }
    rt->render = (onk_render_req){ rt->cfg.render_dir, rt->cfg.render_rate > 0 ? rt->cfg.render_rate : 30.0,
                                   rt->cfg.render_at_transitions, 640, 480 };
    return 0;
}

/* The run log's row buffers of subsystem ss and the spans its tasks write
 * (kept before a switch, see onk_job.c). */
static int alloc_rows(onk_rt *rt, onk_ss_rt *ss)
{
    const onk_program *p = rt->prog;
    ss->pre = calloc(p->table_size ? p->table_size : 8, 1);
    ss->row_buf = calloc(p->table_size ? p->table_size : 8, 1);
    ss->row_steps = calloc(p->n_subsystems, sizeof *ss->row_steps);
    onk_span *own = calloc(p->n_vars ? p->n_vars : 1, sizeof *own);
    ss->own = own;
    if (!ss->pre || !ss->row_buf || !ss->row_steps || !own) return -1;
    for (uint32_t v = 0; v < p->n_vars; v++)
        if (rt->var_wss[v] == (int32_t)ss->index)
            own[ss->n_own++] = (onk_span){ p->vars[v].offset, p->vars[v].capacity * onk_type_size(p->vars[v].type) };
    return 0;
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
    if (pthread_mutex_init(&rt->life_lock, NULL) != 0 ||
        pthread_mutex_init(&rt->sync, NULL) != 0 || pthread_cond_init(&rt->main_cv, NULL) != 0 ||
        pthread_mutex_init(&rt->out_lock, NULL) != 0 || sem_init(&rt->doorbell, 0, 0) != 0) {
        fprintf(err, "onika: cannot create the runtime's locks\n");
        pthread_mutex_destroy(&rt->lock);
        free(rt);
        return NULL;
    }
    rt->sync_ok = 1;
    atomic_init(&rt->stop, ONK_RUNNING);
    atomic_init(&rt->ext_stop, 0);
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
    if (alloc_crossing(rt))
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
        if (alloc_rows(rt, ss)) goto oom;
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
                if (ss->need[onk_task_index(rt, ss->order[i])]) {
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
    if (rt->cfg.render_dir && make_render_dir(rt, err)) {
        *code = ONK_EXIT_STARTUP;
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
    onk_op_free(rt);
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
            free(ts->log_steps);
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
            free((void *)rt->ss[s].own);
            free(rt->ss[s].pre);
            free(rt->ss[s].row_buf);
            free(rt->ss[s].row_steps);
            if (rt->ss[s].go_ok)
                pthread_cond_destroy(&rt->ss[s].go);
        }
    if (rt->elem_names)
        for (uint32_t v = 0; v < rt->prog->n_vars; v++) free(rt->elem_names[v]);
    free(rt->elem_names);
    free(rt->prev);
    free(rt->var_wss);
    free(rt->cross);
    free(rt->row_buf);
    free(rt->global);
    free(rt->var_count);
    free(rt->tasks);
    free(rt->ss);
    free(rt->mod_values);
    if (rt->lock_ok)
        pthread_mutex_destroy(&rt->lock);
    if (rt->sync_ok) {
        pthread_mutex_destroy(&rt->life_lock);
        pthread_mutex_destroy(&rt->sync);
        pthread_mutex_destroy(&rt->out_lock);
        pthread_cond_destroy(&rt->main_cv);
        sem_destroy(&rt->doorbell);
    }
    free(rt);
}
