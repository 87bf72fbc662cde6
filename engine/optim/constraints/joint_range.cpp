// (27) q_i,min ≤ q_i ≤ q_i,max: each joint within its range at each sample, one two-sided
// row per joint and sample (two one-sided rows where the bounds are equal).

#include "dynamics/gradient_clones.hpp"
#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

constexpr int J = kChainJoints;

/// Joint i's two rows (lower, upper): dq_i/dP twice; entry i of each intermediate
/// configuration (weights wq_{1+m}) and row i of bq (12x19 row-major, [qdT | pose]).
GS_GRADIENT_CLONES void rangeRows(const double* __restrict wq, int n, const double* __restrict bq,
                                  double* __restrict g, int item_stride, int np) {
  const int o = J * (n - 1);
  for (int i = 0; i < J; ++i) {
    double* glo = g + item_stride * i;
    double* gup = glo + np;
    for (int l = 0; l < o; ++l) glo[l] = gup[l] = 0.0;
    for (int m = 0; m < n - 1; ++m) glo[J * m + i] = gup[J * m + i] = wq[1 + m];
    for (int l = 0; l < 19; ++l) glo[o + l] = gup[o + l] = bq[19 * i + l];
  }
}

class JointRange final : public ConstraintFamily {
 public:
  std::string_view name() const override { return "joint_range"; }
  std::string_view source() const override { return "(27)"; }
  std::string_view label() const override { return "joint range"; }
  std::string_view unit() const override { return "rad"; }
  FamilyScope scope() const override { return FamilyScope::JointSample; }
  void declare(const FamilyContext& c, int k, int i, RowDeclarations& rows) const override {
    const std::string j = c.chain.joints()[i].name, t = atTime(c.parametrization.sampleTime_s(k));
    rows.interval("range " + j + " lower" + t, c.limits.lower_rad[i], Sense::AtLeast,
                  "range " + j + " upper" + t, c.limits.upper_rad[i], Sense::AtMost);
  }
  void evaluateSample(const FamilyContext& /*c*/, const SampleData& s,
                      const RowBlock& rows) const override {
    const Vector12d& q = *s.q_rad;
    for (int i = 0; i < J; ++i) rows.at(i, 0) = rows.at(i, 1) = q[i];
    if (rows.gradient)
      rangeRows(s.wq, s.segments, s.bq, rows.gradient, rows.gradientItemStride(), s.np);
  }
};

}  // namespace

std::shared_ptr<const ConstraintFamily> jointRangeFamily() {
  return std::make_shared<JointRange>();
}

}  // namespace gs::constraints
