#pragma once
// Per-call workspace for the chain algorithms (the Model/Data split of Pinocchio and MuJoCo):
// one StanceChain is shared, every thread owns its ChainData, no algorithm allocates.

#include <array>
#include <limits>

#include "core/types.hpp"

namespace gs {

/// Ground wrench on the stance foot: exerted by the ground on the foot, force and moment
/// about the stance sole origin S, both expressed in S (REP 103: x forward, y left, z up).
template <class S>
struct GroundWrenchT {
  Vector3T<S> force_S_N = Vector3T<S>::Constant(S(std::numeric_limits<double>::quiet_NaN()));
  Vector3T<S> moment_S_Nm = Vector3T<S>::Constant(S(std::numeric_limits<double>::quiet_NaN()));
};
using GroundWrench = GroundWrenchT<double>;

/// S is double for the engine's functions, or a forward-mode dual number (derivatives).
template <class S>
struct ChainDataT {
  using Vec3 = Vector3T<S>;
  using Mat3 = Matrix3T<S>;
  // --- jointRotations(q): R_{k-1,k}(q_k) for k = 1…12 (index 0 unused), and sin/cos once.
  std::array<Mat3, kChainBodies> R_prev;
  std::array<S, kChainBodies> cos_q{};
  std::array<S, kChainBodies> sin_q{};  ///< sin of the signed angle (negative axes flip it)

  // --- Newton–Euler workspace, body k quantities in body k's frame B (Khalil–Dombre).
  std::array<Vec3, kChainBodies> w_B_radps;    ///< angular velocity (rad/s)
  std::array<Vec3, kChainBodies> wd_B_radps2;  ///< angular acceleration (rad/s^2)
  std::array<Vec3, kChainBodies>
      vd_B_mps2;  ///< linear acceleration of the frame origin, minus g (m/s^2)
  std::array<Vec3, kChainBodies> f_B_N;   ///< force of body k-1 on body k (N)
  std::array<Vec3, kChainBodies> n_B_Nm;  ///< moment of body k-1 on body k about k's origin (N m)

  // --- inverseDynamics outputs.
  Eigen::Matrix<S, kChainJoints, 1> torque_Nm =
      Eigen::Matrix<S, kChainJoints, 1>::Constant(S(std::numeric_limits<double>::quiet_NaN()));
  GroundWrenchT<S> ground;

  // --- forwardKinematics(q) outputs: X_S_body[k] for bodies 0…12, [kSwingSoleFrame] = swing sole.
  std::array<PoseT<S>, kChainFrames> X_S_body;

  // --- scratch for the inertia matrix (composite bodies, in S).
  std::array<S, kChainBodies> comp_mass_kg{};
  std::array<Vec3, kChainBodies> comp_h_S_kgm;   ///< composite first moment about S origin
  std::array<Mat3, kChainBodies> comp_I_S_kgm2;  ///< composite inertia about S origin
  std::array<Eigen::Matrix<S, 6, 1>, kChainBodies> motion_S;  ///< joint motion vector [p×a; a] in S
};
using ChainData = ChainDataT<double>;

}  // namespace gs
