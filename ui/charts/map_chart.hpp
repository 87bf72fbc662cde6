#pragma once
// A design map's chart (issue #16): one metric (J, the largest feasible speed, a joint's peak
// torque fraction, …) over the map's one or two varied settings.
//   1-D: the metric against the setting; feasible points filled and joined, infeasible ones
//        hollow, points without a value crossed at the bottom of the plot.
//   2-D: a heat map, one cell per grid point (first axis across, second upwards), coloured by
//        a perceptually uniform map (viridis) with a colour bar; infeasible cells hatched one
//        way, cells without a value (not posed, not solved) the other way, still-pending cells
//        blank; the feasibility boundary drawn along the cell edges between feasible and
//        infeasible cells.
// The chart draws from MapChartData, which does not depend on the map file: the app can fill
// it point by point as a map runs; mapChartData() builds it from a map.json document. The
// painting is a free function on a QPainter (as the CoP view's) so the same picture goes to
// the widget, to PNG and to SVG.

#include <QByteArray>
#include <QPainter>
#include <QString>
#include <QWidget>

#include <nlohmann/json_fwd.hpp>

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ui/charts/chart_export.hpp"

namespace gs::ui {

/// A map point's state as the chart sees it.
enum class MapPointState {
  Pending,   ///< not solved yet (a map still running): drawn blank
  NotPosed,  ///< could not be posed or has no value for the metric: hatched "no value"
  Solved,    ///< solved: coloured by its value if feasible, hatched "infeasible" if not
};

struct MapChartAxis {
  std::string key;             ///< the map's key, "contact.sole_length_m"
  QString title;               ///< its axis title with its unit (mapAxisTitle(key))
  std::vector<double> values;  ///< the grid values, increasing
};

struct MapChartPoint {
  double value = std::numeric_limits<double>::quiet_NaN();  ///< the metric; NaN: none
  bool feasible = false;
  MapPointState state = MapPointState::Pending;
  QString status;  ///< the solve's status ("converged", "not posed", …), for a tooltip
  /// The value is a lower bound: the largest feasible speed at the top of the speed grid
  /// (no infeasible speed above it was found). Drawn with an upward triangle.
  bool lower_bound = false;
};

struct MapChartData {
  std::vector<MapChartAxis> axes;     ///< one or two
  std::vector<MapChartPoint> points;  ///< the first axis varying fastest, as in map.json
  std::string metric;                 ///< the metric's name ("cost_J_N2ms")
  QString title;                      ///< the chart's title ("Optimal cost J")
  QString metric_label;               ///< the value's label with its unit ("J (N² m s)")

  /// Points across (the first axis) and up (the second axis; 1 for a 1-D map).
  int columns() const;
  int rows() const;
  /// The point at column i, row j (i + columns() · j).
  int pointIndex(int column, int row) const { return column + columns() * row; }
  /// A point counts as feasible on the chart: solved, feasible and with a finite value.
  bool drawnFeasible(int index) const;
  /// Throws std::invalid_argument unless there are one or two axes, each with values, and one
  /// point per grid point.
  void check() const;
};

/// A point's figures in words, one per line, for a tooltip: each setting with its value, the
/// metric with its value ("none" without one), and its status and feasibility ("not solved
/// yet" for a pending point). Throws std::out_of_range for a bad index.
QString describeMapPoint(const MapChartData& data, int index);

/// An empty chart for the axes (every point Pending), to fill as points finish.
MapChartData pendingMapChartData(std::vector<MapChartAxis> axes, const std::string& metric);

/// The axis title of a map key, with its unit: "contact.sole_length_m" → "sole length (m)",
/// "joints.*.velocity_radps" → "velocity limit, all joints (rad/s)"; a key it does not know
/// is shown as the key itself (its unit, when its name ends in one, added in brackets).
QString mapAxisTitle(const std::string& key);

/// The metric names mapChartData takes, for messages: cost_J_N2ms, largest_feasible_speed_mps,
/// max_torque_fraction, max_torque_fraction:<joint>, max_rate_fraction,
/// max_rate_fraction:<joint>, half_step_length_m, min_cop_margin_m.
std::vector<std::string> mapMetricNames();
/// Throws std::invalid_argument naming `metric` and the valid ones if it is not one of
/// mapMetricNames() (a <joint> must be one of `joints`), or if it is the largest feasible
/// speed and the map has none (`has_max_speed` false).
void checkMapMetric(const std::string& metric, const std::vector<std::string>& joints,
                    bool has_max_speed);
/// The chart of `metric` for a map.json document (format gaitstudio.map, version 1). Throws
/// std::invalid_argument for a bad metric (checkMapMetric) or a document that is not a map.
/// The largest feasible speed's points are feasible when the speed sweep found one, and a
/// lower bound when the sweep found no infeasible speed above it.
MapChartData mapChartData(const nlohmann::json& map, const std::string& metric);

/// One segment of the feasibility boundary, on the lattice of cell corners: cell (i, j) spans
/// [i, i + 1] x [j, j + 1]. A vertical segment has x0 == x1.
struct MapEdge {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool operator==(const MapEdge&) const = default;
};
/// The edges between a feasible cell and a solved infeasible neighbour (along either axis):
/// first the vertical ones (by column, then row), then the horizontal ones (by row, then
/// column). A 1-D map is one row: its chart draws each vertical edge as a dashed line half-way
/// between the two settings.
std::vector<MapEdge> feasibilityBoundary(const MapChartData& data);

/// Where paintMapChart puts things in `target` (the painter's coordinates).
struct MapChartGeometry {
  QRectF title_px, legend_px;             ///< the bands of the title (top) and the legend (bottom)
  QRectF plot_px;                         ///< the cells (2-D) or the plot area (1-D)
  QRectF colour_bar_px;                   ///< 2-D only
  double value_lo = 0.0, value_hi = 1.0;  ///< the colour bar's (2-D) or value axis's range
  double setting_lo = 0.0, setting_hi = 1.0;  ///< 1-D: the setting axis's drawn range
  int columns = 0, rows = 0;
  bool two_d = false;
  /// 2-D: cell (i, j)'s rectangle (row 0 at the bottom).
  QRectF cellRect(int column, int row) const;
  /// 1-D: where a value is drawn.
  QPointF pointPosition(double setting, double value) const;
  /// The point under `p`: 2-D the cell it is in, 1-D the point whose column band (half-way
  /// to its neighbours) holds p.x(), inside the plot area; nothing outside.
  std::optional<int> pointAt(const QPointF& p, const MapChartData& data) const;
};
MapChartGeometry mapChartGeometry(const MapChartData& data, const QRectF& target);

/// The viridis colour of t ∈ [0, 1] (clamped).
QColor viridis(double t);

/// Paints the chart into `target`, white background included. `highlight`: a point drawn
/// with a frame (the hovered one).
void paintMapChart(QPainter& painter, const QRectF& target, const MapChartData& data,
                   std::optional<int> highlight = std::nullopt);

/// The chart's picture (renderToBytes); options.size_px 960 x 600 unless told.
QByteArray renderMapChart(const MapChartData& data, ExportFormat format,
                          const ExportOptions& options = {});

/// The file stem of a metric's plot: "map-cost_J_N2ms", "map-max_torque_fraction-r_knee"
/// (characters other than letters, digits, '_', '.' and '-' replaced by '_').
std::string mapPlotStem(const std::string& metric);
/// For each metric, mapPlotStem(metric) + ".png" and ".svg" in `dir`, as (path, bytes);
/// writes nothing. Throws std::invalid_argument for a bad metric.
std::vector<std::pair<std::string, std::string>> renderMapPlots(
    const nlohmann::json& map, const std::vector<std::string>& metrics, const std::string& dir);

/// The chart on screen. Set the data whole, or one point at a time as a map runs.
class MapChart : public QWidget {
  Q_OBJECT
 public:
  explicit MapChart(QWidget* parent = nullptr);

  void setData(MapChartData data);
  const MapChartData& data() const { return data_; }
  /// Sets point `index` (throws std::out_of_range) and repaints.
  void setPoint(int index, const MapChartPoint& point);
  /// The point under a position in the widget, if any.
  std::optional<int> pointAt(const QPoint& position) const;
  /// The chart as it would be drawn at options.size_px, to a file's bytes.
  QByteArray render(ExportFormat format, const ExportOptions& options = {}) const;
  QSize sizeHint() const override { return {960, 600}; }
  QSize minimumSizeHint() const override { return {360, 240}; }

 Q_SIGNALS:
  /// A point was clicked (pressed and released on the same point).
  void pointClicked(int index);
  /// The mouse moved onto another point (−1: off every point); the widget's tooltip is then
  /// that point's describeMapPoint.
  void pointHovered(int index);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  MapChartData data_;
  std::optional<int> pressed_, hovered_;
};

}  // namespace gs::ui
