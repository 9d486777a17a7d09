/*
 * onk_args.c - the program's command line (onika.h, COMMAND LINE), parsed
 * with getopt_long: every option in its "--opt VALUE" and "--opt=VALUE"
 * forms, and the usage text.  Nothing here runs the application.
 */
#define _GNU_SOURCE /* getopt_long */
#include "onk_args.h"
#include "onk_util.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

void onk_usage(FILE *f, const char *argv0, const onk_program *prog)
{
    fprintf(f,
            "usage: %s [options]\n"
            "Runs the Onika application '%s' (runtime ABI %d).\n"
            "  --duration SECONDS     stop after this (simulated or real) time (exit 5 if not done)\n"
            "  --realtime             real-time clock (default: simulated, as fast as possible)\n"
            "  --mode static|dynamic  reconfiguration mode (default: %s)\n"
            "  --log FILE.csv         the run log: a CSV row of state variables every base tick, and\n"
            "                         FILE.csv.json with the columns, constants, transitions and errors\n"
            "  --log-vars a,b,c       variables to log (default: all; constants go to FILE.csv.json)\n"
            "  --log-every N          log every Nth tick (default 1), and every tick that ends a job\n"
            "  --log-special          the log may be a FIFO or a device (else only a regular file or a terminal)\n"
            "  --set TASK.MOD=V[,V]   override a task modifier (repeatable)\n"
            "  --stats                print each task's Cycle count and each subsystem's ticks at the end\n"
            "  --report a,b,c         print the final values of these state variables at the end\n"
            "  --watchdog SECONDS     end the program (exit 6) when a task routine runs longer than this\n"
            "                         (default: max(1 s, 100 task periods); Init and Kill 30 s; 0: off)\n"
            "  --trace                print every Init, On, Off, Kill, Error and Clear call\n"
            "  --serve [ADDRESS]      the operator's endpoint (JSON-RPC 2.0, one message a line): a Unix\n"
            "                         socket PATH (default: $XDG_RUNTIME_DIR/onika-APP-PID.sock, else\n"
            "                         PROGRAM.sock beside the program), or tcp:HOST:PORT (PORT 0: any)\n"
            "  --serve-token FILE     every request must carry the token in FILE's first line (needed\n"
            "                         for a TCP address that is not loopback)\n"
            "  --replay-operator FILE.csv.json  apply the operator's actions recorded in that run's\n"
            "                         metadata at the same ticks (simulated clock)\n"
            "  --render DIR           render the robot offscreen into DIR/frame_NNNNNN.png (the job and\n"
            "                         the time on each frame; needs OpenGL through EGL, e.g. Mesa's)\n"
            "  --render-rate HZ       frames per second of the program's time (default 30)\n"
            "  --render-at-transitions  also one still DIR/still_NNN_JOB.png as each job begins\n"
            "  --help                 this text\n"
            "exit codes: 0 done, 1 task/job error, 2 usage, 3 job timeout, 4 start-up error,\n"
            "            5 duration elapsed, 6 watchdog (a routine hangs), 7 the run log cannot be written,\n"
            "            130 SIGINT, 143 SIGTERM\n",
            argv0 ? argv0 : "onika", prog && prog->name ? prog->name : "?", ONK_ABI_VERSION,
            prog && prog->default_mode == ONK_MODE_DYNAMIC ? "dynamic" : "static");
}

enum { O_DURATION = 256, O_REALTIME, O_MODE, O_LOG, O_LOG_VARS, O_LOG_EVERY, O_LOG_SPECIAL, O_SET, O_STATS,
       O_REPORT, O_WATCHDOG, O_TRACE, O_SERVE, O_SERVE_TOKEN, O_REPLAY_OPERATOR,
       O_RENDER, O_RENDER_RATE, O_RENDER_AT, O_HELP };

static const struct option options[] = {
    { "duration", required_argument, NULL, O_DURATION },
    { "realtime", no_argument, NULL, O_REALTIME },
    { "mode", required_argument, NULL, O_MODE },
    { "log", required_argument, NULL, O_LOG },
    { "log-vars", required_argument, NULL, O_LOG_VARS },
    { "log-every", required_argument, NULL, O_LOG_EVERY },
    { "log-special", no_argument, NULL, O_LOG_SPECIAL },
    { "set", required_argument, NULL, O_SET },
    { "stats", no_argument, NULL, O_STATS },
    { "report", required_argument, NULL, O_REPORT },
    { "watchdog", required_argument, NULL, O_WATCHDOG },
    { "trace", no_argument, NULL, O_TRACE },
    { "serve", optional_argument, NULL, O_SERVE },
    { "serve-token", required_argument, NULL, O_SERVE_TOKEN },
    { "replay-operator", required_argument, NULL, O_REPLAY_OPERATOR },
    { "render", required_argument, NULL, O_RENDER },
    { "render-rate", required_argument, NULL, O_RENDER_RATE },
    { "render-at-transitions", no_argument, NULL, O_RENDER_AT },
    { "help", no_argument, NULL, O_HELP },
    { NULL, 0, NULL, 0 },
};

/* What an option needs, said when its value is missing or wrong. */
static const char *needs(int o)
{
    switch (o) {
    case O_DURATION: return "--duration needs a positive number of seconds";
    case O_MODE: return "--mode must be 'static' or 'dynamic'";
    case O_LOG: return "--log needs a file name";
    case O_LOG_VARS: return "--log-vars needs a list of variables";
    case O_LOG_EVERY: return "--log-every needs a whole number of ticks, 1 or more";
    case O_SET: return "--set needs TASK.MODIFIER=VALUE";
    case O_REPORT: return "--report needs a list of variables";
    case O_WATCHDOG: return "--watchdog needs a number of seconds (0: off)";
    case O_SERVE: return "--serve needs a socket path or tcp:HOST:PORT (or nothing: the default socket)";
    case O_SERVE_TOKEN: return "--serve-token needs a file name";
    case O_REPLAY_OPERATOR: return "--replay-operator needs a run log's metadata file (FILE.csv.json)";
    case O_RENDER: return "--render needs a folder for the frames";
    case O_RENDER_RATE: return "--render-rate needs frames per second, above 0 and at most 1000";
    }
    return "an option needs a value";
}

static int number(const char *v, double *d)
{
    return onk_strict_number(v, -1, d) == ONK_NUM_OK;
}

int onk_parse_args(const onk_program *prog, int argc, char **argv, onk_config *cfg, FILE *err)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->mode = prog ? prog->default_mode : ONK_MODE_STATIC;
    opterr = 0;  /* the messages are ours */
    optind = 0;  /* a full restart of getopt (GNU): parse may be called again */
    int o, at;
    /* "+": stop at the first argument that is not an option; ":": a missing
     * value is ':' */
    while (at = optind ? optind : 1, (o = getopt_long(argc, argv, "+:h", options, NULL)) != -1) {
        const char *v = optarg;
        double d;
        switch (o) {
        case 'h': case O_HELP: cfg->help = 1; break;
        case O_REALTIME: cfg->realtime = 1; break;
        case O_STATS: cfg->stats = 1; break;
        case O_TRACE: cfg->trace = 1; break;
        case O_LOG_SPECIAL: cfg->log_special = 1; break;
        case O_WATCHDOG:
            if (!number(v, &d) || !(d >= 0) || d > 1e6) goto bad;
            cfg->watchdog_s = d > 0 ? d : -1;
            break;
        case O_DURATION:
            if (!number(v, &d) || !(d > 0) || d > 1e9) goto bad;
            cfg->duration_s = d;
            break;
        case O_MODE:
            if (strcmp(v, "static") == 0) cfg->mode = ONK_MODE_STATIC;
            else if (strcmp(v, "dynamic") == 0) cfg->mode = ONK_MODE_DYNAMIC;
            else goto bad;
            break;
        case O_REPORT: if (!*v) goto bad; cfg->report_vars = v; break;
        case O_LOG_VARS: if (!*v) goto bad; cfg->log_vars = v; break;
        case O_LOG: if (!*v) goto bad; cfg->log_path = v; break;
        case O_SERVE:
            /* optional_argument takes only "--serve=ADDR": "--serve ADDR" too,
             * when the next argument is not an option */
            if (!v && optind < argc && argv[optind][0] && argv[optind][0] != '-') v = argv[optind++];
            if (v && !*v) goto bad;
            cfg->serve = v ? v : "";
            break;
        case O_SERVE_TOKEN: if (!*v) goto bad; cfg->serve_token = v; break;
        case O_REPLAY_OPERATOR: if (!*v) goto bad; cfg->replay_operator = v; break;
        case O_RENDER: if (!*v) goto bad; cfg->render_dir = v; break;
        case O_RENDER_AT: cfg->render_at_transitions = 1; break;
        case O_RENDER_RATE:
            if (!number(v, &d) || !(d > 0) || d > 1000) goto bad;
            cfg->render_rate = d;
            break;
        case O_LOG_EVERY: {
            char *end;
            unsigned long n = strtoul(v, &end, 10);
            if (!*v || *v < '0' || *v > '9' || *end || n < 1 || n > 1000000000ul) goto bad;
            cfg->log_every = (uint32_t)n;
            break;
        }
        case O_SET:
            if (cfg->n_sets == ONK_MAX_SETS) {
                fprintf(err, "onika: more than %d --set options\n", ONK_MAX_SETS);
                return ONK_EXIT_USAGE;
            }
            cfg->sets[cfg->n_sets++] = v;
            break;
        case ':': /* a value is missing: optopt is the option's code */
            o = optopt;
            goto bad;
        default: /* '?': unknown, or ambiguous */
            fprintf(err, "onika: unknown option '%s' (try --help)\n", at < argc ? argv[at] : "?");
            return ONK_EXIT_USAGE;
        }
        continue;
    bad:
        if (v && (o == O_DURATION || o == O_WATCHDOG || o == O_RENDER_RATE))
            fprintf(err, "onika: %s, in decimal (for example 2.5 or 1e-3), not '%s'\n", needs(o), v);
        else if (v && o == O_LOG_EVERY)
            fprintf(err, "onika: %s (for example 10), not '%s'\n", needs(o), v);
        else
            fprintf(err, "onika: %s\n", needs(o));
        return ONK_EXIT_USAGE;
    }
    if (optind < argc) {
        fprintf(err, "onika: unknown option '%s' (try --help)\n", argv[optind]);
        return ONK_EXIT_USAGE;
    }
    if (cfg->log_vars && !cfg->log_path) {
        fprintf(err, "onika: --log-vars needs --log FILE.csv\n");
        return ONK_EXIT_USAGE;
    }
    if (cfg->log_special && !cfg->log_path) {
        fprintf(err, "onika: --log-special needs --log FILE\n");
        return ONK_EXIT_USAGE;
    }
    if (cfg->log_every && !cfg->log_path) {
        fprintf(err, "onika: --log-every needs --log FILE.csv\n");
        return ONK_EXIT_USAGE;
    }
    if (cfg->serve_token && !cfg->serve) {
        fprintf(err, "onika: --serve-token needs --serve\n");
        return ONK_EXIT_USAGE;
    }
    if ((cfg->render_rate > 0 || cfg->render_at_transitions) && !cfg->render_dir) {
        fprintf(err, "onika: --render-rate and --render-at-transitions need --render DIR\n");
        return ONK_EXIT_USAGE;
    }
    if (cfg->replay_operator && cfg->realtime) {
        fprintf(err, "onika: --replay-operator needs the simulated clock (not --realtime)\n");
        return ONK_EXIT_USAGE;
    }
    return 0;
}

int onk_read_token(const char *path, char *tok, size_t cap, FILE *err)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(err, "onika: --serve-token: cannot read %s: %s\n", path, strerror(errno));
        return ONK_EXIT_STARTUP;
    }
    char line[1024];
    int got = fgets(line, sizeof line, f) != NULL;
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        fprintf(err, "onika: --serve-token: cannot read %s\n", path);
        return ONK_EXIT_STARTUP;
    }
    size_t b = 0, e = got ? strcspn(line, "\r\n") : 0;
    while (b < e && isspace((unsigned char)line[b])) b++;
    while (e > b && isspace((unsigned char)line[e - 1])) e--;
    if (e == b) {
        fprintf(err, "onika: --serve-token: %s holds no token (its first line is empty): write one in it\n", path);
        return ONK_EXIT_STARTUP;
    }
    if (e - b >= cap) {
        fprintf(err, "onika: --serve-token: the token in %s is longer than %zu bytes\n", path, cap - 1);
        return ONK_EXIT_STARTUP;
    }
    memcpy(tok, line + b, e - b);
    tok[e - b] = 0;
    return 0;
}
