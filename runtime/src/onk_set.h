/*
 * onk_set.h - --set TASK.MOD=V[,V...] (onk_set.c).
 */
#ifndef ONK_SET_H
#define ONK_SET_H

#include "onk_internal.h"

/* Apply one --set spec: 0, or -1 after a message on rt->err. */
int onk_apply_set(onk_rt *rt, const char *spec);

#endif
