/* Unit test of modules/cart_monitor: settle time, final error and RMS tracking
 * error of a synthetic move, and the `settled` flag. */
#define _POSIX_C_SOURCE 200809L
#include "fake_ctx.h"
#include "cart_monitor.ports.h"

#include "capture_stdout.h"

#define TICK_NS 2000000ull

typedef struct {
    double goal[3], settle, final_err, rms;
} figures;

/* Parse the k-th quality line of text; returns 1 if found. */
static int parse(const char *text, int k, figures *r)
{
    const char *p = text;
    for (int i = 0; p; i++) {
        p = strstr(p, "onika: quality mon: ");
        if (!p) return 0;
        if (i == k)
            return sscanf(p, "onika: quality mon: goal [%lf, %lf, %lf] settle_time %lf s final_error %lf m rms_error %lf m",
                          &r->goal[0], &r->goal[1], &r->goal[2], &r->settle, &r->final_err, &r->rms) == 6;
        p++;
    }
    return 0;
}

static int count_lines(const char *text)
{
    int n = 0;
    for (const char *p = text; (p = strstr(p, "onika: quality")) != NULL; p++) n++;
    return n;
}

int main(void)
{
    static char out[4096];
    fake *f = fake_new(cart_monitor_N_PORTS, cart_monitor_N_MODS, 1, 0.002);
    f->plen[cart_monitor_PORT_x_goal] = 3;
    f->task.name = "mon";
    double *goal = P(f, cart_monitor_PORT_x_goal), *err = P(f, cart_monitor_PORT_x_err);
    double *track = P(f, cart_monitor_PORT_x_track_err);
    uint8_t *done = U8(f, cart_monitor_PORT_cart_done), *settled = U8(f, cart_monitor_PORT_settled);
    f->mval[cart_monitor_MOD_tol][0] = 0.002;
    f->mval[cart_monitor_MOD_window][0] = 0.2;
    CHECK(cart_monitor_init(&f->c) == ONK_OK);

    /* Move 1, from t0 = 2 s: x_err = 0.1 exp(-(t - t0) / 0.1) enters the
     * 0.002 m band at t - t0 = 0.1 ln 50 = 0.3912 s (first tick 0.392 s);
     * the move's time ends at 0.3 s; settled from 0.392 + 0.2 s.
     * x_track_err = 0.01 |sin(2 pi t / 0.1)| over 10 whole periods:
     * RMS 0.01 / sqrt(2). */
    goal[0] = 0.4; goal[1] = -0.1; goal[2] = 0.25;
    capture_start();
    CHECK(cart_monitor_on(&f->c) == ONK_OK);
    int first_settled = -1, settled_before = 0, settled_after_lost = 1;
    for (int k = 0; k < 500; k++) {
        fake_tick(f, 1000 + (unsigned long long)k, TICK_NS);
        double t = k * 0.002;
        err[0] = 0.1 * exp(-t / 0.1);
        track[0] = 0.01 * fabs(sin(2 * 3.14159265358979323846 * t / 0.1));
        done[0] = k >= 150;
        CHECK(cart_monitor_cycle(&f->c) == ONK_OK);
        if (settled[0] && first_settled < 0) first_settled = k;
        if (k < 296) settled_before |= settled[0];
        if (k >= 296) settled_after_lost &= settled[0];
    }
    CHECK(cart_monitor_off(&f->c) == ONK_OK);
    CHECK(settled[0] == 0);
    capture_end(out, sizeof out);
    CHECK(first_settled == 296);
    CHECK(settled_before == 0);
    CHECK(settled_after_lost == 1);
    figures r;
    CHECK(count_lines(out) == 1);
    CHECK(parse(out, 0, &r));
    NEAR(r.goal[0], 0.4, 1e-12); NEAR(r.goal[1], -0.1, 1e-12); NEAR(r.goal[2], 0.25, 1e-12);
    NEAR(r.settle, 0.392, 1e-9);
    NEAR(r.final_err, 0.1 * exp(-0.998 / 0.1), 1e-10);
    NEAR(r.rms, 0.01 / sqrt(2.0), 1e-8);

    /* Move 2 and 3 in one On: the goal changes mid-way (a new move, the old
     * one printed); the error leaves the band (settled drops, the settle
     * time restarts), NaN counts as outside; settled needs cart_done. */
    goal[0] = 0.3;
    capture_start();
    CHECK(cart_monitor_on(&f->c) == ONK_OK);
    int k = 0;
    for (; k < 100; k++) { /* t0 = 4 s */
        fake_tick(f, 2000 + (unsigned long long)k, TICK_NS);
        err[0] = k < 10 ? 0.01 : 0.001; /* in band from k = 10 (0.02 s) */
        track[0] = 0.002;
        done[0] = 0;                     /* not done: never settled */
        CHECK(cart_monitor_cycle(&f->c) == ONK_OK);
        CHECK(settled[0] == 0);
    }
    for (; k < 300; k++) {
        fake_tick(f, 2000 + (unsigned long long)k, TICK_NS);
        done[0] = 1;
        err[0] = (k == 150) ? NAN : (k == 160 ? 0.05 : 0.001); /* out at 150 and 160 */
        CHECK(cart_monitor_cycle(&f->c) == ONK_OK);
        if (k == 149) CHECK(settled[0] == 1);  /* in band since k = 10 */
        if (k == 150 || k == 160 || k == 200) CHECK(settled[0] == 0);
        if (k == 260) CHECK(settled[0] == 0);  /* 0.198 s after re-entry at 161 */
        if (k == 261) CHECK(settled[0] == 1);  /* 0.2 s */
    }
    /* new goal: move 2 ends (printed), move 3 starts at k = 300 (t0 = 4.6 s) */
    goal[1] = 0.2;
    for (; k < 400; k++) {
        fake_tick(f, 2000 + (unsigned long long)k, TICK_NS);
        err[0] = k < 390 ? 0.001 : 0.5; /* leaves the band at the end */
        track[0] = 0.004;
        CHECK(cart_monitor_cycle(&f->c) == ONK_OK);
        if (k == 300) CHECK(settled[0] == 0); /* a new move starts unsettled */
    }
    CHECK(cart_monitor_off(&f->c) == ONK_OK);
    capture_end(out, sizeof out);
    CHECK(count_lines(out) == 2);
    CHECK(parse(out, 0, &r));
    NEAR(r.goal[0], 0.3, 1e-12); NEAR(r.goal[1], -0.1, 1e-12);
    NEAR(r.settle, 0.322, 1e-9); /* last entry into the band: k = 161 */
    NEAR(r.final_err, 0.001, 1e-12);
    NEAR(r.rms, 0.002, 1e-9);
    CHECK(parse(out, 1, &r));
    NEAR(r.goal[1], 0.2, 1e-12);
    CHECK(isnan(r.settle)); /* not in the band at the end */
    NEAR(r.final_err, 0.5, 1e-12);
    NEAR(r.rms, 0.004, 1e-9);

    /* An On/Off without a cycle prints nothing; the same goal after a new On is a new move. */
    capture_start();
    CHECK(cart_monitor_on(&f->c) == ONK_OK);
    CHECK(cart_monitor_off(&f->c) == ONK_OK);
    CHECK(cart_monitor_on(&f->c) == ONK_OK);
    fake_tick(f, 3000, TICK_NS);
    err[0] = 0; track[0] = 0.003; done[0] = 1;
    f->mval[cart_monitor_MOD_window][0] = 0; /* window 0: settled at once */
    CHECK(cart_monitor_cycle(&f->c) == ONK_OK);
    CHECK(settled[0] == 1);
    CHECK(cart_monitor_off(&f->c) == ONK_OK);
    capture_end(out, sizeof out);
    CHECK(count_lines(out) == 1);
    CHECK(parse(out, 0, &r));
    NEAR(r.settle, 0, 0);
    NEAR(r.rms, 0.003, 1e-9);

    CHECK(cart_monitor_error(&f->c) == ONK_ERR);
    CHECK(cart_monitor_clear(&f->c) == ONK_OK);
    CHECK(cart_monitor_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
    return fake_report();
}
