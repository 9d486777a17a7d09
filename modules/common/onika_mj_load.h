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
#include <stdlib.h>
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

/* Does the file name end in ".urdf" (any case)? */
static inline int onk_mj_is_urdf(const char *file)
{
    size_t n = strlen(file);
    return n >= 5 && (file[n - 5] == '.') && (file[n - 4] | 32) == 'u' && (file[n - 3] | 32) == 'r' &&
           (file[n - 2] | 32) == 'd' && (file[n - 1] | 32) == 'f';
}

/* A URDF's meshes, found as ROS users expect: MuJoCo 2.2's URDF import
 * keeps only a mesh's file name and looks for it beside the URDF, so a
 * mesh in a subfolder ("meshes/link0.stl") or given as
 * "package://PKG/meshes/link0.stl" is not found.  Each <mesh filename>
 * is resolved here, relative to the URDF's folder (a package://PKG/REST
 * path: DIR/PKG/REST for each DIR of ROS_PACKAGE_PATH, ':'-separated, then
 * REST below the URDF's folder or one of the two above it, which is where
 * a ROS package keeps urdf/ and meshes/), and put in a virtual file system
 * under the name MuJoCo will ask for.  onika check looks in the same
 * places, in the same order (compiler/onika/robot_model.py: mesh_candidates,
 * E158).  0, or -1 after onk_fail(). */
static inline int onk_mj_urdf_meshes(onk_ctx *ctx, const char *file, mjVFS *vfs)
{
    FILE *f = fopen(file, "rb");
    if (!f) return 0; /* said by the caller */
    static char text[1 << 22];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", file);
    char *slash = strrchr(dir, '/');
    if (slash) slash[1] = 0;
    else snprintf(dir, sizeof dir, "./");
    for (const char *s = strstr(text, "<mesh"); s; s = strstr(s + 5, "<mesh")) {
        const char *end = strchr(s, '>'), *a = strstr(s, "filename=");
        if (!end || !a || a > end || (a[9] != '"' && a[9] != '\'')) continue;
        char q = a[9];
        const char *v = a + 10, *ve = strchr(v, q);
        if (!ve || ve > end || ve == v) continue;
        char name[512];
        snprintf(name, sizeof name, "%.*s", (int)(ve - v), v);
        const char *rel = name;
        int package = strncmp(name, "package://", 10) == 0;
        if (package) {
            rel = strchr(name + 10, '/'); /* after package://PKG/ */
            rel = rel ? rel + 1 : name + 10;
        } else if (strncmp(name, "file://", 7) == 0) {
            rel = name + 7;
        }
        char path[2048] = "";
        if (package) { /* first DIR/PKG/REST for each DIR of ROS_PACKAGE_PATH, as ROS finds a package */
            const char *pp = getenv("ROS_PACKAGE_PATH");
            int pkg_len = (int)(rel - (name + 10)) - (rel > name + 10 && rel[-1] == '/' ? 1 : 0);
            while (pp && *pp && !path[0]) {
                const char *colon = strchr(pp, ':');
                int len = colon ? (int)(colon - pp) : (int)strlen(pp);
                if (len > 0) {
                    snprintf(path, sizeof path, "%.*s/%.*s/%s", len, pp, pkg_len, name + 10, rel);
                    FILE *probe = fopen(path, "rb");
                    if (probe) fclose(probe);
                    else path[0] = 0;
                }
                pp = colon ? colon + 1 : NULL;
            }
        }
        static const char *const up[] = { "", "../", "../../" };
        for (int k = 0; k < (package ? 3 : 1) && !path[0]; k++) {
            if (rel[0] == '/') snprintf(path, sizeof path, "%s", rel);
            else snprintf(path, sizeof path, "%s%s%s", dir, up[k], rel);
            FILE *probe = fopen(path, "rb");
            if (probe) {
                fclose(probe);
                break;
            }
            path[0] = 0;
        }
        if (!path[0]) {
            onk_fail(ctx, "model file '%s' (modifier model): mesh '%s' not found (looked for it relative to the "
                          "URDF's folder%s)", file, name,
                     package ? ", in the folders of ROS_PACKAGE_PATH, and one and two folders above the URDF's" : "");
            return -1;
        }
        const char *base = strrchr(path, '/');
        base = base ? base + 1 : path;
        int r = mj_addFileVFS(vfs, "", path);
        if (r == 2) { /* the same name twice: the same file, or a clash MuJoCo cannot tell apart */
            continue;
        }
        if (r != 0) {
            onk_fail(ctx, "model file '%s' (modifier model): mesh '%s' (%s) cannot be read (%s)", file, name, path,
                     r == 1 ? "too many files" : "unreadable");
            return -1;
        }
        (void)base;
    }
    return 0;
}

/* The model in `file` (the modifier `model`), or NULL after onk_fail(): a
 * missing or unreadable file, then a file MuJoCo cannot load.  A message
 * holds ONK_ERRMSG_MAX (2 KiB) bytes: room for the file name (up to 512
 * bytes) and MuJoCo's own message, which names files too.  A URDF's
 * meshes are found relative to its folder (onk_mj_urdf_meshes). */
static inline mjModel *onk_mj_load(onk_ctx *ctx, const char *file)
{
    FILE *probe = fopen(file, "r");
    if (!probe) {
        onk_fail(ctx, "model file '%s' (modifier model): %s", file, strerror(errno));
        return NULL;
    }
    fclose(probe);
    mjVFS *vfs = NULL;
    if (onk_mj_is_urdf(file)) {
        vfs = (mjVFS *)malloc(sizeof *vfs);
        if (!vfs) {
            onk_fail(ctx, "out of memory");
            return NULL;
        }
        mj_defaultVFS(vfs);
        if (onk_mj_urdf_meshes(ctx, file, vfs) != 0) {
            mj_deleteVFS(vfs);
            free(vfs);
            return NULL;
        }
    }
    char err[ONK_ERRMSG_MAX] = ""; /* MuJoCo's message names files and lines too */
    mjModel *m = mj_loadXML(file, vfs, err, (int)sizeof err);
    if (vfs) {
        mj_deleteVFS(vfs);
        free(vfs);
    }
    if (!m) {
        onk_mj_one_line(err);
        onk_fail(ctx, "model file '%s' (modifier model) cannot be loaded: %s", file,
                 err[0] ? err : "unknown MuJoCo error");
    }
    return m;
}

#endif
