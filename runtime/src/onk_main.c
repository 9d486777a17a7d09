/*
 * onk_main.c - the executable's front end (onika.h, ENTRY POINTS): signals,
 * the options (onk_args.c), the program's run log and the operator's
 * endpoint (--serve, onk_serve.c) connected to the executive through one
 * observer, --stats, --report and the last line.  It sits above the
 * executive: the executive calls nothing here.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_args.h"
#include "onk_fatal.h"
#include "onk_internal.h"
#include "onk_log.h"
#include "onk_record.h"
#include "onk_replay.h"
#include "onk_serve.h"
#include "onk_util.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Async-signal-safe: one store to a lock-free atomic (C11 7.14.1.1, POSIX),
 * no errno change, no stdio, no lock.  A second signal while the program
 * shuts down only overwrites the flag; a shutdown routine that hangs is
 * ended by the watchdog. */
static void on_signal(int sig) { atomic_store(&onk_signal_received, sig); }


/* --report a,b,c: with rt NULL, check the names (message on f, -1 if one is
 * unknown); else print "onika: final a = v" (a list for several elements). */
static int report(const onk_program *prog, const onk_rt *rt, const char *names, FILE *f)
{
    for (const char *s = names; *s;) {
        size_t len = strcspn(s, ",");
        uint32_t v;
        for (v = 0; v < prog->n_vars; v++)
            if (strlen(prog->vars[v].name) == len && strncmp(prog->vars[v].name, s, len) == 0) break;
        if (v == prog->n_vars) {
            fprintf(f, "onika: --report: unknown state variable '%.*s' (variables:", (int)len, s);
            for (uint32_t u = 0; u < prog->n_vars; u++) fprintf(f, " %s", prog->vars[u].name);
            fprintf(f, ")\n");
            return -1;
        }
        if (rt) {
            const onk_var *var = &prog->vars[v];
            uint32_t n = onk_rt_var_count(rt, v);
            fprintf(f, "onika: final %s =%s", var->name, var->capacity > 1 ? " [" : " ");
            for (uint32_t e = 0; e < n; e++)
                fprintf(f, "%s%.6g", e ? ", " : "", onk_elem_as_double(var->type, onk_rt_var(rt, v), e));
            fprintf(f, "%s\n", var->capacity > 1 ? "]" : "");
        }
        s += len;
        if (*s == ',') s++;
    }
    return 0;
}

static const char *exit_reason(int rc)
{
    switch (rc) {
    case ONK_EXIT_DONE: return "application complete";
    case ONK_EXIT_ERROR: return "task or job error";
    case ONK_EXIT_TIMEOUT: return "job timeout";
    case ONK_EXIT_STARTUP: return "start-up error";
    case ONK_EXIT_WATCHDOG: return "watchdog";
    case ONK_EXIT_LOG: return "the run log could not be written";
    case ONK_EXIT_DURATION: return "duration elapsed before completion";
    case ONK_EXIT_SIGINT: return "interrupted (SIGINT)";
    case ONK_EXIT_SIGTERM: return "terminated (SIGTERM)";
    default: return "stopped";
    }
}

/* The handler first: a signal from here on (even during start-up) ends in
 * the orderly shutdown.  Both signals are unblocked (a blocked mask can be
 * inherited through exec). */
/* The signals that end in the orderly shutdown, exit 128 + the signal:
 * SIGINT, SIGTERM, and SIGHUP (a closed terminal), SIGQUIT, SIGUSR1 and
 * SIGUSR2 likewise. */
static const int ORDERLY[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2 };
#define N_ORDERLY (sizeof ORDERLY / sizeof ORDERLY[0])

static void signals_install(struct sigaction old[N_ORDERLY], sigset_t *old_mask)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    atomic_store(&onk_signal_received, 0);
    sigset_t set;
    sigemptyset(&set);
    for (size_t i = 0; i < N_ORDERLY; i++) {
        sigaction(ORDERLY[i], &sa, &old[i]);
        sigaddset(&set, ORDERLY[i]);
    }
    pthread_sigmask(SIG_UNBLOCK, &set, old_mask);
}

static void signals_restore(const struct sigaction old[N_ORDERLY], const sigset_t *old_mask)
{
    for (size_t i = 0; i < N_ORDERLY; i++) sigaction(ORDERLY[i], &old[i], NULL);
    pthread_sigmask(SIG_SETMASK, old_mask, NULL);
}

static int main_io(const onk_program *prog, int argc, char **argv, FILE *out, FILE *err);

int onk_main_io(const onk_program *prog, int argc, char **argv, FILE *out, FILE *err)
{
    struct sigaction old[N_ORDERLY];
    sigset_t old_mask;
    signals_install(old, &old_mask);
    int rc = main_io(prog, argc, argv, out, err);
    signals_restore(old, &old_mask);
    return rc;
}

/* The program's --log: an observer that lays the run log out when start-up
 * is done, and gives it the executive's rows and notes. */
typedef struct {
    const onk_config *cfg;
    FILE *err;
    onk_runlog *log;
    onk_rt *rt;
    atomic_int failed;            /* the log's thread said why, and asked to stop */
} front_log;

/* On the log's thread, when a write fails: say so at once, and stop the
 * application in order (the robot is left safe, as for a signal). */
static void log_failed(void *user, const char *why)
{
    front_log *fl = user;
    atomic_store(&fl->failed, 1);
    fprintf(fl->err, "onika: %s: stopping the application (exit %d)\n", why, ONK_EXIT_LOG);
    fflush(fl->err);
    onk_rt_request_stop(fl->rt, ONK_EXIT_LOG);
}

static int log_started(void *user, onk_rt *rt)
{
    front_log *fl = user;
    char why[ONK_ERRMSG_MAX];
    fl->log = onk_record_open(rt, fl->cfg->log_path, fl->cfg->log_vars, log_failed, fl, why, sizeof why);
    if (!fl->log) fprintf(fl->err, "onika: %s\n", why);
    else onk_fatal_watch(rt, fl->log);
    return fl->log ? 0 : -1;
}
static void log_row(void *user, const onk_row *row)
{
    front_log *fl = user;
    onk_runlog_row(fl->log, row->t_ns, row->cycle, row->step, row->table);
}
static void log_note(void *user, const onk_note *note)
{
    front_log *fl = user;
    if (fl->log) onk_runlog_note(fl->log, note);
}
static void log_flush(void *user)
{
    front_log *fl = user;
    if (fl->log) onk_runlog_flush(fl->log);
}

/* The one observer: the run log's parts and the endpoint's, each given
 * what it takes.  With the endpoint, rows also come when it asks for them
 * (it samples at its clients' rates), so the log takes every `every`th
 * and those that ended a job, as the executive would have given them to
 * it alone. */
typedef struct {
    front_log *fl;                /* NULL: no --log                       */
    onk_serve *srv;               /* NULL: no --serve                     */
    uint32_t log_every;
} front_obs;

static int obs_started(void *user, onk_rt *rt)
{
    front_obs *o = user;
    if (o->srv && onk_serve_started(o->srv, rt) != 0) return -1;
    return o->fl ? log_started(o->fl, rt) : 0;
}
static void obs_row(void *user, const onk_row *row)
{
    front_obs *o = user;
    if (o->fl && (!o->srv || row->ended || o->log_every <= 1 || row->cycle % o->log_every == 0))
        log_row(o->fl, row);
    if (o->srv) onk_serve_row(o->srv, row);
}
static void obs_paused(void *user, const onk_row *row)
{
    front_obs *o = user;
    if (o->srv) onk_serve_paused(o->srv, row); /* not a row of the log */
}
static void obs_note(void *user, const onk_note *note)
{
    front_obs *o = user;
    if (o->fl) log_note(o->fl, note);
    if (o->srv) onk_serve_note(o->srv, note);
}
static void obs_flush(void *user)
{
    front_obs *o = user;
    if (o->fl) log_flush(o->fl);
    if (o->srv) onk_serve_unlink(o->srv); /* the program ends at once: no socket left behind */
}
static void obs_result(void *user, const onk_cmd_result *r)
{
    front_obs *o = user;
    if (o->srv) onk_serve_result(o->srv, r);
}

/* --serve: the token read, the socket bound and said.  0, or an exit code. */
static int serve_open(onk_rt *rt, const onk_config *cfg, FILE *err, onk_serve **srv)
{
    char token[512] = "";
    int code = cfg->serve_token ? onk_read_token(cfg->serve_token, token, sizeof token, err) : 0;
    if (code) return code;
    *srv = onk_serve_open(rt, token, err, &code);
    memset(token, 0, sizeof token);
    return *srv ? 0 : code;
}

/* Before start-up: the names of --log-vars (a usage error) and a log file
 * that can be written (a start-up error). */
static int log_check(const onk_program *prog, const onk_config *cfg, FILE *err)
{
    for (const char *s = cfg->log_vars; s && *s;) {
        size_t len = strcspn(s, ",");
        if (onk_find_var(prog, s, len) < 0) {
            fprintf(err, "onika: --log-vars: unknown state variable '%.*s' (variables:", (int)len, s);
            for (uint32_t w = 0; w < prog->n_vars; w++) fprintf(err, " %s", prog->vars[w].name);
            fprintf(err, ")\n");
            return ONK_EXIT_USAGE;
        }
        s += len;
        if (*s == ',') s++;
    }
    if (cfg->log_special) return 0; /* opened once, when start-up is done: a FIFO's reader sees one stream */
    char why[ONK_ERRMSG_MAX];
    int regular, fd = onk_log_open_file(cfg->log_path, 0, &regular, why, sizeof why); /* never blocks */
    if (fd < 0) {
        fprintf(err, "onika: %s\n", why);
        return ONK_EXIT_STARTUP;
    }
    close(fd);
    return 0;
}

static int main_io(const onk_program *prog, int argc, char **argv, FILE *out, FILE *err)
{
    onk_config cfg;
    int rc = onk_parse_args(prog, argc, argv, &cfg, err);
    if (rc) return rc;
    if (cfg.help) {
        onk_usage(out, argc > 0 ? argv[0] : NULL, prog);
        return ONK_EXIT_DONE;
    }
    if (cfg.report_vars && report(prog, NULL, cfg.report_vars, err) != 0)
        return ONK_EXIT_USAGE;
    int code;
    onk_serve *srv = NULL;
    onk_rt *rt = onk_rt_new(prog, &cfg, out, err, &code);
    if (rt && ((cfg.log_path && (code = log_check(prog, &cfg, err)) != 0) ||
               (cfg.replay_operator && (code = onk_replay_load(rt, cfg.replay_operator, err)) != 0) ||
               (cfg.serve && (code = serve_open(rt, &cfg, err, &srv)) != 0))) {
        onk_rt_free(rt);
        rt = NULL;
    }
    int sig = atomic_load(&onk_signal_received);
    if (!rt && sig && code == ONK_EXIT_STARTUP) { /* a signal during start-up ends it as a signal does */
        code = sig == SIGINT ? ONK_EXIT_SIGINT : sig == SIGTERM ? ONK_EXIT_SIGTERM : 128 + sig;
        fprintf(err, "onika: stopped by %s during start-up\n", onk_signal_name(sig));
    }
    if (!rt) {
        fprintf(err, "onika: %s: %s, nothing started (exit %d)\n", prog && prog->name ? prog->name : "application",
                code == ONK_EXIT_USAGE ? "usage error" : code == ONK_EXIT_STARTUP ? "start-up error" : exit_reason(code),
                code);
        return code;
    }

    onk_fatal_watch(rt, NULL);
    if (srv) onk_fatal_socket(onk_serve_path(srv));
    front_log fl = { &cfg, err, NULL, rt, 0 };
    front_obs fo = { cfg.log_path ? &fl : NULL, srv, cfg.log_every };
    if (cfg.log_path || srv) {
        /* serving: the rows the log takes (none without --log), and those the
         * endpoint asks for (row_due_ns: its next sample); Cycles timed */
        uint32_t log_every = cfg.log_every ? cfg.log_every : 1;
        onk_observer o = { .user = &fo, .started = obs_started, .row = obs_row,
                           .every = srv ? (cfg.log_path ? log_every : 0) : cfg.log_every,
                           .row_due_ns = srv ? onk_serve_row_due(srv) : NULL, .note = obs_note,
                           .flush = obs_flush, .result = obs_result, .paused = obs_paused,
                           .timing = srv != NULL };
        onk_rt_observe(rt, &o);
    }
    rc = onk_rt_start(rt);
    if (rc == ONK_RUNNING && srv && onk_serve_start(srv) != 0) { /* clients answered before the first tick */
        onk_rt_request_stop(rt, ONK_EXIT_STARTUP);
        rc = ONK_EXIT_STARTUP;
    }
    if (rc == ONK_RUNNING)
        rc = onk_rt_run(rt);
    onk_rt_shutdown(rt);
    onk_serve_close(srv); /* pending requests answered, the socket removed */
    onk_fatal_socket(NULL);
    onk_fatal_watch(NULL, NULL); /* from here on the program ends as it says */
    if (cfg.stats) {
        for (uint32_t s = 0; s < prog->n_subsystems; s++)
            fprintf(out, "onika: stats: subsystem %s: %llu ticks\n", prog->subsystems[s].name,
                    (unsigned long long)onk_rt_ticks(rt, s));
        for (uint32_t t = 0; t < prog->n_tasks; t++)
            fprintf(out, "onika: stats: task %s: %llu cycles\n", prog->tasks[t].name,
                    (unsigned long long)onk_rt_cycles(rt, t));
    }
    if (cfg.report_vars)
        report(prog, rt, cfg.report_vars, out);
    /* the rows are in: a log that could not take them all is this run's end too */
    if (fl.log && onk_runlog_sync(fl.log) != 0 && (rc == ONK_EXIT_DONE || rc == ONK_EXIT_DURATION))
        rc = ONK_EXIT_LOG;
    double end_s = (double)onk_rt_now_ns(rt) / 1e9;
    const char *ending = rc == ONK_EXIT_SIGTERM && onk_rt_operator_stopped(rt) ? "stopped by the operator"
                                                                              : exit_reason(rc);
    fprintf(rc == ONK_EXIT_DONE ? out : err, "onika: %s: %s at t=%.6f s (exit %d)\n",
            prog->name ? prog->name : "application", ending, end_s, rc);
    if (fl.log) {
        char why[ONK_ERRMSG_MAX];
        if (onk_runlog_close(fl.log, rc, ending, end_s, why, sizeof why) && !atomic_load(&fl.failed))
            fprintf(err, "onika: warning: %s\n", why);
    }
    fflush(out);
    fflush(err);
    onk_rt_free(rt);
    return rc;
}

int onk_main(const onk_program *prog, int argc, char **argv)
{
    /* The program's main returns this straight to exit: the handler stays
     * installed to the end, so a signal that arrives after the application
     * completed only sets the flag (exit 0), instead of killing the process
     * with the default action once the old handlers were put back. */
    struct sigaction old[N_ORDERLY];
    sigset_t old_mask;
    signals_install(old, &old_mask);
    onk_fatal_install(); /* a crash or exit() in a module: said, and the log written out */
    return main_io(prog, argc, argv, stdout, stderr);
}
