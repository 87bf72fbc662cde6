#pragma once
// The view of a TimeChart as an instrument, as in PlotJuggler: a click moves the time cursor
// (every chart, the CoP and the 3D view follow), the hover shows the values under the mouse,
// the wheel zooms the time axis about the mouse (Shift: the value axis), a left drag zooms to
// its box, a middle or right drag pans, a double-click goes back to the whole half step, and
// a right-click offers the chart alone as PNG or SVG.

#include <QChartView>
#include <QPoint>

class QRubberBand;

namespace gs::ui {

class TimeChart;

class TimeChartView : public QChartView {
  Q_OBJECT
 public:
  explicit TimeChartView(QWidget* parent = nullptr);

  /// The shown chart as a TimeChart (null for an empty chart).
  TimeChart* timeChart() const;
  /// "t = 0.231 s · r_knee 0.424 rad · l_knee 0.118 rad …": the shown series' values at the
  /// time under `pos` (view coordinates), nearest sample of each; empty outside the plot.
  QString readoutAt(const QPointF& pos) const;
  /// Zooms the time axis by `factor` (< 1 closer) about the time under `pos`; with
  /// `value_axis` the value axis about the value there instead.
  void zoomAt(const QPointF& pos, double factor, bool value_axis = false);
  /// Back to the ranges the chart had before the first zoom or pan.
  void resetZoom();
  bool isZoomed() const { return zoomed_; }
  /// A new chart is shown: its own ranges are the whole half step.
  void forgetZoom() { zoomed_ = false; }
  /// The chart alone as `path` (.png or .svg), atomically; throws naming the path.
  void exportTo(const QString& path) const;

 Q_SIGNALS:
  /// A click (no drag) in the plot area at time t (s).
  void timeClicked(double t_s);

 protected:
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;

 private:
  void rememberRanges();

  QPoint press_;
  Qt::MouseButton button_ = Qt::NoButton;
  bool dragged_ = false;
  QPoint last_;
  QRubberBand* band_ = nullptr;
  bool zoomed_ = false;
  double t0_ = 0, t1_ = 1, y0_ = 0, y1_ = 1;  ///< the ranges before the first zoom
};

}  // namespace gs::ui
