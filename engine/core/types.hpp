#pragma once
// Fixed-size linear-algebra types shared by the engine. SI units throughout.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gs {

inline constexpr int kChainJoints = 12;   ///< movable joints, stance ankle to swing ankle
inline constexpr int kChainBodies = 13;   ///< stance foot (0) … swing foot (12)
inline constexpr int kFloatingDofs = 18;  ///< free stance foot (6) + joints (12)

// The chain's numbering (model/chain.hpp): joints 1…12 run from the stance ankle to the swing
// ankle, whatever the leg's joint order; body k is the link after joint k, its origin on joint
// k's axis; ChainData::X_S_body has one more frame, the swing sole.
inline constexpr int kStanceAnkleJoint = 1;  ///< the stance leg's first joint (at its foot)
inline constexpr int kSwingHipJoint = 7;     ///< the swing leg's first joint (at the trunk)
inline constexpr int kStanceAnkleBody = 1;   ///< origin at the stance ankle joint
inline constexpr int kTrunkBody = 6;         ///< the trunk; origin at the stance hip joint
inline constexpr int kSwingHipBody = 7;      ///< origin at the swing hip joint
inline constexpr int kSwingFootBody = 12;    ///< the swing foot; origin at the swing ankle joint
inline constexpr int kSwingSoleFrame = 13;   ///< the swing sole, fixed to the swing foot
inline constexpr int kChainFrames = 14;      ///< bodies 0…12 and the swing sole

using Vector12d = Eigen::Matrix<double, kChainJoints, 1>;
using Vector18d = Eigen::Matrix<double, kFloatingDofs, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix18d = Eigen::Matrix<double, kFloatingDofs, kFloatingDofs>;
using Matrix6x12d = Eigen::Matrix<double, 6, kChainJoints>;

template <class S>
using Vector3T = Eigen::Matrix<S, 3, 1>;
template <class S>
using Matrix3T = Eigen::Matrix<S, 3, 3>;

/// A rigid transform X_AB: pose of frame B in frame A (p_AB = origin of B from A, in A).
/// S is double, or a forward-mode dual number for derivatives.
template <class S>
struct PoseT {
  Matrix3T<S> R_AB = Matrix3T<S>::Identity();
  Vector3T<S> p_AB = Vector3T<S>::Zero();

  /// X_AC = X_AB * X_BC
  PoseT operator*(const PoseT& X_BC) const { return {R_AB * X_BC.R_AB, p_AB + R_AB * X_BC.p_AB}; }
  PoseT inverse() const { return {R_AB.transpose(), -(R_AB.transpose() * p_AB)}; }
  /// p_A = X_AB * p_B
  Vector3T<S> operator*(const Vector3T<S>& p_B) const { return p_AB + R_AB * p_B; }
};
using Pose = PoseT<double>;

}  // namespace gs
