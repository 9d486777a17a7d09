/*
 * onk_serve.h - the operator's endpoint (--serve; onika.h, OPERATOR and
 * COMMAND LINE; docs/operator-protocol.md), for the front end (onk_main.c).
 * It calls the executive's public functions; the executive knows it only
 * as an observer (onk_serve_row, _note, _result, wired by onk_main).
 *
 * Order of use:
 *   onk_serve_open     after onk_rt_new: the socket bound and listening,
 *                      its address said ("onika: serving on ...")
 *   onk_rt_observe     with the onk_serve_* hooks below (and timing = 1)
 *   onk_rt_start       calls onk_serve_started (the start-up values)
 *   onk_serve_start    the server's thread: clients are answered
 *   onk_rt_run
 *   onk_serve_close    at every end (after onk_rt_shutdown): pending
 *                      requests answered, clients closed, socket removed
 */
#ifndef ONK_SERVE_H
#define ONK_SERVE_H

#include "onika.h"

#include <stdatomic.h>

typedef struct onk_serve onk_serve;

/* The address of cfg->serve (see onk_config) bound; token: "" or the
 * token every request must carry.  NULL with *code = ONK_EXIT_STARTUP and
 * a message on err when it cannot be (an address refused, a socket that
 * exists, a path that cannot be made). */
onk_serve *onk_serve_open(onk_rt *rt, const char *token, FILE *err, int *code);
/* The time from which the endpoint wants the next row (the observer's
 * row_due_ns). */
const onk_atomic_u64 *onk_serve_row_due(onk_serve *s);
/* The program paused: the last instant's table, kept for reads. */
void onk_serve_paused(onk_serve *s, const onk_row *row);

/* The observer's parts. */
int onk_serve_started(onk_serve *s, onk_rt *rt);          /* main thread: 0 */
void onk_serve_row(onk_serve *s, const onk_row *row);     /* control threads */
void onk_serve_note(onk_serve *s, const onk_note *note);  /* any thread     */
void onk_serve_result(onk_serve *s, const onk_cmd_result *r); /* any thread */

/* The socket's file removed now (the program ends at once: the watchdog's
 * flush, a fatal signal).  Async-signal-safe; once. */
void onk_serve_unlink(onk_serve *s);
/* The socket's path ("" for TCP), for onk_fatal_socket. */
const char *onk_serve_path(const onk_serve *s);

/* The server's thread started.  0, or -1 (said on err). */
int onk_serve_start(onk_serve *s);

/* Stop the thread (pending requests get -32004, what is queued for the
 * clients is sent for at most 200 ms), close every socket, remove the
 * socket file, free.  NULL: nothing. */
void onk_serve_close(onk_serve *s);

#endif
