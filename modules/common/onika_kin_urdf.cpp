/*
 * onika_kin_urdf.cpp - the kinematic table `kin` (onika_kin.h) from a URDF
 * file, parsed by urdfdom; and the table's check.
 *
 * The chain: the links from the root to the tip link (`tip`, robot_mujoco's
 * modifier tip), or, without a tip, the only chain: from the root, at a link
 * with several child joints, the one child whose subtree holds moving
 * joints (several such children: refused, a tip is needed); past the last
 * moving joint, fixed joints are followed while a link has one child joint.
 * Everything off the chain (fixed branches: sensor frames, a camera, a
 * gripper; and moving joints off the chain, such as a hand's fingers, which
 * robot_mujoco holds at their hold position, onk_kin_hold_position) is a
 * rigid part of the chain's link it hangs from, and its masses are merged
 * into that body as below.
 *
 * The chain is walked from the root link.  Fixed joints before a moving
 * joint are composed into that joint's origin; links attached by fixed
 * joints to a moving body are merged into its mass properties (masses
 * added, centres of mass averaged, inertias combined with the parallel-axis
 * theorem, all in the moving joint's frame); links fixed to the world
 * (before the first moving joint) carry no dynamics and are dropped; the
 * fixed joints after the last moving joint give the tool frame.
 *
 * What it refuses, onika check refuses too, at the file's line and column
 * (compiler/onika/robot_model.py, E150-E159): keep the two in step.
 */
#include "onika_kin.h"
#include "onika_kin_math.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <urdf_parser/urdf_parser.h>

namespace {

/* A urdfdom pose as an onk::Pose. */
onk::Pose to_pose(const urdf::Pose &p)
{
    double x = p.rotation.x, y = p.rotation.y, z = p.rotation.z, w = p.rotation.w;
    double s = 1.0 / std::sqrt(x * x + y * y + z * z + w * w); /* urdfdom normalizes; be safe */
    x *= s, y *= s, z *= s, w *= s;
    onk::Pose t;
    t.R = {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
    t.p = onk::vec3(p.position.x, p.position.y, p.position.z);
    return t;
}

/* Mass properties being merged, about the joint frame's origin. */
struct MassSum {
    double m = 0;
    onk::Vec3 mc = onk::vec3(0, 0, 0); /* sum of m * com              */
    onk::Mat3 Io = {{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}}; /* inertia about the origin */

    /* Add the link inertial `in`, whose link frame is at pose T in the joint frame. */
    void add(const urdf::Inertial &in, const onk::Pose &T)
    {
        onk::Pose Ti = onk::compose(T, to_pose(in.origin));
        onk::Mat3 Ic = {{{in.ixx, in.ixy, in.ixz}, {in.ixy, in.iyy, in.iyz}, {in.ixz, in.iyz, in.izz}}};
        onk::Mat3 Iw = onk::mul(onk::mul(Ti.R, Ic), onk::transpose(Ti.R)); /* about the com, joint axes */
        const onk::Vec3 &c = Ti.p;
        double cc = onk::dot(c, c);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                Io.m[i][j] += Iw.m[i][j] + in.mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
        m += in.mass;
        mc = onk::add(mc, onk::scale(c, in.mass));
    }

    /* Write mass, com and inertia about the com at rec[ONK_KJ_MASS...]. */
    void write(double *rec) const
    {
        onk::Vec3 c = m > 0 ? onk::scale(mc, 1.0 / m) : onk::vec3(0, 0, 0);
        double cc = onk::dot(c, c);
        double I[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) I[i][j] = Io.m[i][j] - m * ((i == j ? cc : 0.0) - c[i] * c[j]);
        rec[ONK_KJ_MASS] = m;
        for (int i = 0; i < 3; i++) rec[ONK_KJ_COM + i] = c[i];
        const double tensor[6] = {I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]};
        for (int i = 0; i < 6; i++) rec[ONK_KJ_INERTIA + i] = tensor[i];
    }
};

void put_pose(double *dst, const onk::Pose &T)
{
    for (int i = 0; i < 3; i++) dst[i] = T.p[i];
    onk::mat_to_rpy(T.R, dst + 3);
}

int fail(char *err, size_t len, const std::string &msg)
{
    std::snprintf(err, len, "%s", msg.c_str());
    return -1;
}

bool moving(const urdf::Joint &jt) { return jt.type != urdf::Joint::FIXED; }

/* Does the subtree below joint jt (its child link and beyond) hold a moving joint, jt included? */
bool moving_below(const urdf::ModelInterface &model, const urdf::Joint &jt)
{
    if (moving(jt)) return true;
    urdf::LinkConstSharedPtr child = model.getLink(jt.child_link_name);
    if (!child) return false;
    for (const urdf::JointSharedPtr &k : child->child_joints)
        if (moving_below(model, *k)) return true;
    return false;
}

/* The pose of joint jt's child link in its parent link's frame, the joint at position q. */
onk::Pose joint_pose(const urdf::Joint &jt, double q)
{
    onk::Pose T = to_pose(jt.parent_to_joint_origin_transform);
    if (!moving(jt) || q == 0.0) return T;
    onk::Vec3 a = onk::vec3(jt.axis.x, jt.axis.y, jt.axis.z);
    double an = std::sqrt(onk::dot(a, a));
    if (!(an > 0)) return T;
    a = onk::scale(a, 1.0 / an);
    onk::Pose M = onk::pose_identity();
    if (jt.type == urdf::Joint::PRISMATIC) M.p = onk::scale(a, q);
    else M.R = onk::axis_angle(a, q);
    return onk::compose(T, M);
}

/* Merge the masses of the subtree below joint jt, whose parent link is at pose T, into body. */
void merge_branch(const urdf::ModelInterface &model, const urdf::Joint &jt, const onk::Pose &T, MassSum &body,
                  int *held)
{
    urdf::LinkConstSharedPtr child = model.getLink(jt.child_link_name);
    if (!child) return;
    double q = 0.0;
    if (moving(jt)) {
        ++*held;
        bool limited = jt.type != urdf::Joint::CONTINUOUS && jt.limits;
        q = onk_kin_hold_position(limited ? jt.limits->lower : 0.0, limited ? jt.limits->upper : 0.0, limited);
    }
    onk::Pose Tc = onk::compose(T, joint_pose(jt, q));
    if (child->inertial) body.add(*child->inertial, Tc);
    for (const urdf::JointSharedPtr &k : child->child_joints) merge_branch(model, *k, Tc, body, held);
}

} /* namespace */

extern "C" int onk_kin_from_urdf(const char *path, double *kin, uint32_t cap, uint32_t *len, char *names,
                                 size_t names_len, char *err, size_t err_len)
{
    return onk_kin_from_urdf_tip(path, NULL, kin, cap, len, names, names_len, NULL, err, err_len);
}

extern "C" int onk_kin_from_urdf_tip(const char *path, const char *tip, double *kin, uint32_t cap, uint32_t *len,
                                     char *names, size_t names_len, int *held, char *err, size_t err_len)
{
    urdf::ModelInterfaceSharedPtr model;
    try {
        model = urdf::parseURDFFile(path);
    } catch (const std::exception &e) {
        return fail(err, err_len, std::string("urdfdom: ") + e.what());
    }
    if (!model) return fail(err, err_len, std::string("urdfdom cannot parse '") + path + "'");

    /* The chain's joints, root to tip. */
    std::vector<urdf::JointSharedPtr> chain;
    if (tip && tip[0]) {
        urdf::LinkConstSharedPtr end = model->getLink(tip);
        if (!end) {
            std::string all;
            for (const auto &kv : model->links_) all += (all.empty() ? "" : ", ") + kv.first;
            return fail(err, err_len, std::string("tip '") + tip + "' (modifier tip) is not a link of '" + path +
                                          "' (its links: " + all + ")");
        }
        for (urdf::LinkConstSharedPtr l = end; l->parent_joint; l = model->getLink(l->parent_joint->parent_link_name))
            chain.insert(chain.begin(), l->parent_joint);
    } else {
        urdf::LinkConstSharedPtr l = model->getRoot();
        for (;;) {
            std::vector<urdf::JointSharedPtr> with_moving;
            for (const urdf::JointSharedPtr &k : l->child_joints)
                if (moving_below(*model, *k)) with_moving.push_back(k);
            if (with_moving.size() > 1)
                return fail(err, err_len, "link '" + l->name + "' has several child joints with moving joints below "
                                              "them ('" + with_moving[0]->name + "', '" + with_moving[1]->name +
                                              "'): name the chain's end link with the modifier tip");
            urdf::JointSharedPtr next;
            if (with_moving.size() == 1) next = with_moving[0];
            else if (l->child_joints.size() == 1) next = l->child_joints[0];
            if (!next) break;
            chain.push_back(next);
            l = model->getLink(next->child_link_name);
            if (!l) return fail(err, err_len, "joint '" + next->name + "' has no child link");
        }
    }

    std::string joined;
    urdf::LinkConstSharedPtr link = model->getRoot();
    onk::Pose T = onk::pose_identity(); /* current link in the last moving joint's frame (or world) */
    MassSum body;
    int n = 0, off = 0;
    for (size_t c = 0;; c++) {
        /* the branches off the chain at this link: rigid parts of it (dropped before the first moving joint) */
        MassSum world;
        for (const urdf::JointSharedPtr &k : link->child_joints)
            if (c >= chain.size() || k != chain[c]) merge_branch(*model, *k, T, n > 0 ? body : world, &off);
        if (c >= chain.size()) break;
        const urdf::JointSharedPtr &jt = chain[c];
        urdf::LinkConstSharedPtr child = model->getLink(jt->child_link_name);
        if (!child) return fail(err, err_len, "joint '" + jt->name + "' has no child link");
        T = onk::compose(T, to_pose(jt->parent_to_joint_origin_transform));

        if (jt->type == urdf::Joint::FIXED) {
            if (n > 0 && child->inertial) body.add(*child->inertial, T); /* merged into the moving body */
            link = child;
            continue;
        }
        if (jt->type != urdf::Joint::REVOLUTE && jt->type != urdf::Joint::CONTINUOUS &&
            jt->type != urdf::Joint::PRISMATIC)
            return fail(err, err_len, "joint '" + jt->name + "' is floating or planar: not supported");
        if ((uint32_t)ONK_KIN_SIZE(n + 1) > cap)
            return fail(err, err_len, "too many joints for kin's capacity of " + std::to_string(cap));

        /* Close the previous moving body, open this joint's record. */
        if (n > 0) body.write(kin + ONK_KIN_JOINT(n - 1));
        body = MassSum();
        double *r = kin + ONK_KIN_JOINT(n);
        put_pose(r + ONK_KJ_XYZ, T);
        onk::Vec3 a = onk::vec3(jt->axis.x, jt->axis.y, jt->axis.z);
        double an = std::sqrt(onk::dot(a, a));
        if (!(an > 0)) return fail(err, err_len, "joint '" + jt->name + "' has a zero axis");
        for (int i = 0; i < 3; i++) r[ONK_KJ_AXIS + i] = a[i] / an;
        r[ONK_KJ_TYPE] = jt->type == urdf::Joint::PRISMATIC ? ONK_KIN_PRISMATIC : ONK_KIN_REVOLUTE;
        bool limited = jt->type != urdf::Joint::CONTINUOUS && jt->limits;
        if (limited && !(jt->limits->lower < jt->limits->upper)) /* MuJoCo reads an empty range as none */
            return fail(err, err_len, "joint '" + jt->name + "' has its lower limit not below its upper limit");
        if (!child->inertial || !(child->inertial->mass > 0)) /* onika check says so too (E157) */
            return fail(err, err_len, "link '" + child->name + "', moved by joint '" + jt->name +
                                          "', has no mass (no <inertial>, or a mass that is not positive)");
        r[ONK_KJ_LOWER] = limited ? jt->limits->lower : -ONK_KIN_UNLIMITED;
        r[ONK_KJ_UPPER] = limited ? jt->limits->upper : ONK_KIN_UNLIMITED;
        r[ONK_KJ_EFFORT] = jt->limits ? jt->limits->effort : 0.0;
        r[ONK_KJ_VELOCITY] = jt->limits ? jt->limits->velocity : 0.0;
        r[ONK_KJ_DAMPING] = jt->dynamics ? jt->dynamics->damping : 0.0;
        r[ONK_KJ_FRICTION] = jt->dynamics ? jt->dynamics->friction : 0.0;
        joined += jt->name + "\n";
        n++;
        T = onk::pose_identity();
        if (child->inertial) body.add(*child->inertial, T);
        link = child;
    }
    if (n == 0) return fail(err, err_len, std::string("'") + path + "' has no moving joint" +
                                              (tip && tip[0] ? std::string(" between its root and the tip '") + tip + "'" : ""));
    if (held) *held = off;
    body.write(kin + ONK_KIN_JOINT(n - 1));
    put_pose(kin + ONK_KIN_TOOL(n), T);
    kin[0] = ONK_KIN_VERSION;
    kin[1] = n;
    kin[2] = 0.0, kin[3] = 0.0, kin[4] = -9.81;
    *len = (uint32_t)ONK_KIN_SIZE(n);
    if (names) {
        if (joined.size() + 1 > names_len) return fail(err, err_len, "joint names too long");
        std::memcpy(names, joined.c_str(), joined.size() + 1);
    }
    return 0;
}
