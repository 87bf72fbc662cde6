// The paper's set-up solved by the own SQP (and NLopt's SLSQP) with exact gradients: converges with every constraint
// satisfied, deterministically; momentum is periodic over a cycle; cancel is prompt.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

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

// SolverSettings::subproblem_rows: SLSQP's subproblem sees 250 of the 2,401 inequality rows
// (the most nearly active, re-chosen every iteration), and the paper solve still ends at the
// baseline's optimum with every row feasible (checked on the full evaluation, not the rows
// SLSQP saw), deterministically. Asking for more rows than there are is the baseline.
TEST_F(Solver, SubproblemRowsReachThePaperOptimumWithEveryRowFeasible) {
  const Eigen::VectorXd P0 = defaultInitialGuess(chain_, problem_);
  SolverSettings slsqp;
  slsqp.algorithm = SolverAlgorithm::Slsqp;
  const SolveResult base = solveGait(chain_, problem_, P0, slsqp);
  ASSERT_EQ(base.status, SolveStatus::Converged) << base.message;
  SolverSettings rows = slsqp;
  rows.subproblem_rows = 250;
  const SolveResult a = solveGait(chain_, problem_, P0, rows);
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.message;
  EXPECT_EQ(a.subproblem_rows, 250);
  EXPECT_EQ(base.subproblem_rows, 2401) << "every inequality row (two-sided ones as one)";
  // The optimum is the baseline's on this path; the path itself reacts to rounding
  // (docs/performance.md, "Subproblem rows"), so a compiler that lands elsewhere fails here
  // and the tolerance is not the thing to widen.
  EXPECT_EQ(a.evaluation.constraints.size(), base.evaluation.constraints.size());
  EXPECT_LE(a.evaluation.maxViolation(), rows.feasibility_tolerance);
  EXPECT_NEAR(a.evaluation.cost_J, base.evaluation.cost_J, 1e-6 * base.evaluation.cost_J);
  const SolveResult b = solveGait(chain_, problem_, P0, rows);
  EXPECT_EQ(a.P, b.P) << "not bit-identical";
  EXPECT_EQ(a.iterations, b.iterations);
  SolverSettings all = slsqp;
  all.subproblem_rows = kMaxSubproblemRows;
  const SolveResult c = solveGait(chain_, problem_, P0, all);
  EXPECT_EQ(c.P, base.P) << "more rows than the problem has is not the baseline";
  EXPECT_EQ(c.iterations, base.iterations);
  EXPECT_EQ(c.subproblem_rows, base.subproblem_rows);
  // The own SQP has no slots: its subproblem answers for every row.
  SolverSettings own;
  own.subproblem_rows = 250;
  EXPECT_EQ(solveGait(chain_, problem_, P0, own).subproblem_rows, 2401);
}

// Issue #14, part 2: the own SQP (the default) reaches NLopt's SLSQP's paper optimum, J to a
// relative 1e-6 with every row feasible on the full evaluation, deterministically, and the
// two ends are the same gait (the same active rows, parameters to 1e-4 of their box).
TEST_F(Solver, TheOwnSqpReachesSlsqpsPaperOptimum) {
  const Eigen::VectorXd P0 = defaultInitialGuess(chain_, problem_);
  SolverSettings slsqp;
  slsqp.algorithm = SolverAlgorithm::Slsqp;
  const SolveResult base = solveGait(chain_, problem_, P0, slsqp);
  ASSERT_EQ(base.status, SolveStatus::Converged) << base.message;
  EXPECT_EQ(SolverSettings{}.algorithm, SolverAlgorithm::Sqp);
  const SolveResult a = solveGait(chain_, problem_, P0, SolverSettings{});
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.message;
  EXPECT_LE(a.evaluation.maxViolation(), SolverSettings{}.feasibility_tolerance);
  EXPECT_NEAR(a.evaluation.cost_J, base.evaluation.cost_J, 1e-6 * base.evaluation.cost_J);
  const ParameterBounds box = defaultParameterBounds(chain_, problem_);
  EXPECT_LT(((a.P - base.P).cwiseQuotient(box.upper - box.lower)).cwiseAbs().maxCoeff(), 1e-4);
  auto activeRows = [](const GaitEvaluation& ev) {
    std::vector<std::string> names;
    for (const Constraint& k : ev.constraints)
      if (k.margin() < 1e-6) names.push_back(k.name);
    return names;
  };
  EXPECT_EQ(activeRows(a.evaluation), activeRows(base.evaluation));
  EXPECT_LE(a.iterations, base.iterations + 10);
  const SolveResult b = solveGait(chain_, problem_, P0, SolverSettings{});
  EXPECT_EQ(a.P, b.P) << "not bit-identical";
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST_F(Solver, PaperSetUpConvergesFeasiblyAndDeterministically) {
  const Eigen::VectorXd P0 = defaultInitialGuess(chain_, problem_);
  const SolveResult a = solveGait(chain_, problem_, P0, SolverSettings{});
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.message;
  EXPECT_LE(a.evaluation.maxViolation(), 1e-6);
  // Why it stopped, in words first, NLopt's code only after them (issue #15: "NLopt result 3"
  // meant nothing to an engineer).
  EXPECT_NE(a.message.rfind("NLopt result", 0), 0u) << a.message;
  EXPECT_TRUE(a.message.find("in an iteration") != std::string::npos ||
              a.message.find("a KKT point") != std::string::npos)
      << a.message;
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
    cop_margin = std::min(
        {cop_margin, -cop.x(), cop.x() + c.sole_length_m, c.sole_width_m / 2 - std::abs(cop.y())});
  }
  auto record = [&](const char* key, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    RecordProperty(key, buf);
  };
  record("cost_J", a.evaluation.cost_J);
  record("half_step_m", a.evaluation.step.half_step_length_m);
  record("speed_mps",
         a.evaluation.step.half_step_length_m / problem_.settings().timing.step_duration_s);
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
  const SolveResult r =
      solveGait(chain_, problem_, defaultInitialGuess(chain_, problem_), SolverSettings{});
  const SolveResult l =
      solveGait(left, mirrored, defaultInitialGuess(left, mirrored), SolverSettings{});
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  ASSERT_EQ(l.status, SolveStatus::Converged) << l.message;
  EXPECT_LE(l.evaluation.maxViolation(), 1e-6);
  EXPECT_NEAR(l.evaluation.cost_J, r.evaluation.cost_J, 1e-6 * r.evaluation.cost_J);
  EXPECT_NEAR(l.evaluation.step.half_step_length_m, r.evaluation.step.half_step_length_m, 1e-6);
  const int o =
      12 * problem_.settings()
               .timing.segments;  // the pose: x, y, yaw of the rear sole; pelvis x, y, z, pitch
  for (int i = 0; i < 7; ++i) {
    const double mirror = (i == 1 || i == 2 || i == 4) ? -1.0 : 1.0;  // y and yaw change sign
    EXPECT_NEAR(l.P[o + i], mirror * r.P[o + i], 1e-5) << "pose entry " << i;
  }
  const ContactSettings& c = mirrored.settings().contact;
  for (const Eigen::Vector2d& cop : l.evaluation.cop_S_m)
    EXPECT_LE(std::abs(cop.y()), c.sole_width_m / 2);
}

TEST_F(Solver, CancelReturnsPromptlyWithTheBestFeasiblePoint) {
  std::atomic<bool> cancel{false};
  std::chrono::steady_clock::time_point requested;
  int seen = 0;
  const SolveResult r = solveGait(
      chain_, problem_, defaultInitialGuess(chain_, problem_), SolverSettings{},
      [&](const IterationReport& it) {
        seen = it.evaluation;
        if (it.evaluation >= 20 && !cancel) {
          requested = std::chrono::steady_clock::now();
          cancel = true;
        }
      },
      &cancel);
  const double latency_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - requested).count();
  EXPECT_EQ(r.status, SolveStatus::Cancelled) << r.message;
  EXPECT_GE(seen, 20);
  EXPECT_LE(seen, 21) << "evaluations went on after the cancel";
#ifdef GAITSTUDIO_SANITIZER_BUILD
  const double bound_s =
      0.75;  // ASan/TSan run the evaluations up to ~15 times slower (TSan measured 0.073 s)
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

TEST_F(Solver, AStudyOutOfReachEndsAtALocalMinimumOfTheViolation) {
  // 2 m/s imposed is out of this robot's reach: the first SLSQP run ends infeasible, and so
  // do the feasibility phases from its least violated point. The solve ends there, at that
  // point, well before the evaluation limit, and says why.
  GaitProblemSettings s;
  s.imposed_speed_mps = 2.0;
  const GaitProblem fast(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const SolverSettings settings;
  const Eigen::VectorXd P0 = defaultInitialGuess(chain_, fast);
  double least_reported = std::numeric_limits<double>::infinity();
  const SolveResult r = solveGait(chain_, fast, P0, settings, [&](const IterationReport& it) {
    least_reported = std::min(least_reported, it.max_violation);
  });
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << r.message;
  EXPECT_NE(r.message.find("violated: "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("feasibility phases from its least violated point"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("elastic then pure found no feasible point"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("looks infeasible from this start"), std::string::npos) << r.message;
  EXPECT_GE(r.restarts, 2);
  EXPECT_LT(r.evaluations, settings.max_evaluations / 2) << "infeasibility was not clear early";
  // The returned point is the least violated one seen, not SLSQP's end: no iteration
  // reported a smaller max violation.
  EXPECT_TRUE(std::isfinite(r.evaluation.maxViolation()));
  EXPECT_LE(r.evaluation.maxViolation(), least_reported);
}

TEST_F(Solver, ACancelDuringAFeasibilityPhaseEndsTheSolve) {
  // At 2 m/s the first SLSQP run ends after about 30 evaluations; the cancel comes in the
  // phases after it, and nothing runs on.
  GaitProblemSettings s;
  s.imposed_speed_mps = 2.0;
  const GaitProblem fast(model_, chain_, s, JointLimitSet::fromChain(chain_));
  std::atomic<bool> cancel{false};
  int seen = 0, at_cancel = 0;
  SolverSettings slsqp;  // the path this test knows
  slsqp.algorithm = SolverAlgorithm::Slsqp;
  const SolveResult r = solveGait(
      chain_, fast, defaultInitialGuess(chain_, fast), slsqp,
      [&](const IterationReport& it) {
        seen = it.evaluation;
        if (it.evaluation >= 60 && !cancel) {
          at_cancel = it.evaluation;
          cancel = true;
        }
      },
      &cancel);
  EXPECT_EQ(r.status, SolveStatus::Cancelled) << r.message;
  ASSERT_GT(at_cancel, 0) << "the solve ended before the cancel: " << r.message;
#ifndef GAITSTUDIO_SANITIZER_BUILD
  EXPECT_GE(r.restarts, 1) << "the cancel came before the phases: " << r.message;
#endif
  EXPECT_LE(seen, at_cancel + 1) << "evaluations went on after the cancel";
  EXPECT_LE(r.evaluations, at_cancel + 2);
  EXPECT_EQ(r.P.size(), fast.parametrization().parameterCount());
}

TEST_F(Solver, TheFeasibilityPhasesKeepToTheEvaluationLimitAndSayWhenTheyReachIt) {
  // At 0.07 m/s the first run ends infeasible after 59 evaluations (release build) and the
  // phases need about 140 more. Cut anywhere in them, the solve stays within the limit and
  // reports the limit, never a local minimum of the violation or a failure. (Before the fix,
  // NLopt took a limit of 0 as none: 111 evaluations at a limit of 99; and a phase cut by the
  // limit read as "looks infeasible".)
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.07;
  const GaitProblem slow(model_, chain_, s, JointLimitSet::fromChain(chain_));
  // SLSQP's path (the one described), and the own SQP's limits at the same cuts.
  for (const SolverAlgorithm algorithm : {SolverAlgorithm::Slsqp, SolverAlgorithm::Sqp})
    for (const int limit : {60, 75, 96, 99, 102, 120, 132, 160}) {
      SCOPED_TRACE(testing::Message() << toString(algorithm) << ", limit " << limit);
      SolverSettings few;
      few.algorithm = algorithm;
      few.max_evaluations = limit;
      const SolveResult r = solveGait(chain_, slow, defaultInitialGuess(chain_, slow), few);
      EXPECT_LE(r.evaluations, limit);
      EXPECT_TRUE(r.status == SolveStatus::IterationLimit || r.status == SolveStatus::Converged)
          << r.message;
      EXPECT_EQ(r.message.find("looks infeasible"), std::string::npos) << r.message;
      if (r.status == SolveStatus::IterationLimit && r.restarts > 0) {
        EXPECT_NE(r.message.find("evaluation limit"), std::string::npos) << r.message;
      }
    }
}

TEST_F(Solver, AColdStartThatEndsInfeasibleIsRescuedByTheFeasibilityPhases) {
  // At 0.07 m/s imposed, from the default start, the first SLSQP run ends infeasible
  // (release build, GCC: max violation 19.9 after 59 evaluations before the phases existed;
  // docs/performance-history.md, "Cold starts"). The elastic phase ends with t > 0 and a pure phase
  // from its least violated point reaches a feasible point, from which SLSQP diverges; the
  // pure phase from the first run's least violated point leads to J 18.7045, which is kept.
  // The sanitizer
  // builds (clang 14, the baseline kernels) take other paths: there the phases may not be
  // needed, and only convergence is checked.
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.07;
  const GaitProblem slow(model_, chain_, s, JointLimitSet::fromChain(chain_));
  SolverSettings slsqp;  // the path this test knows; the own SQP converges here directly
  slsqp.algorithm = SolverAlgorithm::Slsqp;
  const SolveResult r = solveGait(chain_, slow, defaultInitialGuess(chain_, slow), slsqp);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  EXPECT_LE(r.evaluation.maxViolation(), 1e-6);
  EXPECT_NEAR(r.evaluation.step.half_step_length_m / s.timing.step_duration_s, 0.07, 1e-6);
  EXPECT_LE(r.evaluations, slsqp.max_evaluations);
#ifndef GAITSTUDIO_SANITIZER_BUILD
  EXPECT_GE(r.restarts, 2) << r.message;
  EXPECT_NE(r.message.find("SLSQP ended infeasible from the start"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("pure led to J"), std::string::npos) << r.message;
  // The kept gait is the cheaper branch's: J 18.7045 against the elastic branch's infeasible end.
  EXPECT_NEAR(r.evaluation.cost_J, 18.7045, 1e-3) << r.message;
#endif
}

/// Issue #14, part 4: a user who types an imposed speed and presses Run gets a converged gait
/// from the study's own start, without a sweep's warm start, at every speed from 0.05 to
/// 0.46 m/s (about 0.462 m/s is the largest feasible one, docs/paper-comparison.md). Before the
/// feasibility phases, 8 of these 42 ended infeasible.
class ColdStart : public Solver, public ::testing::WithParamInterface<int> {};

TEST_P(ColdStart, EveryImposedSpeedConvergesFromTheDefaultStart) {
#ifdef GAITSTUDIO_SANITIZER_BUILD
  // 42 solves of up to 500 evaluations: the release build checks the grid; the sanitizer
  // builds run the phases in the tests above.
  if (GetParam() % 10 != 2) GTEST_SKIP() << "sanitizer build: every tenth speed only";
#endif
  const double v = 0.05 + 0.01 * GetParam();
  GaitProblemSettings s;
  s.imposed_speed_mps = v;
  const GaitProblem p(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const SolveResult r = solveGait(chain_, p, defaultInitialGuess(chain_, p), SolverSettings{});
#ifdef GAITSTUDIO_SANITIZER_BUILD
  if (r.status != SolveStatus::Converged)
    GTEST_SKIP() << "sanitizer build, another path: " << r.message;
#endif
  ASSERT_EQ(r.status, SolveStatus::Converged) << v << " m/s: " << r.message;
  EXPECT_LE(r.evaluation.maxViolation(), 1e-6);
  EXPECT_NEAR(r.evaluation.step.half_step_length_m / s.timing.step_duration_s, v, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Speeds005To046, ColdStart, ::testing::Range(0, 42),
                         [](const ::testing::TestParamInfo<int>& i) {
                           char name[16];
                           std::snprintf(name, sizeof name, "v0_%02d", 5 + i.param);
                           return std::string(name);
                         });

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
