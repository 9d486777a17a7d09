/*
 * onk_validate.h - the start-up check of the constant tables (onk_validate.c).
 */
#ifndef ONK_VALIDATE_H
#define ONK_VALIDATE_H

#include "onika.h"

/* 0, or -1 after "onika: invalid program table: ..." on err. */
int onk_validate(const onk_program *prog, FILE *err);

#endif
