/* Unit test of modules/pose_ik: the 6-D damped least-squares step against
 * the formula (MuJoCo's position and rotation Jacobians, a 6 x 6 solve by
 * Gaussian elimination here), convergence to a reachable pose on arm6 and
 * on the Panda (cut at fer_hand_tcp), and on the Panda with a joint's range
 * narrowed so that the goal needs it at its guarded limit: that joint is
 * fixed there and the other six reach the pose (the shared step of
 * modules/common/onika_dls.h, as dls_ik). */
#include "robot_ref.h"
#include "onika_kin_math.h"

#include "pose_ik.defaults.h"
#include "pose_ik.ports.h"

/* A fake pose_ik task on the table kin (n joints) with limits lo, hi. */
static fake *make(const double *kin, uint32_t len, const double *lo, const double *hi)
{
    int n = (int)kin[1];
    fake *f = fake_new(pose_ik_N_PORTS, pose_ik_N_MODS, (uint32_t)n, 0.002);
    put_kin(f, pose_ik_PORT_NDOF, pose_ik_PORT_NKIN, pose_ik_PORT_kin, kin, len);
    f->plen[pose_ik_PORT_x_ref] = f->plen[pose_ik_PORT_xd_ref] = f->plen[pose_ik_PORT_w_ref] = 3;
    f->plen[pose_ik_PORT_R_ref] = 9;
    for (int j = 0; j < n; j++) {
        P(f, pose_ik_PORT_q_min)[j] = lo[j];
        P(f, pose_ik_PORT_q_max)[j] = hi[j];
    }
    f->mval[pose_ik_MOD_damping][0] = pose_ik_DEFAULT_damping;
    f->mval[pose_ik_MOD_gain][0] = pose_ik_DEFAULT_gain;
    f->mval[pose_ik_MOD_margin][0] = pose_ik_DEFAULT_margin;
    f->mval[pose_ik_MOD_margin_prismatic][0] = pose_ik_DEFAULT_margin_prismatic;
    return f;
}

static void set_goal(fake *f, const onk::Pose &g)
{
    for (int i = 0; i < 3; i++) P(f, pose_ik_PORT_x_ref)[i] = g.p[i];
    onk::store(g.R, P(f, pose_ik_PORT_R_ref));
}

/* x = A^-1 b, A 6 x 6 (Gaussian elimination with partial pivoting). */
static void solve6(double A[6][6], double b[6], double x[6])
{
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int r = c + 1; r < 6; r++)
            if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
        for (int k = 0; k < 6; k++) std::swap(A[c][k], A[p][k]);
        std::swap(b[c], b[p]);
        for (int r = c + 1; r < 6; r++) {
            double m = A[r][c] / A[c][c];
            for (int k = c; k < 6; k++) A[r][k] -= m * A[c][k];
            b[r] -= m * b[c];
        }
    }
    for (int r = 5; r >= 0; r--) {
        double s = b[r];
        for (int k = r + 1; k < 6; k++) s -= A[r][k] * x[k];
        x[r] = s / A[r][r];
    }
}

/* One step on arm6: qd_ref = J^T (J J^T + l^2 I6)^-1 v, J = (jacp; jacr) of
 * MuJoCo, v = (xd_ref + gain dx, w_ref + gain dr) for a reference offset
 * from the tool frame by dx and by the world-frame rotation vector dr. */
static void test_step_formula(void)
{
    Robot r(ARM6);
    const int n = r.n;
    double lo[6], hi[6];
    for (int j = 0; j < n; j++) lo[j] = r.lower(j), hi[j] = r.upper(j);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    double worst = 0;
    for (int c = 0; c < 20; c++) {
        fake *f = make(r.kin.data(), r.len, lo, hi);
        CHECK(pose_ik_init(&f->c) == ONK_OK);
        double q[6];
        r.random_q(rng, q);
        for (int j = 0; j < n; j++) q[j] *= 0.8; /* away from the limits */
        double lambda = c % 2 ? 0.02 : 0.2, gain = c < 10 ? 0.0 : 20.0;
        f->mval[pose_ik_MOD_damping][0] = lambda;
        f->mval[pose_ik_MOD_gain][0] = gain;
        for (int j = 0; j < n; j++) P(f, pose_ik_PORT_q)[j] = q[j];
        for (int j = 0; j < n; j++) r.d->qpos[j] = q[j];
        mj_kinematics(r.m, r.d);
        mj_comPos(r.m, r.d);
        std::vector<mjtNum> jac(6 * n);
        mj_jac(r.m, r.d, jac.data(), jac.data() + 3 * n, r.d->xpos + 3 * r.tool_body, r.tool_body);
        onk::Pose tool = {onk::mat3(r.d->xmat + 9 * r.tool_body), onk::vec3(r.d->xpos + 3 * r.tool_body)};
        onk::Vec3 dx = onk::vec3(0.001, -0.002, 0.0015), dr = onk::vec3(-0.002, 0.001, 0.003);
        onk::Pose ref = {onk::mul(onk::rot_exp(dr), tool.R), onk::add(tool.p, dx)};
        set_goal(f, ref);
        double v[6];
        for (int i = 0; i < 3; i++) {
            P(f, pose_ik_PORT_xd_ref)[i] = u(rng);
            P(f, pose_ik_PORT_w_ref)[i] = 10 * u(rng);
            v[i] = P(f, pose_ik_PORT_xd_ref)[i] + gain * dx[i];
            v[3 + i] = P(f, pose_ik_PORT_w_ref)[i] + gain * dr[i];
        }
        CHECK(pose_ik_on(&f->c) == ONK_OK);
        CHECK(pose_ik_cycle(&f->c) == ONK_OK);
        double A[6][6], w[6];
        for (int a = 0; a < 6; a++)
            for (int b = 0; b < 6; b++) {
                A[a][b] = a == b ? lambda * lambda : 0;
                for (int j = 0; j < n; j++) A[a][b] += jac[a * n + j] * jac[b * n + j];
            }
        solve6(A, v, w);
        for (int j = 0; j < n; j++) {
            double qd = 0;
            for (int a = 0; a < 6; a++) qd += jac[a * n + j] * w[a];
            worst = std::fmax(worst, std::fabs(P(f, pose_ik_PORT_qd_ref)[j] - qd));
            NEAR(P(f, pose_ik_PORT_q_ref)[j], q[j] + P(f, pose_ik_PORT_qd_ref)[j] * 0.002, 1e-15);
            NEAR(P(f, pose_ik_PORT_qdd_ref)[j], 0, 0); /* first cycle */
        }
        CHECK(pose_ik_kill(&f->c) == ONK_OK);
        free(f);
    }
    printf("  arm6: 6-D DLS step vs J^T (J J^T + l^2 I)^-1 v (MuJoCo's J): max difference %.2e rad/s\n", worst);
    CHECK(worst < 1e-9);
}

/* Closed-loop IK from q0 to the tool frame of qstar; returns the final
 * errors. lo/hi: the limits given to the task; touched: the largest q_ref
 * of joint `watch` (if >= 0); worst_out: how far q_ref went past a guarded
 * limit. */
struct Result { double pos, rot, touched, worst_out; int steps; };
static Result converge(const double *kin, uint32_t len, const double *lo, const double *hi, const double *q0,
                       const double *qstar, int watch)
{
    int n = (int)kin[1];
    fake *f = make(kin, len, lo, hi);
    CHECK(pose_ik_init(&f->c) == ONK_OK);
    onk::Pose goal, t;
    onk::forward_kinematics(kin, qstar, nullptr, &goal, nullptr);
    set_goal(f, goal);
    for (int j = 0; j < n; j++) P(f, pose_ik_PORT_q)[j] = q0[j];
    CHECK(pose_ik_on(&f->c) == ONK_OK);
    Result res = {0, 0, -1e9, -1, 0};
    for (; res.steps < 2500; res.steps++) { /* 5 s */
        CHECK(pose_ik_cycle(&f->c) == ONK_OK);
        const double *q = P(f, pose_ik_PORT_q_ref);
        for (int j = 0; j < n; j++)
            res.worst_out = std::fmax(res.worst_out, std::fmax(lo[j] + 0.02 - q[j], q[j] - (hi[j] - 0.02)));
        if (watch >= 0) res.touched = std::fmax(res.touched, q[watch]);
        onk::forward_kinematics(kin, q, nullptr, &t, nullptr);
        res.pos = onk::norm(onk::sub(t.p, goal.p));
        res.rot = onk::rot_distance(goal.R, t.R);
        if (res.pos < 1e-7 && res.rot < 1e-7) break;
    }
    for (int j = 0; j < n; j++) CHECK(std::isfinite(P(f, pose_ik_PORT_q_ref)[j]));
    CHECK(pose_ik_off(&f->c) == ONK_OK);
    CHECK(pose_ik_kill(&f->c) == ONK_OK);
    free(f);
    return res;
}

static void test_converges_arm6(void)
{
    Robot r(ARM6);
    double lo[6], hi[6];
    for (int j = 0; j < 6; j++) lo[j] = r.lower(j), hi[j] = r.upper(j);
    const double q0[6] = {0, 0, 0, 0, 1.0, 0}, qs[6] = {-0.6, 0.5, 0.8, -0.4, 0.9, 1.5};
    onk::Pose a, b;
    onk::forward_kinematics(r.kin.data(), q0, nullptr, &a, nullptr);
    onk::forward_kinematics(r.kin.data(), qs, nullptr, &b, nullptr);
    Result res = converge(r.kin.data(), r.len, lo, hi, q0, qs, -1);
    printf("  arm6: IK to a pose %.3f m and %.1f degrees away: %.2e m, %.2e rad after %.3f s\n",
           onk::norm(onk::sub(a.p, b.p)), onk::rot_distance(a.R, b.R) * 180 / M_PI, res.pos, res.rot, res.steps * 0.002);
    CHECK(onk::rot_distance(a.R, b.R) > 0.5);
    CHECK(res.pos < 1e-7 && res.rot < 1e-7);
    CHECK(res.worst_out <= 1e-12);
}

static void test_panda(void)
{
    const KinTable t = kin_at_tip(PANDA, PANDA_TCP);
    const int n = t.n;
    CHECK(n == 7);
    const double *kin = t.kin.data();
    const uint32_t len = t.len;
    double lo[7], hi[7];
    for (int j = 0; j < n; j++) lo[j] = t.lower(j), hi[j] = t.upper(j);
    const double ready[7] = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
    const double qs[7] = {0.5, -0.3, -0.3, -2.2, 0.4, 1.9, -0.3};
    Result res = converge(kin, len, lo, hi, ready, qs, -1);
    printf("  panda: IK from the ready pose: %.2e m, %.2e rad after %.3f s\n", res.pos, res.rot, res.steps * 0.002);
    CHECK(res.pos < 1e-7 && res.rot < 1e-7);
    CHECK(res.worst_out <= 1e-12);
    /* joint 1's range cut at 0.3: the unconstrained path takes it past 0.28
     * (its guarded limit); it is held there and the redundant arm reaches
     * the pose with the others */
    hi[0] = 0.3;
    const double qs2[7] = {0.2, -0.3, 0.3, -2.2, 0.4, 1.9, 0.2};
    double hi_urdf[7];
    for (int j = 0; j < n; j++) hi_urdf[j] = t.upper(j);
    Result unconstrained = converge(kin, len, lo, hi_urdf, ready, qs2, 0);
    res = converge(kin, len, lo, hi, ready, qs2, 0);
    printf("  panda, joint 1 limited to 0.3 rad: %.2e m, %.2e rad after %.3f s; joint 1 went up to %.6f (%.3f "
           "without the limit); furthest past a guarded limit %.1e\n", res.pos, res.rot, res.steps * 0.002,
           res.touched, unconstrained.touched, res.worst_out > 0 ? res.worst_out : 0.0);
    CHECK(unconstrained.touched > 0.29);     /* the case needs the limit */
    NEAR(res.touched, 0.28, 1e-9);           /* met on the way and held */
    CHECK(res.pos < 1e-6 && res.rot < 1e-6);
    CHECK(res.worst_out <= 1e-12);
}

static void test_init_failures(void)
{
    Robot r(ARM6);
    double lo[6] = {0}, hi[6] = {0};
    fake *f = make(r.kin.data(), r.len, lo, hi);
    I32(f, pose_ik_PORT_NDOF)[0] = 7;
    CHECK(pose_ik_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin describes 6 joints, NDOF is 7");
    CHECK(pose_ik_kill(&f->c) == ONK_OK);
    free(f);
    f = make(r.kin.data(), r.len, lo, hi);
    P(f, pose_ik_PORT_kin)[1] = 0;
    CHECK(pose_ik_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "needs a URDF model");
    CHECK(pose_ik_error(&f->c) == ONK_ERR);
    CHECK(pose_ik_clear(&f->c) == ONK_OK);
    free(f);
    Robot r3(ARM3);
    f = make(r3.kin.data(), r3.len, lo, hi);
    CHECK(pose_ik_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "the robot has 3 joints: a pose (position and orientation) needs at least 6");
    free(f);
}

int main()
{
    test_init_failures();
    test_step_formula();
    test_converges_arm6();
    test_panda();
    return fake_report();
}
