/*
 * onika_kin_urdf.cpp - the kinematic table `kin` (onika_kin.h) from a URDF
 * file, parsed by urdfdom; and the table's check.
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

} /* namespace */

extern "C" int onk_kin_from_urdf(const char *path, double *kin, uint32_t cap, uint32_t *len, char *names,
                                 size_t names_len, char *err, size_t err_len)
{
    urdf::ModelInterfaceSharedPtr model;
    try {
        model = urdf::parseURDFFile(path);
    } catch (const std::exception &e) {
        return fail(err, err_len, std::string("urdfdom: ") + e.what());
    }
    if (!model) return fail(err, err_len, std::string("urdfdom cannot parse '") + path + "'");

    std::string joined;
    urdf::LinkConstSharedPtr link = model->getRoot();
    onk::Pose T = onk::pose_identity(); /* current link in the last moving joint's frame (or world) */
    MassSum body;
    int n = 0;
    for (;;) {
        if (link->child_joints.size() > 1)
            return fail(err, err_len, "link '" + link->name + "' has several child joints: only serial chains");
        if (link->child_joints.empty()) break;
        const urdf::JointSharedPtr &jt = link->child_joints[0];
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
        joined += jt->name + "\n";
        n++;
        T = onk::pose_identity();
        if (child->inertial) body.add(*child->inertial, T);
        link = child;
    }
    if (n == 0) return fail(err, err_len, std::string("'") + path + "' has no moving joint");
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
