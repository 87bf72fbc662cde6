// The actuator model and the energy of a gait (issue #16, "Servos and energy"): the study's
// per-joint envelope and motor constants, the torque–speed envelope's rows (the diamond's four
// faces) and their gradients against central differences, the solver holding the envelope, and
// the work, electrical energy and cost of transport against a hand-computed case and in the
// result file.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "gait_test_fixture.hpp"
#include "io/study.hpp"
#include "optim/solver.hpp"
#include "run/energy.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using json = nlohmann::json;
using Actuators = GaitTestFixture;

/// The paper study with every chain joint given `fields` (joints.<joint>.<field> = value).
Study paperWith(const std::map<std::string, double>& fields) {
  const auto base = PreparedStudy::loadFile(paperStudyPath());
  json j = json::parse(studyToJson(base->study()));
  for (const ChainJoint& cj : base->chain().joints())
    for (const auto& [f, v] : fields) j["joints"][cj.name][f] = v;
  Study s = parseStudy(j.dump(), "paper with actuators");
  s.urdf_path =
      base->study().resolvedUrdf(std::filesystem::path(paperStudyPath()).parent_path().string());
  return s;
}

TEST_F(Actuators, TheStudyReadsThemAndRefusesHalfAModel) {
  const Study s = paperWith({{"stall_torque_Nm", 1.8},
                             {"no_load_speed_radps", 6.0},
                             {"gear_ratio", 200},
                             {"torque_constant_NmpA", 0.01},
                             {"winding_resistance_ohm", 4.0}});
  const JointLimitSet l = s.limits(chain_);
  for (int i = 0; i < kChainJoints; ++i) {
    EXPECT_EQ(l.stall_torque_Nm[i], 1.8);
    EXPECT_EQ(l.no_load_speed_radps[i], 6.0);
    EXPECT_EQ(l.gear_ratio[i], 200);
    EXPECT_EQ(l.torque_constant_NmpA[i], 0.01);
    EXPECT_EQ(l.winding_resistance_ohm[i], 4.0);
  }
  EXPECT_TRUE(l.hasMotorConstants());
  EXPECT_EQ(studyToJson(parseStudy(studyToJson(s), "again")), studyToJson(s));
  // Without a gear ratio the motor drives the joint directly.
  EXPECT_EQ(paperWith({{"torque_constant_NmpA", 0.5}, {"winding_resistance_ohm", 1}})
                .limits(chain_)
                .gear_ratio[3],
            1.0);
  EXPECT_FALSE(JointLimitSet::fromChain(chain_).hasMotorConstants());

  auto refused = [&](const std::map<std::string, double>& f) {
    return refusal([&] { paperWith(f); });
  };
  EXPECT_NE(refused({{"stall_torque_Nm", 1.8}})
                .find("needs both stall_torque_Nm and "
                      "no_load_speed_radps"),
            std::string::npos);
  EXPECT_NE(refused({{"torque_constant_NmpA", 0.01}}).find("needs both torque_constant_NmpA"),
            std::string::npos);
  EXPECT_NE(refused({{"gear_ratio", 100}}).find("gear_ratio: a gear ratio without"),
            std::string::npos);
  EXPECT_NE(refused({{"stall_torque_Nm", -1}, {"no_load_speed_radps", 6}})
                .find("stall_torque_Nm: -1 is out of range"),
            std::string::npos);
  EXPECT_NE(refused({{"torque_constant_NmpA", 0.01}, {"winding_resistance_ohm", -2}})
                .find("winding_resistance_ohm: -2 is out of range"),
            std::string::npos);
  // One leg's servo alone: the half step mirrors the legs, so it is refused naming both.
  {
    json j = json::parse(studyToJson(s));
    j["joints"]["l_knee"]["stall_torque_Nm"] = 2.5;
    const Study lopsided = parseStudy(j.dump(), "one knee stronger");
    const std::string why = refusal([&] { (void)lopsided.limits(chain_); });
    EXPECT_NE(why.find("stall_torque_Nm: "), std::string::npos) << why;
    EXPECT_NE(why.find("its mirror"), std::string::npos) << why;
    EXPECT_NE(why.find("r_knee"), std::string::npos) << why;
    EXPECT_NE(why.find("l_knee"), std::string::npos) << why;
  }
}

TEST_F(Actuators, TheEnvelopeRowsAreTheDiamondsFacesWithExactGradients) {
  GaitProblemSettings s;
  JointLimitSet limits = JointLimitSet::fromChain(chain_);
  const GaitProblem plain(model_, chain_, s, limits);
  for (int i = 0; i < kChainJoints; ++i) {
    limits.stall_torque_Nm[i] = 0.9 * limits.effort_Nm[i];
    limits.no_load_speed_radps[i] = 1.5 * limits.velocity_radps[i];
  }
  limits.stall_torque_Nm[5] = limits.no_load_speed_radps[5] = 0;  // one joint without
  const GaitProblem problem(model_, chain_, s, limits);
  const ConstraintLayout& layout = problem.constraintLayout();
  const int N = s.timing.samples;
  ASSERT_EQ(layout.size(), plain.constraintLayout().size() + 4u * 11 * N);
  // A study without an envelope has the layout it had.
  for (size_t r = 0; r < plain.constraintLayout().size(); ++r)
    ASSERT_NE(plain.constraintLayout()[r].family, "actuator_envelope");

  Eigen::VectorXd P = plausibleParameters(problem.parametrization());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < P.size() - 7; ++i) P[i] += 0.05 * u(rng);
  GaitEvaluation ev;
  GaitGradients g;
  problem.evaluate(P, d_, EvaluationOptions{}, ev, &g);

  // The values: at each sample, joint i's four rows are ±Γ ± (Γ_s / ω₀) q̇, so their largest
  // is |Γ| + (Γ_s / ω₀) |q̇|, and all four are ≤ Γ_s exactly when |Γ| ≤ Γ_s (1 − |q̇| / ω₀).
  int rows = 0;
  for (size_t r = 0; r < layout.size(); r += 1) {
    if (layout[r].family != "actuator_envelope") continue;
    ++rows;
    if ((rows - 1) % 4 != 0) continue;
    const int k = layout[r].sample;
    int i = 0;
    while (chain_.joints()[static_cast<size_t>(i)].name != layout[r].subject) ++i;
    ASSERT_NE(i, 5);
    const double tau = ev.torque_Nm[static_cast<size_t>(k)][i];
    const double qd = ev.step.qd_radps[static_cast<size_t>(k)][i];
    const double slope = limits.stall_torque_Nm[i] / limits.no_load_speed_radps[i];
    double largest = -1e300;
    for (int f = 0; f < 4; ++f) {
      EXPECT_EQ(layout[r + f].bound, limits.stall_torque_Nm[i]);
      EXPECT_EQ(layout[r + f].sense, Sense::AtMost);
      largest = std::max(largest, ev.constraint_values[static_cast<Eigen::Index>(r + f)]);
    }
    EXPECT_NEAR(largest, std::abs(tau) + slope * std::abs(qd), 1e-12 * (1 + std::abs(tau)));
  }
  EXPECT_EQ(rows, 4 * 11 * N);

  // The gradient rows against central differences.
  EXPECT_LT(worstFamilyGradientError(problem, P, g, ev.step.q0, "actuator_envelope"), 1e-6)
      << "worst relative difference of an envelope gradient entry";
}

TEST_F(Actuators, TheSolverHoldsTheEnvelopeAndItCostsJ) {
  // The envelope through the corners of the URDF's box (Γ_s = effort, ω₀ = velocity limit):
  // the diamond inside it. The paper optimum leaves it; the solve with it does not.
  const auto paper = PreparedStudy::loadFile(paperStudyPath());
  const JointLimitSet& box = paper->limits();
  json j = json::parse(studyToJson(paper->study()));
  for (int i = 0; i < kChainJoints; ++i) {
    const std::string& name = paper->chain().joints()[static_cast<size_t>(i)].name;
    j["joints"][name]["stall_torque_Nm"] = box.effort_Nm[i];
    j["joints"][name]["no_load_speed_radps"] = box.velocity_radps[i];
  }
  const auto study = paper->withStudy(parseStudy(j.dump(), "paper with an envelope"));
  const SolverSettings settings = paper->study().solver;
  const SolveResult base =
      solveGait(paper->chain(), paper->problem(),
                defaultInitialGuess(paper->chain(), paper->problem()), settings);
  ASSERT_EQ(base.status, SolveStatus::Converged) << base.message;
  auto worstEnvelope = [&](const GaitEvaluation& ev) {
    double worst = -1e300;  // max over samples and joints of |Γ| / Γ_s + |q̇| / ω₀ − 1
    for (size_t k = 0; k < ev.torque_Nm.size(); ++k)
      for (int i = 0; i < kChainJoints; ++i)
        worst = std::max(worst, std::abs(ev.torque_Nm[k][i]) / box.effort_Nm[i] +
                                    std::abs(ev.step.qd_radps[k][i]) / box.velocity_radps[i] - 1);
    return worst;
  };
  EXPECT_GT(worstEnvelope(base.evaluation), 0.01) << "the paper optimum is outside the diamond";

  const SolveResult r = solveGait(study->chain(), study->problem(),
                                  defaultInitialGuess(study->chain(), study->problem()), settings);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  EXPECT_LE(r.evaluation.maxViolation(), settings.feasibility_tolerance);
  EXPECT_LT(worstEnvelope(r.evaluation), 1e-5);
  EXPECT_GT(worstEnvelope(r.evaluation), -1e-5) << "the envelope binds somewhere";
  EXPECT_GT(r.evaluation.cost_J, base.evaluation.cost_J);
  bool listed = false;
  for (const LimitingGroup& g : limitsOfSolve(*study, r))
    listed = listed || g.family == "actuator_envelope";
  EXPECT_TRUE(listed) << "the envelope is among what limits the gait";
}

TEST(Energy, MatchesAHandComputedCase) {
  // Three samples over 1 s. Joint 2: Γ = 2 N m, q̇ = 1 rad/s throughout (2 W out); joint 7:
  // Γ = −1 N m, q̇ = 3 rad/s (3 W absorbed); the rest still. Motors: N = 2, k_t = 0.5 N m/A,
  // R = 1 Ω on every joint: joint 2 draws i = 2 / (2 · 0.5) = 2 A (4 W of Joule loss), joint 7
  // 1 A (1 W). So 2 J of positive work, −3 J negative, 5 J of Joule loss, 7 J electrical, over
  // d = 0.5 m: 4 J/m of work, 14 J/m electrical; weight 20 N: cost of transport 7 / 10 = 0.7.
  const std::vector<double> t{0.0, 0.5, 1.0};
  Vector12d tau = Vector12d::Zero(), qd = Vector12d::Zero();
  tau[2] = 2;
  qd[2] = 1;
  tau[7] = -1;
  qd[7] = 3;
  JointLimitSet l;
  l.gear_ratio.setConstant(2);
  l.torque_constant_NmpA.setConstant(0.5);
  l.winding_resistance_ohm.setConstant(1);
  const GaitEnergy e = gaitEnergy(t, {tau, tau, tau}, {qd, qd, qd}, l, 0.5, 20.0);
  EXPECT_NEAR(e.positive_work_J, 2.0, 1e-15);
  EXPECT_NEAR(e.negative_work_J, -3.0, 1e-15);
  EXPECT_NEAR(e.positive_work_per_m_J_per_m, 4.0, 1e-15);
  EXPECT_NEAR(e.mechanical_cost_of_transport, 0.2, 1e-15);
  EXPECT_NEAR(e.joule_loss_J, 5.0, 1e-15);
  EXPECT_NEAR(e.electrical_energy_J, 7.0, 1e-15);
  EXPECT_NEAR(e.electrical_energy_per_m_J_per_m, 14.0, 1e-15);
  EXPECT_NEAR(e.cost_of_transport, 0.7, 1e-15);
  EXPECT_NEAR(e.peak_electrical_power_W, 7.0, 1e-15);
  EXPECT_NEAR(e.mean_electrical_power_W, 7.0, 1e-15);

  // A ramp, for the trapezoid rule: Γ q̇ = 4 t on [0, 1] has ∫ = 2, sampled at 0, 0.5, 1 exactly.
  Vector12d q1 = Vector12d::Zero();
  q1[0] = 2;
  Vector12d t0 = Vector12d::Zero(), th = t0, t1 = t0;
  th[0] = 1;
  t1[0] = 2;
  const GaitEnergy ramp = gaitEnergy(t, {t0, th, t1}, {q1, q1, q1}, l, 1.0, 1.0);
  EXPECT_NEAR(ramp.positive_work_J, 2.0, 1e-15);
  // i = Γ / 1 on joint 0: R i² = t² · 4 at t = 0, 0.5, 1 → trapezoid 0.5 (0 + 1) / 2 + 0.5 (1 + 4)
  // / 2 = 1.5 (the exact ∫ 4 t² = 4/3: the rule's error, stated in the docs).
  EXPECT_NEAR(ramp.joule_loss_J, 1.5, 1e-15);
  EXPECT_NEAR(ramp.peak_electrical_power_W, 4.0 + 4.0, 1e-15);

  // Without motor constants: the work only.
  const GaitEnergy bare = gaitEnergy(t, {tau, tau, tau}, {qd, qd, qd}, JointLimitSet{}, 0.5, 20.0);
  EXPECT_NEAR(bare.positive_work_J, 2.0, 1e-15);
  EXPECT_TRUE(std::isnan(bare.electrical_energy_J));
  EXPECT_TRUE(std::isnan(bare.cost_of_transport));
  // No distance walked: no per-metre figure.
  EXPECT_TRUE(std::isnan(
      gaitEnergy(t, {tau, tau, tau}, {qd, qd, qd}, l, 0.0, 20.0).electrical_energy_per_m_J_per_m));
}

TEST(Energy, IsInTheResultFileForEverySolve) {
  const auto paper = PreparedStudy::loadFile(paperStudyPath());
  const SolveResult r =
      solveGait(paper->chain(), paper->problem(),
                defaultInitialGuess(paper->chain(), paper->problem()), paper->study().solver);
  ASSERT_EQ(r.status, SolveStatus::Converged);
  const json bare = json::parse(resultToJson(*paper, r))["summary"]["energy"];
  EXPECT_GT(bare["positive_work_J"].get<double>(), 0.0);
  EXPECT_TRUE(bare["electrical_energy_J"].is_null()) << "no motor constants in the paper study";
  EXPECT_TRUE(bare["cost_of_transport"].is_null());

  // The same gait with motor constants: the electrical figures as gaitEnergy computes them.
  json j = json::parse(studyToJson(paper->study()));
  for (const ChainJoint& cj : paper->chain().joints()) {
    j["joints"][cj.name]["gear_ratio"] = 250;
    j["joints"][cj.name]["torque_constant_NmpA"] = 0.008;
    j["joints"][cj.name]["winding_resistance_ohm"] = 5.0;
  }
  const auto motors = paper->withStudy(parseStudy(j.dump(), "paper with motors"));
  const json e = json::parse(resultToJson(*motors, r))["summary"]["energy"];
  const GaitEnergy want = gaitEnergy(
      r.evaluation.step.t_s, r.evaluation.torque_Nm, r.evaluation.step.qd_radps, motors->limits(),
      r.evaluation.step.half_step_length_m, paper->chain().totalMass_kg() * 9.81);
  EXPECT_DOUBLE_EQ(e["electrical_energy_J"].get<double>(), want.electrical_energy_J);
  EXPECT_DOUBLE_EQ(e["cost_of_transport"].get<double>(), want.cost_of_transport);
  EXPECT_GT(want.joule_loss_J, 0.0);
  EXPECT_DOUBLE_EQ(e["positive_work_J"].get<double>(), bare["positive_work_J"].get<double>());
}

}  // namespace
}  // namespace gs::test
