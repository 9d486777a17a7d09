/* Unit test of modules/logger: CSV header and rows, file errors. */
#include "fake_ctx.h"
#include "logger.ports.h"

static fake *make(const char *file)
{
    fake *f = fake_new(logger_N_PORTS, logger_N_MODS, 2, 0.01);
    f->plen[logger_PORT_NDOF] = 1;
    I32(f, logger_PORT_NDOF)[0] = 2;
    f->mstr[logger_MOD_file] = file;
    return f;
}

static size_t slurp(const char *path, char *buf, size_t cap)
{
    FILE *in = fopen(path, "r");
    if (!in) return 0;
    size_t n = fread(buf, 1, cap - 1, in);
    fclose(in);
    buf[n] = 0;
    return n;
}

int main(void)
{
    char text[1024];

    /* Init failures, each with a message; Kill is safe after them. */
    fake *f = make("/nonexistent/dir/log.csv");
    CHECK(logger_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "cannot open log file '/nonexistent/dir/log.csv'");
    CHECK_STR(f->c.errmsg, "No such file");
    CHECK(logger_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
    f = make("");
    CHECK(logger_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "modifier 'file' is empty");
    CHECK(logger_kill(&f->c) == ONK_OK);
    free(f);
    f = make(NULL); /* unset string modifier reads as "" */
    CHECK(logger_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "empty");
    free(f);
    f = make("x.csv");
    I32(f, logger_PORT_NDOF)[0] = 5;
    CHECK(logger_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=5");
    CHECK(logger_kill(&f->c) == ONK_OK);
    free(f);

    /* Header at Init, one row per Cycle (%.9g), flushed by Off. */
    f = make("unit_log.csv");
    FILE *old = fopen("unit_log.csv", "w"); /* Init truncates */
    CHECK(old != NULL);
    if (old) { fputs("stale content\n", old); fclose(old); }
    CHECK(logger_init(&f->c) == ONK_OK);
    CHECK(logger_on(&f->c) == ONK_OK);
    double *q = P(f, logger_PORT_q), *qr = P(f, logger_PORT_q_ref), *tau = P(f, logger_PORT_tau);
    q[0] = 0.1; tau[1] = -2.5; f->c.time_s = 0.02;
    CHECK(logger_cycle(&f->c) == ONK_OK);
    q[0] = 0.123456789012; q[1] = -1e-12; qr[0] = 3; qr[1] = 1e20; tau[0] = NAN; tau[1] = 0; f->c.time_s = 0.03;
    CHECK(logger_cycle(&f->c) == ONK_OK);
    CHECK(logger_off(&f->c) == ONK_OK);
    slurp("unit_log.csv", text, sizeof text);
    CHECK(strcmp(text, "t,q[0],q[1],q_ref[0],q_ref[1],tau[0],tau[1]\n"
                       "0.02,0.1,0,0,0,0,-2.5\n"
                       "0.03,0.123456789,-1e-12,3,1e+20,nan,0\n") == 0);
    if (strncmp(text, "t,", 2) != 0 || strstr(text, "stale")) printf("  unit_log.csv:\n%s", text);
    /* Clear after a (simulated) error: flushes again. */
    CHECK(logger_clear(&f->c) == ONK_OK);
    CHECK(logger_error(&f->c) == ONK_ERR);
    f->c.time_s = 0.04;
    CHECK(logger_cycle(&f->c) == ONK_OK);
    CHECK(logger_kill(&f->c) == ONK_OK); /* closes: the last row is written */
    CHECK(f->c.state == NULL);
    slurp("unit_log.csv", text, sizeof text);
    CHECK_STR(text, "\n0.04,0.123456789,-1e-12,3,1e+20,nan,0\n");
    free(f);

    /* A full disk: the write error is reported by Off (or Cycle), with the name. */
    f = make("/dev/full");
    CHECK(logger_init(&f->c) == ONK_OK); /* the header is still in the buffer */
    CHECK(logger_cycle(&f->c) == ONK_OK);
    CHECK(logger_off(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "cannot write log file '/dev/full'");
    /* (glibc drops the unwritten buffer on a failed flush, so Clear may pass:
     * the next rows fail again) */
    logger_clear(&f->c);
    for (int k = 0; k < 3000; k++) logger_cycle(&f->c); /* > 64 KiB: the buffer overflows */
    CHECK(logger_off(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "/dev/full");
    logger_kill(&f->c);
    CHECK(f->c.state == NULL);
    free(f);
    return fake_report();
}
