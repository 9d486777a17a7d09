/*
 * onk_args.h - the program's command line (onk_args.c); onk_parse_args
 * itself is in onika.h (STEP API).
 */
#ifndef ONK_ARGS_H
#define ONK_ARGS_H

#include "onika.h"

/* The usage text (--help). */
void onk_usage(FILE *f, const char *argv0, const onk_program *prog);

/* --serve-token FILE: its first line, spaces trimmed, into tok[cap].  0, or
 * ONK_EXIT_STARTUP with a message on err (missing, unreadable, empty, too
 * long). */
int onk_read_token(const char *path, char *tok, size_t cap, FILE *err);

#endif
