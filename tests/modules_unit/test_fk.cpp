/* Unit test of modules/fk: the tool point and orientation against MuJoCo,
 * the position and angular Jacobians against central finite differences of
 * the module's own x_ee and R_ee and against MuJoCo's mj_jac, the same
 * finite differences on the Panda (cut at its tool frame fer_hand_tcp),
 * NJAC, Init failures. */
#include "robot_ref.h"
#include "onika_kin_math.h"

#include "fk.ports.h"

static fake *make(const Robot &r)
{
    fake *f = fake_new(fk_N_PORTS, fk_N_MODS, (uint32_t)r.n, 0.002);
    put_kin(f, fk_PORT_NDOF, fk_PORT_NKIN, fk_PORT_kin, r);
    f->plen[fk_PORT_NJAC] = 1;
    f->plen[fk_PORT_x_ee] = 3;
    f->plen[fk_PORT_J] = f->plen[fk_PORT_J_w] = 120; /* the variables' capacity during Init */
    f->plen[fk_PORT_R_ee] = 9;
    return f;
}

/* The tool frame from the module at q: x, R (row-major 9). */
static void frame_at(fake *f, const double *q, int n, double x[3], double R[9])
{
    for (int j = 0; j < n; j++) P(f, fk_PORT_q)[j] = q[j];
    CHECK(fk_cycle(&f->c) == ONK_OK);
    for (int i = 0; i < 3; i++) x[i] = P(f, fk_PORT_x_ee)[i];
    for (int i = 0; i < 9; i++) R[i] = P(f, fk_PORT_R_ee)[i];
}

/* Worst differences of the module's J and J_w at q from central finite
 * differences of its own x_ee and R_ee: d x / d q_j, and the rotation
 * vector of R(q + h e_j) R(q - h e_j)^T over 2 h (the angular velocity of
 * the tool frame, world frame, per unit of qd_j).  Also: R_ee orthonormal. */
static void fd_check(fake *f, const double *q, int n, double *worst_p, double *worst_w, double *worst_ortho)
{
    double x[3], R[9], J[3 * ONK_KIN_MAX_JOINTS], Jw[3 * ONK_KIN_MAX_JOINTS];
    frame_at(f, q, n, x, R);
    for (int i = 0; i < 3 * n; i++) J[i] = P(f, fk_PORT_J)[i], Jw[i] = P(f, fk_PORT_J_w)[i];
    onk::Mat3 Rm = onk::mat3(R), RRt = onk::mul(Rm, onk::transpose(Rm));
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) *worst_ortho = std::fmax(*worst_ortho, std::fabs(RRt.m[a][b] - (a == b)));
    const double h = 1e-6;
    for (int j = 0; j < n; j++) {
        double qp[ONK_KIN_MAX_JOINTS], qm[ONK_KIN_MAX_JOINTS], xp[3], xn[3], Rp[9], Rn[9];
        for (int k = 0; k < n; k++) qp[k] = qm[k] = q[k];
        qp[j] += h;
        qm[j] -= h;
        frame_at(f, qp, n, xp, Rp);
        frame_at(f, qm, n, xn, Rn);
        onk::Vec3 w = onk::scale(onk::rot_error(onk::mat3(Rp), onk::mat3(Rn)), 1.0 / (2 * h));
        for (int i = 0; i < 3; i++) {
            *worst_p = std::fmax(*worst_p, std::fabs(J[i * n + j] - (xp[i] - xn[i]) / (2 * h)));
            *worst_w = std::fmax(*worst_w, std::fabs(Jw[i * n + j] - w[i]));
        }
    }
}

/* x_ee from the module at q. */
static void x_at(fake *f, const double *q, int n, double x[3])
{
    for (int j = 0; j < n; j++) P(f, fk_PORT_q)[j] = q[j];
    CHECK(fk_cycle(&f->c) == ONK_OK);
    for (int i = 0; i < 3; i++) x[i] = P(f, fk_PORT_x_ee)[i];
}

static void test_robot(const char *urdf, int configs)
{
    Robot r(urdf);
    const int n = r.n;
    fake *f = make(r);
    CHECK(fk_init(&f->c) == ONK_OK);
    CHECK(I32(f, fk_PORT_NJAC)[0] == 3 * n);
    f->plen[fk_PORT_J] = f->plen[fk_PORT_J_w] = (uint32_t)(3 * n);
    CHECK(fk_on(&f->c) == ONK_OK);

    std::mt19937_64 rng(12345);
    double worst_x = 0, worst_R = 0, worst_fd = 0, worst_wfd = 0, worst_ortho = 0, worst_mj = 0, worst_wmj = 0;
    for (int c = 0; c < configs; c++) {
        double q[ONK_KIN_MAX_JOINTS], x[3], R[9], xm[3], J[3 * ONK_KIN_MAX_JOINTS], Jw[3 * ONK_KIN_MAX_JOINTS];
        r.random_q(rng, q);
        if (c == 0)
            for (int j = 0; j < n; j++) q[j] = 0; /* the initial pose too */
        frame_at(f, q, n, x, R);
        for (int i = 0; i < 3 * n; i++) J[i] = P(f, fk_PORT_J)[i], Jw[i] = P(f, fk_PORT_J_w)[i];
        r.tool(q, xm);
        for (int i = 0; i < 3; i++) worst_x = std::fmax(worst_x, std::fabs(x[i] - xm[i]));
        /* MuJoCo's frame of the tool body (after r.tool: its kinematics at q) */
        for (int i = 0; i < 9; i++) worst_R = std::fmax(worst_R, std::fabs(R[i] - r.d->xmat[9 * r.tool_body + i]));
        fd_check(f, q, n, &worst_fd, &worst_wfd, &worst_ortho);
        /* mj_jac: both halves */
        for (int j = 0; j < n; j++) r.d->qpos[j] = q[j];
        mj_kinematics(r.m, r.d);
        mj_comPos(r.m, r.d);
        std::vector<mjtNum> jacp(3 * r.m->nv), jacr(3 * r.m->nv);
        mj_jac(r.m, r.d, jacp.data(), jacr.data(), r.d->xpos + 3 * r.tool_body, r.tool_body);
        for (int i = 0; i < 3 * n; i++) {
            worst_mj = std::fmax(worst_mj, std::fabs(J[i] - jacp[i]));
            worst_wmj = std::fmax(worst_wmj, std::fabs(Jw[i] - jacr[i]));
        }
    }
    printf("  %s: %d configurations: |x_ee - MuJoCo| <= %.2e m, |R_ee - MuJoCo| <= %.2e, |R R^T - I| <= %.2e, "
           "|J - finite differences| <= %.2e, |J_w - finite differences| <= %.2e, |J - mj_jac| <= %.2e, "
           "|J_w - mj_jac| <= %.2e\n", urdf, configs, worst_x, worst_R, worst_ortho, worst_fd, worst_wfd, worst_mj,
           worst_wmj);
    CHECK(worst_x < 1e-9);
    CHECK(worst_R < 1e-9);
    CHECK(worst_ortho < 1e-12);
    CHECK(worst_fd < 1e-7);
    CHECK(worst_wfd < 1e-7);
    CHECK(worst_mj < 1e-9);
    CHECK(worst_wmj < 1e-9);
    CHECK(fk_off(&f->c) == ONK_OK);
    CHECK(fk_error(&f->c) == ONK_ERR);
    CHECK(fk_clear(&f->c) == ONK_OK);
    CHECK(fk_kill(&f->c) == ONK_OK);
    free(f);
}

/* The Panda at its tool frame fer_hand_tcp (a tree cut by the tip, as
 * reach_pose_panda.app.yaml does): J and J_w against finite differences. */
static void test_panda(int configs)
{
    const KinTable t = kin_at_tip(PANDA, PANDA_TCP);
    const int n = t.n;
    CHECK(n == 7);
    fake *f = fake_new(fk_N_PORTS, fk_N_MODS, (uint32_t)n, 0.002);
    put_kin(f, fk_PORT_NDOF, fk_PORT_NKIN, fk_PORT_kin, t.kin.data(), t.len);
    f->plen[fk_PORT_NJAC] = 1;
    f->plen[fk_PORT_x_ee] = 3;
    f->plen[fk_PORT_R_ee] = 9;
    f->plen[fk_PORT_J] = f->plen[fk_PORT_J_w] = (uint32_t)(3 * n);
    CHECK(fk_init(&f->c) == ONK_OK);
    std::mt19937_64 rng(99);
    double worst_fd = 0, worst_wfd = 0, worst_ortho = 0;
    for (int c = 0; c < configs; c++) {
        double q[ONK_KIN_MAX_JOINTS];
        for (int j = 0; j < n; j++) {
            std::uniform_real_distribution<double> u(t.lower(j), t.upper(j));
            q[j] = u(rng);
        }
        fd_check(f, q, n, &worst_fd, &worst_wfd, &worst_ortho);
    }
    /* the ready pose: the hand points down, its TCP 0.1034 m beyond the flange */
    const double ready[7] = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
    double x[3], R[9];
    frame_at(f, ready, n, x, R);
    NEAR(R[8], -1, 1e-5); /* the tool's z axis points down */
    NEAR(x[1], 0, 1e-12);
    printf("  panda (tip fer_hand_tcp): %d configurations: |J - finite differences| <= %.2e, |J_w - finite "
           "differences| <= %.2e, |R R^T - I| <= %.2e; ready pose: tool at %.4f %.4f %.4f, z axis %.5f %.5f %.5f\n",
           configs, worst_fd, worst_wfd, worst_ortho, x[0], x[1], x[2], R[2], R[5], R[8]);
    CHECK(worst_fd < 1e-7);
    CHECK(worst_wfd < 1e-7);
    CHECK(worst_ortho < 1e-12);
    CHECK(fk_kill(&f->c) == ONK_OK);
    free(f);
}

/* arm3 by hand: upright, and shoulder at +pi/2 with yaw at +pi/2. */
static void test_arm3_by_hand(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    CHECK(fk_init(&f->c) == ONK_OK);
    f->plen[fk_PORT_J] = f->plen[fk_PORT_J_w] = 9;
    const double *x = P(f, fk_PORT_x_ee), *J = P(f, fk_PORT_J);
    double q0[3] = {0, 0, 0}, x0[3];
    x_at(f, q0, 3, x0);
    NEAR(x[0], 0, 1e-15); NEAR(x[1], 0, 1e-15); NEAR(x[2], 0.815, 1e-12);
    /* yaw moves nothing on its axis; shoulder and elbow swing the tool along +x */
    NEAR(J[0 * 3 + 0], 0, 1e-15); NEAR(J[1 * 3 + 0], 0, 1e-15); NEAR(J[2 * 3 + 0], 0, 1e-15);
    NEAR(J[0 * 3 + 1], 0.595, 1e-12); NEAR(J[0 * 3 + 2], 0.295, 1e-12);
    NEAR(J[2 * 3 + 1], 0, 1e-15);
    double q1[3] = {M_PI / 2, M_PI / 2, 0}, x1[3];
    x_at(f, q1, 3, x1);
    NEAR(x[0], 0, 1e-12); NEAR(x[1], 0.595, 1e-12); NEAR(x[2], 0.22, 1e-12);
    /* the shoulder now lifts the tool: d z / d q1 = -0.595 (rotation about +y turns +x into -z) */
    NEAR(J[2 * 3 + 1], -0.595, 1e-12);
    NEAR(J[0 * 3 + 0], -0.595, 1e-12); /* yaw: the tool at +y moves along -x */
    /* angular rows: yaw about z, shoulder and elbow about y turned by the yaw to -x */
    const double *Jw = P(f, fk_PORT_J_w);
    NEAR(Jw[2 * 3 + 0], 1, 1e-12);
    NEAR(Jw[0 * 3 + 1], -1, 1e-12); NEAR(Jw[0 * 3 + 2], -1, 1e-12);
    NEAR(Jw[1 * 3 + 1], 0, 1e-12); NEAR(Jw[2 * 3 + 1], 0, 1e-12);
    CHECK(fk_kill(&f->c) == ONK_OK);
    free(f);
}

static void test_init_failures(void)
{
    Robot r(ARM3);
    fake *f = make(r);
    f->plen[fk_PORT_J] = 8;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "J holds 8 values, 3 x 3 are needed");
    free(f);
    f = make(r);
    f->plen[fk_PORT_J_w] = 8;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "J_w holds 8 values, 3 x 3 are needed");
    free(f);
    f = make(r);
    I32(f, fk_PORT_NDOF)[0] = 6;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "kin describes 3 joints, NDOF is 6");
    free(f);
    f = make(r);
    P(f, fk_PORT_kin)[1] = 0; /* an MJCF robot: no joints */
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "needs a URDF model");
    free(f);
    f = make(r);
    f->plen[fk_PORT_kin] = 3;
    CHECK(fk_init(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "not a version 2 kinematic table");
    free(f);
}

int main()
{
    test_init_failures();
    test_arm3_by_hand();
    test_robot(ARM3, 100);
    test_robot(ARM6, 100);
    test_panda(50);
    return fake_report();
}
