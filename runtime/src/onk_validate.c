/*
 * onk_validate.c - the constant tables checked again at start-up
 * (onika.h, START-UP CHECKS: "invalid tables"; the rules are those of the
 * TABLES section and of runtime/README.md, "What the generated C must
 * contain").  A table that breaks one stops the program with exit 4.
 */
#include "onk_validate.h"
#include "onk_util.h"

#include <string.h>


#define VFAIL(...) do { fprintf(err, "onika: invalid program table: " __VA_ARGS__); \
                        fputc('\n', err); return -1; } while (0)

static int valid_type(onk_type t) { return onk_type_size(t) != 0; }

/* A variable usable as a symbolic length: scalar integer, fixed count 1. */
static int is_len_var(const onk_program *p, int32_t v)
{
    if (v < 0 || (uint32_t)v >= p->n_vars) return 0;
    const onk_var *lv = &p->vars[v];
    return (lv->type == ONK_I32 || lv->type == ONK_I64 || lv->type == ONK_U32) && lv->len_var < 0 &&
           lv->count == 1;
}


static int validate_vars(const onk_program *p, FILE *err)
{
    for (uint32_t v = 0; v < p->n_vars; v++) {
        const onk_var *var = &p->vars[v];
        if (!var->name) VFAIL("variable %u has no name", v);
        if (!valid_type(var->type)) VFAIL("variable %s: bad type %d", var->name, (int)var->type);
        uint32_t es = onk_type_size(var->type);
        if (var->capacity < 1) VFAIL("variable %s: capacity 0", var->name);
        if (var->offset % es) VFAIL("variable %s: offset %u not aligned to %u", var->name, var->offset, es);
        if ((uint64_t)var->offset + (uint64_t)var->capacity * es > p->table_size)
            VFAIL("variable %s: bytes %u..%llu outside table of %u bytes", var->name, var->offset,
                  (unsigned long long)var->offset + (unsigned long long)var->capacity * es, p->table_size);
        if (var->len_var < 0) {
            if (var->count < 1 || var->count > var->capacity)
                VFAIL("variable %s: count %u not in 1..%u", var->name, var->count, var->capacity);
        } else {
            if (!is_len_var(p, var->len_var))
                VFAIL("variable %s: len_var %d is not a scalar integer variable", var->name, var->len_var);
        }
        for (uint32_t w = 0; w < v; w++)
            if (strcmp(p->vars[w].name, var->name) == 0) VFAIL("variable %s defined twice", var->name);
    }
    return 0;
}

static int validate_tasks(const onk_program *p, FILE *err)
{
    for (uint32_t t = 0; t < p->n_tasks; t++) {
        const onk_task *tk = &p->tasks[t];
        if (!tk->name) VFAIL("task %u has no name", t);
        if (!tk->module) VFAIL("task %s: no module", tk->name);
        if (tk->subsystem >= p->n_subsystems) VFAIL("task %s: subsystem %u out of range", tk->name, tk->subsystem);
        if (tk->n_ports && !tk->ports) VFAIL("task %s: ports missing", tk->name);
        for (uint32_t i = 0; i < tk->n_ports; i++) {
            if (tk->ports[i].var >= p->n_vars) VFAIL("task %s: port %u: variable out of range", tk->name, i);
            if ((unsigned)tk->ports[i].dir > ONK_OUT_BOTH) VFAIL("task %s: port %u: bad direction", tk->name, i);
        }
        if (tk->n_modifiers && !tk->modifiers) VFAIL("task %s: modifiers missing", tk->name);
        for (uint32_t i = 0; i < tk->n_modifiers; i++) {
            const onk_modifier *m = &tk->modifiers[i];
            if (!m->name) VFAIL("task %s: modifier %u has no name", tk->name, i);
            if (m->count < 1) VFAIL("task %s: modifier %s: count 0", tk->name, m->name);
            if ((unsigned)m->kind > ONK_MOD_PATH) VFAIL("task %s: modifier %s: bad kind", tk->name, m->name);
            if (m->kind == ONK_MOD_STRING || m->kind == ONK_MOD_PATH) {
                if (m->count != 1 || m->len_var >= 0) VFAIL("task %s: modifier %s: a string has count 1", tk->name, m->name);
                continue;
            }
            if (m->len_var >= 0 && !is_len_var(p, m->len_var))
                VFAIL("task %s: modifier %s: len_var %d is not a scalar integer variable", tk->name, m->name, m->len_var);
            if (!(m->min <= m->max)) VFAIL("task %s: modifier %s: min > max", tk->name, m->name);
            if (m->n_dflt > m->count || (m->len_var < 0 && m->n_dflt > 1 && m->n_dflt != m->count))
                VFAIL("task %s: modifier %s: %u defaults for %u elements", tk->name, m->name, m->n_dflt, m->count);
            for (uint32_t j = 0; m->dflt && j < (m->n_dflt ? m->n_dflt : m->count); j++)
                if (!(m->dflt[j] >= m->min && m->dflt[j] <= m->max))
                    VFAIL("task %s: modifier %s: default %g outside [%g, %g]", tk->name, m->name,
                          m->dflt[j], m->min, m->max);
        }
        if (tk->divisor == 0) {
            if ((unsigned)tk->event > ONK_EV_VAR_CHANGE) VFAIL("task %s: bad event", tk->name);
            if (tk->event == ONK_EV_VAR_CHANGE && (tk->event_var < 0 || (uint32_t)tk->event_var >= p->n_vars))
                VFAIL("task %s: event_var out of range", tk->name);
        }
        for (uint32_t u = 0; u < t; u++)
            if (strcmp(p->tasks[u].name, tk->name) == 0) VFAIL("task %s defined twice", tk->name);
    }
    if (p->n_tasks && !p->init_order) VFAIL("init_order missing");
    for (uint32_t i = 0; i < p->n_tasks; i++) {
        if (p->init_order[i] >= p->n_tasks) VFAIL("init_order[%u] out of range", i);
        for (uint32_t k = 0; k < i; k++)
            if (p->init_order[k] == p->init_order[i]) VFAIL("init_order lists task %u twice", p->init_order[i]);
    }
    return 0;
}

static int validate_subsystems(const onk_program *p, FILE *err)
{
    if (p->n_subsystems < 1 || !p->subsystems) VFAIL("no subsystem");
    for (uint32_t s = 0; s < p->n_subsystems; s++) {
        const onk_subsystem *ss = &p->subsystems[s];
        if (!ss->name) VFAIL("subsystem %u has no name", s);
        if (ss->tick_ns == 0) VFAIL("subsystem %s: tick_ns 0", ss->name);
        if (ss->n_steps < 1 || !ss->steps) VFAIL("subsystem %s: no step", ss->name);
        if (ss->n_jobs < 1 || !ss->jobs) VFAIL("subsystem %s: no job", ss->name);
        for (uint32_t j = 0; j < ss->n_jobs; j++) {
            const onk_job *job = &ss->jobs[j];
            if (!job->name) VFAIL("subsystem %s: job %u has no name", ss->name, j);
            if (job->n_tasks && !job->tasks) VFAIL("job %s: tasks missing", job->name);
            if (job->n_sinks && !job->sinks) VFAIL("job %s: sinks missing", job->name);
            for (uint32_t i = 0; i < job->n_tasks; i++) {
                if (job->tasks[i] >= p->n_tasks) VFAIL("job %s: task %u out of range", job->name, job->tasks[i]);
                if (p->tasks[job->tasks[i]].subsystem != s)
                    VFAIL("job %s: task %s belongs to another subsystem", job->name, p->tasks[job->tasks[i]].name);
            }
            const onk_postcond *pc = &job->post;
            if (pc->var >= 0) {
                if ((uint32_t)pc->var >= p->n_vars) VFAIL("job %s: post-condition variable out of range", job->name);
                if (pc->elem >= p->vars[pc->var].capacity) VFAIL("job %s: post-condition element out of range", job->name);
                if ((unsigned)pc->op > ONK_OP_GE) VFAIL("job %s: bad post-condition operator", job->name);
                int in_job = 0;
                for (uint32_t i = 0; i < job->n_tasks; i++) in_job |= (int32_t)job->tasks[i] == pc->writer;
                if (pc->writer >= 0 && !in_job) VFAIL("job %s: post-condition writer is not a task of the job", job->name);
                if (pc->writer < -1) VFAIL("job %s: bad post-condition writer", job->name);
            }
            if (job->n_post_ops) {
                if (job->n_post_ops > ONK_POST_MAX_OPS || !job->post_ops || !job->post_terms)
                    VFAIL("job %s: bad post-condition program", job->name);
                uint32_t top = 0;
                for (uint32_t k = 0; k < job->n_post_ops; k++) {
                    const onk_post_op *op = &job->post_ops[k];
                    if (op->kind == ONK_POST_TERM) {
                        if (op->term >= job->n_post_terms) VFAIL("job %s: post-condition term out of range", job->name);
                        top++;
                    } else if (op->kind == ONK_POST_NOT) {
                        if (top < 1) VFAIL("job %s: post-condition 'not' without an operand", job->name);
                    } else if (op->kind == ONK_POST_AND || op->kind == ONK_POST_OR) {
                        if (top < 2) VFAIL("job %s: post-condition 'and'/'or' without two operands", job->name);
                        top--;
                    } else {
                        VFAIL("job %s: bad post-condition step", job->name);
                    }
                }
                if (top != 1) VFAIL("job %s: post-condition program leaves %u values", job->name, top);
                for (uint32_t k = 0; k < job->n_post_terms; k++) {
                    const onk_postcond *t = &job->post_terms[k];
                    if (t->var < 0 || (uint32_t)t->var >= p->n_vars || t->elem >= p->vars[t->var].capacity ||
                        (unsigned)t->op > ONK_OP_GE || t->writer < -1)
                        VFAIL("job %s: post-condition term %u out of range", job->name, k);
                    int in_job = t->writer < 0;
                    for (uint32_t i = 0; i < job->n_tasks; i++) in_job |= (int32_t)job->tasks[i] == t->writer;
                    if (!in_job) VFAIL("job %s: post-condition term %u's writer is not a task of the job", job->name, k);
                }
            }
            if (!(job->timeout_s >= 0)) VFAIL("job %s: negative timeout", job->name);
            if ((unsigned)job->on_error > ONK_ON_ERROR_WAIT) VFAIL("job %s: bad on_error policy", job->name);
            for (uint32_t k = 0; k < job->n_sinks; k++) {
                const onk_sink *sk = &job->sinks[k];
                if (sk->task >= p->n_tasks || !onk_task_in_job(job, sk->task))
                    VFAIL("job %s: object sink %u: task not in the job", job->name, k);
                if (sk->modifier >= p->tasks[sk->task].n_modifiers)
                    VFAIL("job %s: object sink %u: modifier out of range", job->name, k);
            }
        }
        for (uint32_t i = 0; i < ss->n_steps; i++) {
            const onk_step *st = &ss->steps[i];
            if (st->job >= ss->n_jobs) VFAIL("subsystem %s: step %u: job out of range", ss->name, i);
            if (st->object < 0) continue;
            if ((uint32_t)st->object >= p->n_objects) VFAIL("subsystem %s: step %u: object out of range", ss->name, i);
            const onk_object *ob = &p->objects[st->object];
            const onk_job *job = &ss->jobs[st->job];
            if (job->n_sinks == 0) VFAIL("subsystem %s: step %u: job %s takes no object", ss->name, i, job->name);
            for (uint32_t k = 0; k < job->n_sinks; k++) {
                const onk_modifier *m = &p->tasks[job->sinks[k].task].modifiers[job->sinks[k].modifier];
                if (m->kind == ONK_MOD_STRING || m->kind == ONK_MOD_PATH)
                    VFAIL("step %u: object sink %s.%s is a string modifier", i, p->tasks[job->sinks[k].task].name, m->name);
                if (ob->count < 1 || (ob->count != 1 && (m->len_var < 0 ? ob->count != m->count : ob->count > m->count)))
                    VFAIL("step %u: object %s has %u values, modifier %s.%s takes %s%u", i, ob->name ? ob->name : "?",
                          ob->count, p->tasks[job->sinks[k].task].name, m->name, m->len_var < 0 ? "" : "at most ",
                          m->count);
                for (uint32_t e = 0; e < ob->count; e++)
                    if (!(ob->values[e] >= m->min && ob->values[e] <= m->max))
                        VFAIL("step %u: object value %g outside [%g, %g] of %s.%s", i, ob->values[e], m->min,
                              m->max, p->tasks[job->sinks[k].task].name, m->name);
            }
        }
    }
    uint32_t n_main = 0;
    for (uint32_t s = 0; s < p->n_subsystems; s++)
        n_main += !p->subsystems[s].service;
    if (n_main == 0) VFAIL("every subsystem is a service subsystem: the application could never end");
    for (uint32_t o = 0; o < p->n_objects; o++)
        if (p->objects[o].count && !p->objects[o].values) VFAIL("object %u has no values", o);
    return 0;
}

int onk_validate(const onk_program *p, FILE *err)
{
    if (!p) { fprintf(err, "onika: no program table\n"); return -1; }
    if (p->abi_version != ONK_ABI_VERSION)
        VFAIL("generated for runtime ABI %u, this runtime is ABI %d", p->abi_version, ONK_ABI_VERSION);
    if (p->n_vars && !p->vars) VFAIL("vars missing");
    if (p->n_tasks && !p->tasks) VFAIL("tasks missing");
    if (validate_vars(p, err) || validate_tasks(p, err) || validate_subsystems(p, err))
        return -1;
    return 0;
}
