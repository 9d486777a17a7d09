/*
 * onika_move.h - a smooth joint move, shared by joint_traj (to a goal) and
 * joint_home (to the robot's start pose).
 *
 * From `start` (the measured position when the move begins, at time t0) to
 * `goal`, in `duration` seconds, with the quintic blend
 *
 *     b(s) = 10 s^3 - 15 s^4 + 6 s^5,   s = clamp((t - t0) / duration, 0, 1)
 *
 * (b' = b'' = 0 at s = 0 and 1: the move starts and ends at rest):
 *     q_ref  = start + (goal - start) b(s)
 *     qd_ref = (goal - start) b'(s) / duration,     done = (s >= 1).
 * (t - t0) gets ONK_MOVE_TIME_SLACK of slack, so that the last tick of the
 * move, whose time is computed from integer nanoseconds, counts as done.
 *
 * onk_move_new allocates (call it in Init); onk_move_begin and
 * onk_move_sample do not (On, Cycle).
 */
#ifndef ONIKA_MOVE_H
#define ONIKA_MOVE_H

#include <stdint.h>
#include <stdlib.h>

#define ONK_MOVE_TIME_SLACK 1e-9 /* s */

typedef struct {
    uint32_t ndof;
    double t0;       /* time the move began (s)        */
    double duration; /* s, > 0                          */
    double *start;   /* [ndof] position at t0           */
    double *delta;   /* [ndof] goal - start             */
} onk_move;

/* A move of n joints, or NULL when out of memory. */
static inline onk_move *onk_move_new(uint32_t n)
{
    onk_move *m = (onk_move *)calloc(1, sizeof *m);
    if (!m) return NULL;
    m->ndof = n;
    m->start = (double *)calloc(n ? n : 1, sizeof *m->start);
    m->delta = (double *)calloc(n ? n : 1, sizeof *m->delta);
    if (!m->start || !m->delta) {
        free(m->start), free(m->delta), free(m);
        return NULL;
    }
    return m;
}

static inline void onk_move_free(onk_move *m)
{
    if (!m) return;
    free(m->start);
    free(m->delta);
    free(m);
}

/* Begin at time t from q towards goal[j], each clamped to [q_min, q_max]. */
static inline void onk_move_begin(onk_move *m, double t, double duration, const double *q, const double *goal,
                                  const double *q_min, const double *q_max)
{
    m->t0 = t;
    m->duration = duration;
    for (uint32_t j = 0; j < m->ndof; j++) {
        double g = goal[j];
        g = g < q_min[j] ? q_min[j] : g > q_max[j] ? q_max[j] : g;
        m->start[j] = q[j];
        m->delta[j] = g - q[j];
    }
}

/* The reference at time t; returns 1 once the move's time has elapsed. */
static inline int onk_move_sample(const onk_move *m, double t, double *q_ref, double *qd_ref)
{
    double s = (t - m->t0 + ONK_MOVE_TIME_SLACK) / m->duration;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    double s2 = s * s, s3 = s2 * s;
    double b = s3 * (10.0 + s * (-15.0 + 6.0 * s));                   /* 10s^3 - 15s^4 + 6s^5 */
    double db = s2 * (30.0 + s * (-60.0 + 30.0 * s)) / m->duration;  /* d b / dt             */
    for (uint32_t j = 0; j < m->ndof; j++) {
        q_ref[j] = m->start[j] + m->delta[j] * b;
        qd_ref[j] = m->delta[j] * db;
    }
    return s >= 1.0;
}

#endif /* ONIKA_MOVE_H */
