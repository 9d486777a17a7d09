/*
 * test_serve.c - unit tests of the operator's endpoint (src/onk_serve*.c;
 * onika.h, OPERATOR; docs/operator-protocol.md): a client's line framing
 * and bounded output, the tap (rows at a period, drops, the latest row,
 * several producers at once), the options, start-up errors, and real
 * socket round trips against a small program built from the stub modules,
 * run by onk_main_io on a thread of its own.  Same harness as test_main.c:
 * "N passed, M failed" last.  Run from runtime/build (the Makefile does).
 */
#define _GNU_SOURCE
#include "stub.h"
#include "onk_serve_impl.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

/* ---- harness ---------------------------------------------------------------- */

#include "check.h"

static uint64_t mono_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

/* ---- framing ---------------------------------------------------------------- */

#define MAX_LINES 16
static struct {
    int n, too_long;
    size_t len[MAX_LINES];
    char text[MAX_LINES][64];
} got;

static void on_line(void *user, onk_conn *c, const char *line, size_t n)
{
    (void)user;
    (void)c;
    if (!line) {
        got.too_long++;
        return;
    }
    if (got.n < MAX_LINES) {
        got.len[got.n] = n;
        snprintf(got.text[got.n], sizeof got.text[got.n], "%.*s", (int)(n < 60 ? n : 60), line);
    }
    got.n++;
}

static void test_line_framing(void)
{
    onk_conn c;
    memset(&c, 0, sizeof c);
    CHECK_INT(onk_conn_open(&c, -1), 0);
    memset(&got, 0, sizeof got);
    /* lines split anywhere, \r\n, empty and blank lines */
    const char *in = "{\"a\":1}\n{\"b\"";
    onk_conn_feed(&c, in, strlen(in), on_line, NULL);
    CHECK_INT(got.n, 1);
    onk_conn_feed(&c, ":2}\r\n\n   \r\n{\"c\":3}\n", 19, on_line, NULL);
    CHECK_INT(got.n, 3);
    CHECK(strcmp(got.text[0], "{\"a\":1}") == 0);
    CHECK(strcmp(got.text[1], "{\"b\":2}") == 0);
    CHECK(strcmp(got.text[2], "{\"c\":3}") == 0);
    CHECK_INT(c.in_len, 0);
    /* a line of exactly 1 MiB is taken, one byte more is not */
    char *big = malloc(ONK_SRV_LINE + 2);
    memset(big, 'x', ONK_SRV_LINE + 1);
    big[ONK_SRV_LINE] = '\n';
    memset(&got, 0, sizeof got);
    onk_conn_feed(&c, big, ONK_SRV_LINE + 1, on_line, NULL);
    CHECK_INT(got.n, 1);
    CHECK_INT(got.len[0], ONK_SRV_LINE);
    CHECK_INT(got.too_long, 0);
    /* 10 MiB without a newline, then its end and a good line: reported once */
    memset(&got, 0, sizeof got);
    memset(big, 'y', ONK_SRV_LINE + 1);
    for (int i = 0; i < 10; i++) onk_conn_feed(&c, big, ONK_SRV_LINE + 1, on_line, NULL);
    CHECK_INT(got.too_long, 1);
    CHECK_INT(got.n, 0);
    onk_conn_feed(&c, "yyy\n{\"d\":4}\n", 12, on_line, NULL);
    CHECK_INT(got.too_long, 1);
    CHECK_INT(got.n, 1);
    CHECK(strcmp(got.text[0], "{\"d\":4}") == 0);
    free(big);
    onk_conn_close(&c);
}

static void test_output_is_bounded(void)
{
    int sv[2];
    CHECK_INT(socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, sv), 0);
    onk_conn c;
    memset(&c, 0, sizeof c);
    CHECK_INT(onk_conn_open(&c, sv[0]), 0);
    char *msg = malloc(1 << 16);
    memset(msg, 's', 1 << 16);
    /* samples up to ONK_SRV_OUT_SAMPLES, then dropped; the peer never reads */
    int sent = 0, dropped = 0;
    for (int i = 0; i < 100; i++) {
        int r = onk_conn_put(&c, msg, 1 << 16, 1);
        if (r == 0) sent++;
        if (r == -1) dropped++;
        CHECK(onk_conn_flush(&c) == 0); /* never waits */
    }
    CHECK(dropped > 0);
    CHECK(sent > 0);
    CHECK(!c.dead);
    /* replies still fit past the samples' limit, up to ONK_SRV_OUT */
    CHECK_INT(onk_conn_put(&c, msg, 1 << 16, 0), 0);
    /* until even a reply does not: the client is closed */
    int r = 0;
    for (int i = 0; i < 200 && r == 0; i++) r = onk_conn_put(&c, msg, 1 << 16, 0);
    CHECK_INT(r, -2);
    CHECK(c.dead);
    free(msg);
    onk_conn_close(&c);
    close(sv[1]);
}

/* ---- the tap ---------------------------------------------------------------- */

static void test_tap_rows_at_a_period(void)
{
    onk_tap t;
    CHECK_INT(onk_tap_init(&t, 16), 0);
    uint8_t table[16] = { 0 };
    onk_row row = { .table = table };
    /* nothing wanted: nothing taken */
    for (int i = 0; i < 10; i++) {
        row.t_ns = (uint64_t)i * 1000000u;
        onk_tap_row(&t, &row);
    }
    CHECK(onk_ring_peek(&t.samples) == NULL);
    /* every 5 ms of rows 1 ms apart: rows 0, 5, 10, ... */
    atomic_store(&t.period_ns, 5000000u);
    atomic_store(&t.next_due, 0);
    for (int i = 0; i < 20; i++) {
        row.t_ns = (uint64_t)i * 1000000u;
        row.cycle = (uint64_t)i;
        table[0] = (uint8_t)i;
        onk_tap_row(&t, &row);
    }
    int n = 0;
    const uint8_t *slot;
    while ((slot = onk_ring_peek(&t.samples))) {
        const onk_sample *s = (const onk_sample *)slot;
        CHECK_INT(s->cycle, 5 * n);
        CHECK_INT(s->table[0], 5 * n);
        onk_ring_pop(&t.samples);
        n++;
    }
    CHECK_INT(n, 4);
    /* a full ring drops and counts */
    atomic_store(&t.period_ns, 1);
    for (uint32_t i = 0; i < t.samples.cap + 7; i++) {
        row.t_ns = 100000000u + i;
        onk_tap_row(&t, &row);
    }
    CHECK_INT(atomic_load(&t.rows_dropped), 7);
    /* one row now, and the latest kept */
    atomic_store(&t.period_ns, 0);
    CHECK(onk_tap_latest(&t) == NULL);
    atomic_store(&t.keep_latest, 1);
    row.cycle = 77;
    onk_tap_row(&t, &row);
    row.cycle = 78;
    onk_tap_row(&t, &row);
    const onk_sample *l = onk_tap_latest(&t);
    CHECK(l && l->cycle == 78);
    CHECK(onk_tap_latest(&t) == l); /* still the latest, read again */
    onk_tap_free(&t);
}

typedef struct {
    onk_tap *t;
    int k;
    atomic_int *finished;
} producer_arg;
static void *producer(void *arg)
{
    producer_arg *a = arg;
    uint8_t table[64];
    memset(table, a->k, sizeof table);
    for (int i = 0; i < 20000; i++) {
        onk_row row = { .t_ns = (uint64_t)i * 1000u + (uint64_t)a->k, .cycle = (uint64_t)i, .table = table };
        onk_tap_row(a->t, &row);
        if (i % 97 == 0) {
            onk_cmd_result r;
            memset(&r, 0, sizeof r);
            r.cmd.id = (uint64_t)i;
            onk_tap_result(a->t, &r);
        }
    }
    atomic_fetch_add(a->finished, 1);
    return NULL;
}

/* Three control threads at once (real time, several subsystems), the
 * server's thread reading: each sample whole (TSan: no race). */
static void test_tap_several_producers(void)
{
    onk_tap t;
    CHECK_INT(onk_tap_init(&t, 64), 0);
    atomic_store(&t.period_ns, 3000u);
    pthread_t th[3];
    producer_arg a[3];
    atomic_int finished = 0;
    for (int k = 0; k < 3; k++) {
        a[k] = (producer_arg){ &t, k + 1, &finished };
        pthread_create(&th[k], NULL, producer, &a[k]);
    }
    uint64_t samples = 0, torn = 0, results = 0;
    for (int last = 0; !last;) {
        last = atomic_load(&finished) == 3; /* once more after they all ended */
        const uint8_t *slot;
        while ((slot = onk_ring_peek(&t.samples))) {
            const onk_sample *s = (const onk_sample *)slot;
            for (int i = 1; i < 64; i++) torn += s->table[i] != s->table[0];
            samples++;
            onk_ring_pop(&t.samples);
        }
        while ((slot = onk_ring_peek(&t.events))) {
            results++;
            onk_ring_pop(&t.events);
        }
    }
    for (int k = 0; k < 3; k++) pthread_join(th[k], NULL);
    CHECK_INT(torn, 0);
    CHECK(samples > 0);
    /* each due time taken once: at most one row per 3 us of the 20 ms */
    CHECK(samples + atomic_load(&t.rows_dropped) <= 20000 * 1000 / 3000 + 3);
    CHECK_INT(results + atomic_load(&t.events_dropped), 3 * ((20000 + 96) / 97));
    onk_tap_free(&t);
}

/* ---- the options ---------------------------------------------------------------- */

static int parse(const char *args, onk_config *cfg)
{
    static char store[512];
    static char *argv[32];
    int argc = 0;
    argv[argc++] = "t";
    snprintf(store, sizeof store, "%s", args);
    for (char *tok = strtok(store, " "); tok && argc < 31; tok = strtok(NULL, " ")) argv[argc++] = tok;
    argv[argc] = NULL;
    FILE *err = fopen("/dev/null", "w");
    int rc = onk_parse_args(NULL, argc, argv, cfg, err);
    fclose(err);
    return rc;
}

static void test_serve_options(void)
{
    onk_config cfg;
    CHECK_INT(parse("--serve", &cfg), 0);
    CHECK(cfg.serve && !*cfg.serve);
    CHECK_INT(parse("--serve /tmp/x.sock --stats", &cfg), 0);
    CHECK(cfg.serve && strcmp(cfg.serve, "/tmp/x.sock") == 0 && cfg.stats);
    CHECK_INT(parse("--serve=tcp:127.0.0.1:0", &cfg), 0);
    CHECK(cfg.serve && strcmp(cfg.serve, "tcp:127.0.0.1:0") == 0);
    CHECK_INT(parse("--serve --realtime", &cfg), 0); /* the next one is an option: not an address */
    CHECK(cfg.serve && !*cfg.serve && cfg.realtime);
    CHECK_INT(parse("--serve-token tok", &cfg), ONK_EXIT_USAGE);
    CHECK_INT(parse("--serve --serve-token tok", &cfg), 0);
    CHECK(cfg.serve_token && strcmp(cfg.serve_token, "tok") == 0);
    CHECK_INT(parse("--replay-operator run.csv.json", &cfg), 0);
    CHECK(cfg.replay_operator && strcmp(cfg.replay_operator, "run.csv.json") == 0);
    CHECK_INT(parse("--replay-operator run.csv.json --realtime", &cfg), ONK_EXIT_USAGE);
    CHECK_INT(parse("--serve=", &cfg), ONK_EXIT_USAGE);
}

/* ---- a program to serve ---------------------------------------------------------------- */

static const double sv_one[] = { 1 }, sv_v0[] = { 0.5, 1.5, 2.5 };
static const onk_var sv_vars[] = {
    { .name = "n", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "seen", .type = ONK_I64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "v", .type = ONK_F64, .offset = 16, .capacity = 3, .count = 3, .len_var = -1, .init = sv_v0,
      .unit = "rad" },
};
static const onk_port sv_cnt_ports[] = { { 0, ONK_OUT_VAR } };
static const onk_port sv_fol_ports[] = { { 0, ONK_IN_VAR }, { 1, ONK_OUT_VAR } };
static const onk_modifier sv_cnt_mods[] = {
    { .name = "step", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = sv_one, .min = -100, .max = 100,
      .live = 1 },
};
static const onk_modifier sv_fol_mods[] = {
    { .name = "gain", .kind = ONK_MOD_REAL, .count = 3, .len_var = -1, .dflt = sv_one, .n_dflt = 1, .min = 0,
      .max = 10, .unit = "1/s" },
    { .name = "label", .kind = ONK_MOD_STRING, .count = 1, .len_var = -1, .str_dflt = "fol" },
};
static const onk_task sv_tasks[] = {
    { .name = "cnt", .module = &mod_counter, .ports = sv_cnt_ports, .n_ports = 1, .modifiers = sv_cnt_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "fol", .module = &mod_follower, .ports = sv_fol_ports, .n_ports = 2, .modifiers = sv_fol_mods,
      .n_modifiers = 2, .divisor = 1, .event_var = -1 },
};
static const uint32_t sv_order[] = { 0, 1 }, sv_job_tasks[] = { 0, 1 };
static const onk_job sv_jobs[] = {
    { .name = "run", .tasks = sv_job_tasks, .n_tasks = 2, .post = { .var = -1, .writer = -1 } },
};
static const onk_step sv_steps[] = { { 0, -1 } };
static const onk_subsystem sv_ss[] = {
    { .name = "arm", .tick_ns = 1000000u, .jobs = sv_jobs, .n_jobs = 1, .steps = sv_steps, .n_steps = 1 },
};
static const onk_program prog_serve = {
    .abi_version = ONK_ABI_VERSION, .name = "served", .vars = sv_vars, .n_vars = 3, .table_size = 40,
    .tasks = sv_tasks, .n_tasks = 2, .init_order = sv_order, .subsystems = sv_ss, .n_subsystems = 1,
};

/* onk_main_io on a thread of its own; err in a file the test reads while it runs */
typedef struct {
    const onk_program *prog;
    char args[512];
    char err_path[64];
    int rc;
    pthread_t th;
    char err[8192];
} run_t;

static void *runner(void *arg)
{
    run_t *r = arg;
    char store[512], *argv[32];
    int argc = 0;
    argv[argc++] = "onk_serve_tests";
    snprintf(store, sizeof store, "%s", r->args);
    for (char *tok = strtok(store, " "); tok && argc < 31; tok = strtok(NULL, " ")) argv[argc++] = tok;
    argv[argc] = NULL;
    FILE *out = fopen("/dev/null", "w"), *err = fopen(r->err_path, "w");
    r->rc = onk_main_io(r->prog, argc, argv, out, err);
    fclose(out);
    fclose(err);
    return NULL;
}

static void run_start(run_t *r, const onk_program *prog, const char *args)
{
    memset(r, 0, sizeof *r);
    r->prog = prog;
    snprintf(r->args, sizeof r->args, "%s", args);
    snprintf(r->err_path, sizeof r->err_path, "serve_err_%d.txt", (int)getpid());
    pthread_create(&r->th, NULL, runner, r);
}

static const char *run_err(run_t *r)
{
    FILE *f = fopen(r->err_path, "r");
    size_t n = f ? fread(r->err, 1, sizeof r->err - 1, f) : 0;
    r->err[n] = 0;
    if (f) fclose(f);
    return r->err;
}

static int run_end(run_t *r)
{
    pthread_join(r->th, NULL);
    run_err(r);
    unlink(r->err_path);
    return r->rc;
}

/* A program's run to its end (start-up errors). */
static int run_all(const onk_program *prog, const char *args, run_t *r)
{
    run_start(r, prog, args);
    return run_end(r);
}

/* ---- a client ---------------------------------------------------------------- */

typedef struct {
    int fd;
    char buf[1 << 16];
    size_t len;
    int id;
    int samples;              /* sample notifications seen                   */
    json_t *last_sample;
    json_t *other;            /* the last reply to another request           */
} client;

static int cl_connect_to(client *c, const struct sockaddr *sa, socklen_t sl, int family)
{
    memset(c, 0, sizeof *c);
    for (int i = 0; i < 500; i++) {
        c->fd = socket(family, SOCK_STREAM | SOCK_CLOEXEC, 0);
        if (connect(c->fd, sa, sl) == 0) return 0;
        close(c->fd);
        usleep(10000);
    }
    c->fd = -1;
    return -1;
}

static int cl_unix(client *c, const char *path)
{
    struct sockaddr_un sa;
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    snprintf(sa.sun_path, sizeof sa.sun_path, "%s", path);
    return cl_connect_to(c, (struct sockaddr *)&sa, sizeof sa, AF_UNIX);
}

static void cl_send(client *c, const char *s, size_t n)
{
    while (n) {
        ssize_t w = send(c->fd, s, n, MSG_NOSIGNAL);
        if (w <= 0) return;
        s += w;
        n -= (size_t)w;
    }
}

/* The next message (owned), or NULL after 10 s or the end. */
static json_t *cl_next(client *c)
{
    uint64_t until = mono_ms() + 10000;
    for (;;) {
        char *nl = memchr(c->buf, '\n', c->len);
        if (nl) {
            json_t *m = json_loadb(c->buf, (size_t)(nl - c->buf), 0, NULL);
            size_t used = (size_t)(nl - c->buf) + 1;
            memmove(c->buf, c->buf + used, c->len - used);
            c->len -= used;
            return m;
        }
        if (c->len == sizeof c->buf || mono_ms() > until) return NULL;
        struct pollfd p = { .fd = c->fd, .events = POLLIN };
        if (poll(&p, 1, 100) <= 0) continue;
        ssize_t n = recv(c->fd, c->buf + c->len, sizeof c->buf - c->len, 0);
        if (n <= 0) return NULL;
        c->len += (size_t)n;
    }
}

/* A request; its reply (owned), samples counted on the way. */
static json_t *cl_call(client *c, const char *method, const char *params)
{
    char line[2048];
    int id = ++c->id;
    int n = snprintf(line, sizeof line, "{\"jsonrpc\":\"2.0\",\"id\":%d,\"method\":\"%s\",\"params\":%s}\n", id,
                     method, params ? params : "{}");
    cl_send(c, line, (size_t)n);
    for (;;) {
        json_t *m = cl_next(c);
        if (!m) return NULL;
        json_t *mid = json_object_get(m, "id");
        if (json_is_integer(mid) && json_integer_value(mid) == id) return m;
        if (json_is_string(json_object_get(m, "method"))) {
            c->samples++;
            json_decref(c->last_sample);
            c->last_sample = m;
            continue;
        }
        json_decref(c->other);
        c->other = m;
    }
}

static int err_code(const json_t *m)
{
    return (int)json_integer_value(json_object_get(json_object_get(m, "error"), "code"));
}
static json_t *result(const json_t *m) { return json_object_get(m, "result"); }
static long long ival(const json_t *o, const char *k) { return json_integer_value(json_object_get(o, k)); }
static const char *sval(const json_t *o, const char *k) { return json_string_value(json_object_get(o, k)); }
static long long n_read(client *c)
{
    json_t *m = cl_call(c, "read", "{\"vars\":[\"n\"]}");
    long long v = ival(json_object_get(result(m), "values"), "n");
    json_decref(m);
    return v;
}

static void cl_close(client *c)
{
    if (c->fd >= 0) close(c->fd);
    json_decref(c->last_sample);
    json_decref(c->other);
    c->fd = -1;
    c->last_sample = c->other = NULL;
}

/* ---- round trips ---------------------------------------------------------------- */

static void test_round_trip(void)
{
    char path[64], args[256];
    snprintf(path, sizeof path, "serve_%d.sock", (int)getpid());
    unlink(path);
    snprintf(args, sizeof args, "--serve %s", path);
    run_t r;
    run_start(&r, &prog_serve, args);
    client c;
    CHECK_INT(cl_unix(&c, path), 0);
    struct stat st;
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0600);
    for (int i = 0; i < 500 && !strstr(run_err(&r), "onika: serving on unix:"); i++)
        usleep(10000); /* said after listen() */
    CHECK_HAS(r.err, "onika: serving on unix:");

    json_t *m = cl_call(&c, "pause", NULL);
    CHECK_HAS(sval(result(m), "status"), "done");
    json_decref(m);
    m = cl_call(&c, "describe", NULL);
    json_t *d = result(m);
    CHECK_HAS(sval(d, "application"), "served");
    json_t *fol = json_array_get(json_object_get(d, "tasks"), 1);
    json_t *gain = json_array_get(json_object_get(fol, "modifiers"), 0);
    CHECK_HAS(sval(gain, "name"), "gain");
    CHECK_INT(json_array_size(json_object_get(gain, "value")), 3);
    CHECK(json_is_false(json_object_get(gain, "live")));
    json_t *v = json_array_get(json_object_get(d, "variables"), 2);
    CHECK_HAS(sval(v, "unit"), "rad");
    json_decref(m);

    /* paused: two reads, the same instant; three steps later, three more */
    long long n1 = n_read(&c), n2 = n_read(&c);
    CHECK_INT(n1, n2);
    m = cl_call(&c, "step", "{\"n\":3}");
    CHECK_INT(ival(result(m), "n"), 3);
    json_decref(m);
    CHECK_INT(n_read(&c), n1 + 3);
    m = cl_call(&c, "read", "{\"vars\":[\"v\",\"n\"]}");
    json_t *vv = json_object_get(json_object_get(result(m), "values"), "v");
    CHECK(json_array_size(vv) == 3 && json_real_value(json_array_get(vv, 2)) == 2.5);
    json_decref(m);

    /* a live set, done at the next tick boundary: n then grows by 5 an instant */
    m = cl_call(&c, "resume", NULL);
    json_decref(m);
    m = cl_call(&c, "set", "{\"target\":\"cnt.step\",\"value\":5}");
    CHECK_HAS(sval(result(m), "status"), "done");
    CHECK_HAS(sval(result(m), "applied"), "now");
    CHECK(ival(result(m), "cycle") >= ival(result(m), "queued_cycle"));
    json_decref(m);
    m = cl_call(&c, "pause", NULL);
    json_decref(m);
    long long a = n_read(&c);
    m = cl_call(&c, "step", "{\"n\":2}");
    json_decref(m);
    CHECK_INT(n_read(&c), a + 10);
    /* a set while paused waits for the next instant, however long (no -32004) */
    const char *later = "{\"jsonrpc\":\"2.0\",\"id\":900,\"method\":\"set\",\"params\":{\"target\":\"cnt.step\","
                        "\"value\":1}}\n";
    cl_send(&c, later, strlen(later));
    usleep(5500000);
    m = cl_call(&c, "step", NULL);
    json_decref(m);
    CHECK(c.other && ival(c.other, "id") == 900);
    CHECK_HAS(sval(result(c.other), "status"), "done");
    a = n_read(&c);
    m = cl_call(&c, "step", "{\"n\":2}");
    json_decref(m);
    CHECK_INT(n_read(&c), a + 2);
    /* set refused before queuing: kind, range, count, string, names */
    m = cl_call(&c, "set", "{\"target\":\"cnt.step\",\"value\":2.5}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);
    m = cl_call(&c, "set", "{\"target\":\"cnt.step\",\"value\":1000}");
    CHECK_INT(err_code(m), -32602);
    CHECK_HAS(sval(json_object_get(m, "error"), "message"), "out of its range");
    json_decref(m);
    m = cl_call(&c, "set", "{\"target\":\"cnt.step\",\"value\":\"5\"}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);
    m = cl_call(&c, "set", "{\"target\":\"fol.gain\",\"value\":[1,2]}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);
    m = cl_call(&c, "set", "{\"target\":\"fol.label\",\"value\":1}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);
    m = cl_call(&c, "set", "{\"target\":\"fol.gian\",\"value\":1}");
    CHECK_INT(err_code(m), -32602);
    CHECK_INT(json_array_size(json_object_get(json_object_get(json_object_get(m, "error"), "data"), "valid")), 2);
    json_decref(m);
    m = cl_call(&c, "on", "{\"task\":\"nobody\"}");
    CHECK_INT(err_code(m), -32602);
    CHECK_INT(json_array_size(json_object_get(json_object_get(json_object_get(m, "error"), "data"), "valid")), 2);
    json_decref(m);
    m = cl_call(&c, "read", "{\"vars\":[\"nope\"]}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);
    m = cl_call(&c, "step", "{\"n\":0}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);
    /* task commands, applied at tick boundaries: running again */
    m = cl_call(&c, "resume", NULL);
    json_decref(m);
    /* a set that is not live, of a task that is on: deferred to its next On */
    m = cl_call(&c, "set", "{\"target\":\"arm/fol.gain\",\"value\":[1,2,3]}");
    CHECK_HAS(sval(result(m), "status"), "deferred");
    CHECK_HAS(sval(result(m), "applied"), "next_on");
    json_decref(m);
    m = cl_call(&c, "describe", NULL);
    gain = json_array_get(json_object_get(json_array_get(json_object_get(result(m), "tasks"), 1), "modifiers"), 0);
    CHECK(json_real_value(json_array_get(json_object_get(gain, "pending"), 2)) == 3);
    json_decref(m);
    /* off: refused when another task reads what it writes */
    m = cl_call(&c, "off", "{\"task\":\"cnt\"}");
    CHECK_INT(err_code(m), -32001);
    CHECK_HAS(sval(json_object_get(json_object_get(m, "error"), "data"), "status"), "refused");
    CHECK_HAS(sval(json_object_get(json_object_get(m, "error"), "data"), "why"), "reads n");
    json_decref(m);
    m = cl_call(&c, "off", "{\"task\":\"fol\"}");
    CHECK_HAS(sval(result(m), "state"), "off");
    json_decref(m);
    m = cl_call(&c, "on", "{\"task\":\"fol\"}");
    CHECK_HAS(sval(result(m), "state"), "on");
    json_decref(m);
    m = cl_call(&c, "clear", "{\"task\":\"fol\"}");
    CHECK_INT(err_code(m), -32001);
    json_decref(m);
    m = cl_call(&c, "describe", NULL);
    gain = json_array_get(json_object_get(json_array_get(json_object_get(result(m), "tasks"), 1), "modifiers"), 0);
    CHECK(json_real_value(json_array_get(json_object_get(gain, "value"), 2)) == 3); /* applied at its On */
    CHECK(json_object_get(gain, "pending") == NULL);
    json_decref(m);
    m = cl_call(&c, "pause", NULL);
    json_decref(m);

    /* a subscription while stepping: one sample an instant at 1000 Hz */
    m = cl_call(&c, "subscribe", "{\"vars\":[\"n\"],\"rate\":5000}");
    CHECK_INT(ival(result(m), "subscription"), 1);
    CHECK(json_is_true(json_object_get(result(m), "lowered")));
    json_decref(m);
    m = cl_call(&c, "step", "{\"n\":4}");
    json_decref(m);
    uint64_t until = mono_ms() + 5000;
    while (c.samples < 4 && mono_ms() < until) json_decref(cl_call(&c, "status", NULL));
    CHECK_INT(c.samples, 4);
    m = cl_call(&c, "unsubscribe", "{\"subscription\":1}");
    CHECK_INT(ival(result(m), "samples"), 4);
    json_decref(m);
    m = cl_call(&c, "unsubscribe", "{\"subscription\":1}");
    CHECK_INT(err_code(m), -32602);
    json_decref(m);

    /* status */
    m = cl_call(&c, "status", NULL);
    json_t *s0 = json_array_get(json_object_get(result(m), "subsystems"), 0);
    CHECK(json_is_true(json_object_get(result(m), "paused")));
    CHECK_HAS(sval(s0, "job"), "run");
    json_t *t0 = json_array_get(json_object_get(result(m), "tasks"), 0);
    CHECK_HAS(sval(t0, "state"), "on");
    CHECK(json_is_object(json_object_get(t0, "cycle_time"))); /* timing is on when serving */
    CHECK_INT(ival(json_object_get(result(m), "monitor"), "clients"), 1);
    json_decref(m);

    /* bad lines: each answered, and the next good one too */
    const char *bad = "{not json\n\x01\x02\xff\xfe\n[1,2]\n{\"jsonrpc\":\"1.0\",\"id\":5,\"method\":\"status\"}\n"
                      "{\"jsonrpc\":\"2.0\",\"id\":6,\"method\":\"status\",\"params\":[1]}\n"
                      "{\"jsonrpc\":\"2.0\",\"id\":7,\"method\":\"fly\"}\n";
    cl_send(&c, bad, strlen(bad));
    int codes[6];
    for (int i = 0; i < 6; i++) {
        m = cl_next(&c);
        codes[i] = err_code(m);
        if (i == 5) CHECK(json_array_size(json_object_get(json_object_get(json_object_get(m, "error"), "data"),
                                                          "valid")) == 13);
        json_decref(m);
    }
    CHECK_INT(codes[0], -32700);
    CHECK_INT(codes[1], -32700);
    CHECK_INT(codes[2], -32600);
    CHECK_INT(codes[3], -32600);
    CHECK_INT(codes[4], -32600);
    CHECK_INT(codes[5], -32601);
    /* a notification gets no reply; the line after it is answered */
    const char *note = "{\"jsonrpc\":\"2.0\",\"method\":\"status\"}\n";
    cl_send(&c, note, strlen(note));
    m = cl_call(&c, "status", NULL);
    CHECK(result(m) != NULL);
    json_decref(m);
    /* a line longer than 1 MiB: -32005 once, then served again */
    char *big = malloc(3u << 20);
    memset(big, ' ', 3u << 20);
    big[(3u << 20) - 1] = '\n';
    cl_send(&c, big, 3u << 20);
    free(big);
    m = cl_next(&c);
    CHECK_INT(err_code(m), -32005);
    json_decref(m);
    m = cl_call(&c, "status", NULL);
    CHECK(result(m) != NULL);
    json_decref(m);

    /* a client that subscribes and never reads, and many that come and go */
    client slow;
    CHECK_INT(cl_unix(&slow, path), 0);
    const char *sub = "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"subscribe\",\"params\":{\"vars\":[\"v\",\"n\"],"
                      "\"rate\":1000}}\n";
    cl_send(&slow, sub, strlen(sub));
    m = cl_call(&c, "resume", NULL);
    json_decref(m);
    for (int i = 0; i < 100; i++) {
        client k;
        if (cl_unix(&k, path) == 0) {
            if (i % 2) cl_send(&k, "{\"jsonrpc\":\"2.0\",\"id\":1,\"meth", 30);
            cl_close(&k);
        }
    }
    usleep(300000);
    m = cl_call(&c, "status", NULL);
    json_t *mon = json_object_get(result(m), "monitor");
    CHECK(ival(mon, "dropped") > 0); /* the slow client's samples */
    CHECK_INT(ival(mon, "subscriptions"), 1);
    long long cyc = ival(result(m), "cycle");
    json_decref(m);
    long long now = cyc;
    for (int i = 0; i < 100 && now == cyc; i++) { /* 2 cores, 3 threads: it may wait for a core, not for a client */
        usleep(10000);
        m = cl_call(&c, "status", NULL);
        now = ival(result(m), "cycle");
        json_decref(m);
    }
    CHECK(now > cyc); /* the program never waited for it */
    cl_close(&slow);

    m = cl_call(&c, "stop", NULL);
    CHECK_HAS(sval(result(m), "command"), "stop");
    json_decref(m);
    cl_close(&c);
    CHECK_INT(run_end(&r), ONK_EXIT_SIGTERM);
    CHECK_HAS(r.err, "stopped by the operator");
    CHECK(stat(path, &st) != 0); /* removed at the end */
}

static void test_tcp_with_a_token(void)
{
    const char *tok = "serve_token.txt";
    FILE *f = fopen(tok, "w");
    fprintf(f, "  s3cret \nsecond line\n");
    fclose(f);
    run_t r;
    char args[256];
    snprintf(args, sizeof args, "--serve tcp:127.0.0.1:0 --serve-token %s --realtime --duration 60", tok);
    run_start(&r, &prog_serve, args);
    int port = 0;
    for (int i = 0; i < 500 && !port; i++) {
        const char *p = strstr(run_err(&r), "serving on tcp:");
        if (p) {
            const char *colon = strrchr(strtok((char *)p, "\n"), ':');
            port = atoi(colon + 1);
        } else {
            usleep(10000);
        }
    }
    CHECK(port > 0);
    CHECK_HAS(r.err, "tcp:127.0.0.1:");
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    client c;
    CHECK_INT(cl_connect_to(&c, (struct sockaddr *)&sa, sizeof sa, AF_INET), 0);
    json_t *m = cl_call(&c, "status", NULL);
    CHECK_INT(err_code(m), -32002);
    json_decref(m);
    m = cl_call(&c, "stop", "{\"token\":\"s3cre\"}");
    CHECK_INT(err_code(m), -32002);
    json_decref(m);
    m = cl_call(&c, "read", "{\"token\":\"s3cret\",\"vars\":\"n\"}"); /* real time: the next tick's row */
    CHECK(json_is_integer(json_object_get(json_object_get(result(m), "values"), "n")));
    json_decref(m);
    m = cl_call(&c, "pause", "{\"token\":\"s3cret\"}");
    CHECK_INT(err_code(m), -32001); /* not with the real-time clock */
    json_decref(m);
    m = cl_call(&c, "stop", "{\"token\":\"s3cret\"}");
    CHECK(result(m) != NULL);
    json_decref(m);
    cl_close(&c);
    CHECK_INT(run_end(&r), ONK_EXIT_SIGTERM);
    unlink(tok);
}

static void test_start_up_errors(void)
{
    run_t r;
    char path[64], args[256];
    snprintf(path, sizeof path, "exists_%d.sock", (int)getpid());
    FILE *f = fopen(path, "w");
    fclose(f);
    snprintf(args, sizeof args, "--serve %s", path);
    CHECK_INT(run_all(&prog_serve, args, &r), ONK_EXIT_STARTUP);
    CHECK_HAS(r.err, "already exists");
    CHECK_HAS(r.err, "remove it if no program uses it");
    CHECK(access(path, F_OK) == 0); /* never removed: it is not ours */
    unlink(path);
    CHECK_INT(run_all(&prog_serve, "--serve /nonexistent-folder/x.sock", &r), ONK_EXIT_STARTUP);
    CHECK_HAS(r.err, "cannot make the socket /nonexistent-folder/x.sock");
    CHECK_INT(run_all(&prog_serve, "--serve tcp:0.0.0.0:0", &r), ONK_EXIT_STARTUP);
    CHECK_HAS(r.err, "not a loopback address");
    CHECK_HAS(r.err, "--serve-token");
    CHECK_INT(run_all(&prog_serve, "--serve tcp:127.0.0.1", &r), ONK_EXIT_USAGE);
    CHECK_INT(run_all(&prog_serve, "--serve tcp:127.0.0.1:0 --serve-token /nonexistent-token", &r), ONK_EXIT_STARTUP);
    CHECK_HAS(r.err, "cannot read /nonexistent-token");
    f = fopen("empty_token.txt", "w");
    fprintf(f, "   \n");
    fclose(f);
    CHECK_INT(run_all(&prog_serve, "--serve tcp:127.0.0.1:0 --serve-token empty_token.txt", &r), ONK_EXIT_STARTUP);
    CHECK_HAS(r.err, "holds no token");
    unlink("empty_token.txt");
    char longp[200];
    memset(longp, 'a', sizeof longp - 1);
    longp[sizeof longp - 1] = 0;
    snprintf(args, sizeof args, "--serve %s", longp);
    CHECK_INT(run_all(&prog_serve, args, &r), ONK_EXIT_STARTUP);
    CHECK_HAS(r.err, "longer than a Unix socket's");
    /* the default path: $XDG_RUNTIME_DIR/onika-APP-PID.sock */
    char dir[64];
    snprintf(dir, sizeof dir, "xdg_%d", (int)getpid());
    mkdir(dir, 0700);
    setenv("XDG_RUNTIME_DIR", dir, 1);
    char want[128];
    snprintf(want, sizeof want, "serving on unix:%s/onika-served-%d.sock", dir, (int)getpid());
    run_start(&r, &prog_serve, "--serve --duration 0.01");
    CHECK_INT(run_end(&r), ONK_EXIT_DURATION);
    CHECK_HAS(r.err, want);
    unsetenv("XDG_RUNTIME_DIR");
    CHECK_INT(rmdir(dir), 0); /* the socket was removed */
    /* without it: PROGRAM.sock beside the program */
    char exe[512];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    CHECK(k > 0);
    exe[k > 0 ? k : 0] = 0;
    snprintf(want, sizeof want, "serving on unix:%.100s.sock\n", exe);
    if (strlen(exe) + 5 < 108) {
        run_start(&r, &prog_serve, "--serve --duration 0.01");
        CHECK_INT(run_end(&r), ONK_EXIT_DURATION);
        CHECK_HAS(r.err, want);
        snprintf(want, sizeof want, "%.100s.sock", exe);
        CHECK(access(want, F_OK) != 0);
    }
}

static const onk_test tests[] = {
    { "serve: lines cut at \\n, at most 1 MiB, a longer one reported once and skipped", test_line_framing },
    { "serve: a client's output is bounded, samples dropped first, never waits", test_output_is_bounded },
    { "serve: the tap takes rows at a period, counts drops, keeps the latest", test_tap_rows_at_a_period },
    { "serve: the tap with three producers at once, samples whole", test_tap_several_producers },
    { "serve: --serve [ADDRESS], --serve-token, --replay-operator", test_serve_options },
    { "serve: start-up errors (exit 4) and the default socket", test_start_up_errors },
    { "serve: a round trip on a Unix socket: every method, bad lines, slow clients", test_round_trip },
    { "serve: TCP on loopback with a token; real time", test_tcp_with_a_token },
};

int main(void)
{
    signal(SIGPIPE, SIG_IGN); /* the test's own clients */
    return run_tests(tests, sizeof tests / sizeof tests[0], NULL);
}
