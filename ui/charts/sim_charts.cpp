#include "ui/charts/sim_charts.hpp"

#include "ui/charts/chart_export.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

namespace gs::ui {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// Every sample when there are few, else every k-th (and the last) for about 4,000.
std::vector<std::size_t> drawnSamples(std::size_t n) {
  const std::size_t stride = std::max<std::size_t>(1, n / 4000);
  std::vector<std::size_t> k;
  k.reserve(n / stride + 2);
  for (std::size_t i = 0; i < n; i += stride) k.push_back(i);
  if (n > 0 && k.back() != n - 1) k.push_back(n - 1);
  return k;
}

/// Lines split at non-finite values: one series per finite run (the first named in the
/// legend); past 200 runs, the rest go into the last one (a chattering contact).
std::vector<QLineSeries*> addRuns(
    const std::vector<double>& t, const std::vector<double>& y, const QString& name,
    const QPen& pen, const std::function<QLineSeries*(const QString&, const QPen&, bool)>& add) {
  std::vector<QLineSeries*> out;
  std::vector<QList<QPointF>> runs = finiteRuns(t, y);
  if (runs.size() > 200) {
    for (std::size_t r = 200; r < runs.size(); ++r) runs[199].append(runs[r]);
    runs.resize(200);
  }
  for (const QList<QPointF>& run : runs) {
    QLineSeries* s = add(name, pen, out.empty());
    s->replace(run);
    out.push_back(s);
  }
  return out;
}

}  // namespace

SimTimeChart::SimTimeChart(const QString& title, const QString& value_title, double duration_s,
                           QGraphicsItem* parent)
    : TimeChart(title, value_title, duration_s, parent) {
  // About five labelled ticks over the run (a narrow plot keeps its labels), on 0.1, 0.2,
  // 0.25, 0.5, 1 s, ….
  const double raw = std::max(duration_s, 0.1) / 5.0;
  double step = 10.0;
  for (double s : {0.05, 0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) {
    if (s >= raw) {
      step = s;
      break;
    }
  }
  timeAxis()->setTickInterval(step);
  const bool hundredths = std::abs(step * 10 - std::round(step * 10)) > 1e-9;
  timeAxis()->setLabelFormat(hundredths ? QStringLiteral("%.2f")
                             : step < 1 ? QStringLiteral("%.1f")
                                        : QStringLiteral("%.0f"));
}

void SimTimeChart::markFall(const SimulationReport& report) {
  if (!report.fall_time_s) return;
  fall_ = addLine(QStringLiteral("fall at %1 s").arg(*report.fall_time_s, 0, 'f', 3),
                  chart_style::dashed(QColor("#d62728"), 1.6));
  fall_->append(*report.fall_time_s, valueAxis()->min());
  fall_->append(*report.fall_time_s, valueAxis()->max());
}

SimTrackingChart::SimTrackingChart(const SimulationResult& sim, double duration_s,
                                   QGraphicsItem* parent)
    : SimTimeChart(QStringLiteral("Joint tracking error q − q_ref (MuJoCo − plan)"),
                   QStringLiteral("error (deg)"), duration_s, parent) {
  const SimulationTrace& tr = sim.trace;
  const std::size_t n = std::min({tr.t_s.size(), tr.q_rad.size(), tr.q_ref_rad.size()});
  const std::vector<std::size_t> ks = drawnSamples(n);
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < kChainJoints; ++i) {
    const QString name = i < static_cast<int>(tr.joints.size())
                             ? QString::fromStdString(tr.joints[static_cast<std::size_t>(i)])
                             : QStringLiteral("joint %1").arg(i);
    QLineSeries* s = addLine(name, chart_style::solid(chart_style::jointColour(i), 1.3));
    QList<QPointF> points;
    points.reserve(static_cast<qsizetype>(ks.size()));
    for (std::size_t k : ks) {
      const double e = (tr.q_rad[k][i] - tr.q_ref_rad[k][i]) * kRadToDeg;
      if (!std::isfinite(e)) continue;
      points.append(QPointF(tr.t_s[k], e));
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    s->replace(points);
    error_.push_back(s);
  }
  setValueRange(lo, hi);
  markFall(sim.report);
}

SimCopChart::SimCopChart(const SimulationResult& sim, int axis, double duration_s,
                         double sole_length_m, double sole_width_m, QGraphicsItem* parent)
    : SimTimeChart(axis == 0 ? QStringLiteral("CoP along the stance sole (x, forward)")
                             : QStringLiteral("CoP across the stance sole (y, left)"),
                   axis == 0 ? QStringLiteral("CoP x (mm)") : QStringLiteral("CoP y (mm)"),
                   duration_s, parent) {
  const SimulationTrace& tr = sim.trace;
  const std::size_t n = std::min({tr.t_s.size(), tr.cop_sole_m.size(), tr.cop_planned_m.size()});
  const std::vector<std::size_t> ks = drawnSamples(n);
  std::vector<double> t, simulated, planned;
  for (std::size_t k : ks) {
    t.push_back(tr.t_s[k]);
    simulated.push_back(1000.0 * tr.cop_sole_m[k][axis]);
    planned.push_back(1000.0 * tr.cop_planned_m[k][axis]);
  }
  // The sole's edges: the plan keeps its CoP inside them.
  const double edge_lo = axis == 0 ? -1000.0 * sole_length_m : -500.0 * sole_width_m;
  const double edge_hi = axis == 0 ? 0.0 : 500.0 * sole_width_m;
  const QPen edge = chart_style::dashed(chart_style::sharedLimitColour(), 1.2);
  addLevel(QStringLiteral("sole edges"), edge_lo, edge);
  addLevel(QStringLiteral("sole edge"), edge_hi, edge, false);
  auto add = [this](const QString& name, const QPen& pen, bool legend) {
    return addLine(name, pen, legend);
  };
  const QPen plan = chart_style::dashed(QColor("#555555"), 1.8);
  std::vector<QLineSeries*> p = addRuns(t, planned, QStringLiteral("plan"), plan, add);
  planned_ = p.empty() ? nullptr : p.front();
  simulated_ = addRuns(t, simulated, QStringLiteral("MuJoCo"),
                       chart_style::solid(QColor("#1f77b4"), 1.6), add);
  double lo = edge_lo, hi = edge_hi;
  for (const std::vector<double>* v : {&simulated, &planned}) {
    for (double y : *v) {
      if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
    }
  }
  setValueRange(lo, hi);
  markFall(sim.report);
}

SimForceChart::SimForceChart(const SimulationResult& sim, double duration_s, double weight_N,
                             QGraphicsItem* parent)
    : SimTimeChart(QStringLiteral("Normal force on the stance sole"), QStringLiteral("force (N)"),
                   duration_s, parent) {
  const SimulationTrace& tr = sim.trace;
  const std::size_t n =
      std::min({tr.t_s.size(), tr.force_sole_N.size(), tr.force_planned_N.size()});
  const std::vector<std::size_t> ks = drawnSamples(n);
  addLevel(QStringLiteral("m g"), weight_N, chart_style::dashed(QColor("#999999"), 1.2));
  swing_ = addLine(QStringLiteral("swing sole"), chart_style::solid(QColor("#ff7f0e"), 1.1));
  planned_ = addLine(QStringLiteral("plan"), chart_style::dashed(QColor("#555555"), 1.8));
  simulated_ = addLine(QStringLiteral("MuJoCo"), chart_style::solid(QColor("#1f77b4"), 1.6));
  QList<QPointF> s, p, w;
  double lo = 0.0, hi = weight_N;
  auto put = [&](QList<QPointF>& line, double t, double v) {
    if (!std::isfinite(v)) return;
    line.append(QPointF(t, v));
    lo = std::min(lo, v), hi = std::max(hi, v);
  };
  for (std::size_t k : ks) {
    put(s, tr.t_s[k], tr.force_sole_N[k].z());
    put(p, tr.t_s[k], tr.force_planned_N[k].z());
    if (k < tr.swing_contact_force_N.size()) put(w, tr.t_s[k], tr.swing_contact_force_N[k]);
  }
  simulated_->replace(s);
  planned_->replace(p);
  swing_->replace(w);
  setValueRange(lo, hi);
  markFall(sim.report);
}

std::vector<std::pair<std::string, std::string>> renderSimulationPlots(
    const PreparedStudy& prepared, const SimulationResult& sim, const std::string& dir) {
  const double duration =
      sim.report.steps_requested * prepared.study().problem.timing.step_duration_s;
  const ContactSettings& contact = prepared.study().problem.contact;
  SimTrackingChart tracking(sim, duration);
  SimCopChart cop_x(sim, 0, duration, contact.sole_length_m, contact.sole_width_m);
  SimCopChart cop_y(sim, 1, duration, contact.sole_length_m, contact.sole_width_m);
  SimForceChart force(sim, duration, prepared.chain().totalMass_kg() * 9.81);
  const std::pair<const char*, QChart*> charts[] = {{"sim-tracking-error", &tracking},
                                                    {"sim-cop-x", &cop_x},
                                                    {"sim-cop-y", &cop_y},
                                                    {"sim-normal-force", &force}};
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& [name, chart] : charts) {
    for (ExportFormat f : {ExportFormat::Png, ExportFormat::Svg}) {
      ExportOptions o;
      o.title = QString::fromUtf8(name);
      const QByteArray bytes = renderChart(*chart, f, o);
      files.emplace_back(
          (std::filesystem::path(dir) / (std::string(name) + fileSuffix(f))).string(),
          bytes.toStdString());
    }
  }
  return files;
}

}  // namespace gs::ui
