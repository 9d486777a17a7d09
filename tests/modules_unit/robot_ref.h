/*
 * robot_ref.h - for the C++ unit tests of the model-based modules: a robot's
 * kinematic table `kin` from its URDF (onk_kin_from_urdf, as robot_mujoco
 * supplies it, gravity from the MuJoCo model), and MuJoCo 2.2's import of
 * the same file as the independent reference (tool point, Jacobian, bias
 * forces, mass matrix).
 */
#ifndef ROBOT_REF_H
#define ROBOT_REF_H

#include "fake_ctx.h"
#include "onika_kin.h"

#include <mujoco/mujoco.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <random>
#include <vector>

#define ARM3 ONK_TEST_ROOT "/examples/robots/arm3.urdf"
#define ARM6 ONK_TEST_ROOT "/examples/robots/arm6.urdf"

struct Robot {
    mjModel *m = nullptr;
    mjData *d = nullptr;
    std::vector<double> kin;
    uint32_t len = 0;
    int n = 0;
    int tool_body = -1; /* the chain's last body: the tool frame */

    explicit Robot(const char *urdf) : kin(ONK_KIN_CAPACITY, 0.0)
    {
        char err[1000] = "";
        if (onk_kin_from_urdf(urdf, kin.data(), ONK_KIN_CAPACITY, &len, nullptr, 0, err, sizeof err) != 0) {
            printf("cannot parse %s: %s\n", urdf, err);
            exit(2);
        }
        m = mj_loadXML(urdf, nullptr, err, sizeof err);
        if (!m) {
            printf("MuJoCo cannot load %s: %s\n", urdf, err);
            exit(2);
        }
        d = mj_makeData(m);
        n = (int)kin[1];
        for (int i = 0; i < 3; i++) kin[2 + i] = m->opt.gravity[i];
        tool_body = m->nbody - 1;
        if (m->nv != n) {
            printf("%s: MuJoCo has %d dofs, kin %d joints\n", urdf, m->nv, n);
            exit(2);
        }
    }
    ~Robot()
    {
        mj_deleteData(d);
        mj_deleteModel(m);
    }
    Robot(const Robot &) = delete;
    Robot &operator=(const Robot &) = delete;

    double lower(int j) const { return kin[ONK_KIN_JOINT(j) + ONK_KJ_LOWER]; }
    double upper(int j) const { return kin[ONK_KIN_JOINT(j) + ONK_KJ_UPPER]; }

    /* Tool point at q (MuJoCo forward kinematics). */
    void tool(const double *q, double x[3])
    {
        for (int j = 0; j < n; j++) d->qpos[j] = q[j];
        mj_kinematics(m, d);
        for (int i = 0; i < 3; i++) x[i] = d->xpos[3 * tool_body + i];
    }
    /* 3 x n position Jacobian of the tool point at q, row-major (MuJoCo mj_jac). */
    void jacobian(const double *q, double *J)
    {
        for (int j = 0; j < n; j++) d->qpos[j] = q[j];
        mj_kinematics(m, d);
        mj_comPos(m, d);
        std::vector<mjtNum> jacp(3 * m->nv);
        mj_jac(m, d, jacp.data(), nullptr, d->xpos + 3 * tool_body, tool_body);
        for (int i = 0; i < 3 * n; i++) J[i] = jacp[i];
    }
    /* qfrc_bias = C(q, qd) qd + g(q), and M(q) (n x n row-major) if M != NULL. */
    void dynamics(const double *q, const double *qd, double *bias, double *M)
    {
        for (int j = 0; j < n; j++) {
            d->qpos[j] = q[j];
            d->qvel[j] = qd ? qd[j] : 0.0;
        }
        mj_forward(m, d);
        for (int j = 0; j < n; j++) bias[j] = d->qfrc_bias[j];
        if (M) mj_fullM(m, M, d->qM);
    }
    /* A uniform random configuration within the joint limits. */
    void random_q(std::mt19937_64 &rng, double *q) const
    {
        for (int j = 0; j < n; j++) {
            std::uniform_real_distribution<double> u(lower(j), upper(j));
            q[j] = u(rng);
        }
    }
};

/* Put NDOF, NKIN and the table kin[len] on a fake task's ports (lengths as the runtime resolves them). */
static inline void put_kin(fake *f, int p_ndof, int p_nkin, int p_kin, const double *kin, uint32_t len)
{
    f->plen[p_ndof] = f->plen[p_nkin] = 1;
    I32(f, p_ndof)[0] = (int32_t)kin[1];
    I32(f, p_nkin)[0] = (int32_t)len;
    f->plen[p_kin] = len;
    for (uint32_t i = 0; i < len; i++) P(f, p_kin)[i] = kin[i];
}
static inline void put_kin(fake *f, int p_ndof, int p_nkin, int p_kin, const Robot &r)
{
    put_kin(f, p_ndof, p_nkin, p_kin, r.kin.data(), r.len);
}

/* A kinematic table alone (no MuJoCo reference), from a URDF cut at a tip
 * link as robot_mujoco's `tip` cuts it. */
struct KinTable {
    std::vector<double> kin;
    uint32_t len = 0;
    int n = 0;
    double lower(int j) const { return kin[ONK_KIN_JOINT(j) + ONK_KJ_LOWER]; }
    double upper(int j) const { return kin[ONK_KIN_JOINT(j) + ONK_KJ_UPPER]; }
};
static inline KinTable kin_at_tip(const char *urdf, const char *tip)
{
    KinTable t;
    t.kin.assign(ONK_KIN_CAPACITY, 0.0);
    char err[1000] = "";
    int held = 0;
    if (onk_kin_from_urdf_tip(urdf, tip, t.kin.data(), ONK_KIN_CAPACITY, &t.len, nullptr, 0, &held, err,
                              sizeof err) != 0) {
        printf("cannot parse %s at tip %s: %s\n", urdf, tip, err);
        exit(2);
    }
    t.n = (int)t.kin[1];
    return t;
}
/* The Panda cut at its tool frame between the fingers, as reach_pose_panda.app.yaml does. */
#define PANDA ONK_TEST_ROOT "/examples/robots/panda/panda.urdf"
#define PANDA_TCP "fer_hand_tcp"

/* |a - b| <= rel * max(|b|, floor): relative, with an absolute floor near zero. */
static inline bool close_rel(double a, double b, double rel, double floor)
{
    return std::fabs(a - b) <= rel * std::fmax(std::fabs(b), floor);
}

/* Run body() in a child process: a routine that crashes (an uncaught C++
 * exception through the C interface aborts) must not take the whole test
 * program with it.  Returns 1 if the child exited normally with body()'s
 * result 1; prints what happened otherwise. */
template <class F> static int in_child(const char *what, F body)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) return 0;
    if (pid == 0) {
        int ok = body();
        fflush(stdout);
        _exit(ok ? 0 : 1);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return 0;
    if (WIFSIGNALED(status)) {
        printf("  %s: the process died of signal %d\n", what, WTERMSIG(status));
        return 0;
    }
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

#endif /* ROBOT_REF_H */
