/*
 * test_op.inc - unit tests of the operator's commands inside the executive
 * (onika.h, OPERATOR; src/onk_op.c), through the STEP API.  Included by
 * test_main.c, whose harness (CHECK, MK, g_rt) it shares; the endpoint
 * itself (sockets, JSON) has its own tests.
 */

/* An observer that keeps every result and counts operator notes. */
#define OP_MAX_RES 64
static onk_cmd_result op_res[OP_MAX_RES];
static atomic_int op_n_res, op_n_notes;

static void op_result(void *user, const onk_cmd_result *r)
{
    (void)user;
    int i = atomic_fetch_add(&op_n_res, 1);
    if (i < OP_MAX_RES) op_res[i] = *r;
}
static void op_note(void *user, const onk_note *n)
{
    (void)user;
    if (n->kind == ONK_NOTE_OPERATOR) atomic_fetch_add(&op_n_notes, 1);
}
static void op_observe(onk_rt *rt)
{
    atomic_store(&op_n_res, 0);
    atomic_store(&op_n_notes, 0);
    onk_observer o = { .result = op_result, .note = op_note };
    onk_rt_observe(rt, &o);
}

static int op_task(const onk_program *p, const char *name)
{
    for (uint32_t t = 0; t < p->n_tasks; t++)
        if (strcmp(p->tasks[t].name, name) == 0) return (int)t;
    return -1;
}

static onk_cmd op_cmd(const onk_program *p, onk_cmd_kind k, const char *task)
{
    onk_cmd c;
    memset(&c, 0, sizeof c);
    c.kind = k;
    if (task) c.task = (uint32_t)op_task(p, task);
    return c;
}

static void test_op_task_commands(void)
{
    const onk_program *p = &prog_basic;
    MK(rt, p, "");
    op_observe(rt);
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING);
    /* cnt writes n, which fol_before and fol_after read: refused */
    onk_cmd c = op_cmd(p, ONK_CMD_OFF, "cnt");
    c.id = 1;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    /* fol_after's output is read by no one: done */
    c = op_cmd(p, ONK_CMD_OFF, "fol_after");
    c.id = 2;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    /* cnt's step is not live and cnt is on: kept for its next On */
    c = op_cmd(p, ONK_CMD_SET, "cnt");
    c.id = 3;
    c.n_values = 1;
    c.values[0] = 5;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    c = op_cmd(p, ONK_CMD_CLEAR, "cnt");
    c.id = 4;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    CHECK_INT(atomic_load(&op_n_res), 0); /* nothing applied between ticks */
    uint64_t before = onk_rt_cycles(rt, (uint32_t)op_task(p, "fol_after"));
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING);
    CHECK_INT(atomic_load(&op_n_res), 4);
    CHECK_INT(op_res[0].status, ONK_CMDR_REFUSED);
    CHECK_HAS(op_res[0].why, "reads n, which cnt writes");
    CHECK_INT(op_res[0].tick, 1);        /* applied at the start of tick 1 */
    CHECK_INT(op_res[0].queued_tick, 1); /* queued when 1 tick had run */
    CHECK_INT(op_res[1].status, ONK_CMDR_DONE);
    CHECK_INT(op_res[1].state, ONK_TS_OFF);
    CHECK_INT(onk_rt_task_state(rt, (uint32_t)op_task(p, "fol_after")), ONK_TS_OFF);
    CHECK_INT(onk_rt_cycles(rt, (uint32_t)op_task(p, "fol_after")), before); /* off from this tick on */
    CHECK_INT(op_res[2].status, ONK_CMDR_DEFERRED);
    CHECK_INT(op_res[3].status, ONK_CMDR_REFUSED);
    CHECK_HAS(op_res[3].why, "not in error");
    CHECK_INT(atomic_load(&op_n_notes), 4);
    /* the kept step is not in effect: n still counts by 1 */
    int64_t n0 = *(const int64_t *)onk_rt_var(rt, BV_N);
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING);
    CHECK_INT(*(const int64_t *)onk_rt_var(rt, BV_N), n0 + 1);
    /* on: a task of the job */
    c = op_cmd(p, ONK_CMD_ON, "fol_after");
    c.id = 5;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING);
    CHECK_INT(op_res[4].status, ONK_CMDR_DONE);
    CHECK_INT(onk_rt_task_state(rt, (uint32_t)op_task(p, "fol_after")), ONK_TS_ON);
    onk_task_status st;
    onk_rt_task_status(rt, (uint32_t)op_task(p, "cnt"), &st);
    CHECK_INT(st.state, ONK_TS_ON);
    CHECK(st.cycles <= onk_rt_cycles(rt, (uint32_t)op_task(p, "cnt")));  /* published every 16 ticks */
    CHECK(st.cycles + 16 > onk_rt_cycles(rt, (uint32_t)op_task(p, "cnt")));
    CHECK_INT(st.period_ns, 10000000);
    onk_ss_status ss;
    onk_rt_ss_status(rt, 0, &ss);
    CHECK_INT(ss.tick, onk_rt_ticks(rt, 0));
    CHECK_INT(ss.done, 0);
    onk_rt_free(rt);
}

static void test_op_program_commands(void)
{
    const onk_program *p = &prog_basic;
    MK(rt, p, "");
    op_observe(rt);
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    onk_cmd c = op_cmd(p, ONK_CMD_STEP, NULL);
    c.n = 2;
    c.id = 1;
    CHECK_INT(onk_rt_command(rt, &c), 0); /* not paused: refused */
    c = op_cmd(p, ONK_CMD_PAUSE, NULL);
    c.id = 2;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    c = op_cmd(p, ONK_CMD_STEP, NULL);
    c.n = 2;
    c.id = 3;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING); /* the first of the two steps */
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING); /* the second */
    CHECK_INT(onk_rt_ticks(rt, 0), 2);
    CHECK_INT(atomic_load(&op_n_res), 2);    /* the step's result is owed */
    CHECK_INT(op_res[0].status, ONK_CMDR_REFUSED);
    CHECK_HAS(op_res[0].why, "not paused");
    CHECK_INT(op_res[1].status, ONK_CMDR_DONE);
    CHECK(onk_rt_paused(rt));
    c = op_cmd(p, ONK_CMD_RESUME, NULL);
    c.id = 4;
    CHECK_INT(onk_rt_command(rt, &c), 0);
    CHECK_INT(onk_rt_step(rt), ONK_RUNNING);
    CHECK_INT(atomic_load(&op_n_res), 4);
    CHECK_INT(op_res[2].cmd.id, 3);           /* the step, after its 2 instants */
    CHECK_INT(op_res[2].tick, 2);
    CHECK_INT(op_res[3].cmd.id, 4);
    CHECK(!onk_rt_paused(rt));
    CHECK_INT(onk_rt_ticks(rt, 0), 3);
    c = op_cmd(p, ONK_CMD_STOP, NULL);
    CHECK_INT(onk_rt_command(rt, &c), 0);
    CHECK_INT(onk_rt_step(rt), ONK_EXIT_SIGTERM);
    CHECK_INT(onk_rt_ticks(rt, 0), 3);        /* stopped before the next instant */
    onk_rt_free(rt);
    slurp(g_serr, g_err, sizeof g_err);
    CHECK_HAS(g_err, "stopped by the operator at t=0.030000 s");
}

/* Commands sent from another thread while two subsystems run in lockstep:
 * every one applied or refused, none lost (and, under TSan, no race). */
typedef struct { onk_rt *rt; const onk_program *p; int sent; } op_sender;
static void *op_send(void *arg)
{
    op_sender *s = arg;
    for (int i = 0; i < 400; i++) {
        onk_cmd c = op_cmd(s->p, ONK_CMD_SET, NULL);
        c.task = (uint32_t)(i % (int)s->p->n_tasks);
        c.n_values = 1;
        c.values[0] = 1;
        c.id = (uint64_t)i;
        if (s->p->tasks[c.task].n_modifiers == 0) c.kind = ONK_CMD_CLEAR; /* refused: not in error */
        int r = onk_rt_command(s->rt, &c);
        if (r >= 0) s->sent++;
        onk_task_status st;
        onk_rt_task_status(s->rt, c.task, &st);
        onk_ss_status ss;
        onk_rt_ss_status(s->rt, 0, &ss);
        struct timespec us = { 0, 20000 };
        nanosleep(&us, NULL);
    }
    return NULL;
}

static void test_op_commands_while_running(void)
{
    const onk_program *p = &prog_lockstep;
    MK(rt, p, "--duration 30");
    op_observe(rt);
    CHECK_INT(onk_rt_start(rt), ONK_RUNNING);
    op_sender s = { rt, p, 0 };
    pthread_t th;
    pthread_create(&th, NULL, op_send, &s);
    int rc = onk_rt_run(rt);
    pthread_join(th, NULL);
    CHECK(rc == ONK_EXIT_DONE || rc == ONK_EXIT_DURATION);
    /* the ones queued after a subsystem stopped ticking stay queued: every
     * other one has its result */
    CHECK(atomic_load(&op_n_res) > 0);
    CHECK(atomic_load(&op_n_res) <= s.sent);
    onk_rt_free(rt);
}
