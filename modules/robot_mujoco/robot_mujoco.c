/*
 * robot_mujoco.c - robot interface to a MuJoCo 2.2 model (module robot_mujoco).
 *
 * Init   loads the MJCF or URDF file named by the string modifier `model`
 *        (MuJoCo 2.2's mj_loadXML reads both), finds the driven joints,
 *        writes NDOF, the joint limits q_min/q_max, the kinematic table
 *        NKIN/kin and the initial pose q and q_home (the modifier q0, each
 *        within its joint's limits; all zero: the model's qpos0), and names the
 *        elements of the NDOF vectors after the joints (run log columns).  The task
 *        period must be an integer multiple of the model's timestep: each
 *        Cycle advances the simulation by exactly one task period.
 * Cycle  applies the joint torques tau, steps the simulation, writes q, qd.
 *        With --render, the pose is offered to a render thread of the
 *        task's own (modules/common/onika_mj_render.h): never waited for.
 *
 * Two kinds of model:
 *   - a model with actuators (an MJCF file with <motor>s): one torque
 *     actuator per hinge or slide joint; NDOF = number of actuators, in
 *     actuator order; tau becomes the controls (clamped to ctrlrange).
 *     kin has no joints (n = 0: model-based modules refuse it).
 *   - a model without actuators (a URDF file: URDF has no actuators): the
 *     moving joints of its chain, from the root to the link named by the
 *     modifier tip (empty: the only chain, onika_kin_urdf.cpp), are driven,
 *     root to tip, found by name in MuJoCo's import; tau goes to
 *     qfrc_applied at each joint's dof, clamped to the URDF effort limit.
 *     The tree's other moving joints (a hand's fingers; a <mimic> is
 *     ignored) are not part of NDOF: each is held at its zero, clamped into
 *     its range (onk_kin_hold_position), by a stiff PD law with bias
 *     compensation at every sub-step, and kin counts its links as rigid
 *     parts of the chain link they hang from.  (Another model: every hinge
 *     and slide joint, in MuJoCo's order.)
 *     A file named *.urdf is also parsed by urdfdom (onk_kin_from_urdf,
 *     modules/common): that gives kin (layout in modules/common/onika_kin.h,
 *     gravity taken from the MuJoCo model) and q_min/q_max, and the joint
 *     names and limits are checked against MuJoCo's import of the same file.
 *     This module is thus the one place where a robot's numbers enter a
 *     program, all from its one URDF file.
 *
 * Locally stable hold (the task is `critical`, seed 3.5): while the runtime
 * reports a reconfiguration (onk_reconfiguring), tau is ignored (its producer
 * may not exist) and the task holds the pose it had when it first saw the
 * flag, with a joint PD law (modifiers hold_kp, hold_kd) plus compensation of
 * MuJoCo's bias forces (gravity, Coriolis: qfrc_bias), recomputed at every
 * simulation sub-step.  The captured pose is forgotten when the flag clears.
 * A non-finite tau is treated the same way for that cycle (the arm is held),
 * and the Cycle fails with a message naming the joint; Error does not
 * recover, so the job's on_error policy decides what happens next.  (The
 * runtime refuses NaN and Inf at every copy-out, so a bad tau from another
 * task never reaches this port: this check is a second line of defence.)
 * The runtime raises the same flag during hold ticks, while a task of the
 * job is suspended under policy CLEAR: the arm is then held instead of
 * acting on the stale torques of a suspended controller.
 *
 * Assumptions for models with actuators, checked in Init:
 *   - every actuator uses a joint transmission on a hinge or slide joint, and
 *     no joint has two actuators;
 *   - every actuator is a plain force actuator (no activation dynamics,
 *     fixed gain, no bias: MJCF <motor>, <general> with defaults), so the
 *     joint force is gear * gain * ctrl; tau is divided by that factor;
 *   - joints without limits get q_min = -ROBOT_MUJOCO_UNLIMITED and
 *     q_max = +ROBOT_MUJOCO_UNLIMITED.
 * MuJoCo's XML loader keeps global state and is not thread-safe: tasks of
 * this module must not be initialized concurrently (the runtime is single
 * threaded today).
 *
 * The typed port accessors and the modifier indices come from the
 * generated robot_mujoco.ports.h.
 */
#define _POSIX_C_SOURCE 200809L /* nanosleep, for the render thread (onika_mj_render.h) */
#include "robot_mujoco.ports.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "../common/onika_kin.h"
#include "../common/onika_mj_check.h"
#include "../common/onika_mj_load.h"
#include "../common/onika_mj_render.h"

/* q_min / q_max reported for a joint without limits (rad or m): "no limit"
 * for the joint_traj goal clamp, while keeping logs readable. */
#define ROBOT_MUJOCO_UNLIMITED 1e3

/* Relative tolerance for "task period is an integer multiple of timestep". */
#define ROBOT_MUJOCO_DT_TOL 1e-9

typedef struct {
    mjModel *m;
    mjData *d;
    uint32_t ndof;      /* number of driven joints                          */
    int actuated;       /* 1: tau -> actuator controls; 0: -> qfrc_applied  */
    int substeps;       /* mj_step calls per Cycle (dt_s / opt.timestep)    */
    int holding;        /* hold pose captured (reconfiguration or bad tau)  */
    /* Per driven joint j (actuator j, or the j-th hinge/slide joint), sized ndof: */
    int *jnt;           /* MuJoCo joint id                                  */
    int *qadr;          /* joint's address in qpos                          */
    int *vadr;          /* joint's address in qvel / qfrc_bias              */
    double *scale;      /* joint force per unit of ctrl (gear * gain)       */
    double *effort;     /* |tau| limit of a joint without actuator (0: none) */
    onika_mj_watch watch; /* MuJoCo's warning counters as last seen          */
    double *q_hold;     /* pose held during a reconfiguration               */
    /* Moving joints off a URDF's chain (a hand's fingers: modifier tip), held here: */
    uint32_t noff;
    int *off_qadr, *off_vadr;
    double *off_q;      /* where each is held (onk_kin_hold_position)       */
    onika_renderer *render; /* --render: frames drawn on a thread of their own */
    char names[2048];   /* a URDF: its chain's joint names, one a line      */
} robot_state;

/* Write the measured joint positions and velocities to ports q, qd. */
static void write_state(const robot_state *s, double *q, double *qd)
{
    for (uint32_t j = 0; j < s->ndof; j++) {
        q[j] = s->d->qpos[s->qadr[j]];
        qd[j] = s->d->qvel[s->vadr[j]];
    }
}

/* Apply a joint force to driven joint j: as actuator j's control, clamped
 * to its ctrlrange if it is control-limited; or, in a model without
 * actuators, as the applied force at the joint's dof, clamped to the
 * joint's effort limit. */
static void set_ctrl(const robot_state *s, uint32_t j, double force)
{
    if (!s->actuated) {
        double lim = s->effort[j];
        if (lim > 0) force = force < -lim ? -lim : force > lim ? lim : force;
        s->d->qfrc_applied[s->vadr[j]] = force;
        return;
    }
    double u = force / s->scale[j];
    if (s->m->actuator_ctrllimited[j]) {
        double lo = s->m->actuator_ctrlrange[2 * j], hi = s->m->actuator_ctrlrange[2 * j + 1];
        u = u < lo ? lo : u > hi ? hi : u;
    }
    s->d->ctrl[j] = u;
}

/* Before a simulation sub-step: the joints off the chain held at their
 * place, by a stiff PD law (the gains a fraction of what an explicit step
 * keeps stable for the joint's inertia) plus compensation of the bias forces
 * (gravity, Coriolis), at the joint's dof (not clamped: a finger needs little). */
static void hold_off_chain(const robot_state *s)
{
    double dt = s->m->opt.timestep;
    for (uint32_t k = 0; k < s->noff; k++) {
        int v = s->off_vadr[k];
        double inertia = s->d->qM[s->m->dof_Madr[v]];
        double e = s->off_q[k] - s->d->qpos[s->off_qadr[k]];
        double f = 0.2 * inertia / (dt * dt) * e - 0.5 * inertia / dt * s->d->qvel[v] + s->d->qfrc_bias[v];
        s->d->qfrc_applied[v] = f;
    }
}

/* One task period of the locally stable hold: PD around q_hold plus bias
 * compensation, recomputed before every simulation sub-step. */
static void hold_period(onk_ctx *ctx, robot_state *s)
{
    double kp = onk_mod(ctx, robot_mujoco_MOD_hold_kp, 0);
    double kd = onk_mod(ctx, robot_mujoco_MOD_hold_kd, 0);
    double dt = s->m->opt.timestep;
    for (int k = 0; k < s->substeps; k++) {
        for (uint32_t j = 0; j < s->ndof; j++) {
            double e = s->q_hold[j] - s->d->qpos[s->qadr[j]];
            double v = s->d->qvel[s->vadr[j]];
            /* An explicit PD at the simulation timestep is stable only while
             * kd*dt/I and kp*dt^2/I stay well below 2 and 4, for the joint's
             * inertia I (the mass matrix diagonal, armature included). A URDF
             * has no rotor inertia, so I can be tiny: cap the gains per joint. */
            double inertia = s->d->qM[s->m->dof_Madr[s->vadr[j]]];
            double kpj = fmin(kp, 0.5 * inertia / (dt * dt));
            double kdj = fmin(kd, 0.5 * inertia / dt);
            /* qfrc_bias is from the last mj_forward (state of the previous
             * sub-step): good enough for gravity compensation. */
            set_ctrl(s, j, kpj * e - kdj * v + s->d->qfrc_bias[s->vadr[j]]);
        }
        hold_off_chain(s);
        mj_step(s->m, s->d);
    }
}

/* Capture the hold pose the first time a hold is needed. */
static void start_hold(robot_state *s)
{
    if (s->holding) return;
    for (uint32_t j = 0; j < s->ndof; j++)
        s->q_hold[j] = s->d->qpos[s->qadr[j]];
    s->holding = 1;
}


/* Check the model's actuators and fill the per-joint tables.  Returns
 * ONK_OK or onk_fail(). */
static int map_actuators(onk_ctx *ctx, robot_state *s, const char *file)
{
    const mjModel *m = s->m;
    for (uint32_t j = 0; j < s->ndof; j++) {
        int trn = m->actuator_trntype[j];
        int jnt = m->actuator_trnid[2 * j];
        if ((trn != mjTRN_JOINT && trn != mjTRN_JOINTINPARENT) || jnt < 0 || jnt >= m->njnt)
            return onk_fail(ctx, "%s: actuator %u does not drive a joint", file, j);
        if (m->jnt_type[jnt] != mjJNT_HINGE && m->jnt_type[jnt] != mjJNT_SLIDE)
            return onk_fail(ctx, "%s: actuator %u drives joint %d, which is not a hinge or slide joint",
                            file, j, jnt);
        for (uint32_t i = 0; i < j; i++)
            if (m->actuator_trnid[2 * i] == jnt)
                return onk_fail(ctx, "%s: actuators %u and %u drive the same joint %d", file, i, j, jnt);
        if (m->actuator_dyntype[j] != mjDYN_NONE || m->actuator_gaintype[j] != mjGAIN_FIXED ||
            m->actuator_biastype[j] != mjBIAS_NONE)
            return onk_fail(ctx, "%s: actuator %u is not a plain torque/force actuator (use <motor>)", file, j);
        double scale = m->actuator_gear[6 * j] * m->actuator_gainprm[mjNGAIN * j];
        if (!(fabs(scale) > 0) || !isfinite(scale))
            return onk_fail(ctx, "%s: actuator %u has zero gear or gain", file, j);
        s->jnt[j] = jnt;
        s->qadr[j] = m->jnt_qposadr[jnt];
        s->vadr[j] = m->jnt_dofadr[jnt];
        s->scale[j] = scale;
    }
    return ONK_OK;
}

/* A model without actuators: every hinge and slide joint is driven, in
 * MuJoCo's joint order (root to tip for a URDF chain). */
static void map_joints(robot_state *s)
{
    const mjModel *m = s->m;
    uint32_t j = 0;
    for (int jnt = 0; jnt < m->njnt && j < s->ndof; jnt++) {
        if (m->jnt_type[jnt] != mjJNT_HINGE && m->jnt_type[jnt] != mjJNT_SLIDE) continue;
        s->jnt[j] = jnt;
        s->qadr[j] = m->jnt_qposadr[jnt];
        s->vadr[j] = m->jnt_dofadr[jnt];
        s->scale[j] = 1.0;
        j++;
    }
}

/* A URDF: the driven joints are the chain's, named by urdfdom (names, one a
 * line, root to tip: onk_kin_from_urdf_tip), found in MuJoCo's import by
 * name; every other hinge or slide joint is off the chain, held (held: how
 * many urdfdom found). */
static int map_urdf_joints(onk_ctx *ctx, robot_state *s, const char *file, char *names, int held)
{
    const mjModel *m = s->m;
    char *name = names;
    for (uint32_t j = 0; j < s->ndof; j++) {
        char *end = strchr(name, '\n');
        *end = 0;
        int jnt = mj_name2id(m, mjOBJ_JOINT, name);
        if (jnt < 0 || (m->jnt_type[jnt] != mjJNT_HINGE && m->jnt_type[jnt] != mjJNT_SLIDE))
            return onk_fail(ctx, "joint '%s' of the URDF's chain is not a hinge or slide joint of MuJoCo's import (%s)",
                            name, file);
        s->jnt[j] = jnt;
        s->qadr[j] = m->jnt_qposadr[jnt];
        s->vadr[j] = m->jnt_dofadr[jnt];
        s->scale[j] = 1.0;
        *end = '\n';
        name = end + 1;
    }
    uint32_t noff = 0;
    for (int jnt = 0; jnt < m->njnt; jnt++) {
        if (m->jnt_type[jnt] != mjJNT_HINGE && m->jnt_type[jnt] != mjJNT_SLIDE) continue;
        int on = 0;
        for (uint32_t j = 0; j < s->ndof && !on; j++) on = s->jnt[j] == jnt;
        if (on) continue;
        if (noff < (uint32_t)held) {
            s->off_qadr[noff] = m->jnt_qposadr[jnt];
            s->off_vadr[noff] = m->jnt_dofadr[jnt];
            int lim = m->jnt_limited[jnt];
            s->off_q[noff] = onk_kin_hold_position(m->jnt_range[2 * jnt], m->jnt_range[2 * jnt + 1], lim);
        }
        noff++;
    }
    if (noff != (uint32_t)held)
        return onk_fail(ctx, "MuJoCo finds %u moving joints off the chain, urdfdom %d (%s)", noff, held, file);
    s->noff = noff;
    return ONK_OK;
}

/* Does the file name end in ".urdf" (any case)? */
static int is_urdf(const char *file)
{
    size_t n = strlen(file);
    const char *ext = ".urdf";
    if (n < 5) return 0;
    for (size_t i = 0; i < 5; i++) {
        char c = file[n - 5 + i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != ext[i]) return 0;
    }
    return 1;
}

/* Write NKIN and kin.  A URDF file is parsed by urdfdom into kin; its
 * joints must be MuJoCo's driven joints, in the same order, with the same
 * limits, friction and damping (MuJoCo's are checked against urdfdom's), and
 * their effort limits bound the applied torques.  Gravity is the MuJoCo
 * model's.  Any other model gets a table with no joints. */
static int write_kin(onk_ctx *ctx, robot_state *s, const char *file, const double *q_min, const double *q_max)
{
    double *kin = robot_mujoco_kin(ctx);
    uint32_t cap = robot_mujoco_kin_len(ctx), len = 0;
    if (cap < ONK_KIN_SIZE(0))
        return onk_fail(ctx, "kin holds %u values, at least %d are needed", cap, ONK_KIN_SIZE(0));
    if (!is_urdf(file) || s->actuated) {
        memset(kin, 0, sizeof(double) * ONK_KIN_SIZE(0));
        kin[0] = ONK_KIN_VERSION;
        len = ONK_KIN_SIZE(0);
    } else {
        len = (uint32_t)ONK_KIN_SIZE((int)kin[1]); /* parsed in Init, names in s->names */
        char *names = s->names;
        if ((uint32_t)kin[1] != s->ndof)
            return onk_fail(ctx, "urdfdom finds %d moving joints, MuJoCo %u (%s)", (int)kin[1], s->ndof, file);
        char *name = names;
        for (uint32_t j = 0; j < s->ndof; j++) {
            char *end = strchr(name, '\n');
            *end = 0;
            const char *mj = mj_id2name(s->m, mjOBJ_JOINT, s->jnt[j]);
            const double *r = kin + ONK_KIN_JOINT(j);
            if (!mj || strcmp(mj, name) != 0)
                return onk_fail(ctx, "joint %u is '%s' for urdfdom, '%s' for MuJoCo (%s)", j, name, mj ? mj : "?",
                                file);
            if (fabs(r[ONK_KJ_LOWER] - q_min[j]) > 1e-12 || fabs(r[ONK_KJ_UPPER] - q_max[j]) > 1e-12)
                return onk_fail(ctx, "joint '%s': limits [%g, %g] for urdfdom, [%g, %g] for MuJoCo", name,
                                r[ONK_KJ_LOWER], r[ONK_KJ_UPPER], q_min[j], q_max[j]);
            int dof = s->m->jnt_dofadr[s->jnt[j]];
            if (fabs(r[ONK_KJ_FRICTION] - s->m->dof_frictionloss[dof]) > 1e-12 ||
                fabs(r[ONK_KJ_DAMPING] - s->m->dof_damping[dof]) > 1e-12)
                return onk_fail(ctx, "joint '%s': friction %g and damping %g for urdfdom, frictionloss %g and damping %g "
                                "for MuJoCo", name, r[ONK_KJ_FRICTION], r[ONK_KJ_DAMPING],
                                s->m->dof_frictionloss[dof], s->m->dof_damping[dof]);
            s->effort[j] = r[ONK_KJ_EFFORT];
            name = end + 1;
        }
    }
    for (int i = 0; i < 3; i++)
        kin[2 + i] = s->m->opt.gravity[i];
    robot_mujoco_NKIN(ctx)[0] = (int32_t)len;
    return ONK_OK;
}

int robot_mujoco_init(onk_ctx *ctx)
{
    const char *file = onk_mod_str(ctx, robot_mujoco_MOD_model);
    if (!file[0])
        return onk_fail(ctx, "modifier 'model' is empty: give the robot's URDF or MJCF file");

    robot_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    ctx->state = s; /* from here on Kill frees whatever was allocated */

    onika_mj_messages(ctx); /* MuJoCo's warnings and errors to stderr, with this task's name */
    s->m = onk_mj_load(ctx, file);
    if (!s->m) return ONK_ERR;

    /* NDOF = number of actuators; or, a URDF (no actuators), the moving
     * joints of its chain from the root to the tip (urdfdom); or the hinge
     * and slide joints of any other model; every NDOF-sized port must hold
     * them (during Init their port_len is the variable's capacity). */
    const char *tip = onk_mod_str(ctx, robot_mujoco_MOD_tip);
    s->actuated = s->m->nu > 0;
    int urdf = is_urdf(file) && !s->actuated, held = 0;
    if (tip[0] && !urdf)
        return onk_fail(ctx, "modifier tip ('%s') names a link of a URDF's tree, but %s is %s", tip, file,
                        s->actuated ? "a model with actuators" : "not a *.urdf file");
    if (s->actuated) {
        s->ndof = (uint32_t)s->m->nu;
    } else if (urdf) {
        double *kin = robot_mujoco_kin(ctx);
        uint32_t cap = robot_mujoco_kin_len(ctx), len = 0;
        char err[ONK_ERRMSG_MAX];
        if (cap < ONK_KIN_SIZE(0))
            return onk_fail(ctx, "kin holds %u values, at least %d are needed", cap, ONK_KIN_SIZE(0));
        if (onk_kin_from_urdf_tip(file, tip, kin, cap, &len, s->names, sizeof s->names, &held, err, sizeof err) != 0)
            return onk_fail(ctx, "%s", err);
        s->ndof = (uint32_t)kin[1];
    } else {
        for (int jnt = 0; jnt < s->m->njnt; jnt++)
            s->ndof += s->m->jnt_type[jnt] == mjJNT_HINGE || s->m->jnt_type[jnt] == mjJNT_SLIDE;
        if (s->ndof < 1)
            return onk_fail(ctx, "%s: the model has neither actuators nor hinge or slide joints", file);
    }
    static const int sized[] = { robot_mujoco_PORT_q_min, robot_mujoco_PORT_q_max, robot_mujoco_PORT_q_home,
                                 robot_mujoco_PORT_q, robot_mujoco_PORT_qd, robot_mujoco_PORT_tau };
    for (size_t i = 0; i < sizeof sized / sizeof sized[0]; i++)
        if (s->ndof > ctx->port_len[sized[i]])
            return onk_fail(ctx, "the model has %u driven joints, but the joint variables hold at most %u (%s)",
                            s->ndof, ctx->port_len[sized[i]], file);

    /* Whole simulation steps per task period (numbers first in the message:
     * it is truncated to ONK_ERRMSG_MAX bytes). */
    double ts = s->m->opt.timestep, n = ctx->dt_s / ts;
    double nr = floor(n + 0.5);
    if (!(ts > 0) || nr < 1 || fabs(nr * ts - ctx->dt_s) > ROBOT_MUJOCO_DT_TOL * ctx->dt_s)
        return onk_fail(ctx, "task period %.9g s is not an integer multiple of the model's timestep %.9g s (%s)",
                        ctx->dt_s, ts, file);
    s->substeps = (int)nr;

    s->jnt = calloc(s->ndof, sizeof *s->jnt);
    s->qadr = calloc(s->ndof, sizeof *s->qadr);
    s->vadr = calloc(s->ndof, sizeof *s->vadr);
    s->scale = calloc(s->ndof, sizeof *s->scale);
    s->effort = calloc(s->ndof, sizeof *s->effort);
    s->q_hold = calloc(s->ndof, sizeof *s->q_hold);
    size_t nj = (size_t)s->m->njnt + 1;
    s->off_qadr = calloc(nj, sizeof *s->off_qadr);
    s->off_vadr = calloc(nj, sizeof *s->off_vadr);
    s->off_q = calloc(nj, sizeof *s->off_q);
    if (!s->jnt || !s->qadr || !s->vadr || !s->scale || !s->effort || !s->q_hold || !s->off_qadr || !s->off_vadr ||
        !s->off_q)
        return onk_fail(ctx, "out of memory");
    if (s->actuated) {
        if (map_actuators(ctx, s, file) != ONK_OK)
            return ONK_ERR;
    } else if (urdf) {
        if (map_urdf_joints(ctx, s, file, s->names, held) != ONK_OK)
            return ONK_ERR;
    } else {
        map_joints(s);
    }

    s->d = mj_makeData(s->m);
    if (!s->d) return onk_fail(ctx, "%s: mj_makeData failed", file);

    /* Out-consts and the initial pose (q is out-both: copied out after Init). */
    robot_mujoco_NDOF(ctx)[0] = (int32_t)s->ndof;
    double *q_min = robot_mujoco_q_min(ctx);
    double *q_max = robot_mujoco_q_max(ctx);
    for (uint32_t j = 0; j < s->ndof; j++) {
        int jnt = s->jnt[j];
        if (s->m->jnt_limited[jnt]) {
            q_min[j] = s->m->jnt_range[2 * jnt];
            q_max[j] = s->m->jnt_range[2 * jnt + 1];
        } else {
            q_min[j] = -ROBOT_MUJOCO_UNLIMITED;
            q_max[j] = ROBOT_MUJOCO_UNLIMITED;
        }
    }
    if (write_kin(ctx, s, file, q_min, q_max) != ONK_OK)
        return ONK_ERR;
    for (uint32_t k = 0; k < s->noff; k++) s->d->qpos[s->off_qadr[k]] = s->off_q[k];
    /* q0: the start pose (all zero: the model's own, qpos0) */
    uint32_t nq0 = ctx->mod_len[robot_mujoco_MOD_q0]; /* during Init: the values given, or its capacity */
    if (nq0 > 1 && nq0 < s->ndof)
        return onk_fail(ctx, "q0 has %u values, but the model has NDOF=%u joints (%s)", nq0, s->ndof, file);
    int given = 0;
    for (uint32_t j = 0; j < s->ndof; j++) given |= onk_mod(ctx, robot_mujoco_MOD_q0, nq0 == 1 ? 0 : j) != 0.0;
    for (uint32_t j = 0; given && j < s->ndof; j++) {
        double v = onk_mod(ctx, robot_mujoco_MOD_q0, nq0 == 1 ? 0 : j); /* one value: for every joint */
        if (s->m->jnt_limited[s->jnt[j]] && (v < q_min[j] || v > q_max[j]))
            return onk_fail(ctx, "q0[%u] (joint %s) is %g, outside its limits [%g, %g] (%s)", j,
                            mj_id2name(s->m, mjOBJ_JOINT, s->jnt[j]), v, q_min[j], q_max[j], file);
        s->d->qpos[s->qadr[j]] = v;
    }
    double *q_home = robot_mujoco_q_home(ctx); /* the start pose, where a home job returns */
    for (uint32_t j = 0; j < s->ndof; j++) q_home[j] = s->d->qpos[s->qadr[j]];
    mj_forward(s->m, s->d); /* the start pose's derived quantities (qfrc_bias) */
    /* the joints' names, for the run log's columns: q[shoulder_pan] */
    const char **names = calloc(s->ndof, sizeof *names);
    if (!names) return onk_fail(ctx, "out of memory");
    for (uint32_t j = 0; j < s->ndof; j++) names[j] = mj_id2name(s->m, mjOBJ_JOINT, s->jnt[j]);
    int named = onk_name_elements(ctx, robot_mujoco_PORT_NDOF, names, s->ndof);
    free(names);
    if (named != ONK_OK) return ONK_ERR;
    write_state(s, robot_mujoco_q(ctx), robot_mujoco_qd(ctx));
    /* --render: the render thread, its context made before the first Cycle */
    return onika_render_start(ctx, s->m, &s->render);
}

int robot_mujoco_on(onk_ctx *ctx)
{
    robot_state *s = ctx->state;
    s->holding = 0; /* a new hold captures a fresh pose */
    return ONK_OK;
}

static int cycle(onk_ctx *ctx, robot_state *s);

/* A period of the robot, then (with --render) its pose offered for a frame. */
int robot_mujoco_cycle(onk_ctx *ctx)
{
    robot_state *s = ctx->state;
    int rc = cycle(ctx, s);
    onika_render_offer(s->render, ctx, s->d);
    return rc;
}

static int cycle(onk_ctx *ctx, robot_state *s)
{
    const double *tau = robot_mujoco_tau(ctx);
    double *q = robot_mujoco_q(ctx);
    double *qd = robot_mujoco_qd(ctx);

    /* Reconfiguration in progress: ignore tau, hold still. */
    if (onk_reconfiguring(ctx)) {
        start_hold(s);
        hold_period(ctx, s);
        write_state(s, q, qd);
        return ONK_OK;
    }

    /* A non-finite torque: hold still for this cycle and report it. */
    for (uint32_t j = 0; j < s->ndof; j++) {
        if (!isfinite(tau[j])) {
            const char *name = mj_id2name(s->m, mjOBJ_JOINT, s->jnt[j]);
            start_hold(s);
            hold_period(ctx, s);
            write_state(s, q, qd);
            return onk_fail(ctx, "tau[%u] (joint %s) is not finite (%g): arm held", j, name ? name : "?",
                            tau[j]);
        }
    }
    s->holding = 0;

    /* Normal cycle: tau is held constant over the sub-steps. */
    for (uint32_t j = 0; j < s->ndof; j++)
        set_ctrl(s, j, tau[j]);
    onika_mj_task = ctx->task ? ctx->task->name : NULL;
    for (int k = 0; k < s->substeps; k++) {
        hold_off_chain(s);
        mj_step(s->m, s->d);
    }
    write_state(s, q, qd);
    /* what MuJoCo does silently: a reset after a bad state, a joint far beyond its limits */
    if (onika_mj_check_resets(ctx, &s->watch, s->d) != ONK_OK) return ONK_ERR;
    const double *q_min = robot_mujoco_q_min(ctx);
    const double *q_max = robot_mujoco_q_max(ctx);
    for (uint32_t j = 0; j < s->ndof; j++)
        if (onika_mj_check_limit(ctx, mj_id2name(s->m, mjOBJ_JOINT, s->jnt[j]), j, q[j], q_min[j], q_max[j],
                                 ROBOT_MUJOCO_UNLIMITED) != ONK_OK)
            return ONK_ERR;
    return ONK_OK;
}

int robot_mujoco_off(onk_ctx *ctx)
{
    (void)ctx; /* q and qd already hold the last measurement */
    return ONK_OK;
}

int robot_mujoco_kill(onk_ctx *ctx)
{
    robot_state *s = ctx->state;
    if (!s) return ONK_OK;
    onika_render_stop(s->render); /* the last frame drawn: the model is still there */
    if (s->d) mj_deleteData(s->d);
    if (s->m) mj_deleteModel(s->m);
    free(s->jnt);
    free(s->qadr);
    free(s->effort);
    free(s->vadr);
    free(s->scale);
    free(s->q_hold);
    free(s->off_qadr);
    free(s->off_vadr);
    free(s->off_q);
    free(s);
    ctx->state = NULL;
    return ONK_OK;
}

/* A bad torque command is the controller's fault: not recovered here, the
 * job's on_error policy decides (the arm was held for the failing cycle). */
int robot_mujoco_error(onk_ctx *ctx)
{
    (void)ctx;
    return ONK_ERR;
}

/* Nothing in the simulation needs repair: the next Cycle checks tau again. */
int robot_mujoco_clear(onk_ctx *ctx)
{
    robot_state *s = ctx->state;
    s->holding = 0;
    return ONK_OK;
}
