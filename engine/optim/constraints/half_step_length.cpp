// The half step moves forward: d ≥ 1 mm (this tool's; the cost (44) divides by d, clipped at
// the same 1 mm). d is the swing sole's x in S at t = T_s.

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class HalfStepLength final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "half_step_length"; }
  std::string_view source() const override { return "the cost (44) divides by d"; }
  std::string_view label() const override { return "half-step length"; }
  std::string_view unit() const override { return "m"; }
  FamilyScope scope() const override { return FamilyScope::Step; }
  void declare(const FamilyContext& /*c*/, int /*k*/, int /*item*/,
               RowDeclarations& rows) const override {
    rows.oneSided("half-step length", 1e-3, Sense::AtLeast);
  }
  void evaluateStep(const FamilyContext& /*c*/, const StepData& s,
                    const RowBlock& rows) const override {
    rows.at(0, 0) = s.step->half_step_length_m;
    if (rows.gradient) s.sparseRow(rows.gradient, *s.dstep_dpose);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> halfStepLengthFamily() {
  return std::make_shared<HalfStepLength>();
}

}  // namespace gs::constraints
