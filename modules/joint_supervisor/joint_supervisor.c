/*
 * joint_supervisor.c - a bad run becomes an error (module joint_supervisor).
 *
 * Init   checks NDOF against the ports' lengths and allocates the window:
 *        two rings of `window` cycles, a bit per joint (NDOF <= 32) for
 *        "torque at its limit" and for "torque changed sign", with a count
 *        per joint of the bits set, so each Cycle costs O(NDOF).
 * On     empties the rings and starts the grace time.
 * Cycle  after `grace` seconds of the job, in this order (the first that
 *        holds is the error, naming the joint and the symptom):
 *        - a velocity that is not finite, or |qd| > qd_max;
 *        - a joint within limit_margin of a limit, or beyond it;
 *        - a torque whose sign flipped (both sides above 5% of its limit)
 *          on more than chatter_share of the last `window` cycles (first:
 *          a torque flipping between its limits is chatter, though it is
 *          saturated too);
 *        - a torque at its limit (|tau| >= 0.99 tau_limit; tau_limit 0:
 *          the joint's URDF effort from kin) on more than
 *          sat_share of the last `window` cycles;
 *        - |q_ref - q| > err_max (last: chatter and saturation are the
 *          causes that a large error has, and the message names those).
 *        The share checks wait for a full window.
 * Error  does not recover: the job fails, or follows its on_error.
 * Clear  accepts (the operator judged it), and On starts afresh.
 */
#include "joint_supervisor.ports.h"

#include "../common/onika_kin.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define SUP_MAX_JOINTS 32

typedef struct {
    uint32_t window;
    uint32_t *sat, *flip;          /* rings of masks, a bit per joint */
    uint32_t head, filled;
    uint32_t sat_count[SUP_MAX_JOINTS], flip_count[SUP_MAX_JOINTS];
    double last_tau[SUP_MAX_JOINTS];
    double started;                /* time of On */
    double effort[SUP_MAX_JOINTS]; /* URDF effort limits from kin (0: none) */
    char name[80];                 /* "joint 2 (elbow)", for a message */
} sup_state;

static void sup_reset(sup_state *s, double now)
{
    for (uint32_t k = 0; k < s->window; k++) s->sat[k] = s->flip[k] = 0;
    for (uint32_t j = 0; j < SUP_MAX_JOINTS; j++) s->sat_count[j] = s->flip_count[j] = 0, s->last_tau[j] = 0;
    s->head = s->filled = 0;
    s->started = now;
}

int joint_supervisor_init(onk_ctx *ctx)
{
    uint32_t n = joint_supervisor_q_len(ctx);
    if ((uint32_t)joint_supervisor_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q has %u elements", joint_supervisor_NDOF(ctx)[0], n);
    if (n > SUP_MAX_JOINTS) return onk_fail(ctx, "%u joints: the supervisor watches at most %d", n, SUP_MAX_JOINTS);
    sup_state *s = calloc(1, sizeof *s);
    if (!s) return onk_fail(ctx, "out of memory");
    s->window = (uint32_t)onk_mod(ctx, joint_supervisor_MOD_window, 0);
    /* the effort limits, when the robot interface gives a kinematic table */
    const double *kin = joint_supervisor_kin(ctx);
    uint32_t klen = joint_supervisor_kin_len(ctx);
    int kn = klen >= ONK_KIN_HEAD && kin[0] == ONK_KIN_VERSION ? (int)kin[1] : 0;
    if (kn == (int)n && klen == (uint32_t)ONK_KIN_SIZE(kn))
        for (uint32_t j = 0; j < n; j++) s->effort[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT];
    s->sat = calloc(s->window, sizeof *s->sat);
    s->flip = calloc(s->window, sizeof *s->flip);
    ctx->state = s;
    if (!s->sat || !s->flip) return onk_fail(ctx, "out of memory");
    return ONK_OK;
}

int joint_supervisor_on(onk_ctx *ctx)
{
    sup_reset(ctx->state, ctx->time_s);
    return ONK_OK;
}

/* The element j of a per-joint modifier (one value: every joint). */
static double per_joint(const onk_ctx *ctx, uint32_t mod, uint32_t j)
{
    return onk_mod(ctx, mod, ctx->mod_len[mod] > 1 ? j : 0);
}

/* "joint 2 (elbow)": joint j, with the name its robot interface gave it
 * (the run log's column name), looked up when a message needs it. */
static const char *jname(onk_ctx *ctx, uint32_t j)
{
    sup_state *s = ctx->state;
    const char *nm = ctx->rt ? onk_rt_elem_name(ctx->rt, ctx->task->ports[joint_supervisor_PORT_q].var, j) : NULL;
    if (nm && nm[0])
        snprintf(s->name, sizeof s->name, "joint %u (%s)", j, nm);
    else
        snprintf(s->name, sizeof s->name, "joint %u", j);
    return s->name;
}

/* Joint j's torque limit: tau_limit, or where it is 0 the URDF's effort. */
static double tau_limit(const onk_ctx *ctx, const sup_state *s, uint32_t j)
{
    double lim = per_joint(ctx, joint_supervisor_MOD_tau_limit, j);
    return lim > 0 ? lim : s->effort[j];
}

int joint_supervisor_cycle(onk_ctx *ctx)
{
    sup_state *s = ctx->state;
    uint32_t n = joint_supervisor_q_len(ctx);
    const double *q = joint_supervisor_q(ctx), *qd = joint_supervisor_qd(ctx);
    const double *q_ref = joint_supervisor_q_ref(ctx), *tau = joint_supervisor_tau(ctx);
    const double *q_min = joint_supervisor_q_min(ctx), *q_max = joint_supervisor_q_max(ctx);
    /* the window's bookkeeping runs from On, the checks after the grace time */
    uint32_t sat = 0, flip = 0;
    for (uint32_t j = 0; j < n; j++) {
        double lim = tau_limit(ctx, s, j);
        if (lim > 0 && fabs(tau[j]) >= 0.99 * lim) sat |= 1u << j;
        if (lim > 0 && tau[j] * s->last_tau[j] < 0 && fabs(tau[j]) > 0.05 * lim && fabs(s->last_tau[j]) > 0.05 * lim)
            flip |= 1u << j;
        s->last_tau[j] = tau[j];
    }
    uint32_t old_sat = s->filled == s->window ? s->sat[s->head] : 0;
    uint32_t old_flip = s->filled == s->window ? s->flip[s->head] : 0;
    for (uint32_t j = 0; j < n; j++) {
        s->sat_count[j] += ((sat >> j) & 1u) - ((old_sat >> j) & 1u);
        s->flip_count[j] += ((flip >> j) & 1u) - ((old_flip >> j) & 1u);
    }
    s->sat[s->head] = sat;
    s->flip[s->head] = flip;
    s->head = (s->head + 1) % s->window;
    if (s->filled < s->window) s->filled++;
    double since = ctx->time_s - s->started;
    if (since < onk_mod(ctx, joint_supervisor_MOD_grace, 0)) return ONK_OK;

    double qd_max = onk_mod(ctx, joint_supervisor_MOD_qd_max, 0);
    double margin = onk_mod(ctx, joint_supervisor_MOD_limit_margin, 0);
    double err_max = onk_mod(ctx, joint_supervisor_MOD_err_max, 0);
    for (uint32_t j = 0; j < n; j++) {
        if (!isfinite(qd[j]) || fabs(qd[j]) > qd_max)
            return onk_fail(ctx, "%s: velocity %g rad/s %s (at t=%.3f s)", jname(ctx, j), qd[j],
                            isfinite(qd[j]) ? "exceeds qd_max" : "is not finite", ctx->time_s);
        if (q[j] <= q_min[j] + margin || q[j] >= q_max[j] - margin)
            return onk_fail(ctx, "%s: at %.6g rad it reaches its limit [%g, %g] (margin %g rad, at t=%.3f s)",
                            jname(ctx, j), q[j], q_min[j], q_max[j], margin, ctx->time_s);
    }
    double sat_share = onk_mod(ctx, joint_supervisor_MOD_sat_share, 0);
    double chatter_share = onk_mod(ctx, joint_supervisor_MOD_chatter_share, 0);
    for (uint32_t j = 0; s->filled == s->window && j < n; j++)
        if (s->flip_count[j] > chatter_share * s->window)
            return onk_fail(ctx, "%s: torque chatters, its sign changed on %u of the last %u cycles "
                            "(%.0f%% > %.0f%%, at t=%.3f s): the gains are too high for this joint", jname(ctx, j),
                            s->flip_count[j], s->window, 100.0 * s->flip_count[j] / s->window,
                            100 * chatter_share, ctx->time_s);
    for (uint32_t j = 0; s->filled == s->window && j < n; j++)
        if (s->sat_count[j] > sat_share * s->window)
            return onk_fail(ctx, "%s: torque at or beyond its limit %g N*m on %u of the last %u cycles (%.0f%% > %.0f%%, "
                            "at t=%.3f s)", jname(ctx, j), tau_limit(ctx, s, j), s->sat_count[j],
                            s->window, 100.0 * s->sat_count[j] / s->window, 100 * sat_share, ctx->time_s);
    for (uint32_t j = 0; j < n; j++)
        if (fabs(q_ref[j] - q[j]) > err_max)
            return onk_fail(ctx, "%s: tracking error %.4g rad exceeds err_max %g rad (at t=%.3f s)", jname(ctx, j),
                            fabs(q_ref[j] - q[j]), err_max, ctx->time_s);
    return ONK_OK;
}

int joint_supervisor_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int joint_supervisor_kill(onk_ctx *ctx)
{
    sup_state *s = ctx->state;
    if (s) {
        free(s->sat);
        free(s->flip);
        free(s);
    }
    ctx->state = NULL;
    return ONK_OK;
}

int joint_supervisor_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int joint_supervisor_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
