// The imposed speed d / T_s = v, an equality, when speed.imposed_mps > 0 (the paper's Fig. 8
// study of J against speed); no row otherwise.

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class ImposedSpeed final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "imposed_speed"; }
  std::string_view source() const override { return "section 6, Fig. 8"; }
  std::string_view label() const override { return "imposed speed"; }
  std::string_view unit() const override { return "m/s"; }
  FamilyScope scope() const override { return FamilyScope::Step; }
  void declare(const FamilyContext& c, int /*k*/, int /*item*/,
               RowDeclarations& rows) const override {
    if (c.settings.imposed_speed_mps > 0)
      rows.oneSided("speed d/T_s", c.settings.imposed_speed_mps, Sense::Equal);
  }
  void evaluateStep(const FamilyContext& c, const StepData& s,
                    const RowBlock& rows) const override {
    const double Ts = c.settings.timing.step_duration_s;
    rows.at(0, 0) = s.step->half_step_length_m / Ts;
    if (rows.gradient) s.sparseRow(rows.gradient, *s.dstep_dpose / Ts);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> imposedSpeedFamily() {
  return std::make_shared<ImposedSpeed>();
}

}  // namespace gs::constraints
