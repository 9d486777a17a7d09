/* Unit test of modules/torque_limit_guard: saturation to scale * effort from kin, NaN refused. */
#include "fake_ctx.h"
#include "onika_kin.h"
#include "torque_limit_guard.ports.h"

/* A kinematic table of n joints, only the effort limits filled in. */
static fake *make(int n, const double *effort)
{
    fake *f = fake_new(torque_limit_guard_N_PORTS, torque_limit_guard_N_MODS, (uint32_t)n, 0.002);
    f->plen[torque_limit_guard_PORT_NDOF] = f->plen[torque_limit_guard_PORT_NKIN] = 1;
    f->plen[torque_limit_guard_PORT_tau_saturated] = 1;
    f->plen[torque_limit_guard_PORT_kin] = ONK_KIN_SIZE(n);
    I32(f, torque_limit_guard_PORT_NDOF)[0] = n;
    I32(f, torque_limit_guard_PORT_NKIN)[0] = ONK_KIN_SIZE(n);
    double *kin = P(f, torque_limit_guard_PORT_kin);
    kin[0] = ONK_KIN_VERSION;
    kin[1] = n;
    kin[4] = -9.81;
    for (int j = 0; j < n; j++) kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT] = effort[j];
    f->mval[torque_limit_guard_MOD_scale][0] = 1.0;
    return f;
}

static void init_fails(fake *f, const char *want)
{
    CHECK(torque_limit_guard_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, want);
    CHECK(torque_limit_guard_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

int main(void)
{
    const double effort[4] = {20, 30, 0, 15};

    /* Init refuses tables that do not fit */
    fake *f = make(3, effort);
    P(f, torque_limit_guard_PORT_kin)[0] = ONK_KIN_VERSION + 1;
    init_fails(f, "not a version 2 kinematic table");
    f = make(3, effort);
    P(f, torque_limit_guard_PORT_kin)[1] = 0;
    init_fails(f, "supplies no kinematic parameters (it needs a URDF model)");
    f = make(3, effort);
    I32(f, torque_limit_guard_PORT_NDOF)[0] = 4;
    init_fails(f, "kin describes 3 joints, NDOF is 4");
    f = make(3, effort);
    f->plen[torque_limit_guard_PORT_kin] = 85;
    init_fails(f, "kin has 85 elements, 3 joints need 89");

    f = make(4, effort);
    double *cmd = P(f, torque_limit_guard_PORT_tau_cmd), *tau = P(f, torque_limit_guard_PORT_tau);
    uint8_t *sat = U8(f, torque_limit_guard_PORT_tau_saturated);
    CHECK(torque_limit_guard_init(&f->c) == ONK_OK);
    CHECK(torque_limit_guard_on(&f->c) == ONK_OK);
    /* within limits: passed through, flag down */
    cmd[0] = 19.9; cmd[1] = -30; cmd[2] = 1e6; cmd[3] = -3;
    sat[0] = 1;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 19.9, 0); NEAR(tau[1], -30, 0); NEAR(tau[2], 1e6, 0); NEAR(tau[3], -3, 0);
    CHECK(sat[0] == 0);
    /* over the limits, both signs: clamped, flag up; effort 0 = no limit */
    cmd[0] = 25; cmd[1] = -31; cmd[2] = -1e9; cmd[3] = 15.0000001;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 20, 0); NEAR(tau[1], -30, 0); NEAR(tau[2], -1e9, 0); NEAR(tau[3], 15, 0);
    CHECK(sat[0] == 1);
    /* scale: a fraction of each limit */
    f->mval[torque_limit_guard_MOD_scale][0] = 0.5;
    cmd[0] = 12; cmd[1] = 14; cmd[2] = 5; cmd[3] = -7;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 10, 0); NEAR(tau[1], 14, 0); NEAR(tau[2], 5, 0); NEAR(tau[3], -7, 0);
    CHECK(sat[0] == 1);
    cmd[0] = 9;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(tau[0], 9, 0);
    CHECK(sat[0] == 0);
    /* a non-finite command: error naming it, zero torque on every joint */
    cmd[2] = NAN;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "tau_cmd[2] is not finite");
    CHECK_STR(f->c.errmsg, "zero torque");
    for (int j = 0; j < 4; j++) NEAR(tau[j], 0, 0);
    CHECK(torque_limit_guard_error(&f->c) == ONK_ERR);
    CHECK(torque_limit_guard_clear(&f->c) == ONK_OK);
    cmd[2] = 0; cmd[0] = -INFINITY;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "tau_cmd[0]");
    NEAR(tau[1], 0, 0);
    cmd[0] = 1;
    CHECK(torque_limit_guard_cycle(&f->c) == ONK_OK);
    NEAR(tau[1], 14, 0);
    CHECK(torque_limit_guard_off(&f->c) == ONK_OK);
    CHECK(torque_limit_guard_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
    return fake_report();
}
