#pragma once
// The optimal-gait problem's evaluation (paper sections 3.2 and 4.3): the cost
// J = (1/d) ∫ ΓᵀΓ dt and every constraint (25)–(37) of a half step, each with a name, a value,
// its bound and the margin, and optionally their exact gradients (issue #3).
//
// The constraints are the registry's families (optim/constraint_family.hpp). Their names,
// bounds, senses and scales depend only on the settings, so a problem builds that layout
// once; an evaluation computes the kinematics and dynamics of each sample once, lets every
// family write its values (and gradient rows) into preallocated storage, and builds the named
// list only when asked (reports), not in the solver's loop.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "optim/constraint_family.hpp"

namespace gs {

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

class GaitProblem {
 public:
  /// Throws std::invalid_argument naming the setting at fault (μ ≤ 0, sole size ≤ 0, NaN, a
  /// timing beyond the limits above, …). The constraints are `families` in that order, the
  /// registry's (constraintFamilies()) by default.
  GaitProblem(const Model& model, const StanceChain& chain, const GaitProblemSettings& settings,
              const JointLimitSet& limits,
              const ConstraintFamilies& families = constraintFamilies());
  virtual ~GaitProblem() = default;
  GaitProblem(const GaitProblem&) = default;

  const GaitParametrization& parametrization() const { return param_; }
  const GaitProblemSettings& settings() const { return settings_; }
  const JointLimitSet& limits() const { return limits_; }
  /// Family, name, bound, sense and scale of every constraint, in evaluation order.
  const ConstraintLayout& constraintLayout() const { return *layout_; }
  /// The families the layout is built from, in order.
  const ConstraintFamilies& families() const { return families_; }
  /// What the families declare and compute their rows from (references into this problem).
  FamilyContext familyContext() const;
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
  void buildLayout();
  const StanceChain& chain_;
  GaitProblemSettings settings_;
  JointLimitSet limits_;
  GaitParametrization param_;
  ConstraintFamilies families_;
  std::shared_ptr<const ConstraintLayout> layout_;
  double lateral_sign_ = 1.0;
  double weight_N_ = 1.0, impulse_Ns_ = 1.0;  // FamilyContext's reference scales
  /// Where family f's rows of sample k are (k = samples: the Step rows), at k · F + f.
  struct Placement {
    Eigen::Index first = 0;  ///< the row of item 0's first row
    int stride = 0;          ///< rows from one item to the next (JointSample, CornerSample)
    int count = 0;           ///< rows per item; 0: none at this sample
  };
  std::vector<Placement> placements_;
  std::vector<int> by_scope_[4];  ///< family indices of each FamilyScope, in registry order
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
