// The gait checked in MuJoCo (issue #17, engine/sim/, docs/simulation.md):
//  * the MJCF is the same robot: MuJoCo's bodies carry the engine's links, masses, COMs and
//    inertias, and MuJoCo's inverse dynamics (mj_inverse, the stance sole on a free joint at
//    rest) gives our joint torques and ground wrench at 1,000 random states: a third dynamics
//    path beside ours and KDL's, for SPEJBL and the generated humanoids;
//  * the exported MJCF with its meshes loads in MuJoCo from disk;
//  * the robot at the zero posture under PD stands still for 5 s;
//  * the paper gait over 4 half steps: the reference is the trajectory export's walk, the start
//    is the plan's state, and what it reports; cancel; bad options; the files.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "dynamics/dynamics.hpp"
#include "gait/double_support.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/trajectory_export.hpp"
#include "sim/mjcf.hpp"
#include "sim/mujoco_model.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

std::string studyPath(const std::string& name) {
  return std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/" + name + ".json";
}

std::shared_ptr<const PreparedStudy> prepare(const std::string& name) {
  return PreparedStudy::loadFile(studyPath(name));
}

struct Solved {
  std::shared_ptr<const PreparedStudy> prepared;
  SolveResult result;
};

const Solved& paperGait() {
  static const Solved s = [] {
    Solved x{prepare("spejbl-paper"), {}};
    x.result = solveGait(x.prepared->chain(), x.prepared->problem(), x.prepared->startingPoint(),
                         x.prepared->study().solver);
    return x;
  }();
  return s;
}

Eigen::Matrix3d rowMajor3(const mjtNum* m) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = m[3 * r + c];
  }
  return R;
}

// --- The MJCF is the same robot ---------------------------------------------------------------

class MjcfRobotModel : public ::testing::TestWithParam<std::string> {};

TEST_P(MjcfRobotModel, BodiesCarryTheEnginesLinksMassesComsAndInertias) {
  const auto p = prepare(GetParam());
  // The URDF's masses (not the mirror average a nearly symmetric robot is solved with).
  const StanceChain chain = StanceChain::build(p->model(), "r_sole");
  const MjcfRobot robot = buildMjcf(*p);
  MujocoModel mj(robot.xml);
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  mj_forward(m, d);  // qpos0: the trunk at the world origin, every joint at 0
  EXPECT_NEAR(mj_getTotalmass(m), p->model().totalMass_kg(), 1e-12 * p->model().totalMass_kg());
  EXPECT_EQ(m->nbody, kChainBodies + 1);  // the world and the chain's 13 bodies
  EXPECT_EQ(m->nu, kChainJoints);
  ChainData kin;
  forwardKinematics(chain, kin, Vector12d::Zero());
  const Pose X_trunk_S =
      framePose_S(chain, kin, p->model().rootLink()).inverse();  // MuJoCo's world = the trunk
  double scale_I = 0.0;
  for (const ChainBody& b : chain.bodies()) scale_I = std::max(scale_I, b.I_com_B_kgm2.norm());
  int matched = 0;
  for (int k = 0; k < kChainBodies; ++k) {
    const ChainBody& b = chain.bodies()[static_cast<std::size_t>(k)];
    const std::set<std::string> links(b.links.begin(), b.links.end());
    int id = -1;
    for (const auto& [name, merged] : robot.bodies) {
      if (std::set<std::string>(merged.begin(), merged.end()) == links) {
        id = mj_name2id(m, mjOBJ_BODY, name.c_str());
      }
    }
    ASSERT_GE(id, 1) << "no MuJoCo body holds exactly the links of chain body " << b.name;
    ++matched;
    const Pose X_trunk_B = X_trunk_S * kin.X_S_body[static_cast<std::size_t>(k)];
    const Eigen::Vector3d com = X_trunk_B * b.p_B_com_m;
    const Eigen::Matrix3d I = X_trunk_B.R_AB * b.I_com_B_kgm2 * X_trunk_B.R_AB.transpose();
    const Eigen::Map<const Eigen::Vector3d> mj_com(d->xipos + 3 * id);
    const Eigen::Matrix3d R = rowMajor3(d->ximat + 9 * id);
    const Eigen::Map<const Eigen::Vector3d> principal(m->body_inertia + 3 * id);
    const Eigen::Matrix3d mj_I = R * principal.asDiagonal() * R.transpose();
    EXPECT_NEAR(m->body_mass[id], b.mass_kg, 1e-12 * b.mass_kg) << b.name;
    EXPECT_LT((mj_com - com).norm(), 1e-12) << b.name;
    // MuJoCo stores the principal moments and axes (its eigen-decomposition): 1e-10 of the
    // largest body inertia is far above that rounding and far below any modelling mistake.
    EXPECT_LT((mj_I - I).norm(), 1e-10 * scale_I) << b.name;
  }
  EXPECT_EQ(matched, kChainBodies);
}

TEST_P(MjcfRobotModel, InverseDynamicsMatchesTheEngineOverAThousandStates) {
  const auto p = prepare(GetParam());
  for (const char* sole : {"r_sole", "l_sole"}) {
    const StanceChain chain = StanceChain::build(p->model(), sole);
    MjcfOptions o;
    o.root = MjcfOptions::Root::StanceSole;
    o.stance_sole = sole;
    const MjcfRobot robot = buildMjcf(*p, o);
    MujocoModel mj(robot.xml);
    mjModel* m = mj.mutableModel();
    mjData* d = mj.data();
    // The ground is the free joint's generalized force: no contacts, no limit forces.
    m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;
    std::array<int, kChainJoints> qadr{}, vadr{};
    for (int i = 0; i < kChainJoints; ++i) {
      const int j =
          mj_name2id(m, mjOBJ_JOINT, chain.joints()[static_cast<std::size_t>(i)].name.c_str());
      ASSERT_GE(j, 0);
      qadr[static_cast<std::size_t>(i)] = m->jnt_qposadr[j];
      vadr[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
    }
    std::mt19937_64 rng(17);
    ChainData data;
    double worst_torque = 0.0, worst_force = 0.0, worst_moment = 0.0, largest = 0.0;
    for (int s = 0; s < 1000; ++s) {
      const RandomState x = randomState(chain, rng);
      mj_resetData(m, d);  // the free joint at the origin, at rest
      for (int i = 0; i < kChainJoints; ++i) {
        const auto u = static_cast<std::size_t>(i);
        d->qpos[qadr[u]] = x.q[i];
        d->qvel[vadr[u]] = x.qd[i];
        d->qacc[vadr[u]] = x.qdd[i];
      }
      mj_inverse(m, d);
      inverseDynamics(chain, data, x.q, x.qd, x.qdd);
      for (int i = 0; i < kChainJoints; ++i) {
        const double e =
            std::abs(d->qfrc_inverse[vadr[static_cast<std::size_t>(i)]] - data.torque_Nm[i]);
        worst_torque = std::max(worst_torque, e);
        largest = std::max(largest, std::abs(data.torque_Nm[i]));
      }
      // The free joint of the stance foot, whose frame is S at the world origin: force in the
      // world (= S), moment about S's origin in the body frame (= S).
      for (int k = 0; k < 3; ++k) {
        worst_force =
            std::max(worst_force, std::abs(d->qfrc_inverse[k] - data.ground.force_S_N[k]));
        worst_moment =
            std::max(worst_moment, std::abs(d->qfrc_inverse[3 + k] - data.ground.moment_S_Nm[k]));
      }
    }
    EXPECT_GT(largest, 0.5) << "a real load, not a vacuous match";
    // Two double-precision recursions over the same 13 bodies (ours in S, MuJoCo's in the
    // world about the subtree COM) agree to a few 1e-15 of the largest torque (measured:
    // at most 3e-15 over SPEJBL and the humanoids, docs/simulation.md); 1e-12 of it leaves
    // room for rounding and none for a modelling mistake (a misplaced COM of 1 µm on SPEJBL
    // makes ~1e-6 N m).
    const double tol = 1e-12 * largest;
    EXPECT_LT(worst_torque, tol) << GetParam() << " " << sole << ": joint torques (N m)";
    EXPECT_LT(worst_force, tol) << GetParam() << " " << sole << ": ground force (N)";
    EXPECT_LT(worst_moment, tol) << GetParam() << " " << sole << ": ground moment (N m)";
    std::printf(
        "[          ] %s %s: worst differences %.2e N m (torque), %.2e N, %.2e N m "
        "(ground), largest torque %.3g N m\n",
        GetParam().c_str(), sole, worst_torque, worst_force, worst_moment, largest);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, MjcfRobotModel,
                         ::testing::Values("spejbl-paper", "atlas10", "valkyrie35", "cad10"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

TEST(Mjcf, ExportedFilesLoadInMuJoCoFromDiskWithTheirMeshes) {
  for (const char* name : {"spejbl-paper", "cad10"}) {  // cad10: package:// millimetre meshes
    const auto p = prepare(name);
    const fs::path dir = fs::temp_directory_path() / ("gaitstudio-mjcf-" + std::string(name) + "-" +
                                                      std::to_string(::getpid()));
    fs::remove_all(dir);
    MjcfOptions o;
    const MjcfRobot robot = writeMjcf(*p, dir.string(), o);
    EXPECT_TRUE(robot.mesh_warnings.empty());
    EXPECT_GT(robot.meshes.size(), 0u) << name;
    char error[1000] = "";
    mjModel* m = mj_loadXML((dir / "robot.xml").c_str(), nullptr, error, sizeof error);
    ASSERT_NE(m, nullptr) << name << ": " << error;
    EXPECT_EQ(m->nmesh, static_cast<int>(robot.meshes.size()));
    EXPECT_NEAR(mj_getTotalmass(m), p->model().totalMass_kg(), 1e-12 * p->model().totalMass_kg());
    EXPECT_EQ(m->nu, kChainJoints);
    for (int a = 0; a < m->nu; ++a) {
      EXPECT_EQ(m->actuator_ctrllimited[a], 1);
      EXPECT_GT(m->actuator_ctrlrange[2 * a + 1], 0.0);
    }
    EXPECT_LE(m->opt.timestep, 1e-3);
    mj_deleteModel(m);
    fs::remove_all(dir);
  }
}

TEST(Mjcf, BadOptionsAreRefusedByName) {
  const auto p = prepare("spejbl-paper");
  MjcfOptions o;
  o.timestep_s = 2e-3;
  EXPECT_NE(refusal([&] { (void)buildMjcf(*p, o); }).find("at most 1 ms"), std::string::npos);
  o = {};
  o.friction_scale = -1.0;
  EXPECT_NE(refusal([&] { (void)buildMjcf(*p, o); }).find("friction scale"), std::string::npos);
  o = {};
  o.armature_kgm2 = -1.0;
  EXPECT_NE(refusal([&] { (void)buildMjcf(*p, o); }).find("armature"), std::string::npos);
  o = {};
  o.armature_kgm2 = 2e-3;
  EXPECT_NE(buildMjcf(*p, o).xml.find("armature=\"0.002\""), std::string::npos);
  o = {};
  o.trunk_mass_scale = std::nan("");
  EXPECT_NE(refusal([&] { (void)buildMjcf(*p, o); }).find("trunk mass scale"), std::string::npos);
}

// --- Standing --------------------------------------------------------------------------------

TEST(Simulation, TheZeroPostureUnderPdStandsStillForFiveSeconds) {
  const auto p = prepare("spejbl-paper");
  const StandingReport r = simulateStanding(*p, 5.0);
  std::printf(
      "[          ] standing 5 s: largest joint error %.3f deg (at the end %.3f), trunk "
      "drift %.2f mm, tilt %.3f deg, final speed %.2e m/s, least sole forces %.2f / %.2f N\n",
      r.max_joint_error_rad * 180 / M_PI, r.final_joint_error_rad * 180 / M_PI,
      r.trunk_drift_m * 1e3, r.trunk_tilt_rad * 180 / M_PI, r.final_trunk_speed_mps,
      r.min_sole_force_z_N[0], r.min_sole_force_z_N[1]);
  // Still: the PD's sag under the robot's own weight is a fraction of a degree (gravity torque
  // / Kp), the trunk settles into the soft contact by a millimetre, both feet keep carrying
  // weight, and nothing moves at the end.
  EXPECT_LT(r.max_joint_error_rad, 1.0 * M_PI / 180);
  EXPECT_LT(r.trunk_drift_m, 2e-3);
  EXPECT_LT(r.trunk_tilt_rad, 1.0 * M_PI / 180);
  EXPECT_LT(r.final_trunk_speed_mps, 1e-4);
  const double weight = p->model().totalMass_kg() * 9.81;
  EXPECT_GT(r.min_sole_force_z_N[0], 0.25 * weight);
  EXPECT_GT(r.min_sole_force_z_N[1], 0.25 * weight);
}

// At the zero posture SPEJBL's knees rest on their range stop (0 … 2.09 rad), so the stop,
// not the PD, holds them. Crouched 3 cm, every joint is off its stops and the PD alone holds
// the robot up against gravity.
TEST(Simulation, ACrouchUnderPdAloneStandsStillForFiveSeconds) {
  const auto p = prepare("spejbl-paper");
  const StanceChain& chain = p->chain();
  ChainData d;
  forwardKinematics(chain, d, Vector12d::Zero());
  const Pose X_S_swing = d.X_S_body[kChainBodies];  // the swing sole (index 13)
  const Pose X_S_pelvis = pelvisPose_S(chain, d);
  DoubleSupportPose pose;
  pose.swing_sole_x_m = X_S_swing.p_AB.x();
  pose.swing_sole_y_m = X_S_swing.p_AB.y();
  pose.pelvis_x_m = X_S_pelvis.p_AB.x();
  pose.pelvis_y_m = X_S_pelvis.p_AB.y();
  pose.pelvis_z_m = X_S_pelvis.p_AB.z() - 0.03;
  const Vector12d crouch = solveDoubleSupport(chain, d, pose).q;
  for (int i = 0; i < kChainJoints; ++i) {
    const JointLimits& l = chain.joints()[static_cast<std::size_t>(i)].limits;
    ASSERT_GT(std::min(crouch[i] - l.lower_rad, l.upper_rad - crouch[i]), 0.05)
        << chain.joints()[static_cast<std::size_t>(i)].name << " is near a stop";
  }
  const StandingReport r = simulateStanding(*p, 5.0, {}, crouch);
  std::printf(
      "[          ] crouch 5 s: largest joint error %.3f deg (at the end %.3f), trunk drift %.2f "
      "mm, tilt %.3f deg, final speed %.2e m/s, least sole forces %.2f / %.2f N\n",
      r.max_joint_error_rad * 180 / M_PI, r.final_joint_error_rad * 180 / M_PI,
      r.trunk_drift_m * 1e3, r.trunk_tilt_rad * 180 / M_PI, r.final_trunk_speed_mps,
      r.min_sole_force_z_N[0], r.min_sole_force_z_N[1]);
  // The PD sags by the gravity torque over Kp (a knee's ~0.3 N m over 43 N m/rad: ~0.4°).
  EXPECT_GT(r.max_joint_error_rad, 1e-5) << "the PD carries load";
  EXPECT_LT(r.max_joint_error_rad, 2.0 * M_PI / 180);
  EXPECT_LT(r.trunk_drift_m, 5e-3);
  EXPECT_LT(r.trunk_tilt_rad, 1.0 * M_PI / 180);
  EXPECT_LT(r.final_trunk_speed_mps, 1e-4);
  const double weight = p->model().totalMass_kg() * 9.81;
  EXPECT_GT(r.min_sole_force_z_N[0], 0.25 * weight);
  EXPECT_GT(r.min_sole_force_z_N[1], 0.25 * weight);
}

// --- The paper gait --------------------------------------------------------------------------

TEST(Simulation, ThePaperGaitOverFourHalfSteps) {
  const Solved& g = paperGait();
  ASSERT_EQ(g.result.status, SolveStatus::Converged);
  SimulationOptions o;
  o.steps = 4;
  const SimulationResult sim = simulateGait(*g.prepared, g.result, o);
  const SimulationReport& r = sim.report;
  std::fputs(simulationSummary(sim).c_str(), stdout);
  ASSERT_TRUE(r.completed);
  const double T = g.prepared->study().problem.timing.step_duration_s;
  const double dt = sim.options.timestep_s;  // chosen for the gains: 0.5 ms for SPEJBL
  EXPECT_DOUBLE_EQ(dt, 5e-4);
  ASSERT_EQ(sim.trace.t_s.size(), static_cast<std::size_t>(std::lround(4 * T / dt)) + 1);
  // The start is the plan's state.
  EXPECT_LT((sim.trace.q_rad[0] - sim.trace.q_ref_rad[0]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((sim.trace.X_W_trunk[0].p_AB - sim.trace.X_W_trunk_planned[0].p_AB).norm(), 1e-12);
  // The reference is the trajectory export's walk (its own code path from the same splines).
  TrajectoryExportOptions e;
  e.rate_Hz = 1.0 / dt;
  e.steps = 4;
  const ExportedTrajectory x = exportTrajectory(*g.prepared, g.result, e);
  ASSERT_EQ(x.t_s.size(), sim.trace.t_s.size());
  double worst_q = 0.0, worst_base = 0.0;
  for (std::size_t k = 0; k < x.t_s.size(); k += 7) {
    for (int c = 0; c < kChainJoints; ++c) {
      for (int i = 0; i < kChainJoints; ++i) {
        if (sim.trace.joints[static_cast<std::size_t>(i)] ==
            x.joint_names[static_cast<std::size_t>(c)]) {
          worst_q = std::max(worst_q, std::abs(x.position(static_cast<Eigen::Index>(k), c) -
                                               sim.trace.q_ref_rad[k][i]));
        }
      }
    }
    worst_base =
        std::max(worst_base, (x.X_W_base[k].p_AB - sim.trace.X_W_trunk_planned[k].p_AB).norm());
  }
  EXPECT_LT(worst_q, 1e-12);
  EXPECT_LT(worst_base, 1e-12);
  // At the start MuJoCo's contact carries the planned ground force and CoP, to what its soft
  // contact settles in the first step.
  EXPECT_NEAR(sim.trace.cop_sole_m[0].x(), sim.trace.cop_planned_m[0].x(), 0.01);
  // The honest outcome with the default gains, measured: it walks all four half steps
  // (docs/simulation.md). A change that makes it fall is a regression to look at.
  EXPECT_TRUE(r.walked_all) << r.verdict;
  EXPECT_EQ(r.steps_walked, 4);
  EXPECT_GT(r.reached_distance_m, 0.8 * r.planned_distance_m);
  for (const JointTracking& j : r.joints) {
    EXPECT_TRUE(std::isfinite(j.rms_error_rad)) << j.joint;
    EXPECT_LT(j.rms_error_rad, 5.0 * M_PI / 180) << j.joint;
  }
  EXPECT_LT(r.cop_rms_difference_m, 0.05);
  // The mirrored half steps push sideways the other way: the mean lateral ground force on the
  // stance sole has the plan's sign in every half step (the odd ones' wrench is mirrored).
  for (int m = 0; m < 4; ++m) {
    double planned = 0.0, measured = 0.0;
    for (std::size_t k = 0; k < sim.trace.t_s.size(); ++k) {
      if (sim.trace.step[k] != m) continue;
      planned += sim.trace.force_planned_N[k].y();
      measured += sim.trace.force_sole_N[k].y();
    }
    EXPECT_GT(planned * measured, 0.0) << "half step " << m;
    EXPECT_EQ(planned > 0.0, m % 2 == 0) << "half step " << m << ": the plan's F_y alternates";
  }
  // Deterministic: the same run gives the same trace.
  const SimulationResult again = simulateGait(*g.prepared, g.result, o);
  EXPECT_EQ(again.trace.q_rad.back(), sim.trace.q_rad.back());
}

TEST(Simulation, CancelStopsAndKeepsTheTraceSoFar) {
  const Solved& g = paperGait();
  SimulationOptions o;
  o.steps = 4;
  int calls = 0;
  const SimulationResult sim = simulateGait(*g.prepared, g.result, o, [&](double t, double t_end) {
    ++calls;
    EXPECT_NEAR(t_end, 4 * g.prepared->study().problem.timing.step_duration_s, 1e-9);
    return t < 0.2;
  });
  EXPECT_FALSE(sim.report.completed);
  EXPECT_FALSE(sim.report.walked_all);
  EXPECT_GT(calls, 10);
  EXPECT_NEAR(sim.report.simulated_time_s, 0.2, 0.02);
  EXPECT_FALSE(sim.trace.t_s.empty());
  EXPECT_NE(sim.report.verdict.find("cancelled"), std::string::npos);
}

TEST(Simulation, ARobustnessRunChangesTheSimulatedRobotOnly) {
  const Solved& g = paperGait();
  SimulationOptions o;
  o.steps = 1;
  o.friction_scale = 0.5;
  o.trunk_mass_scale = 1.1;
  o.actuator_delay_s = 5e-3;
  const SimulationResult sim = simulateGait(*g.prepared, g.result, o);
  // The plan is the same; the delay holds the first command for 5 ms.
  EXPECT_EQ(sim.trace.torque_planned_Nm[0],
            simulateGait(*g.prepared, g.result, {}).trace.torque_planned_Nm[0]);
  ASSERT_DOUBLE_EQ(sim.options.timestep_s, 5e-4);  // the delay is 10 steps
  EXPECT_EQ(sim.trace.torque_applied_Nm[10], sim.trace.torque_applied_Nm[0]);
  EXPECT_NE(sim.trace.torque_applied_Nm[11], sim.trace.torque_applied_Nm[0]);
  // The simulated robot: μ halved on the soles and the floor, the trunk 10 % heavier.
  MjcfOptions mo;
  mo.friction_scale = 0.5;
  mo.trunk_mass_scale = 1.1;
  const MjcfRobot robot = buildMjcf(*g.prepared, mo);
  const MjcfRobot plain = buildMjcf(*g.prepared);
  MujocoModel changed(robot.xml), nominal(plain.xml);
  const double mu = g.prepared->study().problem.contact.friction_coefficient;
  for (const char* geom : {"floor", "sole_r_sole", "sole_l_sole"}) {
    const int id = mj_name2id(changed.model(), mjOBJ_GEOM, geom);
    ASSERT_GE(id, 0) << geom;
    EXPECT_DOUBLE_EQ(changed.model()->geom_friction[3 * id], 0.5 * mu) << geom;
  }
  const int trunk = mj_name2id(changed.model(), mjOBJ_BODY, robot.trunk_body.c_str());
  EXPECT_NEAR(changed.model()->body_mass[trunk], 1.1 * nominal.model()->body_mass[trunk], 1e-12);
  EXPECT_NEAR(mj_getTotalmass(changed.model()) - mj_getTotalmass(nominal.model()),
              0.1 * nominal.model()->body_mass[trunk], 1e-12);
  const nlohmann::json j = nlohmann::json::parse(simulationJson(*g.prepared, sim));
  EXPECT_DOUBLE_EQ(j["options"]["friction_coefficient"].get<double>(),
                   0.5 * g.prepared->study().problem.contact.friction_coefficient);
  EXPECT_DOUBLE_EQ(j["options"]["actuator_delay_s"].get<double>(), 5e-3);
}

TEST(Simulation, BadOptionsAreRefusedByName) {
  const Solved& g = paperGait();
  const auto refused = [&](const SimulationOptions& o) {
    return refusal([&] { (void)simulateGait(*g.prepared, g.result, o); });
  };
  SimulationOptions o;
  o.steps = 0;
  EXPECT_NE(refused(o).find("1 to 1000 half steps"), std::string::npos);
  o = {};
  o.timestep_s = 2e-3;
  EXPECT_NE(refused(o).find("at most 1 ms"), std::string::npos);
  EXPECT_NE(refused(o).find("it is 2 ms"), std::string::npos);
  o = {};
  o.timestep_s = 5e-4;
  o.actuator_delay_s = 2e-4;
  EXPECT_NE(refused(o).find("whole number of timesteps"), std::string::npos);
  o = {};
  o.kp_Nm_per_rad.assign(12, 1e6);  // far beyond what a 0.5 ms step holds on a foot
  o.timestep_s = 5e-4;
  EXPECT_NE(refused(o).find("too high for a 0.5 ms step"), std::string::npos);
  o = {};
  o.kp_Nm_per_rad = {1.0, 2.0};
  EXPECT_NE(refused(o).find("one Kp per leg joint"), std::string::npos);
  o = {};
  o.kd_Nms_per_rad.assign(12, -1.0);
  EXPECT_NE(refused(o).find("Kd of joint " + g.prepared->chain().joints()[0].name),
            std::string::npos);
  o = {};
  o.actuator_delay_s = -1e-3;
  EXPECT_NE(refused(o).find("actuator delay"), std::string::npos);
  o = {};
  o.friction_scale = 0.0;
  EXPECT_NE(refused(o).find("friction scale"), std::string::npos);
  SolveResult empty;
  EXPECT_NE(refusal([&] { (void)simulateGait(*g.prepared, empty, {}); }).find("no gait"),
            std::string::npos);
}

TEST(Simulation, AGivenKpGetsItsOwnCriticalDamping) {
  const Solved& g = paperGait();
  SimulationOptions o;
  o.steps = 1;
  o.kp_Nm_per_rad.assign(12, 10.0);
  const SimulationResult sim = simulateGait(*g.prepared, g.result, o);
  for (int i = 0; i < kChainJoints; ++i) {
    const auto u = static_cast<std::size_t>(i);
    EXPECT_NEAR(sim.gains.kd_Nms_per_rad[u],
                2.0 * std::sqrt(10.0 * sim.gains.effective_inertia_kgm2[u]), 1e-12);
  }
  EXPECT_EQ(sim.gains.how.rfind("Kp given; Kd = 2 sqrt(Kp m_i)", 0), 0u) << sim.gains.how;
}

TEST(Simulation, WithoutFeedbackTheGaitFallsAndTheReportSaysWhenAndWhere) {
  const Solved& g = paperGait();
  SimulationOptions o;
  o.steps = 4;
  o.kp_Nm_per_rad.assign(12, 0.0);
  o.kd_Nms_per_rad.assign(12, 0.0);
  const SimulationResult sim = simulateGait(*g.prepared, g.result, o);
  const SimulationReport& r = sim.report;
  ASSERT_TRUE(r.completed);
  ASSERT_FALSE(r.walked_all) << "feed-forward alone does not walk: " << r.verdict;
  ASSERT_TRUE(r.fall_time_s.has_value());
  const double T = g.prepared->study().problem.timing.step_duration_s;
  EXPECT_EQ(r.steps_walked, static_cast<int>(std::floor(*r.fall_time_s / T)));
  EXPECT_LT(r.steps_walked, 4);
  EXPECT_DOUBLE_EQ(sim.trace.t_s.back(), *r.fall_time_s);
  EXPECT_EQ(r.slip_per_step_m.size(), static_cast<std::size_t>(r.steps_walked + 1));
  EXPECT_NE(r.verdict.find("fell at t = "), std::string::npos);
  EXPECT_NE(r.verdict.find("in half step " + std::to_string(r.steps_walked + 1) + " of 4"),
            std::string::npos)
      << r.verdict;
  EXPECT_FALSE(r.fall_reason.empty());
  std::printf("[          ] without feedback: %s\n", r.verdict.c_str());
}

TEST(Simulation, TheFilesHoldTheReportAndOneRowPerSample) {
  const Solved& g = paperGait();
  SimulationOptions o;
  o.steps = 1;
  const SimulationResult sim = simulateGait(*g.prepared, g.result, o);
  const fs::path dir =
      fs::temp_directory_path() / ("gaitstudio-simfiles-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  writeSimulationFiles(*g.prepared, sim, dir.string());
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "sim.json"));
  EXPECT_EQ(j["format"], "gaitstudio.simulation");
  EXPECT_EQ(j["report"]["joints"].size(), 12u);
  EXPECT_EQ(j["report"]["verdict"], sim.report.verdict);
  const std::string csv = slurp(dir / "sim.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            sim.trace.t_s.size() + 1);
  EXPECT_EQ(csv.rfind("t_s,step,stance,q_ref_", 0), 0u);
  fs::remove_all(dir);
}

// --- The generated humanoids --------------------------------------------------------------------

class SimulateHumanoid : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulateHumanoid, ItsSolvedGaitRunsInMuJoCo) {
  const auto p = prepare(GetParam());
  const SolveResult r = solveGait(p->chain(), p->problem(), p->startingPoint(), p->study().solver);
  ASSERT_FALSE(r.evaluation.step.t_s.empty());
  SimulationOptions o;
  o.steps = 2;
  const SimulationResult sim = simulateGait(*p, r, o);
  std::printf("[          ] %s (%s): %s\n", GetParam().c_str(), toString(r.status),
              sim.report.verdict.c_str());
  EXPECT_TRUE(sim.report.completed);
  EXPECT_LT((sim.trace.q_rad[0] - sim.trace.q_ref_rad[0]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(std::isfinite(sim.report.reached_distance_m));
  EXPECT_FALSE(sim.report.verdict.empty());
}

INSTANTIATE_TEST_SUITE_P(GeneratedHumanoids, SimulateHumanoid,
                         ::testing::Values("atlas10", "valkyrie35", "cad10"));

// --- The CLI ---------------------------------------------------------------------------------

class CliSimulate : public CliTest {};

TEST_F(CliSimulate, FromAStudyItSolvesFirstAndWritesTheFiles) {
  const CliRun r =
      run("simulate --study " + quoted(paperStudyPath()) + " --steps 2 --out sim --plots");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("solving"), std::string::npos);
  EXPECT_NE(r.out.find("MuJoCo: walked all 2 half steps"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "sim" / "sim.json"));
  EXPECT_TRUE(fs::exists(dir_ / "sim" / "sim.csv"));
  for (const char* chart : {"sim-tracking-error", "sim-cop-x", "sim-cop-y", "sim-normal-force"}) {
    for (const char* suffix : {".png", ".svg"}) {
      EXPECT_GT(fs::file_size(dir_ / "sim" / (std::string(chart) + suffix)), 1000u) << chart;
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "sim"), fs::directory_iterator{}), 10);
}

TEST_F(CliSimulate, FromAResultFileItNamesWhatItSimulated) {
  ASSERT_EQ(run("optimize --quiet --out paper").status, 0);
  const CliRun r = run("simulate --result paper/result.json --steps 1 --rate 100 --out sim");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("MuJoCo: walked all 1 half steps"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "sim" / "sim.json"));
  EXPECT_EQ(j["solve"]["status"], "converged");
  EXPECT_GT(j["solve"]["cost_J"].get<double>(), 0.0);
  const std::string csv = slurp(dir_ / "sim" / "sim.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 59);  // 0.58 s at 100 Hz, and the end
  EXPECT_NE(csv.find(",r_sole,"), std::string::npos);
}

TEST_F(CliSimulate, BadOptionsExitTwoAndWriteNothing) {
  for (const std::string& args :
       {std::string("simulate --study ") + quoted(paperStudyPath()) + " --kp 1,2 --out sim",
        std::string("simulate --study ") + quoted(paperStudyPath()) + " --timestep-ms 5 --out sim",
        std::string("simulate --study ") + quoted(paperStudyPath()) + " --result x.json --out sim",
        std::string("simulate --out sim"),
        std::string("simulate --study ") + quoted(paperStudyPath()) + " --plots",
        std::string("simulate --result missing.json --out sim"),
        std::string("simulate --study ") + quoted(paperStudyPath()) +
            " --friction-scale -1 --out sim"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_FALSE(fs::exists(dir_ / "sim")) << args;
  }
}

TEST_F(CliSimulate, ExportMjcfWritesTheModelAndItsMeshes) {
  const CliRun r = run("export-mjcf --study " + quoted(paperStudyPath()) + " --out mj");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "mj" / "robot.xml"));
  EXPECT_FALSE(fs::is_empty(dir_ / "mj" / "meshes"));
  const CliRun bad =
      run("export-mjcf --study " + quoted(paperStudyPath()) + " --out mj2 --timestep-ms 0");
  EXPECT_EQ(bad.status, 2) << bad.out << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "mj2"));
}

}  // namespace
}  // namespace gs::test
