/*
 * onk_watchdog.h - the monitor thread (onk_watchdog.c).
 */
#ifndef ONK_WATCHDOG_H
#define ONK_WATCHDOG_H

#include "onk_internal.h"

void onk_watchdog_start(onk_rt *rt);  /* before the first Init            */
void onk_watchdog_stop(onk_rt *rt);   /* after the last Kill              */

#endif
