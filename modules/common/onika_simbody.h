/*
 * onika_simbody.h - include Simbody's headers with the warnings they raise
 * under -Wall -Wextra -Werror silenced (unused parameters, ignored
 * qualifiers and -Wextra notes inside Simbody 3.7's own headers), and the
 * multibody model of a chain described by `kin` (onika_kin.h).  Header
 * only (inline), so that several modules of one program can include it
 * without clashing symbols.
 *
 * Never `using namespace SimTK` in a file that also includes Eigen: SimTK's
 * generic comparison operators break Eigen's templates.  Names are
 * qualified here and in every user.
 */
#ifndef ONIKA_SIMBODY_H
#define ONIKA_SIMBODY_H

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wignored-qualifiers"
#pragma GCC diagnostic ignored "-Wextra"
#include <Simbody.h>
#pragma GCC diagnostic pop

#include <stdexcept>
#include <vector>

#include "onika_kin.h"
#include "onika_kin_math.h"

namespace onk {

/* A Simbody MultibodySystem built once (at Init) from a `kin` table: one
 * Pin (revolute) or Slider (prismatic) mobilizer per joint, each body with
 * the joint record's mass properties, and uniform gravity kin[2..4].  Body
 * j's frame is the joint frame J_j of onika_kin.h, so generalized
 * coordinate j is q[j].  All vectors are allocated by the constructor; the
 * computations below reuse them (Simbody's realize() reuses its cache), so
 * they can run in a Cycle. */
class SimbodyArm {
public:
    /* Throws std::runtime_error if the table is unusable. */
    explicit SimbodyArm(const double *kin);

    int ndof() const { return n_; }

    /* tau = g(q): the joint forces that hold the arm still at q against
     * gravity (MuJoCo's qfrc_bias at zero velocity). */
    void gravity(const double *q, double *tau);

    /* tau = M(q) qdd + C(q, qd) qd (+ g(q) if with_gravity): inverse
     * dynamics, from Simbody's residual-force operator. */
    void inverse_dynamics(const double *q, const double *qd, const double *qdd, bool with_gravity, double *tau);

    /* M(q), n x n row-major (for the cross-checks). */
    void mass_matrix(const double *q, double *M);

    /* World position of body j's origin (joint frame J_j) at q. */
    void origin(const double *q, int j, double p[3]);

private:
    void set_state(const double *q, const double *qd);

    int n_;
    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    std::vector<SimTK::MobilizedBody> bodies_;
    SimTK::State state_;
    SimTK::Vector udot_, residual_, no_mobility_forces_;
    SimTK::Vector_<SimTK::SpatialVec> no_body_forces_;
    SimTK::Matrix M_;
};

/* ---- implementation (inline: several modules of one program use it) ---- */

inline SimTK::Rotation to_rotation(const Mat3 &R)
{
    SimTK::Mat33 m;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) m(i, j) = R.m[i][j];
    return SimTK::Rotation(m, true); /* already orthonormal */
}

inline SimbodyArm::SimbodyArm(const double *kin) : n_((int)kin[1]), system_(), matter_(system_), forces_(system_)
{
    if (n_ < 1 || n_ > ONK_KIN_MAX_JOINTS) throw std::runtime_error("kin has no usable joint count");
    SimTK::Force::UniformGravity(forces_, matter_, SimTK::Vec3(kin[2], kin[3], kin[4]));

    SimTK::MobilizedBody parent = matter_.Ground();
    for (int j = 0; j < n_; j++) {
        const double *r = kin + ONK_KIN_JOINT(j);
        const double *I = r + ONK_KJ_INERTIA;
        SimTK::Vec3 com(r[ONK_KJ_COM], r[ONK_KJ_COM + 1], r[ONK_KJ_COM + 2]);
        /* Inertia about the com (tensor entries), shifted to the body origin. */
        SimTK::Inertia Ic(SimTK::Vec3(I[0], I[1], I[2]), SimTK::Vec3(I[3], I[4], I[5]));
        SimTK::Inertia Io = Ic.shiftFromMassCenter(com, r[ONK_KJ_MASS]);
        SimTK::Body::Rigid body(SimTK::MassProperties(r[ONK_KJ_MASS], com, Io));

        /* Pin turns about the mobilizer frames' z, Slider moves along x:
         * turn those axes onto the joint axis, in F (parent side) and M
         * (body side) alike, so that the body frame is J_j. */
        bool prismatic = (int)r[ONK_KJ_TYPE] == ONK_KIN_PRISMATIC;
        SimTK::UnitVec3 axis(SimTK::Vec3(r[ONK_KJ_AXIS], r[ONK_KJ_AXIS + 1], r[ONK_KJ_AXIS + 2]));
        SimTK::Rotation Ra(axis, SimTK::CoordinateAxis(prismatic ? 0 : 2));
        Pose origin = pose_from_kin(r + ONK_KJ_XYZ);
        SimTK::Transform X_PF(to_rotation(origin.R) * Ra, SimTK::Vec3(origin.p[0], origin.p[1], origin.p[2]));
        SimTK::Transform X_BM(Ra, SimTK::Vec3(0));
        if (prismatic)
            parent = SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM);
        else
            parent = SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM);
        bodies_.push_back(parent);
    }
    state_ = system_.realizeTopology();
    system_.realizeModel(state_);
    if (state_.getNQ() != n_ || state_.getNU() != n_) throw std::runtime_error("unexpected Simbody coordinate count");
    udot_.resize(n_);
    residual_.resize(n_);
    M_.resize(n_, n_);
    no_mobility_forces_.resize(n_);
    no_mobility_forces_ = 0;
    no_body_forces_.resize(matter_.getNumBodies());
    no_body_forces_ = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
}

inline void SimbodyArm::set_state(const double *q, const double *qd)
{
    for (int j = 0; j < n_; j++) {
        bodies_[j].setOneQ(state_, 0, q[j]);
        bodies_[j].setOneU(state_, 0, qd ? qd[j] : 0.0);
    }
}

inline void SimbodyArm::gravity(const double *q, double *tau)
{
    set_state(q, nullptr);
    system_.realize(state_, SimTK::Stage::Dynamics);
    udot_ = 0;
    /* residual = M udot + C - applied; here udot = 0, u = 0: minus the
     * generalized gravity forces, i.e. what holds the arm still. */
    matter_.calcResidualForceIgnoringConstraints(state_, no_mobility_forces_,
                                                 system_.getRigidBodyForces(state_, SimTK::Stage::Dynamics), udot_,
                                                 residual_);
    for (int j = 0; j < n_; j++) tau[j] = residual_[j];
}

inline void SimbodyArm::inverse_dynamics(const double *q, const double *qd, const double *qdd, bool with_gravity,
                                  double *tau)
{
    set_state(q, qd);
    system_.realize(state_, SimTK::Stage::Dynamics);
    for (int j = 0; j < n_; j++) udot_[j] = qdd[j];
    matter_.calcResidualForceIgnoringConstraints(
        state_, no_mobility_forces_,
        with_gravity ? system_.getRigidBodyForces(state_, SimTK::Stage::Dynamics) : no_body_forces_, udot_,
        residual_);
    for (int j = 0; j < n_; j++) tau[j] = residual_[j];
}

inline void SimbodyArm::mass_matrix(const double *q, double *M)
{
    set_state(q, nullptr);
    system_.realize(state_, SimTK::Stage::Position);
    matter_.calcM(state_, M_);
    for (int i = 0; i < n_; i++)
        for (int j = 0; j < n_; j++) M[i * n_ + j] = M_(i, j);
}

inline void SimbodyArm::origin(const double *q, int j, double p[3])
{
    set_state(q, nullptr);
    system_.realize(state_, SimTK::Stage::Position);
    const SimTK::Vec3 &o = bodies_[j].getBodyOriginLocation(state_);
    for (int i = 0; i < 3; i++) p[i] = o[i];
}

} /* namespace onk */

#endif /* ONIKA_SIMBODY_H */
