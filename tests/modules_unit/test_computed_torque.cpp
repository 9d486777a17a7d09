/* Unit test of modules/computed_torque: tau = M(q) a + C(q, qd) qd [+ g(q)] + D qd
 * with a = qdd_ref + kp e + kd ed, against MuJoCo's mass matrix and bias
 * forces for the same URDF; q_err; the closed loop on MuJoCo. */
#include "robot_ref.h"

#include "computed_torque.defaults.h"
#include "computed_torque.ports.h"

static fake *make(const Robot &r)
{
    fake *f = fake_new(computed_torque_N_PORTS, computed_torque_N_MODS, (uint32_t)r.n, 0.002);
    put_kin(f, computed_torque_PORT_NDOF, computed_torque_PORT_NKIN, computed_torque_PORT_kin, r);
    f->plen[computed_torque_PORT_q_err] = 1;
    f->mval[computed_torque_MOD_kp][0] = computed_torque_DEFAULT_kp;
    f->mval[computed_torque_MOD_kd][0] = computed_torque_DEFAULT_kd;
    f->mval[computed_torque_MOD_gravity][0] = computed_torque_DEFAULT_gravity;
    return f;
}

static void test_against_mujoco(const char *urdf, int configs)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r);
    CHECK(computed_torque_init(&f->c) == ONK_OK);
    CHECK(computed_torque_on(&f->c) == ONK_OK);
    double *q = P(f, computed_torque_PORT_q), *qd = P(f, computed_torque_PORT_qd);
    double *qr = P(f, computed_torque_PORT_q_ref), *qdr = P(f, computed_torque_PORT_qd_ref);
    double *qddr = P(f, computed_torque_PORT_qdd_ref), *tau = P(f, computed_torque_PORT_tau);
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-1, 1);
    int ok_g = 1, ok_nog = 1, ok_err = 1;
    double worst = 0, damping_seen = 0;
    for (int c = 0; c < configs; c++) {
        r.random_q(rng, q);
        double emax = 0;
        for (int j = 0; j < n; j++) {
            qd[j] = 2 * u(rng);
            qr[j] = q[j] + 0.1 * u(rng);
            qdr[j] = qd[j] + 0.5 * u(rng);
            qddr[j] = 3 * u(rng);
            emax = std::fmax(emax, std::fabs(qr[j] - q[j]));
        }
        double kp = c % 3 == 0 ? computed_torque_DEFAULT_kp : 100.0 * (c % 7), kd = c % 3 == 0 ? computed_torque_DEFAULT_kd : 3.0 * (c % 5);
        f->mval[computed_torque_MOD_kp][0] = kp;
        f->mval[computed_torque_MOD_kd][0] = kd;
        double a[ONK_KIN_MAX_JOINTS], bias[ONK_KIN_MAX_JOINTS], bias0[ONK_KIN_MAX_JOINTS], gq[ONK_KIN_MAX_JOINTS];
        double M[ONK_KIN_MAX_JOINTS * ONK_KIN_MAX_JOINTS];
        for (int j = 0; j < n; j++) a[j] = qddr[j] + kp * (qr[j] - q[j]) + kd * (qdr[j] - qd[j]);
        r.dynamics(q, nullptr, gq, nullptr);
        r.dynamics(q, qd, bias, M);
        for (int j = 0; j < n; j++) bias0[j] = bias[j] - gq[j]; /* C(q, qd) qd alone */
        for (int pass = 0; pass < 2; pass++) {
            f->mval[computed_torque_MOD_gravity][0] = pass == 0 ? 1.0 : 0.0;
            CHECK(computed_torque_cycle(&f->c) == ONK_OK);
            for (int j = 0; j < n; j++) {
                double want = (pass == 0 ? bias[j] : bias0[j]) + r.m->dof_damping[j] * qd[j];
                for (int k = 0; k < n; k++) want += M[j * n + k] * a[k];
                int ok = close_rel(tau[j], want, 1e-6, 1e-3);
                (pass == 0 ? ok_g : ok_nog) &= ok;
                worst = std::fmax(worst, std::fabs(tau[j] - want) / std::fmax(std::fabs(want), 1e-3));
            }
            ok_err &= P(f, computed_torque_PORT_q_err)[0] == emax;
        }
        for (int j = 0; j < n; j++) damping_seen = std::fmax(damping_seen, r.m->dof_damping[j]);
    }
    printf("  %s: %d states: tau vs M a + qfrc_bias + D qd (MuJoCo), max relative difference %.2e\n", urdf,
           configs, worst);
    CHECK(damping_seen > 0); /* the URDF's damping counts: D qd is part of the check */
    CHECK(ok_g);
    CHECK(ok_nog);
    CHECK(ok_err);
    /* A NaN measurement (a diverged simulation, a broken sensor): Cycle
     * returns, either an error with a message or OK with q_err NaN (never a
     * small error); it must not crash the program. */
    q[0] = NAN;
    const int no_crash_1 = in_child("computed_torque_cycle with q[0] = NaN", [&] {
        int rc = computed_torque_cycle(&f->c);
        printf("  q[0] = NaN -> %s \"%s\", q_err %g\n", rc == ONK_OK ? "OK" : "ERR", f->c.errmsg,
               P(f, computed_torque_PORT_q_err)[0]);
        return rc == ONK_OK ? std::isnan(P(f, computed_torque_PORT_q_err)[0]) : f->c.errmsg[0] != 0;
    });
    CHECK(no_crash_1);
    q[0] = 0.1;
    qd[1] = INFINITY;
    const int no_crash_2 = in_child("computed_torque_cycle with qd[1] = inf", [&] {
        int rc = computed_torque_cycle(&f->c);
        printf("  qd[1] = inf -> %s \"%s\"\n", rc == ONK_OK ? "OK" : "ERR", f->c.errmsg);
        return rc == ONK_OK || f->c.errmsg[0] != 0;
    });
    CHECK(no_crash_2);
    qd[1] = 0;
    CHECK(computed_torque_cycle(&f->c) == ONK_OK);
    CHECK(computed_torque_off(&f->c) == ONK_OK);
    CHECK(computed_torque_error(&f->c) == ONK_ERR);
    CHECK(computed_torque_clear(&f->c) == ONK_OK);
    CHECK(computed_torque_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == nullptr);
    free(f);
}

/* Closed loop on MuJoCo's simulation of the same URDF (joint damping, 500 Hz,
 * Euler): the error obeys e'' + kd e' + kp e = 0, so a step of 0.1 rad is
 * followed within a few percent of the ideal response and ends at zero. */
static void test_closed_loop(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    CHECK(computed_torque_init(&f->c) == ONK_OK);
    double *q = P(f, computed_torque_PORT_q), *qd = P(f, computed_torque_PORT_qd);
    double *qr = P(f, computed_torque_PORT_q_ref), *tau = P(f, computed_torque_PORT_tau);
    double q0[3] = {0.3, 0.5, 0.8};
    for (int j = 0; j < 3; j++) {
        r.d->qpos[j] = q0[j];
        r.d->qvel[j] = 0;
        qr[j] = q0[j] + 0.1;
    }
    mj_forward(r.m, r.d);
    double kp = 400, kd = 40; /* critically damped, omega = 20 rad/s */
    double worst = 0, e_end = 0;
    for (int k = 0; k <= 500; k++) {
        double t = k * 0.002;
        for (int j = 0; j < 3; j++) { q[j] = r.d->qpos[j]; qd[j] = r.d->qvel[j]; }
        double ideal = 0.1 * (1 + 20 * t) * std::exp(-20 * t); /* e(t) of the critically damped loop */
        for (int j = 0; j < 3; j++) worst = std::fmax(worst, std::fabs((qr[j] - q[j]) - ideal));
        CHECK(computed_torque_cycle(&f->c) == ONK_OK);
        for (int j = 0; j < 3; j++) r.d->qfrc_applied[j] = tau[j];
        mj_step(r.m, r.d);
    }
    (void)kp;
    (void)kd;
    for (int j = 0; j < 3; j++) e_end = std::fmax(e_end, std::fabs(qr[j] - r.d->qpos[j]));
    printf("  closed loop on MuJoCo: |e - ideal| <= %.2e rad over 1 s, final |e| %.2e rad\n", worst, e_end);
    CHECK(worst < 0.01 * 0.1 * 3); /* within 3%% of the step: discretization only */
    CHECK(e_end < 1e-5);
    CHECK(computed_torque_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    P(f, computed_torque_PORT_kin)[0] = 0;
    CHECK(computed_torque_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "not a version 2 kinematic table");
    CHECK(computed_torque_kill(&f->c) == ONK_OK);
    free(f);
    f = make(r);
    f->plen[computed_torque_PORT_kin] = r.len + 1;
    CHECK(computed_torque_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin has 90 elements, 3 joints need 89");
    free(f);
}

int main()
{
    test_init_failures();
    test_against_mujoco(ARM3, 60);
    test_against_mujoco(ARM6, 60);
    test_closed_loop();
    return fake_report();
}
