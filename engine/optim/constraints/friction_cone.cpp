// (32) √(F_x² + F_y²) ≤ μ F_z: the ground reaction inside the friction cone at each sample
// (x, y tangential and z normal in the stance sole's frame S).

#include <cmath>

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class FrictionCone final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "friction_cone"; }
  std::string_view source() const override { return "(32)"; }
  std::string_view label() const override { return "friction cone"; }
  std::string_view unit() const override { return "N"; }
  FamilyScope scope() const override { return FamilyScope::Sample; }
  void declare(const FamilyContext& c, int k, int /*item*/, RowDeclarations& rows) const override {
    rows.oneSided("friction" + atTime(c.parametrization.sampleTime_s(k)), 0.0, Sense::AtMost,
                  c.weight_N);
  }
  void evaluateSample(const FamilyContext& c, const SampleData& s,
                      const RowBlock& rows) const override {
    const Eigen::Vector3d& f = s.ground->force_S_N;
    const double mu = c.settings.contact.friction_coefficient;
    const double ft = std::hypot(f.x(), f.y());
    rows.at(0, 0) = ft - mu * f.z();
    if (rows.gradient) {  // rows F_x, F_y, F_z of dY
      const double ux = ft > 0 ? f.x() / ft : 0.0, uy = ft > 0 ? f.y() / ft : 0.0;
      const double coef[5] = {ux, uy, -mu, 0, 0};
      combineRows5(s.dY, s.np, coef, 1, rows.gradient, s.np, s.np);
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> frictionConeFamily() {
  return std::make_shared<FrictionCone>();
}

}  // namespace gs::constraints
