#pragma once
// The paper's Fig. 8: the optimal cost J (N² m s) against the imposed speed v (m/s) of a
// speed sweep. Grid points feasible (filled circles, joined by a line) or not (hollow
// circles); the refinement's points past the last feasible speed feasible (filled diamonds) or
// not (hollow diamonds); the largest feasible speed as a dashed vertical line. Points without
// an evaluated solution (no J) are not drawn. Clicking a point emits its index.

#include <QtCharts/QChart>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>

#include <vector>

#include "run/sweep.hpp"

namespace gs::ui {

class SweepChart : public QChart {
  Q_OBJECT
 public:
  /// Point indices run over the grid first, then the refinement: index i < points.size() is
  /// points[i], else refinement[i − points.size()] (sweep.csv's row order).
  explicit SweepChart(const SweepResult& sweep, QGraphicsItem* parent = nullptr);

  /// The sweep point of index `index` (see above); throws std::out_of_range.
  static const SweepPoint& pointAt(const SweepResult& sweep, int index);

  QScatterSeries* feasibleGridSeries() const { return grid_ok_; }
  QScatterSeries* infeasibleGridSeries() const { return grid_bad_; }
  QScatterSeries* feasibleRefinementSeries() const { return refine_ok_; }
  QScatterSeries* infeasibleRefinementSeries() const { return refine_bad_; }
  /// The feasible grid points joined in speed order.
  QLineSeries* feasibleLine() const { return line_; }
  /// Vertical at the largest feasible speed; nullptr if none is feasible.
  QLineSeries* largestFeasibleSpeedSeries() const { return largest_; }
  QValueAxis* speedAxis() const { return speed_axis_; }
  QValueAxis* costAxis() const { return cost_axis_; }
  /// The index of the point drawn at the `point_index`-th point of `series`; −1 if none.
  int indexOf(const QScatterSeries* series, int point_index) const;

 Q_SIGNALS:
  /// A drawn point was clicked: its index (see above).
  void pointClicked(int index);

 private:
  QScatterSeries* addScatter(const QString& name, QScatterSeries::MarkerShape shape,
                             const QColor& colour, bool filled);
  void onClicked(QScatterSeries* series, const QPointF& point);

  QValueAxis *speed_axis_ = nullptr, *cost_axis_ = nullptr;
  QScatterSeries *grid_ok_ = nullptr, *grid_bad_ = nullptr, *refine_ok_ = nullptr,
                 *refine_bad_ = nullptr;
  QLineSeries *line_ = nullptr, *largest_ = nullptr;
  /// For each scatter series (by pointer), the sweep index of each of its points.
  std::vector<std::pair<const QScatterSeries*, std::vector<int>>> indices_;
};

}  // namespace gs::ui
