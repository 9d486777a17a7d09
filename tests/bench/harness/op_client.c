/*
 * op_client.c - the operator's client of figure 7 (tests/bench): a thread
 * that connects to a program's --serve socket, subscribes to 20
 * variables at 100 Hz (of the program's time), and sends 10 `set`
 * commands a second (of wall time), reading everything that comes back.
 * Each set gives back the tick that applied it; its latency is measured
 * from the moment it was sent (the tick period converts it to ticks).
 *
 * It is a real client over a real socket (JSON-RPC 2.0 lines, read with
 * Jansson), in the harness's process so that the harness can start it
 * with each run; it takes a core of the two as an external client would.
 */
#define _GNU_SOURCE
#include "op_client.h"

#include <errno.h>
#include <jansson.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#define MAX_SETS 4096

static pthread_t thr;
static atomic_int quit;
static const onk_program *prog;
static char path[100];
static op_client_result res;

static uint64_t mono_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

static int connect_unix(void)
{
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    struct sockaddr_un a = { .sun_family = AF_UNIX };
    if (strlen(path) >= sizeof a.sun_path) {
        close(fd);
        return -1;
    }
    memcpy(a.sun_path, path, strlen(path) + 1);
    if (connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

static void send_line(int fd, const char *s)
{
    size_t n = strlen(s);
    while (n) {
        ssize_t w = send(fd, s, n, MSG_NOSIGNAL);
        if (w <= 0) return;
        s += w;
        n -= (size_t)w;
    }
}

/* The `set` target: the first task's first numeric modifier of one
 * element, set to its own value (the motion stays that of the run
 * without a client). */
static int pick_target(char *target, size_t n, double *value)
{
    for (uint32_t t = 0; t < prog->n_tasks; t++)
        for (uint32_t m = 0; m < prog->tasks[t].n_modifiers; m++) {
            const onk_modifier *md = &prog->tasks[t].modifiers[m];
            if (md->kind != ONK_MOD_REAL || !md->dflt) continue;
            snprintf(target, n, "%s.%s", prog->tasks[t].name, md->name);
            *value = md->dflt[0];
            return 0;
        }
    return -1;
}

static uint64_t sent_at[MAX_SETS];

static double last_sample_time = -1;

static void handle(const char *line)
{
    json_error_t e;
    json_t *j = json_loads(line, 0, &e);
    if (!j) return;
    json_t *id = json_object_get(j, "id");
    const char *method = json_string_value(json_object_get(j, "method"));
    if (method && strcmp(method, "sample") == 0) {
        res.samples++;
        json_t *tm = json_object_get(json_object_get(j, "params"), "time");
        if (json_is_number(tm)) last_sample_time = json_number_value(tm);
        json_t *d = json_object_get(json_object_get(j, "params"), "dropped");
        if (json_is_integer(d) && (uint64_t)json_integer_value(d) > res.dropped) res.dropped = (uint64_t)json_integer_value(d);
    } else if (json_is_integer(id) && json_integer_value(id) >= 100) {
        uint64_t k = (uint64_t)json_integer_value(id) - 100;
        json_t *r = json_object_get(j, "result");
        if (!r) r = json_object_get(json_object_get(j, "error"), "data");
        json_t *c = json_object_get(r, "cycle"), *q = json_object_get(r, "queued_cycle");
        if (k < MAX_SETS && json_is_integer(c) && json_is_integer(q) && res.n_sets < OP_MAX_LAT) {
            res.lat_ticks[res.n_sets] = (uint64_t)(json_integer_value(c) - json_integer_value(q));
            res.lat_wall_ns[res.n_sets] = mono_ns() - sent_at[k];
            res.n_sets++;
        } else {
            res.errors++;
        }
    } else if (json_object_get(j, "error")) {
        res.errors++;
    }
    json_decref(j);
}

static void *client(void *arg)
{
    (void)arg;
    int fd = -1;
    uint64_t give_up = mono_ns() + 10000000000ull;
    while (!atomic_load(&quit) && (fd = connect_unix()) < 0 && mono_ns() < give_up) {
        struct timespec ms = { 0, 200000 };
        nanosleep(&ms, NULL);
    }
    if (fd < 0) return NULL;
    res.connected = 1;
    /* 20 variables: every one of the table's, again in a second
     * subscription when it has fewer */
    char buf[8192];
    uint32_t want = 20, subs = 0;
    while (want && subs < 8) {
        int n = snprintf(buf, sizeof buf, "{\"jsonrpc\":\"2.0\",\"id\":%u,\"method\":\"subscribe\",\"params\":{\"rate\":100,"
                         "\"vars\":[", subs + 1);
        for (uint32_t v = 0; v < prog->n_vars && want; v++, want--)
            n += snprintf(buf + n, sizeof buf - (size_t)n, "%s\"%s\"", v ? "," : "", prog->vars[v].name);
        snprintf(buf + n, sizeof buf - (size_t)n, "]}}\n");
        send_line(fd, buf);
        subs++;
    }
    res.n_vars = 20 - want;
    char target[256];
    double value = 0;
    int can_set = pick_target(target, sizeof target, &value) == 0;
    static char in[1 << 20];
    size_t have = 0;
    double next_set = 0.1;
    uint64_t k = 0;
    last_sample_time = -1;
    while (!atomic_load(&quit)) {
        if (can_set && last_sample_time >= next_set && k < MAX_SETS) {
            snprintf(buf, sizeof buf, "{\"jsonrpc\":\"2.0\",\"id\":%llu,\"method\":\"set\",\"params\":{\"target\":\"%s\","
                     "\"value\":%.17g}}\n", (unsigned long long)(100 + k), target, value);
            sent_at[k++] = mono_ns();
            send_line(fd, buf);
            while (next_set <= last_sample_time) next_set += 0.1; /* 10 a second of the program's time */
        }
        struct pollfd p = { fd, POLLIN, 0 };
        if (poll(&p, 1, 5) <= 0) continue;
        ssize_t r = recv(fd, in + have, sizeof in - have - 1, 0);
        if (r <= 0) break;
        have += (size_t)r;
        in[have] = 0;
        char *s = in, *nl;
        while ((nl = strchr(s, '\n'))) {
            *nl = 0;
            handle(s);
            s = nl + 1;
        }
        have = (size_t)(in + have - s);
        memmove(in, s, have);
        if (have >= sizeof in - 1) have = 0; /* a line longer than the buffer: dropped */
    }
    close(fd);
    return NULL;
}

void op_client_start(const onk_program *p, const char *sock)
{
    prog = p;
    snprintf(path, sizeof path, "%s", sock);
    memset(&res, 0, sizeof res);
    atomic_store(&quit, 0);
    pthread_create(&thr, NULL, client, NULL);
}

const op_client_result *op_client_stop(void)
{
    atomic_store(&quit, 1);
    pthread_join(thr, NULL);
    return &res;
}
