/* Unit test of modules/dls_ik: the damped least-squares step against the
 * formula (MuJoCo's Jacobian), convergence to a reachable point, damping
 * near a singularity, velocity and position limits, qdd_ref. */
#include "robot_ref.h"
#include "onika_kin_math.h"

#include <string>

#include "dls_ik.defaults.h"
#include "dls_ik.ports.h"

static fake *make(const Robot &r, double dt)
{
    fake *f = fake_new(dls_ik_N_PORTS, dls_ik_N_MODS, (uint32_t)r.n, dt);
    put_kin(f, dls_ik_PORT_NDOF, dls_ik_PORT_NKIN, dls_ik_PORT_kin, r);
    f->plen[dls_ik_PORT_x_ref] = f->plen[dls_ik_PORT_xd_ref] = 3;
    for (int j = 0; j < r.n; j++) {
        P(f, dls_ik_PORT_q_min)[j] = r.lower(j);
        P(f, dls_ik_PORT_q_max)[j] = r.upper(j);
    }
    f->mval[dls_ik_MOD_damping][0] = dls_ik_DEFAULT_damping;
    f->mval[dls_ik_MOD_gain][0] = dls_ik_DEFAULT_gain;
    return f;
}

static double norm3(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* qd = J^T (J J^T + l^2 I)^-1 v, with J from MuJoCo and a 3x3 inverse by cofactors. */
static void dls_expected(Robot &r, const double *q, const double *v, double lambda, double *qd)
{
    int n = r.n;
    double J[3 * ONK_KIN_MAX_JOINTS], A[3][3], inv[3][3];
    r.jacobian(q, J);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            A[a][b] = a == b ? lambda * lambda : 0;
            for (int j = 0; j < n; j++) A[a][b] += J[a * n + j] * J[b * n + j];
        }
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            int r1 = (b + 1) % 3, r2 = (b + 2) % 3, c1 = (a + 1) % 3, c2 = (a + 2) % 3;
            inv[a][b] = (A[r1][c1] * A[r2][c2] - A[r1][c2] * A[r2][c1]) / det;
        }
    double w[3];
    for (int a = 0; a < 3; a++) w[a] = inv[a][0] * v[0] + inv[a][1] * v[1] + inv[a][2] * v[2];
    for (int j = 0; j < n; j++) qd[j] = J[0 * n + j] * w[0] + J[1 * n + j] * w[1] + J[2 * n + j] * w[2];
}

/* One step, gain 0: qd_ref is the DLS solution for xd_ref, q_ref = q + qd dt. */
static void test_step_formula(const char *urdf)
{
    Robot r(urdf);
    const int n = r.n;
    std::mt19937_64 rng(7);
    double worst = 0;
    for (int c = 0; c < 20; c++) {
        fake *f = make(r, 0.002);
        CHECK(dls_ik_init(&f->c) == ONK_OK);
        double q[ONK_KIN_MAX_JOINTS], v[3], x[3], qd[ONK_KIN_MAX_JOINTS];
        r.random_q(rng, q);
        for (int j = 0; j < n; j++) q[j] *= 0.8; /* away from the limits */
        std::uniform_real_distribution<double> u(-0.05, 0.05);
        for (int i = 0; i < 3; i++) v[i] = u(rng);
        double lambda = c % 2 ? 0.02 : 0.2;
        f->mval[dls_ik_MOD_damping][0] = lambda;
        f->mval[dls_ik_MOD_gain][0] = c < 10 ? 0.0 : 20.0;
        r.tool(q, x);
        for (int j = 0; j < n; j++) P(f, dls_ik_PORT_q)[j] = q[j];
        double vv[3];
        for (int i = 0; i < 3; i++) {
            P(f, dls_ik_PORT_x_ref)[i] = x[i] + (c < 10 ? 0.0 : 0.001 * (i + 1)); /* feedback: 20 * 1 mm.. */
            P(f, dls_ik_PORT_xd_ref)[i] = v[i];
            vv[i] = v[i] + (c < 10 ? 0.0 : 20.0 * 0.001 * (i + 1));
        }
        CHECK(dls_ik_on(&f->c) == ONK_OK);
        CHECK(dls_ik_cycle(&f->c) == ONK_OK);
        dls_expected(r, q, vv, lambda, qd);
        for (int j = 0; j < n; j++) {
            worst = std::fmax(worst, std::fabs(P(f, dls_ik_PORT_qd_ref)[j] - qd[j]));
            NEAR(P(f, dls_ik_PORT_q_ref)[j], q[j] + P(f, dls_ik_PORT_qd_ref)[j] * 0.002, 1e-15);
            NEAR(P(f, dls_ik_PORT_qdd_ref)[j], 0, 0); /* first cycle */
        }
        CHECK(dls_ik_kill(&f->c) == ONK_OK);
        free(f);
    }
    printf("  %s: DLS step vs J^T (J J^T + l^2 I)^-1 v: max difference %.2e rad/s\n", urdf, worst);
    CHECK(worst < 1e-9);
}

/* Closed-loop IK to a reachable point; qdd_ref = difference of qd_ref; speed limits. */
static void test_converges(const char *urdf, const double *q0, const double *qstar)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r, 0.002);
    CHECK(dls_ik_init(&f->c) == ONK_OK);
    double target[3], x[3], qref[ONK_KIN_MAX_JOINTS];
    r.tool(qstar, target);
    for (int j = 0; j < n; j++) P(f, dls_ik_PORT_q)[j] = q0[j];
    for (int i = 0; i < 3; i++) P(f, dls_ik_PORT_x_ref)[i] = target[i];
    CHECK(dls_ik_on(&f->c) == ONK_OK);
    for (int j = 0; j < n; j++) P(f, dls_ik_PORT_q)[j] = 0; /* the measured q after On is not used */
    double prev_qd[ONK_KIN_MAX_JOINTS] = {0}, prev_q[ONK_KIN_MAX_JOINTS];
    for (int j = 0; j < n; j++) prev_q[j] = q0[j];
    double vmax = 0, qdd_err = 0, int_err = 0, err_at_half = 0;
    int within = 1;
    for (int k = 0; k < 1500; k++) {
        CHECK(dls_ik_cycle(&f->c) == ONK_OK);
        for (int j = 0; j < n; j++) {
            double qd = P(f, dls_ik_PORT_qd_ref)[j];
            vmax = std::fmax(vmax, std::fabs(qd) / r.kin[ONK_KIN_JOINT(j) + ONK_KJ_VELOCITY]);
            if (k > 0) qdd_err = std::fmax(qdd_err, std::fabs(P(f, dls_ik_PORT_qdd_ref)[j] - (qd - prev_qd[j]) / 0.002));
            int_err = std::fmax(int_err, std::fabs(P(f, dls_ik_PORT_q_ref)[j] - (prev_q[j] + qd * 0.002)));
            within &= P(f, dls_ik_PORT_q_ref)[j] >= r.lower(j) && P(f, dls_ik_PORT_q_ref)[j] <= r.upper(j);
            prev_qd[j] = qd;
            prev_q[j] = qref[j] = P(f, dls_ik_PORT_q_ref)[j];
        }
        if (k == 250) {
            r.tool(qref, x);
            double e[3] = {x[0] - target[0], x[1] - target[1], x[2] - target[2]};
            err_at_half = norm3(e);
        }
    }
    r.tool(qref, x);
    double e[3] = {x[0] - target[0], x[1] - target[1], x[2] - target[2]}, d0[3];
    double x0[3];
    r.tool(q0, x0);
    for (int i = 0; i < 3; i++) d0[i] = x0[i] - target[i];
    printf("  %s: IK from %.3f m away: %.2e m after 0.5 s, %.2e m after 3 s; |qd|/limit <= %.3f\n", urdf,
           norm3(d0), err_at_half, norm3(e), vmax);
    CHECK(norm3(d0) > 0.1);
    CHECK(norm3(e) < 1e-6);
    CHECK(vmax <= 1.0 + 1e-12);
    CHECK(qdd_err < 1e-9);
    CHECK(int_err < 1e-15);
    CHECK(within);
    for (int j = 0; j < n; j++) NEAR(P(f, dls_ik_PORT_qd_ref)[j], 0, 1e-6); /* at rest there */
    CHECK(dls_ik_off(&f->c) == ONK_OK);
    CHECK(dls_ik_kill(&f->c) == ONK_OK);
    free(f);
}

/* Near the upright singularity of arm3 (elbow bent 0.01 rad) a sideways
 * tool speed needs a huge yaw speed; the damping bounds every joint speed by
 * |v| / (2 damping). At the exact singularity the step stays finite. */
static void test_singularity(void)
{
    Robot r(ARM3);
    const double v[3] = {0, 0.01, 0};
    double speed[3];
    const double lambdas[3] = {0.02, 0.05, 0.0};
    for (int c = 0; c < 3; c++) {
        fake *f = make(r, 0.002);
        CHECK(dls_ik_init(&f->c) == ONK_OK);
        double q[3] = {0, 0, 0.01}, x[3];
        r.tool(q, x);
        for (int j = 0; j < 3; j++) P(f, dls_ik_PORT_q)[j] = q[j];
        for (int i = 0; i < 3; i++) {
            P(f, dls_ik_PORT_x_ref)[i] = x[i];
            P(f, dls_ik_PORT_xd_ref)[i] = v[i];
        }
        f->mval[dls_ik_MOD_damping][0] = lambdas[c];
        f->mval[dls_ik_MOD_gain][0] = 0;
        CHECK(dls_ik_on(&f->c) == ONK_OK);
        CHECK(dls_ik_cycle(&f->c) == ONK_OK);
        speed[c] = 0;
        for (int j = 0; j < 3; j++) speed[c] = std::fmax(speed[c], std::fabs(P(f, dls_ik_PORT_qd_ref)[j]));
        if (lambdas[c] > 0) {
            double qd[3];
            dls_expected(r, q, v, lambdas[c], qd);
            for (int j = 0; j < 3; j++) NEAR(P(f, dls_ik_PORT_qd_ref)[j], qd[j], 1e-9);
            CHECK(speed[c] <= 0.01 / (2 * lambdas[c]) + 1e-12);
        }
        CHECK(dls_ik_kill(&f->c) == ONK_OK);
        free(f);
    }
    printf("  near the singularity, |v| = 0.01 m/s: max |qd| %.3f (damping 0.02), %.3f (0.05), %.3f rad/s (none, "
           "velocity limit 3)\n", speed[0], speed[1], speed[2]);
    CHECK(speed[1] < speed[0]);
    CHECK(speed[2] > 10 * speed[0]); /* without damping: the limit of 3 rad/s is what stops it */
    NEAR(speed[2], 3.0, 1e-12);

    /* exactly upright (the robot's initial pose), asking for motion along the
     * arm (impossible): a finite, zero step, with and without damping */
    for (int c = 0; c < 2; c++) {
        fake *f = make(r, 0.002);
        CHECK(dls_ik_init(&f->c) == ONK_OK);
        double q[3] = {0, 0, 0}, x[3];
        r.tool(q, x);
        for (int i = 0; i < 3; i++) P(f, dls_ik_PORT_x_ref)[i] = x[i];
        P(f, dls_ik_PORT_x_ref)[2] += 0.05; /* 5 cm above the reach */
        f->mval[dls_ik_MOD_damping][0] = c == 0 ? dls_ik_DEFAULT_damping : 0.0;
        CHECK(dls_ik_on(&f->c) == ONK_OK);
        for (int k = 0; k < 10; k++) CHECK(dls_ik_cycle(&f->c) == ONK_OK);
        for (int j = 0; j < 3; j++) {
            CHECK(std::isfinite(P(f, dls_ik_PORT_q_ref)[j]));
            CHECK(std::isfinite(P(f, dls_ik_PORT_qd_ref)[j]));
            NEAR(P(f, dls_ik_PORT_q_ref)[j], 0, 1e-12);
        }
        if (c == 1) printf("  upright, damping 0: q_ref = %g %g %g\n", P(f, dls_ik_PORT_q_ref)[0],
                           P(f, dls_ik_PORT_q_ref)[1], P(f, dls_ik_PORT_q_ref)[2]);
        CHECK(dls_ik_kill(&f->c) == ONK_OK);
        free(f);
    }
}

/* A target that needs the elbow beyond its limit: q_ref stops at the limit,
 * qd_ref is the speed actually taken. */
static void test_limits(void)
{
    Robot r(ARM3);
    fake *f = make(r, 0.002);
    P(f, dls_ik_PORT_q_max)[2] = 0.5; /* a narrower elbow range than the URDF's */
    CHECK(dls_ik_init(&f->c) == ONK_OK);
    double qstar[3] = {0.2, 0.4, 1.5}, target[3];
    r.tool(qstar, target);
    double q0[3] = {0.2, 0.3, 0.3};
    for (int j = 0; j < 3; j++) P(f, dls_ik_PORT_q)[j] = q0[j];
    for (int i = 0; i < 3; i++) P(f, dls_ik_PORT_x_ref)[i] = target[i];
    CHECK(dls_ik_on(&f->c) == ONK_OK);
    double prev = q0[2], max_q2 = -1;
    int consistent = 1;
    for (int k = 0; k < 1000; k++) {
        CHECK(dls_ik_cycle(&f->c) == ONK_OK);
        double q2 = P(f, dls_ik_PORT_q_ref)[2];
        max_q2 = std::fmax(max_q2, q2);
        consistent &= std::fabs(P(f, dls_ik_PORT_qd_ref)[2] - (q2 - prev) / 0.002) < 1e-9;
        prev = q2;
    }
    CHECK(max_q2 <= 0.5);
    NEAR(P(f, dls_ik_PORT_q_ref)[2], 0.5, 1e-12); /* pressed against the limit */
    CHECK(consistent);
    CHECK(dls_ik_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r, 0.002);
    I32(f, dls_ik_PORT_NDOF)[0] = 4;
    CHECK(dls_ik_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin describes 3 joints, NDOF is 4");
    CHECK(dls_ik_kill(&f->c) == ONK_OK);
    free(f);
    f = make(r, 0.002);
    P(f, dls_ik_PORT_kin)[1] = 0;
    CHECK(dls_ik_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "needs a URDF model");
    free(f);
}

/* A joint at its guarded limit is fixed and the others do the work: the
 * goal is reached, not stalled against the limit, and no reference passes a
 * guarded limit. slider3 (tests/modules_unit/robots): yaw, a slider of
 * 0..0.3 m, a wrist of +-0.6 rad, a 0.2 m tool. Each case starts next to a
 * limit, with a goal that the unconstrained step pushes further into it. */
static void test_guarded_limits(void)
{
    const std::string urdf = std::string(ONK_TEST_ROOT) + "/tests/modules_unit/robots/slider3.urdf";
    Robot r(urdf.c_str());
    struct { const char *what; double q0[3], qstar[3]; int joint; double at; } cases[] = {
        /* the slider: the goal needs 0.293..0.298 m with the wrist bent; the path runs into 0.298 */
        {"prismatic", {0.0, 0.28, 0.4}, {0.7, 0.298, -0.3}, 1, 0.298},
        /* the wrist: starting at 0.55 rad, a goal turned further; yaw and slider make up for it */
        {"revolute", {0.0, 0.1, 0.55}, {0.9, 0.1, 0.9}, 2, 0.58},
    };
    for (auto &c : cases) {
        fake *f = make(r, 0.002);
        f->mval[dls_ik_MOD_margin][0] = 0.02;
        f->mval[dls_ik_MOD_margin_prismatic][0] = 0.002;
        CHECK(dls_ik_init(&f->c) == ONK_OK);
        /* the tool point of kin (MuJoCo merges the fixed tool link into the hand, so its body is
         * not the tool; the IK's own forward kinematics is the reference here) */
        auto tool_of = [&r](const double *q, double *out) {
            onk::Pose t;
            onk::forward_kinematics(r.kin.data(), q, nullptr, &t, nullptr);
            for (int i = 0; i < 3; i++) out[i] = t.p[i];
        };
        double qs[3] = {c.qstar[0], c.qstar[1], std::fmax(-0.58, std::fmin(0.58, c.qstar[2]))};
        double target[3], x[3];
        tool_of(qs, target);
        for (int j = 0; j < 3; j++) P(f, dls_ik_PORT_q)[j] = c.q0[j];
        for (int i = 0; i < 3; i++) P(f, dls_ik_PORT_x_ref)[i] = target[i];
        CHECK(dls_ik_on(&f->c) == ONK_OK);
        double err = 0, worst_out = -1, touched = -1e9;
        int steps = 0;
        for (; steps < 1500; steps++) {   /* 3 s */
            CHECK(dls_ik_cycle(&f->c) == ONK_OK);
            for (int j = 0; j < 3; j++) {
                double q = P(f, dls_ik_PORT_q_ref)[j];
                double m = j == 1 ? 0.002 : 0.02;
                worst_out = std::fmax(worst_out, std::fmax(r.lower(j) + m - q, q - (r.upper(j) - m)));
            }
            touched = std::fmax(touched, P(f, dls_ik_PORT_q_ref)[c.joint]);
            tool_of(P(f, dls_ik_PORT_q_ref), x);
            err = std::sqrt((x[0] - target[0]) * (x[0] - target[0]) + (x[1] - target[1]) * (x[1] - target[1]) +
                            (x[2] - target[2]) * (x[2] - target[2]));
            if (err < 1e-6) break;
        }
        printf("  slider3, %s limit: IK error %.2e m after %.2f s; joint %d went up to %.6f (guarded limit %.3f); "
               "furthest past a guarded limit %.1e\n", c.what, err, steps * 0.002, c.joint, touched, c.at,
               worst_out > 0 ? worst_out : 0.0);
        CHECK(err < 1e-6);
        CHECK(steps * 0.002 < 2.0);
        NEAR(touched, c.at, 1e-9);   /* the limit was met on the way */
        CHECK(worst_out <= 1e-12);
        CHECK(dls_ik_kill(&f->c) == ONK_OK);
        free(f);
    }
}

int main()
{
    test_init_failures();
    test_step_formula(ARM3);
    test_step_formula(ARM6);
    const double q3[3] = {0.2, 0.3, 0.6}, s3[3] = {-0.5, 0.8, 1.0};
    test_converges(ARM3, q3, s3);
    const double q6[6] = {0.1, 0.2, 0.3, 0.1, 0.4, 0.2}, s6[6] = {-0.6, 0.5, 1.0, -0.4, 0.9, 0.5};
    test_converges(ARM6, q6, s6);
    test_singularity();
    test_limits();
    test_guarded_limits();
    return fake_report();
}
