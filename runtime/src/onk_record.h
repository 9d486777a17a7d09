/*
 * onk_record.h - run logs of a running program (onk_record.c): the
 * program's --log built from the tables and the lengths known after
 * start-up, the run logs that tasks open (onika.h, MODULE SERVICES), and
 * the names of elements.
 */
#ifndef ONK_RECORD_H
#define ONK_RECORD_H

#include "onk_internal.h"

/* A run log of the state variables named in `vars` (comma-separated; NULL:
 * all), after onk_rt_start: the variables that change are columns, the
 * constants go to the metadata.  Its rows come from the sink (the caller
 * connects onk_runlog_row); `failed` is told when a write fails (onk_logspec).
 * NULL with why[n] on failure. */
onk_runlog *onk_record_open(onk_rt *rt, const char *path, const char *vars, void (*failed)(void *, const char *),
                            void *failed_user, char *why, size_t n);

/* Index of the state variable named s[0..len), or -1. */
int onk_find_var(const onk_program *p, const char *s, size_t len);

#endif
