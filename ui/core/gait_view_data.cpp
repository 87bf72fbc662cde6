#include "ui/core/gait_view_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "optim/limits.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"

namespace gs::ui {

double GaitViewData::frictionRatio(std::size_t k) const {
  const Eigen::Vector3d& f = force_S_N.at(k);
  if (!(f.z() > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::hypot(f.x(), f.y()) / f.z();
}

std::size_t GaitViewData::sampleAt(double t) const {
  if (t_s.empty()) return 0;
  const auto it = std::lower_bound(t_s.begin(), t_s.end(), t);
  if (it == t_s.begin()) return 0;
  if (it == t_s.end()) return t_s.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - t_s.begin());
  return (t - t_s[hi - 1] <= t_s[hi] - t) ? hi - 1 : hi;
}

Vector12d GaitViewData::qAt(double t) const {
  if (t_s.empty()) return Vector12d::Zero();
  if (!(t > t_s.front())) return q_rad.front();
  if (!(t < t_s.back())) return q_rad.back();
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const std::size_t hi = static_cast<std::size_t>(it - t_s.begin()), lo = hi - 1;
  const double a = (t - t_s[lo]) / (t_s[hi] - t_s[lo]);
  return (1 - a) * q_rad[lo] + a * q_rad[hi];
}

GaitViewData GaitViewData::from(const PreparedStudy& prep, const SolveResult& r) {
  GaitViewData v;
  const GaitEvaluation& ev = r.evaluation;
  const HalfStep& h = ev.step;
  const Study& study = prep.study();
  v.status = toString(r.status);
  v.message = r.message;
  v.cost_J = ev.cost_J;
  v.half_step_length_m = h.half_step_length_m;
  v.step_duration_s = study.problem.timing.step_duration_s;
  v.speed_mps = h.half_step_length_m / v.step_duration_s;
  v.max_violation = ev.maxViolation();
  v.iterations = r.iterations;
  v.evaluations = r.evaluations;
  v.wall_time_s = r.wall_time_s;
  const double tol = study.solver.feasibility_tolerance;
  for (const Constraint& c : ev.constraints) {
    if (c.margin() <= tol) v.active_constraints.push_back(c.name);
  }
  for (const LimitingGroup& g : limitsOfSolve(prep, r))
    v.what_limits.push_back({describeLimit(g), g.time_s, g.rows_violated > 0});
  v.model_name = prep.model().name();
  v.stance_sole = prep.chain().stanceSole();
  v.swing_sole = prep.chain().swingSole();
  for (int i = 0; i < 12; ++i)
    v.joint_names[static_cast<std::size_t>(i)] = prep.chain().joints()[i].name;
  v.limits = prep.limits();
  v.weight_N = prep.chain().totalMass_kg() * prep.chain().g_S_mps2().norm();
  v.friction_coefficient = study.problem.contact.friction_coefficient;
  v.sole_length_m = study.problem.contact.sole_length_m;
  v.sole_width_m = study.problem.contact.sole_width_m;
  v.leg_exchange = prep.problem().parametrization().legExchange().E();
  v.t_s = h.t_s;
  v.q_rad = h.q_rad;
  v.qd_radps = h.qd_radps;
  v.qdd_radps2 = h.qdd_radps2;
  v.torque_Nm = ev.torque_Nm;
  v.force_S_N.reserve(ev.ground.size());
  v.moment_S_Nm.reserve(ev.ground.size());
  for (const GroundWrench& w : ev.ground) {
    v.force_S_N.push_back(w.force_S_N);
    v.moment_S_Nm.push_back(w.moment_S_Nm);
  }
  v.cop_S_m = ev.cop_S_m;
  if (v.t_s.empty()) {
    v.min_cop_margin_m = std::numeric_limits<double>::quiet_NaN();
  } else {
    const ResultSummary summary = summarizeResult(prep, ev);
    v.min_cop_margin_m = summary.min_cop_margin_m;
    v.impulse_z_N_s = summary.impulse_z_N_s;
    v.energy = summary.energy;
  }
  if (std::isinf(v.min_cop_margin_m)) v.min_cop_margin_m = std::numeric_limits<double>::quiet_NaN();
  return v;
}

}  // namespace gs::ui
