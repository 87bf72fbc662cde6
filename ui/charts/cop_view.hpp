#pragma once
// The centre of pressure on the stance sole, seen from above and drawn to scale: the sole
// rectangle in the stance sole frame S (x ∈ [−L, 0] forward, drawn upwards; y ∈ [−w/2, w/2]
// to the left, drawn leftwards), the CoP's path over the half step (unloaded samples skipped),
// its start and end, a marker at the cursor time, and the smallest margin to the sole's
// edges (mm). The painting is a free function on a QPainter so the same picture goes to the
// widget, to PNG, SVG and PDF.

#include <QPainter>
#include <QWidget>

#include <Eigen/Core>
#include <limits>

#include "ui/core/gait_view_data.hpp"

namespace gs::ui {

/// Where paintCopView puts things in `target` (device coordinates of the painter): a uniform
/// scale (the aspect ratio kept), the sole centred below a title band.
struct CopViewGeometry {
  QRectF sole_px;         ///< the sole rectangle
  double px_per_m = 0.0;  ///< the scale, equal in both directions
  QPointF origin_px;      ///< S's origin (the toe's middle)
  /// A point (x, y) in S (m) in device coordinates: x upwards, y leftwards.
  QPointF toDevice(const Eigen::Vector2d& p_S_m) const {
    return {origin_px.x() - p_S_m.y() * px_per_m, origin_px.y() - p_S_m.x() * px_per_m};
  }
};
CopViewGeometry copViewGeometry(const GaitViewData& data, const QRectF& target);

/// Paints the CoP view into `target` (white background included). `cursor_t_s`: the sample
/// nearest to it is marked; NaN: no marker.
void paintCopView(QPainter& painter, const QRectF& target, const GaitViewData& data,
                  double cursor_t_s = std::numeric_limits<double>::quiet_NaN());

class CopView : public QWidget {
  Q_OBJECT
 public:
  explicit CopView(QWidget* parent = nullptr);
  CopView(const GaitViewData& data, QWidget* parent = nullptr);

  void setData(const GaitViewData& data);
  const GaitViewData& data() const { return data_; }
  /// Marks the sample nearest to t (s); NaN removes the marker.
  void setCursorTime(double t_s);
  double cursorTime_s() const { return cursor_t_s_; }

  QSize sizeHint() const override { return {320, 420}; }
  QSize minimumSizeHint() const override { return {160, 200}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  GaitViewData data_;
  double cursor_t_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace gs::ui
