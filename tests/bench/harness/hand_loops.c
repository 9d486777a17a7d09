/*
 * hand_loops.c - the hand-written comparison programs of the benchmarks
 * (tests/bench): what a person would write without Onika for the move_to
 * job (examples/jobs/move_to.job.yaml: robot, traj, pid), calling the same
 * module functions.
 *
 *   hand_move(plant, copies=1)  a global table and one local table per task,
 *                               with the same copies in and out around each
 *                               Cycle as the runtime's copy lists (memcpy of
 *                               the same bytes), the same post-condition
 *                               check after each tick; no executive.
 *   hand_move(plant, copies=2)  the same, and every float output checked for
 *                               NaN / infinity before it is copied out, as
 *                               the runtime does (a plain loop over the
 *                               elements: no error path is ever taken).
 *   hand_move(plant, copies=0)  "bare": the tasks' ports point straight at
 *                               shared arrays: no table, no copy at all.
 *   bare_mjstep(urdf)           mj_step alone on the same model.
 *   replay_mjstep(urdf)         mj_step alone on the same model, with the
 *                               joint forces a generated run applied (the
 *                               same physics, nothing around it).
 *
 * plant: "cheap" (module bench_plant) or a URDF file (module robot_mujoco).
 * Per-tick time stamps come from the same probe as the generated programs'
 * (the --wrap of the plant's cycle routine, see harness.c).
 */
#define _GNU_SOURCE
#include "onika.h"

#include "bench_plant.ports.h"
#include "joint_pid.ports.h"
#include "joint_traj.ports.h"
#include "robot_mujoco.ports.h"

#include <math.h>
#include <mujoco/mujoco.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CAP 32     /* capacity of an NDOF vector (plan.MAX_LENGTH) */
#define KIN_CAP 1024
#define DT 0.002   /* 500 Hz, the modules' frequency */

_Static_assert((int)bench_plant_PORT_NDOF == (int)robot_mujoco_PORT_NDOF && (int)bench_plant_PORT_q_min == (int)robot_mujoco_PORT_q_min &&
               (int)bench_plant_PORT_q_max == (int)robot_mujoco_PORT_q_max && (int)bench_plant_PORT_q == (int)robot_mujoco_PORT_q &&
               (int)bench_plant_PORT_qd == (int)robot_mujoco_PORT_qd && (int)bench_plant_PORT_tau == (int)robot_mujoco_PORT_tau,
               "bench_plant has robot_mujoco's first six ports");
_Static_assert(robot_mujoco_PORT_q_home == 6 && robot_mujoco_PORT_NKIN == 7 && robot_mujoco_PORT_kin == 8 &&
               robot_mujoco_N_PORTS == 9, "the robot's ports, as laid out below");

extern uint64_t *bench_stamps, bench_n_stamps;

static inline uint64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* One task: its context, port pointers, lengths and modifier slots. */
typedef struct {
    onk_ctx ctx;
    void *port[9];
    uint32_t port_len[9];
    const double *mod[8];
    uint32_t mod_len[8];
    const char *mod_str[8];
    double modv[8][CAP];
    uint8_t *local;     /* local table (copies = 1) */
} htask;

/* The global table (copies = 1) or the shared arrays (copies = 0). */
static struct {
    int32_t NDOF, NKIN;
    double q_min[CAP], q_max[CAP], q[CAP], qd[CAP], tau[CAP], q_home[CAP], q_ref[CAP], qd_ref[CAP], q_err;
    uint8_t traj_done;
    double kin[KIN_CAP];
} G;

static onk_atomic_int reconfiguring;

/* Local table laid out as the runtime does: one 8-byte-aligned slot of
 * capacity elements per port. */
static void layout(htask *t, int copies, const uint32_t *cap_bytes, void *const *shared, uint32_t n)
{
    uint32_t size = 0;
    for (uint32_t i = 0; i < n; i++) size += (cap_bytes[i] + 7u) & ~7u;
    t->local = copies ? calloc(size, 1) : NULL;
    uint32_t off = 0;
    for (uint32_t i = 0; i < n; i++) {
        t->port[i] = copies ? (void *)(t->local + off) : shared[i];
        off += (cap_bytes[i] + 7u) & ~7u;
    }
    t->ctx.port = t->port;
    t->ctx.port_len = t->port_len;
    t->ctx.n_ports = n;
    t->ctx.mod = t->mod;
    t->ctx.mod_len = t->mod_len;
    t->ctx.mod_str = t->mod_str;
    t->ctx.reconfiguring = &reconfiguring;
    t->ctx.dt_s = DT;
}

static void set_mod(htask *t, uint32_t i, uint32_t len, double v)
{
    for (uint32_t j = 0; j < CAP; j++) t->modv[i][j] = v;
    t->mod[i] = t->modv[i];
    t->mod_len[i] = len;
    t->ctx.n_mods = i + 1 > t->ctx.n_mods ? i + 1 : t->ctx.n_mods;
}

static const double GOAL[7] = { 0.6, -0.4, 0.9, 0.3, -0.2, 0.4, 0.1 }; /* gen.py GOAL */

#define CP(dst, src, n) memcpy((dst), (src), (n))

/* Any NaN or infinity among n doubles (every exponent bit set)? */
static inline int bad_doubles(const void *p, size_t n)
{
    uint64_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, (const uint8_t *)p + 8 * i, 8);
        bad |= (b & 0x7ff0000000000000ull) + 0x0010000000000000ull;
    }
    return (int)(bad >> 63);
}
#define CHK(check, p, n) ((check) && bad_doubles((p), (n)))

/* The move_to job's tick, written out by hand; PLANT is the plant's
 * module name.  Copies in the order of the runtime's copy lists. */
#define HAND_TICK(PLANT, copies, check)                                                                   \
    {                                                                                                     \
        P.ctx.tick = T.ctx.tick = D.ctx.tick = k;                                                         \
        P.ctx.time_s = T.ctx.time_s = D.ctx.time_s = (double)k * DT;                                      \
        if (copies) CP(P.port[5], G.tau, nb);                                                             \
        if (PLANT##_cycle(&P.ctx) != ONK_OK) return 1;                                                    \
        if (CHK(check, P.port[3], nd) | CHK(check, P.port[4], nd)) return 1;                              \
        if (copies) { CP(G.q, P.port[3], nb); CP(G.qd, P.port[4], nb); }                                  \
        if (copies) CP(T.port[joint_traj_PORT_q], G.q, nb);                                               \
        if (joint_traj_cycle(&T.ctx) != ONK_OK) return 1;                                                 \
        if (CHK(check, T.port[joint_traj_PORT_q_ref], nd) | CHK(check, T.port[joint_traj_PORT_qd_ref], nd)) \
            return 1;                                                                                     \
        if (copies) {                                                                                     \
            CP(G.q_ref, T.port[joint_traj_PORT_q_ref], nb); CP(G.qd_ref, T.port[joint_traj_PORT_qd_ref], nb); \
            CP(&G.traj_done, T.port[joint_traj_PORT_traj_done], 1);                                       \
            CP(D.port[joint_pid_PORT_q], G.q, nb); CP(D.port[joint_pid_PORT_qd], G.qd, nb);               \
            CP(D.port[joint_pid_PORT_q_ref], G.q_ref, nb); CP(D.port[joint_pid_PORT_qd_ref], G.qd_ref, nb); \
        }                                                                                                 \
        if (joint_pid_cycle(&D.ctx) != ONK_OK) return 1;                                                  \
        if (CHK(check, D.port[joint_pid_PORT_tau], nd) | CHK(check, D.port[joint_pid_PORT_q_err], 1)) return 1; \
        if (copies) { CP(G.tau, D.port[joint_pid_PORT_tau], nb); CP(&G.q_err, D.port[joint_pid_PORT_q_err], 8); } \
        if (G.traj_done) break; /* the post-condition: ends the loop */                                   \
    }

int hand_move(const char *plant, int copies, uint64_t n, uint64_t *wall_ns)
{
    int cheap = strcmp(plant, "cheap") == 0;
    static htask P, T, D;
    memset(&P, 0, sizeof P); memset(&T, 0, sizeof T); memset(&D, 0, sizeof D);
    memset(&G, 0, sizeof G);
    const uint32_t V = CAP * 8;

    /* robot (plant) */
    {
        uint32_t caps[9] = { 4, V, V, V, V, V, V, 4, KIN_CAP * 8 };
        void *sh[9] = { &G.NDOF, G.q_min, G.q_max, G.q, G.qd, G.tau, G.q_home, &G.NKIN, G.kin };
        layout(&P, copies, caps, sh, cheap ? 6 : 9);
        uint32_t lens[9] = { 1, CAP, CAP, CAP, CAP, CAP, CAP, 1, KIN_CAP };
        memcpy(P.port_len, lens, sizeof lens);
        if (cheap) {
            set_mod(&P, bench_plant_MOD_ndof, 1, 3);
        } else {
            P.mod_str[robot_mujoco_MOD_model] = plant;
            set_mod(&P, robot_mujoco_MOD_model, 1, 0);
            P.mod[robot_mujoco_MOD_model] = NULL;
            P.mod_str[robot_mujoco_MOD_tip] = "";
            set_mod(&P, robot_mujoco_MOD_tip, 1, 0);
            P.mod[robot_mujoco_MOD_tip] = NULL;
            set_mod(&P, robot_mujoco_MOD_q0, CAP, 0); /* all zero: the model's own pose */
            set_mod(&P, robot_mujoco_MOD_hold_kp, 1, 200);
            set_mod(&P, robot_mujoco_MOD_hold_kd, 1, 20);
        }
        if ((cheap ? bench_plant_init(&P.ctx) : robot_mujoco_init(&P.ctx)) != ONK_OK) {
            fprintf(stderr, "hand: plant init: %s\n", P.ctx.errmsg);
            return 1;
        }
        int32_t nd = *(int32_t *)P.port[0];
        if (!cheap) P.port_len[robot_mujoco_PORT_q_home] = (uint32_t)nd;
        for (int i = 1; i < 6; i++) P.port_len[i] = (uint32_t)nd;
        if (!cheap) P.port_len[robot_mujoco_PORT_kin] = (uint32_t)*(int32_t *)P.port[robot_mujoco_PORT_NKIN];
        if (copies) { /* out-consts and out-both after Init */
            CP(&G.NDOF, P.port[0], 4); CP(G.q_min, P.port[1], 8u * nd); CP(G.q_max, P.port[2], 8u * nd);
            CP(G.q, P.port[3], 8u * nd);
        }
    }
    uint32_t ndof = (uint32_t)G.NDOF;
    size_t nb = 8u * ndof, nd = ndof;
    /* traj */
    {
        uint32_t caps[7] = { 4, V, V, V, V, V, 1 };
        void *sh[7] = { &G.NDOF, G.q_min, G.q_max, G.q, G.q_ref, G.qd_ref, &G.traj_done };
        layout(&T, copies, caps, sh, 7);
        for (int i = 0; i < 7; i++) T.port_len[i] = (i == 0 || i == 6) ? 1 : ndof;
        set_mod(&T, joint_traj_MOD_goal, ndof, 0);
        memcpy(T.modv[joint_traj_MOD_goal], GOAL, sizeof(double) * (ndof < 7 ? ndof : 7));
        set_mod(&T, joint_traj_MOD_duration, 1, 600);
        if (copies) { CP(T.port[0], &G.NDOF, 4); CP(T.port[1], G.q_min, nb); CP(T.port[2], G.q_max, nb); }
        if (joint_traj_init(&T.ctx) != ONK_OK) { fprintf(stderr, "hand: traj init: %s\n", T.ctx.errmsg); return 1; }
    }
    /* pid */
    {
        uint32_t caps[7] = { 4, V, V, V, V, V, 8 };
        void *sh[7] = { &G.NDOF, G.q, G.qd, G.q_ref, G.qd_ref, G.tau, &G.q_err };
        layout(&D, copies, caps, sh, 7);
        for (int i = 0; i < 7; i++) D.port_len[i] = (i == 0 || i == 6) ? 1 : ndof;
        set_mod(&D, joint_pid_MOD_kp, ndof, 400);
        set_mod(&D, joint_pid_MOD_kd, ndof, 4);
        set_mod(&D, joint_pid_MOD_ki, ndof, 2000);
        set_mod(&D, joint_pid_MOD_tau_max, ndof, 50);
        if (copies) CP(D.port[0], &G.NDOF, 4);
        if (joint_pid_init(&D.ctx) != ONK_OK) { fprintf(stderr, "hand: pid init: %s\n", D.ctx.errmsg); return 1; }
    }
    /* On, in order, each after its in-var copy-in */
    if (copies) CP(P.port[5], G.tau, nb);
    if ((cheap ? bench_plant_on(&P.ctx) : robot_mujoco_on(&P.ctx)) != ONK_OK) return 1;
    if (copies) CP(T.port[joint_traj_PORT_q], G.q, nb);
    if (joint_traj_on(&T.ctx) != ONK_OK) { fprintf(stderr, "hand: traj on: %s\n", T.ctx.errmsg); return 1; }
    if (copies) {
        CP(D.port[joint_pid_PORT_q], G.q, nb); CP(D.port[joint_pid_PORT_qd], G.qd, nb);
        CP(D.port[joint_pid_PORT_q_ref], G.q_ref, nb); CP(D.port[joint_pid_PORT_qd_ref], G.qd_ref, nb);
    }
    if (joint_pid_on(&D.ctx) != ONK_OK) return 1;

    uint64_t t0 = now_ns();
    if (cheap && copies == 2) {
        for (uint64_t k = 0; k < n; k++) HAND_TICK(bench_plant, 1, 1)
    } else if (cheap && copies) {
        for (uint64_t k = 0; k < n; k++) HAND_TICK(bench_plant, 1, 0)
    } else if (cheap) {
        for (uint64_t k = 0; k < n; k++) HAND_TICK(bench_plant, 0, 0)
    } else if (copies == 2) {
        for (uint64_t k = 0; k < n; k++) HAND_TICK(robot_mujoco, 1, 1)
    } else if (copies) {
        for (uint64_t k = 0; k < n; k++) HAND_TICK(robot_mujoco, 1, 0)
    } else {
        for (uint64_t k = 0; k < n; k++) HAND_TICK(robot_mujoco, 0, 0)
    }
    *wall_ns = now_ns() - t0;

    joint_pid_kill(&D.ctx); joint_traj_kill(&T.ctx);
    if (cheap) bench_plant_kill(&P.ctx); else robot_mujoco_kill(&P.ctx);
    free(P.local); free(T.local); free(D.local);
    return 0;
}

/* mj_step alone on the model, with the robot task's number of sub-steps per
 * 500 Hz tick; the applied joint forces cancel the bias forces (gravity) of
 * the previous step, so that the arm floats instead of falling onto its
 * joint limits (which would add constraint work the controlled arm of the
 * generated program does not have). */
int bare_mjstep(const char *urdf, uint64_t n, uint64_t *wall_ns)
{
    char err[1000];
    mjModel *m = mj_loadXML(urdf, NULL, err, sizeof err);
    if (!m) { fprintf(stderr, "mjstep: %s\n", err); return 1; }
    mjData *d = mj_makeData(m);
    int sub = (int)lround(DT / m->opt.timestep);
    uint64_t t0 = now_ns();
    for (uint64_t k = 0; k < n; k++) {
        bench_stamps[k] = now_ns();
        for (int s = 0; s < sub; s++) {
            for (int j = 0; j < m->nv; j++) d->qfrc_applied[j] = d->qfrc_bias[j];
            mj_step(m, d);
        }
    }
    *wall_ns = now_ns() - t0;
    bench_n_stamps = n;
    mj_deleteData(d);
    mj_deleteModel(m);
    return 0;
}

/* mj_step alone on the model, applying before each call the qfrc_applied
 * that the last generated run applied before its call of the same number
 * (recorded by harness.c's wrap of mj_step): the same motion, so the same
 * physics work (contacts, limits, solver iterations) as that run. */
extern double *bench_forces;
extern uint64_t bench_n_forces;
extern int bench_forces_nv;

int replay_mjstep(const char *urdf, uint64_t n, uint64_t *wall_ns)
{
    char err[1000];
    mjModel *m = mj_loadXML(urdf, NULL, err, sizeof err);
    if (!m) { fprintf(stderr, "replay: %s\n", err); return 1; }
    if (!bench_forces || bench_forces_nv != m->nv) {
        fprintf(stderr, "replay: no recorded forces for this model (run gen: first, BENCH_RECORD_FORCES=1)\n");
        mj_deleteModel(m);
        return 1;
    }
    mjData *d = mj_makeData(m);
    int sub = (int)lround(DT / m->opt.timestep);
    uint64_t calls = bench_n_forces / (uint64_t)m->nv, c = 0;
    size_t row = sizeof(double) * (size_t)m->nv;
    if (calls < n * (uint64_t)sub) {
        fprintf(stderr, "replay: %llu recorded steps, %llu needed\n", (unsigned long long)calls,
                (unsigned long long)(n * (uint64_t)sub));
        mj_deleteData(d);
        mj_deleteModel(m);
        return 1;
    }
    uint64_t t0 = now_ns();
    for (uint64_t k = 0; k < n; k++) {
        bench_stamps[k] = now_ns();
        for (int s = 0; s < sub; s++, c++) {
            memcpy(d->qfrc_applied, bench_forces + c * (uint64_t)m->nv, row);
            mj_step(m, d);
        }
    }
    *wall_ns = now_ns() - t0;
    bench_n_stamps = n;
    mj_deleteData(d);
    mj_deleteModel(m);
    return 0;
}
