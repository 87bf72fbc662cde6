// The swing foot clear of the ground (the paper's section 3.3 names the swing-sole corners'
// positions; its text gives no equation number): every corner's height z ≥ c · 4 s (1 − s),
// s = t / T_s, at the samples strictly inside the swing (zero at lift-off and touchdown, c =
// geometry.swing_clearance_m at mid-step).

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class SwingClearance final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "swing_clearance"; }
  std::string_view source() const override { return "section 3.3, swing-foot corners"; }
  std::string_view label() const override { return "swing clearance"; }
  std::string_view unit() const override { return "m"; }
  FamilyScope scope() const override { return FamilyScope::CornerSample; }
  void declare(const FamilyContext& c, int k, int j, RowDeclarations& rows) const override {
    const int N = c.settings.timing.samples;
    if (k == 0 || k == N - 1) return;
    const double t = c.parametrization.sampleTime_s(k);
    const double s = t / c.settings.timing.step_duration_s;
    rows.oneSided(std::string("swing ") + kSoleCornerNames[j] + " z" + atTime(t),
                  c.settings.geometry.swing_clearance_m * 4 * s * (1 - s), Sense::AtLeast);
  }
  void evaluateSample(const FamilyContext& c, const SampleData& s,
                      const RowBlock& rows) const override {
    const Pose& X = *s.X_S_sole;
    double coef[4][5];  // of dL's rows v_y, v_z, ω_x, ω_y, ω_z: z of v − (R c) × ω
    for (int j = 0; j < 4; ++j) {
      rows.at(j, 0) = (X * c.sole_corners_m[j]).z();
      const Eigen::Vector3d rc = X.R_AB * c.sole_corners_m[j];
      double* cf = coef[j];
      cf[0] = 0, cf[1] = 1, cf[2] = rc.y(), cf[3] = -rc.x(), cf[4] = 0;
    }
    if (rows.gradient)
      combineRows5(s.dL, s.np, &coef[0][0], 4, rows.gradient, rows.gradientItemStride(), s.np);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> swingClearanceFamily() {
  return std::make_shared<SwingClearance>();
}

}  // namespace gs::constraints
