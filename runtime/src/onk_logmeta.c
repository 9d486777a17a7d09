/*
 * onk_logmeta.c - the run log's metadata file (onika.h, RUN LOG: NAME.csv.json):
 * the columns, the constants and modifiers, the application and its
 * sources, the clock, the transitions and messages, and how the run ended.
 * Written whole, aside, then renamed, so that it parses at any moment.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_log_impl.h"
#include "onk_util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

/* ---- the metadata file ------------------------------------------------------ */

static void jvalue(FILE *f, onk_type t, const void *p, uint32_t i)
{
    if (t == ONK_I64) {
        int64_t x;
        memcpy(&x, (const uint8_t *)p + 8u * i, 8);
        fprintf(f, "%lld", (long long)x);
    } else if (t == ONK_BOOL) {
        fputs(onk_elem_as_double(t, p, i) != 0 ? "true" : "false", f);
    } else {
        onk_log_jnum(f, onk_elem_as_double(t, p, i));
    }
}

static void write_columns(onk_runlog *l, FILE *f)
{
    fputs("  \"columns\": [\n    {\"name\": \"time\", \"unit\": \"s\"},\n    {\"name\": \"cycle\", \"unit\": null}", f);
    for (uint32_t s = 0; s < l->n_ss; s++) {
        fprintf(f, ",\n    {\"name\": \"job[%s]\", \"subsystem\": ", l->spec.prog->subsystems[s].name);
        onk_log_jstr(f, l->spec.prog->subsystems[s].name);
        fputs(", \"unit\": null}", f);
    }
    char name[256];
    for (uint32_t i = 0; i < l->spec.n_cols; i++) {
        const onk_logcol *c = &l->spec.cols[i];
        onk_logcol_name(c, name, sizeof name);
        fputs(",\n    {\"name\": ", f);
        onk_log_jstr(f, name);
        fputs(", \"variable\": ", f);
        onk_log_jstr(f, c->var);
        fputs(", \"element\": ", f);
        if (c->elem < 0) fputs("null", f);
        else fprintf(f, "%d", c->elem);
        fputs(", \"element_name\": ", f);
        onk_log_jstr(f, c->elem_name);
        fprintf(f, ", \"type\": \"%s\", \"unit\": ", onk_type_name(c->type));
        onk_log_jstr(f, c->unit && c->unit[0] ? c->unit : NULL);
        fputc('}', f);
    }
    fputs("\n  ],\n", f);
}

static void write_constants(onk_runlog *l, FILE *f)
{
    fputs("  \"constants\": [", f);
    for (uint32_t i = 0; i < l->spec.n_consts; i++) {
        const onk_logconst *c = &l->spec.consts[i];
        fputs(i ? ",\n    {\"variable\": " : "\n    {\"variable\": ", f);
        onk_log_jstr(f, c->var);
        fprintf(f, ", \"type\": \"%s\", \"unit\": ", onk_type_name(c->type));
        onk_log_jstr(f, c->unit && c->unit[0] ? c->unit : NULL);
        fputs(", \"value\": ", f);
        if (c->vector) fputc('[', f);
        for (uint32_t e = 0; e < c->count; e++) {
            if (e) fputs(", ", f);
            jvalue(f, c->type, c->values, e);
        }
        if (c->vector) fputc(']', f);
        if (c->elem_names) {
            fputs(", \"element_names\": [", f);
            for (uint32_t e = 0; e < c->count; e++) {
                if (e) fputs(", ", f);
                onk_log_jstr(f, c->elem_names[e]);
            }
            fputc(']', f);
        }
        fputc('}', f);
    }
    fputs(l->spec.n_consts ? "\n  ],\n" : "],\n", f);
    fputs("  \"modifiers\": [", f);
    for (uint32_t i = 0; i < l->spec.n_mods; i++) {
        const onk_logmod *m = &l->spec.mods[i];
        fputs(i ? ",\n    {\"task\": " : "\n    {\"task\": ", f);
        onk_log_jstr(f, m->task);
        fputs(", \"modifier\": ", f);
        onk_log_jstr(f, m->name);
        fputs(", \"unit\": ", f);
        onk_log_jstr(f, m->unit && m->unit[0] ? m->unit : NULL);
        fputs(", \"value\": ", f);
        if (m->text) {
            onk_log_jstr(f, m->text);
        } else if (m->count == 1) {
            onk_log_jnum(f, m->values[0]);
        } else {
            fputc('[', f);
            for (uint32_t e = 0; e < m->count; e++) {
                if (e) fputs(", ", f);
                onk_log_jnum(f, m->values[e]);
            }
            fputc(']', f);
        }
        fputc('}', f);
    }
    fputs(l->spec.n_mods ? "\n  ],\n" : "],\n", f);
}

static void write_notes(onk_runlog *l, FILE *f)
{
    const onk_program *p = l->spec.prog;
    fputs("  \"transitions\": [", f);
    for (size_t i = 0; i < l->n_tl; i++) {
        const trans_rec *t = &l->tl[i];
        fputs(i ? ",\n    {\"subsystem\": " : "\n    {\"subsystem\": ", f);
        onk_log_jstr(f, p->subsystems[t->subsystem].name);
        fprintf(f, ", \"time\": %.6f, \"cycle\": %llu, \"from\": ", onk_ns_to_s(t->t_ns), (unsigned long long)t->tick);
        onk_log_jstr(f, onk_log_step_name(p, t->subsystem, t->from));
        fputs(", \"to\": ", f);
        onk_log_jstr(f, onk_log_step_name(p, t->subsystem, t->to));
        fputc('}', f);
    }
    fputs(l->n_tl ? "\n  ],\n" : "],\n", f);
    fputs("  \"messages\": [", f);
    for (size_t i = 0; i < l->n_ml; i++) {
        const msg_rec *m = &l->ml[i];
        fputs(i ? ",\n    {\"subsystem\": " : "\n    {\"subsystem\": ", f);
        onk_log_jstr(f, p->subsystems[m->subsystem].name);
        fprintf(f, ", \"time\": %.6f, \"cycle\": %llu, \"text\": ", onk_ns_to_s(m->t_ns), (unsigned long long)m->tick);
        onk_log_jstr(f, m->text);
        fputc('}', f);
    }
    fputs(l->n_ml ? "\n  ],\n" : "],\n", f);
    onk_logops_write(l, f);
}

/* The whole metadata file, written aside and renamed over the old one. */
/* The next metadata file written ahead: twice the largest one so far (at
 * least 64 KiB) of zeros, so that the metadata can still be written when
 * the disk is full.  It may fail: the disk is full already. */
static void reserve(onk_runlog *l, const char *tmp)
{
    long want = 2 * l->meta_size > 65536 ? 2 * l->meta_size : 65536;
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return;
    static const char zeros[4096];
    for (long done = 0; done < want;) {
        ssize_t w = write(fd, zeros, sizeof zeros);
        if (w <= 0) break;
        done += w;
    }
    close(fd);
}

void onk_logmeta_write(onk_runlog *l, int final)
{
    const onk_program *p = l->spec.prog;
    if (l->no_meta) { l->dirty = 0; return; }
    /* After the CSV failed (a full disk) only two more writes come, each
     * into a file written ahead (see reserve): the one that says so, and
     * the last. */
    if (l->write_failed && !final && l->meta_after_failure++ > 0) { l->dirty = 0; return; }
    int slot = l->meta_slot;
    l->meta_slot ^= 1;
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.%d", l->tmp_path, slot);
    FILE *f = fopen(tmp, "r+");        /* its blocks are the file's already: it fits on a full disk */
    if (!f) f = fopen(tmp, "w");
    if (!f) {
        if (!l->meta_errno) l->meta_errno = errno ? errno : EIO;
        return;
    }
    fputs("{\n  \"format\": \"onika run log 1\",\n  \"csv\": ", f);
    const char *base = strrchr(l->csv_path, '/');
    onk_log_jstr(f, base ? base + 1 : l->csv_path);
    fputs(",\n  \"written_by\": ", f);
    onk_log_jstr(f, l->spec.writer);
    fputs(",\n  \"application\": ", f);
    onk_log_jstr(f, p->name);
    fputs(",\n  \"sources\": [", f);
    for (uint32_t i = 0; i < p->n_sources; i++) {
        fputs(i ? ",\n    {\"path\": " : "\n    {\"path\": ", f);
        onk_log_jstr(f, p->sources[i].path);
        fputs(", \"sha256\": ", f);
        onk_log_jstr(f, p->sources[i].sha256);
        fputc('}', f);
    }
    fputs(p->n_sources ? "\n  ],\n" : "],\n", f);
    fputs("  \"mode\": ", f);
    onk_log_jstr(f, l->spec.mode);
    fputs(",\n  \"clock\": ", f);
    onk_log_jstr(f, l->spec.clock);
    fputs(",\n  \"subsystems\": [", f);
    for (uint32_t s = 0; s < l->n_ss; s++) {
        const onk_subsystem *d = &p->subsystems[s];
        fputs(s ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        onk_log_jstr(f, d->name);
        fprintf(f, ", \"base_tick_s\": %.9g, \"base_tick_ns\": %llu, \"service\": %s, \"steps\": [", onk_ns_to_s(d->tick_ns),
                (unsigned long long)d->tick_ns, d->service ? "true" : "false");
        for (uint32_t k = 0; k < d->n_steps; k++) {
            if (k) fputs(", ", f);
            onk_log_jstr(f, d->jobs[d->steps[k].job].name);
        }
        fputs("]}", f);
    }
    fprintf(f, "\n  ],\n  \"log_every\": %u,\n", l->spec.every ? l->spec.every : 1);
    write_columns(l, f);
    write_constants(l, f);
    write_notes(l, f);
    fprintf(f, "  \"rows\": %llu,\n  \"dropped_rows\": %llu,\n", (unsigned long long)l->rows_in_file,
            (unsigned long long)atomic_load(&l->dropped));
    if (atomic_load(&l->dropped))
        fprintf(f, "  \"first_dropped_cycle\": %llu,\n", (unsigned long long)atomic_load(&l->first_dropped));
    fprintf(f, "  \"lost_notes\": %llu,\n", (unsigned long long)atomic_load(&l->lost_notes));
    if (l->write_failed) {
        fputs("  \"write_error\": ", f);
        onk_log_jstr(f, strerror(l->write_errno));
        fprintf(f, ",\n  \"incomplete_from_row\": %llu,\n", (unsigned long long)l->failed_at);
    }
    if (l->ended) {
        fputs("  \"end\": {\"exit\": ", f);
        if (l->exit_code >= 0) fprintf(f, "%d", l->exit_code);
        else fputs("null", f);
        fputs(", \"reason\": ", f);
        onk_log_jstr(f, l->reason);
        fprintf(f, ", \"time\": %.6f", isfinite(l->end_s) ? l->end_s : 0.0);
        fputs("},\n", f);
    }
    fprintf(f, "  \"complete\": %s\n}\n", final && !l->write_failed && !atomic_load(&l->dropped) ? "true" : "false");
    fflush(f);
    long size = ftell(f);
    int bad = ferror(f) || size < 0 || ftruncate(fileno(f), size) != 0;
    if (fclose(f) != 0 || bad || rename(tmp, l->json_path) != 0) {
        if (!l->meta_errno) l->meta_errno = errno ? errno : EIO;
        unlink(tmp);
    } else if (size > l->meta_size) {
        l->meta_size = size;
    }
    l->dirty = 0;
    if (!final) reserve(l, tmp);
    if (!l->meta_reserved) { /* the first time: the other file ahead too */
        l->meta_reserved = 1;
        snprintf(tmp, sizeof tmp, "%s.%d", l->tmp_path, slot ^ 1);
        reserve(l, tmp);
    }
}

