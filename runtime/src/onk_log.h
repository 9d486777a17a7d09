/*
 * onk_log.h - the run log (onk_log.c): one CSV file and its metadata file
 * (CSV path + ".json"), written by a thread of the log's own from rows and
 * notes that producers put in lock-free rings.  It knows nothing of the
 * executive: what it writes is described once, at open (onk_logspec).
 * Used by the program's --log (onk_main.c) and by the run logs of tasks
 * (onk_record.c).
 */
#ifndef ONK_LOG_H
#define ONK_LOG_H

#include "onika.h"

#include <stddef.h>

/* One value column: element `elem` of a variable, read at `offset` bytes
 * from the base address given with each row. */
typedef struct {
    const char *var;       /* state variable                                 */
    int32_t elem;          /* element index; -1: a scalar (capacity 1)       */
    const char *elem_name; /* the element's name (a joint), or NULL          */
    onk_type type;
    const char *unit;      /* NULL: none                                     */
    uint32_t offset;       /* bytes from the row's base                      */
} onk_logcol;

/* A constant, written once in the metadata. */
typedef struct {
    const char *var;
    onk_type type;
    const char *unit;
    uint32_t count;        /* elements                                       */
    int vector;            /* capacity > 1: a list even for one element     */
    const void *values;    /* count elements of type (copied at open)        */
    const char *const *elem_names; /* [count] or NULL; entries may be NULL  */
} onk_logconst;

/* A modifier value at start-up, written once in the metadata. */
typedef struct {
    const char *task, *name, *unit;
    const char *text;      /* a string or path modifier, else NULL           */
    const double *values;  /* count values (copied at open)                  */
    uint32_t count;
} onk_logmod;

typedef struct {
    const char *path;            /* the CSV file                             */
    const onk_program *prog;     /* application, subsystems, jobs, sources   */
    const char *writer;          /* "--log", or "task logger"                */
    const char *mode, *clock;    /* "dynamic" | "static", "simulated" | "real-time" */
    uint32_t every;              /* rows: every Nth instant                  */
    int allow_special;           /* the CSV may be a FIFO or a device (it is
                                    then written without a metadata file);
                                    else only a regular file or a terminal */
    int drop_when_full;          /* real time: a full ring drops the row (and
                                    counts it); else the producer waits     */
    const onk_logcol *cols;
    uint32_t n_cols;
    const onk_logconst *consts;
    uint32_t n_consts;
    const onk_logmod *mods;
    uint32_t n_mods;
    /* a write failed (a full disk): called once, on the log's thread, with
     * what to say; the rows written stay whole.  NULL: only recorded
     * (onk_runlog_failed, the metadata). */
    void (*failed)(void *user, const char *why);
    void *failed_user;
} onk_logspec;

/* The CSV file opened for writing without ever blocking: a regular file is
 * truncated, a terminal taken as it is, and anything else (a FIFO, a
 * device, a socket) refused unless allow_special.  The descriptor, or -1
 * with why[n] ("cannot open log file X: ..."); *regular says which. */
int onk_log_open_file(const char *path, int allow_special, int *regular, char *why, size_t n);

/* Open the CSV file (onk_log_open_file), write
 * the header and a first metadata file, start the log's thread.  NULL on
 * failure, with the reason in why[n] ("cannot open log file X: ..."). */
onk_runlog *onk_runlog_open(const onk_logspec *spec, char *why, size_t n);

/* A row: the values at base + each column's offset, with its time, cycle
 * and the step of each subsystem (n_subsystems entries).  No I/O and no
 * allocation; never waits when drop_when_full. */
void onk_runlog_row(onk_runlog *log, uint64_t t_ns, uint64_t cycle, const int32_t *steps, const uint8_t *base);

/* Every row given so far written out, from the caller's thread (the
 * program is ending: the rows are in).  0, or -1 when a write failed. */
int onk_runlog_sync(onk_runlog *log);

/* Has a write of the log failed?  (any thread) */
int onk_runlog_failed(const onk_runlog *log);

/* A transition or a message, for the metadata (any thread). */
void onk_runlog_note(onk_runlog *log, const onk_note *note);

/* The program ends at once (watchdog trip): write out the rows and notes
 * held now, whole rows only, and the metadata, within about a second.
 * From any thread; the log's thread is left as it is. */
void onk_runlog_flush(onk_runlog *log);

/* The program is dying (a fatal signal, exit() from a module): the log's
 * thread writes out the rows it holds, whole, and the metadata, with
 * `reason` as how the run ended; this waits for it up to a second.
 * Async-signal-safe (an atomic flag, then nanosleep). */
void onk_runlog_crash_flush(onk_runlog *log, const char *reason);

/* Every row written, the log's thread joined, the metadata completed with
 * how the program ended (exit code and reason; code < 0: not known), the
 * files closed and the log freed.  0, or -1 with why[n] when writing
 * failed at some point. */
int onk_runlog_close(onk_runlog *log, int exit_code, const char *reason, double end_s, char *why, size_t n);

#endif
