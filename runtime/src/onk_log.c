/*
 * onk_log.c - the run log (onika.h, RUN LOG): one format, written by one
 * piece of code, for the program's --log and for the run logs of tasks.
 *
 *   NAME.csv       a header row, then one row per logged instant:
 *                  time (s), cycle, the job of each subsystem
 *                  (job[SUBSYSTEM]), then a column per element of the
 *                  chosen variables (q[shoulder_pan], or q[0] where the
 *                  element has no name; a scalar by its name).
 *   NAME.csv.json  what the columns are (variable, element, type, unit),
 *                  the constants' values, the modifiers at start-up, the
 *                  application and its source documents, the mode, the
 *                  clock and the base ticks, every job transition and
 *                  message, and whether the log is complete.  It is
 *                  replaced whole (written aside, then renamed), so it
 *                  parses at any moment.
 *
 * Producers (the control threads) copy a row's bytes into a bounded
 * lock-free ring (Vyukov's MPMC queue, used here with one consumer); the
 * log's own thread formats them and writes whole rows with write(2).
 * With drop_when_full (real time) a full ring drops the row, counted in the
 * metadata; otherwise the producer waits for room (the simulated clock has
 * no deadline, and a log with every row is what it is for).
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_log_impl.h"
#include "onk_util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static char *dupstr(const char *s) { return s ? strdup(s) : NULL; }
static uint64_t mono_ms(void) { return onk_mono_ns() / 1000000u; }
/* ---- CSV ----------------------------------------------------------------- */

/* Write out what is formatted.  A write that fails (a full disk) leaves
 * whole rows only: the file is cut back to the end of the last whole row,
 * the row it is incomplete from is kept for the metadata, and the log's
 * owner is told at once (onk_logspec.failed); later rows are dropped. */
static void out_write(onk_runlog *l)
{
    if (l->write_failed) { /* later rows are dropped */
        l->n_out = 0;
        l->rows_in_buf = 0;
        return;
    }
    size_t done = 0;
    int waited_ms = 0;
    const struct timespec ms = { 0, 1000000 };
    while (done < l->n_out && !l->write_failed) {
        ssize_t w = write(l->fd, l->out + done, l->n_out - done);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0 && errno == EAGAIN && waited_ms++ < 2000) { /* a FIFO's reader is slow: wait for it, a while */
            nanosleep(&ms, NULL);
            continue;
        }
        if (w > 0) {
            done += (size_t)w;
            continue;
        }
        int e = w < 0 ? errno : ENOSPC;
        size_t whole = done;
        while (whole > 0 && l->out[whole - 1] != '\n') whole--;
        if (whole < done && l->regular && ftruncate(l->fd, (off_t)(l->file_bytes + whole)) != 0) {
            /* cannot cut the partial row: it stays, and the metadata says where the log ends */
        }
        for (size_t i = 0; i < whole; i++) l->rows_in_file += l->out[i] == '\n';
        l->file_bytes += whole;
        l->write_failed = 1;
        l->write_errno = e;
        l->failed_at = l->rows_in_file;
        l->dirty = 1;
        atomic_store(&l->failed, 1);
        if (l->spec.failed) {
            char why[1024];
            snprintf(why, sizeof why, "cannot write log file %s: %s (it holds rows 0 to %llu, whole)", l->csv_path,
                     strerror(e), (unsigned long long)(l->rows_in_file ? l->rows_in_file - 1 : 0));
            l->spec.failed(l->spec.failed_user, why);
        }
        l->n_out = 0;
        l->rows_in_buf = 0;
        return;
    }
    l->file_bytes += done;
    l->rows_in_file += l->rows_in_buf;
    l->n_out = 0;
    l->rows_in_buf = 0;
}

static void put(onk_runlog *l, const char *s, size_t n)
{
    memcpy(l->out + l->n_out, s, n);
    l->n_out += n;
}

/* A header field, quoted when it holds a comma, a quote or a line break. */
static void put_field(onk_runlog *l, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        put(l, s, strlen(s));
        return;
    }
    put(l, "\"", 1);
    for (; *s; s++) {
        if (*s == '"') put(l, "\"", 1);
        put(l, s, 1);
    }
    put(l, "\"", 1);
}

static void put_header(onk_runlog *l)
{
    put(l, "time,cycle", 10);
    char name[256];
    for (uint32_t s = 0; s < l->n_ss; s++) {
        snprintf(name, sizeof name, "job[%s]", l->spec.prog->subsystems[s].name);
        put(l, ",", 1);
        put_field(l, name);
    }
    for (uint32_t i = 0; i < l->spec.n_cols; i++) {
        onk_logcol_name(&l->spec.cols[i], name, sizeof name);
        put(l, ",", 1);
        put_field(l, name);
        if (l->n_out > OUTBUF - 1100) out_write(l); /* a name: < 256 bytes, quoted < 520 */
    }
    put(l, "\n", 1);
}

static void put_row(onk_runlog *l, const uint8_t *rec)
{
    uint64_t t_ns, cycle;
    memcpy(&t_ns, rec, 8);
    memcpy(&cycle, rec + 8, 8);
    char *p = l->out + l->n_out;
    p += onk_put_time(p, 40, t_ns);
    *p++ = ',';
    p += onk_put_u64(p, cycle);
    for (uint32_t s = 0; s < l->n_ss; s++) {
        int32_t k;
        memcpy(&k, rec + 16 + 4u * s, 4);
        const char *j = onk_log_step_name(l->spec.prog, s, k);
        size_t n = strlen(j);
        *p++ = ',';
        memcpy(p, j, n);
        p += n;
    }
    const uint8_t *data = rec + l->head_bytes;
    for (uint32_t i = 0; i < l->spec.n_cols; i++) {
        const uint8_t *v = data + l->col_pos[i];
        *p++ = ',';
        switch (l->spec.cols[i].type) {
        case ONK_BOOL: *p++ = *v ? '1' : '0'; break;
        case ONK_I32: { int32_t x; memcpy(&x, v, 4); p += sprintf(p, "%d", x); break; }
        case ONK_U32: { uint32_t x; memcpy(&x, v, 4); p += onk_put_u64(p, x); break; }
        case ONK_I64: { int64_t x; memcpy(&x, v, 8); p += sprintf(p, "%lld", (long long)x); break; }
        case ONK_F32: { float x; memcpy(&x, v, 4); p += sprintf(p, "%.9g", (double)x); break; }
        case ONK_F64: { double x; memcpy(&x, v, 8); p += sprintf(p, "%.15g", x); break; }
        }
    }
    *p++ = '\n';
    l->n_out = (size_t)(p - l->out);
    l->rows_written++;
    l->rows_in_buf++;
    l->last_cycle = cycle;
}

/* The longest row: time, cycle, job names, 24 bytes a value. */
static size_t row_text_max(const onk_runlog *l)
{
    size_t n = 64;
    for (uint32_t s = 0; s < l->n_ss; s++) {
        const onk_subsystem *d = &l->spec.prog->subsystems[s];
        size_t m = 6;
        for (uint32_t j = 0; j < d->n_jobs; j++)
            if (strlen(d->jobs[j].name) + 2 > m) m = strlen(d->jobs[j].name) + 2;
        n += m;
    }
    return n + 26u * l->spec.n_cols;
}

/* ---- the log's thread -------------------------------------------------------- */

/* Everything in the rings now: rows formatted and written, notes kept. */
static int drain(onk_runlog *l)
{
    int any = 0;
    const uint8_t *rec;
    while ((rec = onk_ring_peek(&l->rows))) {
        if (l->n_out > OUTBUF) out_write(l); /* the buffer holds OUTBUF + 2 rows */
        put_row(l, rec);
        onk_ring_pop(&l->rows);
        any = 1;
    }
    if (l->n_out) out_write(l);
    while ((rec = onk_ring_peek(&l->trans)) && onk_log_keep(&l->tl, &l->n_tl, &l->cap_tl, rec, sizeof(trans_rec)) == 0) {
        onk_ring_pop(&l->trans);
        l->dirty = any = 1;
    }
    while ((rec = onk_ring_peek(&l->msgs)) && onk_log_keep(&l->ml, &l->n_ml, &l->cap_ml, rec, sizeof(msg_rec)) == 0) {
        onk_ring_pop(&l->msgs);
        l->dirty = any = 1;
    }
    if (onk_logops_take(l)) l->dirty = any = 1;
    return any;
}

static void *log_thread(void *arg)
{
    onk_runlog *l = arg;
    uint64_t meta_ms = mono_ms();
    const struct timespec nap = { 0, 1000000 }; /* 1 ms when there is nothing to do */
    for (;;) {
        int quit = atomic_load(&l->quit);
        pthread_mutex_lock(&l->write_lock);
        int any = drain(l);
        if (atomic_load(&l->crash_req) && !atomic_load(&l->crash_done)) { /* the program is dying */
            drain(l); /* the rows published before the request, which the drain above may have missed */
            l->ended = 1;
            l->exit_code = -1;
            snprintf(l->reason, sizeof l->reason, "%s", l->crash_reason);
            onk_logmeta_write(l, 0);
            atomic_store(&l->crash_done, 1);
        }
        uint64_t now = mono_ms();
        if (l->dirty && now - meta_ms >= 100) { /* the notes reach the metadata within 0.1 s */
            onk_logmeta_write(l, 0);
            meta_ms = now;
        }
        pthread_mutex_unlock(&l->write_lock);
        if (quit) break;
        if (!any) nanosleep(&nap, NULL);
    }
    return NULL;
}

/* ---- the interface ------------------------------------------------------------ */

static void free_log(onk_runlog *l)
{
    if (!l) return;
    if (l->fd >= 0) close(l->fd);
    free(l->csv_path);
    free(l->json_path);
    free(l->tmp_path);
    free(l->col_pos);
    free(l->spans);
    free(l->rows.slots);
    free(l->trans.slots);
    free(l->msgs.slots);
    free(l->tl);
    free(l->ml);
    onk_logops_free(l);
    free(l->out);
    for (uint32_t i = 0; l->spec.cols && i < l->spec.n_cols; i++) {
        free((char *)l->spec.cols[i].var);
        free((char *)l->spec.cols[i].elem_name);
        free((char *)l->spec.cols[i].unit);
    }
    free((void *)l->spec.cols);
    for (uint32_t i = 0; l->spec.consts && i < l->spec.n_consts; i++) {
        const onk_logconst *c = &l->spec.consts[i];
        free((char *)c->var);
        free((char *)c->unit);
        free((void *)c->values);
        for (uint32_t e = 0; c->elem_names && e < c->count; e++) free((char *)c->elem_names[e]);
        free((void *)c->elem_names);
    }
    free((void *)l->spec.consts);
    for (uint32_t i = 0; l->spec.mods && i < l->spec.n_mods; i++) {
        free((char *)l->spec.mods[i].task);
        free((char *)l->spec.mods[i].name);
        free((char *)l->spec.mods[i].unit);
        free((char *)l->spec.mods[i].text);
        free((void *)l->spec.mods[i].values);
    }
    free((void *)l->spec.mods);
    free((char *)l->spec.writer);
    free((char *)l->spec.mode);
    free((char *)l->spec.clock);
    pthread_mutex_destroy(&l->write_lock);
    free(l);
}

/* Copies of the spec's strings and lists, so that the caller's may go. */
static int copy_spec(onk_runlog *l, const onk_logspec *s)
{
    l->spec = *s;
    l->spec.cols = NULL;
    l->spec.consts = NULL;
    l->spec.mods = NULL;
    l->spec.writer = dupstr(s->writer);
    l->spec.mode = dupstr(s->mode);
    l->spec.clock = dupstr(s->clock);
    onk_logcol *cols = calloc(s->n_cols ? s->n_cols : 1, sizeof *cols);
    onk_logconst *consts = calloc(s->n_consts ? s->n_consts : 1, sizeof *consts);
    onk_logmod *mods = calloc(s->n_mods ? s->n_mods : 1, sizeof *mods);
    l->spec.cols = cols;
    l->spec.consts = consts;
    l->spec.mods = mods;
    if (!cols || !consts || !mods) return -1;
    for (uint32_t i = 0; i < s->n_cols; i++) {
        cols[i] = s->cols[i];
        cols[i].var = dupstr(s->cols[i].var);
        cols[i].elem_name = dupstr(s->cols[i].elem_name);
        cols[i].unit = dupstr(s->cols[i].unit);
    }
    for (uint32_t i = 0; i < s->n_consts; i++) {
        const onk_logconst *c = &s->consts[i];
        consts[i] = *c;
        consts[i].var = dupstr(c->var);
        consts[i].unit = dupstr(c->unit);
        size_t bytes = (size_t)c->count * onk_type_size(c->type);
        void *v = malloc(bytes ? bytes : 1);
        if (!v) return -1;
        memcpy(v, c->values, bytes);
        consts[i].values = v;
        if (c->elem_names) {
            const char **n = calloc(c->count ? c->count : 1, sizeof *n);
            if (!n) return -1;
            for (uint32_t e = 0; e < c->count; e++) n[e] = dupstr(c->elem_names[e]);
            consts[i].elem_names = n;
        }
    }
    for (uint32_t i = 0; i < s->n_mods; i++) {
        const onk_logmod *m = &s->mods[i];
        mods[i] = *m;
        mods[i].task = dupstr(m->task);
        mods[i].name = dupstr(m->name);
        mods[i].unit = dupstr(m->unit);
        mods[i].text = dupstr(m->text);
        double *v = malloc((m->count ? m->count : 1) * sizeof *v);
        if (!v) return -1;
        if (m->values) memcpy(v, m->values, m->count * sizeof *v);
        mods[i].values = v;
    }
    return 0;
}

static const char *kind_of(mode_t m)
{
    return S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device" : S_ISBLK(m) ? "a block device" :
           S_ISSOCK(m) ? "a socket" : S_ISDIR(m) ? "a folder" : "not a regular file";
}

int onk_log_open_file(const char *path, int allow_special, int *regular, char *why, size_t n)
{
    struct stat pre;
    if (!allow_special && stat(path, &pre) == 0 && !S_ISREG(pre.st_mode) && !S_ISCHR(pre.st_mode) &&
        !S_ISDIR(pre.st_mode)) { /* a FIFO or a socket: not even opened (a terminal is a character device) */
        snprintf(why, n, "log file %s is %s, not a regular file: give --log-special to write the log to it "
                 "(without its metadata file)", path, kind_of(pre.st_mode));
        return -1;
    }
    int fd = open(path, O_WRONLY | O_CREAT | O_NONBLOCK | O_CLOEXEC | O_NOCTTY, 0666);
    if (fd < 0) {
        int e = errno;
        struct stat st;
        int fifo = stat(path, &st) == 0 && S_ISFIFO(st.st_mode);
        snprintf(why, n, "cannot open log file %s: %s%s", path, strerror(e),
                 e == ENXIO && fifo ? " (a FIFO that nothing reads)" : "");
        return -1;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        snprintf(why, n, "cannot open log file %s: %s", path, strerror(errno));
        close(fd);
        return -1;
    }
    *regular = S_ISREG(st.st_mode);
    if (*regular) {
        if (ftruncate(fd, 0) != 0 || fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0) {
            snprintf(why, n, "cannot open log file %s: %s", path, strerror(errno));
            close(fd);
            return -1;
        }
    } else if (!isatty(fd) && !allow_special) {
        snprintf(why, n, "log file %s is %s, not a regular file: give --log-special to write the log to it "
                 "(without its metadata file)", path, kind_of(st.st_mode));
        close(fd);
        return -1;
    }
    return fd;
}

onk_runlog *onk_runlog_open(const onk_logspec *spec, char *why, size_t n)
{
    onk_runlog *l = calloc(1, sizeof *l);
    if (!l) { snprintf(why, n, "out of memory"); return NULL; }
    l->fd = -1;
    pthread_mutex_init(&l->write_lock, NULL);
    if (copy_spec(l, spec)) goto oom;
    l->n_ss = spec->prog->n_subsystems;
    l->csv_path = dupstr(spec->path);
    size_t pl = strlen(spec->path);
    l->json_path = malloc(pl + 6);
    l->tmp_path = malloc(pl + 10);
    l->col_pos = calloc(spec->n_cols ? spec->n_cols : 1, sizeof *l->col_pos);
    l->spans = calloc(spec->n_cols ? spec->n_cols : 1, sizeof *l->spans);
    if (!l->csv_path || !l->json_path || !l->tmp_path || !l->col_pos || !l->spans) goto oom;
    snprintf(l->json_path, pl + 6, "%s.json", spec->path);
    snprintf(l->tmp_path, pl + 10, "%s.json.tmp", spec->path);
    /* a row: time, cycle, steps, then the columns' bytes, gathered in spans */
    l->head_bytes = 16u + 4u * ((l->n_ss + 1u) & ~1u);
    uint32_t pos = 0;
    for (uint32_t i = 0; i < spec->n_cols; i++) {
        uint32_t es = onk_type_size(spec->cols[i].type);
        pos = (pos + es - 1) / es * es;
        l->col_pos[i] = pos;
        span *last = l->n_spans ? &l->spans[l->n_spans - 1] : NULL;
        if (last && last->src + last->bytes == spec->cols[i].offset && last->dst + last->bytes == pos)
            last->bytes += es;
        else
            l->spans[l->n_spans++] = (span){ spec->cols[i].offset, pos, es };
        pos += es;
    }
    l->row_bytes = l->head_bytes + pos;
    uint32_t cap = 64;
    while (cap < 65536 && (uint64_t)cap * 2 * (l->row_bytes + 8) <= ROW_RING_BYTES) cap *= 2;
    l->out = malloc(OUTBUF + 2 * row_text_max(l));
    if (!l->out || onk_ring_init(&l->rows, l->row_bytes, cap) || onk_ring_init(&l->trans, sizeof(trans_rec), TRANS_CAP) ||
        onk_ring_init(&l->msgs, sizeof(msg_rec), MSG_CAP) || onk_logops_init(l))
        goto oom;
    int regular = 0;
    l->fd = onk_log_open_file(spec->path, spec->allow_special, &regular, why, n);
    if (l->fd < 0) {
        free_log(l);
        return NULL;
    }
    l->no_meta = !regular;
    l->regular = regular;
    put_header(l);
    out_write(l);
    l->rows_in_file = 0; /* the header is not a row */
    onk_logmeta_write(l, 0);
    if (l->write_failed || l->meta_errno) {
        snprintf(why, n, "cannot write log file %s: %s", l->write_failed ? spec->path : l->json_path,
                 strerror(l->write_failed ? l->write_errno : l->meta_errno));
        free_log(l);
        return NULL;
    }
    if (pthread_create(&l->thread, NULL, log_thread, l) != 0) {
        snprintf(why, n, "cannot start the thread of log file %s", spec->path);
        free_log(l);
        return NULL;
    }
    l->thread_ok = 1;
    return l;
oom:
    snprintf(why, n, "out of memory");
    free_log(l);
    return NULL;
}

/* Room in ring r, or NULL: without drop_when_full, wait for the log's
 * thread to make it. */
static uint8_t *claim(onk_runlog *l, ring *r, uint64_t *pos)
{
    uint8_t *slot;
    const struct timespec nap = { 0, 20000 };
    while (!(slot = onk_ring_claim(r, pos)) && !l->spec.drop_when_full && l->thread_ok && !atomic_load(&l->quit))
        nanosleep(&nap, NULL);
    return slot;
}

void onk_runlog_row(onk_runlog *l, uint64_t t_ns, uint64_t cycle, const int32_t *steps, const uint8_t *base)
{
    uint64_t pos;
    uint8_t *rec = claim(l, &l->rows, &pos);
    if (!rec) {
        if (atomic_fetch_add(&l->dropped, 1) == 0) atomic_store(&l->first_dropped, cycle);
        return;
    }
    memcpy(rec, &t_ns, 8);
    memcpy(rec + 8, &cycle, 8);
    memcpy(rec + 16, steps, 4u * l->n_ss);
    uint8_t *data = rec + l->head_bytes;
    for (uint32_t i = 0; i < l->n_spans; i++)
        memcpy(data + l->spans[i].dst, base + l->spans[i].src, l->spans[i].bytes);
    onk_ring_publish(&l->rows, pos);
}

void onk_runlog_note(onk_runlog *l, const onk_note *note)
{
    uint64_t pos;
    if (note->kind == ONK_NOTE_OPERATOR) {
        onk_logops_note(l, note);
    } else if (note->kind == ONK_NOTE_TRANSITION) {
        trans_rec *t = (trans_rec *)claim(l, &l->trans, &pos);
        if (!t) { atomic_fetch_add(&l->lost_notes, 1); return; }
        *t = (trans_rec){ note->subsystem, note->from, note->to, note->tick, note->t_ns };
        onk_ring_publish(&l->trans, pos);
    } else {
        msg_rec *m = (msg_rec *)claim(l, &l->msgs, &pos);
        if (!m) { atomic_fetch_add(&l->lost_notes, 1); return; }
        m->subsystem = note->subsystem;
        m->tick = note->tick;
        m->t_ns = note->t_ns;
        snprintf(m->text, sizeof m->text, "%s", note->text ? note->text : "");
        onk_ring_publish(&l->msgs, pos);
    }
}

int onk_runlog_failed(const onk_runlog *l) { return atomic_load(&l->failed); }

void onk_runlog_crash_flush(onk_runlog *l, const char *reason)
{
    size_t i = 0;
    for (; reason && reason[i] && i + 1 < sizeof l->crash_reason; i++) l->crash_reason[i] = reason[i];
    l->crash_reason[i] = 0;
    atomic_store(&l->crash_req, 1);
    const struct timespec ms = { 0, 1000000 };
    for (int k = 0; k < 1000 && !atomic_load(&l->crash_done) && l->thread_ok; k++) nanosleep(&ms, NULL);
}

int onk_runlog_sync(onk_runlog *l)
{
    pthread_mutex_lock(&l->write_lock);
    drain(l);
    pthread_mutex_unlock(&l->write_lock);
    return atomic_load(&l->failed) ? -1 : 0;
}

void onk_runlog_flush(onk_runlog *l)
{
    struct timespec dl;
    clock_gettime(CLOCK_REALTIME, &dl);
    dl.tv_sec += 1;
    if (pthread_mutex_timedlock(&l->write_lock, &dl) != 0) return;
    drain(l);
    l->ended = 1;
    l->exit_code = -1;
    snprintf(l->reason, sizeof l->reason, "ended at once: the rows up to here are whole");
    onk_logmeta_write(l, 0);
    /* kept locked: no row after this one (the process ends now) */
}

int onk_runlog_close(onk_runlog *l, int exit_code, const char *reason, double end_s, char *why, size_t n)
{
    if (!l) return 0;
    atomic_store(&l->quit, 1);
    if (l->thread_ok) pthread_join(l->thread, NULL);
    l->thread_ok = 0;
    drain(l);
    l->ended = 1;
    l->exit_code = exit_code;
    snprintf(l->reason, sizeof l->reason, "%s", reason ? reason : "");
    l->end_s = end_s;
    onk_logmeta_write(l, 1);
    for (int k = 0; k < 2 && !l->no_meta; k++) { /* the metadata's space written ahead, no longer needed */
        char tmp[4096];
        snprintf(tmp, sizeof tmp, "%s.%d", l->tmp_path, k);
        unlink(tmp);
    }
    int rc = 0;
    if (close(l->fd) != 0 && !l->write_failed) {
        l->write_failed = 1;
        l->write_errno = errno;
    }
    l->fd = -1;
    if (l->write_failed) {
        snprintf(why, n, "writing the log file %s failed (%s): it is incomplete from row %llu", l->csv_path,
                 strerror(l->write_errno), (unsigned long long)l->failed_at);
        rc = -1;
    } else if (l->meta_errno) {
        snprintf(why, n, "cannot write the metadata file %s: %s", l->json_path, strerror(l->meta_errno));
        rc = -1;
    } else if (atomic_load(&l->dropped)) {
        snprintf(why, n, "the log file %s lacks %llu rows that came faster than they could be written",
                 l->csv_path, (unsigned long long)atomic_load(&l->dropped));
        rc = -1;
    }
    free_log(l);
    return rc;
}
