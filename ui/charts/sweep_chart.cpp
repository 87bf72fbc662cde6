#include "ui/charts/sweep_chart.hpp"

#include "ui/charts/chart_style.hpp"

#include <QtCharts/QLegendMarker>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ui/charts/time_chart.hpp"

namespace gs::ui {

const SweepPoint& SweepChart::pointAt(const SweepResult& sw, int index) {
  const auto n = static_cast<int>(sw.points.size()), m = static_cast<int>(sw.refinement.size());
  if (index < 0 || index >= n + m) {
    throw std::out_of_range("sweep point index " + std::to_string(index) + ": expected 0 … " +
                            std::to_string(n + m - 1));
  }
  return index < n ? sw.points[static_cast<std::size_t>(index)]
                   : sw.refinement[static_cast<std::size_t>(index - n)];
}

QScatterSeries* SweepChart::addScatter(const QString& name, QScatterSeries::MarkerShape shape,
                                       const QColor& colour, bool filled) {
  auto* s = new QScatterSeries(this);
  s->setName(name);
  s->setMarkerShape(shape);
  s->setMarkerSize(shape == QScatterSeries::MarkerShapeCircle ? 10.0 : 12.0);
  s->setColor(filled ? colour : QColor(Qt::white));
  s->setBorderColor(colour);
  s->setPen(QPen(colour, filled ? 1.0 : 1.8));
  addSeries(s);
  s->attachAxis(speed_axis_);
  s->attachAxis(cost_axis_);
  indices_.emplace_back(s, std::vector<int>());
  connect(s, &QScatterSeries::clicked, this, [this, s](const QPointF& p) { onClicked(s, p); });
  return s;
}

SweepChart::SweepChart(const SweepResult& sw, QGraphicsItem* parent) : QChart(parent) {
  applyChartStyle(*this, QStringLiteral("Optimal cost J against imposed speed"), Qt::AlignBottom);

  speed_axis_ = new QValueAxis(this);
  speed_axis_->setTitleText(QStringLiteral("imposed speed v = d / T_s (m/s)"));
  speed_axis_->setLabelFormat(QStringLiteral("%.3g"));
  addAxis(speed_axis_, Qt::AlignBottom);
  cost_axis_ = new QValueAxis(this);
  cost_axis_->setTitleText(QStringLiteral("J = (1/d) ∫ ΓᵀΓ dt (N² m s)"));
  cost_axis_->setLabelFormat(QStringLiteral("%.3g"));
  addAxis(cost_axis_, Qt::AlignLeft);

  const QColor grid_colour("#1f77b4"), refine_colour("#d62728");
  line_ = new QLineSeries(this);
  line_->setName(QStringLiteral("feasible grid points"));
  line_->setPen(chart_style::solid(grid_colour, 1.4));
  addSeries(line_);
  line_->attachAxis(speed_axis_);
  line_->attachAxis(cost_axis_);
  for (QLegendMarker* m : legend()->markers(line_)) m->setVisible(false);
  // Lines go in before the markers: an item added later is on top and takes the clicks.
  if (std::isfinite(sw.largest_feasible_speed_mps)) {
    largest_ = new QLineSeries(this);
    largest_->setName(QStringLiteral("largest feasible speed %1 m/s")
                          .arg(sw.largest_feasible_speed_mps, 0, 'f', 4));
    largest_->setPen(chart_style::dashed(QColor("#555555"), 1.4));
    addSeries(largest_);
    largest_->attachAxis(speed_axis_);
    largest_->attachAxis(cost_axis_);
  }
  grid_ok_ = addScatter(QStringLiteral("grid, feasible"), QScatterSeries::MarkerShapeCircle,
                        grid_colour, true);
  grid_bad_ = addScatter(QStringLiteral("grid, infeasible"), QScatterSeries::MarkerShapeCircle,
                         grid_colour, false);
  refine_ok_ = addScatter(QStringLiteral("refinement, feasible"),
                          QScatterSeries::MarkerShapeRotatedRectangle, refine_colour, true);
  refine_bad_ = addScatter(QStringLiteral("refinement, infeasible"),
                           QScatterSeries::MarkerShapeRotatedRectangle, refine_colour, false);

  double v_lo = std::numeric_limits<double>::infinity(), v_hi = -v_lo, j_lo = v_lo, j_hi = -v_lo;
  auto add = [&](const SweepPoint& p, int index, bool refinement) {
    const GaitEvaluation& ev = p.result.evaluation;
    if (ev.step.t_s.empty() || !std::isfinite(ev.cost_J) || !std::isfinite(p.speed_mps)) return;
    QScatterSeries* s =
        refinement ? (p.feasible ? refine_ok_ : refine_bad_) : (p.feasible ? grid_ok_ : grid_bad_);
    s->append(p.speed_mps, ev.cost_J);
    for (auto& [series, idx] : indices_) {
      if (series == s) idx.push_back(index);
    }
    if (!refinement && p.feasible) line_->append(p.speed_mps, ev.cost_J);
    v_lo = std::min(v_lo, p.speed_mps), v_hi = std::max(v_hi, p.speed_mps);
    j_lo = std::min(j_lo, ev.cost_J), j_hi = std::max(j_hi, ev.cost_J);
  };
  int index = 0;
  for (const SweepPoint& p : sw.points) add(p, index++, false);
  for (const SweepPoint& p : sw.refinement) add(p, index++, true);
  // The grid is in speed order; the line must be too.
  QList<QPointF> line = line_->points();
  std::sort(line.begin(), line.end(),
            [](const QPointF& a, const QPointF& b) { return a.x() < b.x(); });
  line_->replace(line);

  if (!(v_lo <= v_hi)) v_lo = 0, v_hi = 1, j_lo = 0, j_hi = 1;
  if (v_hi - v_lo < 1e-12) v_lo -= 0.05, v_hi += 0.05;
  if (j_hi - j_lo < 1e-12) j_lo -= 0.5, j_hi += 0.5;
  const double pv = 0.05 * (v_hi - v_lo), pj = 0.08 * (j_hi - j_lo);
  speed_axis_->setRange(v_lo - pv, v_hi + pv);
  cost_axis_->setRange(std::max(0.0, j_lo - pj), j_hi + pj);
  speed_axis_->applyNiceNumbers();
  cost_axis_->applyNiceNumbers();

  if (largest_ != nullptr) {
    largest_->append(sw.largest_feasible_speed_mps, cost_axis_->min());
    largest_->append(sw.largest_feasible_speed_mps, cost_axis_->max());
  }
  // Empty series have no business in the legend.
  for (QScatterSeries* s : {grid_ok_, grid_bad_, refine_ok_, refine_bad_}) {
    if (s->count() == 0) {
      for (QLegendMarker* m : legend()->markers(s)) m->setVisible(false);
    }
  }
}

int SweepChart::indexOf(const QScatterSeries* series, int point_index) const {
  for (const auto& [s, idx] : indices_) {
    if (s == series && point_index >= 0 && point_index < static_cast<int>(idx.size())) {
      return idx[static_cast<std::size_t>(point_index)];
    }
  }
  return -1;
}

void SweepChart::onClicked(QScatterSeries* series, const QPointF& point) {
  // Qt reports the clicked point's value: find it (the nearest, in screen terms) in the series.
  const QList<QPointF> pts = series->points();
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  const QPointF at = mapToPosition(point, series);
  for (int i = 0; i < pts.size(); ++i) {
    const QPointF q = mapToPosition(pts[i], series) - at;
    const double dist = q.x() * q.x() + q.y() * q.y();
    if (dist < best_d) best_d = dist, best = i;
  }
  const int index = indexOf(series, best);
  if (index >= 0) Q_EMIT pointClicked(index);
}

}  // namespace gs::ui
