/*
 * test_main.c - unit tests of the Onika runtime, with a tiny harness:
 * each test is a function making CHECKs; a test with no CHECK is a failure.
 * Prints "N passed, M failed" last and exits non-zero if M > 0.
 * Run from runtime/build (the Makefile does): CSV logs are written there.
 */
#define _POSIX_C_SOURCE 200809L
#include "stub.h"
#include "ports/stamp_checker.ports.h" /* the test-only modules called directly */
#include "ports/stamp_writer.ports.h"
#include "onk_log.h"
#include "onk_record.h"
#include "onk_internal.h" /* onk_signal_received: cleared between tests */

#include <math.h>
#include <stdint.h>
#include <pthread.h>
#include <time.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

/* ------------------------------------------------------------------ */
/* harness                                                             */
/* ------------------------------------------------------------------ */

#include "check.h"

/* ------------------------------------------------------------------ */
/* running programs                                                    */
/* ------------------------------------------------------------------ */

static char g_out[1 << 20], g_err[65536];

static void slurp(FILE *f, char *buf, size_t cap)
{
    fflush(f);
    rewind(f);
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = 0;
    fclose(f);
}

/* Split "a b c" into argv (argv[0] = "onk_test"); no quoting. */
static int split(const char *args, char *store, size_t cap, char **argv, int max)
{
    int argc = 0;
    argv[argc++] = "onk_test";
    snprintf(store, cap, "%s", args);
    for (char *tok = strtok(store, " "); tok && argc < max; tok = strtok(NULL, " "))
        argv[argc++] = tok;
    argv[argc] = NULL;
    return argc;
}

/* Run onk_main_io; stdout/stderr land in g_out/g_err. */
static int run_main(const onk_program *p, const char *args)
{
    char store[1024], *argv[64];
    int argc = split(args, store, sizeof store, argv, 63);
    FILE *out = tmpfile(), *err = tmpfile();
    if (!out || !err) { perror("tmpfile"); exit(2); }
    int rc = onk_main_io(p, argc, argv, out, err);
    slurp(out, g_out, sizeof g_out);
    slurp(err, g_err, sizeof g_err);
    return rc;
}

/* Step API: build a runtime from args; its streams are read by mk_done. */
static FILE *g_sout, *g_serr;
static onk_rt *mk(const onk_program *p, const char *args)
{
    static char store[1024]; /* cfg and the runtime keep pointers into it */
    static char *argv[64];
    static onk_config cfg;
    int argc = split(args, store, sizeof store, argv, 63);
    g_sout = tmpfile();
    g_serr = tmpfile();
    if (onk_parse_args(p, argc, argv, &cfg, g_serr)) return NULL;
    int code;
    onk_rt *rt = onk_rt_new(p, &cfg, g_sout, g_serr, &code);
    g_rt = rt;
    return rt;
}
/* Build a runtime or fail the current test. */
#define MK(rt, prog, args)                                            \
    onk_rt *rt = mk((prog), (args));                                  \
    CHECK(rt != NULL);                                                \
    if (!rt) { slurp(g_serr, g_err, sizeof g_err); fprintf(stderr, "%s", g_err); return; }

/* A run log of a step-API runtime, as onk_main connects one (after
 * onk_rt_start); mk_done closes it. */
static onk_runlog *g_log;
static const char *g_log_path;
static int log_started(void *u, onk_rt *rt)
{
    char why[256];
    (void)u;
    g_log = onk_record_open(rt, g_log_path, NULL, NULL, NULL, why, sizeof why);
    return g_log ? 0 : -1;
}
static void log_row(void *u, const onk_row *r) { (void)u; onk_runlog_row(g_log, r->t_ns, r->cycle, r->step, r->table); }
static void log_note(void *u, const onk_note *n) { (void)u; if (g_log) onk_runlog_note(g_log, n); }
static void attach_log(onk_rt *rt, const char *path) /* before onk_rt_start */
{
    g_log_path = path;
    onk_observer o = { .started = log_started, .row = log_row, .note = log_note };
    onk_rt_observe(rt, &o);
}

static void mk_done(onk_rt *rt)
{
    onk_rt_shutdown(rt);
    if (g_log) {
        char why[256];
        CHECK_INT(onk_runlog_close(g_log, 0, "done", 0, why, sizeof why), 0);
        g_log = NULL;
    }
    onk_rt_free(rt);
    g_rt = NULL;
    slurp(g_sout, g_out, sizeof g_out);
    slurp(g_serr, g_err, sizeof g_err);
}
static int run_steps(onk_rt *rt, int max)
{
    int rc = ONK_RUNNING;
    for (int i = 0; i < max && rc == ONK_RUNNING; i++)
        rc = onk_rt_step(rt);
    return rc;
}
static int64_t var_i64(const onk_rt *rt, uint32_t v)
{
    int64_t x;
    memcpy(&x, onk_rt_var(rt, v), sizeof x);
    return x;
}
static double var_f64(const onk_rt *rt, uint32_t v, uint32_t i)
{
    double x;
    memcpy(&x, (const double *)onk_rt_var(rt, v) + i, sizeof x);
    return x;
}

static char *read_file(const char *path)
{
    static char buf[65536];
    FILE *f = fopen(path, "r");
    if (!f) { buf[0] = 0; return buf; }
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

/* The n-th line (0-based) of text, without its newline. */
static const char *line_of(const char *text, int n)
{
    static char buf[1024];
    const char *p = text;
    for (int i = 0; i < n && p; i++) {
        p = strchr(p, '\n');
        if (p) p++;
    }
    if (!p) return "";
    size_t len = strcspn(p, "\n");
    snprintf(buf, sizeof buf, "%.*s", (int)len, p);
    return buf;
}
static int count_lines(const char *text)
{
    int n = 0;
    for (const char *p = text; *p; p++) n += *p == '\n';
    return n;
}

/* ------------------------------------------------------------------ */
/* tests: prog_basic (consts, copy semantics, divisor, events, order)  */
/* ------------------------------------------------------------------ */

static const char *basic_trace =
    "prod.init cons.init fol_before.init cnt.init fol_after.init slow.init waiter.init "
    "prod.on cons.on fol_before.on cnt.on fol_after.on slow.on waiter.on "
    "waiter.off slow.off fol_after.off cnt.off fol_before.off cons.off prod.off "
    "waiter.kill slow.kill fol_after.kill cnt.kill fol_before.kill cons.kill prod.kill ";

static void test_init_order_and_reverse_shutdown(void)
{
    CHECK_INT(run_main(&prog_basic, ""), ONK_EXIT_DONE);
    /* init and on follow init_order (prod, cons, ...), not the task index
     * order (cons is task 0); off and kill run it in reverse. */
    CHECK_STR(g_trace, basic_trace);
}

static void test_in_const_sees_producer(void)
{
    MK(rt, &prog_basic, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(g_probe.cons_ndof, 3);
    CHECK_DBL(g_probe.cons_gain, 2.5);
    CHECK_INT(g_probe.cons_qlen, 3);         /* q[NDOF] resolved to 3 */
    CHECK_INT(onk_rt_var_count(rt, BV_Q), 3);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_DBL(var_f64(rt, BV_Q, 0), 2.5);
    CHECK_DBL(var_f64(rt, BV_Q, 2), 7.5);
    CHECK_DBL(var_f64(rt, BV_Q, 3), 0.0);    /* beyond NDOF: never copied */
    mk_done(rt);
}

static void test_set_changes_const_and_length(void)
{
    MK(rt, &prog_basic, "--set prod.ndof=5 --set prod.gain=4");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_INT(g_probe.cons_ndof, 5);
    CHECK_INT(g_probe.cons_qlen, 5);
    CHECK_DBL(var_f64(rt, BV_Q, 4), 20.0);
    CHECK_DBL(var_f64(rt, BV_Q, 5), 0.0);
    mk_done(rt);
}

static void test_symbolic_length_beyond_capacity(void)
{
    CHECK_INT(run_main(&prog_basic, "--set prod.ndof=9"), ONK_EXIT_STARTUP); /* at start-up */
    CHECK_HAS(g_err, "task cons: cannot create: variable q has length NDOF=9, not in 1..8");
    CHECK_HAS(g_err, "arm: start-up failed: task cons: cannot create: variable q has length NDOF=9, not in 1..8");
    CHECK_HAS(g_err, "onika: basic: start-up error at t=0.000000 s (exit 4)");
    CHECK_LACKS(g_out, "start ->");
    CHECK_STR(g_trace, "prod.init prod.kill ");
}

static void test_symbolic_length_modifier(void)
{
    static const struct { const char *args; uint32_t len; double sum; } ok[] = {
        { "", 3, 6 },                          /* defaults 1,2,3 of capacity 8 */
        { "--set cons.w=5", 3, 15 },           /* one value fills every element */
        { "--set cons.w=4,5,6", 3, 15 },
        { "--set prod.ndof=5", 5, 15 },
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        probes_reset();
        CHECK_INT(run_main(&prog_basic, ok[i].args), ONK_EXIT_DONE);
        CHECK_INT(g_probe.cons_wlen, ok[i].len);
        CHECK_DBL(g_probe.cons_wsum, ok[i].sum);
    }
    probes_reset();
    CHECK_INT(run_main(&prog_basic, "--set cons.w=1,2"), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "arm: task cons: cannot create: modifier w was given 2 values, but NDOF=3");
    CHECK_STR(g_trace, "prod.init prod.kill ");
}

static void test_string_modifier(void)
{
    CHECK_INT(run_main(&prog_objects, ""), ONK_EXIT_DONE);
    CHECK_STR(g_probe.target_label, "home");
    probes_reset();
    CHECK_INT(run_main(&prog_objects, "--set tgt.label=/tmp/arm.xml"), ONK_EXIT_DONE);
    CHECK_STR(g_probe.target_label, "/tmp/arm.xml");
    probes_reset();
    CHECK_INT(run_main(&prog_objects, "--set tgt.goal=7 --mode dynamic"), ONK_EXIT_DONE);
    CHECK_DBL(g_probe.target_init_goal[1], 7);  /* one value fills both elements */
}

static void test_copy_in_copy_out_semantics(void)
{
    MK(rt, &prog_basic, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 3), ONK_RUNNING);      /* ticks 0, 1, 2 */
    CHECK_INT(var_i64(rt, BV_N), 3);
    CHECK_INT(var_i64(rt, BV_SEEN_AFTER), 3);      /* runs after cnt: same tick's value */
    CHECK_INT(var_i64(rt, BV_SEEN_BEFORE), 2);     /* runs before cnt: previous tick's */
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_INT(onk_rt_ticks(rt, 0), 10);
    CHECK_INT(var_i64(rt, BV_N), 10);              /* followers' scribbles (-999) stay local */
    CHECK_INT(var_i64(rt, BV_SEEN_AFTER), 10);
    CHECK_INT(var_i64(rt, BV_SEEN_BEFORE), 9);
    CHECK_INT(g_probe.counter_checks, 14);         /* cnt 10 cycles + slow 4 */
    CHECK_INT(g_probe.counter_violations, 0);      /* global unchanged during Cycle */
    mk_done(rt);
    CHECK_HAS(g_out, "[t=0.090000 s, cycle 9] arm: run -> done\n");
}

static void test_divisor_scheduling(void)
{
    MK(rt, &prog_basic, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_INT(onk_rt_cycles(rt, B_SLOW), 4);       /* divisor 3: ticks 0, 3, 6, 9 */
    CHECK_INT(var_i64(rt, BV_SLOW_N), 4);
    CHECK_INT(onk_rt_cycles(rt, B_CNT), 10);
    mk_done(rt);
}

static void test_aperiodic_var_change(void)
{
    MK(rt, &prog_basic, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    /* job start -> tick 0; slow_n changes at ticks 0, 3, 6 (9 is the last) */
    CHECK_INT(g_probe.waiter_n, 4);
    CHECK_INT(g_probe.waiter_ticks[0], 0);
    CHECK_INT(g_probe.waiter_ticks[1], 1);
    CHECK_INT(g_probe.waiter_ticks[2], 4);
    CHECK_INT(g_probe.waiter_ticks[3], 7);
    mk_done(rt);
}

static void test_set_valid_modifier(void)
{
    CHECK_INT(run_main(&prog_basic, "--set cnt.step=2"), ONK_EXIT_DONE);
    CHECK_HAS(g_out, "[t=0.000000 s, cycle 0] arm: start -> run\n");
    CHECK_HAS(g_out, "[t=0.040000 s, cycle 4] arm: run -> done\n");  /* 2 per tick: 10 at tick 4 */
    CHECK_HAS(g_out, "onika: basic: application complete");
}

static void test_set_errors(void)
{
    static const struct { const char *args, *msg; } cases[] = {
        { "--set nosuch.step=1", "unknown task 'nosuch'" },
        { "--set cnt.nosuch=1", "task 'cnt' has no modifier 'nosuch' (modifiers: step)" },
        { "--set cnt.step=abc", "'abc' is not a number" },
        { "--set cnt.step=1000", "value 1000 out of range [-100, 100] for cnt.step" },
        { "--set cnt.step=1.5", "cnt.step takes integers" },
        { "--set cnt.step", "expected TASK.MODIFIER=VALUE" },
        { "--set cnt.step=1,2", "cnt.step takes 1 value(s)" },
        { "--set prod.gain=", "'' is not a number" },
        { "--set", "--set needs TASK.MODIFIER=VALUE" },
        /* strictly decimal: no hex, no inf or nan, nothing that underflows to 0 */
        { "--set prod.gain=0x10", "'0x10' is not a number (write a decimal number, for example 2.5 or -1e-3)" },
        { "--set prod.gain=inf", "'inf' is not a number" },
        { "--set prod.gain=nan", "'nan' is not a number" },
        { "--set prod.gain=1e999", "'1e999' is not a number" },
        { "--set prod.gain=1e-400", "1e-400 is too small to be stored (it would become 0" },
        { "--set prod.gain=5e-320", "5e-320 is too small to be stored" },
        { "--set prod.gain=1e", "'1e' is not a number" },
        { "--set prod.gain=+-1", "'+-1' is not a number" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        probes_reset();
        CHECK_INT(run_main(&prog_basic, cases[i].args), ONK_EXIT_USAGE);
        CHECK_HAS(g_err, cases[i].msg);
        CHECK_STR(g_trace, "");      /* nothing ran: no task initialized */
    }
    static const char *const spaced[] = { "--set=prod.gain= 5", "--set=prod.gain=5 ", "--set=prod.gain=\t5" };
    for (size_t i = 0; i < 3; i++) {
        char *argv[] = { (char *)"onk_test", (char *)spaced[i], NULL };
        FILE *out = tmpfile(), *err = tmpfile();
        CHECK_INT(onk_main_io(&prog_basic, 2, argv, out, err), ONK_EXIT_USAGE);
        slurp(err, g_err, sizeof g_err);
        fclose(out);
        CHECK_HAS(g_err, "is not a number (write a decimal number");
    }
    CHECK_INT(run_main(&prog_basic, "--set prod.gain=1. --set prod.gain=2.5e-3 --set prod.gain=+.5"), ONK_EXIT_DONE);
    probes_reset();
    CHECK_INT(run_main(&prog_basic, "--set cons.w=1,2,3,4,5,6,7,8,9"), ONK_EXIT_USAGE);
    CHECK_HAS(g_err, "cons.w takes at most 8 value(s)");
    CHECK_INT(run_main(&prog_objects, "--set tgt.goal=1,2,3"), ONK_EXIT_USAGE);
    CHECK_HAS(g_err, "tgt.goal takes 2 value(s)");
    CHECK_STR(g_trace, "");
}

static void test_usage_errors(void)
{
    static const struct { const char *args, *msg; } cases[] = {
        { "--bogus", "unknown option '--bogus'" },
        { "--mode fast", "--mode must be 'static' or 'dynamic'" },
        { "--duration -1", "--duration needs a positive number" },
        { "--duration", "--duration needs a positive number" },
        { "--log-vars n", "--log-vars needs --log" },
        { "--log x.csv --log-vars n,zz", "--log-vars: unknown state variable 'zz'" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        probes_reset();
        CHECK_INT(run_main(&prog_basic, cases[i].args), ONK_EXIT_USAGE);
        CHECK_HAS(g_err, cases[i].msg);
        CHECK_STR(g_trace, "");
    }
    CHECK_INT(run_main(&prog_basic, "--help"), ONK_EXIT_DONE);
    CHECK_HAS(g_out, "usage: onk_test [options]");
    CHECK_STR(g_trace, "");
    CHECK_INT(run_main(&prog_basic, "--log /nonexistent-dir/x.csv"), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "cannot open log file /nonexistent-dir/x.csv");
}

/* The command line through getopt_long: every option in both of its forms
 * gives the same configuration, and each wrong value its own message. */
static int parse(const char *args, onk_config *cfg)
{
    static char store[1024];
    static char *argv[64];
    int argc = split(args, store, sizeof store, argv, 63);
    FILE *err = tmpfile();
    int rc = onk_parse_args(&prog_basic, argc, argv, cfg, err);
    slurp(err, g_err, sizeof g_err);
    return rc;
}

static void test_getopt_parsing(void)
{
    static const char *const forms[2] = {
        "--duration 2.5 --realtime --mode static --log a.csv --log-vars n,q --log-every 3 --set cnt.step=2 "
        "--set prod.gain=1 --stats --report n --watchdog 0.5 --trace",
        "--duration=2.5 --realtime --mode=static --log=a.csv --log-vars=n,q --log-every=3 --set=cnt.step=2 "
        "--set=prod.gain=1 --stats --report=n --watchdog=0.5 --trace",
    };
    for (int f = 0; f < 2; f++) {
        onk_config c;
        CHECK_INT(parse(forms[f], &c), 0);
        CHECK_DBL(c.duration_s, 2.5);
        CHECK_INT(c.realtime, 1);
        CHECK_INT(c.mode, ONK_MODE_STATIC);
        CHECK_STR(c.log_path, "a.csv");
        CHECK_STR(c.log_vars, "n,q");
        CHECK_INT(c.log_every, 3);
        CHECK_INT(c.n_sets, 2);
        CHECK_STR(c.sets[0], "cnt.step=2");
        CHECK_STR(c.sets[1], "prod.gain=1");
        CHECK_INT(c.stats, 1);
        CHECK_STR(c.report_vars, "n");
        CHECK_DBL(c.watchdog_s, 0.5);
        CHECK_INT(c.trace, 1);
        CHECK_INT(c.help, 0);
    }
    onk_config c;
    CHECK_INT(parse("--watchdog 0", &c), 0);       /* 0: off */
    CHECK_DBL(c.watchdog_s, -1);
    CHECK_INT(parse("-h", &c), 0);
    CHECK_INT(c.help, 1);
    CHECK_INT(parse("--dur 3", &c), 0);            /* a prefix that names one option */
    CHECK_DBL(c.duration_s, 3);
    CHECK_INT(parse("", &c), 0);                   /* the defaults */
    CHECK_INT(c.mode, prog_basic.default_mode);
    CHECK_INT(c.log_every, 0);
    static const struct { const char *args, *msg; } bad[] = {
        { "--lo x.csv", "unknown option '--lo'" },                   /* ambiguous: --log, --log-vars, --log-every */
        { "--realtime=1", "unknown option '--realtime=1'" },
        { "stray", "unknown option 'stray'" },
        { "--stats stray", "unknown option 'stray'" },
        { "--log", "--log needs a file name" },
        { "--log=", "--log needs a file name" },
        { "--report", "--report needs a list of variables" },
        { "--log-vars=", "--log-vars needs a list of variables" },
        { "--set", "--set needs TASK.MODIFIER=VALUE" },
        { "--watchdog x", "--watchdog needs a number of seconds (0: off)" },
        { "--watchdog=-1", "--watchdog needs a number of seconds (0: off)" },
        { "--duration 0", "--duration needs a positive number of seconds" },
        { "--duration 1s", "--duration needs a positive number of seconds" },
        { "--mode=", "--mode must be 'static' or 'dynamic'" },
        { "--duration 0x10", "--duration needs a positive number of seconds, in decimal (for example 2.5 or 1e-3), "
                             "not '0x10'" },
        { "--duration=inf", "not 'inf'" },
        { "--duration 1e-400", "not '1e-400'" },
        { "--watchdog 0x1", "--watchdog needs a number of seconds (0: off), in decimal" },
        { "--watchdog=nan", "not 'nan'" },
        { "--log a.csv --log-every 0", "--log-every needs a whole number of ticks, 1 or more" },
        { "--log a.csv --log-every 2.5", "--log-every needs a whole number of ticks, 1 or more" },
        { "--log a.csv --log-every -3", "--log-every needs a whole number of ticks, 1 or more" },
        { "--log-every 2", "--log-every needs --log FILE.csv" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK_INT(parse(bad[i].args, &c), ONK_EXIT_USAGE);
        CHECK_HAS(g_err, bad[i].msg);
    }
}

/* ---- a program of its own for the flag row and a long message ----
 * flagger: d = (its cycles in the job >= at) each Cycle, d = 0 in Off (as
 * joint_traj clears its done flag); shout: Init fails with its `say`. */
static int flagger_on(onk_ctx *c) { c->state = (void *)(uintptr_t)0; return ONK_OK; } /* cycles in the job */
static int flagger_cycle(onk_ctx *c)
{
    uintptr_t n = (uintptr_t)c->state + 1;
    c->state = (void *)n;
    ONK_PORT(c, 0, uint8_t)[0] = n >= (uintptr_t)onk_mod(c, 0, 0);
    return ONK_OK;
}
static int flagger_off(onk_ctx *c) { ONK_PORT(c, 0, uint8_t)[0] = 0; return ONK_OK; }
static int shout_init(onk_ctx *c) { return onk_mod_str(c, 0)[0] ? onk_fail(c, "%s", onk_mod_str(c, 0)) : ONK_OK; }
static const onk_module mod_flagger = { "flagger", NULL, flagger_on, flagger_cycle, flagger_off, NULL, NULL, NULL };
static const onk_module mod_shout = { "shout", shout_init, NULL, NULL, NULL, NULL, NULL, NULL };
static const onk_var fr_vars[] = {
    { .name = "d1", .type = ONK_BOOL, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "d2", .type = ONK_BOOL, .offset = 1, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port fr_p1[] = { { 0, ONK_OUT_VAR } }, fr_p2[] = { { 1, ONK_OUT_VAR } };
static const double fr_three[] = { 3 }, fr_two[] = { 2 };
static const onk_modifier fr_m1[] = { { .name = "at", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = fr_three,
                                        .min = 1, .max = 100 } };
static const onk_modifier fr_m2[] = { { .name = "at", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = fr_two,
                                        .min = 1, .max = 100 } };
static onk_modifier fr_say[] = { { .name = "say", .kind = ONK_MOD_STRING, .count = 1, .len_var = -1, .str_dflt = "" } };
static const onk_task fr_tasks[] = {
    { .name = "f1", .module = &mod_flagger, .ports = fr_p1, .n_ports = 1, .modifiers = fr_m1, .n_modifiers = 1,
      .divisor = 1, .event_var = -1 },
    { .name = "f2", .module = &mod_flagger, .ports = fr_p2, .n_ports = 1, .modifiers = fr_m2, .n_modifiers = 1,
      .divisor = 1, .event_var = -1 },
    { .name = "shout", .module = &mod_shout, .modifiers = fr_say, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const uint32_t fr_order[] = { 0, 1, 2 }, fr_ja[] = { 0, 2 }, fr_jb[] = { 1, 2 };
static const onk_job fr_jobs[] = {
    { .name = "a", .tasks = fr_ja, .n_tasks = 2, .post = { .var = 0, .writer = 0, .op = ONK_OP_TRUE } },
    { .name = "b", .tasks = fr_jb, .n_tasks = 2, .post = { .var = 1, .writer = 1, .op = ONK_OP_TRUE } },
};
static const onk_step fr_steps[] = { { 0, -1 }, { 1, -1 } };
static const onk_subsystem fr_ss[] = { { .name = "arm", .tick_ns = 10000000u, .jobs = fr_jobs, .n_jobs = 2,
                                         .steps = fr_steps, .n_steps = 2 } };
static const onk_program prog_flagrow = {
    .abi_version = ONK_ABI_VERSION, .name = "flagrow", .vars = fr_vars, .n_vars = 2, .table_size = 8,
    .tasks = fr_tasks, .n_tasks = 3, .init_order = fr_order, .subsystems = fr_ss, .n_subsystems = 1,
    .default_mode = ONK_MODE_DYNAMIC,
};

/* The row of the tick whose flag ended a job shows the flag (and the job
 * that ran), although the switch right after it turns the flag off. */
static void test_log_flag_row(void)
{
    for (int mode = 0; mode < 2; mode++) {
        remove("test_flag.csv");
        CHECK_INT(run_main(&prog_flagrow, mode ? "--log test_flag.csv --mode static" : "--log test_flag.csv"),
                  ONK_EXIT_DONE);
        const char *csv = read_file("test_flag.csv");
        CHECK_STR(line_of(csv, 0), "time,cycle,job[arm],d1,d2");
        CHECK_STR(line_of(csv, 3), "0.020000,2,a,1,0");          /* f1's third cycle: a ends here */
        if (mode == 0) {                                           /* dynamic: b cycles from the next tick */
            CHECK_STR(line_of(csv, 4), "0.030000,3,b,0,0");
            CHECK_STR(line_of(csv, 5), "0.040000,4,b,0,1");       /* b ends: its flag, with b */
            CHECK_INT(count_lines(csv), 6);
        } else {                                                   /* static: one reconfiguration tick */
            CHECK_STR(line_of(csv, 4), "0.030000,3,b,0,0");
            CHECK_STR(line_of(csv, 6), "0.050000,5,b,0,1");
            CHECK_INT(count_lines(csv), 7);
        }
        CHECK_HAS(read_file("test_flag.csv.json"), "\"from\": \"a\", \"to\": \"b\"}");
    }
}

/* A message of more than a kilobyte reaches the error stream whole. */
static void test_long_message_whole(void)
{
    static char say[1500];
    memset(say, 'x', sizeof say - 1);
    memcpy(say, "model file '/", 13);
    say[sizeof say - 2] = '\'';
    say[sizeof say - 1] = 0;
    fr_say[0].str_dflt = say;
    CHECK_INT(run_main(&prog_flagrow, ""), ONK_EXIT_STARTUP);
    fr_say[0].str_dflt = "";
    char want[1600];
    snprintf(want, sizeof want, "arm: task shout: init failed: %s (killed, not created)\n", say);
    CHECK_HAS(g_err, want);
    onk_ctx c;
    memset(&c, 0, sizeof c);
    CHECK_INT(onk_fail(&c, "%s", say), ONK_ERR);
    CHECK_INT((long)strlen(c.errmsg), (long)strlen(say));
    CHECK(ONK_ERRMSG_MAX >= 1024);
}

/* A program of N subsystems, each one counter until n >= 2 (tables made
 * here, at run time). */
#define MANY_SS 40
static onk_program *many_subsystems(void)
{
    static onk_var vars[MANY_SS];
    static onk_port ports[MANY_SS];
    static onk_task tasks[MANY_SS];
    static uint32_t order[MANY_SS], job_tasks[MANY_SS];
    static onk_job jobs[MANY_SS];
    static onk_subsystem ss[MANY_SS];
    static char names[MANY_SS][3][16];
    static const onk_step step = { 0, -1 };
    static const double one = 1;
    static const onk_modifier step_mod = { .name = "step", .kind = ONK_MOD_INT, .count = 1, .len_var = -1,
                                           .dflt = &one, .n_dflt = 1, .min = -100, .max = 100 };
    static onk_program prog;
    for (uint32_t i = 0; i < MANY_SS; i++) {
        snprintf(names[i][0], 16, "n%u", i);
        snprintf(names[i][1], 16, "cnt%u", i);
        snprintf(names[i][2], 16, "arm%u", i);
        vars[i] = (onk_var){ .name = names[i][0], .type = ONK_I64, .offset = 8 * i, .capacity = 1, .count = 1,
                             .len_var = -1 };
        ports[i] = (onk_port){ i, ONK_OUT_VAR };
        tasks[i] = (onk_task){ .name = names[i][1], .module = &mod_counter, .subsystem = i, .ports = &ports[i],
                               .n_ports = 1, .modifiers = &step_mod, .n_modifiers = 1, .divisor = 1, .event_var = -1 };
        order[i] = job_tasks[i] = i;
        jobs[i] = (onk_job){ .name = "count", .tasks = &job_tasks[i], .n_tasks = 1,
                             .post = { .var = (int32_t)i, .writer = -1, .op = ONK_OP_GE, .value = 2 } };
        ss[i] = (onk_subsystem){ .name = names[i][2], .tick_ns = 1000000u, .jobs = &jobs[i], .n_jobs = 1,
                                 .steps = &step, .n_steps = 1 };
    }
    prog = (onk_program){ .abi_version = ONK_ABI_VERSION, .name = "many", .vars = vars, .n_vars = MANY_SS,
                          .table_size = 8 * MANY_SS, .tasks = tasks, .n_tasks = MANY_SS, .init_order = order,
                          .subsystems = ss, .n_subsystems = MANY_SS, .default_mode = ONK_MODE_DYNAMIC };
    return &prog;
}

/* Start-up errors come first: when a subsystem's thread cannot be
 * created, no subsystem has been said to start (issue 13, item 6).  The
 * threads are refused by RLIMIT_NPROC, in a child that runs as another
 * user (root is not held to it). */
static void test_no_start_before_every_thread(void)
{
    onk_program *p = many_subsystems();
    CHECK_INT(run_main(p, ""), ONK_EXIT_DONE);                 /* it runs, with its threads */
    CHECK_HAS(g_out, "arm39: start -> count\n");
    if (geteuid() != 0) { printf("    (skipped: needs root to run a child as another user)\n"); return; }
    FILE *out = tmpfile(), *err = tmpfile();
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        struct rlimit one = { 1, 1 };
        if (setgid(65534) != 0 || setuid(65534) != 0 || setrlimit(RLIMIT_NPROC, &one) != 0) _exit(99);
        char *argv[] = { (char *)"many", NULL };
        int rc = onk_main_io(p, 1, argv, out, err);
        fflush(NULL);
        _exit(rc);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    slurp(out, g_out, sizeof g_out);
    slurp(err, g_err, sizeof g_err);
    CHECK(WIFEXITED(st));
    CHECK_INT(WEXITSTATUS(st), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "onika: cannot start the thread of subsystem");
    CHECK_LACKS(g_out, "start ->");
    CHECK_LACKS(g_err, "start ->");
}

static void test_log_csv(void)
{
    remove("test_log.csv");
    CHECK_INT(run_main(&prog_basic, "--log test_log.csv --log-vars n,q,seen_after"), ONK_EXIT_DONE);
    const char *csv = read_file("test_log.csv");
    CHECK_INT(count_lines(csv), 11);   /* header + one row per base tick */
    CHECK_STR(line_of(csv, 0), "time,cycle,job[arm],n,q[0],q[1],q[2],seen_after"); /* --log-vars' order */
    CHECK_STR(line_of(csv, 1), "0.000000,0,run,1,2.5,5,7.5,1");
    CHECK_STR(line_of(csv, 5), "0.040000,4,run,5,2.5,5,7.5,5");
    CHECK_STR(line_of(csv, 10), "0.090000,9,run,10,2.5,5,7.5,10");
    const char *meta = read_file("test_log.csv.json");  /* the constants, once, and the transitions */
    CHECK_HAS(meta, "{\"variable\": \"NDOF\", \"type\": \"uint32\", \"unit\": null, \"value\": 3}");
    CHECK_HAS(meta, "{\"subsystem\": \"arm\", \"time\": 0.090000, \"cycle\": 9, \"from\": \"run\", \"to\": \"done\"}");
    CHECK_HAS(meta, "\"rows\": 10,");
    CHECK_HAS(meta, "\"complete\": true");

    remove("test_log_every.csv");   /* every 4th tick, and the tick that ended the job */
    CHECK_INT(run_main(&prog_basic, "--log test_log_every.csv --log-vars n --log-every 4"), ONK_EXIT_DONE);
    csv = read_file("test_log_every.csv");
    CHECK_INT(count_lines(csv), 5);
    CHECK_STR(line_of(csv, 2), "0.040000,4,run,5");
    CHECK_STR(line_of(csv, 4), "0.090000,9,run,10");

    remove("test_log_all.csv");
    CHECK_INT(run_main(&prog_basic, "--log=test_log_all.csv --set prod.ndof=2"), ONK_EXIT_DONE);
    csv = read_file("test_log_all.csv");
    CHECK_STR(line_of(csv, 0), "time,cycle,job[arm],q[0],q[1],n,seen_after,seen_before,slow_n"); /* no constant */
    CHECK_STR(line_of(csv, 1), "0.000000,0,run,2.5,5,1,1,0,1");
    CHECK_STR(line_of(csv, 4), "0.030000,3,run,2.5,5,4,4,3,2");
}

/* ------------------------------------------------------------------ */
/* tests: reconfiguration (prog_switch)                                */
/* ------------------------------------------------------------------ */

static void test_dynamic_no_cycle_lost(void)
{
    MK(rt, &prog_switch, "--mode dynamic");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(onk_rt_task_state(rt, S_CA), ONK_TS_ON);
    CHECK_INT(onk_rt_task_state(rt, S_CB), ONK_TS_CREATED);  /* union created in advance */
    CHECK_INT(run_steps(rt, 5), ONK_RUNNING);                /* ticks 0..4: na = 5 */
    CHECK_INT(onk_rt_step_index(rt, 0), 1);
    CHECK_INT(onk_rt_task_state(rt, S_CA), ONK_TS_OFF);
    CHECK_INT(onk_rt_task_state(rt, S_CB), ONK_TS_ON);
    CHECK_INT(onk_rt_reconfiguring(rt), 0);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    uint64_t ticks = onk_rt_ticks(rt, 0);
    CHECK_INT(ticks, 10);
    CHECK_INT(var_i64(rt, SV_NA) + var_i64(rt, SV_NB), (int64_t)ticks); /* one counter every tick */
    CHECK_INT(onk_rt_cycles(rt, S_KEEP), 10);
    CHECK_INT(onk_rt_cycles(rt, S_GUARD), 10);
    CHECK_INT(g_probe.guard_flag_cycles, 0);
    CHECK_INT(g_probe.waiter_n, 2);                          /* job-start event, twice */
    CHECK_INT(g_probe.waiter_ticks[1], 5);
    mk_done(rt);
    CHECK_HAS(g_trace, "guard.init keep.init ca.init cb.init starter.init "
                       "guard.on keep.on ca.on starter.on ca.off cb.on starter.off cb.off keep.off guard.off "
                       "starter.kill cb.kill ca.kill keep.kill guard.kill ");
    CHECK_HAS(g_out, "[t=0.000000 s, cycle 0] cell: start -> job_a\n"
                     "[t=0.004000 s, cycle 4] cell: job_a -> job_b\n"
                     "[t=0.009000 s, cycle 9] cell: job_b -> done\n");
}

/* More transitions than a subsystem's ring holds (ONK_TRANS_CAP), faster
 * than the watchdog thread drains it: every line is there, in order. */
static void test_many_transitions_all_written_in_order(void)
{
    many_steps_fill();
    CHECK_INT(run_main(&prog_many_switches, "--mode dynamic"), ONK_EXIT_DONE);
    int lines = 0, in_order = 1;
    long long last = -1;
    for (const char *p = g_out; (p = strstr(p, "cell: ")) != NULL; p++) {
        const char *c = p;
        while (c > g_out && c[-1] != '\n') c--;
        const char *cy = strstr(c, "cycle ");
        long long k = cy && cy < p ? atoll(cy + 6) : -2;
        if (k < last) in_order = 0;
        last = k;
        lines++;
    }
    CHECK_INT(lines, ONK_TEST_MANY_STEPS + 1);   /* start -> job_a, ..., -> done */
    CHECK_INT(in_order, 1);
    CHECK_HAS(g_out, "cell: start -> job_a\n");
    CHECK_HAS(g_out, "cell: job_b -> done\n");
    CHECK_LACKS(g_out, "job_a -> job_a");
}

static void test_static_reconfiguration(void)
{
    MK(rt, &prog_switch, "--mode static");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(onk_rt_task_state(rt, S_CB), ONK_TS_NOT_CREATED);
    CHECK_INT(run_steps(rt, 5), ONK_RUNNING);       /* ticks 0..4; boundary at end of 4 */
    CHECK_INT(onk_rt_step_index(rt, 0), 1);
    CHECK_INT(onk_rt_reconfiguring(rt), 1);         /* raised until tick 5 ends */
    CHECK_INT(onk_rt_task_state(rt, S_CA), ONK_TS_ON);
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);       /* tick 5: the reconfiguration tick */
    CHECK_INT(onk_rt_reconfiguring(rt), 0);
    CHECK_INT(onk_rt_task_state(rt, S_CA), ONK_TS_NOT_CREATED);
    CHECK_INT(onk_rt_task_state(rt, S_CB), ONK_TS_ON);
    CHECK_INT(g_probe.guard_flag_cycles, 1);        /* critical task cycled, saw the flag */
    CHECK_INT(g_probe.guard_flag_tick, 5);
    CHECK_INT(onk_rt_cycles(rt, S_KEEP), 5);        /* non-critical: held during tick 5 */
    CHECK_INT(onk_rt_cycles(rt, S_CB), 0);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    uint64_t ticks = onk_rt_ticks(rt, 0);
    CHECK_INT(ticks, 11);
    CHECK_INT(var_i64(rt, SV_NA) + var_i64(rt, SV_NB), (int64_t)ticks - 1); /* one tick lost */
    CHECK_INT(onk_rt_cycles(rt, S_GUARD), 11);
    CHECK_INT(g_probe.waiter_n, 2);
    CHECK_INT(g_probe.waiter_ticks[1], 6);          /* woken at job start, not critical */
    mk_done(rt);
    CHECK_HAS(g_trace, "guard.init keep.init ca.init starter.init guard.on keep.on ca.on starter.on "
                       "ca.off ca.kill cb.init cb.on ");
    CHECK_HAS(g_out, "[t=0.004000 s, cycle 4] cell: job_a -> job_b\n"
                     "[t=0.010000 s, cycle 10] cell: job_b -> done\n");
}

static void test_postcond_waits_for_writer(void)
{
    CHECK_INT(run_main(&prog_stale, ""), ONK_EXIT_DONE);
    CHECK_HAS(g_out, "[t=0.030000 s, cycle 3] s: a -> b");
    CHECK_HAS(g_out, "[t=0.060000 s, cycle 6] s: b -> done");  /* the counter's first cycle in b */
    CHECK_INT(run_main(&prog_stale_nowriter, ""), ONK_EXIT_DONE);
    CHECK_HAS(g_out, "[t=0.040000 s, cycle 4] s: b -> done");  /* judged on job a's value */
}

static void test_postcond_operators(void)
{
    onk_postcond pc = { .var = 0, .op = ONK_OP_GE, .value = 5 };
    CHECK(onk_postcond_holds(&pc, 5.0));
    CHECK(!onk_postcond_holds(&pc, 4.9));
    pc.op = ONK_OP_GT;
    CHECK(!onk_postcond_holds(&pc, 5.0));
    CHECK(onk_postcond_holds(&pc, 5.1));
    pc.op = ONK_OP_LT;
    CHECK(onk_postcond_holds(&pc, 4.9));
    CHECK(!onk_postcond_holds(&pc, 5.0));
    pc.op = ONK_OP_LE;
    CHECK(onk_postcond_holds(&pc, 5.0));
    CHECK(!onk_postcond_holds(&pc, 5.1));
    pc.op = ONK_OP_EQ;
    CHECK(onk_postcond_holds(&pc, 5.0));
    CHECK(!onk_postcond_holds(&pc, 5.5));
    pc.op = ONK_OP_NE;
    CHECK(!onk_postcond_holds(&pc, 5.0));
    CHECK(onk_postcond_holds(&pc, -5.0));
    pc.op = ONK_OP_TRUE;
    CHECK(!onk_postcond_holds(&pc, 0.0));
    CHECK(onk_postcond_holds(&pc, 1.0));
    CHECK(onk_postcond_holds(&pc, -2.0));
}

/* ------------------------------------------------------------------ */
/* tests: objects                                                      */
/* ------------------------------------------------------------------ */

static void test_object_delivery(const char *mode, double init0, double init1)
{
    char args[64];
    snprintf(args, sizeof args, "--mode %s", mode);
    MK(rt, &prog_objects, args);
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_DBL(g_probe.target_init_goal[0], init0);
    CHECK_DBL(g_probe.target_init_goal[1], init1);
    CHECK_INT(g_probe.target_n_on, 2);             /* Off/On again for the new object */
    CHECK_DBL(g_probe.target_on_goal[0][0], 1);    /* object A */
    CHECK_DBL(g_probe.target_on_goal[0][1], 2);
    CHECK_DBL(g_probe.target_on_goal[1][0], 3);    /* object B */
    CHECK_DBL(g_probe.target_on_goal[1][1], 4);
    CHECK_DBL(var_f64(rt, OV_POS, 0), 3);
    CHECK_DBL(var_f64(rt, OV_POS, 1), 4);
    CHECK_INT(onk_rt_step_index(rt, 0), 2);
    mk_done(rt);
    CHECK_STR(g_trace, "tgt.init tgt.on tgt.off tgt.on tgt.off tgt.kill ");
    CHECK_HAS(g_out, "nav: start -> goto\n");
    CHECK_HAS(g_out, "[t=0.000000 s, cycle 0] nav: goto -> goto\n");
}

static void test_object_delivery_static(void)
{
    test_object_delivery("static", 1, 2);   /* delivered before Init */
    CHECK_HAS(g_out, "[t=0.020000 s, cycle 2] nav: goto -> done\n"); /* + reconfiguration tick */
}

static void test_object_delivery_dynamic(void)
{
    test_object_delivery("dynamic", 0, 0);  /* created in advance with the default */
    CHECK_HAS(g_out, "[t=0.010000 s, cycle 1] nav: goto -> done\n");
}

static void test_object_overrides_set(void)
{
    MK(rt, &prog_objects, "--mode dynamic --set tgt.goal=5,-6");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_DBL(g_probe.target_init_goal[0], 5);     /* --set seen by Init */
    CHECK_DBL(g_probe.target_init_goal[1], -6);
    CHECK_DBL(g_probe.target_on_goal[0][0], 1);    /* the object wins at job start */
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    mk_done(rt);
}

/* ------------------------------------------------------------------ */
/* tests: timeout, duration, errors, signals, tables                   */
/* ------------------------------------------------------------------ */

static void test_job_timeout(void)
{
    MK(rt, &prog_timeout, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 1000), ONK_EXIT_TIMEOUT);
    CHECK_INT(onk_rt_ticks(rt, 0), 6);             /* 6 x 10 ms > 0.05 s */
    mk_done(rt);
    CHECK_HAS(g_err, "[t=0.050000 s, cycle 5] arm: job wait timed out after 0.060000 s (timeout 0.050000 s)");
    CHECK_STR(g_trace, "prod.init cnt.init prod.on cnt.on cnt.off prod.off cnt.kill prod.kill ");

    CHECK_INT(run_main(&prog_timeout, ""), ONK_EXIT_TIMEOUT);
    CHECK_HAS(g_err, "onika: timeout: job timeout at t=0.050000 s (exit 3)");
}

static void test_duration_elapsed(void)
{
    MK(rt, &prog_timeout, "--duration 0.03");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 1000), ONK_EXIT_DURATION);
    CHECK_INT(onk_rt_ticks(rt, 0), 3);             /* ticks at 0, 10, 20 ms */
    mk_done(rt);
    CHECK_HAS(g_err, "--duration 0.03 s elapsed before the application completed: arm in job wait;");
    CHECK_HAS(g_trace, "cnt.kill prod.kill ");
}

static void test_init_error_kills_and_not_created(void)
{
    for (int dyn = 0; dyn < 2; dyn++) {
        probes_reset();
        MK(rt, &prog_initfail, dyn ? "--mode dynamic" : "--mode static");
        CHECK_INT(onk_rt_start(rt), ONK_EXIT_STARTUP); /* at start-up: a start-up error */
        CHECK_INT(onk_rt_task_state(rt, 0), ONK_TS_CREATED);
        CHECK_INT(onk_rt_task_state(rt, 1), ONK_TS_NOT_CREATED);
        CHECK_INT(onk_rt_task_state(rt, 2), ONK_TS_NOT_CREATED);   /* never reached */
        CHECK_INT(g_probe.badinit_kill_with_state, 1);              /* Kill could free */
        CHECK(onk_rt_task_ctx(rt, 1)->state == NULL);
        onk_rt_shutdown(rt);
        CHECK_INT(onk_rt_task_state(rt, 0), ONK_TS_NOT_CREATED);
        mk_done(rt);
        CHECK_STR(g_trace, "c1.init bad.init bad.kill c1.kill ");
        CHECK_HAS(g_err, "arm: task bad: init failed: no device on port 3 (killed, not created)");
        CHECK_HAS(g_err, "arm: start-up failed: task bad: init failed: no device on port 3");
        CHECK_LACKS(g_out, "start ->");                             /* before any transition */
    }
    CHECK_INT(run_main(&prog_initfail, ""), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "onika: initfail: start-up error at t=0.000000 s (exit 4)");
}

static void test_error_recovered(void)
{
    MK(rt, &prog_errfail, "--set fl.fail_at=3 --set fl.recover=true");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 4), ONK_RUNNING);
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ON);    /* continues */
    CHECK_INT(g_probe.flaky_errors, 1);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_INT(onk_rt_cycles(rt, E_FLAKY), 10);
    CHECK_INT(var_i64(rt, 1), 10);                           /* outputs kept flowing */
    mk_done(rt);
    CHECK_HAS(g_err, "[t=0.030000 s, cycle 3] arm: task fl: cycle error: sensor glitch at tick 3 (recovered)");
    CHECK_HAS(g_trace, "fl.error ");
}

static void test_error_unrecovered_fails_job(void)
{
    MK(rt, &prog_errfail, "--set fl.fail_at=3");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_ERROR);
    CHECK_INT(onk_rt_ticks(rt, 0), 4);
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ERROR);
    CHECK_INT(onk_rt_task_state(rt, E_CNT), ONK_TS_ON);
    CHECK_STR(onk_rt_task_ctx(rt, E_FLAKY)->errmsg, "sensor glitch at tick 3");
    mk_done(rt);
    /* suspended task is not turned off, but it is killed */
    CHECK_STR(g_trace, "cnt.init fl.init cnt.on fl.on fl.error cnt.off fl.kill cnt.kill ");
    CHECK_HAS(g_err, "arm: task fl: cycle error: sensor glitch at tick 3 (not recovered, task suspended)");
    CHECK_HAS(g_err, "[t=0.030000 s, cycle 3] arm: job work failed: task fl: sensor glitch at tick 3");
    CHECK_INT(run_main(&prog_errfail, "--set fl.fail_at=3"), ONK_EXIT_ERROR);
}

static void test_error_clear_policy(void)
{
    MK(rt, &prog_errclear, "--set fl.fail_at=3 --set fl.clear_after=2");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 4), ONK_RUNNING);                /* ticks 0..3 */
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ERROR);
    CHECK_INT(g_probe.flaky_clears, 0);
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);                /* tick 4: clear check fails */
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ERROR);
    CHECK_INT(g_probe.flaky_clears, 1);
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);                /* tick 5: fails again */
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ERROR);
    CHECK_INT(onk_rt_cycles(rt, E_FLAKY), 4);                /* not cycled while in error */
    /* ticks 4, 5 were hold ticks: only critical tasks cycle (cnt is not) */
    CHECK_INT(onk_rt_cycles(rt, E_CNT), 4);
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);                /* tick 6: passes -> off -> on */
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ON);
    CHECK_INT(g_probe.flaky_clears, 3);
    CHECK_INT(onk_rt_cycles(rt, E_FLAKY), 5);                /* cycled again in tick 6 */
    CHECK_INT(onk_rt_cycles(rt, E_CNT), 5);                  /* and the job runs fully again */
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);            /* n >= 10 two ticks later than without holds */
    CHECK_INT(onk_rt_cycles(rt, E_FLAKY), 10);
    CHECK_INT(onk_rt_ticks(rt, 0), 12);
    mk_done(rt);
    CHECK_HAS(g_trace, "fl.error fl.clear fl.clear fl.clear fl.on ");
    CHECK_HAS(g_err, "[t=0.060000 s, cycle 6] arm: task fl: error cleared");
}

static void test_error_in_on(void)
{
    MK(rt, &prog_errfail, "--set fl.fail_on=1 --set fl.recover=1");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ON);    /* recovered: on */
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    mk_done(rt);
    CHECK_HAS(g_err, "arm: task fl: on error: cannot enable motor (recovered)");

    probes_reset();
    rt = mk(&prog_errfail, "--set fl.fail_on=1");
    CHECK(rt != NULL);
    if (!rt) return;
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(onk_rt_task_state(rt, E_FLAKY), ONK_TS_ERROR);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_ERROR);           /* job control at end of tick 0 */
    CHECK_INT(onk_rt_ticks(rt, 0), 1);
    CHECK_INT(onk_rt_cycles(rt, E_FLAKY), 0);
    mk_done(rt);
    CHECK_STR(g_trace, "cnt.init fl.init cnt.on fl.on fl.error cnt.off fl.kill cnt.kill ");
    CHECK_HAS(g_err, "[t=0.000000 s, cycle 0] arm: job work failed: task fl: cannot enable motor");
}

static void test_both_ports(void)
{
    MK(rt, &prog_both, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(g_probe.mirror_init_x, 100);   /* out-both initial value, in-both at init */
    CHECK_INT(var_i64(rt, 0), 100);
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);
    CHECK_INT(var_i64(rt, 0), 101);          /* and every cycle */
    CHECK_INT(var_i64(rt, 1), 101);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);
    CHECK_INT(onk_rt_ticks(rt, 0), 3);
    CHECK_INT(var_i64(rt, 1), 103);
    mk_done(rt);
}

static void test_two_subsystems(void)
{
    remove("test_two.csv");
    MK(rt, &prog_two, "");
    attach_log(rt, "test_two.csv");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 5), ONK_RUNNING);        /* t = 0, 10, 20, 25, 30 ms */
    CHECK_INT(onk_rt_ticks(rt, 0), 4);
    CHECK_INT(onk_rt_ticks(rt, 1), 2);
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);        /* t = 40 ms: arm done */
    CHECK_INT(onk_rt_step_index(rt, 0), 1);
    CHECK_INT(onk_rt_task_state(rt, 0), ONK_TS_OFF);
    CHECK_INT(onk_rt_task_state(rt, 1), ONK_TS_ON);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);    /* t = 50 ms: grip done too */
    CHECK_INT(onk_rt_ticks(rt, 0), 5);
    CHECK_INT(onk_rt_ticks(rt, 1), 3);
    mk_done(rt);
    CHECK_HAS(g_out, "[t=0.040000 s, cycle 4] arm: reach -> done\n");
    CHECK_HAS(g_out, "[t=0.050000 s, cycle 2] grip: close -> done\n");
    const char *csv = read_file("test_two.csv");
    CHECK_INT(count_lines(csv), 8);                  /* header + 7 executive steps */
    CHECK_STR(line_of(csv, 0), "time,cycle,job[arm],job[grip],n,m");
    CHECK_STR(line_of(csv, 4), "0.025000,3,reach,close,3,2");
    CHECK_STR(line_of(csv, 7), "0.050000,6,done,close,5,3"); /* the job that ran in the tick */
}

static void test_signals_orderly_shutdown(void)
{
    CHECK_INT(run_main(&prog_signal, ""), ONK_EXIT_SIGINT);
    CHECK_STR(g_trace, "cnt.init sig.init cnt.on sig.on sig.off cnt.off sig.kill cnt.kill ");
    CHECK_HAS(g_err, "onika: stopped by SIGINT at t=0.003000 s");
    probes_reset();
    CHECK_INT(run_main(&prog_signal, "--set sig.sig=15 --set sig.at=7"), ONK_EXIT_SIGTERM);
    CHECK_HAS(g_err, "stopped by SIGTERM at t=0.007000 s");
    CHECK_STR(g_trace, "cnt.init sig.init cnt.on sig.on sig.off cnt.off sig.kill cnt.kill ");
}

static pthread_t g_main_thread;
static void *send_sigterm_later(void *arg)
{
    (void)arg;
    struct timespec d = { 0, 30 * 1000 * 1000 };
    nanosleep(&d, NULL);
    pthread_kill(g_main_thread, SIGTERM); /* interrupts clock_nanosleep */
    return NULL;
}

static void test_external_signal_realtime(void)
{
    pthread_t th;
    g_main_thread = pthread_self();
    CHECK_INT(pthread_create(&th, NULL, send_sigterm_later, NULL), 0);
    /* 1 ms ticks, never completes by itself: only the signal stops it */
    int rc = run_main(&prog_signal, "--realtime --set sig.at=1000000");
    pthread_join(th, NULL);
    CHECK_INT(rc, ONK_EXIT_SIGTERM);
    CHECK_HAS(g_err, "onika: stopped by SIGTERM at t=");
    CHECK_HAS(g_err, "onika: realtime: ");
    CHECK_STR(g_trace, "cnt.init sig.init cnt.on sig.on sig.off cnt.off sig.kill cnt.kill ");
}

static void test_bad_tables(void)
{
    CHECK_INT(run_main(&prog_badabi, ""), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "generated for runtime ABI 99, this runtime is ABI 4");
    CHECK_INT(run_main(&prog_badofs, ""), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "variable m: bytes 8..16 outside table of 12 bytes");
    CHECK_STR(g_trace, "");
}

static void test_realtime_clock(void)
{
    CHECK_INT(run_main(&prog_basic, "--realtime --set cnt.step=2"), ONK_EXIT_DONE); /* 5 x 10 ms */
    CHECK_HAS(g_err, "onika: realtime: 5 ticks, ");
    CHECK_HAS(g_err, " overruns, lateness mean ");
    CHECK_HAS(g_err, ", p99 ");
    CHECK_HAS(g_out, "[t=0.040000 s, cycle 4] arm: run -> done\n");
}

/* ------------------------------------------------------------------ */
/* tests: parallel subsystems (a thread each)                          */
/* ------------------------------------------------------------------ */

static int64_t var_i32(const onk_rt *rt, uint32_t v)
{
    int32_t x;
    memcpy(&x, onk_rt_var(rt, v), sizeof x);
    return x;
}

/* 10 ms and 25 ms subsystems, two jobs each: transitions at the same
 * simulated times as a sequential executive gives, every run; neither
 * subsystem ever sees the other ahead of or behind the lockstep bounds. */
static void test_lockstep_two_subsystems(void)
{
    for (int run = 0; run < 20; run++) {
        probes_reset();
        remove("test_lockstep.csv");
        CHECK_INT(run_main(&prog_lockstep, "--log test_lockstep.csv --stats"), ONK_EXIT_DONE);
        CHECK_HAS(g_out, "[t=0.000000 s, cycle 0] a: start -> reach\n");
        CHECK_HAS(g_out, "[t=0.000000 s, cycle 0] b: start -> close\n");
        CHECK_HAS(g_out, "[t=0.040000 s, cycle 4] a: reach -> lift\n");
        CHECK_HAS(g_out, "[t=0.050000 s, cycle 2] b: close -> open\n");
        CHECK_HAS(g_out, "[t=0.110000 s, cycle 11] a: lift -> done\n");
        CHECK_HAS(g_out, "[t=0.175000 s, cycle 7] b: open -> done\n");
        CHECK_HAS(g_out, "onika: stats: subsystem a: 12 ticks\n");
        CHECK_HAS(g_out, "onika: stats: subsystem b: 8 ticks\n");
        CHECK_HAS(g_out, "onika: lockstep: application complete at t=0.175000 s (exit 0)");
        CHECK_INT(g_probe.lag_checks[0], 12);   /* a_lag cycled on every tick of a */
        CHECK_INT(g_probe.lag_checks[1], 8);
        CHECK_INT(g_probe.lag_bad[0], 0);       /* never ahead, never behind */
        CHECK_INT(g_probe.lag_bad[1], 0);
        /* one row per instant: 0..110 ms every 10 ms, and 25, 75, 125, 150, 175 */
        const char *csv = read_file("test_lockstep.csv");
        CHECK_INT(count_lines(csv), 18);
        CHECK_STR(line_of(csv, 4), "0.025000,3,reach,close,3,2");
        CHECK_STR(line_of(csv, 17), "0.175000,16,done,open,12,8");
        if (t_failed) break;
    }
}

/* The lockstep bounds checker itself catches a subsystem running ahead. */
static void test_lagcheck_catches_drift(void)
{
    int64_t other = 0;
    void *ports[1] = { &other };
    uint32_t lens[1] = { 1 };
    const double own = 25, oth = 10, total = 100;
    const double *mods[3] = { &own, &oth, &total };
    uint32_t mlen[3] = { 1, 1, 1 };
    onk_task tk = { .name = "lag", .subsystem = 1 };
    onk_ctx c = { .port = ports, .port_len = lens, .n_ports = 1, .mod = mods, .mod_len = mlen, .n_mods = 3,
                  .task = &tk };
    c.tick = 2;  /* t = 50 ms: the 10 ms subsystem has run 5 ticks, maybe 6 */
    other = 5;
    CHECK_INT(lagcheck_cycle(&c), ONK_OK);
    other = 6;
    CHECK_INT(lagcheck_cycle(&c), ONK_OK);
    CHECK_INT(g_probe.lag_bad[1], 0);
    other = 4;   /* behind */
    CHECK_INT(lagcheck_cycle(&c), ONK_OK);
    other = 7;   /* ahead */
    CHECK_INT(lagcheck_cycle(&c), ONK_OK);
    CHECK_INT(g_probe.lag_bad[1], 2);
    CHECK_INT(g_probe.lag_checks[1], 4);
}

/* A service subsystem runs until the others are done, then is stopped: its
 * tasks are turned Off and Killed in the ordinary shutdown; no "done" line. */
static void test_service_stops_when_others_finish(void)
{
    MK(rt, &prog_service, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 1000), ONK_EXIT_DONE);
    CHECK_INT(onk_rt_ticks(rt, 1), 5);         /* arm: ticks 0..4, a_n = 5 at 40 ms */
    CHECK_INT(onk_rt_ticks(rt, 0), 21);        /* world: every 2 ms up to 40 ms, then stopped */
    CHECK_INT(onk_rt_step_index(rt, 0), 0);    /* still in its job */
    CHECK_INT(onk_rt_task_state(rt, 0), ONK_TS_ON);
    CHECK_INT(onk_rt_task_state(rt, 1), ONK_TS_OFF);
    onk_rt_shutdown(rt);
    CHECK_INT(onk_rt_task_state(rt, 0), ONK_TS_NOT_CREATED);
    mk_done(rt);
    CHECK_STR(g_trace, "w_cnt.init a_cnt.init w_cnt.on a_cnt.on a_cnt.off w_cnt.off a_cnt.kill w_cnt.kill ");
    CHECK_HAS(g_out, "[t=0.040000 s, cycle 4] arm: reach -> done\n");
    CHECK_LACKS(g_out, "world: run -> done");

    probes_reset();
    CHECK_INT(run_main(&prog_service, "--stats"), ONK_EXIT_DONE);
    CHECK_HAS(g_out, "onika: service: application complete at t=0.040000 s (exit 0)");
    CHECK_HAS(g_out, "onika: stats: subsystem world: 21 ticks");
    probes_reset();
    CHECK_INT(run_main(&prog_service, "--realtime"), ONK_EXIT_DONE);   /* free-running threads */
    CHECK_HAS(g_out, "arm: reach -> done\n");
    CHECK_HAS(g_err, "onika: realtime: subsystem world: ");
    CHECK_HAS(g_err, "onika: realtime: subsystem arm: 5 ticks, ");
    CHECK_STR(g_trace, "w_cnt.init a_cnt.init w_cnt.on a_cnt.on a_cnt.off w_cnt.off a_cnt.kill w_cnt.kill ");
    probes_reset();
    CHECK_INT(run_main(&prog_service, "--duration 0.03"), ONK_EXIT_DURATION);
    CHECK_HAS(g_err, "elapsed before the application completed: arm in job reach;\n"); /* not the service */
}

static void test_service_watchdog_and_validation(void)
{
    CHECK_INT(run_main(&prog_service_watchdog, ""), ONK_EXIT_TIMEOUT);  /* the arm needs 40 ms */
    CHECK_HAS(g_err, "[t=0.020000 s, cycle 10] world: job run timed out after 0.022000 s (timeout 0.020000 s)");
    CHECK_STR(g_trace, "w_cnt.init a_cnt.init w_cnt.on a_cnt.on a_cnt.off w_cnt.off a_cnt.kill w_cnt.kill ");
    probes_reset();
    CHECK_INT(run_main(&prog_only_service, ""), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "onika: invalid program table: every subsystem is a service subsystem");
    CHECK_STR(g_trace, "");
}

/* Start-up in the global init order: the arm's consumer (subsystem 0)
 * is created after the plant's producer (subsystem 1), all on the calling
 * thread before any subsystem thread starts; each subsystem then cycles on
 * a thread of its own. */
static void test_global_init_order(void)
{
    CHECK_INT(run_main(&prog_xinit, ""), ONK_EXIT_DONE);
    CHECK_HAS(g_trace, "prod.init cons.init where_a.init where_p.init ");
    CHECK_INT(g_probe.cons_ndof, 3);
    CHECK_DBL(g_probe.cons_gain, 2.5);
    CHECK_INT(g_probe.cons_qlen, 3);
    pthread_t me = pthread_self();
    CHECK(pthread_equal(g_probe.where_init_thread[0], me));
    CHECK(pthread_equal(g_probe.where_init_thread[1], me));
    CHECK_INT(g_probe.where_cycles[0], 20);
    CHECK_INT(g_probe.where_cycles[1], 39);      /* 5 ms ticks up to 190 ms */
    CHECK(!pthread_equal(g_probe.where_cycle_thread[0], me));
    CHECK(!pthread_equal(g_probe.where_cycle_thread[1], me));
    CHECK(!pthread_equal(g_probe.where_cycle_thread[0], g_probe.where_cycle_thread[1]));
    CHECK_INT(g_probe.where_moved[0] + g_probe.where_moved[1], 0);
    /* the arm's tasks go Off when it is done; the service's at shutdown */
    CHECK_HAS(g_trace, "cons.on where_a.on prod.on where_p.on where_a.off cons.off "
                       "where_p.off prod.off where_p.kill where_a.kill cons.kill prod.kill ");
}

/* SIGINT raised on a subsystem thread, or SIGTERM sent to the main thread
 * while both subsystems sleep: every thread stops, then the orderly
 * shutdown runs (Off, Kill in reverse init order). */
static void test_signals_two_subsystems(void)
{
    static const char *trace =
        "cnt.init sig.init cnt2.init cnt.on sig.on cnt2.on cnt2.off sig.off cnt.off cnt2.kill sig.kill cnt.kill ";
    CHECK_INT(run_main(&prog_sig2, ""), ONK_EXIT_SIGINT);
    CHECK_STR(g_trace, trace);
    CHECK_HAS(g_err, "onika: stopped by SIGINT at t=0.003000 s");
    probes_reset();
    CHECK_INT(run_main(&prog_sig2, "--realtime --set sig.at=20"), ONK_EXIT_SIGINT); /* on arm's thread */
    CHECK_STR(g_trace, trace);
    CHECK_HAS(g_err, "onika: stopped by SIGINT at t=0.0");
    CHECK_HAS(g_err, "onika: realtime: subsystem grip: ");

    probes_reset();
    pthread_t th;
    g_main_thread = pthread_self();
    CHECK_INT(pthread_create(&th, NULL, send_sigterm_later, NULL), 0);
    int rc = run_main(&prog_sig2, "--realtime --set sig.at=1000000");
    pthread_join(th, NULL);
    CHECK_INT(rc, ONK_EXIT_SIGTERM);
    CHECK_HAS(g_err, "onika: stopped by SIGTERM at t=");
    CHECK_STR(g_trace, trace);
}

/* The torn-read check: stamp_checker counts a vector whose elements are
 * not all equal (fed by hand), and stamp_writer writes equal elements. */
static void test_stamp_checker_counts_torn(void)
{
    double stamp[64];
    int32_t torn = -1, checked = -1;
    void *ports[3] = { stamp, &torn, &checked };
    uint32_t lens[3] = { 64, 1, 1 };
    onk_task tk = { .name = "checker" };
    onk_ctx c = { .port = ports, .port_len = lens, .n_ports = 3, .task = &tk };
    CHECK_INT(stamp_checker_init(&c), ONK_OK);
    CHECK_INT(stamp_checker_on(&c), ONK_OK);
    for (int i = 0; i < 64; i++) stamp[i] = 7;
    CHECK_INT(stamp_checker_cycle(&c), ONK_OK);
    CHECK_INT(torn, 0);
    CHECK_INT(checked, 1);
    for (int i = 0; i < 32; i++) stamp[i] = 8;   /* a copy caught half way: 8 8 ... 7 7 */
    CHECK_INT(stamp_checker_cycle(&c), ONK_OK);
    CHECK_INT(torn, 1);
    CHECK_INT(checked, 2);
    for (int i = 0; i < 64; i++) stamp[i] = 9;
    stamp[63] = 8;                                /* only the last element is stale */
    CHECK_INT(stamp_checker_cycle(&c), ONK_OK);
    CHECK_INT(torn, 2);
    stamp[63] = 9;
    CHECK_INT(stamp_checker_cycle(&c), ONK_OK);
    CHECK_INT(torn, 2);
    CHECK_INT(checked, 4);
    CHECK_INT(stamp_checker_kill(&c), ONK_OK);

    double out[64];
    void *wports[1] = { out };
    uint32_t wlens[1] = { 64 };
    onk_ctx w = { .port = wports, .port_len = wlens, .n_ports = 1, .task = &tk };
    CHECK_INT(stamp_writer_init(&w), ONK_OK);
    CHECK_INT(stamp_writer_cycle(&w), ONK_OK);
    CHECK_INT(stamp_writer_cycle(&w), ONK_OK);
    int equal = 1;
    for (int i = 0; i < 64; i++) equal &= out[i] == 2;
    CHECK(equal);
    CHECK_INT(stamp_writer_kill(&w), ONK_OK);
}

/* Writer and checker on two threads, 20000 lockstep instants in which both
 * copy stamp[64] at once, then 3000 free-running real-time ticks: the
 * checker never saw a torn vector. */
static void test_no_torn_read(void)
{
    MK(rt, &prog_torn, "");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(onk_rt_run(rt), ONK_EXIT_DONE);
    CHECK_INT(var_i32(rt, T_CHECKED), 20000);
    CHECK_INT(var_i32(rt, T_TORN), 0);
    CHECK_INT(onk_rt_cycles(rt, 0), 20000);
    CHECK_DBL(var_f64(rt, T_STAMP, 63), 20000);
    mk_done(rt);

    CHECK_INT(run_main(&prog_torn_rt, "--realtime --report torn,checked"), ONK_EXIT_DONE);
    CHECK_HAS(g_out, "onika: final torn = 0\n");
    CHECK_HAS(g_out, "onika: final checked = 3000\n");
}


/* ------------------------------------------------------------------ */
/* faults (modules/fault): bad numbers, hold ticks, overruns, watchdog  */
/* ------------------------------------------------------------------ */

static int x_out_finite(const onk_rt *rt)
{
    for (uint32_t e = 0; e < 3; e++)
        if (!isfinite(var_f64(rt, FV_XOUT, e))) return 0;
    return 1;
}

static void test_nonfinite_caught_at_copy_out(void)
{
    MK(rt, &prog_fault, "--set fault.kind=nan --set fault.at_cycle=3 --set fault.elem=1");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 3), ONK_RUNNING);
    CHECK_DBL(var_f64(rt, FV_XOUT, 1), 2);                   /* passed through */
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_ERROR);           /* tick 3: NaN, not recovered: FAIL */
    CHECK_INT(onk_rt_ticks(rt, 0), 4);
    CHECK(x_out_finite(rt));                                 /* never reached the table */
    CHECK_DBL(var_f64(rt, FV_XOUT, 1), 2);                   /* the last good value */
    CHECK_INT(onk_rt_task_state(rt, F_FAULT), ONK_TS_ERROR);
    CHECK_INT(onk_rt_task_state(rt, F_GUARD), ONK_TS_ON);
    mk_done(rt);
    CHECK_HAS(g_err, "[t=0.030000 s, cycle 3] arm: task fault: cycle error: non-finite value x_out[1] = nan "
                     "(not copied to the table) (not recovered, task suspended)");
    CHECK_HAS(g_err, "[t=0.030000 s, cycle 3] arm: job work failed: task fault: non-finite value x_out[1] = nan");

    /* Inf, and Error recovers by putting good values back: they are copied out */
    probes_reset();
    rt = mk(&prog_fault, "--set fault.kind=inf --set fault.at_cycle=2 --set fault.times=3 --set fault.recover=true");
    CHECK(rt != NULL);
    if (!rt) return;
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    int finite = 1, rc = ONK_RUNNING;
    while (rc == ONK_RUNNING) {
        rc = onk_rt_step(rt);
        finite &= x_out_finite(rt);
    }
    CHECK_INT(rc, ONK_EXIT_DONE);
    CHECK(finite);
    CHECK_INT(onk_rt_cycles(rt, F_FAULT), 20);
    mk_done(rt);
    CHECK_HAS(g_err, "[t=0.020000 s, cycle 2] arm: task fault: cycle error: non-finite value x_out[0] = inf "
                     "(not copied to the table) (recovered)");
    CHECK_HAS(g_err, "[t=0.040000 s, cycle 4] arm: task fault: cycle error: non-finite value x_out[0] = inf");
    CHECK_LACKS(g_err, "cycle 5] arm: task fault");
}

static void test_clear_policy_hold_ticks(void)
{
    /* Clear fails twice, then passes; meanwhile only the critical guard
     * cycles, and it sees the reconfiguring flag (hold ticks). */
    MK(rt, &prog_fault_clear, "--set fault.kind=clear --set fault.at_cycle=3 --set fault.clear_after=2");
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(run_steps(rt, 4), ONK_RUNNING);                /* ticks 0..3: the error at 3 */
    CHECK_INT(onk_rt_task_state(rt, F_FAULT), ONK_TS_ERROR);
    CHECK_INT(g_probe.guard_flag_cycles, 0);
    CHECK_INT(run_steps(rt, 2), ONK_RUNNING);                /* ticks 4, 5: Clear fails */
    CHECK_INT(onk_rt_task_state(rt, F_FAULT), ONK_TS_ERROR);
    CHECK_INT(g_probe.guard_flag_cycles, 2);                 /* held */
    CHECK_INT(onk_rt_cycles(rt, F_GUARD), 6);
    CHECK_INT(onk_rt_cycles(rt, F_FAULT), 4);
    CHECK(onk_rt_reconfiguring(rt) == 0);                    /* lowered after each hold tick */
    CHECK_INT(run_steps(rt, 1), ONK_RUNNING);                /* tick 6: Clear passes, On, Cycle */
    CHECK_INT(onk_rt_task_state(rt, F_FAULT), ONK_TS_ON);
    CHECK_INT(onk_rt_cycles(rt, F_FAULT), 5);
    CHECK_INT(g_probe.guard_flag_cycles, 2);
    CHECK_INT(run_steps(rt, 100), ONK_EXIT_DONE);            /* guard_n >= 20: not judged in hold ticks */
    mk_done(rt);
    CHECK_HAS(g_err, "[t=0.030000 s, cycle 3] arm: task fault: cycle error: fault injected: Cycle fails at cycle 3 "
                     "(not recovered, task suspended)");
    CHECK_HAS(g_err, "[t=0.060000 s, cycle 6] arm: task fault: error cleared");
    CHECK_LACKS(g_err, "job work failed");

    /* Clear never passes: held until the job's timeout (exit 3) */
    probes_reset();
    CHECK_INT(run_main(&prog_fault_clear, "--set fault.kind=clear_fail --set fault.at_cycle=3"), ONK_EXIT_TIMEOUT);
    CHECK_HAS(g_err, "arm: job work timed out");
    CHECK_LACKS(g_err, "error cleared");
    CHECK(g_probe.guard_flag_cycles >= 40);                  /* held from tick 4 to the timeout */

    /* the same fault under policy FAIL: exit 1, Clear never called */
    probes_reset();
    CHECK_INT(run_main(&prog_fault, "--set fault.kind=clear --set fault.at_cycle=3"), ONK_EXIT_ERROR);
    CHECK_HAS(g_err, "[t=0.030000 s, cycle 3] arm: job work failed: task fault: fault injected: Cycle fails at cycle 3");
    CHECK_HAS(g_err, "onika: fault: task or job error at t=0.030000 s (exit 1)");
}

static void test_fault_init_and_cycle_kinds(void)
{
    CHECK_INT(run_main(&prog_fault, "--set fault.kind=init --stats --trace"), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "[t=0.000000 s, cycle 0] arm: task fault: init failed: fault injected: Init fails (kind init) "
                     "(killed, not created)");
    CHECK_HAS(g_err, "onika: trace: task fault: Init\nonika: trace: task fault: Kill\n"); /* Kill at once */
    CHECK_HAS(g_err, "onika: trace: task guard: Kill\n");
    CHECK_HAS(g_out, "onika: stats: task fault: 0 cycles");
    CHECK_LACKS(g_out, "start ->");
    CHECK_INT(run_main(&prog_fault, "--set fault.kind=sideways"), ONK_EXIT_STARTUP);
    CHECK_HAS(g_err, "task fault: init failed: unknown kind 'sideways'");
    CHECK_INT(run_main(&prog_fault, "--set fault.kind=cycle --set fault.at_cycle=5"), ONK_EXIT_DONE);
    CHECK_HAS(g_err, "[t=0.050000 s, cycle 5] arm: task fault: cycle error: fault injected: Cycle fails at cycle 5 "
                     "(recoverable) (recovered)");
    CHECK_INT(run_main(&prog_fault, "--set fault.kind=cycle_fatal --set fault.at_cycle=5"), ONK_EXIT_ERROR);
    CHECK_HAS(g_err, "(not recovered, task suspended)");
}

/* The number printed right after the first occurrence of `prefix` in text (-1: none). */
static double number_after(const char *text, const char *prefix)
{
    const char *at = strstr(text, prefix);
    double v = -1;
    if (!at || sscanf(at + strlen(prefix), "%lf", &v) != 1) return -1;
    return v;
}

static void test_overrun_reported_in_real_time(void)
{
    CHECK_INT(run_main(&prog_fault, "--realtime --set fault.kind=overrun --set fault.at_cycle=2 --set fault.times=3 "
                                    "--set fault.busy=1.5"), ONK_EXIT_DONE);
    /* the busy Cycle takes at least 15 ms; a loaded machine may stretch it, never shorten it */
    CHECK_HAS(g_err, "[t=0.020000 s, cycle 2] arm: task fault: overrun: its Cycle took ");
    CHECK_HAS(g_err, "longer than its period 10.000 ms");
    CHECK_HAS(g_err, "onika: realtime: task fault: 3 overruns (Cycle longer than its period 10.000 ms), longest Cycle ");
    CHECK(number_after(g_err, "its Cycle took ") >= 15.0);
    CHECK(number_after(g_err, "longest Cycle ") >= 15.0);
    CHECK_LACKS(g_err, "task guard: ");
    /* simulated: it only costs time */
    CHECK_INT(run_main(&prog_fault, "--set fault.kind=overrun --set fault.at_cycle=2 --set fault.times=3"), ONK_EXIT_DONE);
    CHECK_LACKS(g_err, "overrun");
}

/* Run prog_fault with args in a child process (the watchdog ends it with
 * _exit); its stdout/stderr go to files.  Returns the exit status. */
static int run_child(const char *args, const char *out_path, const char *err_path)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        FILE *out = fopen(out_path, "w"), *err = fopen(err_path, "w");
        if (!out || !err) _exit(99);
        char store[1024], *argv[64];
        int argc = split(args, store, sizeof store, argv, 63);
        int rc = onk_main_io(&prog_fault, argc, argv, out, err);
        fclose(out);
        fclose(err);
        _exit(rc);
    }
    int st = 0;
    if (pid < 0 || waitpid(pid, &st, 0) != pid) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static void test_watchdog_ends_a_hang(void)
{
    struct timespec t0, t1;
    remove("wd.csv");
    clock_gettime(CLOCK_MONOTONIC, &t0);
    CHECK_INT(run_child("--set fault.kind=hang --set fault.at_cycle=3 --watchdog 0.2 --log wd.csv", "wd_out.txt",
                        "wd_err.txt"), ONK_EXIT_WATCHDOG);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double took = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) / 1e9;
    CHECK(took > 0.2 && took < 2.0);
    const char *err = read_file("wd_err.txt");
    CHECK_HAS(err, "onika: watchdog: task fault (subsystem arm) has been in its Cycle routine for 0.2");
    CHECK_HAS(err, "(limit 0.200 s): it does not return\n");
    CHECK_HAS(err, "onika: fault: stopped by the watchdog: task fault hangs in Cycle; no Off or Kill after a hang, "
                   "log flushed (exit 6)\n");
    const char *csv = read_file("wd.csv");
    CHECK_INT(count_lines(csv), 4);                          /* header + ticks 0, 1, 2: whole rows */
    CHECK_STR(line_of(csv, 0), "time,cycle,job[arm],x_out[0],x_out[1],x_out[2],guard_n");
    CHECK_STR(line_of(csv, 3), "0.020000,2,work,1,2,3,3");
    CHECK_HAS(read_file("wd.csv.json"), "\"complete\": false");
    CHECK(csv[strlen(csv) - 1] == '\n');

    /* a hang in Init, at start-up */
    CHECK_INT(run_child("--set fault.kind=hang_init --watchdog 0.2", "wd_out.txt", "wd_err.txt"), ONK_EXIT_WATCHDOG);
    CHECK_HAS(read_file("wd_err.txt"), "onika: watchdog: task fault (subsystem arm) has been in its Init routine");
    CHECK_LACKS(read_file("wd_out.txt"), "start ->");

    /* the default limit is max(1 s, 100 periods): a 0.3 s overrun is not a hang */
    CHECK_INT(run_child("--set fault.kind=overrun --set fault.busy=30", "wd_out.txt", "wd_err.txt"), ONK_EXIT_DONE);
    /* --watchdog 0: off */
    CHECK_INT(run_child("--set fault.kind=overrun --set fault.busy=30 --watchdog 0.1", "wd_out.txt", "wd_err.txt"),
              ONK_EXIT_WATCHDOG);
    CHECK_INT(run_child("--set fault.kind=overrun --set fault.busy=30 --watchdog 0", "wd_out.txt", "wd_err.txt"),
              ONK_EXIT_DONE);
    CHECK_INT(run_main(&prog_fault, "--watchdog -1"), ONK_EXIT_USAGE);
    CHECK_HAS(g_err, "--watchdog needs a number of seconds (0: off)");
}

static void test_objects_checked_against_lengths_at_start_up(void)
{
    for (int dyn = 0; dyn < 2; dyn++) {
        CHECK_INT(run_main(&prog_lenobj, dyn ? "--mode dynamic" : "--mode static"), ONK_EXIT_STARTUP);
        CHECK_HAS(g_err, "[t=0.000000 s, cycle 0] arm: start-up failed: step 2 (job move): object two has 2 values, "
                         "but cons.w has NDOF=3 elements");
        CHECK_HAS(g_err, "onika: lenobj: start-up error at t=0.000000 s (exit 4)");
        CHECK_LACKS(g_out, "start ->");                      /* before any transition */
    }
}

static void test_trace_shows_off_then_kill(void)
{
    CHECK_INT(run_main(&prog_signal, "--trace"), ONK_EXIT_SIGINT);
    CHECK_HAS(g_err, "onika: trace: task cnt: Init\nonika: trace: task sig: Init\nonika: trace: task cnt: On\n"
                     "onika: trace: task sig: On\nonika: stopped by SIGINT at t=0.003000 s\n");
    CHECK_HAS(g_err, "onika: stopped by SIGINT at t=0.003000 s\nonika: trace: task sig: Off\n"
                     "onika: trace: task cnt: Off\nonika: trace: task sig: Kill\nonika: trace: task cnt: Kill\n"
                     "onika: signal: interrupted (SIGINT) at t=0.003000 s (exit 130)\n");
}

/* ------------------------------------------------------------------ */

#include "test_op.inc" /* the operator's commands (OPERATOR) */

static const onk_test tests[] = {
    { "init order respected, reverse-order shutdown", test_init_order_and_reverse_shutdown },
    { "in-const sees the producer's value", test_in_const_sees_producer },
    { "--set changes an out-const and a symbolic length", test_set_changes_const_and_length },
    { "symbolic length beyond capacity refused", test_symbolic_length_beyond_capacity },
    { "modifier with a symbolic length", test_symbolic_length_modifier },
    { "string modifier; scalar --set fills a vector", test_string_modifier },
    { "copy-in / copy-out semantics", test_copy_in_copy_out_semantics },
    { "divisor scheduling", test_divisor_scheduling },
    { "aperiodic task woken by a variable change", test_aperiodic_var_change },
    { "--set valid modifier", test_set_valid_modifier },
    { "--set parsing errors", test_set_errors },
    { "usage errors", test_usage_errors },
    { "getopt: both forms of every option, and each wrong value's message", test_getopt_parsing },
    { "--log CSV content", test_log_csv },
    { "start-up errors come first: no start line before every thread runs", test_no_start_before_every_thread },
    { "--log: the row of the tick that ends a job shows its flag", test_log_flag_row },
    { "a message of 1.5 KiB passes whole", test_long_message_whole },
    { "dynamic reconfiguration loses no cycle", test_dynamic_no_cycle_lost },
    { "static reconfiguration with reconfiguring flag", test_static_reconfiguration },
    { "post-condition operators", test_postcond_operators },
    { "object delivery (static: before init)", test_object_delivery_static },
    { "object delivery (dynamic: created in advance)", test_object_delivery_dynamic },
    { "object overrides --set at job start", test_object_overrides_set },
    { "job timeout", test_job_timeout },
    { "--duration elapsed", test_duration_elapsed },
    { "init error calls kill, task not created", test_init_error_kills_and_not_created },
    { "recoverable error", test_error_recovered },
    { "unrecoverable error fails the job", test_error_unrecovered_fails_job },
    { "clear policy: stays in error until clear passes", test_error_clear_policy },
    { "error in On: recovered / fails the job", test_error_in_on },
    { "in-both / out-both transfers", test_both_ports },
    { "two subsystems with different base ticks", test_two_subsystems },
    { "SIGINT / SIGTERM: orderly shutdown", test_signals_orderly_shutdown },
    { "external SIGTERM during real-time sleep", test_external_signal_realtime },
    { "invalid tables refused", test_bad_tables },
    { "real-time clock and statistics", test_realtime_clock },
    { "post-condition waits for its writer's first cycle in the job", test_postcond_waits_for_writer },
    { "two subsystems in lockstep simulated time (10 ms, 25 ms)", test_lockstep_two_subsystems },
    { "the lockstep checker catches a subsystem ahead or behind", test_lagcheck_catches_drift },
    { "service subsystem stopped when the others finish", test_service_stops_when_others_finish },
    { "service watchdog timeout; only services refused", test_service_watchdog_and_validation },
    { "start-up in global init order across subsystems, a thread each", test_global_init_order },
    { "signals with two subsystems running", test_signals_two_subsystems },
    { "stamp_checker counts a torn vector fed by hand", test_stamp_checker_counts_torn },
    { "no torn read between two subsystem threads", test_no_torn_read },
    { "NaN / Inf caught at the copy-out, handled as the task's error", test_nonfinite_caught_at_copy_out },
    { "policy CLEAR: hold ticks until Clear passes; Clear never passing", test_clear_policy_hold_ticks },
    { "fault module: init, unknown kind, cycle (recovered / fatal)", test_fault_init_and_cycle_kinds },
    { "overruns counted per task in real time, not in simulated time", test_overrun_reported_in_real_time },
    { "watchdog: a hang in Cycle or Init ends the program (exit 6), log whole", test_watchdog_ends_a_hang },
    { "objects checked against symbolic lengths right after start-up", test_objects_checked_against_lengths_at_start_up },
    { "--trace: Off then Kill, in reverse init order", test_trace_shows_off_then_kill },
    { "more transitions than the ring holds: all written, in order", test_many_transitions_all_written_in_order },
    { "operator: set, on, off, clear at tick boundaries; refusals", test_op_task_commands },
    { "operator: pause, step, resume, stop between instants", test_op_program_commands },
    { "operator: commands from another thread during a lockstep run", test_op_commands_while_running },
};

static void reset_between_tests(void)
{
    probes_reset();
    atomic_store(&onk_signal_received, 0); /* a signal test leaves it set; onk_main clears it, the step API does not */
}

int main(void)
{
    return run_tests(tests, sizeof tests / sizeof tests[0], reset_between_tests);
}
