#pragma once
// The double-support configuration at the start of a half step (paper section 3.1): both
// soles flat on the ground, the stance sole at S, the rear (swing) sole and the pelvis placed
// by the geometric parameters, every joint found by numerical inverse kinematics of each leg.

#include <Eigen/Core>

#include "dynamics/dynamics.hpp"

namespace gs {

/// The paper's geometric parameters (x_lf, y_lf, φ_lf of the rear foot; x_h, y_h, z_h, θ_h
/// of the hip middle), in S (REP 103 axes; the paper's (y, z) in R0 are our (−y, x)).
/// Pelvis = the root link's origin (the hips' middle); its roll and yaw are zero.
struct DoubleSupportPose {
  double swing_sole_x_m = 0.0;      ///< rear sole origin, forward of S (negative: behind)
  double swing_sole_y_m = 0.0;      ///< rear sole origin, left of S
  double swing_sole_yaw_rad = 0.0;  ///< rear sole yaw about z
  double pelvis_x_m = 0.0;
  double pelvis_y_m = 0.0;
  double pelvis_z_m = 0.0;
  double pelvis_pitch_rad =
      0.0;  ///< about y (positive: leaning forward… by the right-hand rule about +y)
};

struct DoubleSupportSolution {
  Vector12d q;  ///< URDF joint positions, chain order
  /// dq/dp, p = (swing x, y, yaw, pelvis x, y, z, pitch): exact, by the implicit function theorem.
  Eigen::Matrix<double, kChainJoints, 7> dq_dp;
  int iterations = 0;     ///< Newton iterations, both legs
  double residual = 0.0;  ///< largest pose error left (m or rad)
};

/// Solves both legs to a pose error below 1e-12 (Newton with the legs' 6x6 Jacobians).
/// `warm_start` (if given) seeds Newton; otherwise knees are bent to a quarter of their range.
/// Throws std::invalid_argument if the pose is not finite, and std::runtime_error naming the
/// leg and the error left if a leg cannot reach it (no clamping: the caller decides).
DoubleSupportSolution solveDoubleSupport(const StanceChain& chain, ChainData& data,
                                         const DoubleSupportPose& pose,
                                         const Vector12d* warm_start = nullptr);

/// The pelvis (root link) pose in S at q; needs forwardKinematics at q first.
Pose pelvisPose_S(const StanceChain& chain, const ChainData& data);

}  // namespace gs
