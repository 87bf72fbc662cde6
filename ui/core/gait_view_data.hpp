#pragma once
// What every view of a solved half step reads: the sampled trajectories with their units and
// frames, the limits they are drawn against, and the figures printed next to them. Built once
// from a PreparedStudy and a SolveResult (the app's run, the CLI's --plots, a result loaded
// for display), copied freely between threads: no Qt inside, and only engine value types
// (JointLimitSet, Eigen vectors), no pointer or reference into the PreparedStudy.

#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "optim/solver.hpp"
#include "run/energy.hpp"

namespace gs {
class PreparedStudy;
}

namespace gs::ui {

struct GaitViewData {
  // --- The solve
  std::string status;   ///< "converged", "infeasible", … (gs::toString)
  std::string message;  ///< the solver's reason
  double cost_J = 0.0;  ///< (1/d) ∫ ΓᵀΓ dt
  double half_step_length_m = 0.0;
  double speed_mps = 0.0;
  double max_violation = 0.0;
  int iterations = 0;
  int evaluations = 0;
  double wall_time_s = 0.0;
  std::vector<std::string> active_constraints;
  /// What limits the gait (engine/optim/limits.hpp), most severe first: one line per family
  /// and joint, with where it is worst (NaN: the half step's double support or impact).
  struct Limit {
    std::string text;  ///< describeLimit's line
    double time_s = 0.0;
    bool violated = false;
  };
  std::vector<Limit> what_limits;

  // --- The model and the study
  std::string model_name;
  std::string stance_sole, swing_sole;
  std::array<std::string, 12> joint_names;  ///< chain order (stance ankle roll … swing ankle roll)
  JointLimitSet limits;                     ///< the study's limits (URDF + overrides), chain order
  double step_duration_s = 0.0;             ///< T_s
  double weight_N = 0.0;                    ///< m g
  double friction_coefficient = 0.0;        ///< μ
  /// The sole rectangle in the stance sole frame S: x ∈ [−sole_length_m, 0] (origin at the
  /// toe's middle, x forward), y ∈ [−sole_width_m / 2, sole_width_m / 2] (REP 103).
  double sole_length_m = 0.0, sole_width_m = 0.0;
  Matrix12d leg_exchange = Matrix12d::Identity();  ///< E: q of the next half step = E q

  // --- Per sample k (t_s[k] from 0 to T_s, both included)
  std::vector<double> t_s;
  std::vector<Vector12d> q_rad, qd_radps, qdd_radps2, torque_Nm;  ///< chain order
  std::vector<Eigen::Vector3d> force_S_N;    ///< ground on the stance foot, in S
  std::vector<Eigen::Vector3d> moment_S_Nm;  ///< about the S origin, in S
  std::vector<Eigen::Vector2d> cop_S_m;      ///< (x, y) in S; NaN where F_z ≤ 0
  double min_cop_margin_m =
      0.0;                     ///< smallest CoP distance to a sole edge (NaN if unloaded somewhere)
  double impulse_z_N_s = 0.0;  ///< vertical impact impulse on the landing sole (ResultSummary)
  GaitEnergy energy;           ///< work, electrical energy, cost of transport (ResultSummary)

  bool empty() const { return t_s.empty(); }
  /// |F_t| / F_n at sample k (NaN where F_n ≤ 0).
  double frictionRatio(std::size_t k) const;
  /// q at time t (s, clamped into [0, T_s]), linear between samples.
  Vector12d qAt(double t_s_query) const;
  /// The sample nearest to time t (clamped).
  std::size_t sampleAt(double t_s_query) const;

  static GaitViewData from(const PreparedStudy& prepared, const SolveResult& result);
};

}  // namespace gs::ui
