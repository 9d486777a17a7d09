/*
 * onk_set.c - modifier values given on the command line (onika.h, COMMAND
 * LINE: --set TASK.MOD=V[,V]), checked against the tables and applied at
 * start-up, before any task is initialized.
 */
#include "onk_set.h"
#include "onk_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


int onk_apply_set(onk_rt *rt, const char *spec)
{
    const onk_program *p = rt->prog;
    FILE *err = rt->err;
    const char *dot = strchr(spec, '.');
    const char *eq = strchr(spec, '=');
    if (!dot || !eq || dot > eq || dot == spec || eq == dot + 1) {
        fprintf(err, "onika: --set %s: expected TASK.MODIFIER=VALUE\n", spec);
        return -1;
    }
    size_t tlen = (size_t)(dot - spec), mlen = (size_t)(eq - dot - 1);
    uint32_t t;
    for (t = 0; t < p->n_tasks; t++)
        if (strlen(p->tasks[t].name) == tlen && strncmp(p->tasks[t].name, spec, tlen) == 0)
            break;
    if (t == p->n_tasks) {
        fprintf(err, "onika: --set %s: unknown task '%.*s' (tasks:", spec, (int)tlen, spec);
        for (uint32_t u = 0; u < p->n_tasks; u++)
            fprintf(err, " %s", p->tasks[u].name);
        fprintf(err, ")\n");
        return -1;
    }
    const onk_task *tk = &p->tasks[t];
    uint32_t m;
    for (m = 0; m < tk->n_modifiers; m++)
        if (strlen(tk->modifiers[m].name) == mlen && strncmp(tk->modifiers[m].name, dot + 1, mlen) == 0)
            break;
    if (m == tk->n_modifiers) {
        fprintf(err, "onika: --set %s: task '%s' has no modifier '%.*s' (modifiers:", spec, tk->name,
                (int)mlen, dot + 1);
        for (uint32_t u = 0; u < tk->n_modifiers; u++)
            fprintf(err, " %s", tk->modifiers[u].name);
        fprintf(err, ")\n");
        return -1;
    }
    const onk_modifier *md = &tk->modifiers[m];
    onk_task_rt *ts = &rt->tasks[t];
    if (md->kind == ONK_MOD_STRING || md->kind == ONK_MOD_PATH) {
        ts->mod_str[m] = eq + 1; /* argv outlives the runtime; a path is relative to the current folder */
        ts->mod_given[m] = 1;
        return 0;
    }
    double *dst = (double *)ts->mod_ptr[m];
    uint32_t n = 0;
    const char *s = eq + 1;
    for (;;) {
        if (n == md->count) {
            fprintf(err, "onika: --set %s: %s.%s takes %s%u value(s)\n", spec, tk->name, md->name,
                    md->len_var >= 0 ? "at most " : "", md->count);
            return -1;
        }
        double v;
        char *end;
        if (md->kind == ONK_MOD_BOOL && strncmp(s, "true", 4) == 0 && (s[4] == ',' || s[4] == 0)) {
            v = 1; end = (char *)s + 4;
        } else if (md->kind == ONK_MOD_BOOL && strncmp(s, "false", 5) == 0 && (s[5] == ',' || s[5] == 0)) {
            v = 0; end = (char *)s + 5;
        } else {
            int len = (int)strcspn(s, ",");
            int r = onk_strict_number(s, len, &v);
            end = (char *)s + len;
            if (r == ONK_NUM_TINY) {
                fprintf(err, "onika: --set %s: %.*s is too small to be stored (it would become 0; the smallest is "
                        "2.2e-308)\n", spec, len, s);
                return -1;
            }
            if (r != ONK_NUM_OK) {
                fprintf(err, "onika: --set %s: '%.*s' is not a number (write a decimal number, for example 2.5 or "
                        "-1e-3%s)\n", spec, len, s, md->kind == ONK_MOD_BOOL ? ", or true or false" : "");
                return -1;
            }
        }
        if ((md->kind == ONK_MOD_INT || md->kind == ONK_MOD_BOOL) && v != floor(v)) {
            fprintf(err, "onika: --set %s: %s.%s takes integers, got %g\n", spec, tk->name, md->name, v);
            return -1;
        }
        if (md->kind == ONK_MOD_BOOL && v != 0 && v != 1) {
            fprintf(err, "onika: --set %s: %s.%s is a bool (0/1/true/false)\n", spec, tk->name, md->name);
            return -1;
        }
        if (!(v >= md->min && v <= md->max)) {
            fprintf(err, "onika: --set %s: value %g out of range [%g, %g] for %s.%s\n", spec, v, md->min, md->max,
                    tk->name, md->name);
            return -1;
        }
        dst[n++] = v;
        if (*end == 0) break;
        s = end + 1;
    }
    if (n != 1 && md->len_var < 0 && n != md->count) {
        fprintf(err, "onika: --set %s: %s.%s takes %u value(s) (or 1 for all), got %u\n", spec, tk->name, md->name,
                md->count, n);
        return -1;
    }
    for (uint32_t j = 1; n == 1 && j < md->count; j++)
        dst[j] = dst[0];
    ts->mod_given[m] = n;
    return 0;
}
