/*
 * onika_monitor.h - the bookkeeping of a move's control quality, shared by
 * the monitors (cart_monitor: the position error; pose_monitor: position
 * and orientation).  C and C++, header-only, no allocation.
 *
 * A move is the stretch of cycles with one goal.  Each cycle gives, per
 * channel c (a position error, an orientation error), the error to the
 * goal err[c] and the tracking error track[c].  The move is in the band
 * while err[c] < tol[c] for every channel (a NaN is outside); its settle
 * time is from its start t0 to the first cycle of the last entry into the
 * band (the errors have stayed in it since); it is settled once the
 * trajectory is done and it has been in the band for `window` seconds.
 */
#ifndef ONIKA_MONITOR_H
#define ONIKA_MONITOR_H

#include <math.h>

#define ONK_MOVE_CHANNELS 2   /* errors judged together, at most      */
#define ONK_MOVE_GOAL 12      /* values that identify a goal, at most */

typedef struct {
    double t0;                           /* start of the move (s)                            */
    double t_in;                         /* first cycle of the current stay in the band (s)  */
    int in_band;                         /* every err[c] < tol[c] since t_in                 */
    unsigned long count;                 /* cycles of the move; 0: no move yet                */
    int channels;                        /* error channels in use                            */
    int goal_len;                        /* values in goal                                   */
    double sum_sq[ONK_MOVE_CHANNELS];    /* sum of track[c]^2                                */
    double last_err[ONK_MOVE_CHANNELS];  /* the last err[c]                                  */
    double goal[ONK_MOVE_GOAL];          /* the goal of the move                             */
} onk_move;

/* No move yet, or a goal other than the current move's. */
static inline int onk_move_is_new(const onk_move *m, const double *goal, int goal_len)
{
    if (!m->count || goal_len != m->goal_len) return 1;
    for (int i = 0; i < goal_len; i++)
        if (goal[i] != m->goal[i]) return 1;
    return 0;
}

/* Start a move at time t towards goal, judged on `channels` errors. */
static inline void onk_move_start(onk_move *m, double t, const double *goal, int goal_len, int channels)
{
    m->t0 = m->t_in = t;
    m->in_band = 0;
    m->count = 0;
    m->channels = channels;
    m->goal_len = goal_len;
    for (int c = 0; c < channels; c++) m->sum_sq[c] = 0, m->last_err[c] = NAN;
    for (int i = 0; i < goal_len; i++) m->goal[i] = goal[i];
}

/* One cycle at time t. */
static inline void onk_move_sample(onk_move *m, double t, const double *err, const double *track, const double *tol)
{
    int in = 1;
    for (int c = 0; c < m->channels; c++) {
        m->sum_sq[c] += track[c] * track[c];
        m->last_err[c] = err[c];
        if (!(err[c] < tol[c])) in = 0; /* NaN is outside, too */
    }
    m->count++;
    if (in && !m->in_band) m->t_in = t;
    m->in_band = in;
}

/* Done and in the band for at least window seconds, at time t. */
static inline int onk_move_settled(const onk_move *m, int done, double t, double window)
{
    return done && m->in_band && t - m->t_in + 1e-9 >= window;
}

/* The settle time (s), NaN if the errors are not in the band now. */
static inline double onk_move_settle_time(const onk_move *m) { return m->in_band ? m->t_in - m->t0 : NAN; }

/* RMS of track[c] over the move's cycles. */
static inline double onk_move_rms(const onk_move *m, int c) { return sqrt(m->sum_sq[c] / (double)m->count); }

#endif /* ONIKA_MONITOR_H */
