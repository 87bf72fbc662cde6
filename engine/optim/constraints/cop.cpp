// (36)–(37) The centre of pressure inside the stance sole at each sample, in S (origin at the
// toe middle): −L_p ≤ x ≤ 0 (one two-sided row: front, heel) and |y| ≤ l_p / 2.
// x = −M_y / F_z, y = M_x / F_z, with F_z kept off zero so that a lifted foot reads as
// violated.

#include <algorithm>
#include <cmath>

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class CenterOfPressure final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "cop"; }
  std::string_view source() const override { return "(36), (37)"; }
  std::string_view label() const override { return "CoP"; }
  std::string_view unit() const override { return "m"; }
  FamilyScope scope() const override { return FamilyScope::Sample; }
  void declare(const FamilyContext& c, int k, int /*item*/, RowDeclarations& rows) const override {
    const std::string t = atTime(c.parametrization.sampleTime_s(k));
    const ContactSettings& sole = c.settings.contact;
    rows.interval("CoP x front" + t, 0.0, Sense::AtMost, "CoP x heel" + t, -sole.sole_length_m,
                  Sense::AtLeast);                                     // (37)
    rows.oneSided("CoP y" + t, sole.sole_width_m / 2, Sense::AtMost);  // (36)
  }
  void evaluateSample(const FamilyContext& /*c*/, const SampleData& s,
                      const RowBlock& rows) const override {
    const GroundWrench& w = *s.ground;
    const double fz = w.force_S_N.z(), fz_safe = std::max(fz, 1e-9);
    const Eigen::Vector2d cop(-w.moment_S_Nm.y() / fz_safe, w.moment_S_Nm.x() / fz_safe);
    rows.at(0, 0) = cop.x();
    rows.at(0, 1) = cop.x();
    rows.at(0, 2) = std::abs(cop.y());
    if (rows.gradient) {  // rows F_z, M_x, M_y of dY
      const double dfz = fz > 1e-9 ? 1.0 : 0.0;
      const double cx = -(cop.x() * dfz) / fz_safe, sy = signOf(cop.y()) / fz_safe;
      const double coef[3][5] = {{0, 0, cx, 0, -1 / fz_safe},
                                 {0, 0, cx, 0, -1 / fz_safe},
                                 {0, 0, -sy * cop.y() * dfz, sy, 0}};
      combineRows5(s.dY, s.np, &coef[0][0], 3, rows.gradient, s.np, s.np);
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> copFamily() {
  return std::make_shared<CenterOfPressure>();
}

}  // namespace gs::constraints
