/*
 * onika_mj_check.h - what MuJoCo says, and what it does silently, turned
 * into messages and task errors (robot_mujoco, world_mujoco).
 *
 *   - MuJoCo's own warnings and errors go to standard error with the name
 *     of the task that called it (mju_user_warning, mju_user_error), never
 *     to standard output or a MUJOCO_LOG.TXT in the current folder.  An
 *     error of MuJoCo's is fatal to it: the program aborts, and the
 *     runtime's handler names the task.
 *   - After each step, MuJoCo's warning counters (mjData.warning): a bad
 *     position, velocity or acceleration is one after which MuJoCo reset
 *     the simulation (an unstable model: negative damping, a tiny inertia,
 *     gains too high).  That is an error of the task, with the DOF, the
 *     value's kind and the time.
 *   - A joint beyond its limits by more than a margin (a tenth of its
 *     range, at least 0.05) is an error of the task too: limits in MuJoCo
 *     are soft, and an arm far beyond them is unstable or driven there.
 */
#ifndef ONIKA_MJ_CHECK_H
#define ONIKA_MJ_CHECK_H

#include "onika.h"

#include <mujoco/mujoco.h>
#include <stdio.h>
#include <string.h>

/* The task that calls MuJoCo on this thread (one variable for every
 * module that includes this header: weak, thread-local). */
__attribute__((weak)) _Thread_local const char *onika_mj_task;

__attribute__((weak)) void onika_mj_warning(const char *msg)
{
    char line[1200];
    int n = snprintf(line, sizeof line, "onika: MuJoCo warning (task %s): %s\n", onika_mj_task ? onika_mj_task : "?",
                     msg);
    fputs(line, stderr);
    (void)n;
}

__attribute__((weak)) void onika_mj_error(const char *msg)
{
    fprintf(stderr, "onika: MuJoCo error (task %s): %s\n", onika_mj_task ? onika_mj_task : "?", msg);
    fflush(stderr);
    abort(); /* MuJoCo cannot go on after an error of its own */
}

/* In Init, before the model is loaded: MuJoCo's messages go to stderr. */
static inline void onika_mj_messages(onk_ctx *ctx)
{
    mju_user_warning = onika_mj_warning;
    mju_user_error = onika_mj_error;
    onika_mj_task = ctx->task ? ctx->task->name : NULL;
}

/* The warning counters as last seen (zeros at Init). */
typedef struct {
    int seen[mjNWARNING];
} onika_mj_watch;

/* After stepping d: ONK_OK, or onk_fail() when MuJoCo reset the
 * simulation since the last call. */
static inline int onika_mj_check_resets(onk_ctx *ctx, onika_mj_watch *w, const mjData *d)
{
    static const struct { int code; const char *what; } BAD[] = {
        { mjWARN_BADQPOS, "position" }, { mjWARN_BADQVEL, "velocity" }, { mjWARN_BADQACC, "acceleration" },
    };
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        int c = BAD[i].code, n = d->warning[c].number;
        if (n == w->seen[c]) continue;
        w->seen[c] = n;
        return onk_fail(ctx, "MuJoCo reset the simulation at t=%.6f s: a NaN, Inf or huge %s at DOF %d (the "
                        "simulation is unstable: check the model's damping and inertias, and the controller's gains)",
                        ctx->time_s, BAD[i].what, d->warning[c].lastinfo);
    }
    return ONK_OK;
}

/* Joint `name` at q against its limits [lo, hi] (no check when lo >= hi,
 * or either is beyond `unlimited`).  ONK_OK, or onk_fail(). */
static inline int onika_mj_check_limit(onk_ctx *ctx, const char *name, uint32_t dof, double q, double lo, double hi,
                                       double unlimited)
{
    if (!(lo < hi) || lo <= -unlimited || hi >= unlimited) return ONK_OK;
    double margin = 0.1 * (hi - lo) > 0.05 ? 0.1 * (hi - lo) : 0.05;
    if (q >= lo - margin && q <= hi + margin) return ONK_OK;
    return onk_fail(ctx, "joint %s (DOF %u) at %.6g, beyond its limits [%g, %g] by more than %g, at t=%.6f s (the "
                    "simulation is unstable, or the controller drives the joint there)", name ? name : "?", dof, q,
                    lo, hi, margin, ctx->time_s);
}

#endif
