// (31) Every swing-sole corner keeps away from the stance foot sideways: σ y ≥ l_p/2 + gap in
// S, all along the swing (the paper's a = l_p/2 + gap; σ = +1 when the swing leg is on the
// stance sole's +y side, swingSideSign).

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class LateralSeparation final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "lateral_separation"; }
  std::string_view source() const override { return "(31)"; }
  std::string_view label() const override { return "lateral separation"; }
  std::string_view unit() const override { return "m"; }
  FamilyScope scope() const override { return FamilyScope::CornerSample; }
  void declare(const FamilyContext& c, int k, int j, RowDeclarations& rows) const override {
    rows.oneSided(std::string("swing ") + kSoleCornerNames[j] + " y" +
                      atTime(c.parametrization.sampleTime_s(k)),
                  c.settings.contact.sole_width_m / 2 + c.settings.geometry.min_lateral_gap_m,
                  Sense::AtLeast);
  }
  void evaluateSample(const FamilyContext& c, const SampleData& s,
                      const RowBlock& rows) const override {
    const Pose& X = *s.X_S_sole;
    const double sg = c.lateral_sign;
    double coef[4][5];  // of dL's rows v_y, v_z, ω_x, ω_y, ω_z: y of v − (R c) × ω
    for (int j = 0; j < 4; ++j) {
      rows.at(j, 0) = sg * (X * c.sole_corners_m[j]).y();
      const Eigen::Vector3d rc = X.R_AB * c.sole_corners_m[j];
      double* cf = coef[j];
      cf[0] = sg, cf[1] = 0, cf[2] = -sg * rc.z(), cf[3] = 0, cf[4] = sg * rc.x();
    }
    if (rows.gradient)
      combineRows5(s.dL, s.np, &coef[0][0], 4, rows.gradient, rows.gradientItemStride(), s.np);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> lateralSeparationFamily() {
  return std::make_shared<LateralSeparation>();
}

}  // namespace gs::constraints
