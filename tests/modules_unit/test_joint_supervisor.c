/* Unit test of modules/joint_supervisor: a quiet run passes; each symptom fails with the joint named. */
#include "fake_ctx.h"
#include "../../modules/common/onika_kin.h"
#include "joint_supervisor.ports.h"

enum { N = 3, WIN = 20 };

static fake *make(void)
{
    fake *f = fake_new(joint_supervisor_N_PORTS, joint_supervisor_N_MODS, N, 0.002);
    f->plen[joint_supervisor_PORT_NDOF] = 1;
    I32(f, joint_supervisor_PORT_NDOF)[0] = N;
    for (int j = 0; j < N; j++) {
        P(f, joint_supervisor_PORT_q_min)[j] = -2;
        P(f, joint_supervisor_PORT_q_max)[j] = 2;
    }
    f->mval[joint_supervisor_MOD_err_max][0] = 0.5;
    f->mval[joint_supervisor_MOD_tau_limit][0] = 50;
    f->mval[joint_supervisor_MOD_window][0] = WIN;
    f->mval[joint_supervisor_MOD_sat_share][0] = 0.5;
    f->mval[joint_supervisor_MOD_chatter_share][0] = 0.5;
    f->mval[joint_supervisor_MOD_limit_margin][0] = 0.001;
    f->mval[joint_supervisor_MOD_qd_max][0] = 50;
    f->mval[joint_supervisor_MOD_grace][0] = 0.01;   /* 5 cycles */
    CHECK(joint_supervisor_init(&f->c) == ONK_OK);
    CHECK(joint_supervisor_on(&f->c) == ONK_OK);
    return f;
}

/* Run k cycles, calling set(f, i) before each; the first result that is not ONK_OK, else ONK_OK. */
static int run(fake *f, int k, void (*set)(fake *, int))
{
    for (int i = 0; i < k; i++) {
        fake_tick(f, f->c.tick + 1, 2000000);
        if (set) set(f, i);
        int rc = joint_supervisor_cycle(&f->c);
        if (rc != ONK_OK) return rc;
    }
    return ONK_OK;
}

static void quiet(fake *f, int i) { P(f, joint_supervisor_PORT_tau)[1] = 10.0 + (i % 3); }
static void chatter(fake *f, int i) { P(f, joint_supervisor_PORT_tau)[2] = i % 2 ? 30 : -30; }
static void saturated(fake *f, int i) { (void)i; P(f, joint_supervisor_PORT_tau)[0] = -50; }
static void far(fake *f, int i) { P(f, joint_supervisor_PORT_q_ref)[1] = i > 8 ? 0.7 : 0; }
static void at_limit(fake *f, int i) { P(f, joint_supervisor_PORT_q)[0] = i > 8 ? 1.9995 : 0; }
static void nan_qd(fake *f, int i) { P(f, joint_supervisor_PORT_qd)[2] = i > 8 ? NAN : 0; }
static void early(fake *f, int i) { P(f, joint_supervisor_PORT_q_ref)[0] = i < 4 ? 1.0 : 0; }

static void test_init(void)
{
    fake *f = fake_new(joint_supervisor_N_PORTS, joint_supervisor_N_MODS, 2, 0.002);
    I32(f, joint_supervisor_PORT_NDOF)[0] = 3;
    f->mval[joint_supervisor_MOD_window][0] = WIN;
    CHECK(joint_supervisor_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=3 but q has 2 elements");
    CHECK(joint_supervisor_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_symptoms(void)
{
    struct { void (*set)(fake *, int); const char *msg; } cases[] = {
        {chatter, "joint 2: torque chatters, its sign changed on 1"},
        {saturated, "joint 0: torque at or beyond its limit 50 N*m on 20 of the last 20 cycles (100% > 50%"},
        {far, "joint 1: tracking error 0.7 rad exceeds err_max 0.5 rad"},
        {at_limit, "joint 0: at 1.9995 rad it reaches its limit [-2, 2]"},
        {nan_qd, "joint 2: velocity nan rad/s is not finite"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        fake *f = make();
        CHECK(run(f, 3 * WIN, cases[k].set) == ONK_ERR);
        CHECK_STR(f->c.errmsg, cases[k].msg);
        CHECK(one_line(f->c.errmsg));
        CHECK(joint_supervisor_error(&f->c) == ONK_ERR);   /* no recovery: the job fails or follows on_error */
        CHECK(joint_supervisor_kill(&f->c) == ONK_OK);
        free(f);
    }
}

/* tau_limit 0: each joint's limit is its URDF effort, from a kinematic table
 * (only its header and the effort fields matter here); a torque flipping
 * between its limits is reported as chatter, not as saturation. */
static void bang(fake *f, int i) { P(f, joint_supervisor_PORT_tau)[1] = i % 2 ? 8 : -8; }
static void test_effort_from_kin(void)
{
    fake *f = fake_new(joint_supervisor_N_PORTS, joint_supervisor_N_MODS, N, 0.002);
    double *kin = P(f, joint_supervisor_PORT_kin);
    kin[0] = ONK_KIN_VERSION;
    kin[1] = N;
    for (int j = 0; j < N; j++) kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT] = 4.0 * (j + 1); /* 4, 8, 12 N*m */
    f->plen[joint_supervisor_PORT_NDOF] = f->plen[joint_supervisor_PORT_NKIN] = 1;
    I32(f, joint_supervisor_PORT_NDOF)[0] = N;
    I32(f, joint_supervisor_PORT_NKIN)[0] = ONK_KIN_SIZE(N);
    f->plen[joint_supervisor_PORT_kin] = ONK_KIN_SIZE(N);
    for (int j = 0; j < N; j++) P(f, joint_supervisor_PORT_q_min)[j] = -2, P(f, joint_supervisor_PORT_q_max)[j] = 2;
    f->mval[joint_supervisor_MOD_err_max][0] = 0.5;
    f->mval[joint_supervisor_MOD_tau_limit][0] = 0;
    f->mval[joint_supervisor_MOD_window][0] = WIN;
    f->mval[joint_supervisor_MOD_sat_share][0] = 0.5;
    f->mval[joint_supervisor_MOD_chatter_share][0] = 0.5;
    f->mval[joint_supervisor_MOD_limit_margin][0] = 0.001;
    f->mval[joint_supervisor_MOD_qd_max][0] = 50;
    f->mval[joint_supervisor_MOD_grace][0] = 0.01;
    CHECK(joint_supervisor_init(&f->c) == ONK_OK);
    CHECK(joint_supervisor_on(&f->c) == ONK_OK);
    CHECK(run(f, 3 * WIN, bang) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "joint 1: torque chatters, its sign changed on 19 of the last 20 cycles");
    CHECK(joint_supervisor_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_quiet_and_grace(void)
{
    fake *f = make();
    CHECK(run(f, 5 * WIN, quiet) == ONK_OK);
    /* a large error within the grace time after On is not judged */
    CHECK(joint_supervisor_on(&f->c) == ONK_OK);
    CHECK(run(f, 3 * WIN, early) == ONK_OK);
    /* the window restarts at On: chatter needs a full window again */
    CHECK(joint_supervisor_on(&f->c) == ONK_OK);
    CHECK(run(f, WIN - 1, chatter) == ONK_OK);
    CHECK(run(f, 2, chatter) == ONK_ERR);
    CHECK(joint_supervisor_clear(&f->c) == ONK_OK);
    CHECK(joint_supervisor_kill(&f->c) == ONK_OK);
    free(f);
}

int main(void)
{
    test_init();
    test_symptoms();
    test_effort_from_kin();
    test_quiet_and_grace();
    return fake_report();
}
