#include "ui/charts/joint_chart.hpp"

#include <QtCharts/QLegendMarker>

#include <algorithm>
#include <limits>

namespace gs::ui {
namespace {

/// A limit worth drawing: finite and not the URDF's "none" (±1e300 ranges, 0 rates).
bool drawable(double v) {
  return std::isfinite(v) && std::abs(v) < 1e6;
}

QString titleOf(JointQuantity quantity) {
  return quantity == JointQuantity::Position
             ? QStringLiteral("Joint angles q (dashed: joint range)")
         : quantity == JointQuantity::Velocity
             ? QStringLiteral("Joint velocities q̇ (dashed: ±velocity limit)")
             : QStringLiteral("Joint torques Γ (dashed: ±effort limit)");
}

QString axisTitleOf(JointQuantity quantity) {
  return quantity == JointQuantity::Position   ? QStringLiteral("q (rad)")
         : quantity == JointQuantity::Velocity ? QStringLiteral("q̇ (rad/s)")
                                               : QStringLiteral("Γ (N m)");
}

const std::vector<Vector12d>& valuesOf(const GaitViewData& d, JointQuantity quantity) {
  return quantity == JointQuantity::Position   ? d.q_rad
         : quantity == JointQuantity::Velocity ? d.qd_radps
                                               : d.torque_Nm;
}

}  // namespace

JointChart::JointChart(const GaitViewData& d, JointQuantity quantity, QGraphicsItem* parent)
    : TimeChart(titleOf(quantity), axisTitleOf(quantity), d.step_duration_s, parent),
      quantity_(quantity) {
  build(d, -1);
  setJointsShown(std::bitset<12>().set());
}

JointChart::JointChart(const GaitViewData& d, JointQuantity quantity, int joint,
                       QGraphicsItem* parent)
    : TimeChart(QString(), axisTitleOf(quantity), d.step_duration_s, parent), quantity_(quantity) {
  build(d, joint);
  const QString use = limitUse(d, quantity, joint);
  setTitle(QString::fromStdString(d.joint_names.at(static_cast<std::size_t>(joint))) +
           (use.isEmpty() ? QString() : QStringLiteral(" · ") + use));
  setJointsShown(std::bitset<12>().set(static_cast<std::size_t>(joint)));
}

double JointChart::limitFraction(const GaitViewData& d, JointQuantity quantity, int i) {
  const std::vector<Vector12d>& values = valuesOf(d, quantity);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) return nan;
  if (quantity == JointQuantity::Position) {
    const double lo = d.limits.lower_rad(i), hi = d.limits.upper_rad(i);
    if (!drawable(lo) || !drawable(hi) || !(hi > lo)) return nan;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    double m = 0.0;
    for (const Vector12d& x : values) m = std::max(m, std::abs(x(i) - mid) / half);
    return m;
  }
  const double limit =
      quantity == JointQuantity::Velocity ? d.limits.velocity_radps(i) : d.limits.effort_Nm(i);
  if (!drawable(limit) || !(limit > 0)) return nan;
  double m = 0.0;
  for (const Vector12d& x : values) m = std::max(m, std::abs(x(i)));
  return m / limit;
}

QString JointChart::limitUse(const GaitViewData& d, JointQuantity quantity, int i) {
  const std::vector<Vector12d>& values = valuesOf(d, quantity);
  if (values.empty() || !std::isfinite(limitFraction(d, quantity, i))) return {};
  if (quantity == JointQuantity::Position) {
    const double lo = d.limits.lower_rad(i), hi = d.limits.upper_rad(i);
    double to_lower = std::numeric_limits<double>::infinity(), to_upper = to_lower;
    for (const Vector12d& x : values) {
      to_lower = std::min(to_lower, x(i) - lo);
      to_upper = std::min(to_upper, hi - x(i));
    }
    const bool upper = to_upper < to_lower;
    const double margin = upper ? to_upper : to_lower;
    const QString which = upper ? QObject::tr("upper") : QObject::tr("lower");
    return margin >= 0 ? QObject::tr("%1 rad inside %2 limit").arg(margin, 0, 'f', 3).arg(which)
                       : QObject::tr("%1 rad beyond %2 limit").arg(-margin, 0, 'f', 3).arg(which);
  }
  double m = 0.0;
  for (const Vector12d& x : values) m = std::max(m, std::abs(x(i)));
  return QObject::tr("peak %1 %2, %3 % of limit")
      .arg(m, 0, 'f', 2)
      .arg(quantity == JointQuantity::Velocity ? QStringLiteral("rad/s") : QStringLiteral("N m"))
      .arg(100.0 * limitFraction(d, quantity, i), 0, 'f', 0);
}

void JointChart::build(const GaitViewData& d, int only_joint) {
  const std::vector<Vector12d>& values = valuesOf(d, quantity_);
  const std::size_t n = std::min(d.t_s.size(), values.size());
  for (int i = 0; i < 12; ++i) {
    if (only_joint >= 0 && i != only_joint) continue;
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
    switch (quantity_) {
      case JointQuantity::Position: lo = d.limits.lower_rad(i), hi = d.limits.upper_rad(i); break;
      case JointQuantity::Velocity: hi = d.limits.velocity_radps(i), lo = -hi; break;
      case JointQuantity::Torque: hi = d.limits.effort_Nm(i), lo = -hi; break;
    }
    // Rates and efforts of 0 mean "none given" (URDF).
    const bool rate = quantity_ != JointQuantity::Position;
    if (drawable(lo) && (!rate || hi > 0))
      lower_[ui] =
          addLevel(name + QStringLiteral(" lower limit"), lo, chart_style::dashed(colour), false);
    if (drawable(hi) && (!rate || hi > 0))
      upper_[ui] =
          addLevel(name + QStringLiteral(" upper limit"), hi, chart_style::dashed(colour), false);
  }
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
    if (joints_[i] == nullptr) continue;  // a one-joint chart: the other joints are not drawn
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
