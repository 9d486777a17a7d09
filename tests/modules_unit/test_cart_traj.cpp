/* Unit test of modules/cart_traj: a straight quintic line from the tool point
 * at On (checked against MuJoCo) to the goal: endpoints, speed, collinearity,
 * flags, bad modifiers. */
#include "robot_ref.h"

#include "cart_traj.ports.h"

#define TICK_NS 2000000ull

static fake *make(const Robot &r)
{
    fake *f = fake_new(cart_traj_N_PORTS, cart_traj_N_MODS, 3, 0.002);
    put_kin(f, cart_traj_PORT_NDOF, cart_traj_PORT_NKIN, cart_traj_PORT_kin, r);
    f->plen[cart_traj_PORT_q] = (uint32_t)r.n;
    f->plen[cart_traj_PORT_cart_done] = 1;
    f->mval[cart_traj_MOD_duration][0] = 2.0;
    f->mlen[cart_traj_MOD_goal] = 3;
    return f;
}

static double norm3(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

static void test_move(const char *urdf, const double *q0, const double *goal)
{
    Robot r(urdf);
    fake *f = make(r);
    double *x = P(f, cart_traj_PORT_x_ref), *xd = P(f, cart_traj_PORT_xd_ref), *g = P(f, cart_traj_PORT_x_goal);
    uint8_t *done = U8(f, cart_traj_PORT_cart_done);
    CHECK(cart_traj_init(&f->c) == ONK_OK);
    for (int j = 0; j < r.n; j++) P(f, cart_traj_PORT_q)[j] = q0[j];
    for (int i = 0; i < 3; i++) f->mval[cart_traj_MOD_goal][i] = goal[i];
    fake_tick(f, 250, TICK_NS); /* t0 = 0.5 s */
    CHECK(cart_traj_on(&f->c) == ONK_OK);
    for (int j = 0; j < r.n; j++) P(f, cart_traj_PORT_q)[j] = 0; /* later q: no effect */
    double start[3], delta[3];
    r.tool(q0, start);
    for (int i = 0; i < 3; i++) delta[i] = goal[i] - start[i];
    double L = norm3(delta);

    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    for (int i = 0; i < 3; i++) {
        NEAR(x[i], start[i], 1e-12); /* the tool point at q0 */
        NEAR(xd[i], 0, 1e-9);
        NEAR(g[i], goal[i], 0);
    }
    CHECK(done[0] == 0);
    double off_line = 0, peak = 0, max_step = 0, prev[3] = {x[0], x[1], x[2]}, along_prev = 0;
    int forward = 1, early = 0;
    for (unsigned long long n = 251; n < 1250; n++) {
        fake_tick(f, n, TICK_NS);
        CHECK(cart_traj_cycle(&f->c) == ONK_OK);
        double rel[3] = {x[0] - start[0], x[1] - start[1], x[2] - start[2]};
        double c[3] = {rel[1] * delta[2] - rel[2] * delta[1], rel[2] * delta[0] - rel[0] * delta[2],
                       rel[0] * delta[1] - rel[1] * delta[0]};
        off_line = std::fmax(off_line, norm3(c) / L);
        double along = (rel[0] * delta[0] + rel[1] * delta[1] + rel[2] * delta[2]) / L;
        forward &= along >= along_prev - 1e-15;
        along_prev = along;
        double step[3] = {x[0] - prev[0], x[1] - prev[1], x[2] - prev[2]};
        max_step = std::fmax(max_step, norm3(step));
        for (int i = 0; i < 3; i++) prev[i] = x[i];
        peak = std::fmax(peak, norm3(xd));
        early |= done[0];
        if (n == 750) /* s = 0.5 */
            for (int i = 0; i < 3; i++) {
                NEAR(x[i], start[i] + 0.5 * delta[i], 1e-9);
                NEAR(xd[i], 1.875 * delta[i] / 2.0, 1e-6);
            }
    }
    printf("  %s: move of %.4f m: off the line <= %.2e m, peak speed %.5f m/s\n", urdf, L, off_line, peak);
    CHECK(off_line < 1e-12);
    CHECK(forward);
    CHECK(early == 0);
    NEAR(peak, 1.875 * L / 2.0, 1e-6);
    CHECK(max_step <= 1.875 * L / 2.0 * 0.002 + 1e-12);
    fake_tick(f, 1250, TICK_NS); /* t0 + 2 s */
    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    for (int i = 0; i < 3; i++) {
        NEAR(x[i], goal[i], 1e-15);
        NEAR(xd[i], 0, 1e-15);
    }
    fake_tick(f, 4000, TICK_NS);
    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    NEAR(x[2], goal[2], 1e-15);
    CHECK(cart_traj_off(&f->c) == ONK_OK);
    CHECK(done[0] == 0);

    /* a second move starts from the tool point at the new q */
    double q1[ONK_KIN_MAX_JOINTS] = {0}, s1[3];
    for (int j = 0; j < r.n; j++) P(f, cart_traj_PORT_q)[j] = q1[j] = 0.1 * (j + 1);
    r.tool(q1, s1);
    f->mval[cart_traj_MOD_duration][0] = 0.5;
    fake_tick(f, 5000, TICK_NS);
    CHECK(cart_traj_on(&f->c) == ONK_OK);
    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    for (int i = 0; i < 3; i++) NEAR(x[i], s1[i], 1e-12);
    fake_tick(f, 5250, TICK_NS);
    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    NEAR(x[0], goal[0], 1e-15);

    /* the last tick of a move whose time rounds just short of the duration
     * ((2.002 - 0.502) / 1.5 = 1 - 1e-16) is done */
    CHECK(cart_traj_off(&f->c) == ONK_OK);
    f->mval[cart_traj_MOD_duration][0] = 1.5;
    fake_tick(f, 251, TICK_NS);
    CHECK(cart_traj_on(&f->c) == ONK_OK);
    fake_tick(f, 1000, TICK_NS);
    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    fake_tick(f, 1001, TICK_NS);
    CHECK(cart_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    NEAR(x[1], goal[1], 1e-15);

    /* bad modifiers, found by On */
    f->mlen[cart_traj_MOD_goal] = 2;
    CHECK(cart_traj_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "goal has 2 values, a point has 3");
    f->mlen[cart_traj_MOD_goal] = 3;
    f->mval[cart_traj_MOD_duration][0] = -1;
    CHECK(cart_traj_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "duration -1 s is not positive");
    CHECK(cart_traj_error(&f->c) == ONK_ERR);
    CHECK(cart_traj_clear(&f->c) == ONK_OK);
    CHECK(cart_traj_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == nullptr);
    free(f);
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    I32(f, cart_traj_PORT_NDOF)[0] = 2;
    CHECK(cart_traj_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin describes 3 joints, NDOF is 2");
    CHECK(cart_traj_kill(&f->c) == ONK_OK);
    free(f);
    f = make(r);
    P(f, cart_traj_PORT_kin)[1] = 0;
    CHECK(cart_traj_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "needs a URDF model");
    free(f);
}

int main()
{
    test_init_failures();
    const double q3[3] = {0.3, 0.6, 0.9}, goal3[3] = {0.35, 0.1, 0.45};
    test_move(ARM3, q3, goal3);
    const double q6[6] = {0.2, -0.4, 0.7, 0.1, 0.5, -0.3}, goal6[3] = {0.25, -0.25, 0.35};
    test_move(ARM6, q6, goal6);
    return fake_report();
}
