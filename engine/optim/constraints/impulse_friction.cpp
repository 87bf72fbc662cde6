// (33) √(I_x² + I_y²) ≤ μ I_z: the impact impulse inside the friction cone (in S).

#include <cmath>

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class ImpulseFriction final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "impulse_friction"; }
  std::string_view source() const override { return "(33)"; }
  std::string_view label() const override { return "impulse friction cone"; }
  std::string_view unit() const override { return "N·s"; }
  FamilyScope scope() const override { return FamilyScope::Step; }
  void declare(const FamilyContext& c, int /*k*/, int /*item*/,
               RowDeclarations& rows) const override {
    rows.oneSided("impulse friction", 0.0, Sense::AtMost, c.impulse_Ns);
  }
  void evaluateStep(const FamilyContext& c, const StepData& s,
                    const RowBlock& rows) const override {
    const Vector6d& I = s.step->impact.impulse_S;
    const double mu = c.settings.contact.friction_coefficient;
    const double it = std::hypot(I.x(), I.y());
    rows.at(0, 0) = it - mu * I.z();
    if (rows.gradient) {
      const double ux = it > 0 ? I.x() / it : 0.0, uy = it > 0 ? I.y() / it : 0.0;
      const auto& dqd = s.impact->dimpulse_dqd;
      const auto& dpose = *s.dimpulse_dpose;
      const Eigen::Matrix<double, 1, 12> qdT = ux * dqd.row(0) + uy * dqd.row(1) - mu * dqd.row(2);
      s.sparseRow(rows.gradient, ux * dpose.row(0) + uy * dpose.row(1) - mu * dpose.row(2), &qdT);
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> impulseFrictionFamily() {
  return std::make_shared<ImpulseFriction>();
}

}  // namespace gs::constraints
