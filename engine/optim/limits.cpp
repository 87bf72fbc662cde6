#include "optim/limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

namespace gs {

std::vector<LimitingGroup> limitingConstraints(const GaitEvaluation& evaluation, double tolerance,
                                               const ConstraintFamilies& known) {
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
    const double severity = -m / c.scale;
    if (severity > g.severity) {
      g.severity = severity;
      g.margin = m;
      g.value = v;
      g.bound = c.bound;
      g.sense = c.sense;
      g.sample = c.sample;
      g.time_s = c.sample >= 0 && static_cast<size_t>(c.sample) < t_s.size() ? t_s[c.sample]
                                                                             : std::nan("");
      g.constraint = c.name;
    }
  }
  for (size_t i = 0; i < groups.size(); ++i)
    groups[i].samples = groups[i].rows_violated > 0 ? samples_violated[i] : samples_binding[i];
  std::vector<size_t> order(groups.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    // Binding rows differ in severity only by the solver's rounding: one class, layout order.
    const bool va = groups[a].rows_violated > 0, vb = groups[b].rows_violated > 0;
    if (va != vb) return va;
    if (va && groups[a].severity != groups[b].severity)
      return groups[a].severity > groups[b].severity;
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
  return s;
}

}  // namespace gs
