// (25) |Γ_i| ≤ Γ_i,max: each joint's torque at each sample within its effort limit.

#include "dynamics/gradient_clones.hpp"
#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

constexpr int J = kChainJoints;

/// Joint i's row: dY's row 6 + i (dτ_i/dP) times the sign of τ_i.
GS_GRADIENT_CLONES void torqueRows(const double* __restrict dY, const double* __restrict tau,
                                   double* __restrict g, int item_stride, int np) {
  for (int i = 0; i < J; ++i) {
    const double st = signOf(tau[i]);
    const double* yt = dY + np * (6 + i);
    double* gt = g + item_stride * i;
    for (int l = 0; l < np; ++l) gt[l] = st * yt[l];
  }
}

class Torque final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "torque"; }
  std::string_view source() const override { return "(25)"; }
  std::string_view label() const override { return "torque"; }
  std::string_view unit() const override { return "N·m"; }
  FamilyScope scope() const override { return FamilyScope::JointSample; }
  void declare(const FamilyContext& c, int k, int i, RowDeclarations& rows) const override {
    rows.oneSided("torque " + c.chain.joints()[i].name + atTime(c.parametrization.sampleTime_s(k)),
                  c.limits.effort_Nm[i], Sense::AtMost);
  }
  void evaluateSample(const FamilyContext& /*c*/, const SampleData& s,
                      const RowBlock& rows) const override {
    const Vector12d& tau = *s.torque_Nm;
    for (int i = 0; i < J; ++i) rows.at(i, 0) = std::abs(tau[i]);
    if (rows.gradient) torqueRows(s.dY, tau.data(), rows.gradient, rows.gradientItemStride(), s.np);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> torqueFamily() {
  return std::make_shared<Torque>();
}

}  // namespace gs::constraints
