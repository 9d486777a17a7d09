/*
 * onk_job.h - job control of a subsystem (onk_job.c): need[], objects,
 * turning a job's tasks on, and the subsystem's tick.
 */
#ifndef ONK_JOB_H
#define ONK_JOB_H

#include "onk_internal.h"

/* need[] for the current step's job (none when done). */
void onk_compute_need(onk_rt *rt, onk_ss_rt *ss);
/* Write the step's object into its sinks (1 value fills every element).
 * Returns 0, or -1 with a message in why[] if a created task's symbolic
 * length disagrees (tasks not created yet are checked at creation). */
int onk_deliver_object(onk_rt *rt, onk_ss_rt *ss, char *why, size_t why_size);
/* Turn on the current job's tasks in init order (those ON stay ON). */
void onk_start_job_tasks(onk_rt *rt, onk_ss_rt *ss);
/* The current job starts at tick `start`. */
void onk_job_begins(onk_ss_rt *ss, uint64_t start);
/* One base tick of subsystem ss.  Returns ONK_RUNNING or an exit code. */
int onk_ss_tick(onk_rt *rt, onk_ss_rt *ss);

#endif
