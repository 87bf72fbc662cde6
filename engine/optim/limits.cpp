#include "optim/limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/QR>

namespace gs {
namespace {
/// 1 % of a row's bound (so that a group's rows move together, as when the study's setting
/// behind them grows by 1 %), or 1 % of its scale where the bound is 0.
double relaxStep(const ConstraintInfo& c) {
  return 0.01 * (c.bound != 0 ? std::abs(c.bound) : c.scale);
}
/// ‖A λ − b‖ / ‖b‖ above this: not a KKT point, no multipliers.
constexpr double kMaxKktResidual = 1e-3;
}  // namespace

Eigen::VectorXd boundMultipliers(const StanceChain& chain, const GaitProblem& problem,
                                 const Eigen::VectorXd& P, double tolerance) {
  ChainData d;
  GaitEvaluation ev;
  GaitGradients g;
  problem.evaluate(P, d, EvaluationOptions{false}, ev, &g);
  const ConstraintLayout& layout = problem.constraintLayout();
  std::vector<Eigen::Index> active;
  for (size_t r = 0; r < layout.size(); ++r) {
    const double m = layout[r].margin(ev.constraint_values[static_cast<Eigen::Index>(r)]);
    if (m <= tolerance) active.push_back(static_cast<Eigen::Index>(r));
  }
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(layout.size()));
  if (active.empty()) return lambda;
  // The parameters strictly inside the box: at a box bound, the box's own multiplier takes
  // up that component of ∇J.
  const ParameterBounds box = defaultParameterBounds(chain, problem);
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < P.size(); ++j) {
    const double eps = 1e-9 * std::max(1.0, box.upper[j] - box.lower[j]);
    if (P[j] > box.lower[j] + eps && P[j] < box.upper[j] - eps) free.push_back(j);
  }
  if (free.empty()) return lambda;
  const auto nf = static_cast<Eigen::Index>(free.size());
  const auto na = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd A(nf, na);
  Eigen::VectorXd b(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    b[f] = -g.dcost_dP[free[static_cast<size_t>(f)]];
    for (Eigen::Index a = 0; a < na; ++a) {
      const Eigen::Index r = active[static_cast<size_t>(a)];
      const double sign = layout[static_cast<size_t>(r)].sense == Sense::AtLeast ? -1.0 : 1.0;
      A(f, a) = sign * g.dconstraints_dP(r, free[static_cast<size_t>(f)]);
    }
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  // Not a KKT point (a solve that stopped on its step size away from an optimum, or rows
  // that do not span ∇J): no figures rather than wrong ones.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!((A * x - b).norm() <= kMaxKktResidual * b.norm()))
    return Eigen::VectorXd::Constant(lambda.size(), nan);
  for (Eigen::Index a = 0; a < na; ++a) {
    const Eigen::Index r = active[static_cast<size_t>(a)];
    // A row that depends only on parameters at their box bound (qd(T_s) at ± its velocity
    // limit binds the velocity row at T_s) has its multiplier in the box's: not estimated.
    if (!(A.col(a).norm() > 1e-12 * g.dconstraints_dP.row(r).norm())) {
      lambda[r] = nan;
      continue;
    }
    const bool equality = layout[static_cast<size_t>(r)].sense == Sense::Equal;
    lambda[r] = equality || !(x[a] < 0) ? x[a] : 0.0;
    if (!std::isfinite(lambda[r])) lambda[r] = nan;
  }
  return lambda;
}

std::vector<LimitingGroup> limitingConstraints(const GaitEvaluation& evaluation, double tolerance,
                                               const ConstraintFamilies& known,
                                               const Eigen::VectorXd* multipliers) {
  if (multipliers && multipliers->size() != evaluation.constraint_values.size())
    throw std::invalid_argument("limitingConstraints: the multipliers do not follow the layout");
  if (!evaluation.layout) return {};  // nothing evaluated
  const ConstraintLayout& layout = *evaluation.layout;
  const Eigen::VectorXd& values = evaluation.constraint_values;
  const std::vector<double>& t_s = evaluation.step.t_s;
  if (static_cast<size_t>(values.size()) != layout.size())
    throw std::invalid_argument("limitingConstraints: the values do not follow the layout");
  std::map<std::string, const ConstraintFamily*> families;
  for (const auto& f : known) families[std::string(f->name())] = f.get();

  std::vector<LimitingGroup> groups;
  std::vector<Eigen::Index> first_row;  // of each group, for the layout-order tie break
  // The last sample counted in each group's violated and binding samples.
  std::vector<int> last_violated, last_binding;
  std::vector<int> samples_violated, samples_binding;
  std::map<std::pair<std::string, std::string>, size_t> index;
  for (size_t r = 0; r < layout.size(); ++r) {
    const ConstraintInfo& c = layout[r];
    const double v = values[static_cast<Eigen::Index>(r)];
    const double m = std::isnan(v) ? -std::numeric_limits<double>::infinity() : c.margin(v);
    if (!(m <= tolerance)) continue;
    const auto key = std::make_pair(c.family, c.subject);
    auto it = index.find(key);
    if (it == index.end()) {
      LimitingGroup g;
      g.family = c.family;
      g.subject = c.subject;
      const auto f = families.find(c.family);
      g.label = f != families.end() ? std::string(f->second->label()) : c.family;
      g.unit = f != families.end() ? std::string(f->second->unit()) : "";
      g.severity = -std::numeric_limits<double>::infinity();
      it = index.emplace(key, groups.size()).first;
      groups.push_back(std::move(g));
      first_row.push_back(static_cast<Eigen::Index>(r));
      last_violated.push_back(-1);
      last_binding.push_back(-1);
      samples_violated.push_back(0);
      samples_binding.push_back(0);
    }
    const size_t gi = it->second;
    LimitingGroup& g = groups[gi];
    const bool violated = m < -tolerance;
    ++(violated ? g.rows_violated : g.rows_binding);
    int& last = violated ? last_violated[gi] : last_binding[gi];
    if (c.sample >= 0 && c.sample != last) {
      last = c.sample;
      ++(violated ? samples_violated[gi] : samples_binding[gi]);
    }
    if (multipliers && c.sense != Sense::Equal) {  // J falls by λ δ, the bound relaxed by δ
      const double lambda = (*multipliers)[static_cast<Eigen::Index>(r)];
      if (std::isnan(lambda)) {
        g.cost_partial = true;  // a row whose multiplier is the parameter box's
      } else {
        if (std::isnan(g.cost_drop_percent)) g.cost_drop_percent = 0.0;
        g.cost_drop_percent += lambda * relaxStep(c);
      }
    }
    // The worst row: a violated one before any binding one (scales differ within a group),
    // then the largest −margin / scale.
    const double severity = -m / c.scale;
    const bool worse = violated != g.worst_violated ? violated : severity > g.severity;
    if (worse) {
      g.worst_violated = violated;
      g.severity = severity;
      g.margin = m;
      g.value = v;
      g.bound = c.bound;
      g.sense = c.sense;
      g.sample = c.sample;
      g.time_s = c.sample >= 0 && static_cast<size_t>(c.sample) < t_s.size() ? t_s[c.sample]
                                                                             : std::nan("");
      g.constraint = c.name;
      g.relax_step = relaxStep(c);
    }
  }
  for (size_t i = 0; i < groups.size(); ++i) {
    groups[i].samples = groups[i].rows_violated > 0 ? samples_violated[i] : samples_binding[i];
    // λ δ summed in J's units: as a percentage of J.
    if (evaluation.cost_J > 0 && std::isfinite(evaluation.cost_J)) {
      groups[i].cost_drop_percent *= 100.0 / evaluation.cost_J;
    } else {
      groups[i].cost_drop_percent = std::numeric_limits<double>::quiet_NaN();
    }
    if (std::isnan(groups[i].cost_drop_percent)) groups[i].cost_partial = false;
  }
  std::vector<size_t> order(groups.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    // Binding rows differ in severity only by the solver's rounding: one class, layout order.
    const bool va = groups[a].rows_violated > 0, vb = groups[b].rows_violated > 0;
    if (va != vb) return va;
    if (va && groups[a].severity != groups[b].severity)
      return groups[a].severity > groups[b].severity;
    // Binding: by how much relaxing them would lower J, where that is known (known first).
    const double ca = groups[a].cost_drop_percent, cb = groups[b].cost_drop_percent;
    if (!va && std::isnan(ca) != std::isnan(cb)) return !std::isnan(ca);
    if (!va && !std::isnan(ca) && ca != cb) return ca > cb;
    return first_row[a] < first_row[b];
  });
  std::vector<LimitingGroup> sorted;
  sorted.reserve(groups.size());
  for (size_t i : order) sorted.push_back(std::move(groups[i]));
  return sorted;
}

std::string describeLimit(const LimitingGroup& g) {
  const bool metres = g.unit == "m";
  const double k = metres ? 1000.0 : 1.0;
  const std::string unit = metres ? "mm" : g.unit;
  auto number = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  std::string s = g.label + (g.subject.empty() ? "" : " " + g.subject) + ": ";
  const char* what = g.sense == Sense::AtMost    ? "limit"
                     : g.sense == Sense::AtLeast ? "lower bound"
                                                 : "target";
  if (g.rows_violated > 0) {
    const char* side = g.sense == Sense::AtMost    ? "over"
                       : g.sense == Sense::AtLeast ? "under"
                                                   : "off";
    s += number(-g.margin * k) + " " + unit + " " + side + " its " + what + " " +
         number(g.bound * k) + " " + unit;
  } else {
    s += "at its " + std::string(what) + " " + number(g.bound * k) + " " + unit;
  }
  if (g.sample >= 0) {
    char t[48];
    std::snprintf(t, sizeof t, " at t = %.3f s", g.time_s);
    s += t;
  } else {
    s += " (half step)";
  }
  if (g.samples > 1) s += " (" + std::to_string(g.samples) + " samples)";
  if (g.rows_violated == 0 && std::isfinite(g.cost_drop_percent)) {
    char c[112];
    std::snprintf(c, sizeof c, "; 1 %% more (%s %s) lowers J by %s %.2f %%",
                  number(g.relax_step * k).c_str(), unit.c_str(),
                  g.cost_partial ? "at least about" : "about", g.cost_drop_percent);
    s += c;
  }
  return s;
}

}  // namespace gs
