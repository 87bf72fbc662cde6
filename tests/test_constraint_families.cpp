// The constraint families as objects (optim/constraint_family.hpp): the registry names each
// of the paper's constraints with its equation, the layout and the solver's scales and
// two-sided rows come from what the families declare, every declared row is written, and a
// family added to the list reaches the layout, the gradients, the solver and the result file
// with nothing else changed.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "gait_test_fixture.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using ConstraintFamilies = GaitTestFixture;

TEST_F(ConstraintFamilies, TheRegistryNamesEachOfThePapersConstraints) {
  std::set<std::string> names;
  std::string sources;
  for (const auto& f : constraintFamilies()) {
    ASSERT_TRUE(f);
    EXPECT_TRUE(names.insert(std::string(f->name())).second) << "two families named " << f->name();
    EXPECT_FALSE(f->source().empty()) << f->name();
    EXPECT_FALSE(f->label().empty()) << f->name();
    EXPECT_FALSE(f->unit().empty()) << f->name();
    sources += std::string(f->source()) + " ";
  }
  EXPECT_EQ(names.size(), 15u);
  for (const char* eq :
       {"(25)", "(26)", "(27)", "(28)", "(31)", "(32)", "(33)", "(34)", "(35)", "(36)", "(37)"})
    EXPECT_NE(sources.find(eq), std::string::npos) << "no family cites " << eq;
}

// The layout is what the families declare: each row's family is one of them, its scale is the
// declared rule (|bound|, the half width of a two-sided row, or the family's reference for a
// bound of zero), and exactly the joint ranges and the CoP's x are two-sided.
TEST_F(ConstraintFamilies, TheLayoutAndItsScalesComeFromTheFamilies) {
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.3;
  JointLimitSet limits = JointLimitSet::fromChain(chain_);
  limits.lower_rad[4] = limits.upper_rad[4] = 0.1;  // one joint locked: no two-sided row
  const GaitProblem problem(model_, chain_, s, limits);
  const ConstraintLayout& layout = problem.constraintLayout();
  const FamilyContext ctx = problem.familyContext();
  EXPECT_NEAR(ctx.weight_N, chain_.totalMass_kg() * 9.81, 0.01 * ctx.weight_N);
  std::set<std::string> registered;
  for (const auto& f : problem.families()) registered.insert(std::string(f->name()));
  std::map<std::string, int> pairs;
  for (size_t r = 0; r < layout.size(); ++r) {
    const ConstraintInfo& c = layout[r];
    ASSERT_TRUE(registered.count(c.family)) << c.name;
    ASSERT_TRUE(std::isfinite(c.scale) && c.scale > 0) << c.name;
    if (c.pairs_with_next) {
      ++pairs[c.family];
      ASSERT_LT(r + 1, layout.size());
      const ConstraintInfo& next = layout[r + 1];
      EXPECT_EQ(next.family, c.family);
      EXPECT_NE(next.sense, c.sense);
      EXPECT_EQ(next.scale, c.scale);
      EXPECT_EQ(c.scale, 0.5 * std::abs(next.bound - c.bound)) << c.name;
      ++r;
    } else if (c.family == "normal_force" || c.family == "friction_cone") {
      EXPECT_EQ(c.scale, std::abs(c.bound) > 1e-3 ? std::abs(c.bound) : ctx.weight_N) << c.name;
    } else if (c.family.rfind("impulse_", 0) == 0) {
      EXPECT_EQ(c.scale, ctx.impulse_Ns) << c.name;
    } else {
      EXPECT_EQ(c.scale, std::abs(c.bound) > 1e-3 ? std::abs(c.bound) : 1.0) << c.name;
    }
  }
  const int N = s.timing.samples;
  EXPECT_EQ(pairs["joint_range"], 11 * N) << "the locked joint's range is two one-sided rows";
  EXPECT_EQ(pairs["cop"], N);
  EXPECT_EQ(pairs.size(), 2u);
  // Sample 0 begins with joint 0's torque, velocity and range, then joint 1's.
  EXPECT_EQ(layout[0].family, "torque");
  EXPECT_EQ(layout[1].family, "joint_velocity");
  EXPECT_EQ(layout[2].family, "joint_range");
  EXPECT_EQ(layout[4].family, "torque");
  EXPECT_NE(layout[4].name.find(chain_.joints()[1].name), std::string::npos);
  // Each row knows its subject and sample: a joint's, a corner's, or the half step's.
  EXPECT_EQ(layout[4].subject, chain_.joints()[1].name);
  EXPECT_EQ(layout[4].sample, 0);
  for (const ConstraintInfo& c : layout) {
    if (c.family == "lateral_separation" && c.name.find("heel right") != std::string::npos) {
      EXPECT_EQ(c.subject, "heel right") << c.name;
    }
    if (c.family == "hip_ankle_distance") {
      EXPECT_EQ(c.sample, -1);
      EXPECT_EQ(c.subject, c.name.rfind("stance", 0) == 0 ? "stance leg" : "rear leg");
    }
    if (c.name.find("t=0.580s") != std::string::npos) {
      EXPECT_EQ(c.sample, N - 1) << c.name;
    }
  }
}

// The row order is part of the solver's path (docs/constraints.md, "The layout"): the rows
// of sample 0 (no clearance rows at the ends), of sample 1, and of the half step, by name.
TEST_F(ConstraintFamilies, TheRowsComeInTheDocumentedOrder) {
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.3;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const ConstraintLayout& layout = problem.constraintLayout();
  const char* corners[4] = {"toe left", "toe right", "heel left", "heel right"};
  std::vector<std::string> expected;
  for (int k = 0; k < 2; ++k) {
    char t[32];
    std::snprintf(t, sizeof t, " t=%.3fs", problem.parametrization().sampleTime_s(k));
    for (const ChainJoint& j : chain_.joints()) {
      expected.push_back("torque " + j.name + t);
      expected.push_back("velocity " + j.name + t);
      expected.push_back("range " + j.name + " lower" + t);
      expected.push_back("range " + j.name + " upper" + t);
    }
    for (const char* n : {"normal force", "friction", "CoP x front", "CoP x heel", "CoP y"})
      expected.push_back(n + std::string(t));
    for (const char* c : corners) {
      expected.push_back(std::string("swing ") + c + " y" + t);
      if (k > 0) expected.push_back(std::string("swing ") + c + " z" + t);
    }
  }
  const std::vector<std::string> tail = {"half-step length",
                                         "speed d/T_s",
                                         "stance hip-ankle distance",
                                         "rear hip-ankle distance",
                                         "impulse normal",
                                         "impulse friction",
                                         "rear toe left vz after impact",
                                         "rear toe right vz after impact",
                                         "rear heel left vz after impact",
                                         "rear heel right vz after impact"};
  ASSERT_GT(layout.size(), expected.size() + tail.size());
  for (size_t r = 0; r < expected.size(); ++r)
    ASSERT_EQ(layout[r].name, expected[r]) << "row " << r;
  for (size_t r = 0; r < tail.size(); ++r)
    ASSERT_EQ(layout[layout.size() - tail.size() + r].name, tail[r]);
  EXPECT_EQ(layout.size(), 61u * 50 - 8 + 10) << "61 rows per sample, 8 fewer at the ends, 10 more";
}

// A family that forgot a row would leave the previous evaluation's number there: every value
// and every gradient entry is overwritten.
TEST_F(ConstraintFamilies, EveryDeclaredRowIsWritten) {
  GaitProblemSettings s;
  s.timing.samples = 15;
  s.imposed_speed_mps = 0.3;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const Eigen::VectorXd P = plausibleParameters(problem.parametrization());
  const auto nc = static_cast<Eigen::Index>(problem.constraintLayout().size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GaitEvaluation ev;
  ev.constraint_values = Eigen::VectorXd::Constant(nc, nan);
  GaitGradients g;
  g.dconstraints_dP = GaitGradients::RowMajorMatrixXd::Constant(nc, P.size(), nan);
  problem.evaluate(P, d_, EvaluationOptions{false}, ev, &g);
  for (Eigen::Index r = 0; r < nc; ++r) {
    ASSERT_TRUE(std::isfinite(ev.constraint_values[r])) << problem.constraintLayout()[r].name;
    ASSERT_TRUE(g.dconstraints_dP.row(r).allFinite()) << problem.constraintLayout()[r].name;
  }
}

// A family added by a user of the engine: each joint's torque within a derating fraction of
// its effort limit (the shape an actuator's torque-speed envelope will have), one file's
// worth of code. It lands in the layout after each joint's range, its gradient rows match
// central differences, the solver keeps it, and the result file lists it.
class DeratedTorque final : public ConstraintFamily {
 public:
  explicit DeratedTorque(double fraction) : fraction_(fraction) {}
  std::string_view name() const override { return "derated_torque"; }
  std::string_view source() const override { return "a test's own family"; }
  std::string_view label() const override { return "derated torque"; }
  std::string_view unit() const override { return "N·m"; }
  FamilyScope scope() const override { return FamilyScope::JointSample; }
  void declare(const FamilyContext& c, int k, int i, RowDeclarations& rows) const override {
    rows.oneSided("derated torque " + c.chain.joints()[i].name + " k=" + std::to_string(k),
                  fraction_ * c.limits.effort_Nm[i], Sense::AtMost);
  }
  void evaluateSample(const FamilyContext& /*c*/, const SampleData& s,
                      const RowBlock& rows) const override {
    for (int i = 0; i < kChainJoints; ++i) {
      const double tau = (*s.torque_Nm)[i];
      rows.at(i, 0) = std::abs(tau);
      if (rows.gradient) {
        const double sign = tau >= 0 ? 1.0 : -1.0;
        Eigen::Map<Eigen::RowVectorXd>(rows.gradientRow(i, 0), s.np) =
            sign * Eigen::Map<const Eigen::RowVectorXd>(s.dY + s.np * (6 + i), s.np);
      }
    }
  }

 private:
  double fraction_;
};

TEST_F(ConstraintFamilies, AnAddedFamilyReachesTheLayoutTheGradientsTheSolverAndTheResultFile) {
  const auto prepared_ptr = PreparedStudy::loadFile(paperStudyPath());
  const PreparedStudy& prepared = *prepared_ptr;
  const SolverSettings settings = prepared.study().solver;
  const GaitProblem& base = prepared.problem();
  gs::ConstraintFamilies families = constraintFamilies();
  families.push_back(std::make_shared<DeratedTorque>(0.75));
  const GaitProblem problem(prepared.model(), prepared.chain(), base.settings(), base.limits(),
                            families);
  const ConstraintLayout& layout = problem.constraintLayout();
  const int N = base.settings().timing.samples;
  ASSERT_EQ(layout.size(), base.constraintLayout().size() + 12u * N);
  EXPECT_EQ(layout[4].family, "derated_torque") << "after joint 0's torque, velocity and range";
  EXPECT_EQ(layout[4].bound, 0.75 * base.limits().effort_Nm[0]);

  // Its gradient rows against central differences, at a plausible point moved off its
  // symmetries (where a torque is exactly zero, |τ| has a kink).
  Eigen::VectorXd P = plausibleParameters(problem.parametrization());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < P.size() - 7; ++i) P[i] += 0.05 * u(rng);
  GaitEvaluation ev;
  GaitGradients g;
  problem.evaluate(P, d_, EvaluationOptions{}, ev, &g);
  EXPECT_LT(worstFamilyGradientError(problem, P, g, ev.step.q0, "derated_torque"), 1e-6);

  // The solver holds it: the paper optimum's largest torque is 83 % of its limit; with the
  // family none exceeds 75 %, one is at it, and the gait costs more.
  const SolveResult r = solveGait(prepared.chain(), problem,
                                  defaultInitialGuess(prepared.chain(), problem), settings);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  EXPECT_LE(r.evaluation.maxViolation(), settings.feasibility_tolerance);
  const double tol = settings.feasibility_tolerance;
  double closest = std::numeric_limits<double>::infinity();
  for (const Vector12d& tau : r.evaluation.torque_Nm) {
    for (int i = 0; i < kChainJoints; ++i) {
      EXPECT_LE(std::abs(tau[i]), 0.75 * base.limits().effort_Nm[i] + tol);
      closest = std::min(closest, 0.75 * base.limits().effort_Nm[i] - std::abs(tau[i]));
    }
  }
  EXPECT_LT(closest, 1e-6) << "the derated limit binds";
  const SolveResult paper =
      solveGait(prepared.chain(), base, defaultInitialGuess(prepared.chain(), base), settings);
  ASSERT_EQ(paper.status, SolveStatus::Converged) << paper.message;
  EXPECT_GT(r.evaluation.cost_J, paper.evaluation.cost_J);
  const nlohmann::json j = nlohmann::json::parse(resultToJson(prepared, r));
  int listed = 0;
  for (const auto& c : j["constraints"]) listed += c["family"] == "derated_torque";
  EXPECT_EQ(listed, 12 * N);
}

}  // namespace
}  // namespace gs::test
