/*
 * harness.c - the benchmark driver (tests/bench).  Linked with the real
 * runtime (libonika_rt.a), the real generated programs (each APP.c compiled
 * with -Dmain=onk_main_APP -Donk_generated_program=APP) and the real module
 * objects, plus the hand-written comparison loops (hand_loops.c).  Nothing
 * in the runtime or the generated code is changed.
 *
 *   harness run OUT.jsonl REPS N RUNNER...   for each repetition, each runner
 *                                            in turn (A, B, A, B, ...)
 *
 * A runner is one of
 *   gen:PROG       the generated program, as onk_main runs it (onk_rt_run,
 *                  simulated clock) for N ticks (--duration); N = 0: to the end
 *   step:PROG      the same, one onk_rt_step call per instant (STEP API)
 *   rt:PROG        the generated program with --realtime for N ticks
 *   main:PROG      the generated program through onk_main_io (the front end
 *                  too: options, signals), simulated clock, N ticks
 *   serve:PROG     the same with --serve SOCKET and the operator's client of
 *                  figure 7 attached (op_client.c)
 *   idle:PROG, rtidle:PROG   --serve SOCKET with no client (the endpoint's own
 *                  cost), simulated clock or --realtime
 *   rtmain:PROG, rtserve:PROG   the same two with --realtime
 *   sleep:NS       a bare clock_nanosleep(TIMER_ABSTIME) loop of period NS, N ticks
 *   hand:PLANT     hand-written loop: same module calls and copies (hand_loops.c)
 *   handchk:PLANT  the same, with the runtime's check of float outputs
 *   bare:PLANT     hand-written loop: same module calls, no table at all
 *   mjstep:URDF    a bare mj_step loop on the model, N steps
 *   replay:URDF    a bare mj_step loop on the model that applies, before each
 *                  mj_step, the joint forces (qfrc_applied) that the last
 *                  gen: run of this process applied before its same-numbered
 *                  mj_step: the same physics as that run, with nothing around
 *                  it (needs BENCH_RECORD_FORCES, see __wrap_mj_step)
 * PLANT is "cheap" (bench_plant) or the path of a URDF (robot_mujoco).
 *
 * Timing: one time stamp per tick, taken when the first task of the tick
 * starts its Cycle (a --wrap of the first module's cycle routine, the same
 * wrapper for the generated program and the hand loops), so a sample is the
 * time from one tick's start to the next's.  Real time: every
 * clock_nanosleep(TIMER_ABSTIME) call (the runtime's and the bare loop's) is
 * wrapped the same way and records its wake-up lateness.
 *
 * Output: one JSON object per runner and repetition, one per line:
 *   {"runner":i,"rep":r,"wall_ns":..,"ticks":..,"d":[per-tick ns...],
 *    "late":[ns...],"work":[real time: each tick's work, ns...],"marks":[transition cycles...],"cycles":[per task...],
 *    "rc":exit code,"rtline":"the runtime's realtime statistics line"}
 */
#define _GNU_SOURCE
#include "onika.h"

#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "op_client.h"
#include "progs.h" /* #define BENCH_PROGS X(p_cheap) X(p_arm3) ... (written by bench.py) */

#define X(n) extern const onk_program n;
BENCH_PROGS
#undef X
static const struct { const char *name; const onk_program *p; } progs[] = {
#define X(n) { #n, &n },
    BENCH_PROGS
#undef X
};

/* ---- probes ------------------------------------------------------------ */

#define MAX_STAMPS 4000000
uint64_t *bench_stamps;            /* [tick] time the tick's first Cycle began */
uint64_t bench_n_stamps;           /* highest tick stamped + 1 */
static uint64_t last_tick = UINT64_MAX;
static uint64_t *late;             /* wake-up lateness samples (ns) */
static uint64_t n_late;
static int record_late;
static int probe_off;              /* step: runner stamps around onk_rt_step itself */

static inline uint64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

static inline void probe(const onk_ctx *c)
{
    if (probe_off || c->tick == last_tick) return;
    last_tick = c->tick;
    if (c->tick < MAX_STAMPS) {
        bench_stamps[c->tick] = now_ns();
        if (c->tick + 1 > bench_n_stamps) bench_n_stamps = c->tick + 1;
    }
}

void bench_probe(const onk_ctx *c) { probe(c); }

#define WRAP(f) int __real_##f(onk_ctx *); int __wrap_##f(onk_ctx *c); \
    int __wrap_##f(onk_ctx *c) { probe(c); return __real_##f(c); }
WRAP(onkm_robot_mujoco_cycle) /* the routines' linked names (onika.h, ONK_ROUTINE) */
WRAP(onkm_bench_plant_cycle)
WRAP(onkm_bs0_cycle)

int __real_clock_nanosleep(clockid_t, int, const struct timespec *, struct timespec *);
int __wrap_clock_nanosleep(clockid_t clk, int flags, const struct timespec *t, struct timespec *rem);
/* Real time: each tick's work, from its first Cycle to the sleep that
 * follows it (the first clock_nanosleep call after the tick's stamp). */
static uint64_t *work, n_work, work_tick = UINT64_MAX;

int __wrap_clock_nanosleep(clockid_t clk, int flags, const struct timespec *t, struct timespec *rem)
{
    if (record_late && last_tick != UINT64_MAX && last_tick != work_tick && last_tick < MAX_STAMPS &&
        n_work < MAX_STAMPS) {
        work[n_work++] = now_ns() - bench_stamps[last_tick];
        work_tick = last_tick;
    }
    int r = __real_clock_nanosleep(clk, flags, t, rem);
    if (record_late && r == 0 && (flags & TIMER_ABSTIME) && n_late < MAX_STAMPS) {
        uint64_t target = (uint64_t)t->tv_sec * 1000000000u + (uint64_t)t->tv_nsec, now = now_ns();
        late[n_late++] = now > target ? now - target : 0;
    }
    return r;
}

/* BENCH_TIME_MJSTEP set: time every mj_step call (the robot task's and the
 * bare loop's), to tell the physics apart from everything around it. */
static int time_mj;
static uint64_t mj_ns, mj_n;
/* BENCH_RECORD_FORCES set: every mj_step of a gen: run first records
 * qfrc_applied (for the replay: runner; a copy of nv doubles per call). */
#define MAX_FORCES (8u << 20) /* doubles */
static int record_forces, recording;
double *bench_forces;          /* [bench_n_forces] qfrc_applied, call after call */
uint64_t bench_n_forces;
int bench_forces_nv;
void __real_mj_step(const mjModel *m, mjData *d);
void __wrap_mj_step(const mjModel *m, mjData *d);
void __wrap_mj_step(const mjModel *m, mjData *d)
{
    if (recording && bench_n_forces + (uint64_t)m->nv <= MAX_FORCES) {
        memcpy(bench_forces + bench_n_forces, d->qfrc_applied, sizeof(double) * (size_t)m->nv);
        bench_n_forces += (uint64_t)m->nv;
        bench_forces_nv = m->nv;
    }
    if (!time_mj) { __real_mj_step(m, d); return; }
    uint64_t t = now_ns();
    __real_mj_step(m, d);
    mj_ns += now_ns() - t;
    mj_n++;
}

static void reset_probes(void)
{
    mj_ns = mj_n = 0;
    last_tick = UINT64_MAX;
    bench_n_stamps = 0;
    n_late = 0;
    n_work = 0;
    work_tick = UINT64_MAX;
}

/* ---- hand-written loops (hand_loops.c) ------------------------------------ */

/* Run N ticks of the move_to job by hand; copies = 1: the runtime's copies
 * in and out through a table (memcpy), 2: the same and the check of float
 * outputs, 0: no table at all. */
int hand_move(const char *plant, int copies, uint64_t n, uint64_t *wall_ns);
int bare_mjstep(const char *urdf, uint64_t n, uint64_t *wall_ns);
int replay_mjstep(const char *urdf, uint64_t n, uint64_t *wall_ns);

/* ---- generated programs ------------------------------------------------- */

static const onk_program *find_prog(const char *name)
{
    for (size_t i = 0; i < sizeof progs / sizeof progs[0]; i++)
        if (strcmp(progs[i].name, name) == 0) return progs[i].p;
    fprintf(stderr, "harness: no program %s\n", name);
    exit(2);
}

typedef struct {
    int rc;
    uint64_t wall_ns;
    char marks_file[64];
    char rtline[512];
    uint64_t ticks;
    uint64_t cycles[128];
    uint32_t n_cycles;
} gen_result;

/* kind 0: onk_rt_run simulated, 1: onk_rt_step per instant, 2: onk_rt_run real time */
static void run_gen(const char *name, int kind, uint64_t n, gen_result *res, FILE *out)
{
    const onk_program *p = find_prog(name);
    char dur[64];
    snprintf(dur, sizeof dur, "%.9f", (double)n * (double)p->subsystems[0].tick_ns / 1e9 - 1e-7);
    char *argv[8] = { "bench", NULL };
    int argc = 1;
    if (n) { argv[argc++] = "--duration"; argv[argc++] = dur; }
    if (kind == 2) argv[argc++] = "--realtime";
    onk_config cfg;
    FILE *err = tmpfile();
    if (onk_parse_args(p, argc, argv, &cfg, err)) { fprintf(stderr, "harness: bad args\n"); exit(2); }
    int code;
    onk_rt *rt = onk_rt_new(p, &cfg, out, err, &code);
    if (!rt) { fprintf(stderr, "harness: onk_rt_new failed (%d)\n", code); exit(2); }
    int rc = onk_rt_start(rt);
    reset_probes();
    record_late = kind == 2;
    uint64_t t0 = now_ns();
    if (rc == ONK_RUNNING) {
        if (kind == 1) {
            /* STEP API: the stamp is taken around each onk_rt_step instead */
            uint64_t i = 0;
            probe_off = 1;
            do {
                uint64_t t = now_ns();
                if (i < MAX_STAMPS) bench_stamps[i] = t;
                i++;
                rc = onk_rt_step(rt);
            } while (rc == ONK_RUNNING);
            probe_off = 0;
            bench_n_stamps = i < MAX_STAMPS ? i : MAX_STAMPS;
        } else {
            rc = onk_rt_run(rt);
        }
    }
    res->wall_ns = now_ns() - t0;
    record_late = 0;
    res->rc = rc;
    res->ticks = onk_rt_ticks(rt, 0);
    res->n_cycles = p->n_tasks < 128 ? p->n_tasks : 128;
    for (uint32_t t = 0; t < res->n_cycles; t++) res->cycles[t] = onk_rt_cycles(rt, t);
    onk_rt_free(rt); /* shutdown prints the real-time statistics on err */
    res->rtline[0] = 0;
    rewind(err);
    char line[512];
    while (fgets(line, sizeof line, err))
        if (strncmp(line, "onika: realtime: ", 17) == 0) {
            line[strcspn(line, "\n")] = 0;
            for (char *c = line; *c; c++) if (*c == '"' || *c == '\\') *c = '\'';
            snprintf(res->rtline, sizeof res->rtline, "%s", line + 17);
        }
    fclose(err);
}

/* Through onk_main_io, as a user starts the program; serve: with the
 * operator's endpoint and its client. */
static const op_client_result *run_main(const char *name, int realtime, int serve, uint64_t n, gen_result *res)
{
    const onk_program *p = find_prog(name);
    char dur[64], sock[128];
    snprintf(dur, sizeof dur, "%.9f", (double)n * (double)p->subsystems[0].tick_ns / 1e9 - 1e-7);
    snprintf(sock, sizeof sock, "/tmp/onika-bench-%d.sock", (int)getpid());
    unlink(sock);
    char *argv[10] = { "bench", "--duration", dur, NULL };
    int argc = 3;
    if (realtime) argv[argc++] = "--realtime";
    if (serve) { argv[argc++] = "--serve"; argv[argc++] = sock; }
    argv[argc] = NULL;
    FILE *out = tmpfile(), *err = tmpfile();
    reset_probes();
    record_late = realtime;
    if (serve == 1) op_client_start(p, sock); /* 2: the endpoint, no client */
    uint64_t t0 = now_ns();
    res->rc = onk_main_io(p, argc, argv, out, err);
    res->wall_ns = now_ns() - t0;
    record_late = 0;
    const op_client_result *c = serve == 1 ? op_client_stop() : NULL;
    res->ticks = bench_n_stamps;
    res->rtline[0] = 0;
    rewind(err);
    char line[512];
    while (fgets(line, sizeof line, err))
        if (strncmp(line, "onika: realtime: ", 17) == 0 && !res->rtline[0]) {
            line[strcspn(line, "\n")] = 0;
            for (char *ch = line; *ch; ch++) if (*ch == '"' || *ch == '\\') *ch = '\'';
            snprintf(res->rtline, sizeof res->rtline, "%s", line + 17);
        }
    fclose(out);
    fclose(err);
    return c;
}

static uint64_t sleep_loop(uint64_t period, uint64_t n)
{
    reset_probes();
    record_late = 1;
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    uint64_t t0 = now_ns(), next = (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
    for (uint64_t i = 0; i < n; i++) {
        next += period;
        struct timespec w = { (time_t)(next / 1000000000u), (long)(next % 1000000000u) };
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &w, NULL);
    }
    record_late = 0;
    return now_ns() - t0;
}

/* ---- output ------------------------------------------------------------- */

static void print_u64s(FILE *f, const char *key, const uint64_t *v, uint64_t n)
{
    fprintf(f, ",\"%s\":[", key);
    for (uint64_t i = 0; i < n; i++) fprintf(f, i ? ",%llu" : "%llu", (unsigned long long)v[i]);
    fputc(']', f);
}

int main(int argc, char **argv)
{
    if (argc < 6 || strcmp(argv[1], "run") != 0) {
        fprintf(stderr, "usage: harness run OUT.jsonl REPS N RUNNER...\n");
        return 2;
    }
    FILE *f = fopen(argv[2], "w");
    if (!f) { perror(argv[2]); return 2; }
    int reps = atoi(argv[3]);
    uint64_t n = strtoull(argv[4], NULL, 10);
    bench_stamps = calloc(MAX_STAMPS, sizeof *bench_stamps);
    late = calloc(MAX_STAMPS, sizeof *late);
    work = calloc(MAX_STAMPS, sizeof *work);
    uint64_t *d = calloc(MAX_STAMPS, sizeof *d);
    mju_user_warning = NULL;
    time_mj = getenv("BENCH_TIME_MJSTEP") != NULL;
    record_forces = getenv("BENCH_RECORD_FORCES") != NULL;
    if (record_forces) bench_forces = calloc(MAX_FORCES, sizeof *bench_forces);
    for (int rep = 0; rep < reps; rep++) {
        for (int r = 5; r < argc; r++) {
            const char *spec = argv[r], *arg = strchr(spec, ':') + 1;
            gen_result g;
            memset(&g, 0, sizeof g);
            uint64_t marks[4096];
            uint64_t n_marks = 0;
            const op_client_result *op = NULL;
            if (strncmp(spec, "gen:", 4) == 0 || strncmp(spec, "step:", 5) == 0 || strncmp(spec, "rt:", 3) == 0) {
                int kind = spec[0] == 'g' ? 0 : spec[0] == 's' ? 1 : 2;
                FILE *out = tmpfile(); /* the transition lines, "[t=..., cycle N] arm: a -> b" */
                bench_n_forces = 0;
                recording = record_forces;
                run_gen(arg, kind, n, &g, out);
                recording = 0;
                rewind(out);
                char line[512];
                while (fgets(line, sizeof line, out) && n_marks < 4096) {
                    const char *c = strstr(line, "cycle ");
                    if (c && strstr(line, " -> ") && !strstr(line, "start ->"))
                        marks[n_marks++] = strtoull(c + 6, NULL, 10);
                }
                fclose(out);
            } else if (strncmp(spec, "idle:", 5) == 0 || strncmp(spec, "rtidle:", 7) == 0) {
                run_main(arg, spec[0] == 'r', 2, n, &g);
            } else if (strncmp(spec, "main:", 5) == 0 || strncmp(spec, "serve:", 6) == 0 ||
                       strncmp(spec, "rtmain:", 7) == 0 || strncmp(spec, "rtserve:", 8) == 0) {
                int realtime = spec[0] == 'r', serve = strstr(spec, "serve:") != NULL;
                op = run_main(arg, realtime, serve, n, &g);
            } else if (strncmp(spec, "sleep:", 6) == 0) {
                g.wall_ns = sleep_loop(strtoull(arg, NULL, 10), n);
                g.ticks = n;
            } else if (strncmp(spec, "hand:", 5) == 0 || strncmp(spec, "handchk:", 8) == 0 ||
                       strncmp(spec, "bare:", 5) == 0) {
                reset_probes();
                g.rc = hand_move(arg, spec[0] == 'b' ? 0 : spec[4] == 'c' ? 2 : 1, n, &g.wall_ns);
                g.ticks = n;
            } else if (strncmp(spec, "mjstep:", 7) == 0) {
                reset_probes();
                g.rc = bare_mjstep(arg, n, &g.wall_ns);
                g.ticks = n;
            } else if (strncmp(spec, "replay:", 7) == 0) {
                reset_probes();
                g.rc = replay_mjstep(arg, n, &g.wall_ns);
                g.ticks = n;
            } else {
                fprintf(stderr, "harness: unknown runner %s\n", spec);
                return 2;
            }
            uint64_t nd = bench_n_stamps > 1 ? bench_n_stamps - 1 : 0;
            for (uint64_t i = 0; i < nd; i++) d[i] = bench_stamps[i + 1] - bench_stamps[i];
            fprintf(f, "{\"runner\":%d,\"rep\":%d,\"spec\":\"%s\",\"rc\":%d,\"wall_ns\":%llu,\"ticks\":%llu,\"rtline\":\"%s\","
                       "\"mj_ns\":%llu,\"mj_n\":%llu",
                    r - 5, rep, spec, g.rc, (unsigned long long)g.wall_ns, (unsigned long long)g.ticks, g.rtline,
                    (unsigned long long)mj_ns, (unsigned long long)mj_n);
            print_u64s(f, "d", d, nd);
            print_u64s(f, "late", late, n_late);
            print_u64s(f, "work", work, n_work);
            print_u64s(f, "marks", marks, n_marks);
            print_u64s(f, "cycles", g.cycles, g.n_cycles);
            if (op) {
                fprintf(f, ",\"op\":{\"connected\":%d,\"vars\":%u,\"samples\":%llu,\"dropped\":%llu,\"errors\":%llu",
                        op->connected, op->n_vars, (unsigned long long)op->samples, (unsigned long long)op->dropped,
                        (unsigned long long)op->errors);
                print_u64s(f, "lat_ticks", op->lat_ticks, op->n_sets);
                print_u64s(f, "lat_wall_ns", op->lat_wall_ns, op->n_sets);
                fputc('}', f);
            }
            fputs("}\n", f);
            fflush(f);
        }
    }
    fclose(f);
    return 0;
}
