// The own SQP (optim/sqp.hpp) on problems whose answers are known: its subproblem against the
// KKT conditions and against itself with other rows watched first; the outer iteration on
// Hock & Schittkowski's problem 71 and on a bound-constrained Rosenbrock.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "optim/sqp.hpp"

namespace gs::test {
namespace {

struct RandomQp {
  Eigen::MatrixXd B;
  Eigen::VectorXd g, cE, cI;
  RowMatrix AE, AI;
};

/// A strictly convex QP whose rows hold at some point x0 (so it is feasible), many of them
/// binding at the unconstrained minimiser.
RandomQp randomQp(int n, int me, int mi, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  RandomQp q;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = N(rng);
  q.B = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  q.g.resize(n);
  for (int i = 0; i < n; ++i) q.g[i] = 5.0 * N(rng);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  Eigen::VectorXd x0(n);  // inside every box of the tests (|x0| ≤ 0.3)
  for (int i = 0; i < n; ++i) x0[i] = U(rng);
  q.AE.resize(me, n);
  q.AI.resize(mi, n);
  for (int k = 0; k < me; ++k)
    for (int j = 0; j < n; ++j) q.AE(k, j) = N(rng);
  for (int k = 0; k < mi; ++k)
    for (int j = 0; j < n; ++j) q.AI(k, j) = N(rng);
  q.cE = -q.AE * x0;  // AE x0 + cE = 0
  q.cI.resize(mi);
  for (int k = 0; k < mi; ++k) q.cI[k] = -q.AI.row(k).dot(x0) - std::abs(N(rng));  // slack > 0
  return q;
}

QpProblem problemOf(const RandomQp& q, double box) {
  QpProblem p;
  p.B = &q.B;
  p.g = &q.g;
  p.AE = &q.AE;
  p.cE = &q.cE;
  p.AI = &q.AI;
  p.cI = &q.cI;
  const auto n = q.g.size();
  p.lo = Eigen::VectorXd::Constant(n, -box);
  p.hi = Eigen::VectorXd::Constant(n, box);
  return p;
}

TEST(SqpSubproblem, RandomQpsMeetTheKktConditions) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const RandomQp q = randomQp(8, 2, 60, seed);
    const QpSolution s = solveQp(problemOf(q, std::numeric_limits<double>::infinity()));
    ASSERT_EQ(s.status, QpSolution::Status::Solved) << "seed " << seed;
    // Primal feasibility.
    EXPECT_LT((q.AE * s.d + q.cE).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    EXPECT_LT((q.AI * s.d + q.cI).maxCoeff(), 1e-9) << "seed " << seed;
    // Dual feasibility and complementarity.
    EXPECT_GE(s.lambda_I.minCoeff(), 0.0) << "seed " << seed;
    EXPECT_LT((s.lambda_I.array() * (q.AI * s.d + q.cI).array()).abs().maxCoeff(), 1e-9);
    // Stationarity: B d + g + AEᵀ λE + AIᵀ λI = 0.
    const Eigen::VectorXd r =
        q.B * s.d + q.g + q.AE.transpose() * s.lambda_E + q.AI.transpose() * s.lambda_I;
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-8 * (1.0 + q.g.cwiseAbs().maxCoeff())) << "seed " << seed;
    EXPECT_FALSE(s.active.empty()) << "seed " << seed << ": a QP with no active row tests little";
  }
}

// The rows watched first change the work, not the answer; the box as bounds is the box as rows.
TEST(SqpSubproblem, TheAnswerDependsNeitherOnTheWatchedRowsNorOnHowTheBoxIsGiven) {
  for (unsigned seed = 100; seed < 120; ++seed) {
    const RandomQp q = randomQp(10, 1, 200, seed);
    QpProblem none = problemOf(q, 0.4);
    const QpSolution a = solveQp(none);
    ASSERT_EQ(a.status, QpSolution::Status::Solved);
    QpProblem all = none;
    for (int k = 0; k < 200; ++k) all.hint.push_back(199 - k);
    const QpSolution b = solveQp(all);
    ASSERT_EQ(b.status, QpSolution::Status::Solved);
    EXPECT_LT((a.d - b.d).cwiseAbs().maxCoeff(), 1e-10) << "seed " << seed;
    EXPECT_GT(a.full_checks, b.full_checks - 1);
    // The same box as 20 more rows of AI.
    RandomQp r = q;
    r.AI.conservativeResize(220, 10);
    r.cI.conservativeResize(220);
    for (int j = 0; j < 10; ++j) {
      r.AI.row(200 + 2 * j).setZero();
      r.AI(200 + 2 * j, j) = 1.0;  // d_j − 0.4 ≤ 0
      r.cI[200 + 2 * j] = -0.4;
      r.AI.row(201 + 2 * j).setZero();
      r.AI(201 + 2 * j, j) = -1.0;  // −d_j − 0.4 ≤ 0
      r.cI[201 + 2 * j] = -0.4;
    }
    const QpSolution c = solveQp(problemOf(r, std::numeric_limits<double>::infinity()));
    ASSERT_EQ(c.status, QpSolution::Status::Solved);
    EXPECT_LT((a.d - c.d).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
  }
}

TEST(SqpSubproblem, ContradictoryRowsAreInfeasibleAndAnIndefiniteModelIsSaid) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2), cI(2);
  RowMatrix AI(2, 2);
  AI << 1, 0, -1, 0;  // d₀ ≤ −1 and d₀ ≥ 1
  cI << 1, 1;
  QpProblem p;
  p.B = &B;
  p.g = &g;
  p.AI = &AI;
  p.cI = &cI;
  p.lo = Eigen::VectorXd::Constant(2, -10);
  p.hi = Eigen::VectorXd::Constant(2, 10);
  EXPECT_EQ(solveQp(p).status, QpSolution::Status::Infeasible);
  B(1, 1) = -1;
  EXPECT_EQ(solveQp(p).status, QpSolution::Status::NotPositiveDefinite);
}

// Hock & Schittkowski 71: min x₁x₄(x₁+x₂+x₃) + x₃ with x₁x₂x₃x₄ ≥ 25, Σxᵢ² = 40, 1 ≤ x ≤ 5,
// from (1, 5, 5, 1); the optimum f* = 17.0140173 at (1, 4.7429994, 3.8211503, 1.3794082).
double hs71f(unsigned, const double* x, double* g, void*) {
  if (g) {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
}
void hs71c(unsigned, double* c, unsigned, const double* x, double* g, void*) {
  c[0] = 25 - x[0] * x[1] * x[2] * x[3];  // ≤ 0
  if (g) {
    g[0] = -x[1] * x[2] * x[3];
    g[1] = -x[0] * x[2] * x[3];
    g[2] = -x[0] * x[1] * x[3];
    g[3] = -x[0] * x[1] * x[2];
  }
}
void hs71h(unsigned, double* h, unsigned, const double* x, double* g, void*) {
  h[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40;
  if (g)
    for (int i = 0; i < 4; ++i) g[i] = 2 * x[i];
}

TEST(Sqp, HockSchittkowski71) {
  Sqp sqp(4);
  sqp.setBounds({1, 1, 1, 1}, {5, 5, 5, 5});
  sqp.setObjective(hs71f, nullptr);
  sqp.setInequalities(hs71c, nullptr, 1, 1e-10);
  sqp.setEqualities(hs71h, nullptr, 1, 1e-10);
  sqp.setFtolRel(1e-14);
  sqp.setXtolRel(1e-12);
  sqp.setMaxEval(500);
  std::vector<double> x{1, 5, 5, 1};
  double f = 0;
  const SqpEnd end = sqp.optimize(x, f);
  EXPECT_TRUE(end == SqpEnd::FtolReached || end == SqpEnd::XtolReached || end == SqpEnd::Stationary)
      << static_cast<int>(end);
  EXPECT_NEAR(f, 17.0140173, 1e-6);
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 4.7429994, 1e-5);
  EXPECT_NEAR(x[2], 3.8211503, 1e-5);
  EXPECT_NEAR(x[3], 1.3794082, 1e-5);
  EXPECT_LT(sqp.stats().iterations, 40);
}

// Rosenbrock in a box that cuts off its minimum (1, 1): x₁ ≤ 0.5 binds, and the optimum is
// (0.5, 0.25) with f = 0.25. No rows at all: the bounds alone.
double rosenbrock(unsigned, const double* x, double* g, void* calls) {
  ++*static_cast<int*>(calls);
  const double a = 1 - x[0], b = x[1] - x[0] * x[0];
  if (g) {
    g[0] = -2 * a - 400 * x[0] * b;
    g[1] = 200 * b;
  }
  return a * a + 100 * b * b;
}

TEST(Sqp, RosenbrockInABoxAndTheEvaluationLimit) {
  int calls = 0;
  Sqp sqp(2);
  sqp.setBounds({-2, -2}, {0.5, 2});
  sqp.setObjective(rosenbrock, &calls);
  sqp.setFtolRel(1e-15);
  sqp.setXtolRel(1e-12);
  sqp.setMaxEval(1000);
  std::vector<double> x{-1.2, 1.0};
  double f = 0;
  sqp.optimize(x, f);
  EXPECT_NEAR(x[0], 0.5, 1e-8);
  EXPECT_NEAR(x[1], 0.25, 1e-6);
  EXPECT_NEAR(f, 0.25, 1e-10);
  // The evaluation limit is a limit.
  sqp.setMaxEval(5);
  x = {-1.2, 1.0};
  EXPECT_EQ(sqp.optimize(x, f), SqpEnd::MaxEval);
  EXPECT_LE(sqp.stats().evaluations, 5);
}

struct Stopper {
  Sqp* sqp = nullptr;
  int calls = 0;
};
double stopsAtTheThirdCall(unsigned n, const double* x, double* g, void* p) {
  auto& s = *static_cast<Stopper*>(p);
  if (++s.calls == 3) s.sqp->forceStop();
  int ignored = 0;
  return rosenbrock(n, x, g, &ignored);
}

TEST(Sqp, AStopFromACallbackEndsTheRunAtOnceAndTheNextRunStartsAfresh) {
  Sqp sqp(2);
  Stopper st{&sqp};
  sqp.setBounds({-2, -2}, {2, 2});
  sqp.setObjective(stopsAtTheThirdCall, &st);
  sqp.setMaxEval(1000);
  std::vector<double> x{-1.2, 1.0};
  double f = 0;
  EXPECT_EQ(sqp.optimize(x, f), SqpEnd::ForcedStop);
  EXPECT_EQ(st.calls, 3);
  EXPECT_TRUE(std::isfinite(f));
  EXPECT_NE(sqp.optimize(x, f), SqpEnd::ForcedStop) << "the stop is not left standing";
}

// A point the callbacks cannot evaluate reads as a constant cost and a violated row, with zero
// gradients (the gait solver's convention): no step can help, and the run ends at once
// instead of repeating the same subproblem to the evaluation limit.
double flat(unsigned n, const double*, double* g, void*) {
  if (g) std::fill(g, g + n, 0.0);
  return 1e10;
}
void violatedFlat(unsigned m, double* c, unsigned n, const double*, double* g, void*) {
  std::fill(c, c + m, 1.0);
  if (g) std::fill(g, g + static_cast<size_t>(m) * n, 0.0);
}

TEST(Sqp, AnInfeasiblePointWithoutAStepEndsAtOnce) {
  Sqp sqp(3);
  sqp.setBounds({-1, -1, -1}, {1, 1, 1});
  sqp.setObjective(flat, nullptr);
  sqp.setInequalities(violatedFlat, nullptr, 4, 1e-9);
  sqp.setMaxEval(500);
  std::vector<double> x{0.1, 0.2, 0.3};
  double f = 0;
  EXPECT_EQ(sqp.optimize(x, f), SqpEnd::Roundoff);
  EXPECT_LE(sqp.stats().evaluations, 3);
  EXPECT_EQ(x, (std::vector<double>{0.1, 0.2, 0.3}));
}

}  // namespace
}  // namespace gs::test
