// One Model and one StanceChain shared by many threads, each with its own ChainData: the
// results equal the single-threaded ones bit for bit. Also loads URDFs from several threads
// at once (urdfdom's log capture is process-wide), and runs a speed sweep on one thread and on
// two (the same answer). Run under TSan by the tsan preset.

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "dynamics/dynamics.hpp"
#include "model/model.hpp"
#include "run/sweep.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

TEST(Concurrency, SharedChainSeparateDataGivesIdenticalResults) {
  const Model model = Model::loadUrdfFile(spejblUrdf());
  const StanceChain chain = StanceChain::build(model);
  constexpr int kThreads = 4, kStates = 300;
  std::mt19937_64 rng(21);
  std::vector<RandomState> states;
  for (int i = 0; i < kStates; ++i) states.push_back(randomState(chain, rng));

  struct Out {
    Vector12d torque;
    Eigen::Vector3d force, moment;
    Matrix18d D;
  };
  auto compute = [&](ChainData& d, const RandomState& s) {
    Out o;
    inverseDynamics(chain, d, s.q, s.qd, s.qdd);
    o.torque = d.torque_Nm;
    o.force = d.ground.force_S_N;
    o.moment = d.ground.moment_S_Nm;
    inertiaMatrix(chain, d, s.q, o.D);
    return o;
  };
  std::vector<Out> reference;
  {
    ChainData d;
    for (const auto& s : states) reference.push_back(compute(d, s));
  }
  std::vector<std::vector<Out>> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      ChainData d;  // each thread owns its workspace
      for (int i = 0; i < kStates; ++i)
        results[t].push_back(compute(d, states[(i + 37 * t) % kStates]));
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    for (int i = 0; i < kStates; ++i) {
      const Out& a = results[t][i];
      const Out& b = reference[(i + 37 * t) % kStates];
      EXPECT_EQ(a.torque, b.torque);
      EXPECT_EQ(a.force, b.force);
      EXPECT_EQ(a.moment, b.moment);
      EXPECT_EQ(a.D, b.D);
    }
  }
}

TEST(Concurrency, ModelsLoadFromSeveralThreadsAtOnce) {
  constexpr int kThreads = 4;
  std::vector<std::string> errors(kThreads);
  std::vector<double> masses(kThreads, 0.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        masses[t] = StanceChain::build(Model::loadUrdfFile(spejblUrdf())).totalMass_kg();
        try {  // a refused model in between must not disturb the others' messages
          (void)Model::loadUrdfString(
              "<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
              "<parent link='a'/><child link='b'/></joint><link name='b'/></robot>",
              "thread.urdf", ".");
        } catch (const std::invalid_argument& e) {
          errors[t] = e.what();
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_NEAR(masses[t], 2.11, 1e-12);
    EXPECT_NE(errors[t].find("thread.urdf: urdfdom refused the robot"), std::string::npos)
        << errors[t];
  }
}

TEST(Concurrency, SweepOnTwoThreadsGivesTheOneThreadAnswer) {
  // A small, quick problem: few samples and a short evaluation budget (converging is not
  // the point; the same schedule and the same numbers are).
  Study study = loadStudyFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json");
  study.urdf_path = spejblUrdf();
  study.problem.timing.samples = 8;
  study.solver.max_evaluations = 15;
  const auto prepared = PreparedStudy::prepare(study, ".");
  SweepSettings s;
  s.speeds_mps = {0.26, 0.30, 0.34};
  s.max_rounds = 2;
  s.refine_steps = 0;
  s.jobs = 1;
  const SweepResult one = runSpeedSweep(*prepared, s);
  s.jobs = 2;
  const SweepResult two = runSpeedSweep(*prepared, s);
  ASSERT_EQ(one.points.size(), two.points.size());
  EXPECT_EQ(one.solves, two.solves);
  EXPECT_EQ(one.evaluations, two.evaluations);
  for (size_t i = 0; i < one.points.size(); ++i) {
    EXPECT_EQ(one.points[i].result.P, two.points[i].result.P) << i;
    EXPECT_EQ(one.points[i].result.evaluation.cost_J, two.points[i].result.evaluation.cost_J) << i;
    EXPECT_EQ(one.points[i].round, two.points[i].round) << i;
  }
}

TEST(Concurrency, RefinementSolvesItsSpeedsSideBySideWithTheOneThreadAnswer) {
  // Past the last feasible grid speed, each refinement round solves refine_points speeds
  // evenly inside the bracket (side by side on the threads) and keeps the largest feasible one
  // as its lower end: the bracket shrinks by refine_points + 1 a round, and the speeds solved
  // do not depend on the thread count. A small problem (12 samples); 0.30 m/s is feasible,
  // 0.70 m/s is not.
  Study study = loadStudyFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json");
  study.urdf_path = spejblUrdf();
  study.problem.timing.samples = 12;
  const auto prepared = PreparedStudy::prepare(study, ".");
  SweepSettings s;
  s.speeds_mps = {0.30, 0.70};
  s.refine_steps = 2;
  s.refine_points = 2;
  s.jobs = 1;
  const SweepResult one = runSpeedSweep(*prepared, s);
  s.jobs = 2;
  const SweepResult two = runSpeedSweep(*prepared, s);
  ASSERT_TRUE(one.points[0].feasible) << one.points[0].result.message;
  ASSERT_FALSE(one.points[1].feasible);
  ASSERT_EQ(one.refinement.size(), 4u);
  ASSERT_EQ(two.refinement.size(), 4u);
  // Round 1: a third and two thirds of the way from 0.30 to 0.70.
  EXPECT_DOUBLE_EQ(one.refinement[0].speed_mps, 0.30 + 0.40 / 3);
  EXPECT_DOUBLE_EQ(one.refinement[1].speed_mps, 0.30 + 0.80 / 3);
  // The bracket is a ninth of the grid step, its lower end feasible, its upper end not.
  EXPECT_NEAR(one.smallest_infeasible_speed_mps - one.largest_feasible_speed_mps, 0.40 / 9, 1e-12);
  bool lo_feasible = one.largest_feasible_speed_mps == 0.30;
  bool hi_infeasible = one.smallest_infeasible_speed_mps == 0.70;
  for (const SweepPoint& p : one.refinement) {
    if (p.speed_mps == one.largest_feasible_speed_mps) lo_feasible = p.feasible;
    if (p.speed_mps == one.smallest_infeasible_speed_mps) hi_infeasible = !p.feasible;
    if (p.feasible) {
      EXPECT_LE(p.speed_mps, one.largest_feasible_speed_mps)
          << "a faster feasible speed was dropped";
    }
  }
  EXPECT_TRUE(lo_feasible);
  EXPECT_TRUE(hi_infeasible);
  // The same speeds, solutions and bracket with two threads.
  EXPECT_EQ(one.largest_feasible_speed_mps, two.largest_feasible_speed_mps);
  EXPECT_EQ(one.smallest_infeasible_speed_mps, two.smallest_infeasible_speed_mps);
  for (size_t k = 0; k < one.refinement.size(); ++k) {
    EXPECT_EQ(one.refinement[k].speed_mps, two.refinement[k].speed_mps) << k;
    EXPECT_EQ(one.refinement[k].result.P, two.refinement[k].result.P) << k;
    EXPECT_EQ(one.refinement[k].feasible, two.refinement[k].feasible) << k;
  }
}

}  // namespace
}  // namespace gs::test
