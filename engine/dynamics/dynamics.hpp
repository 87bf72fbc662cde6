#pragma once
// Kinematics and dynamics of the stance-rooted chain (paper sections 2.2–2.4).
//
// Conventions, everywhere below:
//  * q, qd, qdd: 12 URDF joint positions (rad), rates (rad/s), accelerations (rad/s^2), in
//    chain order from the stance ankle roll (index 0) to the swing ankle roll (index 11).
//  * S: the stance sole frame, body 0's frame, lying flat on the ground, z up (REP 103).
//  * The free-stance-foot velocity V = [v_S (3); ω_S (3); qd (12)]: velocity of the S origin
//    and angular velocity of the stance foot, both in S, then the joint rates.
//  * Joint torques are the URDF joint efforts: on the URDF child about the URDF axis.
// Every function validates its inputs (sizes are fixed; values must be finite) and throws
// std::invalid_argument naming the offending entry.

#include <optional>

#include "dynamics/data.hpp"
#include "model/chain.hpp"

namespace gs {

/// R_{k-1,k}(q_k) for every joint, sin/cos computed once. Used by the functions below;
/// exposed for callers that run several passes at one configuration.
void jointRotations(const StanceChain& chain, ChainData& data, const Vector12d& q);

/// Poses of bodies 0…12 and of the swing sole (index 13) in S: data.X_S_body.
void forwardKinematics(const StanceChain& chain, ChainData& data, const Vector12d& q);

/// The same poses at the q of the last jointRotations or inverseDynamics call on `data`: the
/// rotations already there are reused, not recomputed (bit-identical to forwardKinematics).
void forwardKinematicsFromRotations(const StanceChain& chain, ChainData& data);

/// Pose in S of any URDF link or frame (by its index in StanceChain::frames()); needs
/// forwardKinematics at the same q first.
Pose framePose_S(const StanceChain& chain, const ChainData& data, int frame);

/// 6x12 Jacobian of the swing sole: rows 0–2 the velocity of the swing-sole origin, rows 3–5
/// the swing foot's angular velocity, both expressed in S, per unit joint rate (stance foot
/// fixed). Needs forwardKinematics at the same q first.
Matrix6x12d swingSoleJacobian_S(const StanceChain& chain, const ChainData& data);

/// Newton–Euler inverse dynamics in single support (paper eqs. 2–10): the stance foot is
/// fixed flat, gravity enters as the base acceleration -g. Writes data.torque_Nm (N m) and
/// data.ground (the ground's wrench on the stance foot about S, in S).
void inverseDynamics(const StanceChain& chain, ChainData& data, const Vector12d& q,
                     const Vector12d& qd, const Vector12d& qdd);

/// The same recursion with a moving stance foot (free-floating base, the 18-dof model):
/// base angular velocity w0_S, angular acceleration wd0_S and origin acceleration
/// vd0_S (all in S, with -g already folded into vd0_S by the caller if wanted).
/// data.ground is then the wrench that must act on the stance foot.
void inverseDynamicsFloating(const StanceChain& chain, ChainData& data, const Vector12d& q,
                             const Vector12d& qd, const Vector12d& qdd, const Eigen::Vector3d& w0_S,
                             const Eigen::Vector3d& wd0_S, const Eigen::Vector3d& vd0_S);

/// Centre of pressure (= ZMP) on the sole plane z = 0 of S (paper eqs. 11–12 in REP 103
/// axes): x = -M_y / F_z, y = M_x / F_z. Empty when the normal force F_z <= 0 (the foot
/// is not pressed on the ground and no CoP exists).
std::optional<Eigen::Vector2d> centerOfPressure_S(const GroundWrench& wrench);

/// 18x18 inertia matrix D of the free-stance-foot model (paper eq. 13) in the V ordering
/// above, by the composite-rigid-body algorithm (the default, faster method).
const Matrix18d& inertiaMatrix(const StanceChain& chain, ChainData& data, const Vector12d& q,
                               Matrix18d& D);

/// The same D column by column from Newton–Euler (Walker–Orin, paper eq. 25:
/// V = 0, g = 0, dV/dt = e_i gives column i).
const Matrix18d& inertiaMatrixWalkerOrin(const StanceChain& chain, ChainData& data,
                                         const Vector12d& q, Matrix18d& D);

/// Gravity vector G(q) of eq. 13 for the stance foot flat on the ground: [wrench on the
/// stance foot (6); joint torques (12)] with V = 0, dV/dt = 0.
Vector18d gravityVector(const StanceChain& chain, ChainData& data, const Vector12d& q);

/// Coriolis and centrifugal vector C(V, q) of eq. 13 in the V ordering above (V in S, its
/// derivative taken in the moving frame S, g = 0), so that D dV/dt + C + G = generalized force.
Vector18d coriolisVector(const StanceChain& chain, ChainData& data, const Vector12d& q,
                         const Vector18d& V);

/// Kinetic energy (joules) of the chain with the stance foot fixed, from D's joint block.
/// (Spelled out: the suffix `_J` is the paper's cost J, as in GaitEvaluation::cost_J.)
double kineticEnergy_joule(const StanceChain& chain, ChainData& data, const Vector12d& q,
                           const Vector12d& qd);

/// Centre of mass of the whole robot in S; needs forwardKinematics first.
Eigen::Vector3d centerOfMass_S(const StanceChain& chain, const ChainData& data);

}  // namespace gs
