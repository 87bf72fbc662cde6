// Clamped C2 cubic splines: interpolation, end slopes, C2 continuity at the knots, exact
// reproduction of cubics, and rates and accelerations that are the time derivatives.

#include <gtest/gtest.h>

#include <random>

#include "gait/spline.hpp"

namespace gs::test {
namespace {

Eigen::VectorXd randomData(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd d(n + 3);
  for (int i = 0; i < n + 3; ++i) d[i] = u(rng);
  return d;
}

TEST(Spline, InterpolatesKnotsAndEndSlopes) {
  std::mt19937_64 rng(31);
  for (int n : {1, 2, 3, 5, 8}) {
    const SplineBasis b(n, 0.58);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd d = randomData(n, rng);
      for (int k = 0; k <= n; ++k) EXPECT_NEAR(evaluateSpline(b, d, k * 0.58 / n).q, d[k], 1e-13);
      EXPECT_NEAR(evaluateSpline(b, d, 0.0).qd, d[n + 1], 1e-12);
      EXPECT_NEAR(evaluateSpline(b, d, 0.58).qd, d[n + 2], 1e-12);
    }
  }
}

TEST(Spline, IsTwiceContinuouslyDifferentiableAtInnerKnots) {
  std::mt19937_64 rng(32);
  const int n = 4;
  const SplineBasis b(n, 1.0);
  const double e = 1e-7;  // one-sided values extrapolated to the knot: O(e^2) apart if C2
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd d = randomData(n, rng);
    for (int k = 1; k < n; ++k) {
      const double t = k * 1.0 / n;
      const SplineValue l = evaluateSpline(b, d, t - e), r = evaluateSpline(b, d, t + e);
      EXPECT_NEAR(l.q + e * l.qd, r.q - e * r.qd, 1e-11);
      EXPECT_NEAR(l.qd + e * l.qdd, r.qd - e * r.qdd, 1e-9);
      EXPECT_NEAR(l.qdd, r.qdd, 1e-3);  // a jump would be O(1): jerk × 2e is ~1e-4
    }
  }
}

TEST(Spline, ReproducesACubicExactly) {
  // y = 1 - 2t + 3t^2 - 4t^3 is its own clamped cubic spline for any knots.
  auto y = [](double t) { return 1 - 2 * t + 3 * t * t - 4 * t * t * t; };
  auto yd = [](double t) { return -2 + 6 * t - 12 * t * t; };
  auto ydd = [](double t) { return 6 - 24 * t; };
  const int n = 3;
  const double T = 0.9;
  const SplineBasis b(n, T);
  Eigen::VectorXd d(n + 3);
  for (int k = 0; k <= n; ++k) d[k] = y(k * T / n);
  d[n + 1] = yd(0);
  d[n + 2] = yd(T);
  for (double t = 0; t <= T; t += 0.01) {
    const SplineValue v = evaluateSpline(b, d, t);
    EXPECT_NEAR(v.q, y(t), 1e-13);
    EXPECT_NEAR(v.qd, yd(t), 1e-12);
    EXPECT_NEAR(v.qdd, ydd(t), 1e-11);
  }
}

TEST(Spline, RatesAndAccelerationsAreTimeDerivatives) {
  std::mt19937_64 rng(33);
  const SplineBasis b(3, 0.58);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd d = randomData(3, rng);
    for (double t = 0.01; t < 0.57; t += 0.037) {
      const SplineValue v = evaluateSpline(b, d, t);
      EXPECT_NEAR(v.qd, (evaluateSpline(b, d, t + h).q - evaluateSpline(b, d, t - h).q) / (2 * h),
                  1e-7);
      EXPECT_NEAR(
          v.qdd, (evaluateSpline(b, d, t + h).qd - evaluateSpline(b, d, t - h).qd) / (2 * h), 1e-6);
    }
  }
}

TEST(Spline, BadSettingsAreRefused) {
  EXPECT_THROW(SplineBasis(0, 1.0), std::invalid_argument);
  EXPECT_THROW(SplineBasis(3, 0.0), std::invalid_argument);
  EXPECT_THROW(SplineBasis(3, -1.0), std::invalid_argument);
  EXPECT_THROW(SplineBasis(3, std::nan("")), std::invalid_argument);
  EXPECT_THROW(evaluateSpline(SplineBasis(3, 1.0), Eigen::VectorXd::Zero(5), 0.5),
               std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
