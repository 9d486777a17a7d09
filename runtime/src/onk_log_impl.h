/*
 * onk_log_impl.h - the run log's record, shared by its two files
 * (onk_log.c: rings, rows, the log's thread; onk_logmeta.c: the metadata
 * file).  Private to them.
 */
#ifndef ONK_LOG_IMPL_H
#define ONK_LOG_IMPL_H

#include "onk_log.h"
#include "onk_ring.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>





#define ROW_RING_BYTES (4u << 20)   /* rows held before a producer waits/drops */
#define TRANS_CAP 4096u
#define MSG_CAP 64u
#define MSG_TEXT 2560u
#define OUTBUF (256u * 1024u)

typedef struct { uint32_t src, dst, bytes; } span;

typedef struct {
    uint32_t subsystem;
    int32_t from, to;
    uint64_t tick, t_ns;
} trans_rec;

typedef struct {
    uint32_t subsystem;
    uint64_t tick, t_ns;
    char text[MSG_TEXT];
} msg_rec;

/* An operator's action (onk_logops.c). */
#define OPS_CAP 64u
typedef struct {
    onk_cmd_result r;
    char text[ONK_WHY_MAX + 64];
} op_rec;

struct onk_runlog {
    onk_logspec spec;            /* copied; cols, consts, mods owned         */
    char *csv_path, *json_path, *tmp_path;
    int fd;
    uint32_t n_ss, head_bytes, row_bytes;
    uint32_t *col_pos;           /* [n_cols] each column's bytes in a row    */
    span *spans;                 /* gather list: base -> row data            */
    uint32_t n_spans;
    ring rows, trans, msgs, ops;
    _Atomic uint64_t dropped, first_dropped; /* rows dropped (real time)     */
    _Atomic uint64_t lost_notes;
    /* the log's thread only */
    trans_rec *tl;  size_t n_tl, cap_tl;   /* every transition so far       */
    msg_rec *ml;    size_t n_ml, cap_ml;   /* every message so far          */
    op_rec *ol;     size_t n_ol, cap_ol;   /* every operator action so far  */
    uint64_t rows_written, last_cycle;
    int dirty;                   /* notes since the metadata was written     */
    int no_meta;                 /* the CSV is not a regular file: no metadata */
    int regular;                 /* the CSV is a regular file                 */
    uint64_t rows_in_buf;        /* rows formatted in `out`, not written yet  */
    uint64_t rows_in_file;       /* whole rows in the file                    */
    uint64_t file_bytes;         /* bytes of the file after them (header too) */
    atomic_int failed;           /* a write failed (read by any thread)       */
    atomic_int crash_req, crash_done; /* onk_runlog_crash_flush              */
    char crash_reason[512];
    int meta_errno;              /* the metadata file could not be written    */
    int meta_slot;               /* which of the two files written ahead next */
    int meta_after_failure;      /* metadata writes since the CSV failed      */
    long meta_size;              /* bytes of the largest metadata file so far */
    int meta_reserved;           /* both files ahead were written once        */
    int write_failed, write_errno;
    uint64_t failed_at;          /* the first row that could not be written  */
    char *out;                   /* OUTBUF bytes of formatted rows           */
    size_t n_out;
    pthread_t thread;
    int thread_ok;
    atomic_int quit, flush_req, flush_done;
    pthread_mutex_t write_lock;  /* the thread's writes vs a watchdog flush  */
    int ended;                   /* close: the end is known                  */
    int exit_code;
    char reason[512];
    double end_s;
};


/* The column's name in the CSV header: q[shoulder_pan], q[0] or n. */
static inline void onk_logcol_name(const onk_logcol *c, char *buf, size_t n)
{
    if (c->elem < 0) snprintf(buf, n, "%s", c->var);
    else if (c->elem_name) snprintf(buf, n, "%s[%s]", c->var, c->elem_name);
    else snprintf(buf, n, "%s[%d]", c->var, c->elem);
}

static inline const char *onk_log_step_name(const onk_program *p, uint32_t s, int32_t k)
{
    const onk_subsystem *d = &p->subsystems[s];
    if (k < 0) return "start";
    if ((uint32_t)k >= d->n_steps) return "done";
    return d->jobs[d->steps[k].job].name;
}

/* The metadata file, written aside and renamed over the old one (final:
 * the log is closed). */
void onk_logmeta_write(onk_runlog *l, int final);

/* onk_logops.c: the operator's actions (ring `ops`, list `ol`). */
int onk_logops_init(onk_runlog *l);
void onk_logops_free(onk_runlog *l);
void onk_logops_note(onk_runlog *l, const onk_note *note);   /* any thread */
int onk_logops_take(onk_runlog *l);                          /* log thread */
void onk_logops_write(onk_runlog *l, FILE *f);               /* metadata   */
void onk_log_jstr(FILE *f, const char *s);   /* onk_logmeta.c: JSON string */
void onk_log_jnum(FILE *f, double x);        /* and number                 */
int onk_log_keep(void *arr, size_t *n, size_t *cap, const void *rec, size_t size);

#endif
