// (34) R_f,z ≥ F_min: the stance foot is pushed, not pulled (no take-off), at each sample.
// F_min is geometry.min_normal_force_N (0 in the paper).

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class NormalForce final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "normal_force"; }
  std::string_view source() const override { return "(34)"; }
  std::string_view label() const override { return "normal force"; }
  std::string_view unit() const override { return "N"; }
  FamilyScope scope() const override { return FamilyScope::Sample; }
  void declare(const FamilyContext& c, int k, int /*item*/, RowDeclarations& rows) const override {
    rows.oneSided("normal force" + atTime(c.parametrization.sampleTime_s(k)),
                  c.settings.geometry.min_normal_force_N, Sense::AtLeast, c.weight_N);
  }
  void evaluateSample(const FamilyContext& /*c*/, const SampleData& s,
                      const RowBlock& rows) const override {
    rows.at(0, 0) = s.ground->force_S_N.z();
    if (rows.gradient) {  // row F_z of dY
      const double coef[5] = {0, 0, 1, 0, 0};
      combineRows5(s.dY, s.np, coef, 1, rows.gradient, s.np, s.np);
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> normalForceFamily() {
  return std::make_shared<NormalForce>();
}

}  // namespace gs::constraints
