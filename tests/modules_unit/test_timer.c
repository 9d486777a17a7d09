/* Unit test of modules/timer: timer_done once `duration` has passed since On. */
#include "fake_ctx.h"
#include "timer.ports.h"

#define TICK_NS 2000000ull /* base tick 2 ms; the timer may cycle every 5th */

int main(void)
{
    fake *f = fake_new(timer_N_PORTS, timer_N_MODS, 1, 0.01);
    uint8_t *done = U8(f, timer_PORT_timer_done);
    f->mval[timer_MOD_duration][0] = 0.5;
    CHECK(timer_init(&f->c) == ONK_OK);
    CHECK(f->c.state != NULL);
    fake_tick(f, 751, TICK_NS); /* t0 = 1.502 s: 0.5 s later is tick 1001 */
    CHECK(timer_on(&f->c) == ONK_OK);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    fake_tick(f, 1000, TICK_NS);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    fake_tick(f, 1001, TICK_NS); /* exactly 0.5 s, from integer nanoseconds */
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    fake_tick(f, 2000, TICK_NS);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    /* duration is read at each cycle */
    f->mval[timer_MOD_duration][0] = 10;
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    /* Off clears the flag (a stale true must not end the next job) */
    f->mval[timer_MOD_duration][0] = 0.5;
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    CHECK(timer_off(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    /* a new On restarts the count */
    fake_tick(f, 3000, TICK_NS);
    CHECK(timer_on(&f->c) == ONK_OK);
    fake_tick(f, 3249, TICK_NS);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    fake_tick(f, 3250, TICK_NS);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    /* a duration whose end, from integer nanoseconds, rounds just short:
     * (2.002 - 0.502) = 1.5 - 2e-16 */
    f->mval[timer_MOD_duration][0] = 1.5;
    fake_tick(f, 251, TICK_NS);
    CHECK(timer_on(&f->c) == ONK_OK);
    fake_tick(f, 1000, TICK_NS);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 0);
    fake_tick(f, 1001, TICK_NS);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    /* zero duration: done at the first cycle */
    f->mval[timer_MOD_duration][0] = 0;
    CHECK(timer_on(&f->c) == ONK_OK);
    CHECK(timer_cycle(&f->c) == ONK_OK);
    CHECK(done[0] == 1);
    CHECK(timer_error(&f->c) == ONK_ERR);
    CHECK(timer_clear(&f->c) == ONK_OK);
    CHECK(timer_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
    return fake_report();
}
