/* Unit test of modules/torque_sum: tau = tau_a + tau_b, element by element. */
#include "fake_ctx.h"
#include "torque_sum.ports.h"

int main(void)
{
    fake *f = fake_new(torque_sum_N_PORTS, torque_sum_N_MODS, 6, 0.002);
    f->plen[torque_sum_PORT_NDOF] = 1;
    I32(f, torque_sum_PORT_NDOF)[0] = 3;
    CHECK(torque_sum_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "NDOF=3 but tau has 6 elements");

    I32(f, torque_sum_PORT_NDOF)[0] = 6;
    CHECK(torque_sum_init(&f->c) == ONK_OK);
    CHECK(torque_sum_on(&f->c) == ONK_OK);
    double *a = P(f, torque_sum_PORT_tau_a), *b = P(f, torque_sum_PORT_tau_b), *tau = P(f, torque_sum_PORT_tau);
    for (int j = 0; j < 6; j++) { a[j] = 1.5 * j - 2; b[j] = 0.25 * j * j; }
    b[5] = -a[5];
    a[6] = 99; b[6] = 99; /* beyond NDOF: untouched */
    tau[6] = -7;
    CHECK(torque_sum_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < 5; j++) NEAR(tau[j], 1.5 * j - 2 + 0.25 * j * j, 1e-15);
    NEAR(tau[5], 0, 0);
    NEAR(tau[6], -7, 0);
    a[2] = INFINITY; b[2] = 1;
    CHECK(torque_sum_cycle(&f->c) == ONK_OK);
    CHECK(isinf(tau[2]) && tau[2] > 0);
    CHECK(torque_sum_off(&f->c) == ONK_OK);
    CHECK(torque_sum_error(&f->c) == ONK_ERR);
    CHECK(torque_sum_clear(&f->c) == ONK_OK);
    CHECK(torque_sum_kill(&f->c) == ONK_OK);
    free(f);
    return fake_report();
}
