/*
 * onk_util.c - small helpers: element types (onika.h, TABLES: onk_type),
 * the routines' onk_fail and the pure helpers of the ENTRY POINTS section
 * (onk_postcond_holds, onk_task_state_name), clocks and digits.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_util.h"
#include "onk_internal.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The only global of the runtime (onika.h, THREADS, "Signals"): the
 * front end's handler sets it, and every thread reads it.  A lock-free
 * atomic int, so the handler, on whichever thread the signal is delivered
 * to, may set it. */
atomic_int onk_signal_received = 0;

/* The subsystem whose thread this is (NULL: the calling thread of start-up
 * and shutdown), for the crash handler's "which task was running". */
_Thread_local onk_ss_rt *onk_tls_ss = NULL;

uint32_t onk_type_size(onk_type t)
{
    switch (t) {
    case ONK_BOOL: return 1;
    case ONK_I32: return 4;
    case ONK_I64: return 8;
    case ONK_F32: return 4;
    case ONK_F64: return 8;
    case ONK_U32: return 4;
    }
    return 0;
}

const char *onk_type_name(onk_type t)
{
    switch (t) {
    case ONK_BOOL: return "bool";
    case ONK_I32: return "int32";
    case ONK_I64: return "int64";
    case ONK_F32: return "float";
    case ONK_F64: return "double";
    case ONK_U32: return "uint32";
    }
    return "?";
}

double onk_elem_as_double(onk_type t, const void *p, uint32_t i)
{
    switch (t) {
    case ONK_BOOL: { uint8_t v; memcpy(&v, (const uint8_t *)p + i, 1); return v; }
    case ONK_I32: { int32_t v; memcpy(&v, (const uint8_t *)p + 4u * i, 4); return v; }
    case ONK_I64: { int64_t v; memcpy(&v, (const uint8_t *)p + 8u * i, 8); return (double)v; }
    case ONK_F32: { float v; memcpy(&v, (const uint8_t *)p + 4u * i, 4); return v; }
    case ONK_F64: { double v; memcpy(&v, (const uint8_t *)p + 8u * i, 8); return v; }
    case ONK_U32: { uint32_t v; memcpy(&v, (const uint8_t *)p + 4u * i, 4); return v; }
    }
    return 0.0;
}

int onk_fail(onk_ctx *ctx, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, ap);
    va_end(ap);
    return ONK_ERR;
}

int onk_postcond_holds(const onk_postcond *pc, double v)
{
    switch (pc->op) {
    case ONK_OP_TRUE: return v != 0.0;
    case ONK_OP_EQ: return v == pc->value;
    case ONK_OP_NE: return v != pc->value;
    case ONK_OP_LT: return v < pc->value;
    case ONK_OP_LE: return v <= pc->value;
    case ONK_OP_GT: return v > pc->value;
    case ONK_OP_GE: return v >= pc->value;
    }
    return 0;
}

const char *onk_task_state_name(onk_task_state s)
{
    switch (s) {
    case ONK_TS_NOT_CREATED: return "not-created";
    case ONK_TS_CREATED: return "created";
    case ONK_TS_OFF: return "off";
    case ONK_TS_ON: return "on";
    case ONK_TS_ERROR: return "error";
    }
    return "?";
}

uint64_t onk_mono_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* Decimal digits of v at p; returns their count. */
size_t onk_put_u64(char *p, uint64_t v)
{
    char tmp[20];
    size_t n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    for (size_t i = 0; i < n; i++) p[i] = tmp[n - 1 - i];
    return n;
}

/* A whole number of microseconds below 1e17 ns is written with integer
 * arithmetic: the same digits as "%.6f" of ns / 1e9 (the double is then
 * within 1e-8 s of the decimal value), without the cost of printf.
 * cap >= 32. */
size_t onk_put_time(char *p, size_t cap, uint64_t ns)
{
    if (ns % 1000u == 0 && ns < 100000000000000000ull) {
        char *s = p;
        s += onk_put_u64(s, ns / 1000000000u);
        *s++ = '.';
        uint64_t us = (ns / 1000u) % 1000000u;
        for (int d = 5; d >= 0; d--) {
            s[d] = (char)('0' + us % 10u);
            us /= 10u;
        }
        return (size_t)(s + 6 - p);
    }
    int n = snprintf(p, cap, "%.6f", onk_ns_to_s(ns));
    return n < 0 ? 0 : (size_t)n < cap ? (size_t)n : cap - 1;
}

int onk_strict_number(const char *s, long len, double *out)
{
    size_t n = len < 0 ? strlen(s) : (size_t)len, i = 0, digits = 0, nonzero = 0;
    char buf[128];
    if (n == 0 || n >= sizeof buf) return n ? ONK_NUM_BIG : ONK_NUM_FORM;
    if (s[i] == '+' || s[i] == '-') i++;
    for (; i < n && s[i] >= '0' && s[i] <= '9'; i++) digits++, nonzero |= s[i] != '0';
    if (i < n && s[i] == '.')
        for (i++; i < n && s[i] >= '0' && s[i] <= '9'; i++) digits++, nonzero |= s[i] != '0';
    if (!digits) return ONK_NUM_FORM;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t e = ++i;
        if (i < n && (s[i] == '+' || s[i] == '-')) i++, e++;
        while (i < n && s[i] >= '0' && s[i] <= '9') i++;
        if (i == e) return ONK_NUM_FORM;
    }
    if (i != n) return ONK_NUM_FORM;
    memcpy(buf, s, n);
    buf[n] = 0;
    errno = 0;
    double v = strtod(buf, NULL);
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1)) return ONK_NUM_BIG;
    if (nonzero && fabs(v) < DBL_MIN) return ONK_NUM_TINY;
    *out = v;
    return ONK_NUM_OK;
}

const char *onk_signal_name(int sig)
{
    switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    }
    return "a signal";
}

size_t onk_put_str(char *p, size_t cap, const char *s)
{
    size_t n = 0;
    while (s && s[n] && n + 1 < cap) {
        p[n] = s[n];
        n++;
    }
    return n;
}
