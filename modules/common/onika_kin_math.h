/*
 * onika_kin_math.h - small, allocation-free 3-D rigid-body helpers for the
 * modules that read the kinematic table `kin` (onika_kin.h), forward
 * kinematics with the position and angular Jacobians of the tool frame,
 * orientations (log and exponential maps, rotation distance, slerp) and the
 * smooth time law of the Cartesian trajectories.
 *
 * Header-only C++ (inline), no dependencies, so that it can be used in
 * Cycle routines (nothing here allocates) and by the cross-check programs.
 */
#ifndef ONIKA_KIN_MATH_H
#define ONIKA_KIN_MATH_H

#include <cmath>
#include <cstdint>

#include "onika_kin.h"

namespace onk {

struct Vec3 {
    double v[3];
    double operator[](int i) const { return v[i]; }
    double &operator[](int i) { return v[i]; }
};

/* Row-major 3x3 matrix. */
struct Mat3 {
    double m[3][3];
};

inline Vec3 vec3(double x, double y, double z) { Vec3 r = {{x, y, z}}; return r; }
inline Vec3 vec3(const double *p) { return vec3(p[0], p[1], p[2]); }
inline Vec3 add(const Vec3 &a, const Vec3 &b) { return vec3(a[0] + b[0], a[1] + b[1], a[2] + b[2]); }
inline Vec3 sub(const Vec3 &a, const Vec3 &b) { return vec3(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }
inline Vec3 scale(const Vec3 &a, double s) { return vec3(a[0] * s, a[1] * s, a[2] * s); }
inline double dot(const Vec3 &a, const Vec3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3 &a, const Vec3 &b)
{
    return vec3(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

inline Mat3 identity()
{
    Mat3 r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    return r;
}
inline Mat3 mul(const Mat3 &a, const Mat3 &b)
{
    Mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}
inline Mat3 transpose(const Mat3 &a)
{
    Mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = a.m[j][i];
    return r;
}
inline Vec3 mul(const Mat3 &a, const Vec3 &v)
{
    return vec3(a.m[0][0] * v[0] + a.m[0][1] * v[1] + a.m[0][2] * v[2],
                a.m[1][0] * v[0] + a.m[1][1] * v[1] + a.m[1][2] * v[2],
                a.m[2][0] * v[0] + a.m[2][1] * v[1] + a.m[2][2] * v[2]);
}

/* URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll). */
inline Mat3 rpy_to_mat(double r, double p, double y)
{
    double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p);
    double cy = std::cos(y), sy = std::sin(y);
    Mat3 R = {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
               {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
               {-sp, cp * sr, cp * cr}}};
    return R;
}

/* The inverse of rpy_to_mat.  pitch comes from atan2 (well conditioned
 * also near +-pi/2, unlike asin); at gimbal lock (cos(pitch) ~ 0) only
 * yaw - roll (or yaw + roll) is defined: roll is set to 0. */
inline void mat_to_rpy(const Mat3 &R, double rpy[3])
{
    double c = std::sqrt(R.m[0][0] * R.m[0][0] + R.m[1][0] * R.m[1][0]);
    rpy[1] = std::atan2(-R.m[2][0], c);
    if (c > 1e-12) {
        rpy[0] = std::atan2(R.m[2][1], R.m[2][2]);
        rpy[2] = std::atan2(R.m[1][0], R.m[0][0]);
    } else {
        rpy[0] = 0.0;
        rpy[2] = std::atan2(-R.m[0][1], R.m[1][1]);
    }
}

/* Rotation by angle a about the unit axis u (Rodrigues). */
inline Mat3 axis_angle(const Vec3 &u, double a)
{
    double c = std::cos(a), s = std::sin(a), t = 1.0 - c;
    Mat3 R = {{{t * u[0] * u[0] + c, t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1]},
               {t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c, t * u[1] * u[2] - s * u[0]},
               {t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c}}};
    return R;
}

/* A rigid transform: x_parent = R x_child + p. */
struct Pose {
    Mat3 R;
    Vec3 p;
};
inline Pose pose_identity() { Pose t = {identity(), vec3(0, 0, 0)}; return t; }
inline Pose compose(const Pose &a, const Pose &b) /* a * b */
{
    Pose t = {mul(a.R, b.R), add(mul(a.R, b.p), a.p)};
    return t;
}
/* Pose from xyz and rpy stored at kin[off..off+5]. */
inline Pose pose_from_kin(const double *k)
{
    Pose t = {rpy_to_mat(k[3], k[4], k[5]), vec3(k[0], k[1], k[2])};
    return t;
}

/* Forward kinematics of the chain in `kin` (n joints, n <= ONK_KIN_MAX_JOINTS)
 * at joint positions q.  Outputs (each may be NULL):
 *   frames[j]  pose of joint frame J_j in the world (j < n)
 *   tool       pose of the tool frame in the world
 *   J          3 x n position Jacobian of the tool point, row-major
 *              (J[r * n + j] = d tool.p[r] / d q[j])
 *   Jw         3 x n angular Jacobian of the tool frame, row-major: the
 *              tool's angular velocity in the world frame is Jw qd (a
 *              revolute joint's column is its axis in the world, a
 *              prismatic joint's is zero)
 * No allocation. */
inline void forward_kinematics(const double *kin, const double *q, Pose *frames, Pose *tool, double *J, double *Jw)
{
    int n = (int)kin[1];
    Pose T = pose_identity();
    Vec3 axis_w[ONK_KIN_MAX_JOINTS], org_w[ONK_KIN_MAX_JOINTS];
    for (int j = 0; j < n; j++) {
        const double *r = kin + ONK_KIN_JOINT(j);
        T = compose(T, pose_from_kin(r + ONK_KJ_XYZ));
        Vec3 u = vec3(r + ONK_KJ_AXIS);
        axis_w[j] = mul(T.R, u);
        org_w[j] = T.p;
        if ((int)r[ONK_KJ_TYPE] == ONK_KIN_PRISMATIC) {
            T.p = add(T.p, scale(axis_w[j], q[j]));
        } else {
            T.R = mul(T.R, axis_angle(u, q[j]));
        }
        if (frames) frames[j] = T;
    }
    Pose E = compose(T, pose_from_kin(kin + ONK_KIN_TOOL(n)));
    if (tool) *tool = E;
    for (int j = 0; j < n && (J || Jw); j++) {
        bool prismatic = (int)kin[ONK_KIN_JOINT(j) + ONK_KJ_TYPE] == ONK_KIN_PRISMATIC;
        Vec3 col = prismatic ? axis_w[j] : cross(axis_w[j], sub(E.p, org_w[j]));
        Vec3 w = prismatic ? vec3(0, 0, 0) : axis_w[j];
        for (int i = 0; i < 3; i++) {
            if (J) J[i * n + j] = col[i];
            if (Jw) Jw[i * n + j] = w[i];
        }
    }
}

/* The same without the angular Jacobian. */
inline void forward_kinematics(const double *kin, const double *q, Pose *frames, Pose *tool, double *J)
{
    forward_kinematics(kin, q, frames, tool, J, nullptr);
}

/* ---- Orientations (the pose modules: fk's R_ee, pose_traj, pose_ik,
 * pose_error).  A rotation on a port is 9 doubles, row-major. ---- */

inline Mat3 mat3(const double *m9)
{
    Mat3 R;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R.m[i][j] = m9[3 * i + j];
    return R;
}
inline void store(const Mat3 &R, double *m9)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) m9[3 * i + j] = R.m[i][j];
}
inline double norm(const Vec3 &a) { return std::sqrt(dot(a, a)); }

/* The rotation vector of R (the log map): axis * angle, angle in [0, pi],
 * so that axis_angle(axis, angle) = R.  The angle comes from atan2 of the
 * skew and the symmetric parts (accurate near 0 and near pi); near pi,
 * where the skew part vanishes, the axis comes from the symmetric part
 * (sign from the skew part). */
inline Vec3 rot_log(const Mat3 &R)
{
    Vec3 v = vec3(R.m[2][1] - R.m[1][2], R.m[0][2] - R.m[2][0], R.m[1][0] - R.m[0][1]); /* 2 sin(a) u */
    double s = 0.5 * norm(v), c = 0.5 * (R.m[0][0] + R.m[1][1] + R.m[2][2] - 1.0);
    double a = std::atan2(s, c);
    if (s < 1e-12 && c > 0) return scale(v, 0.5);        /* a ~ 0: first order, sin a ~ a */
    if (s > 1e-3 || c > 0) return scale(v, a / (2.0 * s));
    /* near pi: (R + R^T) / 2 = c I + (1 - c) u u^T */
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (R.m[i][i] > R.m[k][k]) k = i;
    Vec3 u;
    for (int i = 0; i < 3; i++) u[i] = 0.5 * (R.m[i][k] + R.m[k][i]) - (i == k ? c : 0.0);
    u = scale(u, 1.0 / norm(u));
    if (dot(u, v) < 0) u = scale(u, -1.0);
    return scale(u, a);
}

/* Rotation by the rotation vector w (the exponential map). */
inline Mat3 rot_exp(const Vec3 &w)
{
    double a = norm(w);
    if (a < 1e-300) return identity();
    return axis_angle(scale(w, 1.0 / a), a);
}

/* The angle (rad, in [0, pi]) of the rotation that takes frame B to frame
 * A: |rot_log(A B^T)|. */
inline double rot_distance(const Mat3 &A, const Mat3 &B) { return norm(rot_log(mul(A, transpose(B)))); }

/* The orientation error of frame R against the reference R_ref, as the
 * rotation vector (world frame, rad) that turns R into R_ref:
 * rot_log(R_ref R^T).  Its norm is rot_distance(R_ref, R). */
inline Vec3 rot_error(const Mat3 &R_ref, const Mat3 &R) { return rot_log(mul(R_ref, transpose(R))); }

/* Geodesic interpolation (slerp) from A (t = 0) to B (t = 1) about the
 * world-fixed axis of B A^T: rot_exp(t rot_log(B A^T)) A. */
inline Mat3 slerp(const Mat3 &A, const Mat3 &B, double t) { return mul(rot_exp(scale(rot_log(mul(B, transpose(A))), t)), A); }

/* ---- The smooth time law of the Cartesian trajectories (cart_traj,
 * pose_traj): b(s) = 10 s^3 - 15 s^4 + 6 s^5, s clamped into [0, 1]
 * (zero velocity and acceleration at both ends); *db gets db/ds. ---- */
inline double smooth_step(double s, double *db)
{
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    double s2 = s * s;
    if (db) *db = s2 * (30.0 + s * (-60.0 + 30.0 * s));
    return s2 * s * (10.0 + s * (-15.0 + 6.0 * s));
}

} /* namespace onk */

#endif /* ONIKA_KIN_MATH_H */
