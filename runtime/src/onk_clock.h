/*
 * onk_clock.h - the real-time clock (onk_clock.c): absolute sleeps,
 * lateness and overruns, and their statistics.
 */
#ifndef ONK_CLOCK_H
#define ONK_CLOCK_H

#include "onk_internal.h"

/* The common time origin of every subsystem's ticks (threads idle). */
void onk_rt_set_t0(onk_rt *rt);
/* Sleep until t0 + t_ns; record subsystem ss's lateness.  Returns -1,
 * without recording, if a signal arrived or a stop was requested first. */
int onk_ss_wait(onk_rt *rt, onk_ss_rt *ss, uint64_t t_ns);
/* After a tick: an overrun if the work ended after the next tick's time. */
void onk_ss_after_tick(onk_rt *rt, onk_ss_rt *ss, uint64_t next_ns);
/* At shutdown (threads stopped): the lateness and overrun lines on err. */
void onk_rt_stats(onk_rt *rt);

#endif
