/*
 * onika_mj_load.h - loading a MuJoCo 2.2 model for a module's Init, with
 * errors a person can act on: the file first (naming the modifier), then
 * the system's reason or MuJoCo's own message on one line. Header-only (a
 * source listed by two modules would be linked twice into one program).
 */
#ifndef ONIKA_MJ_LOAD_H
#define ONIKA_MJ_LOAD_H

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "onika.h"

/* MuJoCo's messages span lines: make one line of it (newlines -> spaces,
 * trailing blanks removed) for the runtime's one-line error reports. */
static inline void onk_mj_one_line(char *msg)
{
    size_t n = strlen(msg);
    for (size_t i = 0; i < n; i++)
        if (msg[i] == '\n' || msg[i] == '\r') msg[i] = ' ';
    while (n > 0 && msg[n - 1] == ' ') msg[--n] = 0;
}

/* The model in `file` (the modifier `model`), or NULL after onk_fail(): a
 * missing or unreadable file, then a file MuJoCo cannot load.  A message
 * holds ONK_ERRMSG_MAX (2 KiB) bytes: room for the file name (up to 512
 * bytes) and MuJoCo's own message, which names files too. */
static inline mjModel *onk_mj_load(onk_ctx *ctx, const char *file)
{
    FILE *probe = fopen(file, "r");
    if (!probe) {
        onk_fail(ctx, "model file '%s' (modifier model): %s", file, strerror(errno));
        return NULL;
    }
    fclose(probe);
    char err[ONK_ERRMSG_MAX] = ""; /* MuJoCo's message names files and lines too */
    mjModel *m = mj_loadXML(file, NULL, err, (int)sizeof err);
    if (!m) {
        onk_mj_one_line(err);
        onk_fail(ctx, "model file '%s' (modifier model) cannot be loaded: %s", file,
                 err[0] ? err : "unknown MuJoCo error");
    }
    return m;
}

#endif
