/* Unit test of modules/joint_traj: quintic move from q at On to the clamped goal. */
#include "fake_ctx.h"
#include "joint_traj.ports.h"

#define TICK_NS 2000000ull /* 500 Hz */

static fake *make(uint32_t n)
{
    fake *f = fake_new(joint_traj_N_PORTS, joint_traj_N_MODS, n, 0.002);
    f->plen[joint_traj_PORT_NDOF] = f->plen[joint_traj_PORT_traj_done] = 1;
    I32(f, joint_traj_PORT_NDOF)[0] = (int32_t)n;
    for (uint32_t j = 0; j < n; j++) {
        P(f, joint_traj_PORT_q_min)[j] = -1;
        P(f, joint_traj_PORT_q_max)[j] = 1;
    }
    f->mval[joint_traj_MOD_duration][0] = 2.0;
    return f;
}

static double blend(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }

static void test_init(void)
{
    fake *f = make(3);
    I32(f, joint_traj_PORT_NDOF)[0] = 4; /* disagrees with q's length */
    CHECK(joint_traj_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=4");
    CHECK(joint_traj_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

static void test_move(void)
{
    fake *f = make(3);
    double *q = P(f, joint_traj_PORT_q), *qr = P(f, joint_traj_PORT_q_ref), *qdr = P(f, joint_traj_PORT_qd_ref);
    uint8_t *done = U8(f, joint_traj_PORT_traj_done);
    CHECK(joint_traj_init(&f->c) == ONK_OK);
    CHECK(f->c.state != NULL);
    q[0] = 0.2; q[1] = -0.3; q[2] = 0.5;
    f->mlen[joint_traj_MOD_goal] = 3;
    f->mval[joint_traj_MOD_goal][0] = 0.6;
    f->mval[joint_traj_MOD_goal][1] = -5;  /* clamped to q_min = -1 */
    f->mval[joint_traj_MOD_goal][2] = 0.5; /* already there */
    fake_tick(f, 500, TICK_NS);            /* t0 = 1 s */
    CHECK(joint_traj_on(&f->c) == ONK_OK);
    q[0] = 0.9; /* the measured q after On does not move the start */

    /* First cycle at t0: the start, at rest. */
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], 0.2, 1e-12); NEAR(qr[1], -0.3, 1e-12); NEAR(qr[2], 0.5, 0);
    NEAR(qdr[0], 0, 1e-9); NEAR(qdr[1], 0, 1e-9);
    CHECK(done[0] == 0);

    /* Sampled every tick: continuity of q_ref, qd_ref = d q_ref / dt,
     * monotonic, peak speed 1.875 delta / T at the middle, within limits. */
    double prev_q = qr[0], prev_qd = qdr[0], max_jump = 0, max_dq_err = 0, max_acc = 0, peak = 0;
    int monotonic = 1, within = 1, done_early = 0;
    for (unsigned long long n = 501; n < 1500; n++) {
        fake_tick(f, n, TICK_NS);
        CHECK(joint_traj_cycle(&f->c) == ONK_OK);
        double dq = qr[0] - prev_q;
        max_jump = fmax(max_jump, fabs(dq));
        /* the central value of qd over the step equals the mean of the two ends to O(dt^2) */
        max_dq_err = fmax(max_dq_err, fabs(dq / 0.002 - 0.5 * (qdr[0] + prev_qd)));
        max_acc = fmax(max_acc, fabs(qdr[0] - prev_qd) / 0.002);
        monotonic &= dq >= -1e-15 && qr[1] <= -0.3 + 1e-15;
        within &= qr[1] >= -1.0 - 1e-15 && qr[0] <= 0.6 + 1e-15;
        peak = fmax(peak, qdr[0]);
        done_early |= done[0];
        if (n == 1000) { /* s = 0.5 */
            NEAR(qr[0], 0.4, 1e-9);
            NEAR(qr[1], -0.65, 1e-9);
            NEAR(qr[2], 0.5, 0);
            NEAR(qdr[0], 0.4 * 1.875 / 2.0, 1e-6);
            NEAR(qdr[1], -0.7 * 1.875 / 2.0, 1e-6);
        }
        if (n == 700) { /* s = 0.2 */
            NEAR(qr[0], 0.2 + 0.4 * blend(0.2), 1e-9);
        }
        prev_q = qr[0];
        prev_qd = qdr[0];
    }
    CHECK(max_jump < 0.4 * 1.875 * 0.002 / 2.0 + 1e-9); /* no step larger than the peak speed allows */
    CHECK(max_dq_err < 1e-5);
    /* quintic: peak acceleration 10/sqrt(3) delta / T^2 = 0.577 rad/s^2 for delta 0.4, T 2 */
    CHECK(max_acc < 0.4 * 5.7735 / 4.0 * 1.01);
    NEAR(peak, 0.4 * 1.875 / 2.0, 1e-6);
    CHECK(monotonic);
    CHECK(within);
    CHECK(done_early == 0);

    /* Last tick of the move, t = t0 + T from integer nanoseconds: done, at the goal, at rest. */
    fake_tick(f, 1500, TICK_NS);
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    NEAR(qr[0], 0.6, 1e-15); NEAR(qr[1], -1.0, 1e-15); NEAR(qr[2], 0.5, 0);
    NEAR(qdr[0], 0, 1e-15); NEAR(qdr[1], 0, 1e-15);
    fake_tick(f, 5000, TICK_NS); /* long after: stays there */
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], 0.6, 1e-15);
    CHECK(done[0] == 1);

    /* Off clears the flag; the next On starts from the new q. */
    CHECK(joint_traj_off(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    q[0] = q[1] = q[2] = 0.25;
    f->mlen[joint_traj_MOD_goal] = 1; /* one value for every joint */
    f->mval[joint_traj_MOD_goal][0] = 7.0; /* clamped to q_max = 1 */
    f->mval[joint_traj_MOD_duration][0] = 0.5;
    fake_tick(f, 6000, TICK_NS);
    CHECK(joint_traj_on(&f->c) == ONK_OK);
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    NEAR(qr[2], 0.25, 1e-12);
    CHECK(done[0] == 0);
    fake_tick(f, 6125, TICK_NS); /* s = 0.5 */
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < 3; j++) NEAR(qr[j], 0.625, 1e-8); /* 1e-9 s of slack */
    fake_tick(f, 6250, TICK_NS);
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < 3; j++) NEAR(qr[j], 1.0, 1e-15);
    CHECK(done[0] == 1);

    /* The last tick of a move whose time, from integer nanoseconds, rounds
     * just short of the duration ((2.002 - 0.502) / 1.5 = 1 - 1e-16) is done. */
    CHECK(joint_traj_off(&f->c) == ONK_OK);
    f->mval[joint_traj_MOD_duration][0] = 1.5;
    f->mval[joint_traj_MOD_goal][0] = 0.0;
    fake_tick(f, 251, TICK_NS);
    CHECK(joint_traj_on(&f->c) == ONK_OK);
    fake_tick(f, 1000, TICK_NS);
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    fake_tick(f, 1001, TICK_NS);
    CHECK(joint_traj_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    for (int j = 0; j < 3; j++) NEAR(qr[j], 0.0, 1e-15);

    /* Bad modifiers: reported by On. */
    f->mlen[joint_traj_MOD_goal] = 2;
    CHECK(joint_traj_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "goal has 2 values");
    CHECK(joint_traj_error(&f->c) == ONK_ERR);
    f->mlen[joint_traj_MOD_goal] = 3;
    f->mval[joint_traj_MOD_duration][0] = 0;
    CHECK(joint_traj_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "not positive");
    CHECK(joint_traj_clear(&f->c) == ONK_OK);
    CHECK(joint_traj_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    CHECK(joint_traj_kill(&f->c) == ONK_OK); /* twice: harmless */
    free(f);
}

int main(void)
{
    test_init();
    test_move();
    return fake_report();
}
