#pragma once
// The cyclic half step from its parameter vector (paper sections 3.1 and 4.2, eqs. 23–24,
// 38–43): double-support IK gives q(0), the leg exchange gives q(T_s) = E q(0), the impact
// of the landing sole with qd(T_s) gives qd+, and qd(0) = E qd+ closes the cycle; each joint
// is a clamped C2 cubic spline through q(0), n − 1 intermediate configurations and q(T_s).
//
// Parameter vector P (size 12 (n − 1) + 12 + 7; 43 for the paper's n = 3), in this order:
//   P[12 m + i]        intermediate configuration m + 1 (of n − 1), joint i (rad),
//                      at t = (m+1) T_s / n
//   P[12 (n−1) + i]    qd(T_s) of joint i just before the impact (rad/s)
//   P[12 n + 0 … 6]    the DoubleSupportPose at t = 0: rear sole x, y (m), yaw (rad);
//                      pelvis x, y, z (m), pitch (rad), all in S
// Joints in chain order (stance ankle roll first). docs/parameters.md tables every entry.

#include <vector>

#include "dynamics/impact.hpp"
#include "gait/double_support.hpp"
#include "gait/leg_exchange.hpp"
#include "gait/spline.hpp"

namespace gs {

struct GaitTiming {
  double step_duration_s = 0.58;  ///< T_s, the single-support duration
  int segments = 3;               ///< n: spline segments (n − 1 intermediate configurations)
  int samples = 50;  ///< sample times t_k = k T_s / (samples − 1), both ends included
};

/// One evaluated half step.
struct HalfStep {
  std::vector<double> t_s;  ///< sample times
  std::vector<Vector12d> q_rad, qd_radps, qdd_radps2;
  Vector12d q0, qT, qd0, qdT;            ///< boundary values of the splines
  DoubleSupportSolution double_support;  ///< q(0) and dq(0)/dp
  ImpactResult impact;                   ///< at t = T_s with qd(T_s)
  double half_step_length_m = 0.0;       ///< forward distance between the soles at t = T_s
  /// Spline data per joint (column i): [q0, the n − 1 intermediate configurations, qT, qd0,
  /// qdT], (n + 3) x 12; GaitParametrization::stateAt evaluates it at any time.
  Eigen::Matrix<double, Eigen::Dynamic, 12> spline_data;
};

/// Every joint's value, rate and acceleration at one time of a half step (chain order).
struct JointState {
  Vector12d q_rad, qd_radps, qdd_radps2;
};

class GaitParametrization {
 public:
  /// Throws std::invalid_argument on a bad timing (T_s <= 0 or not finite, n < 1, samples < 2)
  /// or a model without left-right symmetry.
  GaitParametrization(const Model& model, const StanceChain& chain, const GaitTiming& timing);

  int parameterCount() const { return 12 * (timing_.segments - 1) + 12 + 7; }
  const GaitTiming& timing() const { return timing_; }
  const LegExchange& legExchange() const { return exchange_; }
  const SplineBasis& spline() const { return spline_; }
  /// Sample time t_k of HalfStep sample k (0 … samples − 1).
  /// t_k = k T_s / (samples − 1); the last one is T_s exactly.
  double sampleTime_s(int k) const {
    return k == timing_.samples - 1 ? timing_.step_duration_s
                                    : timing_.step_duration_s * k / (timing_.samples - 1);
  }

  /// Evaluates the half step for P. `warm_ik` seeds the double-support IK (e.g. the previous
  /// evaluation's q0). Throws std::invalid_argument for a wrong size or non-finite P, and
  /// std::runtime_error for an unreachable double-support pose.
  HalfStep evaluate(const Eigen::VectorXd& P, ChainData& data,
                    const Vector12d* warm_ik = nullptr) const;

  /// The half step's splines at time t (s, clamped into [0, T_s]), at any t rather than only
  /// at the sample times: what a resampled export reads. At t = 0 and t = T_s, q and qd are
  /// the boundary values themselves, as in HalfStep's end samples.
  JointState stateAt(const HalfStep& step, double t_s) const;

  static DoubleSupportPose poseFromParameters(const Eigen::VectorXd& P, int offset);

  /// A simple parameter vector for `pose`: q(0) by IK, the intermediate configurations on the
  /// straight line from q(0) to E q(0), qd(T_s) that line's mean rate. A starting point, not
  /// a gait (the swing foot is not lifted). Throws if the pose is unreachable.
  Eigen::VectorXd straightLineParameters(ChainData& data, const DoubleSupportPose& pose) const;

 private:
  const StanceChain& chain_;
  GaitTiming timing_;
  LegExchange exchange_;
  SplineBasis spline_;
};

}  // namespace gs
