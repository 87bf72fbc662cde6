#pragma once
// What limits a gait (issue #15, part 1): the constraints that bind or are violated at an
// evaluation, grouped by family and subject (a joint, a sole corner, a leg), each group with
// its worst row's margin in the family's unit and the time where it is, sorted by severity.

#include <limits>
#include <string>
#include <vector>

#include "optim/gait_problem.hpp"

namespace gs {

struct LimitingGroup {
  std::string family;   ///< ConstraintInfo::family, "joint_velocity"
  std::string label;    ///< ConstraintFamily::label, "joint velocity"
  std::string subject;  ///< "r_hip_pitch", "toe left", "stance leg" or ""
  std::string unit;     ///< of margin, value and bound: "rad/s"
  /// The worst row's distance to its bound on the feasible side: negative where violated
  /// (by −margin), about 0 where it binds.
  double margin = 0.0;
  double value = 0.0, bound = 0.0;
  Sense sense = Sense::AtMost;
  /// The worst row's sample time (s); NaN for the half step's rows (impact, double support).
  double time_s = 0.0;
  int sample = -1;        ///< its sample index; −1 for the half step's rows
  int rows_binding = 0;   ///< rows at their bound within the tolerance
  int rows_violated = 0;  ///< rows beyond it by more than the tolerance
  /// Samples with a violated row (with a binding row when none is violated); 0 for the half
  /// step's rows.
  int samples = 0;
  std::string constraint;  ///< the worst row's name
  /// −margin / scale of the worst row (ConstraintInfo::scale): comparable across units.
  double severity = 0.0;
  /// With multipliers (boundMultipliers): how much the optimal J falls, in % of J, to first
  /// order, when every row of the group has its bound relaxed by 1 % (relax_step each);
  /// NaN without.
  double cost_drop_percent = std::numeric_limits<double>::quiet_NaN();
  /// Some rows' multipliers are the parameter box's (not estimated): cost_drop_percent is a
  /// lower bound.
  bool cost_partial = false;
  /// The worst row is violated (rows_violated > 0 and it is one of them).
  bool worst_violated = false;
  /// The worst row's 1 %, in `unit`: 0.01 |bound|, or 0.01 scale where the bound is 0.
  double relax_step = std::numeric_limits<double>::quiet_NaN();
};

/// How much each row at its bound holds the cost up: the KKT multipliers λ_i of
/// ∇J + Σ λ_i ∇g_i = 0 over the rows with margin ≤ `tolerance` (g_i ≤ 0 the row as the solver
/// sees it: v − bound for an upper bound, bound − v for a lower one; an equality's λ has
/// either sign), estimated by least squares from the exact gradients at P, on the parameters
/// not at a bound of the parameter box. Relaxing row i's bound by δ lowers the optimal J by
/// about λ_i δ (first order). Inequality multipliers below 0 (rounding, or a degenerate set)
/// read 0; NaN for a row that depends only on parameters at their box bound (its multiplier is
/// the box's, not estimated); all NaN when the fit leaves a residual over 1e-3 of |∇J| (not a
/// KKT point); 0 for the other rows. Meaningful at a converged solve.
Eigen::VectorXd boundMultipliers(const StanceChain& chain, const GaitProblem& problem,
                                 const Eigen::VectorXd& P, double tolerance);

/// The groups of rows with margin ≤ `tolerance` (result.json's "active" rows), the worst row
/// of each by severity, violated groups first (most severe first), then binding ones in
/// layout order. Reads the evaluation's own layout; labels and units come from `families`
/// (a family not among them is labelled by its name, without a unit).
/// With `multipliers` (boundMultipliers at the evaluation's P), each group's cost_drop_percent
/// is filled and the binding groups come by it, largest first, instead of in layout order.
std::vector<LimitingGroup> limitingConstraints(
    const GaitEvaluation& evaluation, double tolerance,
    const ConstraintFamilies& families = constraintFamilies(),
    const Eigen::VectorXd* multipliers = nullptr);

/// One line a person reads: "joint velocity r_hip_pitch: 1.94 rad/s over its limit 4 rad/s at
/// t = 0.212 s (3 samples)", "CoP: at its lower bound -180 mm at t = 0.000 s", "impulse
/// friction cone: at its limit 0 N·s (half step)". Lengths in mm. With cost_drop_percent:
/// "…; 1 % more (0.0524 rad/s) lowers J by about 0.16 %" ("at least about" when partial).
std::string describeLimit(const LimitingGroup& group);

}  // namespace gs
