/*
 * onk_say.h - what the executive prints and reports (onk_say.c): lines on
 * the output and error streams, job transitions recorded on the tick path,
 * and the notes (transitions, messages) that go to the sink and the run
 * logs of tasks.
 */
#ifndef ONK_SAY_H
#define ONK_SAY_H

#include "onk_internal.h"

/* "[t=1.234000 s, cycle 617] arm: " for subsystem ss at tick `tick`, into
 * line[cap]; returns its length (< cap), or -1. */
int onk_say_prefix(char *line, size_t cap, const onk_ss_rt *ss, uint64_t tick);

/* One line "[t=..., cycle N] arm: ..." of subsystem ss at its current tick
 * (fmt ends with a newline) on rt->out or rt->err, written with one stdio
 * call.  A line on err is also a message note (onk_observer.note). */
void onk_ss_say(FILE *f, const onk_ss_rt *ss, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* The transition of subsystem ss from step `from` (-1: start) to step `to`
 * (n_steps: done) at its current tick: recorded on the tick path (no I/O),
 * written out with the next flush. */
void onk_record_transition(onk_rt *rt, onk_ss_rt *ss, int32_t from, int32_t to);

/* Flush `out` if lines are pending (the recorded transitions first). */
void onk_out_sync(onk_rt *rt);
/* The same, for a caller that holds rt->out_lock. */
void onk_out_flush_locked(onk_rt *rt);

/* A note to the observer and to every run log of a task; the caller holds
 * rt->out_lock. */
void onk_notify(onk_rt *rt, const onk_note *note);

#endif
