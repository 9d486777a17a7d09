/*
 * check.h - the runtime tests' harness (test_main.c, test_serve.c): each
 * test is a function making CHECKs; a test with no CHECK is a failure.
 */
#ifndef ONK_TEST_CHECK_H
#define ONK_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int t_checks, t_failed;

static __attribute__((unused)) void check_(int ok, const char *what, const char *file, int line)
{
    t_checks++;
    if (!ok) {
        t_failed++;
        fprintf(stderr, "  %s:%d: CHECK failed: %s\n", file, line, what);
    }
}
static __attribute__((unused)) void check_int_(long long a, long long b, const char *ea, const char *eb, const char *file, int line)
{
    t_checks++;
    if (a != b) {
        t_failed++;
        fprintf(stderr, "  %s:%d: CHECK failed: %s == %s (%lld vs %lld)\n", file, line, ea, eb, a, b);
    }
}
static __attribute__((unused)) void check_dbl_(double a, double b, const char *ea, const char *eb, const char *file, int line)
{
    t_checks++;
    if (!(fabs(a - b) <= 1e-12 * (1 + fabs(b)))) {
        t_failed++;
        fprintf(stderr, "  %s:%d: CHECK failed: %s == %s (%.17g vs %.17g)\n", file, line, ea, eb, a, b);
    }
}
static __attribute__((unused)) void check_str_(const char *a, const char *b, const char *ea, const char *file, int line)
{
    t_checks++;
    if (strcmp(a, b) != 0) {
        t_failed++;
        fprintf(stderr, "  %s:%d: CHECK failed: %s is\n    \"%s\"\n  expected\n    \"%s\"\n", file, line, ea, a, b);
    }
}
static __attribute__((unused)) void check_has_(const char *hay, const char *needle, int want, const char *ea, const char *file, int line)
{
    t_checks++;
    if ((hay && strstr(hay, needle) != NULL) != want) {
        t_failed++;
        fprintf(stderr, "  %s:%d: CHECK failed: %s %s \"%s\"; it is:\n%s\n", file, line, ea,
                want ? "contains" : "does not contain", needle, hay ? hay : "(null)");
    }
}
#define CHECK(c) check_(!!(c), #c, __FILE__, __LINE__)
#define CHECK_INT(a, b) check_int_((long long)(a), (long long)(b), #a, #b, __FILE__, __LINE__)
#define CHECK_DBL(a, b) check_dbl_((a), (b), #a, #b, __FILE__, __LINE__)
#define CHECK_STR(a, b) check_str_((a), (b), #a, __FILE__, __LINE__)
#define CHECK_HAS(hay, s) check_has_((hay), (s), 1, #hay, __FILE__, __LINE__)
#define CHECK_LACKS(hay, s) check_has_((hay), (s), 0, #hay, __FILE__, __LINE__)


/* One test of a test program. */
typedef struct { const char *name; void (*fn)(void); } onk_test;

/* Run every test (reset, if not NULL, before each), one line each, then
 * "N passed, M failed"; the exit status. */
static __attribute__((unused)) int run_tests(const onk_test *tests, size_t n, void (*reset)(void))
{
    int passed = 0, failed = 0;
    for (size_t i = 0; i < n; i++) {
        t_checks = t_failed = 0;
        if (reset) reset();
        tests[i].fn();
        if (t_checks == 0) {
            t_failed++;
            fprintf(stderr, "  test asserts nothing\n");
        }
        if (t_failed) failed++; else passed++;
        printf("%s - %s (%d checks)\n", t_failed ? "FAIL" : "ok", tests[i].name, t_checks);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

#endif
