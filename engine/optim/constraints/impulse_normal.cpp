// (35) I_z ≥ 0: the impact impulse on the touching-down foot pushes (in S).

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class ImpulseNormal final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "impulse_normal"; }
  std::string_view source() const override { return "(35)"; }
  std::string_view label() const override { return "impulse normal"; }
  std::string_view unit() const override { return "N·s"; }
  FamilyScope scope() const override { return FamilyScope::Step; }
  void declare(const FamilyContext& c, int /*k*/, int /*item*/,
               RowDeclarations& rows) const override {
    rows.oneSided("impulse normal", 0.0, Sense::AtLeast, c.impulse_Ns);
  }
  void evaluateStep(const FamilyContext& /*c*/, const StepData& s,
                    const RowBlock& rows) const override {
    rows.at(0, 0) = s.step->impact.impulse_S.z();
    if (rows.gradient) {
      const Eigen::Matrix<double, 1, 12> qdT = s.impact->dimpulse_dqd.row(2);
      s.sparseRow(rows.gradient, s.dimpulse_dpose->row(2), &qdT);
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> impulseNormalFamily() {
  return std::make_shared<ImpulseNormal>();
}

}  // namespace gs::constraints
