// (26) |q̇_i| ≤ q̇_i,max: each joint's rate at each sample within its velocity limit.

#include "dynamics/gradient_clones.hpp"
#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

constexpr int J = kChainJoints;

/// Joint i's row: sgn(q̇_i) dq̇_i/dP. q̇_i depends on the intermediate configurations only
/// through their entry i (weights wqd_{1+m}), and on qd(T_s) and the pose through row i of
/// bqd (12x19 row-major, [qdT | pose]).
GS_GRADIENT_CLONES void velocityRows(const double* __restrict qd, const double* __restrict wqd,
                                     int n, const double* __restrict bqd, double* __restrict g,
                                     int item_stride) {
  const int o = J * (n - 1);
  for (int i = 0; i < J; ++i) {
    double* gv = g + item_stride * i;
    const double sv = signOf(qd[i]);
    for (int l = 0; l < o; ++l) gv[l] = 0.0;
    for (int m = 0; m < n - 1; ++m) gv[J * m + i] = sv * wqd[1 + m];
    for (int l = 0; l < 19; ++l) gv[o + l] = sv * bqd[19 * i + l];
  }
}

class JointVelocity final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "joint_velocity"; }
  std::string_view source() const override { return "(26)"; }
  std::string_view label() const override { return "joint velocity"; }
  std::string_view unit() const override { return "rad/s"; }
  FamilyScope scope() const override { return FamilyScope::JointSample; }
  void declare(const FamilyContext& c, int k, int i, RowDeclarations& rows) const override {
    rows.oneSided(
        "velocity " + c.chain.joints()[i].name + atTime(c.parametrization.sampleTime_s(k)),
        c.limits.velocity_radps[i], Sense::AtMost);
  }
  void evaluateSample(const FamilyContext& /*c*/, const SampleData& s,
                      const RowBlock& rows) const override {
    const Vector12d& qd = *s.qd_radps;
    for (int i = 0; i < J; ++i) rows.at(i, 0) = std::abs(qd[i]);
    if (rows.gradient)
      velocityRows(qd.data(), s.wqd, s.segments, s.bqd, rows.gradient, rows.gradientItemStride());
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> jointVelocityFamily() {
  return std::make_shared<JointVelocity>();
}

}  // namespace gs::constraints
