/*
 * onk_replay.c - --replay-operator FILE.csv.json (onika.h, COMMAND LINE
 * and OPERATOR): the operator actions a run recorded in its metadata
 * ("operator_actions"), read with Jansson and handed to the executive,
 * which applies each at the tick (or instant) where it was applied then.
 * With the simulated clock the new run's log is then the recorded one's,
 * byte for byte.
 *
 * Refused actions changed nothing and are skipped; failed clears are
 * replayed (a module's Clear may count its calls).
 */
#include "onk_replay.h"

#include <jansson.h>
#include <stdlib.h>
#include <string.h>

static const char *const ACTION[] = { "set", "on", "off", "clear", "pause", "resume", "step", "stop" };

static int find_name(const char *name, uint32_t n, const char *(*get)(const onk_program *, uint32_t),
                     const onk_program *p)
{
    for (uint32_t i = 0; i < n; i++)
        if (strcmp(get(p, i), name) == 0) return (int)i;
    return -1;
}
static const char *ss_name(const onk_program *p, uint32_t i) { return p->subsystems[i].name; }
static const char *task_name(const onk_program *p, uint32_t i) { return p->tasks[i].name; }

/* One entry, into *it: 0, 1 (skipped: refused), or -1 with why[]. */
static int one(const onk_program *p, json_t *e, onk_replay_item *it, char *why, size_t n)
{
    memset(it, 0, sizeof *it);
    const char *status = json_string_value(json_object_get(e, "status"));
    const char *action = json_string_value(json_object_get(e, "action"));
    json_t *cycle = json_object_get(e, "cycle");
    if (!status || !action || !json_is_integer(cycle) || json_integer_value(cycle) < 0) {
        snprintf(why, n, "an entry has no \"status\", \"action\" or \"cycle\"");
        return -1;
    }
    if (strcmp(status, "refused") == 0) return 1;
    it->tick = (uint64_t)json_integer_value(cycle);
    int k = -1;
    for (int i = 0; i <= (int)ONK_CMD_STOP; i++)
        if (strcmp(action, ACTION[i]) == 0) k = i;
    if (k < 0) {
        snprintf(why, n, "unknown action \"%s\"", action);
        return -1;
    }
    onk_cmd *c = &it->cmd;
    c->kind = (onk_cmd_kind)k;
    json_t *ss = json_object_get(e, "subsystem");
    it->subsystem = -1;
    if (c->kind <= ONK_CMD_CLEAR) {
        const char *tn = json_string_value(json_object_get(e, "task"));
        int t = tn ? find_name(tn, p->n_tasks, task_name, p) : -1;
        if (t < 0) {
            snprintf(why, n, "action %s names task \"%s\", which this program does not have", action, tn ? tn : "?");
            return -1;
        }
        c->task = (uint32_t)t;
        it->subsystem = (int32_t)p->tasks[t].subsystem;
        const char *sn = json_string_value(ss);
        if (!sn || find_name(sn, p->n_subsystems, ss_name, p) != it->subsystem) {
            snprintf(why, n, "task %s is not in subsystem \"%s\" in this program", tn, sn ? sn : "?");
            return -1;
        }
    }
    if (c->kind == ONK_CMD_SET) {
        const onk_task *tk = &p->tasks[c->task];
        const char *mn = json_string_value(json_object_get(e, "modifier"));
        uint32_t m;
        for (m = 0; mn && m < tk->n_modifiers; m++)
            if (strcmp(tk->modifiers[m].name, mn) == 0) break;
        json_t *vals = json_object_get(e, "values");
        if (!mn || m == tk->n_modifiers || !json_is_array(vals) || json_array_size(vals) < 1 ||
            json_array_size(vals) > ONK_CMD_VALUES) {
            snprintf(why, n, "set of task %s: no modifier \"%s\" with 1..%d values", tk->name, mn ? mn : "?",
                     ONK_CMD_VALUES);
            return -1;
        }
        c->modifier = m;
        c->n_values = (uint32_t)json_array_size(vals);
        for (uint32_t i = 0; i < c->n_values; i++) {
            json_t *v = json_array_get(vals, i);
            if (!json_is_number(v)) {
                snprintf(why, n, "set %s.%s: value %u is not a number", tk->name, mn, i + 1);
                return -1;
            }
            c->values[i] = json_number_value(v);
        }
    }
    if (c->kind == ONK_CMD_STEP) {
        json_t *s = json_object_get(e, "n");
        c->n = json_is_integer(s) && json_integer_value(s) > 0 ? (uint64_t)json_integer_value(s) : 1;
    }
    return 0;
}

static int by_place(const void *a, const void *b)
{
    const onk_replay_item *x = a, *y = b;
    if (x->subsystem != y->subsystem) return x->subsystem < y->subsystem ? -1 : 1;
    if (x->tick != y->tick) return x->tick < y->tick ? -1 : 1;
    return x->cmd.id < y->cmd.id ? -1 : x->cmd.id > y->cmd.id; /* the recorded order */
}

int onk_replay_load(onk_rt *rt, const char *path, FILE *err)
{
    const onk_program *p = onk_rt_program(rt);
    if (onk_rt_config(rt)->realtime) {
        fprintf(err, "onika: --replay-operator needs the simulated clock (drop --realtime): a real-time run "
                     "cannot repeat the ticks at which the actions came\n");
        return ONK_EXIT_USAGE;
    }
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) {
        fprintf(err, "onika: --replay-operator %s: %s (line %d, column %d): give the metadata file of a run's log "
                     "(RUN.csv.json)\n", path, je.text, je.line, je.column);
        return ONK_EXIT_USAGE;
    }
    json_t *acts = json_object_get(root, "operator_actions");
    if (!json_is_array(acts)) {
        fprintf(err, "onika: --replay-operator %s: no list \"operator_actions\": give the metadata file of a run's "
                     "log (RUN.csv.json)\n", path);
        json_decref(root);
        return ONK_EXIT_USAGE;
    }
    size_t n = json_array_size(acts), k = 0;
    onk_replay_item *items = calloc(n ? n : 1, sizeof *items);
    if (!items) {
        json_decref(root);
        fprintf(err, "onika: out of memory\n");
        return ONK_EXIT_STARTUP;
    }
    for (size_t i = 0; i < n; i++) {
        char why[512];
        int r = one(p, json_array_get(acts, i), &items[k], why, sizeof why);
        if (r < 0) {
            fprintf(err, "onika: --replay-operator %s: action %zu: %s (was it recorded by this program?)\n", path,
                    i + 1, why);
            free(items);
            json_decref(root);
            return ONK_EXIT_USAGE;
        }
        if (r == 0) {
            items[k].cmd.id = (uint64_t)i;
            k++;
        }
    }
    json_decref(root);
    qsort(items, k, sizeof *items, by_place);
    int rc = onk_rt_replay(rt, items, (uint32_t)k);
    free(items);
    if (rc) {
        fprintf(err, "onika: out of memory\n");
        return ONK_EXIT_STARTUP;
    }
    return 0;
}
