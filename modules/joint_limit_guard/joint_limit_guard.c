/*
 * joint_limit_guard.c - keep joint references inside the joint limits
 * (module joint_limit_guard).
 *
 * Init   reads each joint's type from kin (all revolute when kin has no
 *        joints: an MJCF model).
 * Cycle  for each joint, with lo = q_min + m and hi = q_max - m, m the
 *        type's margin (`margin` rad, `margin_prismatic` m; the midpoint if
 *        the range is narrower than two margins):
 *        q_ref = clamp(q_cmd, lo, hi); where clamped, a velocity that
 *        points further out is zeroed (qd_ref = 0), else qd_ref = qd_cmd.
 *        limit_active = some joint clamped.  No state.
 */
#include "joint_limit_guard.ports.h"

#include "../common/onika_kin.h"

#include <stdlib.h>

int joint_limit_guard_init(onk_ctx *ctx)
{
    uint32_t n = joint_limit_guard_q_ref_len(ctx);
    if ((uint32_t)joint_limit_guard_NDOF(ctx)[0] != n)
        return onk_fail(ctx, "NDOF=%d but q_ref has %u elements",
                        joint_limit_guard_NDOF(ctx)[0], n);
    uint8_t *prismatic = calloc(n ? n : 1, 1);
    if (!prismatic) return onk_fail(ctx, "out of memory");
    ctx->state = prismatic;
    const double *kin = joint_limit_guard_kin(ctx);
    uint32_t len = joint_limit_guard_kin_len(ctx);
    if (len >= ONK_KIN_HEAD && (uint32_t)kin[1] == n && len >= (uint32_t)ONK_KIN_SIZE(n))
        for (uint32_t j = 0; j < n; j++)
            prismatic[j] = kin[ONK_KIN_JOINT(j) + ONK_KJ_TYPE] == ONK_KIN_PRISMATIC;
    return ONK_OK;
}

int joint_limit_guard_on(onk_ctx *ctx) { (void)ctx; return ONK_OK; }

int joint_limit_guard_cycle(onk_ctx *ctx)
{
    const double *q_min = joint_limit_guard_q_min(ctx);
    const double *q_max = joint_limit_guard_q_max(ctx);
    const double *q_cmd = joint_limit_guard_q_cmd(ctx);
    const double *qd_cmd = joint_limit_guard_qd_cmd(ctx);
    double *q_ref = joint_limit_guard_q_ref(ctx);
    double *qd_ref = joint_limit_guard_qd_ref(ctx);
    const uint8_t *prismatic = ctx->state;
    double margin = onk_mod(ctx, joint_limit_guard_MOD_margin, 0);
    double margin_p = onk_mod(ctx, joint_limit_guard_MOD_margin_prismatic, 0);
    uint8_t active = 0;
    for (uint32_t j = 0; j < joint_limit_guard_q_ref_len(ctx); j++) {
        double m = prismatic[j] ? margin_p : margin;
        double lo = q_min[j] + m, hi = q_max[j] - m;
        if (lo > hi) lo = hi = 0.5 * (q_min[j] + q_max[j]);
        q_ref[j] = q_cmd[j];
        qd_ref[j] = qd_cmd[j];
        if (q_cmd[j] < lo) {
            q_ref[j] = lo;
            if (qd_cmd[j] < 0) qd_ref[j] = 0;
            active = 1;
        } else if (q_cmd[j] > hi) {
            q_ref[j] = hi;
            if (qd_cmd[j] > 0) qd_ref[j] = 0;
            active = 1;
        }
    }
    joint_limit_guard_limit_active(ctx)[0] = active;
    return ONK_OK;
}

int joint_limit_guard_off(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
int joint_limit_guard_kill(onk_ctx *ctx)
{
    free(ctx->state);
    ctx->state = NULL;
    return ONK_OK;
}
int joint_limit_guard_error(onk_ctx *ctx) { (void)ctx; return ONK_ERR; }
int joint_limit_guard_clear(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
