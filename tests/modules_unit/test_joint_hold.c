/* Unit test of modules/joint_hold: the pose captured at On is held, at rest. */
#include "fake_ctx.h"
#include "joint_hold.ports.h"

int main(void)
{
    fake *f = fake_new(joint_hold_N_PORTS, joint_hold_N_MODS, 3, 0.002);
    double *q = P(f, joint_hold_PORT_q), *qr = P(f, joint_hold_PORT_q_ref), *qdr = P(f, joint_hold_PORT_qd_ref);
    f->plen[joint_hold_PORT_NDOF] = 1;

    I32(f, joint_hold_PORT_NDOF)[0] = 2; /* disagrees with q[3] */
    CHECK(joint_hold_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=2 but q has 3 elements");
    CHECK(joint_hold_kill(&f->c) == ONK_OK);

    I32(f, joint_hold_PORT_NDOF)[0] = 3;
    CHECK(joint_hold_init(&f->c) == ONK_OK);
    q[0] = -0.4; q[1] = 0.7; q[2] = 1.9;
    CHECK(joint_hold_on(&f->c) == ONK_OK);
    q[0] = 0.0; q[1] = 0.9; q[2] = -3; /* the arm moves: the reference does not */
    qdr[0] = qdr[1] = qdr[2] = 3;     /* stale values on the port are overwritten */
    for (int k = 0; k < 3; k++) {
        CHECK(joint_hold_cycle(&f->c) == ONK_OK);
        NEAR(qr[0], -0.4, 0); NEAR(qr[1], 0.7, 0); NEAR(qr[2], 1.9, 0);
        NEAR(qdr[0], 0, 0); NEAR(qdr[1], 0, 0); NEAR(qdr[2], 0, 0);
    }
    CHECK(joint_hold_off(&f->c) == ONK_OK);
    /* a new On captures the new pose */
    CHECK(joint_hold_on(&f->c) == ONK_OK);
    CHECK(joint_hold_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], 0.0, 0); NEAR(qr[1], 0.9, 0); NEAR(qr[2], -3, 0);
    CHECK(joint_hold_error(&f->c) == ONK_ERR);
    CHECK(joint_hold_clear(&f->c) == ONK_OK);
    CHECK(joint_hold_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
    return fake_report();
}
