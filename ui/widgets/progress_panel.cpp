#include "ui/widgets/progress_panel.hpp"

#include <QChart>
#include <QChartView>
#include <QColor>
#include <QFontMetricsF>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace gs::ui {

ProgressPanel::ProgressPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  auto* text = new QVBoxLayout;
  summary_ = new QLabel(tr("No run yet"), this);
  summary_->setWordWrap(true);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  text->addWidget(summary_);
  text->addWidget(status_);
  text->addStretch(1);
  auto* text_box = new QWidget(this);
  text_box->setLayout(text);
  text_box->setFixedWidth(380);
  layout->addWidget(text_box);
  auto* chart = new QChart;
  // No title and no legend: the axes' titles, in their series' colours, say what is what,
  // which leaves the height of a dock to the curves.
  chart->legend()->hide();
  chart->setMargins(QMargins(4, 4, 4, 4));
  cost_ = new QLineSeries(chart);
  cost_->setName(tr("J_Γ (N² m s)"));
  violation_ = new QLineSeries(chart);
  violation_->setName(tr("max constraint violation"));
  chart->addSeries(cost_);
  chart->addSeries(violation_);
  x_ = new QValueAxis(chart);
  x_->setTitleText(tr("iteration"));
  x_->setLabelFormat("%d");
  non_finite_ = new QScatterSeries(chart);
  non_finite_->setName(tr("J or violation not finite"));
  non_finite_->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
  non_finite_->setMarkerSize(7);
  non_finite_->setColor(QColor(0xb3, 0x26, 0x1e));
  non_finite_->setBorderColor(QColor(0xb3, 0x26, 0x1e));
  chart->addSeries(non_finite_);
  y_cost_ = new QLogValueAxis(chart);
  y_cost_->setTitleText(tr("J_Γ (N² m s)"));
  y_cost_->setLabelFormat("%g");
  y_cost_->setBase(10);
  y_violation_ = new QLogValueAxis(chart);
  y_violation_->setTitleText(tr("violation"));
  y_violation_->setLabelFormat("%g");
  y_violation_->setBase(
      1000);  // a label every three decades: one per decade crowds a dock-sized axis
  chart->addAxis(x_, Qt::AlignBottom);
  chart->addAxis(y_cost_, Qt::AlignLeft);
  chart->addAxis(y_violation_, Qt::AlignRight);
  cost_->attachAxis(x_);
  cost_->attachAxis(y_cost_);
  violation_->attachAxis(x_);
  violation_->attachAxis(y_violation_);
  non_finite_->attachAxis(x_);
  non_finite_->attachAxis(y_violation_);
  y_cost_->setTitleBrush(cost_->color());
  y_cost_->setLabelsColor(cost_->color());
  y_violation_->setTitleBrush(violation_->color());
  y_violation_->setLabelsColor(violation_->color());
  view_ = new QChartView(chart, this);
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setMinimumHeight(140);
  // A new plot height may call for another base: refitted from the event loop (a range set
  // inside the chart's own layout would lay it out again from within), and only when the
  // height changed (a new base changes the labels' width, not the height).
  connect(
      chart, &QChart::plotAreaChanged, this,
      [this](const QRectF& area) {
        if (area.height() != fitted_height_px_) fitLogAxes();
      },
      Qt::QueuedConnection);
  layout->addWidget(view_, 1);
  redraw_.setSingleShot(true);
  redraw_.setInterval(kRedrawMs);
  connect(&redraw_, &QTimer::timeout, this, &ProgressPanel::flush);
  clear();
}

void ProgressPanel::clear() {
  redraw_.stop();
  pending_.clear();
  cost_->clear();
  violation_->clear();
  non_finite_->clear();
  non_finite_iterations_.clear();
  reports_ = 0;
  x_->setRange(0, 10);
  y_cost_->setBase(10);  // a run may have chosen coarser bases for its span
  y_violation_->setBase(1000);
  y_cost_->setRange(0.1, 100);
  y_violation_->setRange(1e-12, 1);
  cost_min_ = viol_min_ = std::numeric_limits<double>::infinity();
  cost_max_ = viol_max_ = -std::numeric_limits<double>::infinity();
  summary_->setText(tr("No run yet"));
  status_->clear();
}

void ProgressPanel::fitLogAxes() {
  // A log axis labels each power of its base. The base is the fewest decades per label
  // (1 for J, 3 for the violation, then more) whose labels stand a line and a half apart in
  // the plot's height, so that none is elided; the range is whole labels around the curve.
  const double height_px = view_ ? view_->chart()->plotArea().height() : 0.0;
  fitted_height_px_ = height_px;
  const double label_px = QFontMetricsF(y_cost_->labelsFont()).height();
  const double room = height_px > 0 ? std::max(1.0, std::floor(height_px / (1.5 * label_px))) : 4;
  auto fit = [&](QLogValueAxis* axis, double lo_v, double hi_v, std::initializer_list<int> steps) {
    if (!(lo_v > 0) || !(hi_v >= lo_v) || !std::isfinite(hi_v)) return;
    int step = 1;
    double lo = 0, hi = 0;
    for (int s : steps) {
      step = s;
      lo = s * std::floor(std::log10(lo_v) / s);
      hi = s * std::ceil(std::log10(hi_v) / s + 1e-9);
      if (hi - lo < s) lo -= s;  // at least two labels
      if ((hi - lo) / s <= room) break;
    }
    const double base = std::pow(10.0, step);
    if (axis->base() != base) axis->setBase(base);
    axis->setRange(std::pow(10.0, lo), std::pow(10.0, hi));
  };
  if (std::isfinite(cost_min_)) fit(y_cost_, cost_min_, cost_max_, {1, 2, 3, 4, 6, 12});
  if (std::isfinite(viol_min_)) fit(y_violation_, viol_min_, viol_max_, {3, 6, 9, 12, 18});
  // The non-finite iterations along the top of the chart (whatever its range now is).
  if (!non_finite_iterations_.empty()) {
    QList<QPointF> marks;
    for (int it : non_finite_iterations_) marks.append(QPointF(it, y_violation_->max()));
    non_finite_->replace(marks);
  }
}

int ProgressPanel::iterationsShown() const {
  return reports_;
}

void ProgressPanel::addIteration(const IterationReport& r) {
  ++reports_;
  pending_.push_back(r);
  if (!redraw_.isActive()) redraw_.start();
}

void ProgressPanel::flush() {
  redraw_.stop();
  if (pending_.empty()) return;
  QList<QPointF> cost, violation;
  for (const IterationReport& r : pending_) {
    if (!std::isfinite(r.cost_J) || !std::isfinite(r.max_violation))
      non_finite_iterations_.push_back(r.iteration);
    if (std::isfinite(r.cost_J)) {
      const double j = std::max(r.cost_J, 1e-12);  // a log axis: J = 0 shown at 1e-12
      cost.append(QPointF(r.iteration, j));
      cost_min_ = std::min(cost_min_, j);
      cost_max_ = std::max(cost_max_, j);
    }
    if (std::isfinite(r.max_violation)) {
      const double v = std::max(r.max_violation, 1e-16);  // a log axis: zero shown at 1e-16
      violation.append(QPointF(r.iteration, v));
      viol_min_ = std::min(viol_min_, v);
      viol_max_ = std::max(viol_max_, v);
    }
  }
  // One append per series and one range change per axis: each is a relayout of the chart.
  if (!cost.isEmpty()) cost_->append(cost);
  if (!violation.isEmpty()) violation_->append(violation);
  fitLogAxes();
  const IterationReport& r = pending_.back();
  x_->setRange(0, std::max(10, r.iteration));
  auto shown = [](double x, char format, int digits) {
    return std::isfinite(x) ? QString::number(x, format, digits) : tr("not finite");
  };
  QString text = tr("iteration %1 · %2 evaluations<br>J_Γ %3 · max violation %4 (this "
                    "iterate; the result shows the point returned)<br>%5 s")
                     .arg(r.iteration)
                     .arg(r.evaluation)
                     .arg(shown(r.cost_J, 'g', 8))
                     .arg(shown(r.max_violation, 'e', 2))
                     .arg(r.elapsed_s, 0, 'f', 2);
  if (!non_finite_iterations_.empty()) {
    QStringList its;
    for (std::size_t k = 0; k < non_finite_iterations_.size() && k < 5; ++k)
      its << QString::number(non_finite_iterations_[k]);
    if (non_finite_iterations_.size() > 5) its << QStringLiteral("…");
    const std::size_t n = non_finite_iterations_.size();
    text += tr("<br><span style=\"color:#b3261e\">■</span> %1 (%2) tried a point whose J or "
               "violation is not finite (a pose the double support cannot reach, say); the "
               "solver steps back from such points.")
                .arg(n == 1 ? tr("1 iteration") : tr("%1 iterations").arg(n), its.join(", "));
  }
  summary_->setText(text);
  pending_.clear();
}

void ProgressPanel::setStatus(const QString& status) {
  flush();  // the status ends or starts a run: the curves show everything up to it
  status_->setText(status);
}

QString ProgressPanel::summaryText() const {
  return summary_->text();
}

QString ProgressPanel::status() const {
  return status_->text();
}

}  // namespace gs::ui
