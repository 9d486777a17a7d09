/*
 * crosscheck.cpp - two independent engines on one robot description.
 *
 *   crosscheck ROBOT.urdf [CONFIGS] [SEED] [TIP]
 *
 * TIP: the chain's end link (robot_mujoco's modifier tip) of a URDF tree;
 * MuJoCo's joints off the chain (a hand's fingers) are kept at their hold
 * position (onk_kin_hold_position) with zero velocity, so the chain's
 * dynamics are those of the tree with them rigid, which is what kin says.
 * A URDF's meshes are given to MuJoCo as the robot interface does, by file
 * name, from where the URDF names them (relative to its folder).
 *
 * The URDF is parsed twice: by urdfdom, into the flat table `kin`
 * (modules/common/onika_kin.h), from which Simbody's model and Onika's own
 * forward kinematics are built; and by MuJoCo 2.2's URDF importer.  At
 * CONFIGS random joint configurations (uniform within the joint limits,
 * std::mt19937_64 seeded with SEED) it compares:
 *
 *   gravity    Simbody's gravity torques g(q)           vs MuJoCo qfrc_bias, qvel = 0
 *   bias       Simbody's inverse dynamics C(q,qd) + g(q) vs MuJoCo qfrc_bias, random qvel
 *   mass       Simbody's M(q)                           vs MuJoCo's mj_fullM
 *   bodies     Simbody's body origins                   vs MuJoCo xpos of the joints' bodies
 *   tool       onk::forward_kinematics tool point       vs MuJoCo xpos of the chain's last body
 *   jacobian   onk::forward_kinematics tool Jacobian    vs MuJoCo mj_jac at that point
 *
 * Error measure, per element: |a - b| / max(|b|, floor), so it is purely
 * relative except for values below the floor (exact zeros, such as the
 * gravity torque of a vertical axis), where it is |a - b| / floor:
 * floor = 1e-3 N*m, m, m/rad and 1e-6 kg*m^2 (mass matrix).  It prints one
 * line per quantity, "crosscheck ROBOT QUANTITY max_rel E at config K", and
 * exits 1 if any exceeds 1e-6 (2 on a usage or loading error).
 *
 * MuJoCo's options come from the URDF's <mujoco> element; gravity is read
 * from the MuJoCo model and written into kin[2..4], as the robot interface
 * does, so both engines use the same gravity.
 */
#include "onika_kin.h"
#include "onika_kin_math.h"
#include "onika_simbody.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

const double TOL = 1e-6;

struct Stat {
    const char *name;
    double floor;
    double max_rel;
    int at;
    Stat(const char *name_, double floor_) : name(name_), floor(floor_), max_rel(0), at(-1) {}
    void add(double a, double b, int config)
    {
        double d = std::fabs(a - b) / std::fmax(std::fabs(b), floor);
        if (!(d <= max_rel)) { /* also catches NaN */
            max_rel = std::isnan(d) ? INFINITY : d;
            at = config;
        }
    }
};

} /* namespace */

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: crosscheck ROBOT.urdf [CONFIGS] [SEED]\n");
        return 2;
    }
    const char *path = argv[1];
    int configs = argc > 2 ? std::atoi(argv[2]) : 200;
    unsigned long seed = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 20240611UL;
    const char *tip = argc > 4 ? argv[4] : nullptr;
    std::string robot = path;
    robot = robot.substr(robot.find_last_of('/') + 1);
    robot = robot.substr(0, robot.find('.'));

    /* urdfdom -> kin */
    std::vector<double> kin(ONK_KIN_CAPACITY);
    uint32_t len = 0;
    char names[4096], err[1000];
    if (onk_kin_from_urdf_tip(path, tip, kin.data(), (uint32_t)kin.size(), &len, names, sizeof names, nullptr, err,
                              sizeof err)) {
        std::fprintf(stderr, "crosscheck: %s\n", err);
        return 2;
    }
    int n = (int)kin[1];

    /* MuJoCo */
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    {
        std::string text, dir = path;
        dir = dir.find('/') == std::string::npos ? "./" : dir.substr(0, dir.find_last_of('/') + 1);
        if (FILE *f = std::fopen(path, "rb")) {
            char buf[4096];
            size_t k;
            while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, k);
            std::fclose(f);
        }
        for (size_t at = text.find("<mesh"); at != std::string::npos; at = text.find("<mesh", at + 5)) {
            size_t a = text.find("filename=\"", at);
            if (a == std::string::npos || a > text.find('>', at)) continue;
            size_t e = text.find('"', a + 10);
            std::string file = text.substr(a + 10, e - a - 10);
            mj_addFileVFS(&vfs, "", (file[0] == '/' ? file : dir + file).c_str()); /* 2: the same file again */
        }
    }
    mjModel *m = mj_loadXML(path, &vfs, err, sizeof err);
    mj_deleteVFS(&vfs);
    if (!m) {
        std::fprintf(stderr, "crosscheck: MuJoCo cannot load %s: %s\n", path, err);
        return 2;
    }
    mjData *d = mj_makeData(m);
    for (int i = 0; i < 3; i++) kin[2 + i] = m->opt.gravity[i];

    /* Joint j of kin <-> MuJoCo joint, by name (urdfdom's order, root to tip). */
    std::vector<int> jnt(n), body(n), qadr(n), vadr(n);
    char *save = nullptr;
    char *name = strtok_r(names, "\n", &save);
    for (int j = 0; j < n; j++, name = strtok_r(nullptr, "\n", &save)) {
        jnt[j] = name ? mj_name2id(m, mjOBJ_JOINT, name) : -1;
        if (jnt[j] < 0 || (m->jnt_type[jnt[j]] != mjJNT_HINGE && m->jnt_type[jnt[j]] != mjJNT_SLIDE)) {
            std::fprintf(stderr, "crosscheck: joint %d (%s) is not a joint of MuJoCo's\n", j, name ? name : "?");
            return 2;
        }
        body[j] = m->jnt_bodyid[jnt[j]];
        qadr[j] = m->jnt_qposadr[jnt[j]];
        vadr[j] = m->jnt_dofadr[jnt[j]];
    }
    /* MuJoCo's joints off the chain: at their hold position */
    for (int k = 0; k < m->njnt; k++) {
        bool on = false;
        for (int j = 0; j < n; j++) on = on || jnt[j] == k;
        if (on) continue;
        if (m->jnt_type[k] != mjJNT_HINGE && m->jnt_type[k] != mjJNT_SLIDE) {
            std::fprintf(stderr, "crosscheck: MuJoCo's joint %d is not a hinge or slide joint\n", k);
            return 2;
        }
        m->qpos0[m->jnt_qposadr[k]] =
            onk_kin_hold_position(m->jnt_range[2 * k], m->jnt_range[2 * k + 1], m->jnt_limited[k]);
    }
    mj_resetData(m, d);
    int tool_body = tip ? mj_name2id(m, mjOBJ_BODY, tip) : m->nbody - 1; /* the chain's last link: the tool frame */
    if (tool_body < 0) {
        std::fprintf(stderr, "crosscheck: MuJoCo has no body '%s'\n", tip);
        return 2;
    }
    const int nv = m->nv;

    onk::SimbodyArm arm(kin.data());
    Stat gravity("gravity", 1e-3), bias("bias", 1e-3), mass("mass", 1e-6), bodies("bodies", 1e-3),
        tool("tool", 1e-3), jacobian("jacobian", 1e-3);
    std::mt19937_64 rng(seed);
    std::vector<double> q(n), qd(n), zero(n, 0.0), tau(n), M(n * n), Mmj(nv * nv), J(3 * n), jacp(3 * nv);

    for (int k = 0; k < configs; k++) {
        for (int j = 0; j < n; j++) {
            const double *r = kin.data() + ONK_KIN_JOINT(j);
            std::uniform_real_distribution<double> u(r[ONK_KJ_LOWER], r[ONK_KJ_UPPER]);
            std::uniform_real_distribution<double> v(-2.0, 2.0);
            q[j] = u(rng);
            qd[j] = v(rng);
        }
        /* Zero velocity: gravity, mass matrix, positions. */
        for (int j = 0; j < n; j++) d->qpos[qadr[j]] = q[j], d->qvel[vadr[j]] = 0.0;
        mj_forward(m, d);
        arm.gravity(q.data(), tau.data());
        for (int j = 0; j < n; j++) gravity.add(tau[j], d->qfrc_bias[vadr[j]], k);
        arm.mass_matrix(q.data(), M.data());
        mj_fullM(m, Mmj.data(), d->qM);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) mass.add(M[i * n + j], Mmj[vadr[i] * nv + vadr[j]], k);
        for (int j = 0; j < n; j++) {
            double p[3];
            arm.origin(q.data(), j, p);
            for (int i = 0; i < 3; i++) bodies.add(p[i], d->xpos[3 * body[j] + i], k);
        }
        onk::Pose E;
        onk::forward_kinematics(kin.data(), q.data(), nullptr, &E, J.data());
        for (int i = 0; i < 3; i++) tool.add(E.p[i], d->xpos[3 * tool_body + i], k);
        mj_jac(m, d, jacp.data(), nullptr, &d->xpos[3 * tool_body], tool_body);
        for (int r = 0; r < 3; r++)
            for (int j = 0; j < n; j++) jacobian.add(J[r * n + j], jacp[r * nv + vadr[j]], k);

        /* Nonzero velocity: Coriolis and centrifugal terms as well. */
        for (int j = 0; j < n; j++) d->qvel[vadr[j]] = qd[j];
        mj_forward(m, d);
        arm.inverse_dynamics(q.data(), qd.data(), zero.data(), true, tau.data());
        for (int j = 0; j < n; j++) bias.add(tau[j], d->qfrc_bias[vadr[j]], k);
    }

    int bad = 0;
    for (const Stat *s : {&gravity, &bias, &mass, &bodies, &tool, &jacobian}) {
        std::printf("crosscheck %s %s max_rel %.3g at config %d (%d configs, seed %lu)\n", robot.c_str(), s->name,
                    s->max_rel, s->at, configs, seed);
        bad |= !(s->max_rel <= TOL);
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    return bad ? 1 : 0;
}
