#pragma once
// A joint quantity of the half step against time: q (rad), qd (rad/s) or torque (N m) of the
// 12 joints (chain order, one series each, named by the URDF joint), each joint's limits as
// dashed lines (q: range lower and upper; qd: ±velocity; torque: ±effort; a limit the study
// does not set is not drawn), and the time cursor. A limit line is in its joint's colour;
// where several shown joints share a value, one grey line is drawn for all of them (the
// first joint's, in chain order; the others are hidden).

#include <array>
#include <bitset>

#include "ui/charts/time_chart.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::ui {

enum class JointQuantity { Position, Velocity, Torque };

class JointChart : public TimeChart {
  Q_OBJECT
 public:
  JointChart(const GaitViewData& data, JointQuantity quantity, QGraphicsItem* parent = nullptr);
  /// One joint's chart (the small multiples: one row per joint): only joint `joint`'s line,
  /// its limits in its own colour, and a title naming the joint and its use of the limit
  /// (limitUse). The other joints' series are null.
  JointChart(const GaitViewData& data, JointQuantity quantity, int joint,
             QGraphicsItem* parent = nullptr);

  /// How close joint i comes to its limit over the half step, in words: for q̇ and Γ "peak
  /// 3.24 rad/s, 81 % of limit"; for q the closest approach, "0.120 rad inside upper limit"
  /// (or "0.050 rad beyond lower limit"); empty where the study sets no such limit.
  static QString limitUse(const GaitViewData& data, JointQuantity quantity, int joint);
  /// The peak's share of the limit: max |q̇| / velocity, max |Γ| / effort, and for q the
  /// largest excursion from the range's middle over half the range (1: at a limit); NaN
  /// where the study sets no such limit.
  static double limitFraction(const GaitViewData& data, JointQuantity quantity, int joint);

  JointQuantity quantity() const { return quantity_; }
  /// Shows joint i (chain order) where bit i is set, with its limit lines (see above for
  /// shared ones); the value axis fits the shown joints' samples and limits.
  void setJointsShown(std::bitset<12> shown);
  std::bitset<12> jointsShown() const { return shown_; }

  /// Joint i's samples (t_s[k], value[k]) in chain order; nullptr for the joints a one-joint
  /// chart does not draw.
  QLineSeries* jointSeries(int i) const { return joints_.at(static_cast<std::size_t>(i)); }
  /// Overlays a pinned reference run (dash-dot, in each joint's colour, faded), by URDF joint
  /// name: joint i's line is the reference's joint of the same name, shown with joint i;
  /// joints the reference does not have get none. The time axis spans the longer T_s.
  void setReference(const GaitViewData& reference);
  /// Joint i's reference line; nullptr without a reference or without that joint there.
  QLineSeries* referenceSeries(int i) const { return reference_.at(static_cast<std::size_t>(i)); }
  /// Joint i's lower / upper limit line (two points across the half step); nullptr where the
  /// study sets no such limit.
  QLineSeries* lowerLimitSeries(int i) const { return lower_.at(static_cast<std::size_t>(i)); }
  QLineSeries* upperLimitSeries(int i) const { return upper_.at(static_cast<std::size_t>(i)); }

 private:
  void build(const GaitViewData& data, int only_joint);
  void fitValueAxis();
  void colourLimits();

  JointQuantity quantity_;
  std::bitset<12> shown_;
  std::array<QLineSeries*, 12> joints_{}, lower_{}, upper_{}, reference_{};
};

}  // namespace gs::ui
