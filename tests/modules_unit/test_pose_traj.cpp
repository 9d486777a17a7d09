/* Unit test of modules/pose_traj: the move starts at the tool frame of the
 * measured q and ends at the goal pose (URDF roll-pitch-yaw); the point
 * follows cart_traj's quintic law on a straight line; the orientation
 * follows the geodesic (slerp: one fixed world axis, the angle by the same
 * law); xd_ref and w_ref against finite differences of x_ref and R_ref;
 * cart_done; bad goals and durations. */
#include "robot_ref.h"
#include "onika_kin_math.h"

#include "pose_traj.ports.h"

#define TICK_NS 2000000ull

static fake *make(const Robot &r)
{
    fake *f = fake_new(pose_traj_N_PORTS, pose_traj_N_MODS, (uint32_t)r.n, 0.002);
    put_kin(f, pose_traj_PORT_NDOF, pose_traj_PORT_NKIN, pose_traj_PORT_kin, r);
    f->plen[pose_traj_PORT_x_ref] = f->plen[pose_traj_PORT_xd_ref] = f->plen[pose_traj_PORT_x_goal] = 3;
    f->plen[pose_traj_PORT_w_ref] = 3;
    f->plen[pose_traj_PORT_R_ref] = f->plen[pose_traj_PORT_R_goal] = 9;
    f->plen[pose_traj_PORT_cart_done] = 1;
    f->mlen[pose_traj_MOD_goal] = 6;
    f->mval[pose_traj_MOD_duration][0] = 2.0;
    return f;
}

/* The references at tick k (time t0 + k dt, t0 = 1 s). */
static void at_tick(fake *f, unsigned long long k, double x[3], onk::Mat3 *R)
{
    fake_tick(f, 500 + k, TICK_NS);
    CHECK(pose_traj_cycle(&f->c) == ONK_OK);
    for (int i = 0; i < 3; i++) x[i] = P(f, pose_traj_PORT_x_ref)[i];
    *R = onk::mat3(P(f, pose_traj_PORT_R_ref));
}

static void test_move(void)
{
    Robot r(ARM6);
    fake *f = make(r);
    const double goal[6] = {0.4, -0.15, 0.3, 2.7, 0.3, 1.0};
    for (int i = 0; i < 6; i++) f->mval[pose_traj_MOD_goal][i] = goal[i];
    const double q[6] = {0.1, 0.2, -0.3, 0.4, 1.0, -0.5};
    for (int j = 0; j < 6; j++) P(f, pose_traj_PORT_q)[j] = q[j];
    onk::Pose start;
    onk::forward_kinematics(r.kin.data(), q, nullptr, &start, nullptr);
    onk::Mat3 R_goal = onk::rpy_to_mat(goal[3], goal[4], goal[5]);
    onk::Vec3 W = onk::rot_error(R_goal, start.R);
    CHECK(pose_traj_init(&f->c) == ONK_OK);
    fake_tick(f, 500, TICK_NS);
    CHECK(pose_traj_on(&f->c) == ONK_OK);
    double x[3];
    onk::Mat3 R;
    /* the start: the tool frame of q, at rest */
    at_tick(f, 0, x, &R);
    for (int i = 0; i < 3; i++) {
        NEAR(x[i], start.p[i], 1e-12);
        NEAR(P(f, pose_traj_PORT_w_ref)[i], 0, 1e-12);
        NEAR(P(f, pose_traj_PORT_x_goal)[i], goal[i], 0);
    }
    NEAR(onk::rot_distance(R, start.R), 0, 1e-12);
    NEAR(onk::rot_distance(onk::mat3(P(f, pose_traj_PORT_R_goal)), R_goal), 0, 1e-12);
    CHECK(U8(f, pose_traj_PORT_cart_done)[0] == 0);
    /* along the move: the rotation from the start is about the fixed axis W,
     * by the fraction b(s) of |W| (b(0.5) = 0.5: half way at half time), and
     * the point is on the line at the same fraction */
    double worst_axis = 0, worst_frac = 0, worst_w = 0, worst_v = 0;
    for (unsigned long long k = 10; k < 1000; k += 10) {
        at_tick(f, k, x, &R);
        double s = (k * 0.002 + 1e-9) / 2.0, db, b = onk::smooth_step(s, &db); /* the module's 1e-9 s of slack */
        onk::Vec3 d = onk::rot_error(R, start.R);
        worst_axis = std::fmax(worst_axis, onk::norm(onk::cross(d, W)) / onk::norm(W));
        worst_frac = std::fmax(worst_frac, std::fabs(onk::norm(d) - b * onk::norm(W)));
        for (int i = 0; i < 3; i++) worst_frac = std::fmax(worst_frac, std::fabs(x[i] - (start.p[i] + (goal[i] - start.p[i]) * b)));
        double w[3], v[3];
        for (int i = 0; i < 3; i++) w[i] = P(f, pose_traj_PORT_w_ref)[i], v[i] = P(f, pose_traj_PORT_xd_ref)[i];
        /* finite differences over one tick either side */
        double xp[3], xn[3];
        onk::Mat3 Rp, Rn;
        at_tick(f, k + 1, xp, &Rp);
        at_tick(f, k - 1, xn, &Rn);
        onk::Vec3 wf = onk::scale(onk::rot_error(Rp, Rn), 1.0 / 0.004);
        for (int i = 0; i < 3; i++) {
            worst_w = std::fmax(worst_w, std::fabs(w[i] - wf[i]));
            worst_v = std::fmax(worst_v, std::fabs(v[i] - (xp[i] - xn[i]) / 0.004));
        }
    }
    at_tick(f, 500, x, &R);
    NEAR(onk::rot_distance(R, start.R), 0.5 * onk::norm(W), 1e-8); /* half way at half time (and the slack) */
    printf("  arm6, a %.1f degree turn in 2 s: off the fixed axis <= %.2e, |angle, point - b(s) share| <= %.2e, "
           "|w_ref - finite differences| <= %.2e rad/s, |xd_ref - finite differences| <= %.2e m/s\n",
           onk::norm(W) * 180 / M_PI, worst_axis, worst_frac, worst_w, worst_v);
    CHECK(onk::norm(W) > 0.5);
    CHECK(worst_axis < 1e-12);
    CHECK(worst_frac < 1e-12);
    CHECK(worst_w < 1e-4);   /* second-order differences of a quintic over 4 ms */
    CHECK(worst_v < 1e-4);
    /* the end: the goal pose, at rest, done (and the orientation there is the goal's) */
    at_tick(f, 1000, x, &R);
    for (int i = 0; i < 3; i++) {
        NEAR(x[i], goal[i], 1e-12);
        NEAR(P(f, pose_traj_PORT_xd_ref)[i], 0, 1e-12);
        NEAR(P(f, pose_traj_PORT_w_ref)[i], 0, 1e-12);
    }
    NEAR(onk::rot_distance(R, R_goal), 0, 1e-12);
    CHECK(U8(f, pose_traj_PORT_cart_done)[0] == 1);
    at_tick(f, 999, x, &R);
    CHECK(U8(f, pose_traj_PORT_cart_done)[0] == 0);
    at_tick(f, 1500, x, &R);
    CHECK(U8(f, pose_traj_PORT_cart_done)[0] == 1);
    NEAR(onk::rot_distance(R, R_goal), 0, 1e-12);
    CHECK(pose_traj_off(&f->c) == ONK_OK);
    CHECK(U8(f, pose_traj_PORT_cart_done)[0] == 0);
    CHECK(pose_traj_kill(&f->c) == ONK_OK);
    free(f);
}

/* slerp (onika_kin_math.h): its ends, its midpoint at half the angle, and
 * the shorter way round: a goal 200 degrees away about z is reached by 160
 * degrees the other way. */
static void test_slerp(void)
{
    onk::Mat3 A = onk::rpy_to_mat(0.2, -0.4, 1.1), B = onk::mul(onk::axis_angle(onk::vec3(0, 0, 1), 200 * M_PI / 180), A);
    NEAR(onk::rot_distance(onk::slerp(A, B, 0), A), 0, 1e-12);
    NEAR(onk::rot_distance(onk::slerp(A, B, 1), B), 0, 1e-12);
    onk::Mat3 M = onk::slerp(A, B, 0.5);
    NEAR(onk::rot_distance(M, A), 80 * M_PI / 180, 1e-12);
    NEAR(onk::rot_distance(M, B), 80 * M_PI / 180, 1e-12);
    onk::Vec3 d = onk::rot_error(M, A);
    NEAR(d[2], -80 * M_PI / 180, 1e-12); /* about -z */
    double db;
    NEAR(onk::smooth_step(0.5, &db), 0.5, 1e-15);
    NEAR(db, 1.875, 1e-15);
    NEAR(onk::smooth_step(-1, &db), 0, 0);
    NEAR(db, 0, 0);
    NEAR(onk::smooth_step(2, &db), 1, 0);
    NEAR(db, 0, 0);
}

static void test_bad_modifiers(void)
{
    Robot r(ARM6);
    fake *f = make(r);
    CHECK(pose_traj_init(&f->c) == ONK_OK);
    f->mlen[pose_traj_MOD_goal] = 3;
    CHECK(pose_traj_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "goal has 3 values, a pose has 6 (x, y, z, roll, pitch, yaw)");
    f->mlen[pose_traj_MOD_goal] = 6;
    f->mval[pose_traj_MOD_duration][0] = 0;
    CHECK(pose_traj_on(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "duration 0 s is not positive");
    CHECK(pose_traj_error(&f->c) == ONK_ERR);
    CHECK(pose_traj_clear(&f->c) == ONK_OK);
    CHECK(pose_traj_kill(&f->c) == ONK_OK);
    free(f);
    f = make(r);
    P(f, pose_traj_PORT_kin)[1] = 0;
    CHECK(pose_traj_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "needs a URDF model");
    free(f);
}

int main()
{
    test_move();
    test_slerp();
    test_bad_modifiers();
    return fake_report();
}
