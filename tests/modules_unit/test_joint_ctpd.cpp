/* Unit test of modules/joint_ctpd: tau = M(q) a + C(q, qd) qd + g(q) + D (qd + dt a)
 * with a = qdd_ref + 2 zeta omega ed + omega^2 e (qdd_ref the backward
 * difference of qd_ref), against MuJoCo's mass matrix and bias forces for
 * the same URDF; the clamp at the URDF's effort limits; q_err; the closed
 * loop on MuJoCo, the same omega and zeta for arm3 and arm6. */
#include "robot_ref.h"

#include "joint_ctpd.defaults.h"
#include "joint_ctpd.ports.h"

static fake *make(const Robot &r)
{
    fake *f = fake_new(joint_ctpd_N_PORTS, joint_ctpd_N_MODS, (uint32_t)r.n, 0.002);
    put_kin(f, joint_ctpd_PORT_NDOF, joint_ctpd_PORT_NKIN, joint_ctpd_PORT_kin, r);
    f->plen[joint_ctpd_PORT_q_err] = 1;
    f->mval[joint_ctpd_MOD_omega][0] = joint_ctpd_DEFAULT_omega;
    f->mval[joint_ctpd_MOD_zeta][0] = joint_ctpd_DEFAULT_zeta;
    f->mval[joint_ctpd_MOD_feedforward][0] = joint_ctpd_DEFAULT_feedforward;
    f->mval[joint_ctpd_MOD_effort_scale][0] = joint_ctpd_DEFAULT_effort_scale;
    f->mval[joint_ctpd_MOD_implicit_damping][0] = joint_ctpd_DEFAULT_implicit_damping;
    f->mval[joint_ctpd_MOD_friction_band][0] = joint_ctpd_DEFAULT_friction_band;
    return f;
}

static double effort(const Robot &r, int j) { return r.kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT]; }

static void test_against_mujoco(const char *urdf, int configs)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r);
    CHECK(joint_ctpd_init(&f->c) == ONK_OK);
    CHECK(joint_ctpd_on(&f->c) == ONK_OK);
    double *q = P(f, joint_ctpd_PORT_q), *qd = P(f, joint_ctpd_PORT_qd);
    double *qr = P(f, joint_ctpd_PORT_q_ref), *qdr = P(f, joint_ctpd_PORT_qd_ref), *tau = P(f, joint_ctpd_PORT_tau);
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> u(-1, 1);
    int ok = 1, ok_err = 1, clamped = 0, within = 1;
    double worst = 0, prev_qdr[ONK_KIN_MAX_JOINTS] = {0};
    for (int c = 0; c < configs; c++) {
        r.random_q(rng, q);
        double emax = 0;
        for (int j = 0; j < n; j++) {
            qd[j] = u(rng);
            qr[j] = q[j] + (c % 4 == 3 ? 1.0 : 0.01) * u(rng); /* every 4th: far, so that torques clamp */
            qdr[j] = qd[j] + 0.1 * u(rng);
            emax = std::fmax(emax, std::fabs(qr[j] - q[j]));
        }
        double omega = c % 2 ? joint_ctpd_DEFAULT_omega : 5.0 * (c % 9), zeta = c % 3 ? 1.0 : 0.7;
        f->mval[joint_ctpd_MOD_omega][0] = omega;
        f->mval[joint_ctpd_MOD_zeta][0] = zeta;
        const bool implicit = c % 5 != 4; /* the default, and now and then without the dt D a term */
        f->mval[joint_ctpd_MOD_implicit_damping][0] = implicit;
        double a[ONK_KIN_MAX_JOINTS], bias[ONK_KIN_MAX_JOINTS], M[ONK_KIN_MAX_JOINTS * ONK_KIN_MAX_JOINTS];
        for (int j = 0; j < n; j++) {
            double qddr = c == 0 ? 0.0 : (qdr[j] - prev_qdr[j]) / 0.002; /* no feed-forward in the first Cycle */
            a[j] = qddr + omega * omega * (qr[j] - q[j]) + 2 * zeta * omega * (qdr[j] - qd[j]);
            prev_qdr[j] = qdr[j];
        }
        r.dynamics(q, qd, bias, M);
        CHECK(joint_ctpd_cycle(&f->c) == ONK_OK);
        for (int j = 0; j < n; j++) {
            double want = bias[j] + r.m->dof_damping[j] * (qd[j] + (implicit ? 0.002 * a[j] : 0.0));
            for (int k = 0; k < n; k++) want += M[j * n + k] * a[k];
            double lim = effort(r, j);
            if (std::fabs(want) > lim) {
                clamped++;
                want = want > 0 ? lim : -lim;
            }
            within &= std::fabs(tau[j]) <= lim;
            ok &= close_rel(tau[j], want, 1e-6, 1e-3);
            worst = std::fmax(worst, std::fabs(tau[j] - want) / std::fmax(std::fabs(want), 1e-3));
        }
        ok_err &= P(f, joint_ctpd_PORT_q_err)[0] == emax;
    }
    printf("  %s: %d states: tau vs M a + qfrc_bias + D (qd + dt a) (MuJoCo), clamped at effort, max relative difference "
           "%.2e, %d torques clamped\n", urdf, configs, worst, clamped);
    CHECK(ok);
    CHECK(ok_err);
    CHECK(within);
    CHECK(clamped > 0); /* the clamp was exercised */
    /* effort_scale halves the limits */
    f->mval[joint_ctpd_MOD_effort_scale][0] = 0.5;
    for (int j = 0; j < n; j++) qr[j] = q[j] + 2.0;
    CHECK(joint_ctpd_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < n; j++) NEAR(std::fabs(tau[j]), 0.5 * effort(r, j), 1e-12);
    f->mval[joint_ctpd_MOD_effort_scale][0] = 1;
    /* a NaN measurement: an error with a message, never a crash */
    q[0] = NAN;
    const int no_crash = in_child("joint_ctpd_cycle with q[0] = NaN", [&] {
        int rc = joint_ctpd_cycle(&f->c);
        printf("  q[0] = NaN -> %s \"%s\"\n", rc == ONK_OK ? "OK" : "ERR", f->c.errmsg);
        return rc != ONK_OK && f->c.errmsg[0] != 0 && std::isnan(P(f, joint_ctpd_PORT_q_err)[0]);
    });
    CHECK(no_crash);
    CHECK(joint_ctpd_off(&f->c) == ONK_OK);
    CHECK(joint_ctpd_error(&f->c) == ONK_ERR);
    CHECK(joint_ctpd_clear(&f->c) == ONK_OK);
    CHECK(joint_ctpd_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == nullptr);
    free(f);
}

/* Closed loop on MuJoCo's simulation of the same URDF (500 Hz, Euler), with
 * the default omega and zeta for both robots: a quintic move of 0.5 rad per
 * joint in 1.5 s is tracked within 3e-4 rad, ends within 1e-4 rad of the
 * goal and never clamps (MuJoCo's Euler integrates the damping implicitly:
 * implicit_damping, the default, is what makes arm6's wrist_roll track). */
struct Loop {
    double track, e_end, peak_share;
};

static Loop closed_loop(const char *urdf, double friction_band)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r);
    f->mval[joint_ctpd_MOD_friction_band][0] = friction_band;
    CHECK(joint_ctpd_init(&f->c) == ONK_OK);
    CHECK(joint_ctpd_on(&f->c) == ONK_OK);
    double *q = P(f, joint_ctpd_PORT_q), *qd = P(f, joint_ctpd_PORT_qd);
    double *qr = P(f, joint_ctpd_PORT_q_ref), *qdr = P(f, joint_ctpd_PORT_qd_ref), *tau = P(f, joint_ctpd_PORT_tau);
    for (int j = 0; j < n; j++) r.d->qpos[j] = r.d->qvel[j] = 0;
    mj_forward(r.m, r.d);
    const double T = 1.5, D = 0.5;
    double track = 0, peak_share = 0;
    for (int k = 0; k <= 1000; k++) {
        double s = std::fmin(k * 0.002 / T, 1.0);
        double b = s * s * s * (10 - 15 * s + 6 * s * s), bd = 30 * s * s * (1 - s) * (1 - s) / T;
        for (int j = 0; j < n; j++) {
            q[j] = r.d->qpos[j];
            qd[j] = r.d->qvel[j];
            qr[j] = (j % 2 ? -D : D) * b;
            qdr[j] = (j % 2 ? -D : D) * bd;
            track = std::fmax(track, std::fabs(qr[j] - q[j]));
        }
        CHECK(joint_ctpd_cycle(&f->c) == ONK_OK);
        for (int j = 0; j < n; j++) {
            r.d->qfrc_applied[j] = tau[j];
            peak_share = std::fmax(peak_share, std::fabs(tau[j]) / effort(r, j));
        }
        mj_step(r.m, r.d);
    }
    double e_end = 0;
    for (int j = 0; j < n; j++) e_end = std::fmax(e_end, std::fabs((j % 2 ? -D : D) - r.d->qpos[j]));
    printf("  %s closed loop on MuJoCo (friction_band %g): tracking |e| <= %.2e rad, final |e| %.2e rad, peak |tau| "
           "%.0f%% of effort\n", urdf, friction_band, track, e_end, 100 * peak_share);
    CHECK(joint_ctpd_kill(&f->c) == ONK_OK);
    free(f);
    return Loop{track, e_end, peak_share};
}

static void test_closed_loop(const char *urdf)
{
    Loop l = closed_loop(urdf, joint_ctpd_DEFAULT_friction_band);
    CHECK(l.track < 3e-4); /* without implicit_damping arm6 gives 5.8e-4 */
    CHECK(l.e_end < 1e-4);
    CHECK(l.peak_share < 0.99);
}

/* Dry friction (the URDF's <dynamics friction>, MuJoCo's frictionloss):
 * arm6 with 0.05 N*m on every joint, several times its wrist's inertial
 * torque in this move.  Uncompensated (friction_band 0) the wrist lags by
 * 0.2 rad and stops 0.05 rad short (measured); compensated (the default
 * friction_band) it ends within the quality bound, 1e-3 rad, and tracks ten
 * times better.  Not as well as without friction: MuJoCo's frictionloss is
 * a soft constraint whose force depends on the joint's inertia and the
 * solver, so f tanh(v / band) is an approximation of it. */
static void test_friction(void)
{
    FILE *in = fopen(ARM6, "r"), *out = fopen("arm6_friction.urdf", "w");
    CHECK(in && out);
    if (!in || !out) return;
    char line[512];
    while (fgets(line, sizeof line, in)) {
        char *at = strstr(line, "<dynamics damping=");
        if (at) {
            char *end = strstr(at, "/>");
            CHECK(end != nullptr);
            *end = 0;
            fprintf(out, "%s friction=\"0.05\"/>\n", line);
        } else {
            fputs(line, out);
        }
    }
    fclose(in), fclose(out);
    Robot r("arm6_friction.urdf");
    NEAR(r.m->dof_frictionloss[5], 0.05, 0);
    NEAR(r.kin[ONK_KIN_JOINT(5) + ONK_KJ_FRICTION], 0.05, 0);
    Loop on = closed_loop("arm6_friction.urdf", joint_ctpd_DEFAULT_friction_band);
    Loop off = closed_loop("arm6_friction.urdf", 0.0);
    CHECK(on.e_end < 1e-3);
    CHECK(on.track < 0.1 * off.track);
    CHECK(on.peak_share < 0.99);
    CHECK(off.e_end > 10 * on.e_end && off.e_end > 1e-3); /* the compensation is what makes it arrive */
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    P(f, joint_ctpd_PORT_kin)[0] = 0;
    CHECK(joint_ctpd_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "not a version 2 kinematic table");
    CHECK(joint_ctpd_kill(&f->c) == ONK_OK);
    free(f);
}

int main()
{
    test_init_failures();
    test_against_mujoco(ARM3, 60);
    test_against_mujoco(ARM6, 60);
    test_closed_loop(ARM3);
    test_closed_loop(ARM6);
    test_friction();
    return fake_report();
}
