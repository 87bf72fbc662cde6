// The row-combination kernels the families share (families.hpp).

#include "dynamics/gradient_clones.hpp"
#include "optim/constraints/families.hpp"

namespace gs::constraints {
namespace {

/// dst row o = Σ_s coef[kSrc o + s] · src row s (or added to dst with `accumulate`). Row by
/// row, each row's coefficients broadcast once.
template <int kSrc>
GS_GRADIENT_CLONES void combineRows(const double* __restrict src, int src_stride,
                                    const double* __restrict coef, int nout, double* __restrict dst,
                                    int dst_stride, int np, bool accumulate) {
  using simd::V4;
  const int np4 = np & ~3;
  for (int o = 0; o < nout; ++o) {
    const double* c = coef + kSrc * o;
    double* y = dst + dst_stride * o;
    for (int l = 0; l < np4; l += 4) {
      V4 sum;
      if (accumulate) {
        GS_LOAD4(sum, y + l);
      } else {
        sum = V4{};
      }
      for (int s = 0; s < kSrc; ++s) {
        V4 x;
        GS_LOAD4(x, src + src_stride * s + l);
        sum += c[s] * x;
      }
      GS_STORE4(y + l, sum);
    }
    for (int l = np4; l < np; ++l) {
      double sum = accumulate ? y[l] : 0.0;
      for (int s = 0; s < kSrc; ++s) sum += c[s] * src[src_stride * s + l];
      y[l] = sum;
    }
  }
}

}  // namespace

void combineRows5(const double* src, int src_stride, const double* coef, int nout, double* dst,
                  int dst_stride, int np) {
  combineRows<5>(src, src_stride, coef, nout, dst, dst_stride, np, false);
}

void accumulateRows12(const double* src, int src_stride, const double* coef, double* dst, int np) {
  combineRows<12>(src, src_stride, coef, 1, dst, np, np, true);
}

}  // namespace gs::constraints
