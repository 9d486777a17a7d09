/* Unit test of modules/logger: its Init checks with a context made by hand,
 * then the module in a small program run by the real runtime (the run log
 * is the runtime's): the CSV's header and rows, the metadata file, and a
 * file that cannot be written. */
#include "fake_ctx.h"
#include "logger.ports.h"

static size_t slurp(const char *path, char *buf, size_t cap)
{
    FILE *in = fopen(path, "r");
    if (!in) return 0;
    size_t n = fread(buf, 1, cap - 1, in);
    fclose(in);
    buf[n] = 0;
    return n;
}

/* ---- a source module: NDOF = 2 at Init; per Cycle c (0, 1, ...):
 * q = (c, -c), q_ref = (0.5, 1e20), tau = (c / 3, 0); done after 3 cycles */
enum { S_NDOF, S_Q, S_QREF, S_TAU, S_DONE };
static int src_init(onk_ctx *c) { ONK_PORT(c, S_NDOF, int32_t)[0] = 2; return ONK_OK; }
static int src_cycle(onk_ctx *c)
{
    double k = (double)c->tick;
    ONK_PORT(c, S_Q, double)[0] = k;
    ONK_PORT(c, S_Q, double)[1] = -k;
    ONK_PORT(c, S_QREF, double)[0] = 0.5;
    ONK_PORT(c, S_QREF, double)[1] = 1e20;
    ONK_PORT(c, S_TAU, double)[0] = k / 3;
    ONK_PORT(c, S_TAU, double)[1] = 0;
    ONK_PORT(c, S_DONE, uint8_t)[0] = c->tick >= 2;
    return ONK_OK;
}
static const onk_module mod_src = { "src", src_init, NULL, src_cycle, NULL, NULL, NULL, NULL };
ONK_MODULE_DECLARE(logger);
static const onk_module mod_logger = ONK_MODULE_TABLE(logger);

enum { V_NDOF, V_Q, V_QREF, V_TAU, V_DONE };
static const onk_var vars[] = {
    { .name = "NDOF", .type = ONK_I32, .offset = 0, .capacity = 1, .count = 1, .len_var = -1, .unit = NULL },
    { .name = "q", .type = ONK_F64, .offset = 8, .capacity = 4, .count = 0, .len_var = V_NDOF, .unit = "rad" },
    { .name = "q_ref", .type = ONK_F64, .offset = 40, .capacity = 4, .count = 0, .len_var = V_NDOF, .unit = "rad" },
    { .name = "tau", .type = ONK_F64, .offset = 72, .capacity = 4, .count = 0, .len_var = V_NDOF, .unit = "N*m" },
    { .name = "done", .type = ONK_BOOL, .offset = 104, .capacity = 1, .count = 1, .len_var = -1, .unit = NULL },
};
static const onk_port src_ports[] = { { V_NDOF, ONK_OUT_CONST }, { V_Q, ONK_OUT_VAR }, { V_QREF, ONK_OUT_VAR },
                                      { V_TAU, ONK_OUT_VAR }, { V_DONE, ONK_OUT_VAR } };
static const onk_port log_ports[] = { { V_NDOF, ONK_IN_CONST }, { V_Q, ONK_IN_VAR }, { V_QREF, ONK_IN_VAR },
                                      { V_TAU, ONK_IN_VAR } };
static onk_modifier log_mods[] = { { .name = "file", .kind = ONK_MOD_STRING, .count = 1, .len_var = -1,
                                     .str_dflt = "unit_log.csv" } };
static const onk_task tasks[] = {
    { .name = "src", .module = &mod_src, .ports = src_ports, .n_ports = 5, .divisor = 1, .event_var = -1 },
    { .name = "log", .module = &mod_logger, .ports = log_ports, .n_ports = 4, .modifiers = log_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const uint32_t init_order[] = { 0, 1 }, job_tasks[] = { 0, 1 };
static const onk_job jobs[] = { { .name = "record", .tasks = job_tasks, .n_tasks = 2,
                                  .post = { .var = V_DONE, .writer = 0, .op = ONK_OP_TRUE } } };
static const onk_step steps[] = { { .job = 0, .object = -1 } };
static const onk_subsystem subsystems[] = { { .name = "arm", .tick_ns = 10000000u, .jobs = jobs, .n_jobs = 1,
                                              .steps = steps, .n_steps = 1 } };
static const onk_program prog = { .abi_version = ONK_ABI_VERSION, .name = "logtest", .vars = vars, .n_vars = 5,
                                  .table_size = 112, .tasks = tasks, .n_tasks = 2, .init_order = init_order,
                                  .subsystems = subsystems, .n_subsystems = 1, .default_mode = ONK_MODE_DYNAMIC };

static int run(const char *file, char *err, size_t cap)
{
    log_mods[0].str_dflt = file;
    char *argv[] = { (char *)"logtest", NULL };
    FILE *out = tmpfile(), *e = tmpfile();
    int rc = onk_main_io(&prog, 1, argv, out, e);
    rewind(e);
    size_t n = fread(err, 1, cap - 1, e);
    err[n] = 0;
    fclose(out);
    fclose(e);
    return rc;
}

int main(void)
{
    /* Init's own checks, in a context made by hand (no runtime). */
    fake *f = fake_new(logger_N_PORTS, logger_N_MODS, 2, 0.01);
    f->plen[logger_PORT_NDOF] = 1;
    I32(f, logger_PORT_NDOF)[0] = 2;
    f->mstr[logger_MOD_file] = "";
    CHECK(logger_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "modifier 'file' is empty");
    f->mstr[logger_MOD_file] = NULL; /* an unset string modifier reads as "" */
    CHECK(logger_init(&f->c) == ONK_ERR);
    I32(f, logger_PORT_NDOF)[0] = 5;
    f->mstr[logger_MOD_file] = "x.csv";
    CHECK(logger_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=5");
    I32(f, logger_PORT_NDOF)[0] = 2;
    CHECK(logger_init(&f->c) == ONK_ERR); /* the run log is the runtime's */
    CHECK_STR(f->c.errmsg, "needs the runtime");
    CHECK(logger_kill(&f->c) == ONK_OK);
    free(f);

    /* In a program: one row per Cycle, the constant in the metadata. */
    char text[8192], err[4096];
    FILE *old = fopen("unit_log.csv", "w"); /* Init truncates */
    if (old) { fputs("stale content\n", old); fclose(old); }
    CHECK(run("unit_log.csv", err, sizeof err) == ONK_EXIT_DONE);
    slurp("unit_log.csv", text, sizeof text);
    CHECK(strcmp(text, "time,cycle,job[arm],q[0],q[1],q_ref[0],q_ref[1],tau[0],tau[1]\n"
                       "0.000000,0,record,0,-0,0.5,1e+20,0,0\n"  /* src cycles first (init order) */
                       "0.010000,1,record,1,-1,0.5,1e+20,0.333333333333333,0\n"
                       "0.020000,2,record,2,-2,0.5,1e+20,0.666666666666667,0\n") == 0);
    if (strncmp(text, "time,", 5) != 0) printf("  unit_log.csv:\n%s", text);
    slurp("unit_log.csv.json", text, sizeof text);
    CHECK_STR(text, "\"written_by\": \"task log\"");
    CHECK_STR(text, "{\"variable\": \"NDOF\", \"type\": \"int32\", \"unit\": null, \"value\": 2}");
    CHECK_STR(text, "{\"name\": \"tau[1]\", \"variable\": \"tau\", \"element\": 1, \"element_name\": null, "
                    "\"type\": \"double\", \"unit\": \"N*m\"}");
    CHECK_STR(text, "\"from\": \"start\", \"to\": \"record\"");
    CHECK_STR(text, "\"rows\": 3,");
    CHECK_STR(text, "\"complete\": true");

    /* A file that is not a regular file, or cannot be opened: Init fails, with its name. */
    CHECK(run("/dev/full", err, sizeof err) == ONK_EXIT_STARTUP);
    CHECK_STR(err, "task log: init failed: log file /dev/full is a character device, not a regular file");
    CHECK(run("/nonexistent/dir/log.csv", err, sizeof err) == ONK_EXIT_STARTUP);
    CHECK_STR(err, "cannot open log file /nonexistent/dir/log.csv: No such file or directory");
    return fake_report();
}
