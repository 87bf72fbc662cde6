// Real robots' URDFs (issue #13): the generated test humanoids (models/humanoids/) with a
// floating root, a waist, arms, a head, sensor frames, pitch–roll–yaw and oblique hips, feet
// as a box, four spheres and a mesh. The biped is found by structure, everything else locked;
// our dynamics on the reduced model against KDL built from the original URDF with the locked
// joints held (its own inertia arithmetic, not our merge); every refusal's message.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <unistd.h>

#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include <nlohmann/json.hpp>

#include "dynamics/dynamics.hpp"
#include "kdl_oracle.hpp"
#include "model/biped.hpp"
#include "model/chain.hpp"
#include "model/symmetry.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/sweep.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

std::string humanoid(const std::string& name) {
  return std::string(GAITSTUDIO_MODELS_DIR) + "/humanoids/" + name + "_description/urdf/" + name +
         ".urdf";
}

Biped analyse(const std::string& name, const BipedSettings& s = {}) {
  return analyseBiped(Model::loadUrdfFile(humanoid(name)), s);
}

bool hasLocked(const BipedReport& r, const std::string& name) {
  for (const auto& l : r.locked) {
    if (l.name == name) return true;
  }
  return false;
}

const LockedJoint& locked(const BipedReport& r, const std::string& name) {
  for (const auto& l : r.locked) {
    if (l.name == name) return l;
  }
  throw std::logic_error("not locked: " + name);
}

TEST(OwnRobot, Atlas10FloatingRootPitchRollYawHipsBoxFeet) {
  const Biped b = analyse("atlas10");
  const BipedReport& r = b.report;
  EXPECT_EQ(r.trunk, "pelvis");
  EXPECT_NE(r.free_base.find("'floating_base' (floating) from 'world'"), std::string::npos)
      << r.free_base;
  const std::vector<std::string> right{"r_hip_pitch", "r_hip_roll",    "r_hip_yaw",
                                       "r_knee",      "r_ankle_pitch", "r_ankle_roll"};
  EXPECT_EQ(r.legs[0].side, "right");
  EXPECT_EQ(r.legs[0].joints, right);
  EXPECT_EQ(r.legs[1].joints[0], "l_hip_pitch");
  const std::vector<std::string> classes{"pitch", "roll", "yaw", "pitch", "pitch", "roll"};
  EXPECT_EQ(r.legs[0].classes, classes);
  EXPECT_EQ(r.legs[1].classes, classes);
  EXPECT_NEAR(r.total_mass_kg, 10.0, 1e-9);
  // Waist, head (2), arms (2 x 4): locked at 0, their subtrees merged.
  EXPECT_EQ(r.locked.size(), 11u);
  for (const char* j : {"waist_yaw", "head_yaw", "head_pitch", "l_shoulder_pitch", "r_elbow"})
    EXPECT_TRUE(hasLocked(r, j)) << j;
  EXPECT_EQ(locked(r, "waist_yaw").hangs_from, "pelvis");
  EXPECT_GT(locked(r, "waist_yaw").merged_mass_kg, locked(r, "head_yaw").merged_mass_kg);
  // Soles from the collision boxes: 0.2 x 0.08 m, S at the middle of the front edge.
  for (int s = 0; s < 2; ++s) {
    const SoleInfo& sole = r.soles[s];
    EXPECT_EQ(sole.source, "collision box of '" + sole.foot_link + "'");
    EXPECT_NEAR(sole.length_m, 0.20, 1e-12);
    EXPECT_NEAR(sole.width_m, 0.08, 1e-12);
    EXPECT_LT((sole.X_link_sole.p_AB - Eigen::Vector3d(0.13, 0.0, -0.0625)).norm(), 1e-12);
    EXPECT_TRUE(sole.X_link_sole.R_AB.isIdentity(1e-12));
  }
  EXPECT_EQ(r.soles[0].foot_link, "r_foot");
  // The reduced model: world dropped, 12 movable joints, the chain builds with any stance.
  EXPECT_EQ(b.model.links()[b.model.rootLink()].name, "pelvis");
  int movable = 0;
  for (const Joint& j : b.model.joints()) movable += j.type != JointType::Fixed;
  EXPECT_EQ(movable, 12);
  const StanceChain c = StanceChain::build(b.model, "r_sole");
  EXPECT_EQ(c.joints()[0].name, "r_ankle_roll");
  EXPECT_EQ(c.joints()[5].name, "r_hip_pitch");
  EXPECT_NEAR(c.totalMass_kg(), 10.0, 1e-9);
  EXPECT_NEAR(r.leg_length_m, 0.45, 1e-9);
}

TEST(OwnRobot, Valkyrie35ObliqueHipsSphereFeetGrippersAndMimics) {
  const Biped b = analyse("valkyrie35");
  const BipedReport& r = b.report;
  EXPECT_EQ(r.trunk, "base");
  EXPECT_EQ(r.free_base, "");
  EXPECT_EQ(r.legs[1].side, "left");
  const std::vector<std::string> left{"leftHipRoll",   "leftHipYaw",     "leftHipPitch",
                                      "leftKneePitch", "leftAnklePitch", "leftAnkleRoll"};
  EXPECT_EQ(r.legs[1].joints, left);
  const std::vector<std::string> classes{"oblique", "oblique", "pitch", "pitch", "pitch", "roll"};
  EXPECT_EQ(r.legs[1].classes, classes);
  EXPECT_NEAR(r.legs[1].axes_trunk[0].z(), std::sqrt(0.5), 1e-12);
  // Grippers: the prismatic finger at 0 (clamped into its range), its mimic at −1 times it.
  for (const LockedJoint& l : r.locked) {
    if (l.name.find("GripperFingerMimic") != std::string::npos) {
      EXPECT_NE(l.source.find("mimics"), std::string::npos) << l.name;
    }
  }
  EXPECT_TRUE(hasLocked(r, "rightWristCameraSpin"));
  EXPECT_EQ(locked(r, "rightWristCameraSpin").type, JointType::Continuous);
  // Soles from four spheres: the rectangle of their lowest points.
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(r.soles[s].source, "4 collision spheres of '" + r.soles[s].foot_link + "'");
    EXPECT_NEAR(r.soles[s].length_m, 0.25, 1e-9);
    EXPECT_NEAR(r.soles[s].width_m, 0.14, 1e-9);
    EXPECT_NEAR(r.soles[s].tilt_rad, 0.0, 1e-12);
  }
  EXPECT_NEAR(r.total_mass_kg, 35.06, 1e-6);
  EXPECT_NO_THROW(StanceChain::build(b.model, "l_sole"));
}

TEST(OwnRobot, LockedPosturesComeFromTheStudyAndMimicsFollow) {
  BipedSettings s;
  s.locked_joints = {{"waist_yaw", 0.3}, {"l_elbow", -0.5}};
  const Biped b = analyse("atlas10", s);
  EXPECT_DOUBLE_EQ(locked(b.report, "waist_yaw").value, 0.3);
  EXPECT_EQ(locked(b.report, "waist_yaw").source, "study");
  // The torso turned by 0.3 rad about z: its frame in the pelvis.
  const std::vector<Pose> W = b.model.zeroPosePoses();
  const Pose& torso = W[b.model.linkIndex("torso")];
  EXPECT_NEAR(std::atan2(torso.R_AB(1, 0), torso.R_AB(0, 0)), 0.3, 1e-12);

  const Model v = Model::loadUrdfFile(humanoid("valkyrie35"));
  std::string finger, mimic;
  for (const Joint& j : v.joints()) {
    if (j.mimic && j.name.rfind("left", 0) == 0) {
      mimic = j.name;
      finger = j.mimic->joint;
    }
  }
  ASSERT_FALSE(finger.empty());
  const double open = 0.5 * (v.joints()[v.jointIndex(finger)].limits.lower_rad +
                             v.joints()[v.jointIndex(finger)].limits.upper_rad);
  BipedSettings g;
  g.locked_joints = {{finger, open}};
  const Biped vb = analyseBiped(v, g);
  const Joint& mj = v.joints()[v.jointIndex(mimic)];
  EXPECT_DOUBLE_EQ(locked(vb.report, mimic).value, mj.mimic->multiplier * open + mj.mimic->offset);
}

TEST(OwnRobot, Cad10MeshFeet) {
  const Biped b = analyse("cad10");
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(b.report.soles[s].source, "collision mesh of '" + b.report.soles[s].foot_link + "'");
    EXPECT_NEAR(b.report.soles[s].length_m, 0.20, 1e-6);  // float STL
    EXPECT_NEAR(b.report.soles[s].width_m, 0.08, 1e-6);
  }
}

TEST(OwnRobot, SpejblKeepsItsSoleFrames) {
  const Biped b = analyseBiped(Model::loadUrdfFile(spejblUrdf()));
  EXPECT_EQ(b.report.trunk, "base_link");
  EXPECT_EQ(b.report.soles[0].source, "URDF frame 'r_sole'");
  EXPECT_TRUE(b.report.locked.empty());
  EXPECT_EQ(b.model.links().size(), Model::loadUrdfFile(spejblUrdf()).links().size());
}

// --- KDL from the original URDF, locked joints held ------------------------------------

KDL::Frame toKdl(const Pose& X) {
  KDL::Rotation R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = X.R_AB(r, c);
  }
  return KDL::Frame(R, KDL::Vector(X.p_AB.x(), X.p_AB.y(), X.p_AB.z()));
}

void fold(double& worst, double a, double b) {
  const double e = std::abs(a - b);
  if (!(e <= worst)) worst = e;
}

class OwnRobotKdl : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(OwnRobotKdl, TorquesAndGroundWrenchMatchKdlOverAThousandStates) {
  const auto& [name, stance] = GetParam();
  BipedSettings settings;
  if (name == "valkyrie35")
    settings.locked_joints = {
        {"torso_pitch", 0.2}, {"leftElbowPitch", -0.7}, {"rightShoulderRoll", -0.3}};
  if (name == "atlas10") settings.locked_joints = {{"waist_yaw", 0.25}, {"l_elbow", -0.6}};
  const Biped b = analyse(name, settings);
  const StanceChain chain = StanceChain::build(b.model, stance == 0 ? "r_sole" : "l_sole");
  std::map<std::string, double> held;
  for (const LockedJoint& l : b.report.locked) held[l.name] = l.value;
  const SoleInfo& st = b.report.soles[stance];
  const SoleInfo& sw = b.report.soles[1 - stance];
  ASSERT_EQ(st.frame_link, st.foot_link);
  const KdlOracle o =
      buildKdlOracle(humanoid(name), OracleSole{st.foot_link, toKdl(st.X_link_sole)},
                     OracleSole{sw.foot_link, toKdl(sw.X_link_sole)}, held);
  ASSERT_EQ(o.joint_names.size(), 12u);
  for (int i = 0; i < 12; ++i) ASSERT_EQ(o.joint_names[i], chain.joints()[i].name);
  KDL::ChainIdSolver_RNE rne(o.chain, KDL::Vector(0, 0, -9.81));
  std::mt19937_64 rng(13);
  double worst_torque = 0, worst_wrench = 0, largest = 0;
  ChainData d;
  for (int s = 0; s < 1000; ++s) {
    const RandomState x = randomState(chain, rng);
    KDL::JntArray q(o.chain.getNrOfJoints()), qd(q.rows()), qdd(q.rows()), tau(q.rows());
    for (int i = 0; i < 12; ++i) {
      q(6 + i) = x.q[i];
      qd(6 + i) = x.qd[i];
      qdd(6 + i) = x.qdd[i];
    }
    KDL::Wrenches fext(o.chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(rne.CartToJnt(q, qd, qdd, fext, tau), 0);
    inverseDynamics(chain, d, x.q, x.qd, x.qdd);
    for (int i = 0; i < 12; ++i) {
      fold(worst_torque, d.torque_Nm[i], tau(6 + i));
      largest = std::max(largest, std::abs(tau(6 + i)));
    }
    for (int i = 0; i < 3; ++i) {
      fold(worst_wrench, d.ground.force_S_N[i], tau(i));
      fold(worst_wrench, d.ground.moment_S_Nm[i], tau(3 + i));
    }
  }
  EXPECT_GT(largest, 1.0);  // a real load, not a vacuous match
  EXPECT_LT(worst_torque, 1e-9) << name << ": worst joint torque difference (N m)";
  EXPECT_LT(worst_wrench, 1e-9) << name << ": worst ground wrench difference (N, N m)";
}

INSTANTIATE_TEST_SUITE_P(GeneratedHumanoids, OwnRobotKdl,
                         ::testing::Combine(::testing::Values("atlas10", "valkyrie35", "cad10"),
                                            ::testing::Values(0, 1)),
                         [](const auto& info) {
                           return std::get<0>(info.param) +
                                  (std::get<1>(info.param) == 0 ? "_right" : "_left");
                         });

/// A private copy of a generated humanoid's package in a temporary folder of this test
/// process, with `urdf_text` as its URDF and the real meshes linked: tests that need a URDF
/// file never write into the source tree, and parallel test processes never share one.
fs::path privatePackage(const std::string& name, const std::string& urdf_text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path root = fs::temp_directory_path() / ("gaitstudio-" + std::string(info->name()) +
                                                     "-" + std::to_string(::getpid()));
  const fs::path pkg = root / (name + "_description");
  fs::remove_all(root);
  fs::create_directories(pkg / "urdf");
  fs::create_directory_symlink(fs::path(humanoid(name)).parent_path().parent_path() / "meshes",
                               pkg / "meshes");
  const fs::path urdf = pkg / "urdf" / (name + ".urdf");
  std::ofstream(urdf) << urdf_text;
  return urdf;
}

/// Removes what privatePackage made, whatever the test did.
struct PackageCleanup {
  fs::path urdf;
  ~PackageCleanup() { fs::remove_all(urdf.parent_path().parent_path().parent_path()); }
};

// --- The studies in resources/studies/ solve, and the left stance is the right's mirror ----

class OwnRobotSolve : public ::testing::TestWithParam<std::string> {};

TEST_P(OwnRobotSolve, ConvergesFeasibleAndTheLeftStanceIsTheMirrorImage) {
  const std::string study =
      std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/" + GetParam() + ".json";
  Study right_study = loadStudyFile(study);
  Study left_study = right_study;
  left_study.stance_sole = "l_sole";
  const std::string dir = fs::path(study).parent_path().string();
  const auto r = PreparedStudy::prepare(right_study, dir);
  const auto l = PreparedStudy::prepare(left_study, dir);
  const SolveResult a = solveGait(r->chain(), r->problem(), r->startingPoint(), r->study().solver);
  const SolveResult b = solveGait(l->chain(), l->problem(), l->startingPoint(), l->study().solver);
  const double tol = r->study().solver.feasibility_tolerance;
  // The half step to 10 µm. clang's sanitizer builds round differently and SLSQP takes
  // another path: there the left-stance atlas10 first run ends infeasible where GCC's
  // release build converges, and the feasibility phases reach the same J (80.2565) with a
  // half step 15 µm shorter (the optimum is flat along the step), so there 0.1 mm, as for
  // the double-support pose below.
#ifdef GAITSTUDIO_SANITIZER_BUILD
  const double step_tol_m = 1e-4;
#else
  const double step_tol_m = 1e-5;
#endif
  ASSERT_EQ(a.status, SolveStatus::Converged) << a.message;
  ASSERT_EQ(b.status, SolveStatus::Converged) << b.message;
  EXPECT_LE(a.evaluation.maxViolation(), tol);
  EXPECT_LE(b.evaluation.maxViolation(), tol);
  EXPECT_GT(a.evaluation.step.half_step_length_m, 0.05);
  EXPECT_NEAR(b.evaluation.cost_J, a.evaluation.cost_J, 1e-5 * a.evaluation.cost_J);
  EXPECT_NEAR(b.evaluation.step.half_step_length_m, a.evaluation.step.half_step_length_m,
              step_tol_m);
  const int o = 12 * r->study().problem.timing.segments;
  for (int i = 0; i < 7; ++i) {
    const double mirror = (i == 1 || i == 2 || i == 4) ? -1.0 : 1.0;  // y and yaw change sign
    EXPECT_NEAR(b.P[o + i], mirror * a.P[o + i], 1e-4) << "pose entry " << i;
  }
  std::printf(
      "[          ] %s: %.2f kg, J %.6g, half step %.4f m, speed %.4f m/s, %d iterations, %.2f s; "
      "%s\n",
      GetParam().c_str(), r->chain().totalMass_kg(), a.evaluation.cost_J,
      a.evaluation.step.half_step_length_m,
      a.evaluation.step.half_step_length_m / r->study().problem.timing.step_duration_s,
      a.iterations, a.wall_time_s, r->symmetry().summary().c_str());
}

// valkyrie35's default start ends infeasible (its rear ankle pitch below the −0.8 rad limit,
// the CoP outside the sole at t = 0); the solver's feasibility phases bring both stances to
// the same gait (engine/optim/solver.cpp).
INSTANTIATE_TEST_SUITE_P(GeneratedHumanoids, OwnRobotSolve,
                         ::testing::Values("atlas10", "cad10", "valkyrie35"));

TEST(OwnRobot, Cad10IsMirrorAveragedWithItsLargestAsymmetryReported) {
  const std::string study = std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/cad10.json";
  const auto p = PreparedStudy::loadFile(study);
  EXPECT_TRUE(p->symmetry().symmetrised);
  EXPECT_GT(p->symmetry().largest_mass_relative, 1e-3);  // CAD-like: about 0.3 %
  EXPECT_LT(p->symmetry().largest_mass_relative, kMirrorMassTolerance);
  ASSERT_FALSE(p->symmetry().largest.empty());
  EXPECT_NE(p->symmetry().summary().find("mirror-averaged; largest asymmetry"), std::string::npos)
      << p->symmetry().summary();
  // The average is exactly symmetric: the leg exchange's own 1e-9 check passes (it is built
  // by the problem), and bodies k and 12 − k weigh the same.
  for (int k = 0; k < 6; ++k)
    EXPECT_EQ(p->chain().bodies()[k].mass_kg, p->chain().bodies()[12 - k].mass_kg);
  // The exactly symmetric robots keep their chain as built.
  const auto a =
      PreparedStudy::loadFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/atlas10.json");
  EXPECT_FALSE(a->symmetry().symmetrised);
}

TEST(OwnRobotRefusals, AnAsymmetricRobotIsRefusedWithTheLargestDifferences) {
  // The right shin 5 % heavier than the left.
  std::string t = slurp(humanoid("atlas10"));
  const auto at = t.find("<link name=\"r_shin\">");
  const auto m0 = t.find("<mass value=\"", at) + 13;
  const auto m1 = t.find('"', m0);
  const double mass = std::stod(t.substr(m0, m1 - m0));
  t.replace(m0, m1 - m0, std::to_string(mass * 1.05));
  const PackageCleanup pkg{privatePackage("atlas10", t)};
  Study s = loadStudyFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/atlas10.json");
  s.urdf_path = pkg.urdf.string();
  std::string msg;
  try {
    (void)PreparedStudy::prepare(s, pkg.urdf.parent_path().string());
  } catch (const std::invalid_argument& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("not left-right symmetric"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mass of bodies 'r_shin' / 'l_shin'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("full-cycle gait for asymmetric robots is not done yet"), std::string::npos)
      << msg;
}

// --- Refusals -----------------------------------------------------------------------------

std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("not found: " + from);
  return s.replace(at, from.size(), to);
}

std::string atlasText() {
  return slurp(humanoid("atlas10"));
}

std::string refusal(const std::string& xml, const BipedSettings& s = {}) {
  try {
    (void)analyseBiped(Model::loadUrdfString(xml, "edited.urdf",
                                             fs::path(humanoid("atlas10")).parent_path().string()),
                       s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expectRefused(const std::string& msg, const std::vector<std::string>& words) {
  ASSERT_FALSE(msg.empty()) << "accepted";
  EXPECT_EQ(msg.rfind("edited.urdf: ", 0), 0u) << msg;
  for (const auto& w : words)
    EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

const char* kBox =
    "<inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" "
    "iyz=\"0\" izz=\"1e-4\"/></inertial>";

TEST(OwnRobotRefusals, AFiveJointLegNamesItsJoints) {
  expectRefused(refusal(replaceOnce(atlasText(), "<joint name=\"r_knee\" type=\"revolute\">",
                                    "<joint name=\"r_knee\" type=\"fixed\">")),
                {"the leg from 'pelvis' to the foot 'r_foot' has 5 moving joints", "'r_hip_pitch'",
                 "'r_ankle_roll'", "two serial legs of six revolute joints"});
}

TEST(OwnRobotRefusals, ASevenJointLegWithAToe) {
  // A toe hinged to the left foot, as low as the sole: the foot is the toe, seven joints up.
  const std::string toe = std::string("  <link name=\"l_toe\">") + kBox +
                          "<collision><origin xyz=\"0.05 0 0\"/><geometry><box size=\"0.1 0.08 "
                          "0.001\"/></geometry></collision></link>\n"
                          "  <joint name=\"l_toe_pitch\" type=\"revolute\"><parent "
                          "link=\"l_foot\"/><child link=\"l_toe\"/>"
                          "<origin xyz=\"0.13 0 -0.062\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" "
                          "upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>";
  expectRefused(refusal(replaceOnce(atlasText(), "</robot>", toe)),
                {"the leg from 'pelvis' to the foot 'l_toe' has 7 moving joints", "'l_toe_pitch'",
                 "'l_hip_pitch'"});
}

TEST(OwnRobotRefusals, AThirdLegIsNotABiped) {
  const std::string tail = std::string("  <link name=\"tail\">") + kBox +
                           "<collision><origin xyz=\"0 0 -0.5\"/><geometry><sphere "
                           "radius=\"0.0725\"/></geometry></collision></link>\n"
                           "  <joint name=\"tail_joint\" type=\"revolute\"><parent "
                           "link=\"pelvis\"/><child link=\"tail\"/>"
                           "<origin xyz=\"-0.2 0 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" "
                           "upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>";
  expectRefused(refusal(replaceOnce(atlasText(), "</robot>", tail)),
                {"3 feet", "'tail'", "a third leg", "six revolute joints"});
}

TEST(OwnRobotRefusals, AMovingBranchOffALegIsAParallelLeg) {
  const std::string link =
      std::string("  <link name=\"l_knee_linkage\">") + kBox +
      "</link>\n"
      "  <joint name=\"l_linkage\" type=\"revolute\"><parent link=\"l_shin\"/><child "
      "link=\"l_knee_linkage\"/>"
      "<origin xyz=\"-0.03 0 -0.05\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" "
      "effort=\"1\" velocity=\"1\"/></joint>\n</robot>";
  expectRefused(refusal(replaceOnce(atlasText(), "</robot>", link)),
                {"joint 'l_linkage'", "a branch off the leg", "parallel"});
}

TEST(OwnRobotRefusals, BadLockedJoints) {
  BipedSettings s;
  s.locked_joints = {{"no_such_joint", 0.0}};
  expectRefused(refusal(atlasText(), s),
                {"model.locked_joints names 'no_such_joint'", "not a joint"});
  s.locked_joints = {{"r_knee", 0.1}};
  expectRefused(refusal(atlasText(), s), {"'r_knee', a leg joint"});
  s.locked_joints = {{"imu_joint", 0.1}};
  expectRefused(refusal(atlasText(), s), {"'imu_joint', a fixed joint"});
  s.locked_joints = {{"waist_yaw", 50.0}};
  expectRefused(refusal(atlasText(), s),
                {"model.locked_joints.waist_yaw: 50 is outside the joint's range"});
}

TEST(OwnRobotRefusals, AFootThatIsNotFlatIsReportedWithItsTilt) {
  const std::string t = replaceOnce(atlasText(),
                                    "<origin xyz=\"0.03 0 -0.0475\" rpy=\"0 0 0\"/>\n      "
                                    "<geometry><box size=\"0.2 0.08 0.03\"/>",
                                    "<origin xyz=\"0.03 0 -0.0475\" rpy=\"0 0.1 0\"/>\n      "
                                    "<geometry><box size=\"0.2 0.08 0.03\"/>");
  expectRefused(refusal(t),
                {"foot '", "is not flat at the zero posture", "tilted by 5.7", "model.feet."});
}

TEST(OwnRobotRefusals, AFootWithoutCollisionGeometryNeedsTheStudysSole) {
  std::string t = atlasText();
  const auto at = t.find("<link name=\"r_foot\">");
  const auto c0 = t.find("<collision>", at), c1 = t.find("</collision>", at) + 12;
  t.erase(c0, c1 - c0);
  expectRefused(refusal(t),
                {"the right foot 'r_foot' has no collision geometry", "model.feet.right"});
  // The study's sole makes it work.
  BipedSettings s;
  s.right_sole =
      SoleOverride{"r_foot", Eigen::Vector3d(0.13, 0, -0.0625), Eigen::Vector3d::Zero(), 0.2, 0.08};
  EXPECT_EQ(refusal(t, s), "");
  s.right_sole->link = "l_foot";
  expectRefused(refusal(t, s),
                {"model.feet.right.link: 'l_foot' is not rigidly on the right foot 'r_foot'"});
}

TEST(OwnRobotRefusals, APrismaticLegJoint) {
  expectRefused(refusal(replaceOnce(atlasText(), "<joint name=\"r_knee\" type=\"revolute\">",
                                    "<joint name=\"r_knee\" type=\"prismatic\">")),
                {"joint 'r_knee' on the leg to 'r_foot' is prismatic",
                 "two serial legs of six revolute joints"});
}

TEST(OwnRobotRefusals, AMimicOnALegJointIsACoupledLeg) {
  expectRefused(refusal(replaceOnce(atlasText(), "<joint name=\"r_knee\" type=\"revolute\">",
                                    "<joint name=\"r_knee\" type=\"revolute\"><mimic "
                                    "joint=\"r_hip_pitch\" multiplier=\"-2\"/>")),
                {"joint 'r_knee' on the leg to 'r_foot' mimics 'r_hip_pitch'",
                 "a coupled (parallel or closed-chain) leg"});
  // A joint off the legs that follows a leg joint (a knee linkage's rocker on the trunk).
  expectRefused(
      refusal(replaceOnce(atlasText(), "<joint name=\"head_yaw\" type=\"revolute\">",
                          "<joint name=\"head_yaw\" type=\"revolute\"><mimic joint=\"l_knee\"/>")),
      {"joint 'head_yaw' mimics the leg joint 'l_knee'", "a parallel or closed-chain leg"});
}

TEST(OwnRobotRefusals, FeetOnOneSideCannotBeToldApart) {
  // The right hip moved to the left side: both feet at y = 0.055 m in the trunk frame.
  const std::string t = replaceOnce(atlasText(), "<origin xyz=\"0 -0.055 -0.06\" rpy=\"0 0 0\"/>",
                                    "<origin xyz=\"0 0.055 -0.06\" rpy=\"0 0 0\"/>");
  expectRefused(refusal(t), {"cannot tell left from right", "'r_foot'", "'l_foot'",
                             "in the trunk 'pelvis' frame", "left is y > 0"});
}

TEST(OwnRobot, SidesComeFromTheGeometryAndDisagreeingNamesAreReported) {
  // Every r_ name swapped with its l_ twin: the leg at y < 0 is still the right one.
  std::string t = atlasText();
  for (auto [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"r_", "\"@_"}, {"\"l_", "\"r_"}, {"\"@_", "\"l_"}}) {
    for (auto at = t.find(from); at != std::string::npos; at = t.find(from, at + to.size()))
      t.replace(at, from.size(), to);
  }
  const Biped b = analyseBiped(Model::loadUrdfString(
      t, "swapped.urdf", fs::path(humanoid("atlas10")).parent_path().string()));
  EXPECT_EQ(b.report.legs[0].side, "right");
  EXPECT_EQ(b.report.legs[0].joints.front(),
            "l_hip_pitch");  // the names say left, the geometry right
  std::string all;
  for (const auto& w : b.report.warnings) all += w + "\n";
  EXPECT_NE(all.find("the leg to 'l_foot' is the right leg by the geometry (y < 0 in the trunk "
                     "frame), but its names say left"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("the leg to 'r_foot' is the left leg by the geometry (y > 0 in the trunk "
                     "frame), but its names say right"),
            std::string::npos)
      << all;
  // Unswapped: no such warning.
  for (const auto& w : analyse("atlas10").report.warnings)
    EXPECT_EQ(w.find("its names say"), std::string::npos) << w;
}

TEST(OwnRobot, PlaceholderAndMissingLimitsAreWarningsAndTheSolveWaitsForTheStudy) {
  std::string t = atlasText();
  // l_knee (the first knee in the file): an exporter's defaults.
  t = replaceOnce(t, "<limit lower=\"0\" upper=\"2.2\" velocity=\"10\" effort=\"40\"/>",
                  "<limit lower=\"0\" upper=\"2.2\" velocity=\"100\" effort=\"1000\"/>");
  t = replaceOnce(t, "<joint name=\"l_ankle_roll\" type=\"revolute\">",
                  "<joint name=\"l_ankle_roll\" type=\"continuous\">");
  const Biped b = analyseBiped(Model::loadUrdfString(
      t, "limits.urdf", fs::path(humanoid("atlas10")).parent_path().string()));
  std::map<std::string, std::string> by_key;
  for (const LimitIssue& i : b.report.limit_issues) by_key[i.joint + "." + i.field] = i.what;
  EXPECT_EQ(by_key.size(), 3u);
  EXPECT_EQ(by_key["l_knee.velocity_radps"], "velocity limit 100 rad/s looks like a placeholder");
  EXPECT_EQ(by_key["l_knee.effort_Nm"],
            "effort limit 1000 N m looks like a placeholder on a robot of 10 kg");
  EXPECT_EQ(by_key["l_ankle_roll.range"], "continuous (no range)");
  std::string all;
  for (const auto& w : b.report.warnings) all += w + "\n";
  EXPECT_NE(all.find("joint 'l_knee': velocity limit 100 rad/s looks like a placeholder"),
            std::string::npos)
      << all;

  // The study's values settle them one by one; the solve is refused until all are set.
  Study s;
  EXPECT_EQ(s.unsettledLimits(b.report.limit_issues).size(), 3u);
  const std::string msg = unsettledLimitsMessage(s.unsettledLimits(b.report.limit_issues));
  EXPECT_NE(msg.find("'l_knee' (velocity limit 100 rad/s looks like a placeholder: set "
                     "$.joints.l_knee.velocity_radps)"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("'l_ankle_roll' (continuous (no range): set $.joints.l_ankle_roll.lower_rad "
                     "and .upper_rad)"),
            std::string::npos)
      << msg;
  s.joints["l_knee"].velocity_radps = 10.0;
  s.joints["l_ankle_roll"].lower_rad = -0.5;  // half a range settles nothing
  EXPECT_EQ(s.unsettledLimits(b.report.limit_issues).size(), 2u);
  s.joints["l_knee"].effort_Nm = 40.0;
  s.joints["l_ankle_roll"].upper_rad = 0.5;
  EXPECT_TRUE(s.unsettledLimits(b.report.limit_issues).empty());

  // Through PreparedStudy: refused with the names, then accepted once the study sets them.
  const PackageCleanup pkg{privatePackage("atlas10", t)};
  Study study = loadStudyFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/atlas10.json");
  study.urdf_path = pkg.urdf.string();
  std::string refused;
  try {
    (void)PreparedStudy::prepare(study, ".");
  } catch (const std::invalid_argument& e) {
    refused = e.what();
  }
  // Prepared to be edited (the app's document), it loads, lists what a solve waits for, and
  // a sweep of it is refused all the same.
  {
    const auto edit = PreparedStudy::prepare(study, ".", PreparedStudy::Purpose::Edit);
    EXPECT_EQ(edit->unsettledLimits().size(), 3u);
    std::string warnings;
    for (const auto& w : edit->warnings()) warnings += w + "\n";
    EXPECT_NE(warnings.find("a solve is refused until they are set: "), std::string::npos)
        << warnings;
    SweepSettings sw;
    sw.speeds_mps = {0.2};
    EXPECT_THROW((void)runSpeedSweep(*edit, sw), std::invalid_argument);
    EXPECT_EQ(edit->withImposedSpeed(0.2)->unsettledLimits().size(), 3u);
  }
  study.joints["l_knee"].velocity_radps = 10.0;
  study.joints["l_knee"].effort_Nm = 40.0;
  study.joints["l_ankle_roll"].lower_rad = -0.5;
  study.joints["l_ankle_roll"].upper_rad = 0.5;
  std::string accepted;
  try {
    const auto p = PreparedStudy::prepare(study, ".");
    int knee = 0;
    while (p->chain().joints()[knee].name != "l_knee") ++knee;
    EXPECT_EQ(p->limits().velocity_radps[knee], 10.0);
  } catch (const std::exception& e) {
    accepted = e.what();
  }
  EXPECT_NE(refused.find("the URDF leaves 3 of them out or as a placeholder"), std::string::npos)
      << refused;
  EXPECT_NE(refused.find("set $.joints.l_knee.effort_Nm"), std::string::npos) << refused;
  EXPECT_EQ(accepted, "");
  // The bundled robots have real limits: nothing to settle.
  for (const char* name : {"atlas10", "valkyrie35", "cad10"})
    EXPECT_TRUE(analyse(name).report.limit_issues.empty()) << name;
}

// --- The result file records what the gait used --------------------------------------------

TEST(OwnRobot, TheResultFileRecordsTheLockedJointsSolesSymmetryAndJointClasses) {
  Study s = loadStudyFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/cad10.json");
  // Elbows bent alike (pitch axes: a mirror-symmetric posture; a yawed waist would not be).
  s.biped.locked_joints = {{"l_elbow", -0.3}, {"r_elbow", -0.3}};
  s.stance_sole = "l_sole";
  s.solver.max_evaluations = 2;  // any evaluated point: the model keys do not depend on it
  const auto p = PreparedStudy::prepare(s, std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies");
  const SolveResult r = solveGait(p->chain(), p->problem(), p->startingPoint(), p->study().solver);
  const nlohmann::json j = nlohmann::json::parse(resultToJson(*p, r));
  const nlohmann::json& m = j["model"];
  EXPECT_DOUBLE_EQ(m["locked_joints"]["l_elbow"].get<double>(), -0.3);
  EXPECT_DOUBLE_EQ(m["locked_joints"]["waist_yaw"].get<double>(), 0.0);
  EXPECT_EQ(m["locked_joints"].size(),
            p->biped().locked.size());  // every locked joint; the free base is dropped
  EXPECT_FALSE(m["locked_joints"].contains("floating_base"));
  EXPECT_EQ(m["feet"]["stance"]["frame"], "l_sole");
  EXPECT_EQ(m["feet"]["swing"]["frame"], "r_sole");
  const SoleInfo& left = p->biped().soles[1];
  EXPECT_EQ(m["feet"]["stance"]["link"], left.frame_link);
  for (int i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(m["feet"]["stance"]["xyz"][i].get<double>(), left.X_link_sole.p_AB[i]);
  // rpy rebuilds the rotation (URDF convention R = Rz Ry Rx).
  const auto rpy = m["feet"]["stance"]["rpy"];
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy[2].get<double>(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy[1].get<double>(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy[0].get<double>(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((R - left.X_link_sole.R_AB).norm(), 1e-12);
  EXPECT_EQ(m["feet"]["stance"]["length_m"].get<double>(),
            s.problem.contact.sole_length_m);  // what the constraints used
  EXPECT_EQ(m["feet"]["stance"]["width_m"].get<double>(), s.problem.contact.sole_width_m);
  EXPECT_DOUBLE_EQ(m["feet"]["stance"]["derived_length_m"].get<double>(),
                   left.length_m);  // the mesh footprint
  EXPECT_TRUE(m["symmetrised"].get<bool>());
  EXPECT_GT(m["largest_asymmetry"]["mass_relative"].get<double>(), 1e-3);
  EXPECT_FALSE(m["largest_asymmetry"]["items"].empty());
  ASSERT_EQ(m["joint_classes"].size(), 12u);
  ASSERT_EQ(m["joints"].size(), 12u);
  EXPECT_EQ(m["joints"][0], "l_ankle_roll");  // chain order, stance ankle first
  EXPECT_EQ(m["joint_classes"][0], "roll");
  for (int k = 0; k < 12; ++k) {
    const std::string c = m["joint_classes"][k];
    EXPECT_TRUE(c == "yaw" || c == "roll" || c == "pitch" || c == "oblique") << c;
  }
}

TEST(OwnRobotRefusals, FeetOnAMeshThatCannotBeReadSayWhyAndWhatToDo) {
  // Both feet on one garbage STL: each foot's refusal says why (the second foot to use the
  // mesh too), and asks for another mesh or the study's sole, not for a package path.
  std::string t = slurp(humanoid("cad10"));
  for (const char* foot : {"l_foot_collision.stl", "r_foot_collision.stl"}) {
    t = replaceOnce(t, std::string("package://cad10_description/meshes/") + foot, "garbage.stl");
  }
  const PackageCleanup pkg{privatePackage("cad10", t)};
  {
    std::ofstream(pkg.urdf.parent_path() / "garbage.stl") << "solid nothing\nthis is not an STL\n";
  }
  std::string msg;
  try {
    (void)analyseBiped(Model::loadUrdfFile(pkg.urdf.string()));
  } catch (const std::invalid_argument& e) {
    msg = e.what();
  }
  EXPECT_NE(
      msg.find("foot 'r_foot' is modelled by a collision mesh, 'garbage.stl' could not be read ("),
      std::string::npos)
      << msg;
  EXPECT_NE(msg.find("mend or replace the mesh (STL, OBJ or Collada), or give the sole in the "
                     "study (model.feet.right"),
            std::string::npos)
      << msg;
  EXPECT_EQ(msg.find("package"), std::string::npos) << msg;
}

}  // namespace
}  // namespace gs::test
