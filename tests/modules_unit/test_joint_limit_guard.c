/* Unit test of modules/joint_limit_guard: clamping inside the margins, inward velocities kept. */
#include "fake_ctx.h"
#include "joint_limit_guard.ports.h"
#include "onika_kin.h"

enum { N = 5 };

int main(void)
{
    fake *f = fake_new(joint_limit_guard_N_PORTS, joint_limit_guard_N_MODS, N, 0.002);
    f->plen[joint_limit_guard_PORT_NDOF] = f->plen[joint_limit_guard_PORT_limit_active] = 1;
    I32(f, joint_limit_guard_PORT_NDOF)[0] = 4;
    CHECK(joint_limit_guard_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=4 but q_ref has 5 elements");
    I32(f, joint_limit_guard_PORT_NDOF)[0] = N;
    CHECK(joint_limit_guard_init(&f->c) == ONK_OK);
    CHECK(joint_limit_guard_on(&f->c) == ONK_OK);

    double *lo = P(f, joint_limit_guard_PORT_q_min), *hi = P(f, joint_limit_guard_PORT_q_max);
    double *q = P(f, joint_limit_guard_PORT_q_cmd), *qd = P(f, joint_limit_guard_PORT_qd_cmd);
    double *qr = P(f, joint_limit_guard_PORT_q_ref), *qdr = P(f, joint_limit_guard_PORT_qd_ref);
    uint8_t *active = U8(f, joint_limit_guard_PORT_limit_active);
    f->mval[joint_limit_guard_MOD_margin][0] = 0.1;
    for (int j = 0; j < N; j++) { lo[j] = -1; hi[j] = 2; }
    lo[4] = 0.5; hi[4] = 0.6; /* narrower than two margins: the midpoint */

    /* all inside: passed through, flag down */
    q[0] = 0; q[1] = -0.899; q[2] = 1.899; q[3] = 1; q[4] = 0.55;
    for (int j = 0; j < N; j++) qd[j] = 0.3 * (j + 1);
    active[0] = 1;
    CHECK(joint_limit_guard_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < 4; j++) { NEAR(qr[j], q[j], 0); NEAR(qdr[j], qd[j], 0); }
    NEAR(qr[4], 0.55, 1e-15); /* at the midpoint: not clamped */
    CHECK(active[0] == 0);

    /* below lo = -0.9, moving out: clamped, velocity zeroed */
    q[0] = -0.95; qd[0] = -2;
    /* below, moving in: clamped, velocity kept */
    q[1] = -3; qd[1] = 0.5;
    /* above hi = 1.9, moving out: clamped, zeroed */
    q[2] = 1.95; qd[2] = 1;
    /* above, moving in: kept */
    q[3] = 5; qd[3] = -1;
    /* narrow range: anything but the midpoint is clamped to it */
    q[4] = 0.52; qd[4] = -0.1;
    CHECK(joint_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], -0.9, 1e-15); NEAR(qdr[0], 0, 0);
    NEAR(qr[1], -0.9, 1e-15); NEAR(qdr[1], 0.5, 0);
    NEAR(qr[2], 1.9, 1e-15); NEAR(qdr[2], 0, 0);
    NEAR(qr[3], 1.9, 1e-15); NEAR(qdr[3], -1, 0);
    NEAR(qr[4], 0.55, 1e-15); NEAR(qdr[4], 0, 0);
    CHECK(active[0] == 1);

    /* only one joint out: the flag is still raised; back inside: lowered */
    for (int j = 0; j < 4; j++) { q[j] = 0.5; qd[j] = 0; }
    q[4] = 0.55;
    q[2] = 1.91;
    CHECK(joint_limit_guard_cycle(&f->c) == ONK_OK);
    CHECK(active[0] == 1);
    NEAR(qr[2], 1.9, 1e-15);
    q[2] = 1.5;
    CHECK(joint_limit_guard_cycle(&f->c) == ONK_OK);
    CHECK(active[0] == 0);
    NEAR(qr[2], 1.5, 0);

    /* margin 0: the limits themselves */
    f->mval[joint_limit_guard_MOD_margin][0] = 0;
    q[0] = -1; q[1] = -1.0000001;
    CHECK(joint_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], -1, 0); NEAR(qr[1], -1, 0);
    CHECK(active[0] == 1);
    CHECK(joint_limit_guard_off(&f->c) == ONK_OK);
    CHECK(joint_limit_guard_error(&f->c) == ONK_ERR);
    CHECK(joint_limit_guard_clear(&f->c) == ONK_OK);
    CHECK(joint_limit_guard_kill(&f->c) == ONK_OK);
    free(f);

    /* margins per joint type, from kin: joint 1 prismatic (m), the others revolute (rad) */
    f = fake_new(joint_limit_guard_N_PORTS, joint_limit_guard_N_MODS, 3, 0.002);
    f->plen[joint_limit_guard_PORT_NDOF] = f->plen[joint_limit_guard_PORT_NKIN] = 1;
    f->plen[joint_limit_guard_PORT_limit_active] = 1;
    I32(f, joint_limit_guard_PORT_NDOF)[0] = 3;
    double *kin = P(f, joint_limit_guard_PORT_kin);
    f->plen[joint_limit_guard_PORT_kin] = ONK_KIN_SIZE(3);
    kin[0] = ONK_KIN_VERSION;
    kin[1] = 3;
    kin[ONK_KIN_JOINT(1) + ONK_KJ_TYPE] = ONK_KIN_PRISMATIC;
    f->mval[joint_limit_guard_MOD_margin][0] = 0.1;
    f->mval[joint_limit_guard_MOD_margin_prismatic][0] = 0.01;
    CHECK(joint_limit_guard_init(&f->c) == ONK_OK);
    lo = P(f, joint_limit_guard_PORT_q_min); hi = P(f, joint_limit_guard_PORT_q_max);
    q = P(f, joint_limit_guard_PORT_q_cmd); qr = P(f, joint_limit_guard_PORT_q_ref);
    for (int j = 0; j < 3; j++) { lo[j] = -1; hi[j] = 1; q[j] = 2; }
    CHECK(joint_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(qr[0], 0.9, 1e-15); NEAR(qr[1], 0.99, 1e-15); NEAR(qr[2], 0.9, 1e-15);
    CHECK(joint_limit_guard_kill(&f->c) == ONK_OK);
    free(f);
    return fake_report();
}
