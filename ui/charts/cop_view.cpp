#include "ui/charts/cop_view.hpp"

#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace gs::ui {
namespace {

/// Heights of the text bands above and below the sole, and the side margin, in units of the
/// painter's font height.
constexpr double kTitleLines = 4.4, kFooterLines = 4.8, kSideLines = 3.0;

/// The same line height as copViewGeometry uses, whatever the device.
double lineHeight(const QPainter&) {
  return QFontMetricsF(QFont()).height();
}

}  // namespace

CopViewGeometry copViewGeometry(const GaitViewData& d, const QRectF& target) {
  // The text bands scale with the default font; geometry does not depend on the painter.
  const double line = QFontMetricsF(QFont()).height();
  const QRectF avail = target.adjusted(kSideLines * line, kTitleLines * line, -kSideLines * line,
                                       -kFooterLines * line);
  CopViewGeometry g;
  const double L = d.sole_length_m > 0 ? d.sole_length_m : 1.0,
               w = d.sole_width_m > 0 ? d.sole_width_m : 1.0;
  g.px_per_m = std::max(0.0, std::min(avail.width() / w, avail.height() / L));
  const QSizeF sole(w * g.px_per_m, L * g.px_per_m);
  g.sole_px = QRectF(avail.center() - QPointF(sole.width() / 2, sole.height() / 2), sole);
  g.origin_px = QPointF(g.sole_px.center().x(), g.sole_px.top());
  return g;
}

void paintCopView(QPainter& p, const QRectF& target, const GaitViewData& d, double cursor_t_s) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  p.setRenderHint(QPainter::TextAntialiasing);
  p.setFont(QFont());
  p.fillRect(target, Qt::white);
  const CopViewGeometry g = copViewGeometry(d, target);
  const double line = lineHeight(p);

  // Title.
  QFont bold = p.font();
  bold.setBold(true);
  bold.setPointSizeF(bold.pointSizeF() * 1.25);
  p.setFont(bold);
  p.setPen(Qt::black);
  const QString sole_name =
      d.stance_sole.empty() ? QStringLiteral("S") : QString::fromStdString(d.stance_sole);
  p.drawText(QRectF(target.left(), target.top() + 0.3 * line, target.width(), 1.6 * line),
             Qt::AlignCenter,
             QStringLiteral("Centre of pressure on the stance sole (%1)").arg(sole_name));
  p.setFont(QFont());

  // The sole, a 10 mm grid inside it, the axes of S at its origin.
  p.setPen(Qt::NoPen);
  p.setBrush(QColor("#eeeeee"));
  p.drawRect(g.sole_px);
  QPen grid(QColor("#d0d0d0"), 0.8);
  p.setPen(grid);
  const double L = d.sole_length_m, hw = d.sole_width_m / 2;
  for (int i = 1; i * 0.01 < L - 1e-9; ++i) {
    p.drawLine(g.toDevice({-i * 0.01, -hw}), g.toDevice({-i * 0.01, hw}));
  }
  for (int i = -static_cast<int>(hw / 0.01); i * 0.01 <= hw + 1e-9; ++i) {
    if (std::abs(i * 0.01) < hw - 1e-9)
      p.drawLine(g.toDevice({0, i * 0.01}), g.toDevice({-L, i * 0.01}));
  }
  QPen outline(QColor("#333333"), 1.5);
  p.setPen(outline);
  p.setBrush(Qt::NoBrush);
  p.drawRect(g.sole_px);

  // Axis arrows from S's origin: x forward (up), y left.
  const double arrow = 1.8 * line;
  auto drawArrow = [&](QPointF from, QPointF to, const QString& label, Qt::Alignment align) {
    p.drawLine(from, to);
    const QPointF dir = (to - from) / std::hypot((to - from).x(), (to - from).y());
    const QPointF n(-dir.y(), dir.x());
    const double h = 0.35 * line;
    p.drawPolygon(QPolygonF{to, to - h * 1.6 * dir + h * n, to - h * 1.6 * dir - h * n});
    QRectF box(to.x() - 3 * line, to.y() - line, 6 * line, 2 * line);
    if (align & Qt::AlignRight) box.moveRight(to.x() - 0.4 * line);
    if (align & Qt::AlignLeft) box.moveLeft(to.x() + 0.4 * line);
    p.drawText(box, static_cast<int>(align), label);
  };
  QPen axes(QColor("#333333"), 1.0);
  p.setPen(axes);
  p.setBrush(QColor("#333333"));
  drawArrow(g.origin_px, g.origin_px - QPointF(0, arrow), QStringLiteral("x (forward)"),
            Qt::AlignLeft | Qt::AlignVCenter);
  drawArrow(g.origin_px, g.origin_px - QPointF(arrow, 0), QStringLiteral("y (left)"),
            Qt::AlignRight | Qt::AlignVCenter);
  p.drawText(QRectF(g.origin_px.x() + 0.3 * line, g.origin_px.y() - 1.1 * line, 4 * line, line),
             Qt::AlignLeft, QStringLiteral("S"));
  p.setBrush(Qt::NoBrush);

  // The sole's dimensions, below and beside it.
  p.setPen(QColor("#333333"));
  p.drawText(QRectF(g.sole_px.left(), g.sole_px.bottom() + 0.1 * line, g.sole_px.width(), line),
             Qt::AlignCenter, QStringLiteral("%1 mm").arg(d.sole_width_m * 1e3, 0, 'f', 0));
  p.save();
  p.translate(g.sole_px.right() + 0.2 * line, g.sole_px.center().y());
  p.rotate(90);
  p.drawText(QRectF(-3 * line, -line, 6 * line, line), Qt::AlignCenter,
             QStringLiteral("%1 mm").arg(d.sole_length_m * 1e3, 0, 'f', 0));
  p.restore();

  // The CoP's path, split where the foot is unloaded, with a dot at each sample.
  const QColor path_colour("#1f77b4");
  QPen path_pen(path_colour, 1.8, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
  QPainterPath path;
  bool open = false;
  std::vector<QPointF> dots;
  for (const Eigen::Vector2d& c : d.cop_S_m) {
    if (!c.allFinite()) {
      open = false;
      continue;
    }
    const QPointF q = g.toDevice(c);
    if (open)
      path.lineTo(q);
    else
      path.moveTo(q);
    open = true;
    dots.push_back(q);
  }
  p.setPen(path_pen);
  p.drawPath(path);
  p.setPen(Qt::NoPen);
  p.setBrush(path_colour);
  const double dot = std::max(1.5, 0.12 * line);
  for (const QPointF& q : dots) p.drawEllipse(q, dot, dot);

  // Start (t = 0) and end (t = T_s).
  auto firstFinite = [&](bool from_end) -> const Eigen::Vector2d* {
    const auto n = d.cop_S_m.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& c = d.cop_S_m[from_end ? n - 1 - i : i];
      if (c.allFinite()) return &c;
    }
    return nullptr;
  };
  const double mark = 0.35 * line;
  if (const Eigen::Vector2d* c = firstFinite(false)) {
    p.setBrush(QColor("#2ca02c"));
    p.drawRect(QRectF(g.toDevice(*c) - QPointF(mark, mark), QSizeF(2 * mark, 2 * mark)));
  }
  if (const Eigen::Vector2d* c = firstFinite(true)) {
    p.setBrush(QColor("#000000"));
    const QPointF q = g.toDevice(*c);
    p.drawPolygon(QPolygonF{q + QPointF(0, -1.3 * mark), q + QPointF(1.2 * mark, mark),
                            q + QPointF(-1.2 * mark, mark)});
  }

  // The cursor's sample.
  QString cursor_text;
  if (!std::isnan(cursor_t_s) && !d.t_s.empty()) {
    const std::size_t k = d.sampleAt(cursor_t_s);
    if (k < d.cop_S_m.size() && d.cop_S_m[k].allFinite()) {
      const QPointF q = g.toDevice(d.cop_S_m[k]);
      p.setBrush(QColor("#d62728"));
      QPen ring(Qt::white, 1.5);
      p.setPen(ring);
      p.drawEllipse(q, 0.5 * line, 0.5 * line);
      cursor_text = QStringLiteral("t = %1 s: CoP (%2, %3) mm")
                        .arg(d.t_s[k], 0, 'f', 3)
                        .arg(d.cop_S_m[k].x() * 1e3, 0, 'f', 1)
                        .arg(d.cop_S_m[k].y() * 1e3, 0, 'f', 1);
    } else if (k < d.t_s.size()) {
      cursor_text = QStringLiteral("t = %1 s: foot unloaded").arg(d.t_s[k], 0, 'f', 3);
    }
  }

  // Legend line and figures, below the sole.
  p.setPen(Qt::black);
  p.setBrush(Qt::NoBrush);
  const QString margin = std::isfinite(d.min_cop_margin_m)
                             ? QStringLiteral("%1 mm").arg(d.min_cop_margin_m * 1e3, 0, 'f', 1)
                             : QStringLiteral("undefined (foot unloaded at some sample)");
  QString footer = QStringLiteral("min. CoP margin to the sole edges: %1").arg(margin);
  if (!cursor_text.isEmpty()) footer += QStringLiteral("\n") + cursor_text;
  p.drawText(QRectF(target.left(), g.sole_px.bottom() + 1.2 * line, target.width(), 2.4 * line),
             Qt::AlignHCenter | Qt::AlignTop, footer);
  p.setPen(QColor("#555555"));
  p.drawText(
      QRectF(target.left(), g.sole_px.bottom() + 3.6 * line, target.width(), 1.2 * line),
      Qt::AlignCenter,
      QStringLiteral(
          "blue: CoP path, a dot per sample   green ■ t = 0   black ▲ t = T_s   red ● cursor"));
  p.restore();
}

CopView::CopView(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

CopView::CopView(const GaitViewData& data, QWidget* parent) : CopView(parent) {
  setData(data);
}

void CopView::setData(const GaitViewData& data) {
  data_ = data;
  update();
}

void CopView::setCursorTime(double t_s) {
  cursor_t_s_ = std::isnan(t_s) ? t_s : std::clamp(t_s, 0.0, data_.step_duration_s);
  update();
}

void CopView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  paintCopView(p, QRectF(rect()), data_, cursor_t_s_);
}

}  // namespace gs::ui
