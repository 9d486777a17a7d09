/*
 * onk_args.h - the program's command line (onk_args.c); onk_parse_args
 * itself is in onika.h (STEP API).
 */
#ifndef ONK_ARGS_H
#define ONK_ARGS_H

#include "onika.h"

/* The usage text (--help). */
void onk_usage(FILE *f, const char *argv0, const onk_program *prog);

#endif
