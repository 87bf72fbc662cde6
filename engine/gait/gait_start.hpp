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
  /// The actuator model (study joints.<joint>.*, docs/design-studies.md, "Servos and energy"),
  /// at the joint (after the gearbox); 0 where the study gives none. With a stall torque and a
  /// no-load speed, the torque–speed envelope |Γ| ≤ Γ_stall (1 − |q̇| / ω₀) is a constraint
  /// family (optim/constraints/actuator_envelope.cpp).
  Vector12d stall_torque_Nm = Vector12d::Zero(), no_load_speed_radps = Vector12d::Zero();
  /// The motor behind it, for the electrical energy: the motor current is Γ / (N k_t) and
  /// its Joule loss R i². 0 where not given (gear_ratio 0: 1).
  Vector12d gear_ratio = Vector12d::Zero(), torque_constant_NmpA = Vector12d::Zero(),
            winding_resistance_ohm = Vector12d::Zero();
  /// Every joint has k_t and R: the electrical energy can be computed.
  bool hasMotorConstants() const { return (torque_constant_NmpA.array() > 0).all(); }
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
