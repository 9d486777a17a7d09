/*
 * onk_say.c - the executive's lines and notes (onika.h, THREADS:
 * "Messages"; JOBS, STEPS, RECONFIGURATION: the transition lines).
 *
 * Job transitions are recorded on the tick path as small records
 * (onk_record_transition) and formatted into lines of `out` by whoever
 * flushes: the watchdog thread within its poll period, the end of every
 * onk_rt_step / onk_rt_run, the end of the instant that recorded them when
 * no watchdog thread runs, any line to `err` first (so that both streams
 * sent to one file keep their order), shutdown and a watchdog trip.  Other
 * lines to `out` are written at once, after the records before them (one
 * stdio call per line, under out_lock, so lines of different threads never
 * interleave within a line).  Each transition, as it is written, and each
 * message line on `err` is also a note for the sink and the run logs.
 */
#include "onk_say.h"
#include "onk_log.h"
#include "onk_util.h"

#include <stdarg.h>
#include <string.h>

int onk_say_prefix(char *line, size_t cap, const onk_ss_rt *ss, uint64_t tick)
{
    uint64_t ns = tick * ss->def->tick_ns;
    const char *name = ss->def->name;
    size_t nl = strlen(name);
    if (nl + 80 >= cap) {
        int n = snprintf(line, cap, "[t=%.6f s, cycle %llu] %s: ", onk_ns_to_s(ns), (unsigned long long)tick, name);
        if (n < 0) return -1;
        return (size_t)n < cap ? n : (int)cap - 1; /* cut: the caller still ends the line */
    }
    char *p = line;
    memcpy(p, "[t=", 3);
    p += 3;
    p += onk_put_time(p, 40, ns);
    memcpy(p, " s, cycle ", 10);
    p += 10;
    p += onk_put_u64(p, tick);
    *p++ = ']';
    *p++ = ' ';
    memcpy(p, name, nl);
    p += nl;
    *p++ = ':';
    *p++ = ' ';
    return (int)(p - line);
}

void onk_notify(onk_rt *rt, const onk_note *note)
{
    if (rt->sink.note) rt->sink.note(rt->sink.user, note);
    int n = atomic_load(&rt->n_modlogs);
    for (int i = 0; i < n; i++)
        if (rt->modlogs[i]) onk_runlog_note(rt->modlogs[i], note);
}

/* The line "[t=..., cycle N] arm: from -> to" of record r of subsystem
 * ss, into line[cap] (cap >= 64); returns its length, newline included. */
static size_t transition_line(char *line, size_t cap, const onk_ss_rt *ss, const onk_trans *r)
{
    const onk_subsystem *d = ss->def;
    const char *from = r->from < 0 ? "start" : d->jobs[d->steps[r->from].job].name;
    const char *to = (uint32_t)r->to >= d->n_steps ? "done" : d->jobs[d->steps[r->to].job].name;
    int n = onk_say_prefix(line, cap, ss, r->tick);
    size_t lf = strlen(from), lt = strlen(to);
    if (n < 0) n = 0;
    if ((size_t)n + lf + lt + 6 > cap - 1) { /* a long name: cut, still one line */
        int m = snprintf(line + n, cap - (size_t)n, "%s -> %s", from, to);
        size_t len = m < 0 ? (size_t)n : (size_t)n + (size_t)m;
        if (len > cap - 2) len = cap - 2;
        line[len++] = '\n';
        return len;
    }
    char *p = line + n;
    memcpy(p, from, lf);
    p += lf;
    memcpy(p, " -> ", 4);
    p += 4;
    memcpy(p, to, lt);
    p += lt;
    *p++ = '\n';
    return (size_t)(p - line);
}

/* Under out_lock: every recorded transition of every subsystem, in the
 * order of their times (then subsystem index), as lines on `out`, and as
 * notes. */
static void write_transitions(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    for (;;) {
        onk_ss_rt *best = NULL;
        uint64_t best_ns = 0;
        for (uint32_t s = 0; s < p->n_subsystems; s++) {
            onk_ss_rt *ss = &rt->ss[s];
            uint64_t tail = atomic_load_explicit(&ss->trans_tail, memory_order_relaxed);
            if (tail == atomic_load_explicit(&ss->trans_head, memory_order_acquire)) continue;
            uint64_t ns = ss->trans[tail % ONK_TRANS_CAP].tick * ss->def->tick_ns;
            if (!best || ns < best_ns) best = ss, best_ns = ns;
        }
        if (!best) return;
        uint64_t tail = atomic_load_explicit(&best->trans_tail, memory_order_relaxed);
        const onk_trans *r = &best->trans[tail % ONK_TRANS_CAP];
        char line[1024];
        size_t len = transition_line(line, sizeof line, best, r);
        fwrite(line, 1, len, rt->out);
        onk_note note = { .kind = ONK_NOTE_TRANSITION, .subsystem = best->index, .tick = r->tick,
                          .t_ns = r->tick * best->def->tick_ns, .from = r->from, .to = r->to, .text = NULL };
        onk_notify(rt, &note);
        atomic_store_explicit(&best->trans_tail, tail + 1, memory_order_release);
    }
}

static void out_line(onk_rt *rt, const char *line, size_t len)
{
    pthread_mutex_lock(&rt->out_lock);
    write_transitions(rt); /* the lines recorded before this one first */
    fwrite(line, 1, len, rt->out);
    atomic_store_explicit(&rt->out_pending, 1, memory_order_relaxed);
    pthread_mutex_unlock(&rt->out_lock);
}

/* Write out the recorded transitions and flush `out`, under out_lock
 * (held by the caller).  out_pending is set after every record pushed and
 * every line written, and cleared here before the records are read: a
 * record pushed meanwhile leaves it set for the next flush. */
void onk_out_flush_locked(onk_rt *rt)
{
    if (!atomic_exchange(&rt->out_pending, 0)) return;
    write_transitions(rt);
    fflush(rt->out);
}

void onk_out_sync(onk_rt *rt)
{
    if (!atomic_load_explicit(&rt->out_pending, memory_order_relaxed)) return;
    pthread_mutex_lock(&rt->out_lock);
    onk_out_flush_locked(rt);
    pthread_mutex_unlock(&rt->out_lock);
}

void onk_ss_say(FILE *f, const onk_ss_rt *ss, const char *fmt, ...)
{
    char line[ONK_LINE_MAX];
    int n = onk_say_prefix(line, sizeof line, ss, ss->tick);
    if (n < 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line + n, sizeof line - (size_t)n, fmt, ap);
    va_end(ap);
    size_t len = strlen(line);
    if (len == sizeof line - 1) line[len - 1] = '\n'; /* cut: still one line */
    onk_rt *rt = ss->rt;
    if (f == rt->out) {
        out_line(rt, line, len);
        return;
    }
    if (f == rt->err) {
        /* the lines before it first; notes go out under out_lock (a run log
         * of a task is closed under it) */
        pthread_mutex_lock(&rt->out_lock);
        onk_out_flush_locked(rt);
        line[len - 1] = 0; /* the note's text: no prefix, no newline */
        onk_note note = { .kind = ONK_NOTE_MESSAGE, .subsystem = ss->index, .tick = ss->tick,
                          .t_ns = ss->tick * ss->def->tick_ns, .from = -1, .to = -1, .text = line + n };
        onk_notify(rt, &note);
        pthread_mutex_unlock(&rt->out_lock);
        line[len - 1] = '\n';
    }
    fputs(line, f);
}

/* A full ring is written out by its producer, so no line is ever dropped. */
void onk_record_transition(onk_rt *rt, onk_ss_rt *ss, int32_t from, int32_t to)
{
    uint64_t head = atomic_load_explicit(&ss->trans_head, memory_order_relaxed);
    if (head - atomic_load_explicit(&ss->trans_tail, memory_order_acquire) >= ONK_TRANS_CAP) {
        pthread_mutex_lock(&rt->out_lock);
        write_transitions(rt); /* flushed with the next flush: out_pending is set below */
        pthread_mutex_unlock(&rt->out_lock);
    }
    onk_trans *r = &ss->trans[head % ONK_TRANS_CAP];
    r->tick = ss->tick;
    r->from = from;
    r->to = to;
    atomic_store_explicit(&ss->trans_head, head + 1, memory_order_release);
    atomic_store_explicit(&rt->out_pending, 1, memory_order_relaxed);
}
