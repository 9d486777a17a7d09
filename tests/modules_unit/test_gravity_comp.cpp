/* Unit test of modules/gravity_comp: g(q) on Simbody against MuJoCo's
 * qfrc_bias at zero velocity, by hand for arm3, and the gravity of kin. */
#include "robot_ref.h"

#include "gravity_comp.ports.h"

static fake *make(const Robot &r)
{
    fake *f = fake_new(gravity_comp_N_PORTS, gravity_comp_N_MODS, (uint32_t)r.n, 0.002);
    put_kin(f, gravity_comp_PORT_NDOF, gravity_comp_PORT_NKIN, gravity_comp_PORT_kin, r);
    return f;
}

static void test_against_mujoco(const char *urdf, int configs)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r);
    CHECK(gravity_comp_init(&f->c) == ONK_OK);
    CHECK(f->c.state != nullptr);
    CHECK(gravity_comp_on(&f->c) == ONK_OK);
    std::mt19937_64 rng(99);
    double worst = 0, largest = 0;
    int ok = 1;
    for (int c = 0; c < configs; c++) {
        double q[ONK_KIN_MAX_JOINTS], bias[ONK_KIN_MAX_JOINTS];
        r.random_q(rng, q);
        for (int j = 0; j < n; j++) P(f, gravity_comp_PORT_q)[j] = q[j];
        CHECK(gravity_comp_cycle(&f->c) == ONK_OK);
        r.dynamics(q, nullptr, bias, nullptr);
        for (int j = 0; j < n; j++) {
            double t = P(f, gravity_comp_PORT_tau_g)[j];
            ok &= close_rel(t, bias[j], 1e-6, 1e-3);
            worst = std::fmax(worst, std::fabs(t - bias[j]));
            largest = std::fmax(largest, std::fabs(bias[j]));
        }
    }
    printf("  %s: %d configurations: |tau_g - qfrc_bias| <= %.2e N*m (largest torque %.2f N*m)\n", urdf, configs,
           worst, largest);
    CHECK(ok);
    CHECK(largest > 1.0); /* the configurations did load the joints */
    /* a NaN measurement: an error with a message, or NaN torques; never a crash */
    P(f, gravity_comp_PORT_q)[0] = NAN;
    const int no_crash_1 = in_child("gravity_comp_cycle with q[0] = NaN", [&] {
        int rc = gravity_comp_cycle(&f->c);
        printf("  q[0] = NaN -> %s \"%s\", tau_g[0] %g\n", rc == ONK_OK ? "OK" : "ERR", f->c.errmsg,
               P(f, gravity_comp_PORT_tau_g)[0]);
        return rc == ONK_OK || f->c.errmsg[0] != 0;
    });
    CHECK(no_crash_1);
    P(f, gravity_comp_PORT_q)[0] = 0;
    CHECK(gravity_comp_cycle(&f->c) == ONK_OK);
    CHECK(gravity_comp_off(&f->c) == ONK_OK);
    CHECK(gravity_comp_error(&f->c) == ONK_ERR);
    CHECK(gravity_comp_clear(&f->c) == ONK_OK);
    CHECK(gravity_comp_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == nullptr);
    free(f);
}

/* arm3 by hand: upright, no torque; shoulder at +pi/2 (arm along +x), each
 * joint holds the moment of the masses beyond it: tau = -g * sum m x. */
static void test_arm3_by_hand(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    CHECK(gravity_comp_init(&f->c) == ONK_OK);
    double *q = P(f, gravity_comp_PORT_q), *tau = P(f, gravity_comp_PORT_tau_g);
    CHECK(gravity_comp_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < 3; j++) NEAR(tau[j], 0, 1e-12);
    q[1] = M_PI / 2;
    CHECK(gravity_comp_cycle(&f->c) == ONK_OK);
    /* upper arm 1.01 kg at 0.148514851485 m, forearm 0.61 kg at 0.3 + 0.122950819672, hand 0.2 kg at 0.55 */
    double shoulder = 1.01 * 0.148514851485 + 0.61 * (0.3 + 0.122950819672) + 0.2 * 0.55;
    double elbow = 0.61 * 0.122950819672 + 0.2 * 0.25;
    NEAR(tau[0], 0, 1e-12);
    NEAR(tau[1], -9.81 * shoulder, 1e-9);
    NEAR(tau[2], -9.81 * elbow, 1e-9);
    /* elbow folded back to vertical: only the upper arm and the forearm's offset count */
    q[2] = -M_PI / 2;
    CHECK(gravity_comp_cycle(&f->c) == ONK_OK);
    NEAR(tau[2], 0, 1e-12);
    NEAR(tau[1], -9.81 * (1.01 * 0.148514851485 + 0.81 * 0.3), 1e-9);
    CHECK(gravity_comp_kill(&f->c) == ONK_OK);
    free(f);

    /* the gravity of kin[2..4] (the robot interface writes its simulator's) */
    fake *g = make(r);
    P(g, gravity_comp_PORT_kin)[4] = -1.62; /* on the Moon */
    CHECK(gravity_comp_init(&g->c) == ONK_OK);
    P(g, gravity_comp_PORT_q)[1] = M_PI / 2;
    CHECK(gravity_comp_cycle(&g->c) == ONK_OK);
    NEAR(P(g, gravity_comp_PORT_tau_g)[1], -1.62 * shoulder, 1e-9);
    CHECK(gravity_comp_kill(&g->c) == ONK_OK);
    free(g);
    g = make(r);
    P(g, gravity_comp_PORT_kin)[4] = 0;
    P(g, gravity_comp_PORT_kin)[2] = 9.81; /* along +x: the upright arm is loaded */
    CHECK(gravity_comp_init(&g->c) == ONK_OK);
    CHECK(gravity_comp_cycle(&g->c) == ONK_OK);
    NEAR(P(g, gravity_comp_PORT_tau_g)[1], -9.81 * (1.01 * 0.148514851485 + 0.61 * (0.3 + 0.122950819672) + 0.2 * 0.55), 1e-9);
    CHECK(gravity_comp_kill(&g->c) == ONK_OK);
    free(g);
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    P(f, gravity_comp_PORT_kin)[1] = 0;
    CHECK(gravity_comp_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "the robot interface supplies no kinematic parameters (it needs a URDF model)");
    CHECK(gravity_comp_kill(&f->c) == ONK_OK);
    free(f);
    f = make(r);
    I32(f, gravity_comp_PORT_NDOF)[0] = 6;
    CHECK(gravity_comp_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin describes 3 joints, NDOF is 6");
    free(f);
}

int main()
{
    test_init_failures();
    test_arm3_by_hand();
    test_against_mujoco(ARM3, 100);
    test_against_mujoco(ARM6, 100);
    return fake_report();
}
