/*
 * onk_serve_conn.c - one client of the operator's endpoint (onika.h,
 * OPERATOR; docs/operator-protocol.md, "Framing" and "Nothing waits for a
 * client"): its input cut into lines of at most 1 MiB (a longer one is
 * reported once and dropped up to its newline), and its bounded output,
 * sent without ever waiting.  Sockets only; no JSON here.
 */
#define _GNU_SOURCE /* MSG_NOSIGNAL */
#include "onk_serve_impl.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

int onk_conn_open(onk_conn *c, int fd)
{
    uint32_t gen = c->gen + 1;
    memset(c, 0, sizeof *c);
    c->gen = gen;
    c->in = malloc(ONK_SRV_LINE + 1);
    c->out = malloc(ONK_SRV_OUT);
    if (!c->in || !c->out) {
        free(c->in);
        free(c->out);
        c->in = c->out = NULL;
        c->fd = -1;
        return -1;
    }
    c->fd = fd;
    return 0;
}

void onk_conn_close(onk_conn *c)
{
    if (c->fd >= 0) close(c->fd);
    free(c->in);
    free(c->out);
    uint32_t gen = c->gen;
    memset(c, 0, sizeof *c);
    c->gen = gen;
    c->fd = -1;
}

char *onk_conn_room(onk_conn *c, size_t *room)
{
    *room = ONK_SRV_LINE + 1 - c->in_len;
    return c->in + c->in_len;
}

/* The line s[0..n) (n excludes the \n). */
static void one_line(onk_conn *c, const char *s, size_t n, onk_line_fn fn, void *user)
{
    if (n && s[n - 1] == '\r') n--;
    size_t b = 0;
    while (b < n && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) b++;
    if (b == n) return; /* an empty line: nothing asked */
    fn(user, c, s, n);
}

void onk_conn_scan(onk_conn *c, size_t n, onk_line_fn fn, void *user)
{
    size_t start = c->in_len, end = c->in_len + n;
    size_t from = 0; /* the current line begins at in[from] */
    if (c->skipping) {
        char *nl = memchr(c->in + start, '\n', n);
        if (!nl) {
            c->in_len = 0; /* still inside the long line: nothing kept */
            return;
        }
        c->skipping = 0;
        from = (size_t)(nl - c->in) + 1;
        start = from;
    }
    for (;;) {
        char *nl = memchr(c->in + start, '\n', end - start);
        if (!nl) break;
        size_t at = (size_t)(nl - c->in);
        one_line(c, c->in + from, at - from, fn, user);
        if (c->dead) { /* closed by its own request: the rest is not read */
            c->in_len = 0;
            return;
        }
        from = start = at + 1;
    }
    size_t rest = end - from;
    if (rest > ONK_SRV_LINE) { /* ONK_SRV_LINE + 1 bytes and no end: too long */
        fn(user, c, NULL, rest);
        c->skipping = 1;
        c->in_len = 0;
        return;
    }
    if (from) memmove(c->in, c->in + from, rest);
    c->in_len = rest;
}

void onk_conn_feed(onk_conn *c, const char *data, size_t n, onk_line_fn fn, void *user)
{
    while (n) {
        size_t room;
        char *p = onk_conn_room(c, &room);
        size_t k = n < room ? n : room;
        memcpy(p, data, k);
        onk_conn_scan(c, k, fn, user);
        data += k;
        n -= k;
    }
}

void onk_conn_compact(onk_conn *c)
{
    if (!c->out_head) return;
    memmove(c->out, c->out + c->out_head, c->out_len - c->out_head);
    c->out_len -= c->out_head;
    c->out_head = 0;
}

char *onk_conn_out_room(onk_conn *c, size_t *room, int sample)
{
    if (c->out_head == c->out_len) c->out_head = c->out_len = 0;
    else if (c->out_head && ONK_SRV_OUT - c->out_len < ONK_SRV_OUT / 4) onk_conn_compact(c);
    size_t limit = sample ? ONK_SRV_OUT_SAMPLES : ONK_SRV_OUT;
    size_t queued = c->out_len - c->out_head;
    size_t logical = queued + 1 < limit ? limit - queued - 1 : 0;
    size_t physical = ONK_SRV_OUT - c->out_len - 1;
    *room = logical < physical ? logical : physical;
    return c->out + c->out_len;
}

void onk_conn_out_commit(onk_conn *c, size_t n)
{
    c->out_len += n;
    c->out[c->out_len++] = '\n';
}

int onk_conn_put(onk_conn *c, const char *s, size_t n, int sample)
{
    size_t room;
    char *p = onk_conn_out_room(c, &room, sample);
    if (n > room) {
        onk_conn_compact(c);
        p = onk_conn_out_room(c, &room, sample);
    }
    if (n > room) {
        if (sample) return -1;
        c->dead = 1;
        return -2;
    }
    memcpy(p, s, n);
    onk_conn_out_commit(c, n);
    return 0;
}

int onk_conn_flush(onk_conn *c)
{
    while (c->out_head < c->out_len) {
        ssize_t w = send(c->fd, c->out + c->out_head, c->out_len - c->out_head, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (w > 0) {
            c->out_head += (size_t)w;
            continue;
        }
        if (w < 0 && errno == EINTR) continue;
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return 0;
        return -1; /* EPIPE, ECONNRESET: gone */
    }
    c->out_head = c->out_len = 0;
    return 0;
}
