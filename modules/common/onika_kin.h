/*
 * onika_kin.h - the flat table of a serial robot's kinematic and dynamic
 * parameters, as the robot interface supplies it (state variables NKIN and
 * kin[NKIN], out-consts of modules/robot_mujoco), and the C++ helpers that
 * every model-based module builds on.
 *
 * One description: the numbers come from the robot's URDF, parsed by
 * urdfdom (onk_kin_from_urdf, onika_kin_urdf.cpp).  No module holds a copy
 * of a robot's numbers; each builds what it needs from `kin` at Init.
 *
 * Frames.  The world frame is the URDF root link's frame.  Joint j has a
 * frame J_j, fixed in the body it moves, that coincides with the URDF
 * joint frame (= the child link frame) at q_j = 0.  "parent frame" of joint
 * 0 is the world frame, of joint j > 0 the frame J_{j-1}.
 *
 * Layout (all doubles, n = number of moving joints = NDOF):
 *
 *   kin[0]          ONK_KIN_VERSION
 *   kin[1]          n (revolute, continuous and prismatic joints, root to tip)
 *   kin[2..4]       gravity (m/s^2) in the world frame: written by the robot
 *                   interface from its simulator (urdfdom alone: 0 0 -9.81)
 *   joint j (0 <= j < n) at ONK_KIN_JOINT(j) = ONK_KIN_HEAD + ONK_KIN_JREC*j:
 *     +0..2   ONK_KJ_XYZ    origin of J_j in the parent frame (m)
 *     +3..5   ONK_KJ_RPY    orientation of J_j in the parent frame: URDF
 *                           roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll)
 *                           Fixed joints between two moving joints (or
 *                           before the first) are folded into this origin.
 *     +6..8   ONK_KJ_AXIS   unit joint axis in J_j
 *     +9      ONK_KJ_TYPE   ONK_KIN_REVOLUTE (also URDF continuous) or
 *                           ONK_KIN_PRISMATIC
 *     +10,11  ONK_KJ_LOWER, ONK_KJ_UPPER   position limits (rad or m);
 *                           continuous: -/+ONK_KIN_UNLIMITED
 *     +12     ONK_KJ_EFFORT  effort limit (N*m or N); 0: none given
 *     +13     ONK_KJ_VELOCITY velocity limit (rad/s or m/s); 0: none given
 *     +14     ONK_KJ_DAMPING viscous damping (N*m*s/rad or N*s/m)
 *     +15     ONK_KJ_MASS   mass of the body the joint moves: its child link
 *                           plus every link attached to it by fixed joints (kg)
 *     +16..18 ONK_KJ_COM    centre of mass of that body in J_j (m)
 *     +19..24 ONK_KJ_INERTIA inertia about that centre of mass, axes of J_j:
 *                           ixx iyy izz ixy ixz iyz (kg*m^2; the tensor's
 *                           entries, as in URDF); merged links are combined
 *                           with the parallel-axis theorem
 *     +25     ONK_KJ_FRICTION dry (Coulomb) friction: the URDF's
 *                           <dynamics friction>, which MuJoCo reads as the
 *                           joint's frictionloss (N*m or N)
 *   tool at ONK_KIN_TOOL(n) = ONK_KIN_HEAD + ONK_KIN_JREC*n:
 *     +0..2, +3..5  xyz, rpy of the chain's last link (the tool frame) in
 *                   J_{n-1}, through the fixed joints after the last joint
 *   total ONK_KIN_SIZE(n) = ONK_KIN_HEAD + ONK_KIN_JREC*n + ONK_KIN_TOOLREC
 *
 * The table holds one serial chain, root to tip: a URDF tree is cut to the
 * chain from its root to a tip link (onk_kin_from_urdf_tip), the rest of
 * the tree merged into the chain's bodies.  Floating and planar joints are
 * refused.  A model from which no table can
 * be made (an MJCF file given to robot_mujoco) gets a table with n = 0,
 * which model-based modules refuse at Init.
 */
#ifndef ONIKA_KIN_H
#define ONIKA_KIN_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define ONK_KIN_VERSION 2   /* 2: ONK_KJ_FRICTION added */
#define ONK_KIN_HEAD 5
#define ONK_KIN_JREC 26
#define ONK_KIN_TOOLREC 6
#define ONK_KIN_JOINT(j) (ONK_KIN_HEAD + ONK_KIN_JREC * (j))
#define ONK_KIN_TOOL(n) (ONK_KIN_HEAD + ONK_KIN_JREC * (n))
#define ONK_KIN_SIZE(n) (ONK_KIN_HEAD + ONK_KIN_JREC * (n) + ONK_KIN_TOOLREC)
#define ONK_KIN_CAPACITY 1024                       /* capacity of kin (descriptors) */
#define ONK_KIN_MAX_JOINTS ((ONK_KIN_CAPACITY - ONK_KIN_HEAD - ONK_KIN_TOOLREC) / ONK_KIN_JREC) /* 38 */

/* Offsets within a joint record. */
#define ONK_KJ_XYZ 0
#define ONK_KJ_RPY 3
#define ONK_KJ_AXIS 6
#define ONK_KJ_TYPE 9
#define ONK_KJ_LOWER 10
#define ONK_KJ_UPPER 11
#define ONK_KJ_EFFORT 12
#define ONK_KJ_VELOCITY 13
#define ONK_KJ_DAMPING 14
#define ONK_KJ_MASS 15
#define ONK_KJ_COM 16
#define ONK_KJ_INERTIA 19
#define ONK_KJ_FRICTION 25

#define ONK_KIN_REVOLUTE 0
#define ONK_KIN_PRISMATIC 1
#define ONK_KIN_UNLIMITED 1e3   /* |limit| reported for a continuous joint */

#ifdef __cplusplus
extern "C" {
#endif

/* Parse the URDF file `path` with urdfdom into kin[0 .. ONK_KIN_SIZE(n)),
 * at most `cap` elements; *len gets the size used.  The joint names, root
 * to tip, are written to names (each followed by '\n', NUL-terminated, at
 * most names_len bytes; names may be NULL).  Returns 0, or -1 with a
 * one-line message in err.  Allocates: call it at Init only. */
int onk_kin_from_urdf(const char *path, double *kin, uint32_t cap, uint32_t *len,
                      char *names, size_t names_len, char *err, size_t err_len);

/* The same for the chain from the root link to the link named tip (NULL or
 * "": the only chain, see onika_kin_urdf.cpp).  Everything off the chain is
 * a rigid part of the chain link it hangs from, its moving joints at their
 * hold position (onk_kin_hold_position); *held (may be NULL) gets the
 * number of those moving joints off the chain. */
int onk_kin_from_urdf_tip(const char *path, const char *tip, double *kin, uint32_t cap, uint32_t *len,
                          char *names, size_t names_len, int *held, char *err, size_t err_len);

/* Where a moving joint off the chain is held (robot_mujoco holds it there;
 * its masses are merged there): 0, the URDF's zero, clamped into its range
 * [lower, upper] when limited. */
static inline double onk_kin_hold_position(double lower, double upper, int limited)
{
    if (!limited) return 0.0;
    return 0.0 < lower ? lower : 0.0 > upper ? upper : 0.0;
}

#ifdef __cplusplus
}
#endif

/* Check a table received on a port of `len` elements: version, size, and
 * n == ndof (ndof < 0: any n >= 1).  Returns n, or -1 with a message. */
static inline int onk_kin_check(const double *kin, uint32_t len, int ndof, char *err, size_t err_len)
{
    if (len < ONK_KIN_HEAD || kin[0] != ONK_KIN_VERSION) {
        snprintf(err, err_len, "kin is not a version %d kinematic table", ONK_KIN_VERSION);
        return -1;
    }
    int n = (int)kin[1];
    if (n < 1) {
        snprintf(err, err_len, "the robot interface supplies no kinematic parameters (it needs a URDF model)");
        return -1;
    }
    if (n > ONK_KIN_MAX_JOINTS || len != (uint32_t)ONK_KIN_SIZE(n)) {
        snprintf(err, err_len, "kin has %u elements, %d joints need %d", len, n, ONK_KIN_SIZE(n));
        return -1;
    }
    if (ndof >= 0 && n != ndof) {
        snprintf(err, err_len, "kin describes %d joints, NDOF is %d", n, ndof);
        return -1;
    }
    return n;
}
#endif /* ONIKA_KIN_H */
