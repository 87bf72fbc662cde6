#pragma once
// Live progress of a solve: J and the max constraint violation against the solver's iteration
// (both on log axes, so one early spike does not flatten the convergence), iterations whose
// J or violation is not finite marked and explained, with the iteration count, elapsed time
// and status. Reports are
// drawn in batches at most every kRedrawMs: a chart redraw costs tens of milliseconds in
// software rendering, and the solver reports up to two thousand iterations a second.

#include <QTimer>
#include <QWidget>

#include <vector>

#include "optim/solver.hpp"

class QLabel;
class QChart;
class QChartView;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
class QLogValueAxis;

namespace gs::ui {

class ProgressPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ProgressPanel(QWidget* parent = nullptr);
  void clear();
  /// Queues `r`; it is drawn within kRedrawMs (or at once by flush(), setStatus()).
  void addIteration(const IterationReport& r);
  /// Draws every queued report now.
  void flush();
  static constexpr int kRedrawMs = 100;
  void setStatus(const QString& status);
  /// The status line (the run's outcome in words, or what it is doing).
  QString status() const;
  /// The reports received since clear() (drawn or queued).
  int iterationsShown() const;
  QLineSeries* costSeries() const { return cost_; }
  QLineSeries* violationSeries() const { return violation_; }
  QChartView* chartView() const { return view_; }
  /// Iterations whose J or violation was not finite, marked ✗ at the top of the chart.
  QScatterSeries* nonFiniteSeries() const { return non_finite_; }
  QLogValueAxis* costAxis() const { return y_cost_; }
  /// The text beside the chart (last iteration, and the non-finite ones explained).
  QString summaryText() const;

 private:
  QLabel* summary_ = nullptr;
  QLabel* status_ = nullptr;
  QChartView* view_ = nullptr;
  QLineSeries* cost_ = nullptr;
  QLineSeries* violation_ = nullptr;
  QValueAxis* x_ = nullptr;
  QLogValueAxis* y_cost_ = nullptr;
  QScatterSeries* non_finite_ = nullptr;
  std::vector<int> non_finite_iterations_;
  QLogValueAxis* y_violation_ = nullptr;
  int reports_ = 0;
  std::vector<IterationReport> pending_;
  QTimer redraw_;
  double cost_min_ = 0, cost_max_ = 0, viol_min_ = 0, viol_max_ = 0;
  /// The log axes' bases and ranges for the curves and the plot's height (no label elided).
  void fitLogAxes();
  double fitted_height_px_ = -1;  ///< the plot height fitLogAxes last fitted
};

}  // namespace gs::ui
