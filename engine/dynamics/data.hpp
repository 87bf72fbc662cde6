#pragma once
// Per-call workspace for the chain algorithms (the Model/Data split of Pinocchio and MuJoCo):
// one StanceChain is shared, every thread owns its ChainData, no algorithm allocates.

#include <array>

#include "core/types.hpp"

namespace gs {

/// Ground wrench on the stance foot: exerted by the ground on the foot, force and moment
/// about the stance sole origin S, both expressed in S (REP 103: x forward, y left, z up).
struct GroundWrench {
  Eigen::Vector3d force_S_N = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d moment_S_Nm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

struct ChainData {
  // --- jointRotations(q): R_{k-1,k}(q_k) for k = 1…12 (index 0 unused), and sin/cos once.
  std::array<Eigen::Matrix3d, 13> R_prev;
  std::array<double, 13> cos_q{};
  std::array<double, 13> sin_q{};  ///< sin of the signed angle (negative axes flip it)

  // --- Newton–Euler workspace, body k quantities in body k's frame (Khalil–Dombre).
  std::array<Eigen::Vector3d, 13> w;    ///< angular velocity (rad/s)
  std::array<Eigen::Vector3d, 13> wd;   ///< angular acceleration (rad/s^2)
  std::array<Eigen::Vector3d, 13> vd;   ///< linear acceleration of the frame origin, minus g (m/s^2)
  std::array<Eigen::Vector3d, 13> f;    ///< force of body k-1 on body k (N)
  std::array<Eigen::Vector3d, 13> n;    ///< moment of body k-1 on body k about k's origin (N m)

  // --- inverseDynamics outputs.
  Vector12d torque_Nm = Vector12d::Constant(std::numeric_limits<double>::quiet_NaN());
  GroundWrench ground;

  // --- forwardKinematics(q) outputs: X_S_body[k] for bodies 0…12, [13] = swing sole.
  std::array<Pose, 14> X_S_body;

  // --- scratch for the inertia matrix (composite bodies, in S).
  std::array<double, 13> comp_mass_kg{};
  std::array<Eigen::Vector3d, 13> comp_h_S_kgm;     ///< composite first moment about S origin
  std::array<Eigen::Matrix3d, 13> comp_I_S_kgm2;    ///< composite inertia about S origin
  std::array<Vector6d, 13> motion_S;                ///< joint motion vector [p×a; a] in S
};

}  // namespace gs
