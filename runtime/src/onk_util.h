/*
 * onk_util.h - small helpers every part of the runtime uses: element
 * sizes and values, times, digits (onk_util.c).
 */
#ifndef ONK_UTIL_H
#define ONK_UTIL_H

#include "onika.h"

#include <stddef.h>

uint32_t onk_type_size(onk_type t);                       /* 0: not a type */
double onk_elem_as_double(onk_type t, const void *p, uint32_t i);
const char *onk_type_name(onk_type t);                    /* "double", ... */
uint64_t onk_mono_ns(void);                               /* CLOCK_MONOTONIC */
size_t onk_put_u64(char *p, uint64_t v);                  /* digits; count */
/* "%.6f" of ns / 1e9 (integer arithmetic where it can); returns length */
size_t onk_put_time(char *p, size_t cap, uint64_t ns);

/* A number as a person writes one in decimal: [+-]digits[.digits][e[+-]digits],
 * the whole of s[0..len) (len < 0: up to the NUL), nothing around it: no
 * space, no hex, no inf or nan.  0, or ONK_NUM_FORM (not such a number),
 * ONK_NUM_BIG (beyond a double), ONK_NUM_TINY (not 0, but it would be
 * stored as 0 or lose digits: below 2.2e-308). */
enum { ONK_NUM_OK = 0, ONK_NUM_FORM = -1, ONK_NUM_BIG = -2, ONK_NUM_TINY = -3 };
int onk_strict_number(const char *s, long len, double *out);

/* "SIGINT", "SIGSEGV", ...; "a signal" for others.  Async-signal-safe. */
const char *onk_signal_name(int sig);
/* s at p[0..cap), cut; returns its length.  Async-signal-safe. */
size_t onk_put_str(char *p, size_t cap, const char *s);

static inline double onk_ns_to_s(uint64_t ns) { return (double)ns / 1e9; }

/* Task t is one of job j's tasks. */
static inline int onk_task_in_job(const onk_job *j, uint32_t t)
{
    for (uint32_t i = 0; i < j->n_tasks; i++)
        if (j->tasks[i] == t) return 1;
    return 0;
}

#endif
