// What limits a gait (optim/limits.hpp): the binding and violated constraints grouped by
// family and joint, margins in the family's unit, sorted by severity, with the time of the
// worst row; on hand-set values, on the paper optimum and on an infeasible imposed speed.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "gait_test_fixture.hpp"
#include "io/study.hpp"
#include "optim/limits.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"

namespace gs::test {
namespace {

using Limits = GaitTestFixture;

/// Every row of `problem` one scale inside its bound (equalities at it).
Eigen::VectorXd comfortable(const GaitProblem& problem) {
  const ConstraintLayout& layout = problem.constraintLayout();
  Eigen::VectorXd v(static_cast<Eigen::Index>(layout.size()));
  for (size_t r = 0; r < layout.size(); ++r) {
    const ConstraintInfo& c = layout[r];
    v[static_cast<Eigen::Index>(r)] = c.sense == Sense::AtMost    ? c.bound - c.scale
                                      : c.sense == Sense::AtLeast ? c.bound + c.scale
                                                                  : c.bound;
  }
  // A two-sided row's value sits between its bounds: the middle.
  for (size_t r = 0; r + 1 < layout.size(); ++r) {
    if (!layout[r].pairs_with_next) continue;
    const double mid = 0.5 * (layout[r].bound + layout[r + 1].bound);
    v[static_cast<Eigen::Index>(r)] = v[static_cast<Eigen::Index>(r + 1)] = mid;
    ++r;
  }
  return v;
}

Eigen::Index rowNamed(const GaitProblem& problem, const std::string& name) {
  const ConstraintLayout& layout = problem.constraintLayout();
  for (size_t r = 0; r < layout.size(); ++r)
    if (layout[r].name == name) return static_cast<Eigen::Index>(r);
  ADD_FAILURE() << "no row " << name;
  return 0;
}

TEST_F(Limits, GroupsByFamilyAndJointWithTheWorstRowInItsUnitMostSevereFirst) {
  GaitProblemSettings s;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  GaitEvaluation ev = problem.evaluate(plausibleParameters(problem.parametrization()), d_);
  ev.constraint_values = comfortable(problem);
  EXPECT_TRUE(limitingConstraints(ev, 1e-6).empty());
  auto set = [&](const std::string& name, double v) {
    ev.constraint_values[rowNamed(problem, name)] = v;
  };
  // r_knee's torque 0.30 and 0.10 N·m over its 2.5 N·m limit at two samples; l_hip_pitch's
  // rate at its limit; the rear hip-ankle distance at its bound; the CoP 2 mm behind the heel.
  char t10[32], t11[32], t20[32];
  std::snprintf(t10, sizeof t10, " t=%.3fs", problem.parametrization().sampleTime_s(10));
  std::snprintf(t11, sizeof t11, " t=%.3fs", problem.parametrization().sampleTime_s(11));
  std::snprintf(t20, sizeof t20, " t=%.3fs", problem.parametrization().sampleTime_s(20));
  const JointLimitSet limits = problem.limits();
  set(std::string("torque r_knee") + t10, 2.5 + 0.30);
  set(std::string("torque r_knee") + t11, 2.5 + 0.10);
  set(std::string("velocity l_hip_pitch") + t20, limits.velocity_radps[9]);
  set("rear hip-ankle distance", s.geometry.max_hip_ankle_distance_m);
  const Eigen::Index heel = rowNamed(problem, std::string("CoP x heel") + t20);
  ev.constraint_values[heel] = ev.constraint_values[heel - 1] = -s.contact.sole_length_m - 0.002;

  const std::vector<LimitingGroup> g = limitingConstraints(ev, 1e-6);
  ASSERT_EQ(g.size(), 4u);
  // Violated first by severity: the torque is 0.30 / 2.5 = 12 % of its scale over, the CoP
  // 2 mm / 90 mm = 2.2 %.
  EXPECT_EQ(g[0].family, "torque");
  EXPECT_EQ(g[0].subject, "r_knee");
  EXPECT_EQ(g[0].unit, "N·m");
  EXPECT_NEAR(g[0].margin, -0.30, 1e-12);
  EXPECT_EQ(g[0].rows_violated, 2);
  EXPECT_EQ(g[0].samples, 2);
  EXPECT_EQ(g[0].sample, 10);
  EXPECT_NEAR(g[0].time_s, problem.parametrization().sampleTime_s(10), 1e-15);
  EXPECT_EQ(describeLimit(g[0]),
            "torque r_knee: 0.3 N·m over its limit 2.5 N·m at t = 0.118 s (2 samples)");
  EXPECT_EQ(g[1].family, "cop");
  EXPECT_EQ(g[1].rows_violated, 1);
  EXPECT_EQ(describeLimit(g[1]), "CoP: 2 mm under its lower bound -180 mm at t = 0.237 s");
  // Then the binding ones in layout order: samples first, the half step last.
  EXPECT_EQ(g[2].family, "joint_velocity");
  EXPECT_EQ(g[2].subject, "l_hip_pitch");
  EXPECT_EQ(g[2].rows_binding, 1);
  EXPECT_EQ(g[3].family, "hip_ankle_distance");
  EXPECT_EQ(g[3].subject, "rear leg");
  EXPECT_TRUE(std::isnan(g[3].time_s));
  EXPECT_EQ(describeLimit(g[3]), "hip-ankle distance rear leg: at its limit 235 mm (half step)");
}

// Multipliers given by hand: a group's figure is Σ λ δ over its rows in % of J, "at least" when
// one of its rows has no multiplier (NaN: the parameter box's), none for an equality or when
// J is not positive; the binding groups come by their figure, the unknown ones last. And a
// violated group names a violated row even where a binding one has the larger −margin / scale.
TEST_F(Limits, FiguresFromMultipliersAndTheWorstRowOfAViolatedGroup) {
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.3;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  GaitEvaluation ev = problem.evaluate(plausibleParameters(problem.parametrization()), d_);
  ev.constraint_values = comfortable(problem);
  ev.cost_J = 10.0;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(ev.constraint_values.size());
  auto at = [&](const std::string& name, double v, double l) {
    const Eigen::Index r = rowNamed(problem, name);
    ev.constraint_values[r] = v;
    lambda[r] = l;
  };
  char t1[32], t2[32], t24[32];
  std::snprintf(t1, sizeof t1, " t=%.3fs", problem.parametrization().sampleTime_s(1));
  std::snprintf(t2, sizeof t2, " t=%.3fs", problem.parametrization().sampleTime_s(2));
  std::snprintf(t24, sizeof t24, " t=%.3fs", problem.parametrization().sampleTime_s(24));
  const JointLimitSet lim = problem.limits();
  // r_knee's velocity binds at two samples, λ 2 and NaN: at least 2 · 0.01 · v / J.
  at(std::string("velocity r_knee") + t1, lim.velocity_radps[2], 2.0);
  at(std::string("velocity r_knee") + t2, lim.velocity_radps[2], std::nan(""));
  // The stance hip-ankle distance binds with λ 40: 40 · 0.01 · l_hip / J.
  at("stance hip-ankle distance", s.geometry.max_hip_ankle_distance_m, 40.0);
  // The imposed speed, an equality, at its target with a multiplier of either sign: no figure.
  at("speed d/T_s", 0.3, -3.0);
  // The toe-left clearance: 2e-6 m under its tiny bound at sample 1 (scale 1 m), and binding
  // within the tolerance at mid-step (scale = its 9.9 mm bound).
  const double tol = 1e-6;
  const Eigen::Index early = rowNamed(problem, std::string("swing toe left z") + t1);
  const Eigen::Index mid = rowNamed(problem, std::string("swing toe left z") + t24);
  ev.constraint_values[early] = problem.constraintLayout()[early].bound - 2e-6;
  ev.constraint_values[mid] = problem.constraintLayout()[mid].bound - 0.9e-6;

  const std::vector<LimitingGroup> g = limitingConstraints(ev, tol, constraintFamilies(), &lambda);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[0].family, "swing_clearance");
  EXPECT_TRUE(g[0].worst_violated);
  EXPECT_EQ(g[0].sample, 1) << "the violated row, not the binding one with the larger severity";
  EXPECT_NEAR(g[0].margin, -2e-6, 1e-12);
  EXPECT_EQ(g[1].family, "joint_velocity");  // 1.05 % (at least) before 0.94 %
  EXPECT_NEAR(g[1].cost_drop_percent, 100 * 2 * 0.01 * lim.velocity_radps[2] / 10, 1e-12);
  EXPECT_TRUE(g[1].cost_partial);
  EXPECT_NE(describeLimit(g[1]).find("lowers J by at least about 1.05 %"), std::string::npos)
      << describeLimit(g[1]);
  EXPECT_EQ(g[2].family, "hip_ankle_distance");
  EXPECT_NEAR(g[2].cost_drop_percent, 100 * 40 * 0.01 * 0.235 / 10, 1e-12);
  EXPECT_FALSE(g[2].cost_partial);
  EXPECT_EQ(g[3].family, "imposed_speed");
  EXPECT_TRUE(std::isnan(g[3].cost_drop_percent));
  EXPECT_EQ(describeLimit(g[3]).find("lowers J"), std::string::npos) << describeLimit(g[3]);
  EXPECT_EQ(describeLimit(g[2]),
            "hip-ankle distance stance leg: at its limit 235 mm (half step); 1 % more (2.35 mm) "
            "lowers J by about 0.94 %");
  // J not positive: no percentages.
  ev.cost_J = 0.0;
  for (const LimitingGroup& x : limitingConstraints(ev, tol, constraintFamilies(), &lambda))
    EXPECT_TRUE(std::isnan(x.cost_drop_percent)) << describeLimit(x);
}

// The paper optimum: every group binds (none violated), and the result file carries them.
TEST(LimitsOfSolves, ThePaperOptimumIsLimitedByBindingConstraintsOnly) {
  const auto prepared = PreparedStudy::loadFile(paperStudyPath());
  const SolveResult r = solveGait(prepared->chain(), prepared->problem(), prepared->startingPoint(),
                                  prepared->study().solver);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  const std::vector<LimitingGroup> g = limitsOfSolve(*prepared, r);
  ASSERT_FALSE(g.empty());
  int rows = 0;
  for (const LimitingGroup& x : g) {
    EXPECT_EQ(x.rows_violated, 0) << describeLimit(x);
    EXPECT_GT(x.rows_binding, 0);
    rows += x.rows_binding;
  }
  const nlohmann::json j = nlohmann::json::parse(resultToJson(*prepared, r));
  EXPECT_EQ(static_cast<int>(j["solution"]["active_constraints"].size()), rows)
      << "the groups hold exactly the active rows";
  ASSERT_EQ(j["solution"]["limits"].size(), g.size());
  EXPECT_EQ(j["solution"]["limits"][0]["text"], describeLimit(g[0]));
}

// The multipliers say how much each binding group holds J up. The oracle: relax the study
// setting behind a group by 0.1 %, solve again from the optimum, and compare the fall of J
// with the first-order prediction (a tenth of the group's 1 % figure). Three families of three
// scopes: the stance hip-ankle distance (half step), l_knee's velocity limit (joint and
// sample), the lateral gap (sole corners; every lateral group moves with it).
TEST(LimitsOfSolves, TheMultipliersPredictWhatRelaxingABoundSaves) {
  const auto prepared = PreparedStudy::loadFile(paperStudyPath());
  const SolverSettings settings = prepared->study().solver;
  const SolveResult r =
      solveGait(prepared->chain(), prepared->problem(), prepared->startingPoint(), settings);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  const double tol = settings.feasibility_tolerance;
  const Eigen::VectorXd lambda = boundMultipliers(prepared->chain(), prepared->problem(), r.P, tol);
  const std::vector<LimitingGroup> g =
      limitingConstraints(r.evaluation, tol, constraintFamilies(), &lambda);
  // Sorted by what they save; the groups whose rows all bind only through a parameter at its
  // box bound (qd(T_s) at ± its velocity limit) have no figure and come last.
  for (size_t i = 1; i < g.size(); ++i) {
    if (std::isnan(g[i].cost_drop_percent)) continue;
    EXPECT_FALSE(std::isnan(g[i - 1].cost_drop_percent)) << describeLimit(g[i]);
    EXPECT_GE(g[i - 1].cost_drop_percent, g[i].cost_drop_percent) << describeLimit(g[i]);
  }
  auto predicted = [&](const std::string& family, const std::string& subject) {
    double sum = 0;
    for (const LimitingGroup& x : g)
      if (x.family == family && (subject.empty() || x.subject == subject))
        sum += x.cost_drop_percent;
    return sum / 10;  // 0.1 % of the bound
  };
  const std::string dir = std::filesystem::path(paperStudyPath()).parent_path().string();
  auto measured = [&](const std::function<void(Study&)>& relax) {
    Study s = prepared->study();
    relax(s);
    const auto p = PreparedStudy::prepare(s, dir);
    const SolveResult q = solveGait(p->chain(), p->problem(), r.P, settings);
    EXPECT_EQ(q.status, SolveStatus::Converged) << q.message;
    return 100 * (r.evaluation.cost_J - q.evaluation.cost_J) / r.evaluation.cost_J;
  };
  const double hip = predicted("hip_ankle_distance", "");
  const double knee = predicted("joint_velocity", "l_knee");
  const double gap = predicted("lateral_separation", "");
  EXPECT_GT(hip, 0.05);
  EXPECT_GT(knee, 0.005);
  EXPECT_GT(gap, 0.01);
  EXPECT_NEAR(measured([](Study& s) { s.problem.geometry.max_hip_ankle_distance_m *= 1.001; }), hip,
              0.1 * hip);
  EXPECT_NEAR(measured([](Study& s) { s.joints["l_knee"].velocity_radps = 5.24 * 1.001; }), knee,
              0.1 * knee);
  // The lateral bound l_p / 2 + gap moves by 0.1 % of itself when the gap shrinks by as much.
  EXPECT_NEAR(measured([&](Study& s) {
                const double bound =
                    s.problem.contact.sole_width_m / 2 + s.problem.geometry.min_lateral_gap_m;
                s.problem.geometry.min_lateral_gap_m -= 0.001 * bound;
              }),
              gap, 0.1 * gap);
}

// An imposed speed the robot cannot reach (0.5 m/s): the solver ends at its least violated
// point, where the violation is spread over several families. Every violated group comes
// before every binding one, the most severe (violation over scale) first, and the lines say
// by how much.
TEST(LimitsOfSolves, AnInfeasibleSpeedListsTheViolatedGroupsFirstBySeverity) {
  const auto base = PreparedStudy::loadFile(paperStudyPath());
  const auto prepared = base->withImposedSpeed(0.5);
  const SolveResult r = solveGait(prepared->chain(), prepared->problem(), prepared->startingPoint(),
                                  prepared->study().solver);
  ASSERT_NE(r.status, SolveStatus::Converged);
  const double tol = prepared->study().solver.feasibility_tolerance;
  const std::vector<LimitingGroup> g = limitingConstraints(r.evaluation, tol);
  ASSERT_FALSE(g.empty());
  ASSERT_GT(g[0].rows_violated, 0);
  bool binding_seen = false;
  double worst_in_unit = 0;
  for (size_t i = 0; i < g.size(); ++i) {
    const std::string line = describeLimit(g[i]);
    if (g[i].rows_violated > 0) {
      EXPECT_FALSE(binding_seen) << line << ": a violated group after a binding one";
      EXPECT_LT(g[i].margin, -tol) << line;
      if (i > 0 && g[i - 1].rows_violated > 0) {
        EXPECT_LE(g[i].severity, g[i - 1].severity) << line;
      }
      EXPECT_TRUE(line.find(" over its ") != std::string::npos ||
                  line.find(" under its ") != std::string::npos ||
                  line.find(" off its ") != std::string::npos)
          << line;
      worst_in_unit = std::max(worst_in_unit, -g[i].margin);
    } else {
      binding_seen = true;
    }
  }
  EXPECT_LE(worst_in_unit, r.evaluation.maxViolation());
  EXPECT_GT(worst_in_unit, 0.1 * r.evaluation.maxViolation());
}

}  // namespace
}  // namespace gs::test
