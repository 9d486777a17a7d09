/* Unit test of modules/cart_error: Euclidean distances to the goal and to the reference. */
#include "fake_ctx.h"
#include "cart_error.ports.h"

int main(void)
{
    fake *f = fake_new(cart_error_N_PORTS, cart_error_N_MODS, 3, 0.002);
    f->plen[cart_error_PORT_x_err] = f->plen[cart_error_PORT_x_track_err] = 1;
    double *g = P(f, cart_error_PORT_x_goal), *r = P(f, cart_error_PORT_x_ref), *x = P(f, cart_error_PORT_x_ee);
    double *e = P(f, cart_error_PORT_x_err), *t = P(f, cart_error_PORT_x_track_err);
    CHECK(cart_error_init(&f->c) == ONK_OK);
    CHECK(cart_error_on(&f->c) == ONK_OK);
    x[0] = 0.1; x[1] = 0.2; x[2] = 0.3;
    g[0] = 0.1 + 0.3; g[1] = 0.2 - 0.4; g[2] = 0.3;       /* 3-4-5: 0.5 */
    r[0] = 0.1 + 0.02; r[1] = 0.2 + 0.03; r[2] = 0.3 + 0.06; /* 2-3-6-7: 0.07 */
    CHECK(cart_error_cycle(&f->c) == ONK_OK);
    NEAR(e[0], 0.5, 1e-15);
    NEAR(t[0], 0.07, 1e-15);
    /* at the goal: zero; each axis counts */
    for (int i = 0; i < 3; i++) g[i] = r[i] = x[i];
    CHECK(cart_error_cycle(&f->c) == ONK_OK);
    NEAR(e[0], 0, 0);
    NEAR(t[0], 0, 0);
    g[2] = x[2] - 2.0;
    r[1] = x[1] + 1e-4;
    CHECK(cart_error_cycle(&f->c) == ONK_OK);
    NEAR(e[0], 2.0, 1e-15);
    NEAR(t[0], 1e-4, 1e-15);
    /* a NaN position shows as NaN, never as a small error */
    x[0] = NAN;
    CHECK(cart_error_cycle(&f->c) == ONK_OK);
    CHECK(isnan(e[0]) && isnan(t[0]));
    CHECK(cart_error_off(&f->c) == ONK_OK);
    CHECK(cart_error_error(&f->c) == ONK_ERR);
    CHECK(cart_error_clear(&f->c) == ONK_OK);
    CHECK(cart_error_kill(&f->c) == ONK_OK);
    free(f);
    return fake_report();
}
