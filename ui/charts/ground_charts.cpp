#include "ui/charts/ground_charts.hpp"

#include <QtCharts/QLegendMarker>

#include <algorithm>

namespace gs::ui {
namespace {

QList<QPointF> component(const GaitViewData& d, int axis) {
  QList<QPointF> points;
  const std::size_t n = std::min(d.t_s.size(), d.force_S_N.size());
  points.reserve(static_cast<qsizetype>(n));
  for (std::size_t k = 0; k < n; ++k) points.append(QPointF(d.t_s[k], d.force_S_N[k](axis)));
  return points;
}

}  // namespace

GroundForceChart::GroundForceChart(const GaitViewData& d, QGraphicsItem* parent)
    : TimeChart(QStringLiteral("Ground reaction force on the stance foot (in %1)")
                    .arg(d.stance_sole.empty() ? QStringLiteral("S")
                                               : QString::fromStdString(d.stance_sole)),
                QStringLiteral("force (N)"), d.step_duration_s, parent) {
  fx_ = addLine(QStringLiteral("F_x (forward)"), chart_style::solid(QColor("#2ca02c"), 1.2));
  fy_ = addLine(QStringLiteral("F_y (left)"), chart_style::solid(QColor("#ff7f0e"), 1.2));
  normal_ = addLine(QStringLiteral("F_z (normal)"), chart_style::solid(QColor("#1f77b4"), 2.0));
  weight_ = addLevel(QStringLiteral("weight m g = %1 N").arg(d.weight_N, 0, 'f', 2), d.weight_N,
                     chart_style::dashed(QColor("#555555"), 1.4));
  fx_->replace(component(d, 0));
  fy_->replace(component(d, 1));
  normal_->replace(component(d, 2));
  weight_N_ = d.weight_N;
  fitValueAxis();
}

void GroundForceChart::setReference(const GaitViewData& ref) {
  if (reference_normal_) {
    removeSeries(reference_normal_);
    delete reference_normal_;
  }
  reference_normal_ = addLine(QStringLiteral("F_z of the reference"),
                              chart_style::reference(QColor("#1f77b4"), 1.6));
  reference_normal_->replace(component(ref, 2));
  setTimeSpan(ref.t_s.empty() ? 0.0 : ref.t_s.back());
  fitValueAxis();
}

void GroundForceChart::fitValueAxis() {
  double lo = std::min(0.0, weight_N_), hi = std::max(0.0, weight_N_);
  for (QLineSeries* s : {fx_, fy_, normal_, reference_normal_}) {
    if (s == nullptr) continue;
    for (const QPointF& p : s->points()) {
      if (std::isfinite(p.y())) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    }
  }
  setValueRange(lo, hi);
}

FrictionChart::FrictionChart(const GaitViewData& d, QGraphicsItem* parent)
    : TimeChart(QStringLiteral("Friction ratio |F_t| / F_n"), QStringLiteral("|F_t| / F_n (1)"),
                d.step_duration_s, parent) {
  std::vector<double> ratio(d.force_S_N.size());
  for (std::size_t k = 0; k < ratio.size(); ++k) ratio[k] = d.frictionRatio(k);
  double hi = d.friction_coefficient;
  const QPen pen = chart_style::solid(QColor("#1f77b4"), 2.0);
  for (const QList<QPointF>& run : finiteRuns(d.t_s, ratio)) {
    QLineSeries* s = addLine(QStringLiteral("|F_t| / F_n"), pen, ratio_.empty());
    s->replace(run);
    for (const QPointF& p : run) hi = std::max(hi, p.y());
    ratio_.push_back(s);
  }
  mu_ =
      addLevel(QStringLiteral("friction coefficient μ = %1").arg(d.friction_coefficient, 0, 'g', 3),
               d.friction_coefficient, chart_style::dashed(QColor("#d62728"), 1.4));
  setValueRange(0.0, hi, false);  // the ratio is ≥ 0: the axis starts at 0
}

}  // namespace gs::ui
