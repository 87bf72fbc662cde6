// (28) d(hip, foot) ≤ l_hip at the double support of t = 0, for each leg: the stance leg
// (trunk origin, the stance hip, to the stance ankle) and the rear leg (the swing hip to the
// swing ankle).

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class HipAnkleDistance final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "hip_ankle_distance"; }
  std::string_view source() const override { return "(28)"; }
  std::string_view label() const override { return "hip-ankle distance"; }
  std::string_view unit() const override { return "m"; }
  FamilyScope scope() const override { return FamilyScope::Step; }
  void declare(const FamilyContext& c, int /*k*/, int /*item*/,
               RowDeclarations& rows) const override {
    const double l = c.settings.geometry.max_hip_ankle_distance_m;
    rows.setSubject("stance leg");
    rows.oneSided("stance hip-ankle distance", l, Sense::AtMost);
    rows.setSubject("rear leg");
    rows.oneSided("rear hip-ankle distance", l, Sense::AtMost);
  }
  void evaluateStep(const FamilyContext& c, const StepData& s,
                    const RowBlock& rows) const override {
    const ChainData& d = *s.at_q0;
    // A point P on body k moves with joints 1 … k: dP = Σ_j a_j × (P − p_j) dq_j.
    auto pointJacobian = [&](int k, const Eigen::Vector3d& point) {
      Eigen::Matrix<double, 3, 12> Jp = Eigen::Matrix<double, 3, 12>::Zero();
      for (int j = 1; j <= k; ++j) {
        const Eigen::Vector3d a = d.X_S_body[j].R_AB * c.chain.joints()[j - 1].axis;
        Jp.col(j - 1) = a.cross(point - d.X_S_body[j].p_AB);
      }
      return Jp;
    };
    auto distance = [&](int r, int hip, int ankle) {
      const Eigen::Vector3d ph = d.X_S_body[hip].p_AB, pa = d.X_S_body[ankle].p_AB;
      const double dist = (ph - pa).norm();
      rows.at(0, r) = dist;
      if (rows.gradient) {
        const Eigen::RowVector3d u = (ph - pa).transpose() / dist;
        s.sparseRow(rows.gradientRow(0, r),
                    u * (pointJacobian(hip, ph) - pointJacobian(ankle, pa)) * *s.Q0);
      }
    };
    distance(0, kTrunkBody, kStanceAnkleBody);
    distance(1, kSwingHipBody, kSwingFootBody);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> hipAnkleDistanceFamily() {
  return std::make_shared<HipAnkleDistance>();
}

}  // namespace gs::constraints
