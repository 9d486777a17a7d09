/*
 * onk_replay.h - --replay-operator (onk_replay.c).
 */
#ifndef ONK_REPLAY_H
#define ONK_REPLAY_H

#include "onika.h"

#include <stdio.h>

/* Read the operator actions of a run's metadata file and give them to rt
 * (between onk_rt_new and onk_rt_start).  0, or an exit code after a
 * message on err (ONK_EXIT_USAGE: not such a file, or another program's). */
int onk_replay_load(onk_rt *rt, const char *path, FILE *err);

#endif
