/*
 * onk_fatal.c - a program that cannot shut down in order (onika.h, ENTRY
 * POINTS: "Fatal ends"): a module that crashes (SIGSEGV, SIGBUS, SIGFPE,
 * SIGILL, SIGABRT) or calls exit().
 *
 * The handler says which task and routine was running, at which time and
 * cycle, from the watchdog's marks, with async-signal-safe calls only
 * (write(2), atomics, digits formatted by hand); asks the run log's thread
 * to write out the rows it holds, whole, and the metadata; then raises the
 * signal again with its default action, so that the exit status and the
 * core dump stay the standard ones; the operator's socket is removed.  A module that calls exit() while the
 * application runs is said to have done so, and the program ends with
 * ONK_EXIT_ERROR: it never looks like a completed application.
 */
#define _POSIX_C_SOURCE 200809L
#include "onk_fatal.h"
#include "onk_log.h"
#include "onk_util.h"
#include "onk_watchdog.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static onk_rt *_Atomic watched_rt;
static onk_runlog *_Atomic watched_log;
static const char *_Atomic watched_socket;

void onk_fatal_socket(const char *path)
{
    atomic_store(&watched_socket, path && *path ? path : NULL);
}

void onk_fatal_watch(onk_rt *rt, onk_runlog *log)
{
    atomic_store(&watched_log, log);
    atomic_store(&watched_rt, rt);
}

/* "onika: WHAT in task pid (subsystem arm), in its Cycle routine, at
 * t=..., cycle N: TAIL" on stderr; the run log written out, ended by
 * "WHAT in task ...". */
static void report(const char *what, const char *tail)
{
    char where[512] = "", line[1200], reason[600];
    onk_rt *rt = atomic_load(&watched_rt);
    if (rt) onk_rt_where(rt, where, sizeof where);
    size_t k = onk_put_str(reason, sizeof reason, what);
    k += onk_put_str(reason + k, sizeof reason - k, " ");
    k += onk_put_str(reason + k, sizeof reason - k, where);
    reason[k] = 0;
    size_t n = onk_put_str(line, sizeof line, "onika: ");
    n += onk_put_str(line + n, sizeof line - n, reason);
    n += onk_put_str(line + n, sizeof line - n, ": ");
    n += onk_put_str(line + n, sizeof line - n, tail);
    n += onk_put_str(line + n, sizeof line - n, "\n");
    ssize_t w = write(2, line, n);
    (void)w;
    const char *sock = atomic_exchange(&watched_socket, NULL);
    if (sock) unlink(sock); /* the operator's socket: not left behind */
    onk_runlog *log = atomic_load(&watched_log);
    if (log) onk_runlog_crash_flush(log, reason);
}

static void on_fatal(int sig)
{
    char what[64];
    size_t n = onk_put_str(what, sizeof what, "fatal signal ");
    n += onk_put_str(what + n, sizeof what - n, onk_signal_name(sig));
    what[n] = 0;
    report(what, "the program ends at once; the run log is whole up to the last finished tick");
    raise(sig); /* SA_RESETHAND: the default action, with its exit status and core dump */
}

static void at_exit(void)
{
    if (!atomic_load(&watched_rt)) return; /* not while an application runs: the ordinary end */
    report("exit() was called", "the application did not complete (exit 1)");
    _exit(ONK_EXIT_ERROR);
}

void onk_fatal_install(void)
{
    static const int sigs[] = { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT };
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal;
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) sigaction(sigs[i], &sa, NULL);
    atexit(at_exit);
}
