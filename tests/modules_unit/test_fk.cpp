/* Unit test of modules/fk: the tool point against MuJoCo, the Jacobian
 * against central finite differences of the module's own x_ee and against
 * MuJoCo's mj_jac, NJAC, Init failures. */
#include "robot_ref.h"

#include "fk.ports.h"

static fake *make(const Robot &r)
{
    fake *f = fake_new(fk_N_PORTS, fk_N_MODS, (uint32_t)r.n, 0.002);
    put_kin(f, fk_PORT_NDOF, fk_PORT_NKIN, fk_PORT_kin, r);
    f->plen[fk_PORT_NJAC] = 1;
    f->plen[fk_PORT_x_ee] = 3;
    f->plen[fk_PORT_J] = 120; /* the variable's capacity during Init */
    return f;
}

/* x_ee from the module at q. */
static void x_at(fake *f, const double *q, int n, double x[3])
{
    for (int j = 0; j < n; j++) P(f, fk_PORT_q)[j] = q[j];
    CHECK(fk_cycle(&f->c) == ONK_OK);
    for (int i = 0; i < 3; i++) x[i] = P(f, fk_PORT_x_ee)[i];
}

static void test_robot(const char *urdf, int configs)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r);
    CHECK(fk_init(&f->c) == ONK_OK);
    CHECK(I32(f, fk_PORT_NJAC)[0] == 3 * n);
    f->plen[fk_PORT_J] = (uint32_t)(3 * n);
    CHECK(fk_on(&f->c) == ONK_OK);

    std::mt19937_64 rng(12345);
    double worst_x = 0, worst_fd = 0, worst_mj = 0;
    for (int c = 0; c < configs; c++) {
        double q[ONK_KIN_MAX_JOINTS], x[3], xm[3], J[3 * ONK_KIN_MAX_JOINTS], Jm[3 * ONK_KIN_MAX_JOINTS];
        r.random_q(rng, q);
        if (c == 0)
            for (int j = 0; j < n; j++) q[j] = 0; /* the initial pose too */
        x_at(f, q, n, x);
        for (int i = 0; i < 3 * n; i++) J[i] = P(f, fk_PORT_J)[i];
        r.tool(q, xm);
        for (int i = 0; i < 3; i++) worst_x = std::fmax(worst_x, std::fabs(x[i] - xm[i]));
        /* finite differences of the module's own x_ee */
        const double h = 1e-6;
        for (int j = 0; j < n; j++) {
            double qp[ONK_KIN_MAX_JOINTS], qm[ONK_KIN_MAX_JOINTS], xp[3], xn[3];
            for (int k = 0; k < n; k++) qp[k] = qm[k] = q[k];
            qp[j] += h;
            qm[j] -= h;
            x_at(f, qp, n, xp);
            x_at(f, qm, n, xn);
            for (int i = 0; i < 3; i++)
                worst_fd = std::fmax(worst_fd, std::fabs(J[i * n + j] - (xp[i] - xn[i]) / (2 * h)));
        }
        r.jacobian(q, Jm);
        for (int i = 0; i < 3 * n; i++) worst_mj = std::fmax(worst_mj, std::fabs(J[i] - Jm[i]));
    }
    printf("  %s: %d configurations: |x_ee - MuJoCo| <= %.2e m, |J - finite differences| <= %.2e, "
           "|J - mj_jac| <= %.2e\n", urdf, configs, worst_x, worst_fd, worst_mj);
    CHECK(worst_x < 1e-9);
    CHECK(worst_fd < 1e-7);
    CHECK(worst_mj < 1e-9);
    CHECK(fk_off(&f->c) == ONK_OK);
    CHECK(fk_error(&f->c) == ONK_ERR);
    CHECK(fk_clear(&f->c) == ONK_OK);
    CHECK(fk_kill(&f->c) == ONK_OK);
    free(f);
}

/* arm3 by hand: upright, and shoulder at +pi/2 with yaw at +pi/2. */
static void test_arm3_by_hand(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    CHECK(fk_init(&f->c) == ONK_OK);
    f->plen[fk_PORT_J] = 9;
    const double *x = P(f, fk_PORT_x_ee), *J = P(f, fk_PORT_J);
    double q0[3] = {0, 0, 0}, x0[3];
    x_at(f, q0, 3, x0);
    NEAR(x[0], 0, 1e-15); NEAR(x[1], 0, 1e-15); NEAR(x[2], 0.815, 1e-12);
    /* yaw moves nothing on its axis; shoulder and elbow swing the tool along +x */
    NEAR(J[0 * 3 + 0], 0, 1e-15); NEAR(J[1 * 3 + 0], 0, 1e-15); NEAR(J[2 * 3 + 0], 0, 1e-15);
    NEAR(J[0 * 3 + 1], 0.595, 1e-12); NEAR(J[0 * 3 + 2], 0.295, 1e-12);
    NEAR(J[2 * 3 + 1], 0, 1e-15);
    double q1[3] = {M_PI / 2, M_PI / 2, 0}, x1[3];
    x_at(f, q1, 3, x1);
    NEAR(x[0], 0, 1e-12); NEAR(x[1], 0.595, 1e-12); NEAR(x[2], 0.22, 1e-12);
    /* the shoulder now lifts the tool: d z / d q1 = -0.595 (rotation about +y turns +x into -z) */
    NEAR(J[2 * 3 + 1], -0.595, 1e-12);
    NEAR(J[0 * 3 + 0], -0.595, 1e-12); /* yaw: the tool at +y moves along -x */
    CHECK(fk_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    f->plen[fk_PORT_J] = 8;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "J holds 8 values, 3 x 3 are needed");
    free(f);
    f = make(r);
    I32(f, fk_PORT_NDOF)[0] = 6;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin describes 3 joints, NDOF is 6");
    free(f);
    f = make(r);
    P(f, fk_PORT_kin)[1] = 0; /* an MJCF robot: no joints */
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "needs a URDF model");
    free(f);
    f = make(r);
    f->plen[fk_PORT_kin] = 3;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "not a version 2 kinematic table");
    free(f);
}

int main()
{
    test_init_failures();
    test_arm3_by_hand();
    test_robot(ARM3, 100);
    test_robot(ARM6, 100);
    return fake_report();
}
