/*
 * onk_exec.h - the executive's threads (onk_exec.c).
 */
#ifndef ONK_EXEC_H
#define ONK_EXEC_H

#include "onk_internal.h"

/* After start-up: one thread per subsystem, idle until onk_rt_step or
 * onk_rt_run.  ONK_RUNNING, or ONK_EXIT_STARTUP. */
int onk_exec_start_threads(onk_rt *rt);

#endif
