// The gait problem's evaluation: the cost is the trapezoid rule of ΓᵀΓ over the samples
// divided by the half-step length, every constraint family is present with the documented
// count and sense, values agree with the dynamics computed directly, the cheap (unnamed,
// reused) form gives the same numbers as the named one, gradients match central differences,
// and bad settings are refused by name.

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "gait_test_fixture.hpp"
#include "model/model.hpp"
#include "optim/gait_problem.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using GaitProblemTest = GaitTestFixture;

TEST_F(GaitProblemTest, CostIsTheTrapezoidRuleOverTheHalfStepLength) {
  GaitProblemSettings s;
  s.timing.samples = 21;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const GaitEvaluation ev = problem.evaluate(plausibleParameters(problem.parametrization()), d_);
  double integral = 0;
  for (int k = 0; k + 1 < 21; ++k) {
    inverseDynamics(chain_, d_, ev.step.q_rad[k], ev.step.qd_radps[k], ev.step.qdd_radps2[k]);
    const double a = d_.torque_Nm.squaredNorm();
    inverseDynamics(chain_, d_, ev.step.q_rad[k + 1], ev.step.qd_radps[k + 1],
                    ev.step.qdd_radps2[k + 1]);
    integral += 0.5 * (a + d_.torque_Nm.squaredNorm()) * 0.58 / 20;
  }
  EXPECT_NEAR(ev.torque_integral_N2m2s, integral, 1e-12 * integral);
  EXPECT_NEAR(ev.cost_J, integral / 0.10, 1e-12 * ev.cost_J);
  EXPECT_GT(ev.cost_J, 0.0);
}

TEST_F(GaitProblemTest, EveryFamilyIsThereWithValuesFromTheDynamics) {
  GaitProblemSettings s;
  s.imposed_speed_mps = 0.3;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const GaitEvaluation ev = problem.evaluate(plausibleParameters(problem.parametrization()), d_);
  const int N = 50;
  std::map<std::string, int> count;
  for (const Constraint& c : ev.constraints) {
    ++count[c.family];
    EXPECT_TRUE(std::isfinite(c.value)) << c.name;
  }
  EXPECT_EQ(count["torque"], 12 * N);
  EXPECT_EQ(count["joint_velocity"], 12 * N);
  EXPECT_EQ(count["joint_range"], 24 * N);
  EXPECT_EQ(count["normal_force"], N);
  EXPECT_EQ(count["friction_cone"], N);
  EXPECT_EQ(count["cop"], 3 * N);
  EXPECT_EQ(count["lateral_separation"], 4 * N);
  EXPECT_EQ(count["swing_clearance"], 4 * (N - 2));
  EXPECT_EQ(count["hip_ankle_distance"], 2);
  EXPECT_EQ(count["impulse_normal"], 1);
  EXPECT_EQ(count["impulse_friction"], 1);
  EXPECT_EQ(count["rear_foot_takeoff"], 4);
  EXPECT_EQ(count["imposed_speed"], 1);
  EXPECT_EQ(count["half_step_length"], 1);
  // Spot values against the dynamics computed here.
  const int k = 17;
  inverseDynamics(chain_, d_, ev.step.q_rad[k], ev.step.qd_radps[k], ev.step.qdd_radps2[k]);
  const auto cop = centerOfPressure_S(d_.ground);
  char name[64];
  std::snprintf(name, sizeof name, "torque r_knee t=%.3fs", 0.58 * k / 49);
  int found = 0;
  for (const Constraint& c : ev.constraints) {
    if (c.name != name) continue;
    ++found;
    EXPECT_EQ(c.value, std::abs(d_.torque_Nm[2]));
    EXPECT_EQ(c.bound, 2.5);
    EXPECT_EQ(c.margin(), 2.5 - std::abs(d_.torque_Nm[2]));
  }
  EXPECT_EQ(found, 1) << name;
  ASSERT_TRUE(cop.has_value());
  EXPECT_NEAR(ev.cop_S_m[k].x(), cop->x(), 1e-15);
  EXPECT_NEAR(ev.cop_S_m[k].y(), cop->y(), 1e-15);
  EXPECT_GE(ev.maxViolation(), 0.0);
  // The speed equality's margin is minus its distance from the bound.
  for (const Constraint& c : ev.constraints) {
    if (c.family == "imposed_speed") {
      EXPECT_NEAR(c.margin(), -std::abs(0.10 / 0.58 - 0.3), 1e-12);
    }
  }
}

// Exact gradients against central differences of the plain evaluation, for the cost and every
// constraint, every parameter, at several parameter points (relative 1e-6, floor 1).
TEST_F(GaitProblemTest, GradientsMatchCentralDifferences) {
  GaitProblemSettings s;
  s.timing.samples = 12;
  s.imposed_speed_mps = 0.3;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const Eigen::VectorXd P0 = plausibleParameters(problem.parametrization());
  DerivativeWorkspace ws;
  std::mt19937_64 rng(81);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int point = 0; point < 3; ++point) {
    Eigen::VectorXd P = P0;
    for (int i = 0; i < P.size() - 7; ++i) P[i] += 0.05 * u(rng);  // joint values and rates
    GaitGradients g;
    const GaitEvaluation ev = problem.evaluate(P, d_, ws, g);
    const GaitEvaluation plain = problem.evaluate(P, d_);
    ASSERT_EQ(ev.constraints.size(), plain.constraints.size());
    ASSERT_EQ(g.dconstraints_dP.rows(), static_cast<Eigen::Index>(ev.constraints.size()));
    ASSERT_EQ(g.dconstraints_dP.cols(), P.size());
    EXPECT_EQ(ev.cost_J, plain.cost_J);
    const Vector12d warm = ev.step.q0;
    double worst = 0;
    std::string worst_what;
    const double h = 1e-6;
    for (int j = 0; j < P.size(); ++j) {
      Eigen::VectorXd Pp = P, Pm = P;
      Pp[j] += h;
      Pm[j] -= h;
      const GaitEvaluation ep = problem.evaluate(Pp, d_, &warm),
                           em = problem.evaluate(Pm, d_, &warm);
      auto check = [&](double exact, double fd, const std::string& what) {
        const double err = std::abs(exact - fd) / std::max(1.0, std::abs(fd));
        if (!(err <= worst)) {
          worst = err;
          worst_what = what + " / P[" + std::to_string(j) + "]";
        }
      };
      check(g.dcost_dP[j], (ep.cost_J - em.cost_J) / (2 * h), "cost");
      for (size_t r = 0; r < ev.constraints.size(); ++r) {
        check(g.dconstraints_dP(static_cast<Eigen::Index>(r), j),
              (ep.constraints[r].value - em.constraints[r].value) / (2 * h),
              ev.constraints[r].name);
      }
    }
    EXPECT_LT(worst, 1e-6) << "worst: " << worst_what;
  }
}

// The solver's form (no names, storage reused across evaluations) against the named one: the
// same values bit for bit, the layout carries the names, bounds and senses, maxViolation agrees.
TEST_F(GaitProblemTest, UnnamedReusedEvaluationsGiveTheNamedNumbers) {
  GaitProblemSettings s;
  s.timing.samples = 12;
  s.imposed_speed_mps = 0.3;
  const GaitProblem problem(model_, chain_, s, JointLimitSet::fromChain(chain_));
  const ConstraintLayout& layout = problem.constraintLayout();
  const Eigen::VectorXd P0 = plausibleParameters(problem.parametrization());
  EvaluationOptions unnamed;
  unnamed.named_constraints = false;
  GaitEvaluation reused;
  GaitGradients reused_g;
  std::mt19937_64 rng(82);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DerivativeWorkspace ws;
  for (int point = 0; point < 4; ++point) {
    Eigen::VectorXd P = P0;
    for (int i = 0; i < P.size() - 7; ++i) P[i] += 0.05 * u(rng);
    const GaitEvaluation named = problem.evaluate(P, d_);
    ASSERT_EQ(named.constraints.size(), layout.size());
    ASSERT_EQ(named.constraint_values.size(), static_cast<Eigen::Index>(layout.size()));
    for (size_t r = 0; r < layout.size(); ++r) {
      EXPECT_EQ(named.constraints[r].family, layout[r].family);
      EXPECT_EQ(named.constraints[r].name, layout[r].name);
      EXPECT_EQ(named.constraints[r].bound, layout[r].bound);
      EXPECT_EQ(named.constraints[r].sense, layout[r].sense);
      EXPECT_EQ(named.constraints[r].value, named.constraint_values[static_cast<Eigen::Index>(r)]);
    }
    // With and without gradients, into storage that held another point before.
    for (GaitGradients* g : {static_cast<GaitGradients*>(nullptr), &reused_g}) {
      problem.evaluate(P, d_, unnamed, reused, g);
      EXPECT_TRUE(reused.constraints.empty());
      EXPECT_EQ(reused.constraint_values, named.constraint_values);
      EXPECT_EQ(reused.cost_J, named.cost_J);
      EXPECT_EQ(reused.torque_integral_N2m2s, named.torque_integral_N2m2s);
      EXPECT_EQ(reused.maxViolation(), named.maxViolation());
      ASSERT_EQ(reused.torque_Nm.size(), named.torque_Nm.size());
      for (size_t k = 0; k < named.torque_Nm.size(); ++k)
        EXPECT_EQ(reused.torque_Nm[k], named.torque_Nm[k]);
      EXPECT_EQ(reused.step.q0, named.step.q0);
    }
    GaitGradients g;
    problem.evaluate(P, d_, ws, g);
    EXPECT_EQ(reused_g.dconstraints_dP, g.dconstraints_dP);
    EXPECT_EQ(reused_g.dcost_dP, g.dcost_dP);
  }
  // A violated point reads the same violation both ways.
  Eigen::VectorXd P = P0;
  P.segment<12>(12 * (s.timing.segments - 1)) *= 40.0;  // qd(T_s) far beyond the velocity limits
  const GaitEvaluation named = problem.evaluate(P, d_);
  problem.evaluate(P, d_, unnamed, reused);
  EXPECT_GT(named.maxViolation(), 1.0);
  EXPECT_EQ(reused.maxViolation(), named.maxViolation());
}

TEST_F(GaitProblemTest, BadSettingsAreRefusedByName) {
  const JointLimitSet limits = JointLimitSet::fromChain(chain_);
  auto message = [&](GaitProblemSettings s, JointLimitSet l) {
    try {
      GaitProblem(model_, chain_, s, l);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  GaitProblemSettings s;
  s.contact.friction_coefficient = -0.1;
  EXPECT_NE(message(s, limits).find("contact.friction_coefficient"), std::string::npos);
  s = {};
  s.contact.sole_width_m = 0;
  EXPECT_NE(message(s, limits).find("contact.sole_width_m"), std::string::npos);
  s = {};
  s.contact.sole_length_m = std::nan("");
  EXPECT_NE(message(s, limits).find("contact.sole_length_m"), std::string::npos);
  s = {};
  s.timing.step_duration_s = 0;
  EXPECT_NE(message(s, limits).find("T_s"), std::string::npos);
  JointLimitSet l = limits;
  l.lower_rad[2] = 3.0;
  EXPECT_NE(message({}, l).find("joint 'r_knee'"), std::string::npos);
  l = limits;
  l.effort_Nm[7] = 0;
  EXPECT_NE(message({}, l).find("joint 'l_hip_roll' effort limit"), std::string::npos);
}

}  // namespace
}  // namespace gs::test
