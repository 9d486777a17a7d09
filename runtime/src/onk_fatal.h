/*
 * onk_fatal.h - the end of a program that cannot shut down in order
 * (onk_fatal.c): fatal signals and exit() called by a module.
 */
#ifndef ONK_FATAL_H
#define ONK_FATAL_H

#include "onk_internal.h"

/* Install the handlers of SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT and
 * the exit() check (once, in onk_main). */
void onk_fatal_install(void);
/* The runtime (and its run log, or NULL) that a fatal end reports on;
 * onk_fatal_watch(NULL, NULL) when it has shut down. */
void onk_fatal_watch(onk_rt *rt, onk_runlog *log);
/* The operator's socket file (--serve), removed at a fatal end; NULL: none. */
void onk_fatal_socket(const char *path);

#endif
