/*
 * onk_serve.c - the operator's endpoint: its socket and its thread
 * (onika.h, OPERATOR and COMMAND LINE, --serve; docs/operator-protocol.md,
 * "Transport").  A Unix socket (mode 0600, removed at the end) or a TCP
 * one; one thread polls it and up to 64 clients, all non-blocking, and
 * every 2 ms, while anything is awaited, what the control threads handed
 * over (onk_serve_tap.c).  The methods are in onk_serve_rpc.c.  What the
 * program looks like at start-up is taken here (onk_serve_started), on the
 * thread that starts it, before any control thread runs.
 */
#define _GNU_SOURCE /* accept4, pipe2 */
#include "onk_serve_impl.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
}

/* ---- the address --------------------------------------------------------- */

/* --serve alone: $XDG_RUNTIME_DIR/onika-APP-PID.sock, else PROGRAM.sock
 * beside the program.  0, or -1 (said on err). */
static int default_path(const onk_program *prog, char *path, size_t cap, FILE *err)
{
    const char *xdg = getenv("XDG_RUNTIME_DIR");
    int n;
    if (xdg && *xdg) {
        char app[64];
        snprintf(app, sizeof app, "%s", prog->name ? prog->name : "app");
        for (char *p = app; *p; p++)
            if (*p == '/') *p = '_';
        n = snprintf(path, cap, "%s/onika-%s-%ld.sock", xdg, app, (long)getpid());
    } else {
        char exe[PATH_MAX];
        ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (k <= 0) {
            fprintf(err, "onika: --serve: cannot find the program's folder (/proc/self/exe: %s): "
                         "name the socket (--serve PATH)\n", strerror(errno));
            return -1;
        }
        exe[k] = 0;
        n = snprintf(path, cap, "%s.sock", exe);
    }
    if (n < 0 || (size_t)n >= cap) {
        fprintf(err, "onika: --serve: the socket's path would be longer than a Unix socket's %zu bytes: "
                     "name a shorter one (--serve PATH)\n", cap - 1);
        return -1;
    }
    return 0;
}

static int bind_unix(onk_serve *s, const char *given, FILE *err)
{
    struct sockaddr_un sa;
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    if (!*given) {
        if (default_path(s->prog, s->path, sizeof sa.sun_path, err) != 0) return -1;
    } else if (strlen(given) >= sizeof sa.sun_path) {
        fprintf(err, "onika: --serve: socket path %s is %zu bytes, longer than a Unix socket's %zu: "
                     "name a shorter one\n", given, strlen(given), sizeof sa.sun_path - 1);
        return -1;
    } else {
        snprintf(s->path, sizeof s->path, "%s", given);
    }
    memcpy(sa.sun_path, s->path, strlen(s->path) + 1);
    struct stat st;
    if (lstat(s->path, &st) == 0) {
        fprintf(err, "onika: --serve: %s already exists (another program may serve on it, or one that ended "
                     "left it): remove it if no program uses it, or name another socket (--serve PATH)\n", s->path);
        return -1;
    }
    s->lfd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (s->lfd < 0) {
        fprintf(err, "onika: --serve: cannot make a Unix socket: %s\n", strerror(errno));
        return -1;
    }
    mode_t old = umask(0177); /* the file is made 0600, never wider for an instant */
    int r = bind(s->lfd, (struct sockaddr *)&sa, sizeof sa);
    int e = errno;
    umask(old);
    if (r != 0) {
        if (e == EADDRINUSE)
            fprintf(err, "onika: --serve: %s already exists: remove it if no program uses it\n", s->path);
        else
            fprintf(err, "onika: --serve: cannot make the socket %s: %s (name one in a folder you can write: "
                         "--serve PATH)\n", s->path, strerror(e));
        s->path[0] = 0; /* not ours: never removed */
        return -1;
    }
    if (chmod(s->path, 0600) != 0 || lstat(s->path, &st) != 0 || listen(s->lfd, 64) != 0) {
        fprintf(err, "onika: --serve: cannot use the socket %s: %s\n", s->path, strerror(errno));
        unlink(s->path);
        s->path[0] = 0;
        return -1;
    }
    s->dev = st.st_dev;
    s->ino = st.st_ino;
    s->is_unix = 1;
    snprintf(s->addr, sizeof s->addr, "unix:%s", s->path);
    return 0;
}

static int loopback(const struct sockaddr *a)
{
    if (a->sa_family == AF_INET)
        return (ntohl(((const struct sockaddr_in *)a)->sin_addr.s_addr) >> 24) == 127;
    if (a->sa_family == AF_INET6) {
        const struct in6_addr *x = &((const struct sockaddr_in6 *)a)->sin6_addr;
        if (IN6_IS_ADDR_LOOPBACK(x)) return 1;
        return IN6_IS_ADDR_V4MAPPED(x) && x->s6_addr[12] == 127;
    }
    return 0;
}

/* "tcp:HOST:PORT" (HOST may be [v6]).  0, -1 (said), or -2 (a usage error, said). */
static int bind_tcp(onk_serve *s, const char *spec, FILE *err)
{
    char host[256], port[16];
    const char *rest = spec + 4, *colon = strrchr(rest, ':');
    size_t hl = colon ? (size_t)(colon - rest) : 0;
    if (!colon || !hl || hl >= sizeof host || !colon[1] || strlen(colon + 1) >= sizeof port ||
        strspn(colon + 1, "0123456789") != strlen(colon + 1) || atol(colon + 1) > 65535) {
        fprintf(err, "onika: --serve: '%s' is not tcp:HOST:PORT (for example tcp:127.0.0.1:7000; PORT 0: any "
                     "free port)\n", spec);
        return -2;
    }
    memcpy(host, rest, hl);
    host[hl] = 0;
    if (host[0] == '[' && host[hl - 1] == ']') {
        memmove(host, host + 1, hl - 2);
        host[hl - 2] = 0;
    }
    snprintf(port, sizeof port, "%s", colon + 1);
    struct addrinfo hints, *res = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV;
    int g = getaddrinfo(host, port, &hints, &res);
    if (g != 0) {
        fprintf(err, "onika: --serve: cannot resolve %s: %s\n", host, gai_strerror(g));
        return -1;
    }
    int e = 0;
    struct addrinfo *ai;
    for (ai = res; ai; ai = ai->ai_next) {
        if (!loopback(ai->ai_addr) && !s->token[0]) {
            fprintf(err, "onika: --serve: %s is not a loopback address: anyone who can reach it could steer the "
                         "program, so it needs --serve-token FILE (or serve on tcp:127.0.0.1:%s)\n", host, port);
            freeaddrinfo(res);
            return -1;
        }
        s->lfd = socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, ai->ai_protocol);
        if (s->lfd < 0) {
            e = errno;
            continue;
        }
        int one = 1;
        setsockopt(s->lfd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        if (bind(s->lfd, ai->ai_addr, ai->ai_addrlen) == 0 && listen(s->lfd, 64) == 0) break;
        e = errno;
        close(s->lfd);
        s->lfd = -1;
    }
    freeaddrinfo(res);
    if (s->lfd < 0) {
        fprintf(err, "onika: --serve: cannot listen on %s port %s: %s\n", host, port, strerror(e));
        return -1;
    }
    struct sockaddr_storage ss;
    socklen_t sl = sizeof ss;
    char num[INET6_ADDRSTRLEN + 2] = "?", sv[16] = "?";
    if (getsockname(s->lfd, (struct sockaddr *)&ss, &sl) == 0)
        getnameinfo((struct sockaddr *)&ss, sl, num, sizeof num, sv, sizeof sv, NI_NUMERICHOST | NI_NUMERICSERV);
    snprintf(s->addr, sizeof s->addr, ss.ss_family == AF_INET6 ? "tcp:[%s]:%s" : "tcp:%s:%s", num, sv);
    return 0;
}

onk_serve *onk_serve_open(onk_rt *rt, const char *token, FILE *err, int *code)
{
    const onk_config *cfg = onk_rt_config(rt);
    *code = ONK_EXIT_STARTUP;
    onk_serve *s = calloc(1, sizeof *s);
    if (!s) {
        fprintf(err, "onika: --serve: out of memory\n");
        return NULL;
    }
    s->rt = rt;
    s->prog = onk_rt_program(rt);
    s->err = err;
    s->realtime = cfg->realtime;
    s->lfd = s->wake[0] = s->wake[1] = -1;
    atomic_init(&s->stop, 0);
    atomic_init(&s->unlinked, 0);
    snprintf(s->token, sizeof s->token, "%s", token ? token : "");
    for (int i = 0; i < ONK_SRV_CLIENTS; i++) s->conns[i].fd = -1;
    s->next_cmd = 1;
    s->next_sub = 1;
    const char *addr = cfg->serve ? cfg->serve : "";
    int r = strncmp(addr, "tcp:", 4) == 0 ? bind_tcp(s, addr, err) : bind_unix(s, addr, err);
    if (r == 0 && (pipe2(s->wake, O_NONBLOCK | O_CLOEXEC) != 0 || onk_tap_init(&s->tap, s->prog->table_size) != 0)) {
        fprintf(err, "onika: --serve: out of memory or descriptors\n");
        r = -1;
    }
    if (r != 0) {
        if (r == -2) *code = ONK_EXIT_USAGE;
        onk_serve_close(s);
        return NULL;
    }
    /* the simulated clock's rows come one at a time: while the program
     * may pause (a pause or a step asked for, replayed actions) the latest
     * is kept, so that a read is answered when no instant runs */
    s->replaying = cfg->replay_operator != NULL;
    atomic_store(&s->tap.keep_latest, !s->realtime && s->replaying);
    onk_tap_wake(&s->tap);
    fprintf(err, "onika: serving on %s\n", s->addr);
    fflush(err);
    return s;
}

const char *onk_serve_path(const onk_serve *s) { return s->is_unix ? s->path : ""; }

void onk_serve_unlink(onk_serve *s)
{
    if (!s || !s->is_unix || atomic_exchange(&s->unlinked, 1)) return;
    struct stat st; /* only the file this program made */
    if (lstat(s->path, &st) == 0 && st.st_dev == s->dev && st.st_ino == s->ino) unlink(s->path);
}

/* ---- the program as it starts ----------------------------------------------- */

int onk_serve_started(onk_serve *s, onk_rt *rt)
{
    const onk_program *p = s->prog;
    uint32_t n_elems = 0, n_mods = 0;
    for (uint32_t v = 0; v < p->n_vars; v++) n_elems += p->vars[v].capacity;
    for (uint32_t t = 0; t < p->n_tasks; t++) n_mods += p->tasks[t].n_modifiers;
    s->var_count = calloc(p->n_vars + 1, sizeof *s->var_count);
    s->elem_base = calloc(p->n_vars + 1, sizeof *s->elem_base);
    s->elem_names = calloc(n_elems + 1, sizeof *s->elem_names);
    s->mod_base = calloc(p->n_tasks + 1, sizeof *s->mod_base);
    s->mods = calloc(n_mods + 1, sizeof *s->mods);
    if (!s->var_count || !s->elem_base || !s->elem_names || !s->mod_base || !s->mods) goto oom;
    for (uint32_t v = 0, e0 = 0; v < p->n_vars; v++) {
        s->var_count[v] = onk_rt_var_count(rt, v);
        s->elem_base[v] = e0;
        for (uint32_t e = 0; e < p->vars[v].capacity; e++) s->elem_names[e0 + e] = onk_rt_elem_name(rt, v, e);
        e0 += p->vars[v].capacity;
    }
    for (uint32_t t = 0, m0 = 0; t < p->n_tasks; t++) {
        const onk_task *tk = &p->tasks[t];
        const onk_ctx *ctx = onk_rt_task_ctx(rt, t);
        s->mod_base[t] = m0;
        for (uint32_t m = 0; m < tk->n_modifiers; m++) {
            onk_modval *mv = &s->mods[m0 + m];
            uint32_t count = tk->modifiers[m].count ? tk->modifiers[m].count : 1;
            mv->val = calloc(count, sizeof *mv->val);
            mv->pend = calloc(count, sizeof *mv->pend);
            if (!mv->val || !mv->pend) goto oom;
            mv->len = ctx->mod_len ? ctx->mod_len[m] : count;
            if (mv->len > count) mv->len = count;
            mv->resolved = tk->modifiers[m].len_var < 0 || onk_rt_task_state(rt, t) != ONK_TS_NOT_CREATED;
            if (ctx->mod && ctx->mod[m]) memcpy(mv->val, ctx->mod[m], count * sizeof *mv->val);
            mv->str = ctx->mod_str ? ctx->mod_str[m] : NULL;
        }
        m0 += tk->n_modifiers;
    }
    if (!s->realtime && p->n_vars) {
        /* the table before the first instant: what a read gets when the
         * program is paused before it */
        const uint8_t *base = (const uint8_t *)onk_rt_var(rt, 0) - p->vars[0].offset;
        onk_row row = { .t_ns = ONK_SAMPLE_START, .cycle = 0, .table = base };
        onk_tap_keep(&s->tap, &row);
    }
    s->started = 1;
    return 0;
oom:
    fprintf(s->err, "onika: --serve: out of memory\n");
    return -1;
}

/* ---- the observer's parts (control threads: the tap only) ------------------- */

void onk_serve_row(onk_serve *s, const onk_row *row) { onk_tap_row(&s->tap, row); }
const onk_atomic_u64 *onk_serve_row_due(onk_serve *s) { return &s->tap.row_due; }
void onk_serve_paused(onk_serve *s, const onk_row *row) { onk_tap_keep(&s->tap, row); }
void onk_serve_result(onk_serve *s, const onk_cmd_result *r) { onk_tap_result(&s->tap, r); }
void onk_serve_note(onk_serve *s, const onk_note *note)
{
    if (note->kind == ONK_NOTE_TRANSITION) onk_tap_transition(&s->tap, note->subsystem, note->from, note->to);
}

/* ---- the thread ----------------------------------------------------------- */

static void accept_clients(onk_serve *s, uint64_t now)
{
    for (;;) {
        int fd = accept4(s->lfd, NULL, NULL, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            if (errno == EINTR || errno == ECONNABORTED) continue;
            if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM)
                s->backoff_ns = now + 100000000ull; /* no descriptor: try again in 100 ms */
            return;
        }
        int slot = -1;
        for (int i = 0; i < ONK_SRV_CLIENTS && slot < 0; i++)
            if (s->conns[i].fd < 0) slot = i;
        if (slot < 0 || onk_conn_open(&s->conns[slot], fd) != 0) {
            static const char full[] = "{\"jsonrpc\":\"2.0\",\"id\":null,\"error\":{\"code\":-32003,"
                                       "\"message\":\"too many clients (64): try again later\"}}\n";
            ssize_t w = send(fd, full, sizeof full - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
            (void)w;
            close(fd);
            continue;
        }
        s->n_conns++;
    }
}

static void drop_client(onk_serve *s, int i)
{
    onk_rpc_forget(s, i);
    onk_conn_close(&s->conns[i]);
    s->n_conns--;
}

/* What client i sent: read (at most 1 MiB a turn, so that one client
 * cannot hold the others up) and cut into lines. */
static void read_client(onk_serve *s, int i)
{
    onk_conn *c = &s->conns[i];
    for (size_t total = 0; total < ONK_SRV_LINE && !c->dead && !c->eof;) {
        size_t room;
        char *p = onk_conn_room(c, &room);
        ssize_t n = recv(c->fd, p, room, MSG_DONTWAIT);
        if (n > 0) {
            onk_conn_scan(c, (size_t)n, onk_rpc_line, s);
            total += (size_t)n;
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
        c->eof = 1; /* closed (a half line is dropped), or an error */
        c->in_len = 0;
        if (n < 0) c->dead = 1;
    }
}

static void *serve_thread(void *arg)
{
    onk_serve *s = arg;
    struct pollfd pf[ONK_SRV_CLIENTS + 2];
    int who[ONK_SRV_CLIENTS + 2];
    while (!atomic_load(&s->stop)) {
        uint64_t now = now_ns();
        int n = 0;
        pf[n] = (struct pollfd){ .fd = s->wake[0], .events = POLLIN };
        who[n++] = -2;
        if (now >= s->backoff_ns) {
            pf[n] = (struct pollfd){ .fd = s->lfd, .events = POLLIN };
            who[n++] = -1;
        }
        for (int i = 0; i < ONK_SRV_CLIENTS; i++) {
            onk_conn *c = &s->conns[i];
            if (c->fd < 0) continue;
            short ev = (short)((c->eof ? 0 : POLLIN) | (c->out_head < c->out_len ? POLLOUT : 0));
            pf[n] = (struct pollfd){ .fd = c->fd, .events = ev };
            who[n++] = i;
        }
        int timeout = onk_rpc_busy(s) ? 2 : s->backoff_ns > now ? 100 : 50;
        int r = poll(pf, (nfds_t)n, timeout);
        if (r < 0 && errno != EINTR) break;
        s->now = now = now_ns();
        for (int k = 0; r > 0 && k < n; k++) {
            if (!pf[k].revents) continue;
            if (who[k] == -2) {
                char b[64];
                while (read(s->wake[0], b, sizeof b) > 0) {}
            } else if (who[k] == -1) {
                accept_clients(s, now);
            } else {
                onk_conn *c = &s->conns[who[k]];
                if (pf[k].revents & (POLLIN | POLLHUP | POLLERR)) read_client(s, who[k]);
                /* gone both ways (what it sent was read first): no one to answer */
                if ((pf[k].revents & (POLLHUP | POLLERR | POLLNVAL)) && c->eof) c->dead = 1;
            }
        }
        onk_rpc_pump(s, now);
        for (int i = 0; i < ONK_SRV_CLIENTS; i++) {
            onk_conn *c = &s->conns[i];
            if (c->fd < 0) continue;
            if (!c->dead && onk_conn_flush(c) != 0) c->dead = 1;
            if (c->dead || (c->eof && !c->waiting && c->out_head == c->out_len)) drop_client(s, i);
        }
    }
    /* the end: what came last, pending requests answered, sent for at most 200 ms */
    onk_rpc_pump(s, now_ns());
    onk_rpc_ending(s);
    uint64_t until = now_ns() + 200000000ull;
    for (;;) {
        struct pollfd q[ONK_SRV_CLIENTS];
        int n = 0;
        for (int i = 0; i < ONK_SRV_CLIENTS; i++) {
            onk_conn *c = &s->conns[i];
            if (c->fd < 0) continue;
            if (c->dead || onk_conn_flush(c) != 0 || c->out_head == c->out_len) {
                drop_client(s, i);
                continue;
            }
            q[n++] = (struct pollfd){ .fd = c->fd, .events = POLLOUT };
        }
        uint64_t now = now_ns();
        if (!n || now >= until) break;
        poll(q, (nfds_t)n, (int)((until - now) / 1000000u) + 1);
    }
    for (int i = 0; i < ONK_SRV_CLIENTS; i++)
        if (s->conns[i].fd >= 0) drop_client(s, i);
    return NULL;
}

int onk_serve_start(onk_serve *s)
{
    /* the orderly signals go to the program's own threads, not this one
     * (a fault of its own still ends the program as any fault does) */
    static const int orderly[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGPIPE };
    sigset_t all, old;
    sigemptyset(&all);
    for (size_t i = 0; i < sizeof orderly / sizeof orderly[0]; i++) sigaddset(&all, orderly[i]);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    int r = pthread_create(&s->thread, NULL, serve_thread, s);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (r != 0) {
        fprintf(s->err, "onika: --serve: cannot start the endpoint's thread: %s\n", strerror(r));
        return -1;
    }
    s->running = 1;
    return 0;
}

void onk_serve_close(onk_serve *s)
{
    if (!s) return;
    if (s->running) {
        atomic_store(&s->stop, 1);
        ssize_t w = write(s->wake[1], "x", 1);
        (void)w;
        pthread_join(s->thread, NULL);
        s->running = 0;
    }
    for (int i = 0; i < ONK_SRV_CLIENTS; i++)
        if (s->conns[i].fd >= 0) onk_conn_close(&s->conns[i]);
    for (uint32_t i = 0; i < s->n_pend; i++) {
        if (s->pend[i].id) json_decref(s->pend[i].id);
        free(s->pend[i].vars);
    }
    for (uint32_t i = 0; i < s->n_subs; i++) free(s->subs[i].vars);
    if (s->lfd >= 0) close(s->lfd);
    onk_serve_unlink(s);
    if (s->wake[0] >= 0) close(s->wake[0]);
    if (s->wake[1] >= 0) close(s->wake[1]);
    onk_tap_free(&s->tap);
    uint32_t n_mods = 0;
    for (uint32_t t = 0; t < s->prog->n_tasks; t++) n_mods += s->prog->tasks[t].n_modifiers;
    for (uint32_t m = 0; s->mods && m < n_mods; m++) {
        free(s->mods[m].val);
        free(s->mods[m].pend);
    }
    free(s->mods);
    free(s->mod_base);
    free(s->var_count);
    free(s->elem_base);
    free(s->elem_names);
    free(s);
}
