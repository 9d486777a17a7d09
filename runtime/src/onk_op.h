/*
 * onk_op.h - the operator's commands inside the executive (onk_op.c).
 */
#ifndef ONK_OP_H
#define ONK_OP_H

#include "onk_internal.h"

/* Internal result of an instant sequence: the program's commands, a pause
 * or a step need the calling thread between two instants. */
#define ONK_YIELD (-3)

/* Start-up, calling thread, before the threads run: the command queues
 * and the deferred values, when an observer takes results or actions are
 * replayed.  0, or -1 out of memory. */
int onk_op_prepare(onk_rt *rt);
void onk_op_free(onk_rt *rt);

/* A subsystem's tick boundary (its thread, start of the tick): apply its
 * queued and replayed commands; onk_op_tick_due says, cheaply, whether
 * there are any. */
void onk_op_tick(onk_rt *rt, onk_ss_rt *ss);
static inline int onk_op_tick_due(const onk_ss_rt *ss)
{
    return ss->rp < ss->rp_end || onk_ring_ready(&ss->cmdq);
}

/* End of a subsystem's tick: publish its counters (relaxed atomics). */
void onk_op_publish(onk_rt *rt, onk_ss_rt *ss);

/* The calling thread, every subsystem thread idle, before the instant
 * rt->steps: apply the program's commands, wait while paused.  Returns
 * ONK_RUNNING, or ONK_STOPPED when a signal or a stop request came while
 * it waited. */
int onk_op_between(onk_rt *rt);
/* Cheaply: is there anything for onk_op_between to do (a program's
 * command queued or to replay, a pause, a step)? */
static inline int onk_op_between_due(onk_rt *rt)
{
    return atomic_load_explicit(&rt->paused, memory_order_relaxed) || rt->stepping || rt->grp < rt->grp_end ||
           rt->gq_taken != atomic_load_explicit(&rt->gq_pushed, memory_order_acquire);
}

/* Under sync, at the end of an instant: does the calling thread have
 * anything to do before the next one (a command, a pause, a step)? */
int onk_op_wants_main(onk_rt *rt);

#endif
