// The rear (old stance) foot leaves the ground at the impact (the paper's section 3.3 has the
// impact with the swing foot alone): every corner c of the rear sole moves up just after it,
// v_z = v0_z + (ω0 × c)_z ≥ 0, from the trunk-side velocity V⁺ of the impact map.

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

class RearFootTakeoff final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "rear_foot_takeoff"; }
  std::string_view source() const override { return "section 3.3, instantaneous double support"; }
  std::string_view label() const override { return "rear-foot take-off"; }
  std::string_view unit() const override { return "m/s"; }
  FamilyScope scope() const override { return FamilyScope::Step; }
  void declare(const FamilyContext& /*c*/, int /*k*/, int /*item*/,
               RowDeclarations& rows) const override {
    for (int j = 0; j < 4; ++j) {
      rows.setSubject(kSoleCornerNames[j]);
      rows.oneSided(std::string("rear ") + kSoleCornerNames[j] + " vz after impact", 0.0,
                    Sense::AtLeast);
    }
  }
  void evaluateStep(const FamilyContext& c, const StepData& s,
                    const RowBlock& rows) const override {
    const Vector18d& V = s.step->impact.V_plus;
    const Eigen::Vector3d v0 = V.head<3>(), w0 = V.segment<3>(3);
    for (int j = 0; j < 4; ++j) {
      // v_z = v0_z + ω0_x c_y − ω0_y c_x
      const Eigen::Vector3d& cj = c.sole_corners_m[j];
      rows.at(0, j) = (v0 + w0.cross(cj)).z();
      if (rows.gradient) {
        const auto& Vq = s.impact->dVplus_dqd;
        const auto& Vp = *s.dVplus_dpose;
        const Eigen::Matrix<double, 1, 12> qdT =
            Vq.row(2) + cj.y() * Vq.row(3) - cj.x() * Vq.row(4);
        s.sparseRow(rows.gradientRow(0, j), Vp.row(2) + cj.y() * Vp.row(3) - cj.x() * Vp.row(4),
                    &qdT);
      }
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> rearFootTakeoffFamily() {
  return std::make_shared<RearFootTakeoff>();
}

}  // namespace gs::constraints
