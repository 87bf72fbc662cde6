// The paper's set-up solved by SLSQP with exact gradients: converges with every constraint
// satisfied, deterministically; momentum is periodic over a cycle; cancel is prompt.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "model/model.hpp"
#include "optim/solver.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

class Solver : public ::testing::Test {
 protected:
  Model model_ = Model::loadUrdfFile(spejblUrdf());
  StanceChain chain_ = StanceChain::build(model_);
  GaitProblem problem_{model_, chain_, GaitProblemSettings{}, JointLimitSet::fromChain(chain_)};
};

TEST_F(Solver, PaperSetUpConvergesFeasiblyAndDeterministically) {
  const Eigen::VectorXd P0 = defaultInitialGuess(chain_, problem_);
  const SolveResult a = solveGait(chain_, problem_, P0, SolverSettings{});
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.message;
  EXPECT_LE(a.evaluation.maxViolation(), 1e-6);
  const ContactSettings& c = problem_.settings().contact;
  for (const Eigen::Vector2d& cop : a.evaluation.cop_S_m) {
    EXPECT_LE(cop.x(), 0.0);
    EXPECT_GE(cop.x(), -c.sole_length_m);
    EXPECT_LE(std::abs(cop.y()), c.sole_width_m / 2);
  }
  EXPECT_GT(a.evaluation.step.half_step_length_m, 0.05);
  const SolveResult b = solveGait(chain_, problem_, P0, SolverSettings{});
  EXPECT_EQ(a.P, b.P) << "not bit-identical";
  EXPECT_EQ(a.evaluation.cost_J, b.evaluation.cost_J);
  EXPECT_EQ(a.evaluations, b.evaluations);
  // Figures to set against the paper (docs/paper-comparison.md, issue #3), recorded in the
  // test's XML output: --gtest_output=xml:solver.xml.
  double fz_mean = 0, cop_margin = 1e9;
  for (size_t k = 0; k < a.evaluation.ground.size(); ++k) {
    fz_mean += a.evaluation.ground[k].force_S_N.z() / a.evaluation.ground.size();
    const Eigen::Vector2d& cop = a.evaluation.cop_S_m[k];
    cop_margin = std::min({cop_margin, -cop.x(), cop.x() + c.sole_length_m, c.sole_width_m / 2 - std::abs(cop.y())});
  }
  auto record = [&](const char* key, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    RecordProperty(key, buf);
  };
  record("cost_J", a.evaluation.cost_J);
  record("half_step_m", a.evaluation.step.half_step_length_m);
  record("speed_mps", a.evaluation.step.half_step_length_m / problem_.settings().timing.step_duration_s);
  record("mean_normal_force_N", fz_mean);
  record("min_cop_margin_m", cop_margin);
  record("impulse_z_Ns", a.evaluation.step.impact.impulse_S.z());
  record("evaluations", a.evaluations);
  record("wall_time_s", a.wall_time_s);

  // Momentum over a cycle: ∫F_z dt + I_z = m g T_s, ∫F_x dt + I_x = 0 (trapezoid rule).
  const GaitEvaluation& ev = a.evaluation;
  double Fz = 0, Fx = 0;
  for (size_t k = 0; k + 1 < ev.ground.size(); ++k) {
    const double dt = ev.step.t_s[k + 1] - ev.step.t_s[k];
    Fz += 0.5 * dt * (ev.ground[k].force_S_N.z() + ev.ground[k + 1].force_S_N.z());
    Fx += 0.5 * dt * (ev.ground[k].force_S_N.x() + ev.ground[k + 1].force_S_N.x());
  }
  const double mgT = chain_.totalMass_kg() * 9.81 * problem_.settings().timing.step_duration_s;
  EXPECT_NEAR(Fz + ev.step.impact.impulse_S.z(), mgT, 0.01 * mgT);
  EXPECT_NEAR(Fx + ev.step.impact.impulse_S.x(), 0.0, 0.01 * mgT);
}

// The model is mirror-symmetric, so standing on the left sole is the mirror image of the
// paper's right-stance problem: the same cost, step and active constraints, with every
// lateral quantity of the pose on the other side (found by fuzz_study: the default start
// and the pose's bounds used to put the swing foot at +y whichever sole was the stance).
TEST_F(Solver, ALeftStanceFootSolvesTheMirrorImageOfTheRightStanceProblem) {
  const StanceChain left = StanceChain::build(model_, "l_sole");
  const GaitProblem mirrored(model_, left, GaitProblemSettings{}, JointLimitSet::fromChain(left));
  EXPECT_EQ(problem_.lateralSign(), 1.0);
  EXPECT_EQ(mirrored.lateralSign(), -1.0);
  const SolveResult r = solveGait(chain_, problem_, defaultInitialGuess(chain_, problem_), SolverSettings{});
  const SolveResult l = solveGait(left, mirrored, defaultInitialGuess(left, mirrored), SolverSettings{});
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  ASSERT_EQ(l.status, SolveStatus::Converged) << l.message;
  EXPECT_LE(l.evaluation.maxViolation(), 1e-6);
  EXPECT_NEAR(l.evaluation.cost_J, r.evaluation.cost_J, 1e-6 * r.evaluation.cost_J);
  EXPECT_NEAR(l.evaluation.step.half_step_length_m, r.evaluation.step.half_step_length_m, 1e-6);
  const int o = 12 * problem_.settings().timing.segments;  // the pose: x, y, yaw of the rear sole; pelvis x, y, z, pitch
  for (int i = 0; i < 7; ++i) {
    const double mirror = (i == 1 || i == 2 || i == 4) ? -1.0 : 1.0;  // y and yaw change sign
    EXPECT_NEAR(l.P[o + i], mirror * r.P[o + i], 1e-5) << "pose entry " << i;
  }
  const ContactSettings& c = mirrored.settings().contact;
  for (const Eigen::Vector2d& cop : l.evaluation.cop_S_m) EXPECT_LE(std::abs(cop.y()), c.sole_width_m / 2);
}

TEST_F(Solver, CancelReturnsPromptlyWithTheBestFeasiblePoint) {
  std::atomic<bool> cancel{false};
  std::chrono::steady_clock::time_point requested;
  int seen = 0;
  const SolveResult r = solveGait(chain_, problem_, defaultInitialGuess(chain_, problem_), SolverSettings{},
                                  [&](const IterationReport& it) {
                                    seen = it.evaluation;
                                    if (it.evaluation >= 20 && !cancel) {
                                      requested = std::chrono::steady_clock::now();
                                      cancel = true;
                                    }
                                  },
                                  &cancel);
  const double latency_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - requested).count();
  EXPECT_EQ(r.status, SolveStatus::Cancelled) << r.message;
  EXPECT_GE(seen, 20);
  EXPECT_LE(seen, 21) << "evaluations went on after the cancel";
#ifdef GAITSTUDIO_SANITIZER_BUILD
  const double bound_s = 0.75;  // ASan/TSan run the evaluations up to ~15 times slower (TSan measured 0.073 s)
#else
  const double bound_s = 0.05;
#endif
  EXPECT_LT(latency_s, bound_s) << "cancel took " << latency_s << " s";
  EXPECT_EQ(r.P.size(), problem_.parametrization().parameterCount());
}

}  // namespace
}  // namespace gs::test

namespace gs::test {
namespace {

TEST_F(Solver, AnInfeasibleEndIsRestartedAtMostTwice) {
  // 2 m/s imposed is out of this robot's reach: every SLSQP run ends at an infeasible point,
  // so the solver restarts it (fresh quasi-Newton matrix, from where it stopped) twice, then
  // reports the problem infeasible, naming the violated constraints and the restarts.
  GaitProblemSettings s;
  s.imposed_speed_mps = 2.0;
  const GaitProblem fast(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const SolverSettings settings;
  const SolveResult r = solveGait(chain_, fast, defaultInitialGuess(chain_, fast), settings);
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << r.message;
  EXPECT_EQ(r.restarts, 2);
  EXPECT_NE(r.message.find("violated: "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("(SLSQP restarted 2 times)"), std::string::npos) << r.message;
  EXPECT_LE(r.evaluations, settings.max_evaluations);
}

TEST_F(Solver, AStalledColdStartIsRestartedAndConverges) {
  // Between 0.40 and 0.45 m/s imposed, from the default start, the first SLSQP run can stall
  // at an infeasible point (its quasi-Newton matrix steers the QP badly) although the problem
  // is feasible: the restart from where it stopped, with a fresh matrix, converges
  // (docs/performance.md, "Solve"). Which of these speeds stalls depends on SLSQP's path to
  // the last bit of the gradients: 0.44 m/s with the gradient kernels of 2026-12-13, 0.45 and
  // then 0.40 m/s after later changes to them. So the test solves all three: each must
  // converge, and in the release build (GCC, the AVX2 gradient kernels) at least one must have
  // converged through a restart. The sanitizer builds (clang 14, the baseline kernels) take
  // other paths; there only convergence is checked.
  int restarted = 0;
  for (const double v : {0.40, 0.44, 0.45}) {
    SCOPED_TRACE(testing::Message() << v << " m/s");
    GaitProblemSettings s;
    s.imposed_speed_mps = v;
    const GaitProblem fast(model_, chain_, s, JointLimitSet::fromChain(chain_));
    const SolveResult r = solveGait(chain_, fast, defaultInitialGuess(chain_, fast), SolverSettings{});
    ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
    EXPECT_LE(r.evaluation.maxViolation(), 1e-6);
    EXPECT_NEAR(r.evaluation.step.half_step_length_m / s.timing.step_duration_s, v, 1e-6);
    if (r.restarts >= 1) {
      ++restarted;
      EXPECT_NE(r.message.find("restarted"), std::string::npos) << r.message;
    }
  }
#ifndef GAITSTUDIO_SANITIZER_BUILD
  EXPECT_GE(restarted, 1) << "the restart path was not exercised: pick other speeds for this test";
#else
  (void)restarted;
#endif
}

TEST_F(Solver, RestartsNeverExceedTheEvaluationBudget) {
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.44;
  const GaitProblem fast(model_, chain_, s, JointLimitSet::fromChain(chain_));
  SolverSettings few;
  few.max_evaluations = 30;
  const SolveResult r = solveGait(chain_, fast, defaultInitialGuess(chain_, fast), few);
  EXPECT_LE(r.evaluations, 30);
  EXPECT_EQ(r.status, SolveStatus::IterationLimit) << r.message;
}

}  // namespace
}  // namespace gs::test
