#include "ui/charts/time_chart_view.hpp"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QRubberBand>
#include <QToolTip>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "ui/charts/chart_export.hpp"
#include "ui/charts/time_chart.hpp"

namespace gs::ui {

TimeChartView::TimeChartView(QWidget* parent) : QChartView(parent) {
  setMouseTracking(true);
  setRubberBand(QChartView::NoRubberBand);  // our own: a click must stay a click
}

TimeChart* TimeChartView::timeChart() const {
  return qobject_cast<TimeChart*>(chart());
}

QString TimeChartView::readoutAt(const QPointF& pos) const {
  TimeChart* c = timeChart();
  if (!c) return {};
  const QPointF scene = mapToScene(pos.toPoint());
  if (!c->plotArea().contains(c->mapFromScene(scene))) return {};
  const QPointF value = c->mapToValue(c->mapFromScene(scene));
  const double t = value.x();
  QStringList parts{QStringLiteral("t = %1 s").arg(t, 0, 'f', 3)};
  const QString unit = c->valueAxis()->titleText();
  int shown = 0;
  for (QAbstractSeries* a : c->series()) {
    auto* s = qobject_cast<QLineSeries*>(a);
    if (!s || !s->isVisible() || s == c->cursorSeries() || s->count() < 3) continue;
    // The nearest sample in time (limit lines and levels have 2 points and are skipped).
    const QList<QPointF> points = s->points();
    const auto it =
        std::min_element(points.begin(), points.end(), [&](const QPointF& a, const QPointF& b) {
          return std::abs(a.x() - t) < std::abs(b.x() - t);
        });
    if (it == points.end() ||
        std::abs(it->x() - t) > 0.05 * (c->timeAxis()->max() - c->timeAxis()->min()))
      continue;
    if (++shown > 12) {
      parts << QStringLiteral("…");
      break;
    }
    parts << QStringLiteral("%1 %2").arg(s->name()).arg(it->y(), 0, 'g', 4);
  }
  return parts.join(QStringLiteral(" · ")) + (unit.isEmpty() ? QString() : "  [" + unit + "]");
}

void TimeChartView::rememberRanges() {
  TimeChart* c = timeChart();
  if (!c || zoomed_) return;
  t0_ = c->timeAxis()->min();
  t1_ = c->timeAxis()->max();
  y0_ = c->valueAxis()->min();
  y1_ = c->valueAxis()->max();
  zoomed_ = true;
}

void TimeChartView::zoomAt(const QPointF& pos, double factor, bool value_axis) {
  TimeChart* c = timeChart();
  if (!c || !(factor > 0)) return;
  rememberRanges();
  const QPointF v = c->mapToValue(c->mapFromScene(mapToScene(pos.toPoint())));
  QValueAxis* axis = value_axis ? c->valueAxis() : c->timeAxis();
  const double at = value_axis ? v.y() : v.x();
  const double lo = at - (at - axis->min()) * factor, hi = at + (axis->max() - at) * factor;
  if (hi - lo > 1e-9) axis->setRange(lo, hi);
}

void TimeChartView::resetZoom() {
  TimeChart* c = timeChart();
  if (!c || !zoomed_) return;
  c->timeAxis()->setRange(t0_, t1_);
  c->valueAxis()->setRange(y0_, y1_);
  zoomed_ = false;
}

void TimeChartView::exportTo(const QString& path) const {
  TimeChart* c = timeChart();
  if (!c) throw std::runtime_error("there is no chart to export");
  const ExportFormat f = exportFormatFromPath(path.toStdString());  // throws naming the path
  ExportOptions o;
  o.title = c->title();
  writeFileAtomically(path.toStdString(), renderChart(*c, f, o).toStdString());
}

void TimeChartView::mousePressEvent(QMouseEvent* e) {
  press_ = last_ = e->position().toPoint();
  button_ = e->button();
  dragged_ = false;
  e->accept();
}

void TimeChartView::mouseMoveEvent(QMouseEvent* e) {
  const QPoint p = e->position().toPoint();
  if (button_ == Qt::NoButton) {  // hovering: the values under the mouse
    const QString text = readoutAt(p);
    if (text.isEmpty()) {
      QToolTip::hideText();
    } else {
      QToolTip::showText(e->globalPosition().toPoint(), text, this);
    }
    return;
  }
  if ((p - press_).manhattanLength() > 4) dragged_ = true;
  if (!dragged_) return;
  if (button_ == Qt::LeftButton) {
    if (!band_) band_ = new QRubberBand(QRubberBand::Rectangle, viewport());
    band_->setGeometry(QRect(press_, p).normalized());
    band_->show();
  } else if (TimeChart* c = timeChart()) {  // pan
    rememberRanges();
    const QPoint d = p - last_;
    c->scroll(-d.x(), d.y());
  }
  last_ = p;
}

void TimeChartView::mouseReleaseEvent(QMouseEvent* e) {
  const QPoint p = e->position().toPoint();
  TimeChart* c = timeChart();
  const Qt::MouseButton button = button_;
  button_ = Qt::NoButton;
  if (band_) band_->hide();
  if (!c) return;
  if (button == Qt::LeftButton && !dragged_) {
    const QPointF local = c->mapFromScene(mapToScene(p));
    if (c->plotArea().contains(local)) Q_EMIT timeClicked(c->mapToValue(local).x());
  } else if (button == Qt::LeftButton && dragged_) {
    const QPointF a = c->mapToValue(c->mapFromScene(mapToScene(press_)));
    const QPointF b = c->mapToValue(c->mapFromScene(mapToScene(p)));
    if (std::abs(a.x() - b.x()) > 1e-9 && std::abs(a.y() - b.y()) > 1e-12) {
      rememberRanges();
      c->timeAxis()->setRange(std::min(a.x(), b.x()), std::max(a.x(), b.x()));
      c->valueAxis()->setRange(std::min(a.y(), b.y()), std::max(a.y(), b.y()));
    }
  }
  e->accept();
}

void TimeChartView::mouseDoubleClickEvent(QMouseEvent* e) {
  resetZoom();
  e->accept();
}

void TimeChartView::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  if (steps == 0) return;
  zoomAt(e->position(), std::pow(0.8, steps), e->modifiers() & Qt::ShiftModifier);
  e->accept();
}

void TimeChartView::contextMenuEvent(QContextMenuEvent* e) {
  if (dragged_ || !timeChart()) return;  // the end of a pan, not a request
  QMenu menu(this);
  menu.addAction(tr("Click: time cursor · wheel: zoom time (Shift: value) · drag: box zoom · "
                    "right/middle drag: pan"))
      ->setEnabled(false);
  menu.addSeparator();
  QAction* png = menu.addAction(tr("Export this chart as PNG…"));
  QAction* svg = menu.addAction(tr("Export this chart as SVG…"));
  QAction* reset = menu.addAction(tr("Whole half step (double-click)"));
  reset->setEnabled(zoomed_);
  QAction* chosen = menu.exec(e->globalPos());
  if (chosen == reset) {
    resetZoom();
  } else if (chosen == png || chosen == svg) {
    const QString suffix = chosen == png ? QStringLiteral("png") : QStringLiteral("svg");
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export chart"), QStringLiteral("chart.") + suffix,
                                     chosen == png ? tr("PNG (*.png)") : tr("SVG (*.svg)"));
    if (path.isEmpty()) return;
    try {
      exportTo(path);
    } catch (const std::exception& err) {  // nothing written
      QMessageBox::warning(this, tr("Cannot export the chart"), QString::fromStdString(err.what()));
    }
  }
}

}  // namespace gs::ui
