/* Unit test of modules/pose_monitor: a move is in the band only while both
 * the position and the orientation error are, its settle time counts from
 * the later entry, a goal that changes only its orientation is a new move,
 * and the printed line carries the goal's roll-pitch-yaw and both channels'
 * figures. */
#define _POSIX_C_SOURCE 200809L
#include "fake_ctx.h"
#include "pose_monitor.ports.h"

#include "capture_stdout.h"

#define TICK_NS 2000000ull

typedef struct {
    double goal[6], settle, final_err, rms, final_rot, rms_rot;
} figures;

static int parse(const char *text, int k, figures *r)
{
    const char *p = text;
    for (int i = 0; p; i++) {
        p = strstr(p, "onika: quality mon: ");
        if (!p) return 0;
        if (i == k)
            return sscanf(p, "onika: quality mon: goal [%lf, %lf, %lf, %lf, %lf, %lf] settle_time %lf s final_error "
                          "%lf m rms_error %lf m final_rot_error %lf rad rms_rot_error %lf rad",
                          &r->goal[0], &r->goal[1], &r->goal[2], &r->goal[3], &r->goal[4], &r->goal[5], &r->settle,
                          &r->final_err, &r->rms, &r->final_rot, &r->rms_rot) == 11;
        p++;
    }
    return 0;
}

/* Rz(yaw), row-major. */
static void rot_z(double yaw, double *R)
{
    double c = cos(yaw), s = sin(yaw);
    double m[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    for (int i = 0; i < 9; i++) R[i] = m[i];
}

int main(void)
{
    static char out[4096];
    fake *f = fake_new(pose_monitor_N_PORTS, pose_monitor_N_MODS, 1, 0.002);
    f->plen[pose_monitor_PORT_x_goal] = 3;
    f->plen[pose_monitor_PORT_R_goal] = 9;
    f->task.name = "mon";
    double *goal = P(f, pose_monitor_PORT_x_goal), *R_goal = P(f, pose_monitor_PORT_R_goal);
    double *err = P(f, pose_monitor_PORT_x_err), *track = P(f, pose_monitor_PORT_x_track_err);
    double *rerr = P(f, pose_monitor_PORT_r_err), *rtrack = P(f, pose_monitor_PORT_r_track_err);
    uint8_t *done = U8(f, pose_monitor_PORT_cart_done), *settled = U8(f, pose_monitor_PORT_settled);
    f->mval[pose_monitor_MOD_tol][0] = 0.001;
    f->mval[pose_monitor_MOD_rot_tol][0] = 0.01;
    f->mval[pose_monitor_MOD_window][0] = 0.2;
    CHECK(pose_monitor_init(&f->c) == ONK_OK);

    /* Move 1: the point is in its band from k = 50, the orientation only
     * from k = 200 (0.4 s); done from k = 100; settled 0.2 s after k = 200. */
    goal[0] = 0.4; goal[1] = 0.1; goal[2] = 0.3;
    rot_z(0.5, R_goal);
    capture_start();
    CHECK(pose_monitor_on(&f->c) == ONK_OK);
    int first_settled = -1, k = 0;
    for (; k < 400; k++) {
        fake_tick(f, 500 + (unsigned long long)k, TICK_NS);
        err[0] = k < 50 ? 0.01 : 0.0005;
        rerr[0] = k < 200 ? 0.1 : 0.002;
        track[0] = 0.002;
        rtrack[0] = 0.03;
        done[0] = k >= 100;
        CHECK(pose_monitor_cycle(&f->c) == ONK_OK);
        if (settled[0] && first_settled < 0) first_settled = k;
    }
    CHECK(first_settled == 300);
    /* Move 2: the same point, another orientation: a new move (move 1 printed);
     * the orientation leaves its band (NaN) at the end: not settled */
    rot_z(-0.25, R_goal);
    for (; k < 500; k++) {
        fake_tick(f, 500 + (unsigned long long)k, TICK_NS);
        err[0] = 0.0002;
        rerr[0] = k < 490 ? 0.001 : NAN;
        track[0] = 0.001;
        rtrack[0] = 0.004;
        CHECK(pose_monitor_cycle(&f->c) == ONK_OK);
        if (k == 400) CHECK(settled[0] == 0); /* a new move starts unsettled */
        if (k >= 490) CHECK(settled[0] == 0);
    }
    CHECK(pose_monitor_off(&f->c) == ONK_OK);
    CHECK(settled[0] == 0);
    capture_end(out, sizeof out);
    figures r;
    CHECK(parse(out, 0, &r));
    NEAR(r.goal[0], 0.4, 1e-12); NEAR(r.goal[1], 0.1, 1e-12); NEAR(r.goal[2], 0.3, 1e-12);
    NEAR(r.goal[3], 0, 1e-6); NEAR(r.goal[4], 0, 1e-6); NEAR(r.goal[5], 0.5, 1e-6); /* rpy of Rz(0.5), %g */
    NEAR(r.settle, 0.4, 1e-9);         /* the later entry: the orientation's */
    NEAR(r.final_err, 0.0005, 1e-12);
    NEAR(r.rms, 0.002, 1e-9);
    NEAR(r.final_rot, 0.002, 1e-12);
    NEAR(r.rms_rot, 0.03, 1e-9);
    CHECK(parse(out, 1, &r));
    NEAR(r.goal[5], -0.25, 1e-6);
    CHECK(isnan(r.settle));
    CHECK(isnan(r.final_rot));
    NEAR(r.rms, 0.001, 1e-9);
    CHECK(!parse(out, 2, &r));

    CHECK(pose_monitor_error(&f->c) == ONK_ERR);
    CHECK(pose_monitor_clear(&f->c) == ONK_OK);
    CHECK(pose_monitor_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
    return fake_report();
}
