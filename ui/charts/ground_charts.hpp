#pragma once
// The ground's reaction on the stance foot over the half step (in the stance sole frame S):
// the force's components with the robot's weight m g as a dashed level, and the friction
// ratio |F_t| / F_n against the friction coefficient μ. Both carry the time cursor.

#include <vector>

#include "ui/charts/time_chart.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::ui {

/// F_z (N), the normal force, solid and in front; F_x and F_y (N) thinner; the weight m g
/// (N) dashed.
class GroundForceChart : public TimeChart {
  Q_OBJECT
 public:
  explicit GroundForceChart(const GaitViewData& data, QGraphicsItem* parent = nullptr);
  /// (t_s[k], F_z[k]) for every sample.
  QLineSeries* normalForceSeries() const { return normal_; }
  /// (t_s[k], F_x[k]) and (t_s[k], F_y[k]).
  QLineSeries* tangentialForceSeries(int axis) const { return axis == 0 ? fx_ : fy_; }
  /// Two points at (0, m g) and (T_s, m g).
  QLineSeries* weightSeries() const { return weight_; }
  /// Overlays a pinned reference run's normal force F_z (dash-dot); the time axis widens to
  /// the longer T_s.
  void setReference(const GaitViewData& reference);
  QLineSeries* referenceNormalSeries() const { return reference_normal_; }

 private:
  QLineSeries *normal_ = nullptr, *fx_ = nullptr, *fy_ = nullptr, *weight_ = nullptr;
  QLineSeries* reference_normal_ = nullptr;
  double weight_N_ = 0.0;
  void fitValueAxis();
};

/// |F_t| / F_n (GaitViewData::frictionRatio), split where the foot carries no load (the ratio
/// is undefined there), and μ dashed.
class FrictionChart : public TimeChart {
  Q_OBJECT
 public:
  explicit FrictionChart(const GaitViewData& data, QGraphicsItem* parent = nullptr);
  /// The ratio's runs between unloaded samples, in time order (one run for a loaded foot).
  const std::vector<QLineSeries*>& ratioSeries() const { return ratio_; }
  /// Two points at (0, μ) and (T_s, μ).
  QLineSeries* frictionCoefficientSeries() const { return mu_; }

 private:
  std::vector<QLineSeries*> ratio_;
  QLineSeries* mu_ = nullptr;
};

}  // namespace gs::ui
