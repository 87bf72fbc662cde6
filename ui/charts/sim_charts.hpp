#pragma once
// The charts of a simulation in MuJoCo (sim/simulation.hpp) over its whole time, 0 … N T_s
// (not one half step): the joints' tracking error, the stance foot's CoP in its sole against
// the plan's (x and y), and the normal force against the plan's. Each carries the time cursor
// (TimeChart) and, after a fall, a dashed line at its time. Long traces are thinned to about
// 4,000 points a line for drawing (the files keep every sample).

#include <string>
#include <utility>
#include <vector>

#include "run/prepared_study.hpp"
#include "sim/simulation.hpp"
#include "ui/charts/time_chart.hpp"

namespace gs::ui {

/// A TimeChart whose time axis spans a simulation (`duration_s`, ticks spaced for it).
class SimTimeChart : public TimeChart {
  Q_OBJECT
 public:
  /// The fall's dashed vertical line (null without a fall).
  QLineSeries* fallSeries() const { return fall_; }

 protected:
  SimTimeChart(const QString& title, const QString& value_title, double duration_s,
               QGraphicsItem* parent = nullptr);
  /// The dashed line at the fall's time, spanning the value axis (call after setValueRange).
  void markFall(const SimulationReport& report);

 private:
  QLineSeries* fall_ = nullptr;
};

/// q − q_ref (deg) of each leg joint, in its joint colour (chart_style::jointColour).
class SimTrackingChart : public SimTimeChart {
  Q_OBJECT
 public:
  SimTrackingChart(const SimulationResult& sim, double duration_s, QGraphicsItem* parent = nullptr);
  /// Joint i's (chain order) error line.
  QLineSeries* errorSeries(int i) const { return error_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<QLineSeries*> error_;
};

/// The stance foot's CoP along the sole's x (axis 0) or y (axis 1), in mm: MuJoCo's, split
/// where the foot carries no load, against the plan's (dashed); the sole's edges as levels
/// (x ∈ [−L, 0], y ∈ [−w/2, w/2]).
class SimCopChart : public SimTimeChart {
  Q_OBJECT
 public:
  SimCopChart(const SimulationResult& sim, int axis, double duration_s, double sole_length_m,
              double sole_width_m, QGraphicsItem* parent = nullptr);
  /// MuJoCo's CoP, one series per loaded run, in time order.
  const std::vector<QLineSeries*>& simulatedSeries() const { return simulated_; }
  QLineSeries* plannedSeries() const { return planned_; }

 private:
  std::vector<QLineSeries*> simulated_;
  QLineSeries* planned_ = nullptr;
};

/// The normal force on the stance sole (N), MuJoCo's against the plan's (dashed), the swing
/// sole's contact force (thin), and the weight m g as a level.
class SimForceChart : public SimTimeChart {
  Q_OBJECT
 public:
  SimForceChart(const SimulationResult& sim, double duration_s, double weight_N,
                QGraphicsItem* parent = nullptr);
  QLineSeries* simulatedSeries() const { return simulated_; }
  QLineSeries* plannedSeries() const { return planned_; }
  QLineSeries* swingSeries() const { return swing_; }

 private:
  QLineSeries *simulated_ = nullptr, *planned_ = nullptr, *swing_ = nullptr;
};

/// The four charts above for `sim`, a simulation of `prepared`'s gait, rendered as
/// sim-tracking-error, sim-cop-x, sim-cop-y and sim-normal-force, .png and .svg each, as
/// (path in `dir`, bytes): what `simulate --plots` writes (and the dialog's export names).
/// Writes nothing; needs a QApplication.
std::vector<std::pair<std::string, std::string>> renderSimulationPlots(
    const PreparedStudy& prepared, const SimulationResult& sim, const std::string& dir);

}  // namespace gs::ui
