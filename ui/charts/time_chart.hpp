#pragma once
// The common shape of every chart over the half step's time: a time axis t (s) from 0 to
// T_s at the bottom, one value axis on the left, white background, legend on the right, and a
// vertical time cursor that the app moves with the 3D playback (hidden until set).

#include <QtCharts/QChart>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include <cmath>
#include <limits>
#include <vector>

namespace gs::ui {

class TimeChart : public QChart {
  Q_OBJECT
 public:
  /// Moves the cursor to t (s, clamped into [0, T_s]); NaN hides it.
  void setCursorTime(double t_s);
  /// The cursor's time (s); NaN while hidden.
  double cursorTime_s() const { return cursor_t_s_; }
  /// The cursor line: two points (t, y_min), (t, y_max) spanning the value axis.
  QLineSeries* cursorSeries() const { return cursor_; }
  QValueAxis* timeAxis() const { return time_axis_; }
  QValueAxis* valueAxis() const { return value_axis_; }
  double stepDuration_s() const { return step_duration_s_; }

 protected:
  /// `value_title` names the quantity with its unit, e.g. "q (rad)".
  TimeChart(const QString& title, const QString& value_title, double step_duration_s,
            QGraphicsItem* parent = nullptr);

  /// A line series attached to both axes, added to the chart.
  QLineSeries* addLine(const QString& name, const QPen& pen, bool in_legend = true);
  /// A horizontal line at `value` across the half step.
  QLineSeries* addLevel(const QString& name, double value, const QPen& pen, bool in_legend = true);
  /// The time axis spans [0, max(T_s, t_max_s)] (a reference run of a longer T_s overlaid;
  /// back to [0, T_s] for a shorter one), and every level line reaches its end.
  void setTimeSpan(double t_max_s);
  /// Sets the value axis to [lo, hi] padded by 5 % (below only if `pad_below`), on nice ticks,
  /// keeping the cursor spanning it.
  void setValueRange(double lo, double hi, bool pad_below = true);

 public:
  /// Spaces the value axis's ticks for the plot's height (called when the plot area or the
  /// value range changes): at least a line and a half between labels, never elided.
  void fitValueTicks();

 protected:
 private:
  void updateCursor();

  double step_duration_s_ = 0.0;
  double fitted_height_px_ = -1;  ///< the plot height fitValueTicks last spaced ticks for
  double cursor_t_s_ = std::numeric_limits<double>::quiet_NaN();
  QValueAxis* time_axis_ = nullptr;
  QValueAxis* value_axis_ = nullptr;
  QLineSeries* cursor_ = nullptr;
  std::vector<QLineSeries*> levels_;  ///< addLevel's lines (owned by the chart)
};

/// Pens and colours shared by the charts, so a report's figures match.
namespace chart_style {
/// A line `width_px` logical pixels wide (scaled with the rendering, like the text).
QPen solid(const QColor& colour, double width_px = 1.6);
/// The same, dashed: limits, reference levels.
QPen dashed(const QColor& colour, double width_px = 1.2);
/// The colour of joint i in chain order: one hue per joint kind (ankle roll, ankle pitch,
/// knee, hip pitch, hip roll, hip yaw), dark on the stance leg (i < 6), light on the swing leg.
QColor jointColour(int i);
QColor cursorColour();
/// A limit line several joints share.
QColor sharedLimitColour();
/// A pinned reference run's line: dash-dot (limits are dashed), thinner, the colour faded.
QPen reference(const QColor& colour, double width_px = 1.3);
}  // namespace chart_style

/// Non-finite samples split a line: the finite runs of (x[k], y[k]), each at least one point.
std::vector<QList<QPointF>> finiteRuns(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace gs::ui
