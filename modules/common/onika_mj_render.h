/*
 * onika_mj_render.h - offscreen renders of a MuJoCo model for the robot
 * interfaces (--render DIR, --render-rate HZ, --render-at-transitions;
 * onika.h, MODULE SERVICES: onk_render_request).  Header-only, included by
 * robot_mujoco.c and world_mujoco.c.
 *
 * The control thread never waits for a frame: in its Cycle the task offers
 * the pose (qpos, the time, the cycle and the job's name) when a frame is
 * due, by copying it into a triple buffer and swapping an atomic index; a
 * render thread of its own takes the newest pose, poses its own mjData
 * (mj_kinematics on the shared, read-only mjModel), renders it offscreen
 * with the job and time written on it, and writes a PNG (zlib) with the
 * job, time and cycle also as text chunks.  A frame that comes while the
 * last one is still being drawn replaces it (frames are dropped, counted).
 *
 * The OpenGL context is EGL's, surfaceless (Mesa: no display, no window,
 * no X server), made on the render thread.  A machine without it fails the
 * task's Init with the package to install.  The including file defines
 * _POSIX_C_SOURCE 200809L before its first #include (nanosleep).
 */
#ifndef ONIKA_MJ_RENDER_H
#define ONIKA_MJ_RENDER_H

#include "onika.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <errno.h>
#include <mujoco/mujoco.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <zlib.h>

#define ONIKA_RENDER_JOB 64
#define ONIKA_RENDER_STILLS 16

typedef struct {
    double t;                       /* the program's time (s)                */
    uint64_t cycle;                 /* the task's tick                       */
    int still;                      /* a job transition's still             */
    char job[ONIKA_RENDER_JOB];
    double *qpos;                   /* [nq]                                  */
} onika_pose;

typedef struct {
    const mjModel *m;
    onk_render_req req;
    char dir[1024];
    pthread_t thread;
    int thread_ok;
    atomic_int quit;
    /* start-up: the render thread says whether its context works */
    pthread_mutex_t lock;
    pthread_cond_t cv;
    int ready;                      /* 1 ok, -1 failed                        */
    char why[512];
    /* the triple buffer: the control thread writes `back`, swaps it into
     * `middle` (index | 4 when new); the render thread takes it as `front` */
    onika_pose pose[3];
    int back, front;
    atomic_int middle;
    /* the stills of job transitions: never replaced, a bounded queue (one
     * producer, the control thread; one consumer) */
    onika_pose still[ONIKA_RENDER_STILLS];
    atomic_uint still_head, still_tail;
    /* the control thread's */
    double next_t;
    char last_job[ONIKA_RENDER_JOB];
    uint64_t offered;
    /* the render thread's */
    uint64_t frames, stills;
    _Atomic uint64_t dropped;
} onika_renderer;

static void onika_render_png_chunk(FILE *f, const char *type, const unsigned char *data, uint32_t n)
{
    unsigned char len[4] = { (unsigned char)(n >> 24), (unsigned char)(n >> 16), (unsigned char)(n >> 8),
                             (unsigned char)n };
    fwrite(len, 1, 4, f);
    fwrite(type, 1, 4, f);
    if (n) fwrite(data, 1, n, f);
    uLong crc = crc32(0L, (const Bytef *)type, 4);
    if (n) crc = crc32(crc, data, n);
    unsigned char c[4] = { (unsigned char)(crc >> 24), (unsigned char)(crc >> 16), (unsigned char)(crc >> 8),
                           (unsigned char)crc };
    fwrite(c, 1, 4, f);
}

static void onika_render_text(FILE *f, const char *key, const char *value)
{
    unsigned char buf[256];
    size_t k = strlen(key), v = strlen(value);
    if (k + 1 + v > sizeof buf) v = sizeof buf - k - 1;
    memcpy(buf, key, k);
    buf[k] = 0;
    memcpy(buf + k + 1, value, v);
    onika_render_png_chunk(f, "tEXt", buf, (uint32_t)(k + 1 + v));
}

/* rgb: w*h*3 bytes, bottom row first (OpenGL's order). 0, or -1. */
static int onika_render_write_png(const char *path, const unsigned char *rgb, int w, int h, const onika_pose *p)
{
    size_t row = (size_t)w * 3 + 1, raw_n = row * (size_t)h;
    unsigned char *raw = malloc(raw_n);
    uLongf z_n = compressBound((uLong)raw_n);
    unsigned char *z = malloc(z_n);
    if (!raw || !z) {
        free(raw);
        free(z);
        return -1;
    }
    for (int y = 0; y < h; y++) {
        raw[(size_t)y * row] = 0;
        memcpy(raw + (size_t)y * row + 1, rgb + (size_t)(h - 1 - y) * (size_t)w * 3, (size_t)w * 3);
    }
    int rc = compress2(z, &z_n, raw, (uLong)raw_n, 6) == Z_OK ? 0 : -1;
    FILE *f = rc == 0 ? fopen(path, "wb") : NULL;
    if (f) {
        static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
        fwrite(sig, 1, 8, f);
        unsigned char ihdr[13] = { (unsigned char)(w >> 24), (unsigned char)(w >> 16), (unsigned char)(w >> 8),
                                   (unsigned char)w, (unsigned char)(h >> 24), (unsigned char)(h >> 16),
                                   (unsigned char)(h >> 8), (unsigned char)h, 8, 2, 0, 0, 0 };
        onika_render_png_chunk(f, "IHDR", ihdr, 13);
        char v[64];
        onika_render_text(f, "job", p->job);
        snprintf(v, sizeof v, "%.6f", p->t);
        onika_render_text(f, "time", v);
        snprintf(v, sizeof v, "%llu", (unsigned long long)p->cycle);
        onika_render_text(f, "cycle", v);
        onika_render_png_chunk(f, "IDAT", z, (uint32_t)z_n);
        onika_render_png_chunk(f, "IEND", NULL, 0);
        rc = fclose(f) == 0 ? 0 : -1;
    } else {
        rc = -1;
    }
    free(raw);
    free(z);
    return rc;
}

static void onika_render_started(onika_renderer *r, int ok, const char *why)
{
    pthread_mutex_lock(&r->lock);
    r->ready = ok ? 1 : -1;
    if (why) snprintf(r->why, sizeof r->why, "%s", why);
    pthread_cond_signal(&r->cv);
    pthread_mutex_unlock(&r->lock);
}

/* A surfaceless EGL display (Mesa), or the default one. */
static EGLDisplay onika_render_display(void)
{
    PFNEGLGETPLATFORMDISPLAYEXTPROC get =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    EGLDisplay d = EGL_NO_DISPLAY;
#ifdef EGL_PLATFORM_SURFACELESS_MESA
    if (get) d = get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
#endif
    if (d == EGL_NO_DISPLAY) d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    return d;
}

/* A grey floor under a model that has none (a URDF), for depth: a plane
 * in the scene only, not in the physics. */
static void onika_render_floor(const mjModel *m, mjvScene *scn)
{
    for (int i = 0; i < m->ngeom; i++)
        if (m->geom_type[i] == mjGEOM_PLANE) return; /* the model has its own floor */
    if (scn->ngeom >= scn->maxgeom) return;
    mjvGeom *g = &scn->geoms[scn->ngeom++];
    mjtNum size[3] = { 2 * m->stat.extent, 2 * m->stat.extent, 0.05 };
    mjtNum pos[3] = { m->stat.center[0], m->stat.center[1], 0 };
    mjtNum mat[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    float rgba[4] = { 0.55f, 0.58f, 0.62f, 1 };
    mjv_initGeom(g, mjGEOM_PLANE, size, pos, mat, rgba);
    g->category = mjCAT_DECOR;
    g->emission = 0.5f; /* lit evenly: the headlight grazes it */
}

static void *onika_render_thread(void *arg)
{
    onika_renderer *r = arg;
    const mjModel *m = r->m;
    int w = (int)r->req.width, h = (int)r->req.height;
    EGLDisplay dpy = onika_render_display();
    EGLint maj = 0, min = 0, n = 0;
    EGLConfig cfg;
    EGLint cfg_attr[] = { EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                          EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE };
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &maj, &min)) {
        onika_render_started(r, 0, "no EGL display (install libegl-mesa0 and libgl1-mesa-dri: Mesa's surfaceless "
                                   "EGL renders without a display)");
        return NULL;
    }
    if (!eglChooseConfig(dpy, cfg_attr, &cfg, 1, &n) || n < 1 || !eglBindAPI(EGL_OPENGL_API)) {
        onika_render_started(r, 0, "EGL has no OpenGL configuration (install libgl1-mesa-dri)");
        eglTerminate(dpy);
        return NULL;
    }
    EGLint pb[] = { EGL_WIDTH, w, EGL_HEIGHT, h, EGL_NONE };
    EGLSurface surf = eglCreatePbufferSurface(dpy, cfg, pb);
    EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, NULL);
    if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, surf, surf, ctx)) {
        onika_render_started(r, 0, "cannot make an EGL OpenGL context current (install libgl1-mesa-dri)");
        eglTerminate(dpy);
        return NULL;
    }
    mjData *d = mj_makeData(m);
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    mjvScene scn;
    mjvCamera cam;
    mjvOption opt;
    mjrContext con;
    mjv_defaultScene(&scn);
    mjv_defaultCamera(&cam);
    mjv_defaultOption(&opt);
    mjr_defaultContext(&con);
    if (!d || !rgb) {
        onika_render_started(r, 0, "out of memory");
        free(rgb);
        if (d) mj_deleteData(d);
        eglTerminate(dpy);
        return NULL;
    }
    mjv_makeScene(m, &scn, 2000);
    mjr_makeContext(m, &con, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    if (con.offWidth < w || con.offHeight < h) { /* the model's <visual><global offwidth> is smaller */
        w = con.offWidth < w ? con.offWidth : w;
        h = con.offHeight < h ? con.offHeight : h;
    }
    cam.type = mjCAMERA_FREE;
    for (int i = 0; i < 3; i++) cam.lookat[i] = m->stat.center[i];
    cam.distance = 1.6 * m->stat.extent;
    cam.azimuth = 135;
    cam.elevation = -20;
    onika_render_started(r, 1, NULL);
    mjrRect vp = { 0, 0, w, h };
    for (;;) {
        const onika_pose *p;
        unsigned tail = atomic_load(&r->still_tail);
        if (tail != atomic_load(&r->still_head)) {
            p = &r->still[tail % ONIKA_RENDER_STILLS];
        } else if (atomic_load(&r->middle) & 4) {
            r->front = atomic_exchange(&r->middle, r->front) & 3;
            p = &r->pose[r->front];
        } else if (atomic_load(&r->quit)) {
            break;
        } else {
            struct timespec ms = { 0, 2000000 };
            nanosleep(&ms, NULL);
            continue;
        }
        memcpy(d->qpos, p->qpos, sizeof(mjtNum) * (size_t)m->nq);
        mj_kinematics(m, d);
        mj_camlight(m, d);
        mjv_updateScene(m, d, &opt, NULL, &cam, mjCAT_ALL, &scn);
        onika_render_floor(m, &scn);
        mjr_render(vp, &scn, &con);
        char caption[128];
        snprintf(caption, sizeof caption, "%s   t = %.3f s", p->job, p->t);
        mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, vp, caption, NULL, &con);
        mjr_readPixels(rgb, NULL, vp, &con);
        char path[1200];
        if (p->still)
            snprintf(path, sizeof path, "%s/still_%03llu_%s.png", r->dir, (unsigned long long)++r->stills, p->job);
        else
            snprintf(path, sizeof path, "%s/frame_%06llu.png", r->dir, (unsigned long long)++r->frames);
        if (onika_render_write_png(path, rgb, w, h, p) != 0)
            fprintf(stderr, "onika: render: cannot write %s: %s\n", path, strerror(errno));
        if (p->still) atomic_store(&r->still_tail, tail + 1);
    }
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
    free(rgb);
    mj_deleteData(d);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, ctx);
    eglDestroySurface(dpy, surf);
    eglTerminate(dpy);
    return NULL;
}

static void onika_render_free_poses(onika_renderer *r)
{
    for (int i = 0; i < 3; i++) free(r->pose[i].qpos);
    for (int i = 0; i < ONIKA_RENDER_STILLS; i++) free(r->still[i].qpos);
}

/* Init: when the command line asks for renders, start the render thread
 * and wait for its context.  *out is NULL when no render is wanted.
 * ONK_OK, or onk_fail with the reason. */
static int onika_render_start(onk_ctx *ctx, const mjModel *m, onika_renderer **out)
{
    *out = NULL;
    const onk_render_req *req = onk_render_request(ctx);
    if (!req) return ONK_OK;
    onika_renderer *r = calloc(1, sizeof *r);
    if (!r) return onk_fail(ctx, "out of memory");
    r->m = m;
    r->req = *req;
    snprintf(r->dir, sizeof r->dir, "%s", req->dir);
    for (int i = 0; i < 3 + ONIKA_RENDER_STILLS; i++) {
        onika_pose *p = i < 3 ? &r->pose[i] : &r->still[i - 3];
        p->qpos = calloc((size_t)(m->nq ? m->nq : 1), sizeof(double));
        if (!p->qpos) return onk_fail(ctx, "out of memory");
    }
    r->back = 0;
    atomic_init(&r->middle, 1);
    r->front = 2;
    r->next_t = 0;
    pthread_mutex_init(&r->lock, NULL);
    pthread_cond_init(&r->cv, NULL);
    if (pthread_create(&r->thread, NULL, onika_render_thread, r) != 0) return onk_fail(ctx, "cannot start the render thread");
    r->thread_ok = 1;
    pthread_mutex_lock(&r->lock);
    while (!r->ready) pthread_cond_wait(&r->cv, &r->lock);
    pthread_mutex_unlock(&r->lock);
    if (r->ready < 0) {
        pthread_join(r->thread, NULL);
        char why[600];
        snprintf(why, sizeof why, "%s", r->why);
        onika_render_free_poses(r);
        free(r);
        return onk_fail(ctx, "--render: %s", why);
    }
    *out = r;
    return ONK_OK;
}

/* Cycle (the control thread): offer the pose when a frame is due (or a
 * job began, with --render-at-transitions).  No wait, no allocation. */
static void onika_render_offer(onika_renderer *r, const onk_ctx *ctx, const mjData *d)
{
    if (!r) return;
    const char *job = onk_job_name(ctx);
    int still = r->req.at_transitions && strncmp(job, r->last_job, ONIKA_RENDER_JOB - 1) != 0;
    snprintf(r->last_job, sizeof r->last_job, "%s", job);
    if (still) {
        unsigned head = atomic_load(&r->still_head);
        if (head - atomic_load(&r->still_tail) >= ONIKA_RENDER_STILLS) {
            atomic_fetch_add(&r->dropped, 1); /* ONIKA_RENDER_STILLS stills not drawn yet */
        } else {
            onika_pose *s = &r->still[head % ONIKA_RENDER_STILLS];
            s->t = ctx->time_s;
            s->cycle = ctx->tick;
            s->still = 1;
            snprintf(s->job, sizeof s->job, "%s", job);
            memcpy(s->qpos, d->qpos, sizeof(mjtNum) * (size_t)r->m->nq);
            atomic_store(&r->still_head, head + 1);
        }
    }
    if (ctx->time_s + 1e-9 < r->next_t) return;
    r->next_t = ctx->time_s + 1.0 / r->req.rate_hz;
    still = 0;
    onika_pose *p = &r->pose[r->back];
    p->t = ctx->time_s;
    p->cycle = ctx->tick;
    p->still = still;
    snprintf(p->job, sizeof p->job, "%s", job);
    memcpy(p->qpos, d->qpos, sizeof(mjtNum) * (size_t)r->m->nq);
    int old = atomic_exchange(&r->middle, r->back | 4);
    if (old & 4) atomic_fetch_add(&r->dropped, 1); /* the render thread had not taken the last one */
    r->back = old & 3;
    r->offered++;
}

/* Kill: the last frame drawn, the thread joined. */
static void onika_render_stop(onika_renderer *r)
{
    if (!r) return;
    atomic_store(&r->quit, 1);
    if (r->thread_ok) pthread_join(r->thread, NULL);
    onika_render_free_poses(r);
    pthread_mutex_destroy(&r->lock);
    pthread_cond_destroy(&r->cv);
    free(r);
}

#endif
