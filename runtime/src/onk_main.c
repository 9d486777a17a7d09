/*
 * onk_main.c - the executable's front end: command line, signals, the CSV
 * log and the real-time clock with its lateness statistics.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* The only global of the runtime: a signal handler can reach nothing else.
 * A lock-free atomic int, so the handler (on whichever thread the signal is
 * delivered to) may set it and every subsystem thread may read it. */
atomic_int onk_signal_received = 0;

/* Async-signal-safe: one store to a lock-free atomic (C11 7.14.1.1, POSIX),
 * no errno change, no stdio, no lock.  A second signal while the program
 * shuts down only overwrites the flag; a shutdown routine that hangs is
 * ended by the watchdog. */
static void on_signal(int sig) { atomic_store(&onk_signal_received, sig); }

/* ------------------------------------------------------------------ */
/* command line                                                        */
/* ------------------------------------------------------------------ */

static void usage(FILE *f, const char *argv0, const onk_program *prog)
{
    fprintf(f,
            "usage: %s [options]\n"
            "Runs the Onika application '%s' (runtime ABI %d).\n"
            "  --duration SECONDS     stop after this (simulated or real) time (exit 5 if not done)\n"
            "  --realtime             real-time clock (default: simulated, as fast as possible)\n"
            "  --mode static|dynamic  reconfiguration mode (default: %s)\n"
            "  --log FILE.csv         write a CSV row of state variables every base tick\n"
            "  --log-vars a,b,c       variables to log (default: all)\n"
            "  --set TASK.MOD=V[,V]   override a task modifier (repeatable)\n"
            "  --stats                print each task's Cycle count and each subsystem's ticks at the end\n"
            "  --report a,b,c         print the final values of these state variables at the end\n"
            "  --watchdog SECONDS     end the program (exit 6) when a task routine runs longer than this\n"
            "                         (default: max(1 s, 100 task periods); Init and Kill 30 s; 0: off)\n"
            "  --trace                print every Init, On, Off, Kill, Error and Clear call\n"
            "  --help                 this text\n"
            "exit codes: 0 done, 1 task/job error, 2 usage, 3 job timeout, 4 start-up error,\n"
            "            5 duration elapsed, 6 watchdog (a routine hangs), 130 SIGINT, 143 SIGTERM\n",
            argv0 ? argv0 : "onika", prog && prog->name ? prog->name : "?", ONK_ABI_VERSION,
            prog && prog->default_mode == ONK_MODE_DYNAMIC ? "dynamic" : "static");
}

/* "--opt VALUE" or "--opt=VALUE": returns the value or NULL if absent. */
static const char *opt_value(int argc, char **argv, int *i, const char *opt, int *matched)
{
    size_t n = strlen(opt);
    const char *a = argv[*i];
    *matched = 0;
    if (strncmp(a, opt, n) != 0) return NULL;
    if (a[n] == '=') { *matched = 1; return a + n + 1; }
    if (a[n] != 0) return NULL;
    *matched = 1;
    if (*i + 1 >= argc) return NULL;
    return argv[++*i];
}

int onk_parse_args(const onk_program *prog, int argc, char **argv, onk_config *cfg, FILE *err)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->mode = prog ? prog->default_mode : ONK_MODE_STATIC;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        int m;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) { cfg->help = 1; continue; }
        if (strcmp(a, "--realtime") == 0) { cfg->realtime = 1; continue; }
        if (strcmp(a, "--stats") == 0) { cfg->stats = 1; continue; }
        if (strcmp(a, "--trace") == 0) { cfg->trace = 1; continue; }
        if ((v = opt_value(argc, argv, &i, "--watchdog", &m)) || m) {
            char *end;
            double d = v ? strtod(v, &end) : -1;
            if (!v || end == v || *end || !(d >= 0) || d > 1e6) {
                fprintf(err, "onika: --watchdog needs a number of seconds (0: off)\n");
                return ONK_EXIT_USAGE;
            }
            cfg->watchdog_s = d > 0 ? d : -1;
            continue;
        }
        if ((v = opt_value(argc, argv, &i, "--duration", &m)) || m) {
            char *end;
            double d = v ? strtod(v, &end) : 0;
            if (!v || end == v || *end || !(d > 0) || d > 1e9) {
                fprintf(err, "onika: --duration needs a positive number of seconds\n");
                return ONK_EXIT_USAGE;
            }
            cfg->duration_s = d;
            continue;
        }
        if ((v = opt_value(argc, argv, &i, "--mode", &m)) || m) {
            if (v && strcmp(v, "static") == 0) cfg->mode = ONK_MODE_STATIC;
            else if (v && strcmp(v, "dynamic") == 0) cfg->mode = ONK_MODE_DYNAMIC;
            else {
                fprintf(err, "onika: --mode must be 'static' or 'dynamic'\n");
                return ONK_EXIT_USAGE;
            }
            continue;
        }
        if ((v = opt_value(argc, argv, &i, "--report", &m)) || m) {
            if (!v || !*v) { fprintf(err, "onika: --report needs a list of variables\n"); return ONK_EXIT_USAGE; }
            cfg->report_vars = v;
            continue;
        }
        if ((v = opt_value(argc, argv, &i, "--log-vars", &m)) || m) {
            if (!v || !*v) { fprintf(err, "onika: --log-vars needs a list of variables\n"); return ONK_EXIT_USAGE; }
            cfg->log_vars = v;
            continue;
        }
        if ((v = opt_value(argc, argv, &i, "--log", &m)) || m) {
            if (!v || !*v) { fprintf(err, "onika: --log needs a file name\n"); return ONK_EXIT_USAGE; }
            cfg->log_path = v;
            continue;
        }
        if ((v = opt_value(argc, argv, &i, "--set", &m)) || m) {
            if (!v) { fprintf(err, "onika: --set needs TASK.MODIFIER=VALUE\n"); return ONK_EXIT_USAGE; }
            if (cfg->n_sets == ONK_MAX_SETS) {
                fprintf(err, "onika: more than %d --set options\n", ONK_MAX_SETS);
                return ONK_EXIT_USAGE;
            }
            cfg->sets[cfg->n_sets++] = v;
            continue;
        }
        fprintf(err, "onika: unknown option '%s' (try --help)\n", a);
        return ONK_EXIT_USAGE;
    }
    if (cfg->log_vars && !cfg->log_path) {
        fprintf(err, "onika: --log-vars needs --log FILE.csv\n");
        return ONK_EXIT_USAGE;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* CSV log                                                             */
/* ------------------------------------------------------------------ */

#define ONK_LOG_IOBUF (64u * 1024u)

static int find_var(const onk_program *p, const char *name, size_t len)
{
    for (uint32_t v = 0; v < p->n_vars; v++)
        if (strlen(p->vars[v].name) == len && strncmp(p->vars[v].name, name, len) == 0)
            return (int)v;
    return -1;
}

int onk_log_open(onk_rt *rt)
{
    const onk_program *p = rt->prog;
    if (!rt->cfg.log_path) return 0;
    uint32_t cap = p->n_vars;
    if (rt->cfg.log_vars) {
        cap = 1;
        for (const char *c = rt->cfg.log_vars; *c; c++)
            cap += *c == ',';
    }
    rt->log_vars = calloc(cap ? cap : 1, sizeof *rt->log_vars);
    rt->log_counts = calloc(cap ? cap : 1, sizeof *rt->log_counts);
    rt->log_snap = calloc(p->table_size ? p->table_size : 8, 1);
    rt->log_iobuf = malloc(ONK_LOG_IOBUF);
    if (!rt->log_vars || !rt->log_counts || !rt->log_snap || !rt->log_iobuf) {
        fprintf(rt->err, "onika: out of memory at start-up\n");
        return ONK_EXIT_STARTUP;
    }
    if (rt->cfg.log_vars) {
        const char *s = rt->cfg.log_vars;
        while (*s) {
            size_t len = strcspn(s, ",");
            int v = find_var(p, s, len);
            if (v < 0) {
                fprintf(rt->err, "onika: --log-vars: unknown state variable '%.*s' (variables:", (int)len, s);
                for (uint32_t w = 0; w < p->n_vars; w++)
                    fprintf(rt->err, " %s", p->vars[w].name);
                fprintf(rt->err, ")\n");
                return ONK_EXIT_USAGE;
            }
            rt->log_vars[rt->n_log_vars++] = (uint32_t)v;
            s += len;
            if (*s == ',') s++;
        }
    } else {
        for (uint32_t v = 0; v < p->n_vars; v++)
            rt->log_vars[rt->n_log_vars++] = v;
    }
    rt->log = fopen(rt->cfg.log_path, "w");
    if (!rt->log) {
        fprintf(rt->err, "onika: cannot open log file %s: %s\n", rt->cfg.log_path, strerror(errno));
        return ONK_EXIT_STARTUP;
    }
    setvbuf(rt->log, rt->log_iobuf, _IOFBF, ONK_LOG_IOBUF);
    return 0;
}

/* Written once at the end of start-up, when symbolic lengths are known. */
void onk_log_header(onk_rt *rt)
{
    if (!rt->log) return;
    const onk_program *p = rt->prog;
    fputs("time,cycle", rt->log);
    for (uint32_t i = 0; i < rt->n_log_vars; i++) {
        const onk_var *v = &p->vars[rt->log_vars[i]];
        uint32_t n = rt->var_count[rt->log_vars[i]];
        if (v->len_var >= 0) {
            const onk_var *lv = &p->vars[v->len_var];
            double d = onk_elem_as_double(lv->type, rt->global + lv->offset, 0);
            n = d >= 1 && d <= v->capacity ? (uint32_t)d : v->capacity;
        }
        rt->log_counts[i] = n;
        if (v->capacity == 1)
            fprintf(rt->log, ",%s", v->name);
        else
            for (uint32_t e = 0; e < n; e++)
                fprintf(rt->log, ",%s[%u]", v->name, e);
    }
    fputc('\n', rt->log);
}

/* One row: the time t_ns of the step (or, in a free run, of the tick that
 * just ran), the row count, and a consistent snapshot of the table. */
void onk_log_row(onk_rt *rt, uint64_t t_ns)
{
    if (!rt->log) return;
    const onk_program *p = rt->prog;
    pthread_mutex_lock(&rt->log_lock);
    onk_table_lock(rt);
    memcpy(rt->log_snap, rt->global, p->table_size);
    onk_table_unlock(rt);
    fprintf(rt->log, "%.6f,%llu", (double)t_ns / 1e9, (unsigned long long)rt->steps++);
    for (uint32_t i = 0; i < rt->n_log_vars; i++) {
        const onk_var *v = &p->vars[rt->log_vars[i]];
        const uint8_t *base = rt->log_snap + v->offset;
        for (uint32_t e = 0; e < rt->log_counts[i]; e++) {
            double d = onk_elem_as_double(v->type, base, e);
            switch (v->type) {
            case ONK_BOOL: case ONK_I32: case ONK_U32: fprintf(rt->log, ",%.0f", d); break;
            case ONK_I64: { int64_t x; memcpy(&x, base + 8u * e, 8); fprintf(rt->log, ",%lld", (long long)x); break; }
            case ONK_F32: fprintf(rt->log, ",%.9g", d); break;
            case ONK_F64: fprintf(rt->log, ",%.15g", d); break;
            }
        }
    }
    fputc('\n', rt->log);
    pthread_mutex_unlock(&rt->log_lock);
}

void onk_log_close(onk_rt *rt)
{
    if (rt->log) {
        int bad = ferror(rt->log);
        if (fclose(rt->log) != 0 || bad)
            fprintf(rt->err, "onika: warning: writing the log file %s failed: it is incomplete\n", rt->cfg.log_path);
        rt->log = NULL;
    }
    free(rt->log_iobuf);
    free(rt->log_vars);
    free(rt->log_counts);
    free(rt->log_snap);
    rt->log_iobuf = NULL;
    rt->log_vars = rt->log_counts = NULL;
    rt->log_snap = NULL;
}

/* ------------------------------------------------------------------ */
/* real-time clock                                                     */
/* ------------------------------------------------------------------ */

static struct timespec ts_add(struct timespec a, uint64_t ns)
{
    uint64_t total = (uint64_t)a.tv_nsec + ns % 1000000000u;
    a.tv_sec += (time_t)(ns / 1000000000u + total / 1000000000u);
    a.tv_nsec = (long)(total % 1000000000u);
    return a;
}

static int64_t ts_diff_ns(struct timespec a, struct timespec b) /* a - b */
{
    return (int64_t)(a.tv_sec - b.tv_sec) * 1000000000 + (a.tv_nsec - b.tv_nsec);
}

/* The common time origin of every subsystem's ticks (threads idle). */
void onk_rt_set_t0(onk_rt *rt)
{
    clock_gettime(CLOCK_MONOTONIC, &rt->t0);
    rt->t0_set = 1;
}

/* Longest single sleep: a stop request (another subsystem failed or ended
 * the application) is seen within this time even by a slow subsystem. */
#define ONK_SLEEP_SLICE_NS 20000000u

/* Sleep until t0 + t_ns (absolute, CLOCK_MONOTONIC); record subsystem ss's
 * lateness.  Returns -1, without recording, if a signal arrived or a stop
 * was requested first. */
int onk_ss_wait(onk_rt *rt, onk_ss_rt *ss, uint64_t t_ns)
{
    struct timespec target = ts_add(rt->t0, t_ns), now;
    for (;;) {
        if (atomic_load(&onk_signal_received) || atomic_load(&rt->stop) != ONK_RUNNING) return -1;
        clock_gettime(CLOCK_MONOTONIC, &now);
        int64_t left = ts_diff_ns(target, now);
        if (left <= 0) break;
        struct timespec wake = left > (int64_t)ONK_SLEEP_SLICE_NS ? ts_add(now, ONK_SLEEP_SLICE_NS) : target;
        int r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, NULL);
        if (r == 0 && left <= (int64_t)ONK_SLEEP_SLICE_NS) {
            clock_gettime(CLOCK_MONOTONIC, &now);
            break;
        }
        /* EINTR (a signal: checked above) or a slice ended: loop */
    }
    int64_t late = ts_diff_ns(now, target);
    if (late < 0) late = 0;
    uint64_t bin = (uint64_t)late / 1000u;
    ss->hist[bin < ONK_HIST_BINS ? bin : ONK_HIST_BINS]++;
    ss->lat_n++;
    ss->lat_sum_ns += (uint64_t)late;
    if ((uint64_t)late > ss->lat_max_ns) ss->lat_max_ns = (uint64_t)late;
    return 0;
}

/* After a tick: an overrun if the work ended after the next tick's time. */
void onk_ss_after_tick(onk_rt *rt, onk_ss_rt *ss, uint64_t next_ns)
{
    struct timespec now, next = ts_add(rt->t0, next_ns);
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (ts_diff_ns(now, next) > 0) ss->overruns++;
}

/* "N ticks, M overruns, lateness mean ..., p99 ..., max ..." for the
 * subsystems s0 .. s1-1 together. */
static void stats_line(onk_rt *rt, const char *what, uint32_t s0, uint32_t s1)
{
    uint64_t n = 0, sum = 0, max = 0, over = 0;
    for (uint32_t s = s0; s < s1; s++) {
        const onk_ss_rt *ss = &rt->ss[s];
        n += ss->lat_n;
        sum += ss->lat_sum_ns;
        if (ss->lat_max_ns > max) max = ss->lat_max_ns;
        over += ss->overruns;
    }
    if (n == 0) {
        fprintf(rt->err, "onika: realtime:%s no tick run\n", what);
        return;
    }
    uint64_t want = (n * 99 + 99) / 100, cum = 0; /* ceil(0.99 n) */
    uint32_t b;
    for (b = 0; b < ONK_HIST_BINS; b++) {
        for (uint32_t s = s0; s < s1; s++) cum += rt->ss[s].hist[b];
        if (cum >= want) break;
    }
    char p99[48];
    if (b < ONK_HIST_BINS)
        snprintf(p99, sizeof p99, "%u us", b + 1);
    else
        snprintf(p99, sizeof p99, ">%u us", ONK_HIST_BINS);
    fprintf(rt->err, "onika: realtime:%s %llu ticks, %llu overruns, lateness mean %.1f us, p99 %s, max %.1f us\n",
            what, (unsigned long long)n, (unsigned long long)over, (double)sum / (double)n / 1e3, p99,
            (double)max / 1e3);
}

/* At shutdown (threads stopped): every subsystem's ticks together, then,
 * with several subsystems, each one's. */
void onk_rt_stats(onk_rt *rt)
{
    uint32_t n = rt->prog->n_subsystems;
    stats_line(rt, "", 0, n);
    for (uint32_t s = 0; n > 1 && s < n; s++) {
        char what[128];
        snprintf(what, sizeof what, " subsystem %s:", rt->ss[s].def->name);
        stats_line(rt, what, s, s + 1);
    }
    /* Tasks whose Cycle took longer than their period. */
    for (uint32_t t = 0; t < rt->prog->n_tasks; t++) {
        const onk_task_rt *ts = &rt->tasks[t];
        if (!ts->overruns) continue;
        uint64_t per = rt->prog->subsystems[ts->def->subsystem].tick_ns * (ts->def->divisor ? ts->def->divisor : 1);
        fprintf(rt->err, "onika: realtime: task %s: %llu overruns (Cycle longer than its period %.3f ms), "
                "longest Cycle %.3f ms\n", ts->def->name, (unsigned long long)ts->overruns, (double)per / 1e6,
                (double)ts->cycle_max_ns / 1e6);
    }
}

/* ------------------------------------------------------------------ */
/* entry points                                                        */
/* ------------------------------------------------------------------ */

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
    case ONK_EXIT_DURATION: return "duration elapsed before completion";
    case ONK_EXIT_SIGINT: return "interrupted (SIGINT)";
    case ONK_EXIT_SIGTERM: return "terminated (SIGTERM)";
    default: return "stopped";
    }
}

/* The handler first: a signal from here on (even during start-up) ends in
 * the orderly shutdown.  Both signals are unblocked (a blocked mask can be
 * inherited through exec). */
static void signals_install(struct sigaction *old_int, struct sigaction *old_term, sigset_t *old_mask)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    atomic_store(&onk_signal_received, 0);
    sigaction(SIGINT, &sa, old_int);
    sigaction(SIGTERM, &sa, old_term);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_UNBLOCK, &set, old_mask);
}

static void signals_restore(const struct sigaction *old_int, const struct sigaction *old_term,
                            const sigset_t *old_mask)
{
    sigaction(SIGINT, old_int, NULL);
    sigaction(SIGTERM, old_term, NULL);
    pthread_sigmask(SIG_SETMASK, old_mask, NULL);
}

static int main_io(const onk_program *prog, int argc, char **argv, FILE *out, FILE *err);

int onk_main_io(const onk_program *prog, int argc, char **argv, FILE *out, FILE *err)
{
    struct sigaction old_int, old_term;
    sigset_t old_mask;
    signals_install(&old_int, &old_term, &old_mask);
    int rc = main_io(prog, argc, argv, out, err);
    signals_restore(&old_int, &old_term, &old_mask);
    return rc;
}

static int main_io(const onk_program *prog, int argc, char **argv, FILE *out, FILE *err)
{
    onk_config cfg;
    int rc = onk_parse_args(prog, argc, argv, &cfg, err);
    if (rc) return rc;
    if (cfg.help) {
        usage(out, argc > 0 ? argv[0] : NULL, prog);
        return ONK_EXIT_DONE;
    }
    if (cfg.report_vars && report(prog, NULL, cfg.report_vars, err) != 0)
        return ONK_EXIT_USAGE;
    int code;
    onk_rt *rt = onk_rt_new(prog, &cfg, out, err, &code);
    if (!rt) {
        fprintf(err, "onika: %s: %s, nothing started (exit %d)\n", prog && prog->name ? prog->name : "application",
                code == ONK_EXIT_USAGE ? "usage error" : "start-up error", code);
        return code;
    }

    rc = onk_rt_start(rt);
    if (rc == ONK_RUNNING)
        rc = onk_rt_run(rt);
    onk_rt_shutdown(rt);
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
    fprintf(rc == ONK_EXIT_DONE ? out : err, "onika: %s: %s at t=%.6f s (exit %d)\n",
            prog->name ? prog->name : "application", exit_reason(rc), (double)rt->now_ns / 1e9, rc);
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
    struct sigaction old_int, old_term;
    sigset_t old_mask;
    signals_install(&old_int, &old_term, &old_mask);
    return main_io(prog, argc, argv, stdout, stderr);
}
