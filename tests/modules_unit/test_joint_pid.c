/* Unit test of modules/joint_pid: PID output, saturation, anti-windup, gains per joint, live gains. */
#include "fake_ctx.h"
#include "joint_pid.ports.h"

static fake *make(uint32_t n, double dt)
{
    fake *f = fake_new(joint_pid_N_PORTS, joint_pid_N_MODS, n, dt);
    f->plen[joint_pid_PORT_NDOF] = f->plen[joint_pid_PORT_q_err] = 1;
    I32(f, joint_pid_PORT_NDOF)[0] = (int32_t)n;
    return f;
}

static void test_init(void)
{
    fake *f = make(2, 0.01);
    I32(f, joint_pid_PORT_NDOF)[0] = 3;
    CHECK(joint_pid_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=3 but q has 2 elements");
    CHECK(joint_pid_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_pd_and_saturation(void)
{
    fake *f = make(2, 0.01);
    double *q = P(f, joint_pid_PORT_q), *qd = P(f, joint_pid_PORT_qd), *qr = P(f, joint_pid_PORT_q_ref);
    double *qdr = P(f, joint_pid_PORT_qd_ref), *tau = P(f, joint_pid_PORT_tau), *qerr = P(f, joint_pid_PORT_q_err);
    CHECK(joint_pid_init(&f->c) == ONK_OK);
    f->mlen[joint_pid_MOD_kp] = 2;
    f->mval[joint_pid_MOD_kp][0] = 100;
    f->mval[joint_pid_MOD_kp][1] = 10;
    f->mval[joint_pid_MOD_kd][0] = 2;   /* one value: every joint */
    f->mval[joint_pid_MOD_ki][0] = 50;
    f->mval[joint_pid_MOD_tau_max][0] = 20;
    CHECK(joint_pid_on(&f->c) == ONK_OK);
    qr[0] = 0.1; q[0] = 0; qd[0] = 1; qdr[0] = 0; /* 100*0.1 + 2*(0-1) = 8 */
    qr[1] = -5; q[1] = 0; qd[1] = 0; qdr[1] = 0;  /* 10*(-5) = -50 -> -20, saturated */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 8, 1e-12);
    NEAR(tau[1], -20, 0);
    NEAR(qerr[0], 5, 0);
    /* second cycle: joint 0 integrated 0.1 * 0.01 -> + 50 * 0.001 */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 8.05, 1e-12);
    NEAR(tau[1], -20, 0);
    /* kd acts on qd_ref - qd */
    qdr[0] = 1.5; /* 10 + 2*0.5 + 50*0.002 = 11.1 */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 11.1, 1e-12);
    /* positive saturation */
    qr[0] = 1.0; qdr[0] = 0; qd[0] = 0; /* 100 + ... > 20 */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 20, 0);
    /* joint 1 was never integrated while saturated: zero error gives zero torque */
    qr[1] = 0;
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[1], 0, 0);
    NEAR(qerr[0], 1.0, 0);
    /* On resets the integral */
    qr[0] = 0.1; qd[0] = 1;
    CHECK(joint_pid_on(&f->c) == ONK_OK);
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 8, 1e-12);
    /* the gains are live: Cycle reads them, so a new kp (set by the
     * operator while the task is on) takes effect at the next Cycle */
    f->mval[joint_pid_MOD_kp][0] = 50;
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 3 + 0.05, 1e-12);             /* 50*0.1 + 2*(0-1) + the integral 50*0.1*0.01 */
    f->mval[joint_pid_MOD_kp][0] = 100;
    CHECK(joint_pid_on(&f->c) == ONK_OK);
    /* a NaN error shows as NaN in q_err */
    q[1] = NAN;
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    CHECK(isnan(qerr[0]));
    CHECK(joint_pid_off(&f->c) == ONK_OK);
    CHECK(joint_pid_error(&f->c) == ONK_ERR);
    CHECK(joint_pid_clear(&f->c) == ONK_OK);
    CHECK(joint_pid_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

/* Anti-windup: 100 saturated cycles leave no integral behind; unsaturated
 * cycles integrate e dt exactly. */
static void test_anti_windup(void)
{
    fake *f = make(3, 0.002);
    double *q = P(f, joint_pid_PORT_q), *qr = P(f, joint_pid_PORT_q_ref), *tau = P(f, joint_pid_PORT_tau);
    CHECK(joint_pid_init(&f->c) == ONK_OK);
    /* gains with 2 values for 3 joints: joint 2 uses the last one */
    f->mlen[joint_pid_MOD_kp] = 2;
    f->mval[joint_pid_MOD_kp][0] = 10;
    f->mval[joint_pid_MOD_kp][1] = 20;
    f->mval[joint_pid_MOD_kd][0] = 0;
    f->mval[joint_pid_MOD_ki][0] = 50;
    f->mlen[joint_pid_MOD_tau_max] = 3;
    f->mval[joint_pid_MOD_tau_max][0] = 20;
    f->mval[joint_pid_MOD_tau_max][1] = 20;
    f->mval[joint_pid_MOD_tau_max][2] = 1000;
    CHECK(joint_pid_on(&f->c) == ONK_OK);
    for (int j = 0; j < 3; j++) { qr[j] = 5; q[j] = 0; }
    for (int k = 0; k < 100; k++) CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 20, 0);
    NEAR(tau[1], 20, 0);
    /* joint 2: kp = 20 (last element), never saturated: 20*5 + 50 * 5 * 0.002 * 99 */
    NEAR(tau[2], 100 + 50 * 5 * 0.002 * 99, 1e-9);
    /* back to a small error: without anti-windup joint 0 would hold 50 * 1.0 = 50 N*m of integral */
    for (int j = 0; j < 3; j++) qr[j] = 0.1;
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 1.0, 1e-12);
    NEAR(tau[1], 2.0, 1e-12);
    /* integrating now: after k more cycles tau = kp e + ki * e * dt * k */
    for (int k = 1; k <= 10; k++) CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 1.0 + 50 * 0.1 * 0.002 * 10, 1e-12);
    /* negative saturation also stops the integration */
    for (int j = 0; j < 3; j++) qr[j] = -5;
    for (int k = 0; k < 50; k++) CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], -20, 0);
    qr[0] = 0;
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 50 * 0.1 * 0.002 * 11, 1e-12); /* only the integral of the unsaturated cycles */
    CHECK(joint_pid_kill(&f->c) == ONK_OK);
    free(f);
}

/* Live gains: kd and tau_max take effect at the next Cycle; a change of ki
 * is bumpless (the integral term keeps its torque, only its growth
 * changes), and ki = 0 holds it until the next On. */
static void test_live_gains(void)
{
    fake *f = make(1, 0.01);
    double *q = P(f, joint_pid_PORT_q), *qd = P(f, joint_pid_PORT_qd), *qr = P(f, joint_pid_PORT_q_ref);
    double *tau = P(f, joint_pid_PORT_tau);
    CHECK(joint_pid_init(&f->c) == ONK_OK);
    f->mval[joint_pid_MOD_kp][0] = 10;
    f->mval[joint_pid_MOD_kd][0] = 0;
    f->mval[joint_pid_MOD_ki][0] = 100;
    f->mval[joint_pid_MOD_tau_max][0] = 100;
    CHECK(joint_pid_on(&f->c) == ONK_OK);
    qr[0] = 0.5; q[0] = 0; qd[0] = 0;
    for (int k = 0; k < 4; k++) CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 5 + 3 * 100 * 0.5 * 0.01, 1e-12);  /* kp e + three cycles of ki e dt: 5 + 1.5 */
    f->mval[joint_pid_MOD_ki][0] = 1000;            /* ten times ki: no jump ... */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 5 + 2.0, 1e-12);                   /* ... the fourth cycle's 0.5 was integrated with the old ki */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 5 + 2.0 + 5.0, 1e-12);             /* ... then 1000 * 0.5 * 0.01 a cycle */
    f->mval[joint_pid_MOD_ki][0] = 0;               /* ki = 0 holds the integral term */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 5 + 12.0, 1e-12);
    f->mval[joint_pid_MOD_tau_max][0] = 4;          /* a lower saturation acts at once */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 4, 0);
    f->mval[joint_pid_MOD_kd][0] = 3;               /* so does kd */
    f->mval[joint_pid_MOD_tau_max][0] = 100;
    qd[0] = 1;
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 5 + 12.0 - 3, 1e-12);
    CHECK(joint_pid_on(&f->c) == ONK_OK);           /* On resets the integral term */
    CHECK(joint_pid_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 5 - 3, 1e-12);
    CHECK(joint_pid_kill(&f->c) == ONK_OK);
    free(f);
}

int main(void)
{
    test_init();
    test_pd_and_saturation();
    test_anti_windup();
    test_live_gains();
    return fake_report();
}
