#include "ui/charts/time_chart.hpp"

#include <QFontMetricsF>

#include "ui/charts/chart_style.hpp"

#include <QtCharts/QLegendMarker>

#include <algorithm>

namespace gs::ui {

namespace chart_style {
QPen solid(const QColor& colour, double width_px) {
  // Not cosmetic: a PNG rendered at 2x gets lines twice as wide, like its text.
  return QPen(colour, width_px, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
}
QPen dashed(const QColor& colour, double width_px) {
  QPen pen = solid(colour, width_px);
  pen.setStyle(Qt::DashLine);
  return pen;
}
QPen reference(const QColor& colour, double width_px) {
  QColor faded = colour;
  faded.setAlpha(170);
  QPen pen = solid(faded, width_px);
  pen.setStyle(Qt::DashDotLine);
  return pen;
}
QColor jointColour(int i) {
  // Tableau 10's first six hues (dark) and their lighter partners from Tableau 20, a bit
  // darkened so that they still read on white.
  static const char* const kDark[6] = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                       "#d62728", "#9467bd", "#8c564b"};
  static const char* const kLight[6] = {"#6fa8dc", "#f6b26b", "#7fc97f",
                                        "#ea7b7b", "#b39ddb", "#c49c94"};
  const int kind = std::min(i, 11 - i);  // chain order: i and 11 − i are the same joint kind
  return QColor(i < 6 ? kDark[kind] : kLight[kind]);
}
QColor cursorColour() {
  return QColor("#444444");
}
QColor sharedLimitColour() {
  return QColor("#666666");
}
}  // namespace chart_style

std::vector<QList<QPointF>> finiteRuns(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<QList<QPointF>> runs;
  bool open = false;
  for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k])) {
      open = false;
      continue;
    }
    if (!open) runs.emplace_back();
    open = true;
    runs.back().append(QPointF(x[k], y[k]));
  }
  return runs;
}

TimeChart::TimeChart(const QString& title, const QString& value_title, double step_duration_s,
                     QGraphicsItem* parent)
    : QChart(parent), step_duration_s_(step_duration_s) {
  applyChartStyle(*this, title, Qt::AlignRight);
  legend()->setShowToolTips(true);

  time_axis_ = new QValueAxis(this);
  time_axis_->setTitleText(QStringLiteral("t (s)"));
  time_axis_->setRange(0.0, step_duration_s_ > 0 ? step_duration_s_ : 1.0);
  time_axis_->setTickType(QValueAxis::TicksDynamic);
  time_axis_->setTickAnchor(0.0);
  time_axis_->setTickInterval(step_duration_s_ > 0.4 ? 0.1 : 0.05);
  time_axis_->setLabelFormat(QStringLiteral("%.2f"));
  time_axis_->setMinorTickCount(1);
  addAxis(time_axis_, Qt::AlignBottom);
  value_axis_ = new QValueAxis(this);
  value_axis_->setTitleText(value_title);
  value_axis_->setLabelFormat(QStringLiteral("%.3g"));
  addAxis(value_axis_, Qt::AlignLeft);

  cursor_ = addLine(QStringLiteral("time cursor"),
                    chart_style::solid(chart_style::cursorColour(), 1.2), false);
  cursor_->setVisible(false);
  connect(value_axis_, &QValueAxis::rangeChanged, this, [this] {
    updateCursor();
    fitValueTicks();  // a zoom or pan of the value axis
  });
  // Refitted from the event loop when the plot's height changed (new ticks change the
  // labels' width, which lays the chart out again: not from within that layout).
  connect(
      this, &QChart::plotAreaChanged, this,
      [this](const QRectF& area) {
        if (area.height() != fitted_height_px_) fitValueTicks();
      },
      Qt::QueuedConnection);
}

QLineSeries* TimeChart::addLine(const QString& name, const QPen& pen, bool in_legend) {
  auto* s = new QLineSeries(this);
  s->setName(name);
  s->setPen(pen);
  addSeries(s);
  s->attachAxis(time_axis_);
  s->attachAxis(value_axis_);
  if (!in_legend) {
    for (QLegendMarker* m : legend()->markers(s)) m->setVisible(false);
  }
  return s;
}

QLineSeries* TimeChart::addLevel(const QString& name, double value, const QPen& pen,
                                 bool in_legend) {
  QLineSeries* s = addLine(name, pen, in_legend);
  s->append(0.0, value);
  s->append(step_duration_s_, value);
  levels_.push_back(s);
  return s;
}

void TimeChart::setTimeSpan(double t_max_s) {
  const double T = step_duration_s_ > 0 ? step_duration_s_ : 1.0;
  const double span = std::isfinite(t_max_s) ? std::max(T, t_max_s) : T;
  time_axis_->setRange(0.0, span);
  for (QLineSeries* s : levels_) {
    if (s->count() == 2) s->replace(1, QPointF(span, s->at(1).y()));
  }
}

void TimeChart::setValueRange(double lo, double hi, bool pad_below) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -1, hi = 1;
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  const double pad = 0.05 * (hi - lo);
  value_axis_->setRange(pad_below ? lo - pad : lo, hi + pad);
  value_axis_->applyNiceNumbers();
  fitValueTicks();
  updateCursor();
}

void TimeChart::fitValueTicks() {
  // As many value ticks as the plot's height has room for (up to 10 intervals), each label a
  // line and a half apart, on a nice step (1, 2, 2.5 or 5 × 10^k) from 0: a squeezed chart gets fewer ticks
  // instead of labels Qt Charts elides to "…".
  const double height_px = plotArea().height();
  fitted_height_px_ = height_px;
  const double span = value_axis_->max() - value_axis_->min();
  if (!(height_px > 0) || !(span > 0) || !std::isfinite(span)) return;
  const double label_px = QFontMetricsF(value_axis_->labelsFont()).height();
  // (At most 10 intervals: a tall export reads better with a grid of 1, 2, 2.5 or 5 units.)
  const double intervals = std::clamp(std::floor(height_px / (1.5 * label_px)), 1.0, 10.0);
  const double raw = span / intervals;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * magnitude;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * magnitude >= raw * (1 - 1e-9)) {
      step = m * magnitude;
      break;
    }
  }
  // At least two labelled ticks: a smaller nice step while its labels still stand a line
  // apart (a flat curve in a short chart would otherwise read "0" alone).
  const double lo = value_axis_->min(), hi = value_axis_->max();
  auto labels = [&](double d) { return std::floor(hi / d) - std::ceil(lo / d) + 1; };
  while (labels(step) < 2) {
    const double lead = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double smaller = step * (lead > 4.9 ? 0.5 : lead > 2.4 ? 0.8 : 0.5);  // 5→2.5→2→1
    if (height_px * smaller / span < label_px) break;
    step = smaller;
  }
  if (value_axis_->tickType() != QValueAxis::TicksDynamic)
    value_axis_->setTickType(QValueAxis::TicksDynamic);
  if (value_axis_->tickAnchor() != 0.0) value_axis_->setTickAnchor(0.0);
  if (value_axis_->tickInterval() != step) value_axis_->setTickInterval(step);
}

void TimeChart::setCursorTime(double t_s) {
  cursor_t_s_ = std::isnan(t_s) ? t_s : std::clamp(t_s, 0.0, step_duration_s_);
  updateCursor();
}

void TimeChart::updateCursor() {
  if (std::isnan(cursor_t_s_)) {
    cursor_->setVisible(false);
    return;
  }
  cursor_->replace(
      QList<QPointF>{{cursor_t_s_, value_axis_->min()}, {cursor_t_s_, value_axis_->max()}});
  cursor_->setVisible(true);
  // A series shown again gets its legend marker back; the cursor has none.
  for (QLegendMarker* m : legend()->markers(cursor_)) m->setVisible(false);
}

}  // namespace gs::ui
