/*
 * onk_serve_impl.h - the operator's endpoint from inside (onk_serve.c, its
 * socket and thread; onk_serve_rpc.c, the methods; onk_serve_json.c, the
 * program in JSON; onk_serve_conn.c, a client's buffers; onk_serve_tap.c,
 * what the control threads hand over).  Only onk_serve.h is for the rest
 * of the front end.
 *
 * Threads: the control threads touch only the tap (onk_serve_tap.c: lock-
 * free rings and atomics).  Everything else here belongs to the server's
 * thread, once it runs; before that, to the thread that opened it
 * (onk_main), which also takes the snapshot of the start-up values.
 */
#ifndef ONK_SERVE_IMPL_H
#define ONK_SERVE_IMPL_H

#include "onk_ring.h"
#include "onk_serve.h"

#include <jansson.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>
#include <sys/types.h>

#define ONK_SRV_CLIENTS 64           /* clients at once                      */
#define ONK_SRV_LINE (1u << 20)      /* longest request line (bytes, no \n)   */
#define ONK_SRV_OUT (4u << 20)       /* a client's output buffer (bytes)      */
#define ONK_SRV_OUT_SAMPLES (3u << 20) /* samples only while less is queued:
                                        the rest is kept for replies         */
#define ONK_SRV_SUBS 256             /* subscriptions, all clients together  */
#define ONK_SRV_PENDING 4096         /* requests awaiting a result           */
#define ONK_SRV_TIMEOUT_NS 5000000000ull /* a result that never comes        */
#define ONK_SRV_TOKEN 512            /* bytes of a token, with its NUL       */

/* Error codes of docs/operator-protocol.md */
enum {
    ONK_RPC_PARSE = -32700, ONK_RPC_INVALID = -32600, ONK_RPC_METHOD = -32601, ONK_RPC_PARAMS = -32602,
    ONK_RPC_REFUSED = -32001, ONK_RPC_TOKEN = -32002, ONK_RPC_FULL = -32003, ONK_RPC_ENDING = -32004,
    ONK_RPC_LONG = -32005
};

/* ---- a client's connection (onk_serve_conn.c) ---- */
typedef struct {
    int fd;                    /* -1: a free slot                            */
    uint32_t gen;              /* bumped at each use of the slot: a result
                                  for a client gone finds another gen       */
    char *in;                  /* ONK_SRV_LINE + 1 bytes: the line so far   */
    size_t in_len;
    int skipping;              /* a line too long: dropped up to its \n      */
    char *out;                 /* ONK_SRV_OUT bytes: queued for the client  */
    size_t out_head, out_len;  /* sent up to out_head, queued up to out_len */
    int eof;                   /* the client sends no more                   */
    int dead;                  /* closed at the next turn of the loop        */
    uint32_t waiting;          /* its requests awaiting a result             */
} onk_conn;

/* A complete line (without its \n, and a \r before it), or a line too
 * long (line NULL, n its length so far). */
typedef void (*onk_line_fn)(void *user, onk_conn *c, const char *line, size_t n);

int onk_conn_open(onk_conn *c, int fd);        /* 0, or -1: no memory       */
void onk_conn_close(onk_conn *c);              /* the fd closed, freed      */
/* Where to read into, and how much room (0: a line of ONK_SRV_LINE bytes
 * and no end: call onk_conn_scan, which drops it). */
char *onk_conn_room(onk_conn *c, size_t *room);
/* n more bytes were put at onk_conn_room: each line they end to fn. */
void onk_conn_scan(onk_conn *c, size_t n, onk_line_fn fn, void *user);
/* Bytes given by the caller (tests): onk_conn_room + onk_conn_scan. */
void onk_conn_feed(onk_conn *c, const char *data, size_t n, onk_line_fn fn, void *user);
/* Where a message may be written, and *room: the bytes it may take (a \n
 * after them is reserved), so that no more than ONK_SRV_OUT bytes are
 * queued (a sample: ONK_SRV_OUT_SAMPLES).  onk_conn_compact first makes
 * all of it usable (a memmove, so only when a message did not fit). */
char *onk_conn_out_room(onk_conn *c, size_t *room, int sample);
void onk_conn_compact(onk_conn *c);
void onk_conn_out_commit(onk_conn *c, size_t n);   /* n bytes and a \n       */
int onk_conn_put(onk_conn *c, const char *s, size_t n, int sample); /* 0, -1, -2 */
/* Send what is queued, without waiting.  0, or -1: the client is gone. */
int onk_conn_flush(onk_conn *c);

/* ---- the tap: rows and results from the control threads (onk_serve_tap.c) ---- */
typedef struct {
    uint64_t t_ns, cycle;      /* t_ns ONK_SAMPLE_START: the table before the
                                  first instant (said as time 0, cycle 0)   */
    uint8_t table[];           /* table_size bytes                           */
} onk_sample;
#define ONK_SAMPLE_START UINT64_MAX

enum { ONK_TAP_RESULT = 0, ONK_TAP_TRANSITION = 1 };
typedef struct {
    int kind;                  /* ONK_TAP_*                                  */
    uint32_t subsystem;        /* a transition's                             */
    int32_t from, to;          /* a transition's steps                       */
    onk_cmd_result r;          /* a result                                   */
} onk_tapev;

typedef struct {
    uint32_t table_size;
    ring samples;              /* onk_sample: the rows asked for             */
    ring events;               /* onk_tapev                                  */
    _Atomic uint64_t period_ns;   /* rows wanted every period_ns of program
                                     time (0: none); set by the server       */
    _Atomic uint64_t next_due;    /* the time of the next row wanted         */
    atomic_int want_one;          /* one row wanted now (read, real time)    */
    atomic_int keep_latest;       /* every row kept in `latest` (simulated,
                                     while the program may pause)            */
    _Atomic uint64_t row_due;     /* the executive gives a row at the first
                                     instant whose time is >= this (0: now;
                                     UINT64_MAX: none wanted): the
                                     observer's row_due_ns                   */
    _Atomic uint64_t rows_dropped;   /* rows wanted, the ring full           */
    _Atomic uint64_t events_dropped; /* results and transitions, ring full   */
    /* the latest row, a triple buffer: one producer at a time (the
     * simulated clock's rows come from one thread), one consumer */
    onk_sample *latest[3];
    int back;                  /* the producer's                             */
    int front;                 /* the consumer's                             */
    atomic_int middle;         /* index | 4 when it holds a newer row        */
    int have_latest;           /* the consumer has one                       */
} onk_tap;

int onk_tap_init(onk_tap *t, uint32_t table_size);  /* 0, or -1: no memory */
void onk_tap_free(onk_tap *t);
/* control threads: never wait, allocate or do I/O */
void onk_tap_row(onk_tap *t, const onk_row *row);
/* The server changed what the tap wants (a read, the period, keep_latest):
 * rows again from the next instant, until the tap has seen one. */
void onk_tap_wake(onk_tap *t);
/* row as the latest (keep_latest), and nothing else (a producer's call) */
void onk_tap_keep(onk_tap *t, const onk_row *row);
void onk_tap_result(onk_tap *t, const onk_cmd_result *r);
void onk_tap_transition(onk_tap *t, uint32_t subsystem, int32_t from, int32_t to);
/* the server's thread: the latest row kept, or NULL */
const onk_sample *onk_tap_latest(onk_tap *t);

/* ---- what the server knows of the program ---- */
typedef struct {
    double *val;               /* count values: as the endpoint knows them  */
    double *pend;              /* count values: a deferred set, for the next On */
    uint32_t len;              /* its length                                 */
    int resolved;              /* len is known (not a symbolic length of a
                                  task not created at start-up)             */
    uint32_t n_pend;           /* values in pend (0: none)                   */
    const char *str;           /* a string or path modifier's value          */
} onk_modval;

typedef struct {
    uint32_t id;               /* its number for the client                  */
    int conn;                  /* client slot                                */
    uint32_t gen;
    uint32_t n_vars;
    uint32_t *vars;            /* [n_vars] variable indices                  */
    uint64_t period_ns;        /* of program time                            */
    uint64_t next_ns;          /* the time of its next sample                */
    uint64_t samples, dropped;
    uint64_t ring_drops_seen;  /* the tap's drops at its last sample         */
} onk_sub;

typedef enum { ONK_PEND_CMD = 0, ONK_PEND_READ } onk_pend_kind;
typedef struct {
    onk_pend_kind kind;
    uint64_t cmd_id;           /* ONK_PEND_CMD: onk_cmd.id                   */
    int conn;                  /* client slot, -1: a notification            */
    uint32_t gen;
    json_t *id;                /* the request's id (owned), NULL: none        */
    char target[160];          /* what the command named (the result's)     */
    uint64_t deadline_ns;      /* 0: none (step: after its n-th instant)     */
    uint32_t n_vars;           /* ONK_PEND_READ                              */
    uint32_t *vars;
} onk_pend;

struct onk_serve {
    onk_rt *rt;
    const onk_program *prog;
    FILE *err;
    int realtime;
    int replaying;             /* --replay-operator: it may pause by itself */
    /* the socket */
    int lfd;                   /* listening                                  */
    int wake[2];               /* a pipe: onk_serve_close wakes the thread   */
    int is_unix;
    char path[108];            /* the Unix socket's path                      */
    dev_t dev;                 /* and the file made, to unlink only that one */
    ino_t ino;
    atomic_int unlinked;
    char addr[160];            /* "unix:PATH", "tcp:HOST:PORT"                */
    char token[ONK_SRV_TOKEN]; /* "" : none                                  */
    pthread_t thread;
    int running;
    atomic_int stop;
    uint64_t backoff_ns;       /* accept failed (no descriptors): until then */
    uint64_t now;              /* the thread's clock at this turn (ns)       */
    /* the control threads' side */
    onk_tap tap;
    /* clients */
    onk_conn conns[ONK_SRV_CLIENTS];
    uint32_t n_conns;
    /* the program as it started (onk_serve_started) */
    int started;
    uint32_t *var_count;       /* [n_vars] resolved counts                    */
    const char **elem_names;   /* [sum of capacities] or NULL entries        */
    uint32_t *elem_base;       /* [n_vars] first entry in elem_names          */
    onk_modval *mods;          /* [sum of tasks' modifiers]                   */
    uint32_t *mod_base;        /* [n_tasks] first entry in mods               */
    /* requests */
    uint64_t next_cmd;
    uint32_t next_sub;
    onk_pend pend[ONK_SRV_PENDING];
    uint32_t n_pend;
    onk_sub subs[ONK_SRV_SUBS];
    uint32_t n_subs;
    /* counters (status' "monitor") */
    uint64_t samples_sent, samples_dropped, commands, commands_dropped;
};

/* ---- a request being answered ---- */
typedef struct {
    onk_serve *s;
    int ci;                    /* its client's slot                          */
    uint32_t gen;
    json_t *id;                /* NULL: a notification (no reply)            */
    json_t *params;            /* an object                                  */
} onk_req;

/* ---- replies and names (onk_serve_reply.c) ---- */
/* A message to client slot `conn` (with its gen): 0, -1 (a sample
 * dropped), -2 (the client closed: a reply did not fit), -3 (gone). */
int onk_rpc_send(onk_serve *s, int conn, uint32_t gen, json_t *msg, int sample);
/* The result of request id (NULL: a notification, nothing sent); takes result. */
void onk_rpc_reply(onk_serve *s, int ci, uint32_t gen, json_t *id, json_t *result);
/* An error (id NULL: sent with id null when `always`, else nothing);
 * takes data. */
void onk_rpc_fail(onk_serve *s, int ci, uint32_t gen, json_t *id, int always, int code, json_t *data,
                  const char *fmt, ...) __attribute__((format(printf, 8, 9)));
#define ONK_FAIL(q, code, data, ...) \
    onk_rpc_fail((q)->s, (q)->ci, (q)->gen, (q)->id, 0, (code), (data), __VA_ARGS__)
#define ONK_REPLY(q, result) onk_rpc_reply((q)->s, (q)->ci, (q)->gen, (q)->id, (result))
json_t *onk_rpc_valid(json_t *names);      /* {"valid": names}               */
/* TASK or SUBSYSTEM/TASK (n bytes): its index, or -1 (answered). */
int onk_rpc_find_task(const onk_req *q, const char *name, size_t n);
/* params[key], naming a task: its index, or -1 (answered). */
int onk_rpc_task_param(const onk_req *q, const char *key);
/* params.vars (a list of names, or one): indices (malloc'd) and *n; NULL
 * (answered). */
uint32_t *onk_rpc_vars_param(const onk_req *q, uint32_t *n);
/* A request awaiting a result (NULL: too many), and its end. */
onk_pend *onk_rpc_pend_add(onk_serve *s, const onk_req *q);
void onk_rpc_pend_remove(onk_serve *s, onk_pend *pd);

/* ---- telemetry (onk_serve_sub.c) ---- */
void onk_sub_read(const onk_req *q);
void onk_sub_subscribe(const onk_req *q);
void onk_sub_unsubscribe(const onk_req *q);
void onk_sub_sample(onk_serve *s, const onk_sample *sm); /* from the tap */
void onk_sub_paused(onk_serve *s);  /* paused: the reads waiting, from the latest row */
void onk_sub_forget(onk_serve *s, int conn);             /* a client closed */

/* ---- the methods (onk_serve_rpc.c) ---- */
void onk_rpc_line(void *srv, onk_conn *c, const char *line, size_t n); /* an onk_line_fn */
/* After the sockets: results and samples from the tap, timeouts. */
void onk_rpc_pump(onk_serve *s, uint64_t now_ns);
/* Has anything to come from the tap (the loop then polls at 2 ms)? */
int onk_rpc_busy(const onk_serve *s);
/* A client closed: its subscriptions end, its pending requests are
 * answered to nobody. */
void onk_rpc_forget(onk_serve *s, int conn);
/* The program ends: every pending request gets -32004. */
void onk_rpc_ending(onk_serve *s);

/* ---- the program in JSON (onk_serve_json.c) ---- */
json_t *onk_json_describe(const onk_serve *s);
json_t *onk_json_status(const onk_serve *s);
/* {"q": [..], "n": 3} of vars[n] from a row's table */
json_t *onk_json_values(const onk_serve *s, const uint8_t *table, const uint32_t *vars, uint32_t n);
json_t *onk_json_result(const onk_serve *s, const onk_cmd_result *r, const char *target);
json_t *onk_json_real(double d);          /* null when not finite            */
json_t *onk_json_str(const char *text);   /* bytes that are not UTF-8: '?'   */
double onk_json_secs(uint64_t ns);
const char *onk_json_cmd_name(onk_cmd_kind k);
/* The names a wrong one could have been (data.valid): tasks, the
 * modifiers of task t, variables. */
json_t *onk_json_task_names(const onk_serve *s);
json_t *onk_json_mod_names(const onk_serve *s, uint32_t task);
json_t *onk_json_var_names(const onk_serve *s);

#endif
