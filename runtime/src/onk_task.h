/*
 * onk_task.h - the task life cycle (onk_task.c): routine calls between the
 * watchdog's marks, state variable transfers, the non-finite check, and
 * Init/On/Cycle/Off/Kill/Error/Clear with their state changes.
 *
 * The cycle pass's path (copy-in, Cycle, check, copy-out) is inline here,
 * so that the job file's tick loop calls no function for it; its slow
 * branches are the functions below.
 */
#ifndef ONK_TASK_H
#define ONK_TASK_H

#include "onk_internal.h"
#include "onk_util.h"

#include <string.h>

static inline uint32_t onk_task_index(const onk_rt *rt, const onk_task_rt *ts)
{
    return (uint32_t)(ts - rt->tasks);
}

/* The subsystem's current job (its current step's; not when done). */
static inline const onk_job *onk_cur_job(const onk_ss_rt *ss)
{
    return &ss->def->jobs[ss->def->steps[ss->step].job];
}

/* The subsystem's current time in seconds (computed once per tick). */
static inline double onk_ss_time_s(onk_ss_rt *ss)
{
    if (ss->time_tick != ss->tick + 1) {
        ss->time_s = onk_ns_to_s(ss->tick * ss->def->tick_ns);
        ss->time_tick = ss->tick + 1;
    }
    return ss->time_s;
}

/* The copy entries [c, end) in (global -> local, in = 1) or out, as one
 * complete set under the table lock; `shared` is rt->table_shared (read
 * once by the caller: it does not change after start-up). */
static inline void onk_copy_range(onk_rt *rt, const onk_copy *c, const onk_copy *end, int in, int shared)
{
    if (c == end) return;
    if (shared) pthread_mutex_lock(&rt->lock);
    if (in)
        for (; c < end; c++) memcpy(c->l, c->g, c->bytes);
    else
        for (; c < end; c++) memcpy(c->g, c->l, c->bytes);
    if (shared) pthread_mutex_unlock(&rt->lock);
}

/* Routine f (routine r, ONK_R_*) of task ts, between the watchdog's marks:
 * while it runs, ts->wd holds the number of this entry and the routine (the
 * watchdog thread times how long it stays the same with its own clock: no
 * clock call here). */
static inline int onk_call_marked(onk_task_rt *ts, int r, onk_fn f)
{
    ts->ctx.errmsg[0] = 0;
    atomic_store_explicit(&ts->wd, (++ts->wd_entries << 3) | (uint64_t)r, memory_order_relaxed);
    int rc = f(&ts->ctx) == ONK_OK ? ONK_OK : ONK_ERR;
    atomic_store_explicit(&ts->wd, 0, memory_order_relaxed);
    return rc;
}

/* Does a float slot in [f, f32) (doubles) or [f32, end) (floats) hold a
 * NaN or an infinity (every exponent bit set)?  No branch per element:
 * (bits & EXP) + the exponent's lowest bit carries into the sign bit
 * exactly when every exponent bit is set; every slot has n >= 1. */
static inline int onk_run_nonfinite(const onk_fchk *f, const onk_fchk *f32, const onk_fchk *end)
{
    const uint64_t E = 0x7ff0000000000000ull, L = 0x0010000000000000ull;
    uint64_t bad = 0;
    for (; f < f32; f++) {
        const uint8_t *p = f->p, *pe = p + 8u * (f->n & ~1u);
        for (; p < pe; p += 16) {
            uint64_t b[2];
            memcpy(b, p, 16);
            bad |= ((b[0] & E) + L) | ((b[1] & E) + L);
        }
        if (f->n & 1u) {
            uint64_t b;
            memcpy(&b, p, 8);
            bad |= (b & E) + L;
        }
    }
    uint32_t bad32 = 0;
    for (; f < end; f++) {
        const uint8_t *p = f->p, *pe = p + 4u * f->n;
        do {
            uint32_t b;
            memcpy(&b, p, 4);
            bad32 |= (b & 0x7f800000u) + 0x00800000u;
        } while ((p += 4) < pe);
    }
    return ((bad >> 63) | (bad32 >> 31)) != 0;
}

/* Routine r of task ts through the module table: a NULL routine returns
 * ONK_OK, or ONK_ERR for Error (not recovered); with --trace every call
 * but Cycle is printed; in real time a Cycle longer than the task's period
 * is an overrun. */
int onk_task_call(onk_rt *rt, onk_task_rt *ts, int r);
/* After a Cycle that failed (rc) or left a non-finite output: Error, and
 * the checked copy-out if it recovered. */
void onk_task_cycle_trouble(onk_rt *rt, onk_task_rt *ts, int rc);

/* Copy-in, Cycle, copy-out of the ON task of run entry r at its
 * subsystem's tick `tick` (time_s seconds).  The common case (Cycle
 * returns ONK_OK with finite outputs) stays on this short path. */
static inline void onk_task_cycle(onk_rt *rt, const onk_run *r, uint64_t tick, double time_s, int shared)
{
    onk_task_rt *ts = r->ts;
    ts->ctx.tick = tick;
    ts->ctx.time_s = time_s;
    onk_copy_range(rt, r->in, r->in_end, 1, shared);
    ts->cycles++;
    int rc = r->cycle ? onk_call_marked(ts, ONK_R_CYCLE, r->cycle) : onk_task_call(rt, ts, ONK_R_CYCLE);
    if (rc == ONK_OK && !onk_run_nonfinite(r->f64, r->f32, r->f_end)) {
        onk_copy_range(rt, r->out, r->out_end, 0, shared);
        ts->cycled_in_job = 1;
    } else {
        onk_task_cycle_trouble(rt, ts, rc);
    }
}

/* The same, with the Cycle timed (the operator's status, simulated clock:
 * one tick in ONK_TIME_EVERY; a timed Cycle costs two clock reads). */
#define ONK_TIME_EVERY 64u
void onk_task_cycle_timed(onk_rt *rt, const onk_run *r, uint64_t tick, double time_s, int shared);

/* Create (Init) task t: resolve lengths, in-consts in, Init, out-consts
 * out.  Returns 0, or -1 after printing why (Kill already called if Init
 * failed; ctx.errmsg and init_failed say which).  Takes life_lock. */
int onk_task_create(onk_rt *rt, uint32_t t);
void onk_task_on(onk_rt *rt, onk_task_rt *ts);     /* CREATED/OFF -> ON   */
void onk_task_off(onk_rt *rt, onk_task_rt *ts);    /* ON -> OFF           */
void onk_task_kill(onk_rt *rt, onk_task_rt *ts);   /* any -> NOT_CREATED  */
int onk_task_clear(onk_rt *rt, onk_task_rt *ts);   /* ERROR -> OFF: 1     */

/* A task's period in ns (aperiodic: its subsystem's tick). */
uint64_t onk_period_ns(const onk_rt *rt, const onk_task_rt *ts);

/* Current value of the length variable lv in the global table. */
int64_t onk_len_value(onk_rt *rt, int32_t lv);
/* Values given to modifier slot m (1 = all elements) fit its length. */
int onk_mod_len_ok(const onk_task_rt *ts, uint32_t m);

extern const char *const onk_routine_name[8]; /* by ONK_R_*: "Init", ...  */

#endif
