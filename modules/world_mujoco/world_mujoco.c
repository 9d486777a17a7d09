/*
 * world_mujoco.c - one MuJoCo 2.2 world shared by two arms (module
 * world_mujoco).  The design (who steps the world, how the arms' commands
 * meet it) is in README.md next to this file.
 *
 * Init   loads the MJCF file named by the path modifier `model` and finds
 *        each arm's joints: the hinge and slide joints whose names start
 *        with `left_prefix` (resp. `right_prefix`), in model order.  A joint
 *        matching both prefixes, an arm without joints, or more joints than
 *        the arm's variables hold is an error.  Writes NDOF_left/right, the
 *        joint limits and the initial poses q_left/q_right (qpos0).  The
 *        task period must be an integer multiple of the model's timestep:
 *        each Cycle advances the world by exactly one task period.
 * Cycle  applies tau_left and tau_right (a joint driven by a plain force
 *        actuator gets it as the actuator's control, clamped to its
 *        ctrlrange; a joint without actuator gets it as a generalized force,
 *        qfrc_applied), steps the world, writes q/qd of both arms.
 *
 * Locally stable hold (the task is `critical`, seed 3.5): while the runtime
 * reports a reconfiguration (onk_reconfiguring), both arms' torques are
 * ignored (their producers may not exist) and each arm holds the pose it had
 * when the task first saw the flag: joint PD (hold_kp, hold_kd) plus bias
 * compensation (gravity, Coriolis: qfrc_bias), recomputed at every
 * simulation sub-step.  A non-finite torque holds that arm (only) for the
 * cycle, and the Cycle fails with a message naming the joint; Error does not
 * recover, so the job's on_error policy decides.  (The runtime refuses NaN
 * and Inf at every copy-out, so this is a second line of defence; it also
 * raises the reconfiguring flag during hold ticks, while a suspended task
 * leaves stale torques under policy CLEAR: both arms are then held.)
 *
 * Joints of neither arm are left passive.  Other actuators get control 0.
 * The runtime never calls Init or Kill of two tasks at once, so MuJoCo's XML
 * loader (which keeps global state) is safe; Cycle touches only this task's
 * mjModel/mjData.
 *
 * The typed port accessors and the modifier indices come from the
 * generated world_mujoco.ports.h.
 */
#define _POSIX_C_SOURCE 200809L /* nanosleep, for the render thread (onika_mj_render.h) */
#include "world_mujoco.ports.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "../common/onika_mj_check.h"
#include "../common/onika_mj_load.h"
#include "../common/onika_mj_render.h"

/* q_min / q_max reported for a joint without limits (rad or m). */
#define WORLD_MUJOCO_UNLIMITED 1e3

/* Relative tolerance for "task period is an integer multiple of timestep". */
#define WORLD_MUJOCO_DT_TOL 1e-9

enum { ARM_LEFT = 0, ARM_RIGHT = 1, N_ARMS = 2 };

/* The ports and modifier of one arm: the typed accessors of its ports, and
 * the indices where an index is what is asked for (port_len, the joint
 * names' port, the modifier). */
typedef struct {
    const char *name;
    int p_ndof, p_qmin, p_qmax, p_q, p_qd, p_tau, m_prefix;
    int32_t *(*ndof)(onk_ctx *ctx);
    double *(*q_min)(onk_ctx *ctx);
    double *(*q_max)(onk_ctx *ctx);
    double *(*q)(onk_ctx *ctx);
    double *(*qd)(onk_ctx *ctx);
    const double *(*tau)(const onk_ctx *ctx);
} arm_ports;

static const arm_ports ARM_PORTS[N_ARMS] = {
    { "left", world_mujoco_PORT_NDOF_left, world_mujoco_PORT_q_min_left, world_mujoco_PORT_q_max_left,
      world_mujoco_PORT_q_left, world_mujoco_PORT_qd_left, world_mujoco_PORT_tau_left, world_mujoco_MOD_left_prefix,
      world_mujoco_NDOF_left, world_mujoco_q_min_left, world_mujoco_q_max_left, world_mujoco_q_left,
      world_mujoco_qd_left, world_mujoco_tau_left },
    { "right", world_mujoco_PORT_NDOF_right, world_mujoco_PORT_q_min_right, world_mujoco_PORT_q_max_right,
      world_mujoco_PORT_q_right, world_mujoco_PORT_qd_right, world_mujoco_PORT_tau_right,
      world_mujoco_MOD_right_prefix, world_mujoco_NDOF_right, world_mujoco_q_min_right, world_mujoco_q_max_right,
      world_mujoco_q_right, world_mujoco_qd_right, world_mujoco_tau_right },
};

/* One arm: its joints, sized n. */
typedef struct {
    uint32_t n;
    int *jnt;           /* joint id                                          */
    int *qadr, *vadr;   /* addresses in qpos, and in qvel/qfrc_*             */
    int *act;           /* actuator driving the joint, or -1 (qfrc_applied)   */
    double *scale;      /* joint force per unit of ctrl (gear * gain)         */
    double *q_hold;     /* pose held                                          */
    int holding;        /* hold pose captured                                 */
} arm_state;

typedef struct {
    mjModel *m;
    mjData *d;
    int substeps;
    arm_state arm[N_ARMS];
    onika_mj_watch watch;   /* MuJoCo's warning counters as last seen */
    onika_renderer *render; /* --render: frames drawn on a thread of their own */
} world_state;

static int starts_with(const char *s, const char *prefix)
{
    return s && strncmp(s, prefix, strlen(prefix)) == 0;
}

static int is_arm_joint(const mjModel *m, int j, const char *prefix)
{
    return (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE) &&
           starts_with(mj_id2name(m, mjOBJ_JOINT, j), prefix);
}

/* Set joint k of arm a to produce force f. */
static void apply(const world_state *w, const arm_state *a, uint32_t k, double f)
{
    int u = a->act[k];
    if (u < 0) {
        w->d->qfrc_applied[a->vadr[k]] = f;
        return;
    }
    double c = f / a->scale[k];
    if (w->m->actuator_ctrllimited[u]) {
        double lo = w->m->actuator_ctrlrange[2 * u], hi = w->m->actuator_ctrlrange[2 * u + 1];
        c = c < lo ? lo : c > hi ? hi : c;
    }
    w->d->ctrl[u] = c;
}

static void start_hold(const world_state *w, arm_state *a)
{
    if (a->holding) return;
    for (uint32_t k = 0; k < a->n; k++)
        a->q_hold[k] = w->d->qpos[a->qadr[k]];
    a->holding = 1;
}

static void hold_forces(const world_state *w, const arm_state *a, double kp, double kd)
{
    double dt = w->m->opt.timestep;
    for (uint32_t k = 0; k < a->n; k++) {
        double e = a->q_hold[k] - w->d->qpos[a->qadr[k]];
        /* Gains capped per joint for an explicit PD at the timestep (see
         * robot_mujoco's hold_period): kd*dt/I and kp*dt^2/I well below 2 and 4. */
        double inertia = w->d->qM[w->m->dof_Madr[a->vadr[k]]];
        double kpk = fmin(kp, 0.5 * inertia / (dt * dt)), kdk = fmin(kd, 0.5 * inertia / dt);
        /* qfrc_bias is from the last mj_step's forward pass: good enough
         * for gravity compensation (as in robot_mujoco). */
        apply(w, a, k, kpk * e - kdk * w->d->qvel[a->vadr[k]] + w->d->qfrc_bias[a->vadr[k]]);
    }
}

static void write_state(const world_state *w, onk_ctx *ctx)
{
    for (int i = 0; i < N_ARMS; i++) {
        const arm_state *a = &w->arm[i];
        double *q = ARM_PORTS[i].q(ctx);
        double *qd = ARM_PORTS[i].qd(ctx);
        for (uint32_t k = 0; k < a->n; k++) {
            q[k] = w->d->qpos[a->qadr[k]];
            qd[k] = w->d->qvel[a->vadr[k]];
        }
    }
}

/* Find arm i's joints and their actuators. */
static int map_arm(onk_ctx *ctx, world_state *w, int i, const char *file)
{
    const mjModel *m = w->m;
    arm_state *a = &w->arm[i];
    const char *prefix = onk_mod_str(ctx, ARM_PORTS[i].m_prefix);
    const char *other = onk_mod_str(ctx, ARM_PORTS[1 - i].m_prefix);
    if (!prefix[0])
        return onk_fail(ctx, "modifier %s_prefix is empty", ARM_PORTS[i].name);
    uint32_t n = 0;
    for (int j = 0; j < m->njnt; j++) {
        if (!is_arm_joint(m, j, prefix)) continue;
        if (other[0] && is_arm_joint(m, j, other))
            return onk_fail(ctx, "%s: joint %s matches both arm prefixes ('%s', '%s')", file,
                            mj_id2name(m, mjOBJ_JOINT, j), prefix, other);
        n++;
    }
    if (n == 0)
        return onk_fail(ctx, "%s: no hinge or slide joint named '%s...' (the %s arm)", file, prefix, ARM_PORTS[i].name);
    /* during Init the port lengths are the variables' capacities */
    const int ports[] = { ARM_PORTS[i].p_qmin, ARM_PORTS[i].p_qmax, ARM_PORTS[i].p_q, ARM_PORTS[i].p_qd,
                          ARM_PORTS[i].p_tau };
    for (size_t k = 0; k < sizeof ports / sizeof ports[0]; k++)
        if (n > ctx->port_len[ports[k]])
            return onk_fail(ctx, "the %s arm has %u joints, but its variables hold at most %u (%s)",
                            ARM_PORTS[i].name, n, ctx->port_len[ports[k]], file);
    a->n = n;
    a->jnt = calloc(n, sizeof *a->jnt);
    a->qadr = calloc(n, sizeof *a->qadr);
    a->vadr = calloc(n, sizeof *a->vadr);
    a->act = calloc(n, sizeof *a->act);
    a->scale = calloc(n, sizeof *a->scale);
    a->q_hold = calloc(n, sizeof *a->q_hold);
    if (!a->jnt || !a->qadr || !a->vadr || !a->act || !a->scale || !a->q_hold)
        return onk_fail(ctx, "out of memory");
    uint32_t k = 0;
    for (int j = 0; j < m->njnt; j++) {
        if (!is_arm_joint(m, j, prefix)) continue;
        a->jnt[k] = j;
        a->qadr[k] = m->jnt_qposadr[j];
        a->vadr[k] = m->jnt_dofadr[j];
        a->act[k] = -1;
        a->scale[k] = 1;
        for (int u = 0; u < m->nu; u++) {
            if ((m->actuator_trntype[u] != mjTRN_JOINT && m->actuator_trntype[u] != mjTRN_JOINTINPARENT) ||
                m->actuator_trnid[2 * u] != j)
                continue;
            const char *jn = mj_id2name(m, mjOBJ_JOINT, j);
            if (a->act[k] >= 0)
                return onk_fail(ctx, "%s: actuators %d and %d drive the same joint %s", file, a->act[k], u, jn);
            if (m->actuator_dyntype[u] != mjDYN_NONE || m->actuator_gaintype[u] != mjGAIN_FIXED ||
                m->actuator_biastype[u] != mjBIAS_NONE)
                return onk_fail(ctx, "%s: the actuator of joint %s is not a plain force actuator (use <motor>)", file,
                                jn);
            double scale = m->actuator_gear[6 * u] * m->actuator_gainprm[mjNGAIN * u];
            if (!(fabs(scale) > 0) || !isfinite(scale))
                return onk_fail(ctx, "%s: the actuator of joint %s has zero gear or gain", file, jn);
            a->act[k] = u;
            a->scale[k] = scale;
        }
        k++;
    }
    /* out-consts */
    ARM_PORTS[i].ndof(ctx)[0] = (int32_t)n;
    double *q_min = ARM_PORTS[i].q_min(ctx);
    double *q_max = ARM_PORTS[i].q_max(ctx);
    for (k = 0; k < n; k++) {
        int j = a->jnt[k];
        q_min[k] = m->jnt_limited[j] ? m->jnt_range[2 * j] : -WORLD_MUJOCO_UNLIMITED;
        q_max[k] = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : WORLD_MUJOCO_UNLIMITED;
    }
    /* the joints' names without the arm's prefix, for the run log's
     * columns: q_left[shoulder] */
    const char **names = calloc(n, sizeof *names);
    if (!names) return onk_fail(ctx, "out of memory");
    for (k = 0; k < n; k++) {
        const char *jn = mj_id2name(m, mjOBJ_JOINT, a->jnt[k]);
        names[k] = jn && jn[strlen(prefix)] ? jn + strlen(prefix) : jn;
    }
    int named = onk_name_elements(ctx, (uint32_t)ARM_PORTS[i].p_ndof, names, n);
    free(names);
    return named;
}

int world_mujoco_init(onk_ctx *ctx)
{
    const char *file = onk_mod_str(ctx, world_mujoco_MOD_model);
    if (!file[0])
        return onk_fail(ctx, "modifier 'model' is empty: give the world's MJCF file");
    onika_mj_messages(ctx); /* MuJoCo's warnings and errors to stderr, with this task's name */
    world_state *w = calloc(1, sizeof *w);
    if (!w) return onk_fail(ctx, "out of memory");
    ctx->state = w; /* from here on Kill frees whatever was allocated */

    w->m = onk_mj_load(ctx, file);
    if (!w->m) return ONK_ERR;
    double ts = w->m->opt.timestep, nr = floor(ctx->dt_s / ts + 0.5);
    if (!(ts > 0) || nr < 1 || fabs(nr * ts - ctx->dt_s) > WORLD_MUJOCO_DT_TOL * ctx->dt_s)
        return onk_fail(ctx, "task period %.9g s is not an integer multiple of the model's timestep %.9g s (%s)",
                        ctx->dt_s, ts, file);
    w->substeps = (int)nr;
    for (int i = 0; i < N_ARMS; i++)
        if (map_arm(ctx, w, i, file) != ONK_OK)
            return ONK_ERR;
    w->d = mj_makeData(w->m);
    if (!w->d) return onk_fail(ctx, "%s: mj_makeData failed", file);
    mj_forward(w->m, w->d); /* qpos = qpos0; qfrc_bias for the first hold */
    write_state(w, ctx);    /* q_left, q_right are out-both: copied out after Init */
    return onika_render_start(ctx, w->m, &w->render); /* --render: the render thread */
}

int world_mujoco_on(onk_ctx *ctx)
{
    world_state *w = ctx->state;
    for (int i = 0; i < N_ARMS; i++)
        w->arm[i].holding = 0; /* a new hold captures a fresh pose */
    return ONK_OK;
}

static int cycle(onk_ctx *ctx, world_state *w);

/* A period of the world, then (with --render) its pose offered for a frame. */
int world_mujoco_cycle(onk_ctx *ctx)
{
    world_state *w = ctx->state;
    int rc = cycle(ctx, w);
    onika_render_offer(w->render, ctx, w->d);
    return rc;
}

static int cycle(onk_ctx *ctx, world_state *w)
{
    double kp = onk_mod(ctx, world_mujoco_MOD_hold_kp, 0), kd = onk_mod(ctx, world_mujoco_MOD_hold_kd, 0);
    int reconf = onk_reconfiguring(ctx);
    int bad_arm = -1;
    uint32_t bad_k = 0;
    double bad_v = 0;
    int hold[N_ARMS];
    for (int i = 0; i < N_ARMS; i++) {
        arm_state *a = &w->arm[i];
        const double *tau = ARM_PORTS[i].tau(ctx);
        hold[i] = reconf;
        for (uint32_t k = 0; !hold[i] && k < a->n; k++)
            if (!isfinite(tau[k])) {
                hold[i] = 1;
                if (bad_arm < 0) { bad_arm = i; bad_k = k; bad_v = tau[k]; }
            }
        if (hold[i]) {
            start_hold(w, a);
        } else {
            a->holding = 0;
            for (uint32_t k = 0; k < a->n; k++)
                apply(w, a, k, tau[k]); /* held constant over the sub-steps */
        }
    }
    onika_mj_task = ctx->task ? ctx->task->name : NULL;
    for (int s = 0; s < w->substeps; s++) {
        for (int i = 0; i < N_ARMS; i++)
            if (hold[i]) hold_forces(w, &w->arm[i], kp, kd);
        mj_step(w->m, w->d);
    }
    write_state(w, ctx);
    /* what MuJoCo does silently: a reset after a bad state, a joint far beyond its limits */
    if (onika_mj_check_resets(ctx, &w->watch, w->d) != ONK_OK) return ONK_ERR;
    for (int i = 0; i < N_ARMS; i++) {
        const arm_state *a = &w->arm[i];
        const double *q = ARM_PORTS[i].q(ctx);
        const double *lo = ARM_PORTS[i].q_min(ctx), *hi = ARM_PORTS[i].q_max(ctx);
        for (uint32_t k = 0; k < a->n; k++)
            if (onika_mj_check_limit(ctx, mj_id2name(w->m, mjOBJ_JOINT, a->jnt[k]), k, q[k], lo[k], hi[k],
                                     WORLD_MUJOCO_UNLIMITED) != ONK_OK)
                return ONK_ERR;
    }
    if (bad_arm >= 0) {
        const char *jn = mj_id2name(w->m, mjOBJ_JOINT, w->arm[bad_arm].jnt[bad_k]);
        return onk_fail(ctx, "tau_%s[%u] (joint %s) is not finite (%g): arm held", ARM_PORTS[bad_arm].name, bad_k,
                        jn ? jn : "?", bad_v);
    }
    return ONK_OK;
}

int world_mujoco_off(onk_ctx *ctx)
{
    (void)ctx; /* q and qd already hold the last measurement */
    return ONK_OK;
}

int world_mujoco_kill(onk_ctx *ctx)
{
    world_state *w = ctx->state;
    if (!w) return ONK_OK;
    onika_render_stop(w->render); /* the last frame drawn: the model is still there */
    if (w->d) mj_deleteData(w->d);
    if (w->m) mj_deleteModel(w->m);
    for (int i = 0; i < N_ARMS; i++) {
        arm_state *a = &w->arm[i];
        free(a->jnt);
        free(a->qadr);
        free(a->vadr);
        free(a->act);
        free(a->scale);
        free(a->q_hold);
    }
    free(w);
    ctx->state = NULL;
    return ONK_OK;
}

/* A bad torque is the controller's fault: the job's on_error policy decides. */
int world_mujoco_error(onk_ctx *ctx)
{
    (void)ctx;
    return ONK_ERR;
}

int world_mujoco_clear(onk_ctx *ctx)
{
    world_state *w = ctx->state;
    for (int i = 0; i < N_ARMS; i++)
        w->arm[i].holding = 0;
    return ONK_OK;
}
