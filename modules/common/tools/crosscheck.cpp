/*
 * crosscheck.cpp - two independent engines on one robot description: the
 * harness of `onika robot URDF --crosscheck N` (compiler/onika/robot_cmd.py,
 * which builds it once into its cache and prints its findings as a table).
 *
 *   crosscheck ROBOT.urdf CONFIGS SEED TIP
 *
 * TIP: the chain's end link (robot_mujoco's modifier tip; onika robot gives
 * the end of the only chain when none is named, robot_model.py's
 * RobotModel.tip).  MuJoCo's joints off the chain (a hand's fingers) are
 * kept at their hold position (onk_kin_hold_position) with zero velocity,
 * so the chain's dynamics are those of the tree with them rigid, which is
 * what kin says.  A URDF's meshes are given to MuJoCo as the robot
 * interface does, by file name, from where the URDF names them (relative
 * to its folder).
 *
 * The URDF is parsed twice: by urdfdom, into the flat table `kin`
 * (modules/common/onika_kin.h, onika_kin_urdf.cpp), from which Simbody's
 * model and Onika's own forward kinematics are built; and by MuJoCo 2.2's
 * URDF importer, into two models:
 *
 *   "as loaded"  the file as robot_mujoco loads it.  MuJoCo fuses static
 *                bodies (fusestatic, its default for a URDF) unless the
 *                file's <mujoco><compiler> says otherwise: a link fixed to
 *                its parent is then no body of MuJoCo's.
 *   "kept"       the same text with fusestatic="false" written into its
 *                <mujoco><compiler>: every link is a body of its own.
 *
 * The dynamics are compared with the kept model: there MuJoCo composes the
 * fixed links' masses itself, through its tree (an independent computation
 * of what onika_kin_urdf.cpp merges by hand), whereas when it fuses them its
 * compiler re-diagonalizes the fused inertia (mju_eig3), which loses ~1e-8
 * of it (measured on tests/models/fixed_inner.urdf: 1.1e-10 kg m^2 of
 * 0.0104; Onika's merge agrees with numpy to 1e-16), MuJoCo's own round-off,
 * not the conversion's.  That difference, as loaded against kept, is
 * printed as the line "fusion" (information, not compared).  The positions
 * are compared with the model as loaded, at the right point: a tip that
 * MuJoCo fused into a parent body is that body's frame composed with the
 * URDF's fixed joints between them (parent body plus the fixed offset).
 *
 * At CONFIGS random joint configurations (uniform within the joint limits, a
 * continuous joint within one turn, std::mt19937_64 seeded with SEED) it compares:
 *
 *   gravity    Simbody's gravity torques g(q)            vs MuJoCo qfrc_bias, qvel = 0
 *   bias       Simbody's inverse dynamics C(q,qd) + g(q) vs MuJoCo qfrc_bias, random qvel
 *   mass       Simbody's M(q)                            vs MuJoCo's mj_fullM
 *   bodies     Simbody's body origins                    vs MuJoCo xpos of the joints' bodies
 *   tool       onk::forward_kinematics tool point        vs MuJoCo's point of the tip link
 *   jacobian   onk::forward_kinematics tool Jacobian     vs MuJoCo mj_jac at that point
 *
 * Error measure, per element: |a - b| / max(|b|, floor), so it is purely
 * relative except for values below the floor (exact zeros, such as the
 * gravity torque of a vertical axis), where it is |a - b| / floor:
 * floor = 1e-3 N*m, m, m/rad and 1e-6 kg*m^2 (mass matrix).
 *
 * Output, one record a line (parsed by robot_cmd.py):
 *   crosscheck ROBOT QUANTITY max_rel E at config K element WHAT onika A mujoco B floor F
 *   fusion QUANTITY max_rel E at config K        (mass, gravity: as loaded vs kept)
 *   tip LINK body BODY offset X Y Z               (BODY: MuJoCo's body the tip is, or is fused into)
 *   config K Q0 Q1 ...                            (each configuration named above)
 * Exit 0 if every quantity is within 1e-6, 1 if not, 2 on a usage or
 * loading error (one line on stderr).
 */
#include "onika_kin.h"
#include "onika_kin_math.h"
#include "onika_simbody.h"

#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace {

const double TOL = 1e-6;

struct Stat {
    const char *name;
    double floor;
    double max_rel = 0;
    int at = -1;
    std::string element;
    double a = 0, b = 0;
    bool fresh = false;       /* a new maximum in this configuration */
    std::vector<double> q_at; /* the configuration of the maximum */
    Stat(const char *name_, double floor_) : name(name_), floor(floor_) {}
    void add(double a_, double b_, int config, const std::string &what)
    {
        double d = std::fabs(a_ - b_) / std::fmax(std::fabs(b_), floor);
        if (!(d <= max_rel)) { /* also catches NaN */
            max_rel = std::isnan(d) ? INFINITY : d;
            at = config, element = what, a = a_, b = b_, fresh = true;
        }
    }
};

std::string idx(const char *fmt, int i, int j = 0)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, i, j);
    return buf;
}

int usage_error(const std::string &msg)
{
    std::fprintf(stderr, "crosscheck: %s\n", msg.c_str());
    return 2;
}

/* The text with comments blanked (same length), so that a search finds elements only. */
std::string without_comments(std::string text)
{
    for (size_t a = text.find("<!--"); a != std::string::npos; a = text.find("<!--", a)) {
        size_t e = text.find("-->", a + 4);
        e = e == std::string::npos ? text.size() : e + 3;
        for (size_t i = a; i < e; i++)
            if (text[i] != '\n') text[i] = ' ';
        a = e;
    }
    return text;
}

/* The end of the start tag that begins at `at` (the offset of its '>'). */
size_t tag_end(const std::string &s, size_t at) { return s.find('>', at); }

/* The URDF's text with MuJoCo's fusestatic="false" in its <mujoco><compiler>. */
std::string keep_static_bodies(const std::string &text)
{
    const std::string s = without_comments(text);
    const std::string attr = " fusestatic=\"false\"";
    size_t mj = s.find("<mujoco");
    while (mj != std::string::npos && !(s[mj + 7] == '>' || s[mj + 7] == '/' || std::isspace((unsigned char)s[mj + 7])))
        mj = s.find("<mujoco", mj + 1);
    if (mj == std::string::npos) {
        size_t r = s.find("<robot");
        while (r != std::string::npos && !(s[r + 6] == '>' || std::isspace((unsigned char)s[r + 6])))
            r = s.find("<robot", r + 1);
        size_t e = r == std::string::npos ? std::string::npos : tag_end(s, r);
        if (e == std::string::npos) return text;
        return text.substr(0, e + 1) + "<mujoco><compiler" + attr + "/></mujoco>" + text.substr(e + 1);
    }
    size_t me = tag_end(s, mj);
    if (me == std::string::npos) return text;
    if (s[me - 1] == '/') /* <mujoco/> */
        return text.substr(0, me - 1) + "><compiler" + attr + "/></mujoco>" + text.substr(me + 1);
    size_t close = s.find("</mujoco", me);
    size_t c = s.find("<compiler", me);
    if (c == std::string::npos || (close != std::string::npos && c > close))
        return text.substr(0, me + 1) + "<compiler" + attr + "/>" + text.substr(me + 1);
    size_t ce = tag_end(s, c);
    size_t f = s.find("fusestatic", c);
    if (f != std::string::npos && f < ce) {
        size_t q1 = s.find_first_of("\"'", f);
        size_t q2 = q1 == std::string::npos ? q1 : s.find(s[q1], q1 + 1);
        if (q2 != std::string::npos && q2 < ce) return text.substr(0, q1 + 1) + "false" + text.substr(q2);
    }
    return text.substr(0, c + 9) + attr + text.substr(c + 9);
}

/* One MuJoCo model of the URDF, and the chain's joints found in it by name. */
struct Engine {
    mjModel *m = nullptr;
    mjData *d = nullptr;
    std::vector<int> body, qadr, vadr;
    ~Engine()
    {
        if (d) mj_deleteData(d);
        if (m) mj_deleteModel(m);
    }
};

/* Load `text` (the URDF's, perhaps edited) as `vfs_name`, with the meshes it names from `dir`. */
bool load(Engine &e, const std::string &text, const std::string &dir, const char *vfs_name,
          const std::vector<std::string> &joints, std::string &why)
{
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    const std::string s = without_comments(text);
    for (size_t at = s.find("<mesh"); at != std::string::npos; at = s.find("<mesh", at + 5)) {
        size_t a = s.find("filename=\"", at);
        if (a == std::string::npos || a > s.find('>', at)) continue;
        size_t end = s.find('"', a + 10);
        std::string file = s.substr(a + 10, end - a - 10);
        mj_addFileVFS(&vfs, "", (file[0] == '/' ? file : dir + file).c_str()); /* 2: the same file again */
    }
    int k = mj_makeEmptyFileVFS(&vfs, vfs_name, (int)text.size());
    if (k != 0) {
        mj_deleteVFS(&vfs);
        why = "cannot put the URDF into MuJoCo's virtual file system";
        return false;
    }
    std::memcpy(vfs.filedata[vfs.nfile - 1], text.data(), text.size());
    char err[1000] = "";
    e.m = mj_loadXML(vfs_name, &vfs, err, sizeof err);
    mj_deleteVFS(&vfs);
    if (!e.m) {
        why = std::string("MuJoCo cannot load it: ") + err;
        return false;
    }
    e.d = mj_makeData(e.m);
    int n = (int)joints.size();
    e.body.resize(n), e.qadr.resize(n), e.vadr.resize(n);
    std::set<int> on;
    for (int j = 0; j < n; j++) {
        int id = mj_name2id(e.m, mjOBJ_JOINT, joints[j].c_str());
        if (id < 0 || (e.m->jnt_type[id] != mjJNT_HINGE && e.m->jnt_type[id] != mjJNT_SLIDE)) {
            why = "joint " + std::to_string(j) + " (" + joints[j] + ") is not a hinge or slide joint of MuJoCo's";
            return false;
        }
        on.insert(id);
        e.body[j] = e.m->jnt_bodyid[id];
        e.qadr[j] = e.m->jnt_qposadr[id];
        e.vadr[j] = e.m->jnt_dofadr[id];
    }
    for (int id = 0; id < e.m->njnt; id++) { /* off the chain: at their hold position */
        if (on.count(id)) continue;
        if (e.m->jnt_type[id] != mjJNT_HINGE && e.m->jnt_type[id] != mjJNT_SLIDE) {
            why = std::string("MuJoCo's joint '") + (mj_id2name(e.m, mjOBJ_JOINT, id) ?: "?") +
                  "' is not a hinge or slide joint";
            return false;
        }
        e.m->qpos0[e.m->jnt_qposadr[id]] =
            onk_kin_hold_position(e.m->jnt_range[2 * id], e.m->jnt_range[2 * id + 1], e.m->jnt_limited[id]);
    }
    mj_resetData(e.m, e.d);
    return true;
}

void set_state(Engine &e, const std::vector<double> &q, const std::vector<double> *qd)
{
    for (size_t j = 0; j < q.size(); j++) {
        e.d->qpos[e.qadr[j]] = q[j];
        e.d->qvel[e.vadr[j]] = qd ? (*qd)[j] : 0.0;
    }
    mj_forward(e.m, e.d);
}

} /* namespace */

int main(int argc, char **argv)
{
    if (argc != 5) return usage_error("usage: crosscheck ROBOT.urdf CONFIGS SEED TIP");
    const char *path = argv[1];
    char *end = nullptr;
    long configs = std::strtol(argv[2], &end, 10);
    if (*end || configs < 1) return usage_error(std::string("CONFIGS must be a positive integer, not '") + argv[2] + "'");
    unsigned long seed = std::strtoul(argv[3], &end, 10);
    if (*end || !argv[3][0]) return usage_error(std::string("SEED must be an integer, not '") + argv[3] + "'");
    const char *tip = argv[4];
    std::string robot = path;
    robot = robot.substr(robot.find_last_of('/') + 1);
    robot = robot.substr(0, robot.find('.'));

    /* urdfdom -> kin */
    std::vector<double> kin(ONK_KIN_CAPACITY);
    uint32_t len = 0;
    char names[4096], err[1000];
    if (onk_kin_from_urdf_tip(path, tip, kin.data(), (uint32_t)kin.size(), &len, names, sizeof names, nullptr, err,
                              sizeof err))
        return usage_error(err);
    int n = (int)kin[1];
    std::vector<std::string> joints;
    char *save = nullptr;
    for (char *name = strtok_r(names, "\n", &save); name; name = strtok_r(nullptr, "\n", &save)) joints.push_back(name);
    if ((int)joints.size() != n) return usage_error("the conversion gave " + std::to_string(n) + " joints and " +
                                                    std::to_string(joints.size()) + " names");

    /* MuJoCo: the file as loaded, and with its static bodies kept */
    std::string text, dir = path;
    dir = dir.find('/') == std::string::npos ? "./" : dir.substr(0, dir.find_last_of('/') + 1);
    if (FILE *f = std::fopen(path, "rb")) {
        char buf[4096];
        size_t k;
        while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, k);
        std::fclose(f);
    } else {
        return usage_error(std::string("cannot read ") + path);
    }
    Engine as_loaded, kept;
    std::string why;
    if (!load(as_loaded, text, dir, "onika_crosscheck_as_loaded.urdf", joints, why) ||
        !load(kept, keep_static_bodies(text), dir, "onika_crosscheck_kept.urdf", joints, why))
        return usage_error(std::string(path) + ": " + why);
    for (int i = 0; i < 3; i++) kin[2 + i] = kept.m->opt.gravity[i];

    /* The tip in the model as loaded: its body, or the body it is fused into and the fixed offset from it. */
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
    if (!model) return usage_error(std::string("urdfdom cannot parse ") + path);
    urdf::LinkConstSharedPtr link = model->getLink(tip);
    if (!link) return usage_error(std::string("the tip '") + tip + "' is not a link of " + path);
    urdf::Vector3 offset(0, 0, 0); /* the tip's origin in the frame of link */
    while (mj_name2id(as_loaded.m, mjOBJ_BODY, link->name.c_str()) < 0) {
        urdf::JointConstSharedPtr jt = link->parent_joint;
        if (!jt || jt->type != urdf::Joint::FIXED)
            return usage_error("link '" + link->name + "' is no body of MuJoCo's, nor fixed to one");
        const urdf::Pose &o = jt->parent_to_joint_origin_transform;
        urdf::Vector3 r = o.rotation * offset;
        offset = urdf::Vector3(o.position.x + r.x, o.position.y + r.y, o.position.z + r.z);
        link = model->getLink(jt->parent_link_name);
        if (!link) return usage_error("joint '" + jt->name + "' has no parent link");
    }
    const int tool_body = mj_name2id(as_loaded.m, mjOBJ_BODY, link->name.c_str());
    std::printf("tip %s body %s offset %.17g %.17g %.17g\n", tip, link->name.c_str(), offset.x, offset.y, offset.z);

    onk::SimbodyArm arm(kin.data());
    Stat gravity("gravity", 1e-3), bias("bias", 1e-3), mass("mass", 1e-6), bodies("bodies", 1e-3),
        tool("tool", 1e-3), jacobian("jacobian", 1e-3);
    Stat fused_mass("mass", 1e-6), fused_gravity("gravity", 1e-3);
    std::mt19937_64 rng(seed);
    const int nv = kept.m->nv, nvl = as_loaded.m->nv;
    std::vector<double> q(n), qd(n), zero(n, 0.0), tau(n), M(n * n), Mmj(nv * nv), Ml(nvl * nvl), J(3 * n),
        jacp(3 * nvl);
    Stat *all[] = {&gravity, &bias, &mass, &bodies, &tool, &jacobian, &fused_mass, &fused_gravity};
    const char *xyz[3] = {"x", "y", "z"};

    for (int k = 0; k < configs; k++) {
        for (int j = 0; j < n; j++) {
            const double *r = kin.data() + ONK_KIN_JOINT(j);
            bool continuous = r[ONK_KJ_UPPER] >= ONK_KIN_UNLIMITED; /* one turn, not +/-ONK_KIN_UNLIMITED */
            std::uniform_real_distribution<double> u(continuous ? -M_PI : r[ONK_KJ_LOWER],
                                                     continuous ? M_PI : r[ONK_KJ_UPPER]);
            std::uniform_real_distribution<double> v(-2.0, 2.0);
            q[j] = u(rng);
            qd[j] = v(rng);
        }
        /* Zero velocity: gravity, mass matrix (kept); positions (as loaded). */
        set_state(kept, q, nullptr);
        set_state(as_loaded, q, nullptr);
        arm.gravity(q.data(), tau.data());
        for (int j = 0; j < n; j++) {
            gravity.add(tau[j], kept.d->qfrc_bias[kept.vadr[j]], k, "joint " + joints[j]);
            fused_gravity.add(as_loaded.d->qfrc_bias[as_loaded.vadr[j]], kept.d->qfrc_bias[kept.vadr[j]], k, "");
        }
        arm.mass_matrix(q.data(), M.data());
        mj_fullM(kept.m, Mmj.data(), kept.d->qM);
        mj_fullM(as_loaded.m, Ml.data(), as_loaded.d->qM);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double b = Mmj[kept.vadr[i] * nv + kept.vadr[j]];
                mass.add(M[i * n + j], b, k, idx("M[%d][%d]", i, j));
                fused_mass.add(Ml[as_loaded.vadr[i] * nvl + as_loaded.vadr[j]], b, k, "");
            }
        for (int j = 0; j < n; j++) {
            double p[3];
            arm.origin(q.data(), j, p);
            for (int i = 0; i < 3; i++)
                bodies.add(p[i], as_loaded.d->xpos[3 * as_loaded.body[j] + i], k, joints[j] + " " + xyz[i]);
        }
        onk::Pose E;
        onk::forward_kinematics(kin.data(), q.data(), nullptr, &E, J.data());
        double point[3];
        const double *R = &as_loaded.d->xmat[9 * tool_body], *o = &as_loaded.d->xpos[3 * tool_body];
        const double off[3] = {offset.x, offset.y, offset.z};
        for (int i = 0; i < 3; i++) point[i] = o[i] + R[3 * i] * off[0] + R[3 * i + 1] * off[1] + R[3 * i + 2] * off[2];
        for (int i = 0; i < 3; i++) tool.add(E.p[i], point[i], k, xyz[i]);
        mj_jac(as_loaded.m, as_loaded.d, jacp.data(), nullptr, point, tool_body);
        for (int r = 0; r < 3; r++)
            for (int j = 0; j < n; j++)
                jacobian.add(J[r * n + j], jacp[r * nvl + as_loaded.vadr[j]], k,
                             std::string("d") + xyz[r] + "/d" + joints[j]);

        /* Nonzero velocity: Coriolis and centrifugal terms as well. */
        set_state(kept, q, &qd);
        arm.inverse_dynamics(q.data(), qd.data(), zero.data(), true, tau.data());
        for (int j = 0; j < n; j++) bias.add(tau[j], kept.d->qfrc_bias[kept.vadr[j]], k, "joint " + joints[j]);
        for (Stat *s : all)
            if (s->fresh) s->q_at = q, s->fresh = false;
    }

    int bad = 0;
    std::set<int> named;
    for (const Stat *s : {&gravity, &bias, &mass, &bodies, &tool, &jacobian}) {
        std::printf("crosscheck %s %s max_rel %.3g at config %d element %s onika %.17g mujoco %.17g floor %g\n",
                    robot.c_str(), s->name, s->max_rel, s->at, s->element.c_str(), s->a, s->b, s->floor);
        bad |= !(s->max_rel <= TOL);
        if (s->at >= 0) named.insert(s->at);
    }
    for (const Stat *s : {&fused_mass, &fused_gravity}) {
        std::printf("fusion %s max_rel %.3g at config %d\n", s->name, s->max_rel, s->at);
        if (s->at >= 0) named.insert(s->at);
    }
    for (int k : named) {
        for (const Stat *s : all)
            if (s->at == k) {
                std::printf("config %d", k);
                for (double v : s->q_at) std::printf(" %.17g", v);
                std::printf("\n");
                break;
            }
    }
    return bad ? 1 : 0;
}
