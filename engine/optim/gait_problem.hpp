#pragma once
// The optimal-gait problem's evaluation (paper sections 3.2 and 4.3): the cost
// J = (1/d) ∫ ΓᵀΓ dt and every constraint (25)–(37) of a half step, each with a name, a value,
// its bound and the margin, and optionally their exact gradients (issue #3).
//
// The constraints' names, bounds and senses depend only on the settings, so a problem builds
// that layout once; an evaluation then writes values (and gradient rows) into preallocated
// storage, and builds the named list only when asked (reports), not in the solver's loop.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/derivatives.hpp"
#include "gait/gait_start.hpp"
#include "gait/gait_trajectory.hpp"

namespace gs {

struct ContactSettings {
  double friction_coefficient = 0.7;  ///< μ of the friction cones (32), (33)
  double sole_length_m = 0.18;        ///< L_p: the CoP rectangle −L_p ≤ x ≤ 0 in S (37)
  double sole_width_m = 0.11;         ///< l_p: |y| ≤ l_p/2 in S (36)
};

struct GeometricLimits {
  double max_hip_ankle_distance_m = 0.235;  ///< l_hip of (28), each leg, in double support
  /// Gap between the soles' inner edges: every swing-sole corner keeps y ≥ l_p/2 + gap in S,
  /// the paper's (31) with a = l_p/2 + gap, applied all along the swing (no self-collision).
  double min_lateral_gap_m = 0.01;
  double swing_clearance_m = 0.01;  ///< peak of the corners' clearance profile (see below)
  double min_normal_force_N = 0.0;  ///< no take-off (34): F_z ≥ this
};

enum class Sense { AtMost, AtLeast, Equal };

/// Distance of `value` to `bound` on the feasible side (negative: violated).
inline double constraintMargin(double value, double bound, Sense sense) {
  switch (sense) {
    case Sense::AtMost: return bound - value;
    case Sense::AtLeast: return value - bound;
    default: return -std::abs(value - bound);
  }
}

/// One scalar constraint: value ≤ bound, value ≥ bound, or value = bound.
struct Constraint {
  std::string family;  ///< "torque", "joint_velocity", "joint_range", "hip_ankle_distance", …
  std::string name;    ///< e.g. "torque r_knee t=0.116s"
  double value = 0.0;
  double bound = 0.0;
  Sense sense = Sense::AtMost;
  /// Distance to the bound on the feasible side (negative: violated).
  double margin() const { return constraintMargin(value, bound, sense); }
};

/// Everything about one constraint but its value: the problem's constraint layout, built
/// once (it depends on the settings and limits, not on P).
struct ConstraintInfo {
  std::string family;
  std::string name;
  double bound = 0.0;
  Sense sense = Sense::AtMost;
  double margin(double value) const { return constraintMargin(value, bound, sense); }
};
using ConstraintLayout = std::vector<ConstraintInfo>;

/// What an evaluation fills besides the cost, the per-sample outputs and constraint_values.
struct EvaluationOptions {
  /// GaitEvaluation::constraints: one named entry per constraint, for reports and files. The
  /// solver's inner loop turns it off and reads constraint_values with the layout instead.
  bool named_constraints = true;
};

struct GaitEvaluation {
  HalfStep step;
  double cost_J = 0.0;                   ///< (1/d) ∫ ΓᵀΓ dt, N² m² s / m
  double torque_integral_N2m2s = 0.0;    ///< ∫ ΓᵀΓ dt (trapezoid rule over the samples)
  std::vector<Vector12d> torque_Nm;      ///< per sample
  std::vector<GroundWrench> ground;      ///< per sample, on the stance foot, in S
  std::vector<Eigen::Vector2d> cop_S_m;  ///< per sample (NaN where F_z ≤ 0)
  /// Named constraints, in layout order; empty if EvaluationOptions::named_constraints was off.
  std::vector<Constraint> constraints;
  /// Every constraint's value in layout order (always filled; constraints[i].value when named).
  Eigen::VectorXd constraint_values;
  /// The problem's layout that constraint_values follows (shared, never copied).
  std::shared_ptr<const ConstraintLayout> layout;
  /// Largest −margin over the constraints (0 if all hold): from `constraints` when filled,
  /// else from constraint_values and layout.
  double maxViolation() const;
};

/// Exact first derivatives of an evaluation with respect to the parameter vector P.
struct GaitGradients {
  /// Row-major: an evaluation writes one row per constraint, and the solver hands rows on.
  using RowMajorMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::RowVectorXd dcost_dP;       ///< 1 x |P|
  RowMajorMatrixXd dconstraints_dP;  ///< one row per constraint, in layout order
};

/// Size limits of a gait problem (docs/file-formats.md, "Limits"). Memory and time grow with
/// samples × parameters: the constraint Jacobian has about 61 rows per sample and one column
/// per parameter (12 (n − 1) + 19), and the solver holds it several times over (this
/// evaluation's rows, NLopt's copy, SLSQP's least-squares workspace).
inline constexpr int kMaxSegments = 20;
inline constexpr int kMaxSamples = 10000;
inline constexpr long kMaxSamplesTimesParameters = 21500;
/// The step duration T_s accepted (s): shorter is no walking gait (accelerations grow as
/// 1 / T_s²), longer is standing still.
inline constexpr double kMinStepDuration_s = 0.01;
inline constexpr double kMaxStepDuration_s = 100.0;

/// "" if `timing` is within the limits above, else what is wrong, naming the study key
/// ("timing.samples: …") without the "$." prefix.
std::string gaitTimingLimitError(const GaitTiming& timing);

struct GaitProblemSettings {
  GaitTiming timing;
  ContactSettings contact;
  GeometricLimits geometry;
  /// If > 0, the imposed speed d / T_s = v (m/s), an equality constraint (the Fig. 8 study).
  double imposed_speed_mps = 0.0;
};

class GaitProblem {
 public:
  /// Throws std::invalid_argument naming the setting at fault (μ ≤ 0, sole size ≤ 0, NaN, a
  /// timing beyond the limits above, …).
  GaitProblem(const Model& model, const StanceChain& chain, const GaitProblemSettings& settings,
              const JointLimitSet& limits);
  virtual ~GaitProblem() = default;
  GaitProblem(const GaitProblem&) = default;

  const GaitParametrization& parametrization() const { return param_; }
  const GaitProblemSettings& settings() const { return settings_; }
  const JointLimitSet& limits() const { return limits_; }
  /// Family, name, bound and sense of every constraint, in evaluation order.
  const ConstraintLayout& constraintLayout() const { return *layout_; }
  /// swingSideSign(chain) (gait/gait_start.hpp): +1 when the swing leg is on the stance
  /// sole's +y side. Constraint (31) is mirrored by it.
  double lateralSign() const { return lateral_sign_; }

  /// Evaluates cost and constraints at P, named. The swing-sole corners' clearance profile is
  /// z ≥ c · 4 s (1 − s), s = t / T_s (zero at touchdown and lift-off, c at mid-step).
  GaitEvaluation evaluate(const Eigen::VectorXd& P, ChainData& data,
                          const Vector12d* warm_ik = nullptr) const;

  /// The same, with the exact gradient of the cost and of every constraint value (chain rule
  /// through the splines, the double-support IK sensitivities, the leg exchange and the
  /// impact, with the dynamics' analytic derivatives; no finite differences). `ws` is no
  /// longer used (the analytic derivatives need none); kept for source compatibility.
  GaitEvaluation evaluate(const Eigen::VectorXd& P, ChainData& data, DerivativeWorkspace& ws,
                          GaitGradients& gradients, const Vector12d* warm_ik = nullptr) const;

  /// The general form, for loops: evaluates into `out`, reusing its storage (its vectors keep
  /// their size from one evaluation to the next), named or not per `options`, and with
  /// gradients into `*gradients` (resized only if needed) when it is not null. Values are
  /// bit-identical whichever options and gradients are asked for.
  /// Every other overload and the solver evaluate through this one; it is virtual only so that
  /// a test can wrap it (tests/test_solver_trouble.cpp makes the k-th evaluation return NaN).
  virtual void evaluate(const Eigen::VectorXd& P, ChainData& data, const EvaluationOptions& options,
                        GaitEvaluation& out, GaitGradients* gradients = nullptr,
                        const Vector12d* warm_ik = nullptr) const;

 private:
  std::shared_ptr<const ConstraintLayout> buildLayout() const;
  const StanceChain& chain_;
  GaitProblemSettings settings_;
  JointLimitSet limits_;
  GaitParametrization param_;
  std::shared_ptr<const ConstraintLayout> layout_;
  double lateral_sign_ = 1.0;
  /// Spline weights at every sample time, one column per sample ((n + 3) x samples), for the
  /// chain rule.
  Eigen::MatrixXd w_q_, w_qd_, w_qdd_;
};

/// The parameter box and the default start of `problem` (gait/gait_start.hpp), with its
/// parametrization and joint limits (the study's overrides included).
inline ParameterBounds defaultParameterBounds(const StanceChain& chain,
                                              const GaitProblem& problem) {
  return ParameterBounds::defaults(chain, problem.parametrization(), problem.limits());
}
inline Eigen::VectorXd defaultInitialGuess(const StanceChain& chain, const GaitProblem& problem) {
  return defaultInitialGuess(chain, problem.parametrization());
}

}  // namespace gs
