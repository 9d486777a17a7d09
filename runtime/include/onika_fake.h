/*
 * onika_fake.h - a hand-built onk_ctx for a module's unit test: it calls the
 * module's routines directly, without the runtime loop (C11 and C++17).
 * `onika test MODULE` builds a module's test_NAME.c (or .cpp) with it, the
 * module's sources and its generated NAME.ports.h (`onika new module` writes
 * one to start from).
 *
 * A fake task has up to FAKE_PORTS ports of FAKE_CAP doubles each and up to
 * FAKE_MODS modifier slots of FAKE_MCAP values.  Every port starts zeroed,
 * with the port_len given to fake_new (the element count the runtime would
 * resolve); a test sets individual lengths in f->plen[i] and modifier
 * lengths in f->mlen[i], modifier values in f->mval[i][j] (numbers, as
 * onk_mod returns them) and strings in f->mstr[i].  P(f, i), I32(f, i) and
 * U8(f, i) are port i's elements as double, int32 and bool (uint8).
 *
 * Checks: CHECK(cond), NEAR(a, b, tol) and CHECK_STR(haystack, needle)
 * count passes and failures; a test program ends with `return
 * fake_report();`, which prints "N passed, M failed" and returns the exit
 * status (0 when none failed).
 */
#ifndef ONIKA_FAKE_H
#define ONIKA_FAKE_H

#include "onika.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FAKE_PORTS 16
#define FAKE_CAP 1024
#define FAKE_MODS 8
#define FAKE_MCAP 16

static int fake_passed, fake_failed;

#define CHECK(c)                                                                  \
    do {                                                                          \
        if (c) {                                                                  \
            fake_passed++;                                                        \
        } else {                                                                  \
            fake_failed++;                                                        \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #c);                  \
        }                                                                         \
    } while (0)

/* |a - b| <= tol (NaN fails). */
#define NEAR(a, b, tol)                                                           \
    do {                                                                          \
        double near_a_ = (a), near_b_ = (b), near_t_ = (tol);                     \
        if (fabs(near_a_ - near_b_) <= near_t_) {                                 \
            fake_passed++;                                                        \
        } else {                                                                  \
            fake_failed++;                                                        \
            printf("FAIL %s:%d: %s = %.17g, expected %s = %.17g (tol %g)\n",      \
                   __FILE__, __LINE__, #a, near_a_, #b, near_b_, near_t_);        \
        }                                                                         \
    } while (0)

/* The string s contains sub. */
#define CHECK_STR(s, sub)                                                         \
    do {                                                                          \
        const char *cs_s_ = (s), *cs_sub_ = (sub);                                \
        if (cs_s_ && strstr(cs_s_, cs_sub_)) {                                    \
            fake_passed++;                                                        \
        } else {                                                                  \
            fake_failed++;                                                        \
            printf("FAIL %s:%d: \"%s\" does not contain \"%s\"\n", __FILE__,      \
                   __LINE__, cs_s_ ? cs_s_ : "(null)", cs_sub_);                  \
        }                                                                         \
    } while (0)

typedef struct fake {
    onk_ctx c;
    double buf[FAKE_PORTS][FAKE_CAP];
    void *ptr[FAKE_PORTS];
    uint32_t plen[FAKE_PORTS];
    double mval[FAKE_MODS][FAKE_MCAP];
    const double *mptr[FAKE_MODS];
    uint32_t mlen[FAKE_MODS];
    const char *mstr[FAKE_MODS];
    onk_task task;
} fake;

/* The runtime's global reconfiguring flag, as the fake tasks see it. */
#ifdef __cplusplus
static onk_atomic_int fake_reconf_flag{0};
static inline void fake_set_reconfiguring(int v) { fake_reconf_flag.store(v); }
#else
static onk_atomic_int fake_reconf_flag = 0;
static inline void fake_set_reconfiguring(int v) { atomic_store(&fake_reconf_flag, v); }
#endif

/* A zeroed fake task: np ports of len elements, nm modifiers of 1 value,
 * period dt (s). Free with free(). */
static inline fake *fake_new(uint32_t np, uint32_t nm, uint32_t len, double dt)
{
    fake *f = (fake *)calloc(1, sizeof *f);
    if (!f) {
        printf("out of memory\n");
        exit(2);
    }
    for (int i = 0; i < FAKE_PORTS; i++) {
        f->ptr[i] = f->buf[i];
        f->plen[i] = len;
    }
    for (int i = 0; i < FAKE_MODS; i++) {
        f->mptr[i] = f->mval[i];
        f->mlen[i] = 1;
    }
    f->task.name = "unit";
    f->c.port = f->ptr;
    f->c.port_len = f->plen;
    f->c.n_ports = np;
    f->c.mod = f->mptr;
    f->c.mod_len = f->mlen;
    f->c.mod_str = f->mstr;
    f->c.n_mods = nm;
    f->c.task = &f->task;
    f->c.reconfiguring = &fake_reconf_flag;
    f->c.dt_s = dt;
    return f;
}

static inline double *P(fake *f, int i) { return f->buf[i]; }
static inline int32_t *I32(fake *f, int i) { return (int32_t *)(void *)f->buf[i]; }
static inline uint8_t *U8(fake *f, int i) { return (uint8_t *)(void *)f->buf[i]; }

/* The message contains no newline (the runtime reports one-line errors). */
static inline int one_line(const char *s) { return strchr(s, '\n') == NULL && strchr(s, '\r') == NULL; }

/* Set the time of tick n of a subsystem with a base tick of tick_ns. */
static inline void fake_tick(fake *f, unsigned long long n, unsigned long long tick_ns)
{
    f->c.tick = n;
    f->c.time_s = (double)(n * tick_ns) / 1e9;
}

static inline int fake_report(void)
{
    printf("%d passed, %d failed\n", fake_passed, fake_failed);
    return fake_failed != 0;
}

#endif /* ONIKA_FAKE_H */
