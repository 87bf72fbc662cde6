// The actuator's torque–speed envelope (issue #16, "Servos and energy"): at each sample, each
// joint with a stall torque Γ_s and a no-load speed ω₀ (study joints.<joint>.stall_torque_Nm,
// .no_load_speed_radps) keeps |Γ| ≤ Γ_s (1 − |q̇| / ω₀), the straight-line envelope of a DC
// servo. The region is the diamond |Γ| + (Γ_s / ω₀) |q̇| ≤ Γ_s, written as its four smooth
// faces σ_Γ Γ + σ_q (Γ_s / ω₀) q̇ ≤ Γ_s (σ = ±1), so every row is linear in (Γ, q̇) and its
// gradient is exact everywhere, also at q̇ = 0 and Γ = 0 where |·| has a kink. Joints without
// an envelope have no rows; a study with none has no rows at all (the layout is unchanged).

#include <string>

#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

constexpr int J = kChainJoints;
/// The four faces, in row order: (σ_Γ, σ_q).
constexpr double kFaces[4][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
const char* const kFaceNames[4] = {"Γ+ q̇+", "Γ+ q̇-", "Γ- q̇+", "Γ- q̇-"};

bool hasEnvelope(const JointLimitSet& l, int i) {
  return l.stall_torque_Nm[i] > 0 && l.no_load_speed_radps[i] > 0;
}

class ActuatorEnvelope final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "actuator_envelope"; }
  std::string_view source() const override { return "servo torque-speed envelope"; }
  std::string_view label() const override { return "torque-speed envelope"; }
  std::string_view unit() const override { return "N·m"; }
  FamilyScope scope() const override { return FamilyScope::Sample; }
  void declare(const FamilyContext& c, int k, int /*item*/, RowDeclarations& rows) const override {
    for (int i = 0; i < J; ++i) {
      if (!hasEnvelope(c.limits, i)) continue;
      rows.setSubject(c.chain.joints()[i].name);
      for (int f = 0; f < 4; ++f)
        rows.oneSided("envelope " + c.chain.joints()[i].name + " " + kFaceNames[f] +
                          atTime(c.parametrization.sampleTime_s(k)),
                      c.limits.stall_torque_Nm[i], Sense::AtMost);
    }
  }
  void evaluateSample(const FamilyContext& c, const SampleData& s,
                      const RowBlock& rows) const override {
    const Vector12d& tau = *s.torque_Nm;
    const Vector12d& qd = *s.qd_radps;
    const int n = s.segments;
    const int o = J * (n - 1);
    int r = 0;
    for (int i = 0; i < J; ++i) {
      if (!hasEnvelope(c.limits, i)) continue;
      const double slope_Nms = c.limits.stall_torque_Nm[i] / c.limits.no_load_speed_radps[i];
      for (int f = 0; f < 4; ++f, ++r) {
        const double st = kFaces[f][0], sq = kFaces[f][1] * slope_Nms;
        rows.at(0, r) = st * tau[i] + sq * qd[i];
        if (!rows.gradient) continue;
        // dΓ_i/dP is dY's row 6 + i; dq̇_i/dP: the weights wqd on entry i of each intermediate
        // configuration, row i of bqd on [qdT | pose] (as joint_velocity.cpp).
        double* g = rows.gradientRow(0, r);
        const double* yt = s.dY + static_cast<std::ptrdiff_t>(s.np) * (6 + i);
        for (int l = 0; l < s.np; ++l) g[l] = st * yt[l];
        for (int m = 0; m < n - 1; ++m) g[J * m + i] += sq * s.wqd[1 + m];
        for (int l = 0; l < 19; ++l) g[o + l] += sq * s.bqd[19 * i + l];
      }
    }
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> actuatorEnvelopeFamily() {
  return std::make_shared<ActuatorEnvelope>();
}

}  // namespace gs::constraints
