/*
 * onk_watchdog.h - the monitor thread (onk_watchdog.c).
 */
#ifndef ONK_WATCHDOG_H
#define ONK_WATCHDOG_H

#include "onk_internal.h"

void onk_watchdog_start(onk_rt *rt);  /* before the first Init            */
void onk_watchdog_stop(onk_rt *rt);   /* after the last Kill              */

/* Which routine this thread was in, from the watchdog's marks: "task pid
 * (subsystem arm), in its Cycle routine, at t=1.234000 s, cycle 617", or
 * where the executive was.  Async-signal-safe (for a crash handler): reads
 * atomics and plain fields, formats by hand.  Returns the length. */
size_t onk_rt_where(const onk_rt *rt, char *buf, size_t cap);

#endif
