#include "ui/charts/joint_chart.hpp"

#include <QtCharts/QLegendMarker>

#include <algorithm>

namespace gs::ui {
namespace {

/// A limit worth drawing: finite and not the URDF's "none" (±1e300 ranges, 0 rates).
bool drawable(double v) {
  return std::isfinite(v) && std::abs(v) < 1e6;
}

}  // namespace

JointChart::JointChart(const GaitViewData& d, JointQuantity quantity, QGraphicsItem* parent)
    : TimeChart(quantity == JointQuantity::Position
                    ? QStringLiteral("Joint angles q (dashed: joint range)")
                : quantity == JointQuantity::Velocity
                    ? QStringLiteral("Joint velocities dq/dt (dashed: ±velocity limit)")
                    : QStringLiteral("Joint torques Γ (dashed: ±effort limit)"),
                quantity == JointQuantity::Position   ? QStringLiteral("q (rad)")
                : quantity == JointQuantity::Velocity ? QStringLiteral("dq/dt (rad/s)")
                                                      : QStringLiteral("Γ (N m)"),
                d.step_duration_s, parent),
      quantity_(quantity) {
  const std::vector<Vector12d>& values = quantity == JointQuantity::Position   ? d.q_rad
                                         : quantity == JointQuantity::Velocity ? d.qd_radps
                                                                               : d.torque_Nm;
  const std::size_t n = std::min(d.t_s.size(), values.size());
  for (int i = 0; i < 12; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const QString name = QString::fromStdString(d.joint_names[ui]);
    const QColor colour = chart_style::jointColour(i);
    QLineSeries* s = addLine(name, chart_style::solid(colour));
    QList<QPointF> points;
    points.reserve(static_cast<qsizetype>(n));
    for (std::size_t k = 0; k < n; ++k) points.append(QPointF(d.t_s[k], values[k](i)));
    s->replace(points);
    joints_[ui] = s;

    double lo = 0, hi = 0;
    switch (quantity) {
      case JointQuantity::Position: lo = d.limits.lower_rad(i), hi = d.limits.upper_rad(i); break;
      case JointQuantity::Velocity: hi = d.limits.velocity_radps(i), lo = -hi; break;
      case JointQuantity::Torque: hi = d.limits.effort_Nm(i), lo = -hi; break;
    }
    // Rates and efforts of 0 mean "none given" (URDF).
    const bool rate = quantity != JointQuantity::Position;
    if (drawable(lo) && (!rate || hi > 0))
      lower_[ui] =
          addLevel(name + QStringLiteral(" lower limit"), lo, chart_style::dashed(colour), false);
    if (drawable(hi) && (!rate || hi > 0))
      upper_[ui] =
          addLevel(name + QStringLiteral(" upper limit"), hi, chart_style::dashed(colour), false);
  }
  setJointsShown(std::bitset<12>().set());
}

void JointChart::setReference(const GaitViewData& ref) {
  const std::vector<Vector12d>& values = quantity_ == JointQuantity::Position   ? ref.q_rad
                                         : quantity_ == JointQuantity::Velocity ? ref.qd_radps
                                                                                : ref.torque_Nm;
  const std::size_t n = std::min(ref.t_s.size(), values.size());
  for (std::size_t i = 0; i < 12; ++i) {
    if (reference_[i]) {
      removeSeries(reference_[i]);
      delete reference_[i];
      reference_[i] = nullptr;
    }
    const QString name = joints_[i]->name();
    int j = -1;
    for (std::size_t k = 0; k < 12; ++k) {
      if (QString::fromStdString(ref.joint_names[k]) == name) j = static_cast<int>(k);
    }
    if (j < 0 || n == 0) continue;
    QList<QPointF> points;
    points.reserve(static_cast<qsizetype>(n));
    for (std::size_t k = 0; k < n; ++k) points.append(QPointF(ref.t_s[k], values[k](j)));
    reference_[i] =
        addLine(name + QStringLiteral(" (reference)"),
                chart_style::reference(chart_style::jointColour(static_cast<int>(i))), false);
    reference_[i]->replace(points);
  }
  setTimeSpan(ref.t_s.empty() ? 0.0 : ref.t_s.back());
  setJointsShown(shown_);
}

void JointChart::setJointsShown(std::bitset<12> shown) {
  shown_ = shown;
  for (std::size_t i = 0; i < 12; ++i) {
    if (reference_[i]) {
      reference_[i]->setVisible(shown[i]);
      for (QLegendMarker* m : legend()->markers(reference_[i])) m->setVisible(false);
    }
    for (QLineSeries* s : {joints_[i], lower_[i], upper_[i]}) {
      if (s == nullptr) continue;
      s->setVisible(shown[i]);
      // Only the joint's own line has a legend entry, and only while it is shown.
      for (QLegendMarker* m : legend()->markers(s)) m->setVisible(shown[i] && s == joints_[i]);
    }
  }
  colourLimits();
  fitValueAxis();
}

void JointChart::colourLimits() {
  // Shown limit lines at one value coincide: the first is drawn, grey, the others hidden.
  auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a));
  };
  std::vector<std::pair<double, QLineSeries*>> drawn;  // (value, the line drawn for it)
  std::vector<QLineSeries*> shown_lines;
  for (std::size_t i = 0; i < 12; ++i) {
    for (QLineSeries* s : {lower_[i], upper_[i]}) {
      if (s != nullptr && shown_[i]) shown_lines.push_back(s);
    }
  }
  for (std::size_t i = 0; i < 12; ++i) {
    for (QLineSeries* s : {lower_[i], upper_[i]}) {
      if (s == nullptr || !shown_[i]) continue;
      const double y = s->at(0).y();
      const auto sharing =
          std::count_if(shown_lines.begin(), shown_lines.end(),
                        [&](const QLineSeries* o) { return same(o->at(0).y(), y); });
      const bool first =
          std::none_of(drawn.begin(), drawn.end(), [&](const auto& d) { return same(d.first, y); });
      if (first) drawn.emplace_back(y, s);
      QPen pen = s->pen();
      pen.setColor(sharing > 1 ? chart_style::sharedLimitColour()
                               : chart_style::jointColour(static_cast<int>(i)));
      s->setPen(pen);
      s->setVisible(first);
      for (QLegendMarker* m : legend()->markers(s)) m->setVisible(false);
    }
  }
}

void JointChart::fitValueAxis() {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < 12; ++i) {
    if (!shown_[i]) continue;
    for (QLineSeries* s : {joints_[i], lower_[i], upper_[i], reference_[i]}) {
      if (s == nullptr) continue;
      for (const QPointF& p : s->points()) {
        if (!std::isfinite(p.y())) continue;
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
      }
    }
  }
  if (lo > hi) lo = -1, hi = 1;  // nothing shown
  setValueRange(lo, hi);
}

}  // namespace gs::ui
