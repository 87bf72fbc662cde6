#pragma once
// Fixed-size linear-algebra types shared by the engine. SI units throughout.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gs {

inline constexpr int kChainJoints = 12;       ///< movable joints, stance ankle to swing ankle
inline constexpr int kChainBodies = 13;       ///< stance foot (0) … swing foot (12)
inline constexpr int kFloatingDofs = 18;      ///< free stance foot (6) + joints (12)

using Vector12d = Eigen::Matrix<double, kChainJoints, 1>;
using Vector18d = Eigen::Matrix<double, kFloatingDofs, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix18d = Eigen::Matrix<double, kFloatingDofs, kFloatingDofs>;
using Matrix6x12d = Eigen::Matrix<double, 6, kChainJoints>;

/// A rigid transform X_AB: pose of frame B in frame A (p_AB = origin of B from A, in A).
struct Pose {
  Eigen::Matrix3d R_AB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_AB = Eigen::Vector3d::Zero();

  /// X_AC = X_AB * X_BC
  Pose operator*(const Pose& X_BC) const { return {R_AB * X_BC.R_AB, p_AB + R_AB * X_BC.p_AB}; }
  Pose inverse() const { return {R_AB.transpose(), -(R_AB.transpose() * p_AB)}; }
  /// p_A = X_AB * p_B
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_B) const { return p_AB + R_AB * p_B; }
};

}  // namespace gs
