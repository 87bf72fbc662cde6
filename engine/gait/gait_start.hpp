#pragma once
// What a gait search starts from, in the parameters P of gait_trajectory.hpp
// (docs/parameters.md): the joint limits along the sole-to-sole chain, the box the
// parameters are kept in, and a documented default start. These depend on the chain and the
// parametrization only, not on the constraints or the solver.

#include <Eigen/Core>

#include "gait/gait_trajectory.hpp"

namespace gs {

/// Per-joint limits in chain order (defaults from the URDF).
struct JointLimitSet {
  Vector12d lower_rad, upper_rad, velocity_radps, effort_Nm;
  static JointLimitSet fromChain(const StanceChain& chain);
};

/// The side of the stance sole the swing leg is on, along S's y, at the zero posture: +1 when
/// it is on the +y (left) side, so the stance foot is the right one (REP 103), −1 for a left
/// stance foot. Constraint (31) and the parameter box and default start are mirrored by it.
double swingSideSign(const StanceChain& chain);

/// Box bounds on P: joint values inside the joint ranges, rates inside the velocity limits, the
/// double-support pose in a box around the model's size (leg length, hip width and height at
/// the zero posture), its lateral entries on the swing leg's side.
struct ParameterBounds {
  Eigen::VectorXd lower, upper;
  static ParameterBounds defaults(const StanceChain& chain, const GaitParametrization& param,
                                  const JointLimitSet& limits);
};

/// A documented default start: the rear sole 0.4 leg lengths behind, one hip width to the
/// side; the pelvis midway between the ankles, half a hip width to the side, at 0.89 of the
/// standing hip height; intermediate configurations on the straight line from q(0) to
/// E q(0) and qd(T_s) its mean rate. Throws if the model cannot reach it.
Eigen::VectorXd defaultInitialGuess(const StanceChain& chain, const GaitParametrization& param);

}  // namespace gs
