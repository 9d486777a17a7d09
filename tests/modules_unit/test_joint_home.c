/* Unit test of modules/joint_home: quintic move from q at On to q_home (the
 * robot's start pose), clamped to the limits; the move law itself is
 * joint_traj's (modules/common/onika_move.h, tested in test_joint_traj.c). */
#include "fake_ctx.h"
#include "joint_home.ports.h"

#define TICK_NS 2000000ull /* 500 Hz */

static fake *make(uint32_t n)
{
    fake *f = fake_new(joint_home_N_PORTS, joint_home_N_MODS, n, 0.002);
    f->plen[joint_home_PORT_NDOF] = f->plen[joint_home_PORT_traj_done] = 1;
    I32(f, joint_home_PORT_NDOF)[0] = (int32_t)n;
    for (uint32_t j = 0; j < n; j++) {
        P(f, joint_home_PORT_q_min)[j] = -3;
        P(f, joint_home_PORT_q_max)[j] = -0.07; /* the Panda's joint 4: zero is outside its range */
    }
    f->mval[joint_home_MOD_duration][0] = 1.0;
    return f;
}

static void test_init(void)
{
    fake *f = make(3);
    f->plen[joint_home_PORT_q_home] = 2; /* disagrees with q's length */
    CHECK(joint_home_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "q_home 2");
    CHECK(joint_home_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

static void test_home(void)
{
    fake *f = make(2);
    double *q = P(f, joint_home_PORT_q), *home = P(f, joint_home_PORT_q_home);
    double *qr = P(f, joint_home_PORT_q_ref), *qdr = P(f, joint_home_PORT_qd_ref);
    uint8_t *done = U8(f, joint_home_PORT_traj_done);
    home[0] = -2.356, home[1] = 0.5; /* the second outside [q_min, q_max]: clamped to -0.07 */
    CHECK(joint_home_init(&f->c) == ONK_OK);
    q[0] = -1.0, q[1] = -1.5;
    fake_tick(f, 100, TICK_NS); /* t0 = 0.2 s */
    CHECK(joint_home_on(&f->c) == ONK_OK);
    CHECK(joint_home_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], -1.0, 1e-12); NEAR(qr[1], -1.5, 1e-12);
    CHECK(done[0] == 0);
    fake_tick(f, 350, TICK_NS); /* s = 0.5: half way, at the peak speed 1.875 delta / T */
    CHECK(joint_home_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], -1.0 + 0.5 * (-1.356), 1e-8); /* 1e-9 s of slack */
    NEAR(qdr[0], -1.356 * 1.875, 1e-6);
    NEAR(qr[1], -1.5 + 0.5 * 1.43, 1e-8);
    CHECK(done[0] == 0);
    fake_tick(f, 600, TICK_NS); /* t0 + T: there, at rest, done */
    CHECK(joint_home_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], -2.356, 1e-15); NEAR(qr[1], -0.07, 1e-15);
    NEAR(qdr[0], 0, 1e-15);
    CHECK(done[0] == 1);
    CHECK(joint_home_off(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    f->mval[joint_home_MOD_duration][0] = -1;
    CHECK(joint_home_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "not positive");
    CHECK(joint_home_error(&f->c) == ONK_ERR);
    CHECK(joint_home_clear(&f->c) == ONK_OK);
    CHECK(joint_home_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

int main(void)
{
    test_init();
    test_home();
    return fake_report();
}
