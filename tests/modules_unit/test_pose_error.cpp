/* Unit test of modules/pose_error and of the orientation math it rests on
 * (modules/common/onika_kin_math.h): rot_log and rot_exp inverse to each
 * other over random rotations, also near 0 and near pi; rot_error turns R
 * into R_ref; the module's angles for known rotations, and NaN stays NaN. */
#include "fake_ctx.h"
#include "onika_kin_math.h"

#include <random>

#include "pose_error.ports.h"

static onk::Vec3 random_unit(std::mt19937_64 &rng)
{
    std::normal_distribution<double> g(0, 1);
    onk::Vec3 u = onk::vec3(g(rng), g(rng), g(rng));
    return onk::scale(u, 1.0 / onk::norm(u));
}

static double mat_diff(const onk::Mat3 &a, const onk::Mat3 &b)
{
    double w = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) w = std::fmax(w, std::fabs(a.m[i][j] - b.m[i][j]));
    return w;
}

static void test_log_exp(void)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ang(0, M_PI);
    /* random angles, and angles within 1e-9 of 0 and of pi */
    const double special[] = {0.0, 1e-12, 1e-9, 1e-4, M_PI - 1e-3, M_PI - 1e-6, M_PI - 1e-9, M_PI};
    double worst_angle = 0, worst_axis = 0, worst_round = 0;
    for (int c = 0; c < 400; c++) {
        onk::Vec3 u = random_unit(rng);
        double a = c < 8 ? special[c] : ang(rng);
        onk::Mat3 R = onk::axis_angle(u, a);
        onk::Vec3 w = onk::rot_log(R);
        worst_angle = std::fmax(worst_angle, std::fabs(onk::norm(w) - a));
        if (a > 1e-6) {
            /* the axis, up to its sign at exactly pi (both are the same rotation) */
            double d = onk::dot(onk::scale(w, 1.0 / onk::norm(w)), u);
            worst_axis = std::fmax(worst_axis, 1.0 - (a == M_PI ? std::fabs(d) : d));
        }
        worst_round = std::fmax(worst_round, mat_diff(onk::rot_exp(w), R));
    }
    printf("  rot_log / rot_exp over 400 rotations (8 near 0 and pi): |angle error| <= %.2e rad, 1 - axis cosine <= "
           "%.2e, |exp(log R) - R| <= %.2e\n", worst_angle, worst_axis, worst_round);
    CHECK(worst_angle < 1e-9);
    CHECK(worst_axis < 1e-9);
    CHECK(worst_round < 1e-9);
    /* rot_error(R_ref, R) is the world-frame rotation vector that turns R into R_ref */
    onk::Mat3 R = onk::rpy_to_mat(0.3, -0.7, 2.0), R_ref = onk::rpy_to_mat(-2.5, 0.4, -1.0);
    onk::Vec3 e = onk::rot_error(R_ref, R);
    CHECK(mat_diff(onk::mul(onk::rot_exp(e), R), R_ref) < 1e-12);
    NEAR(onk::rot_distance(R_ref, R), onk::norm(e), 1e-15);
    NEAR(onk::rot_distance(R, R_ref), onk::norm(e), 1e-12);  /* symmetric */
}

int main()
{
    test_log_exp();
    fake *f = fake_new(pose_error_N_PORTS, pose_error_N_MODS, 9, 0.002);
    f->plen[pose_error_PORT_r_err] = f->plen[pose_error_PORT_r_track_err] = 1;
    double *g = P(f, pose_error_PORT_R_goal), *r = P(f, pose_error_PORT_R_ref), *x = P(f, pose_error_PORT_R_ee);
    double *e = P(f, pose_error_PORT_r_err), *t = P(f, pose_error_PORT_r_track_err);
    CHECK(pose_error_init(&f->c) == ONK_OK);
    CHECK(pose_error_on(&f->c) == ONK_OK);
    onk::Mat3 R = onk::rpy_to_mat(2.9, 0.2, -0.6);
    onk::store(R, x);
    /* the goal 0.7 rad away about a world axis, the reference 1e-4 rad away about another */
    onk::store(onk::mul(onk::axis_angle(onk::vec3(0.6, 0, 0.8), 0.7), R), g);
    onk::store(onk::mul(R, onk::axis_angle(onk::vec3(0, 1, 0), 1e-4)), r);
    CHECK(pose_error_cycle(&f->c) == ONK_OK);
    NEAR(e[0], 0.7, 1e-12);
    NEAR(t[0], 1e-4, 1e-12);
    /* at the goal: zero; half a turn: pi */
    onk::store(R, g);
    onk::store(onk::mul(onk::axis_angle(onk::vec3(0, 0, 1), M_PI), R), r);
    CHECK(pose_error_cycle(&f->c) == ONK_OK);
    NEAR(e[0], 0, 1e-15);
    NEAR(t[0], M_PI, 1e-12);
    /* a NaN orientation shows as NaN, never as a small error */
    x[4] = NAN;
    CHECK(pose_error_cycle(&f->c) == ONK_OK);
    CHECK(std::isnan(e[0]) && std::isnan(t[0]));
    CHECK(pose_error_off(&f->c) == ONK_OK);
    CHECK(pose_error_error(&f->c) == ONK_ERR);
    CHECK(pose_error_clear(&f->c) == ONK_OK);
    CHECK(pose_error_kill(&f->c) == ONK_OK);
    free(f);
    return fake_report();
}
