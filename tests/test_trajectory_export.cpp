// The robot-ready export (run/trajectory_export.hpp, issue #15 item 6) against what it must
// equal: the half step's own samples (the splines at any time), the chain's forward
// kinematics at the end of a step (continuity of positions and of the root link's pose in W
// across the leg exchange), the impact map (the velocity jump at a footfall), finite
// differences of its own positions (velocities), and one period later the same posture
// carried one stride forward. Locked joints at their lock values; bad options in words.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

#include <Eigen/Geometry>

#include "dynamics/dynamics.hpp"
#include "model/biped.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/trajectory_export.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

/// A gait to export: the study's starting point evaluated (no solve: every identity below
/// holds for any parameter vector).
struct Evaluated {
  std::unique_ptr<PreparedStudy> prepared;
  SolveResult result;
};

Evaluated evaluated(const std::string& study_path,
                    const std::function<void(Study&)>& edit = nullptr) {
  Study s = loadStudyFile(study_path);
  if (edit) edit(s);
  Evaluated e;
  e.prepared = PreparedStudy::prepare(s, std::filesystem::path(study_path).parent_path().string());
  e.result.P = e.prepared->startingPoint();
  ChainData data;
  e.result.evaluation = e.prepared->problem().evaluate(e.result.P, data);
  e.result.status = SolveStatus::Converged;
  return e;
}

std::string studyPath(const char* name) {
  return std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/" + name;
}

/// Column of URDF joint `name` in the export.
int column(const ExportedTrajectory& x, const std::string& name) {
  for (std::size_t c = 0; c < x.joint_names.size(); ++c) {
    if (x.joint_names[c] == name) return static_cast<int>(c);
  }
  ADD_FAILURE() << "no column for " << name;
  return 0;
}

/// The export's leg joint values of sample k as a vector in chain A's order.
Vector12d legRow(const ExportedTrajectory& x, const StanceChain& chain, const Eigen::MatrixXd& m,
                 int k) {
  Vector12d u;
  for (int i = 0; i < kChainJoints; ++i) u[i] = m(k, column(x, chain.joints()[i].name));
  return u;
}

double poseDistance(const Pose& a, const Pose& b) {
  return (a.p_AB - b.p_AB).norm() + (a.R_AB - b.R_AB).norm();
}

TEST(TrajectoryExport, TheSplinesAtAnyTimeAreTheHalfStepsSamples) {
  const Evaluated e = evaluated(paperStudyPath());
  const GaitParametrization& param = e.prepared->problem().parametrization();
  const HalfStep& h = e.result.evaluation.step;
  for (std::size_t k = 0; k < h.t_s.size(); ++k) {
    const JointState s = param.stateAt(h, h.t_s[k]);
    EXPECT_LT((s.q_rad - h.q_rad[k]).norm(), 1e-12) << k;
    EXPECT_LT((s.qd_radps - h.qd_radps[k]).norm(), 1e-10) << k;
    EXPECT_LT((s.qdd_radps2 - h.qdd_radps2[k]).norm(), 1e-8) << k;
  }
  // The ends are the boundary values exactly, and t is clamped.
  EXPECT_EQ(param.stateAt(h, 0.0).qd_radps, h.qd0);
  EXPECT_EQ(param.stateAt(h, 0.58).qd_radps, h.qdT);
  EXPECT_EQ(param.stateAt(h, 7.0).q_rad, h.qT);
  EXPECT_EQ(param.stateAt(h, -1.0).q_rad, h.q0);
}

TEST(TrajectoryExport, StepsFollowTheLegExchangeInTheWorldFrame) {
  const Evaluated e = evaluated(paperStudyPath());
  const PreparedStudy& p = *e.prepared;
  const HalfStep& h = e.result.evaluation.step;
  const StanceChain& chain = p.chain();
  // 100 Hz and T_s = 0.58 s: 58 samples a step, sample 58 m at t = m T_s exactly.
  const ExportedTrajectory x = exportTrajectory(p, e.result, {100.0, 4, false});
  ASSERT_EQ(x.t_s.size(), 4u * 58u + 1u);
  EXPECT_EQ(x.leg_joints, 12);
  EXPECT_EQ(x.joint_names.size(), 12u);  // SPEJBL locks nothing
  EXPECT_NEAR(x.t_s.back(), 4 * 0.58, 1e-12);
  EXPECT_EQ(x.step[57], 0);
  EXPECT_EQ(x.step[58], 1);  // t = T_s: the next step's first sample, after the impact
  EXPECT_EQ(x.step.back(), 3);
  const Matrix12d& E = p.problem().parametrization().legExchange().E();
  ASSERT_LT((E * E - Matrix12d::Identity()).norm(), 1e-12);

  // Step 0 is the half step itself, in the URDF's names.
  const GaitParametrization& param = p.problem().parametrization();
  for (int k : {0, 13, 57}) {
    EXPECT_LT((legRow(x, chain, x.position, k) - param.stateAt(h, x.t_s[k]).q_rad).norm(), 1e-11)
        << k;
  }
  // Positions are continuous at a footfall: step 1 starts where step 0 ends (q(T_s) = E q(0)).
  EXPECT_LT((legRow(x, chain, x.position, 58) - h.qT).norm(), 1e-12);
  // The velocity jumps by the impact map: E qd(0) of step 1 is V+ (E² = I).
  EXPECT_LT((legRow(x, chain, x.velocity, 58) - Vector12d(h.impact.V_plus.tail<12>())).norm(),
            1e-9);

  // The root link's pose in W is continuous across the leg exchange: at t = T_s, through
  // chain A in S (W = S of step 0), it is where step 1's first sample put it through chain B.
  ChainData data;
  forwardKinematics(chain, data, h.qT);
  const Pose X_W_base_end0 = framePose_S(chain, data, p.model().rootLink());
  EXPECT_LT(poseDistance(x.X_W_base[58], X_W_base_end0), 1e-9);
  EXPECT_LT((x.p_W_com_m[58] - centerOfMass_S(chain, data)).norm(), 1e-9);
  // One period (two steps) later: the same joint values, the robot one stride forward.
  EXPECT_LT((legRow(x, chain, x.position, 116) - legRow(x, chain, x.position, 0)).norm(), 1e-11);
  const double stride_m = x.X_W_base[116].p_AB.x() - x.X_W_base[0].p_AB.x();
  EXPECT_NEAR(stride_m, 2.0 * h.half_step_length_m, 1e-9);
  EXPECT_GT(x.X_W_base[58 + 29].p_AB.x(), x.X_W_base[29].p_AB.x());
  EXPECT_NEAR(x.X_W_base[116 + 29].p_AB.z(), x.X_W_base[29].p_AB.z(), 1e-9);
  // The last sample ends an odd step before its impact: E qd(T_s).
  const ExportedTrajectory two = exportTrajectory(p, e.result, {100.0, 2, false});
  EXPECT_LT((legRow(two, chain, two.velocity, 116) - Vector12d(E * h.qdT)).norm(), 1e-12);
}

// Step 1 is step 0's mirror image, checked without E: in the frame of the sole it stands on
// (where step 0's swing sole landed), the base pose is step 0's reflected in the sagittal
// plane (p → M p, R → M R M, M = diag(1, −1, 1)), and each left joint takes the value its
// right partner had, its sign flipped for the joints whose mirrored axis is reversed (roll and
// yaw on SPEJBL, whose left and right axes are written alike).
TEST(TrajectoryExport, TheSecondStepIsTheFirstsMirrorImage) {
  const Evaluated e = evaluated(paperStudyPath());
  const PreparedStudy& p = *e.prepared;
  const HalfStep& h = e.result.evaluation.step;
  const ExportedTrajectory x = exportTrajectory(p, e.result, {100.0, 2, false});
  ChainData data;
  forwardKinematics(p.chain(), data, h.qT);
  const Pose X_W_S1 = data.X_S_body[kChainBodies];  // step 0's swing sole at T_s
  const Eigen::Matrix3d M = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  for (int k : {0, 10, 29, 45, 57}) {
    const Pose in_S1 = X_W_S1.inverse() * x.X_W_base[k + 58];
    EXPECT_LT((in_S1.p_AB - M * x.X_W_base[k].p_AB).norm(), 1e-9) << k;
    EXPECT_LT((in_S1.R_AB - M * x.X_W_base[k].R_AB * M).norm(), 1e-9) << k;
    const Eigen::Vector3d com_in_S1 = X_W_S1.inverse() * x.p_W_com_m[k + 58];
    EXPECT_LT((com_in_S1 - M * x.p_W_com_m[k]).norm(), 1e-9) << k;
  }
  const std::pair<const char*, double> partners[] = {{"hip_yaw", -1.0},    {"hip_roll", -1.0},
                                                     {"hip_pitch", 1.0},   {"knee", 1.0},
                                                     {"ankle_pitch", 1.0}, {"ankle_roll", -1.0}};
  for (const auto& [joint, sign] : partners) {
    const int r = column(x, std::string("r_") + joint), l = column(x, std::string("l_") + joint);
    for (int k : {3, 29, 50}) {
      EXPECT_NEAR(x.position(k + 58, l), sign * x.position(k, r), 1e-12) << joint << " " << k;
      EXPECT_NEAR(x.position(k + 58, r), sign * x.position(k, l), 1e-12) << joint << " " << k;
    }
  }
  // The legs' columns: the right leg trunk → foot, then the left.
  EXPECT_EQ(x.joint_names[0], "r_hip_yaw");
  EXPECT_EQ(x.joint_names[5], "r_ankle_roll");
  EXPECT_EQ(x.joint_names[6], "l_hip_yaw");
  EXPECT_EQ(x.base_link, p.biped().trunk);
}

TEST(TrajectoryExport, VelocitiesAreTheDerivativesOfThePositions) {
  const Evaluated e = evaluated(paperStudyPath());
  const double rate = 20000.0;
  const ExportedTrajectory x = exportTrajectory(*e.prepared, e.result, {rate, 2, false});
  const auto n = static_cast<int>(x.t_s.size());
  double worst = 0.0;
  for (int k = 1; k + 1 < n; ++k) {
    if (x.step[k - 1] != x.step[k + 1]) continue;  // a footfall between: q̇ jumps there
    const Eigen::VectorXd fd = (x.position.row(k + 1) - x.position.row(k - 1)) * (rate / 2.0);
    worst = std::max(worst, (fd.transpose() - x.velocity.row(k)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-3);  // central differences of a cubic: O(h² q‴) with h = 50 µs
}

TEST(TrajectoryExport, DegreesAndTheCsvColumns) {
  const Evaluated e = evaluated(paperStudyPath());
  const ExportedTrajectory rad = exportTrajectory(*e.prepared, e.result, {500.0, 1, false});
  const ExportedTrajectory deg = exportTrajectory(*e.prepared, e.result, {500.0, 1, true});
  EXPECT_LT((deg.position - rad.position * (180.0 / M_PI)).norm(), 1e-9);
  EXPECT_LT((deg.velocity - rad.velocity * (180.0 / M_PI)).norm(), 1e-9);
  ASSERT_EQ(rad.t_s.size(), 291u);  // 0.58 s at 500 Hz: 0 … 0.58 s, 290 intervals
  const std::string csv = trajectoryCsv(deg);
  std::istringstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header.rfind("t_s,step,stance_sole,q_r_hip_yaw_deg,", 0), 0u) << header;
  EXPECT_NE(header.find(",qd_l_ankle_roll_degps,base_x_m,base_y_m,base_z_m,base_qw,base_qx,base_qy,"
                        "base_qz,com_x_m,com_y_m,com_z_m"),
            std::string::npos)
      << header;
  EXPECT_EQ(first.rfind("0,0,r_sole,", 0), 0u) << first;
  // The pose columns read back: position, then the quaternion w, x, y, z with w ≥ 0.
  std::vector<double> f;
  std::istringstream fields(first);
  for (std::string v; std::getline(fields, v, ',');)
    f.push_back(v.empty() ? NAN : std::atof(v.c_str()));
  ASSERT_EQ(f.size(), 3u + 24u + 10u);
  const Pose& X0 = deg.X_W_base.front();
  EXPECT_NEAR(f[27], X0.p_AB.x(), 1e-11);
  EXPECT_NEAR(f[29], X0.p_AB.z(), 1e-11);
  const Eigen::Quaterniond q(f[30], f[31], f[32], f[33]);
  EXPECT_GE(q.w(), 0.0);
  EXPECT_NEAR(q.norm(), 1.0, 1e-10);
  EXPECT_LT((q.toRotationMatrix() - X0.R_AB).norm(), 1e-10);
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows + 1, deg.t_s.size());
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 3 + 24 + 10 - 1);
}

TEST(TrajectoryExport, LockedJointsHoldTheirLockValues) {
  const Evaluated e = evaluated(studyPath("valkyrie35.json"),
                                [](Study& s) { s.biped.locked_joints["neckPitch"] = 0.2; });
  const ExportedTrajectory x = exportTrajectory(*e.prepared, e.result, {100.0, 2, true});
  EXPECT_EQ(x.leg_joints, 12);
  ASSERT_GT(x.joint_names.size(), 12u);
  const int neck = column(x, "neckPitch");
  EXPECT_GE(neck, 12);
  for (std::size_t k = 0; k < x.t_s.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    EXPECT_NEAR(x.position(r, neck), 0.2 * 180.0 / M_PI, 1e-12);
    EXPECT_EQ(x.velocity(r, neck), 0.0);
  }
  // The robot walks forward in W along x.
  EXPECT_GT(x.X_W_base.back().p_AB.x(), x.X_W_base.front().p_AB.x());
}

TEST(TrajectoryExport, AFreeBaseIsThePoseColumnsNotAJoint) {
  const Evaluated e = evaluated(studyPath("atlas10.json"));
  const ExportedTrajectory x = exportTrajectory(*e.prepared, e.result, {50.0, 1, false});
  // atlas10's URDF floats its pelvis from a 'world' link by the joint 'floating_base'.
  EXPECT_NE(e.prepared->biped().free_base.find("floating_base"), std::string::npos);
  for (const std::string& n : x.joint_names) EXPECT_NE(n, "floating_base");
  EXPECT_NE(x.base_link, "world");
  EXPECT_EQ(x.base_link, e.prepared->biped().trunk);
}

TEST(TrajectoryExport, BadOptionsAreRefusedInWords) {
  const Evaluated e = evaluated(paperStudyPath());
  auto message = [&](TrajectoryExportOptions o) {
    try {
      exportTrajectory(*e.prepared, e.result, o);
    } catch (const std::invalid_argument& err) {
      return std::string(err.what());
    }
    return std::string("accepted");
  };
  for (double rate : {0.0, -100.0, std::nan(""), HUGE_VAL, 2e5}) {
    EXPECT_NE(message({rate, 2, false}).find("the export rate must be"), std::string::npos) << rate;
  }
  for (int steps : {0, -1, 1001}) {
    EXPECT_NE(message({500.0, steps, false}).find("1 to 1000 steps"), std::string::npos) << steps;
  }
  EXPECT_NE(message({1e5, 1000, false}).find("lower the rate or the steps"), std::string::npos);
  SolveResult nothing;
  nothing.status = SolveStatus::Failed;
  EXPECT_THROW(exportTrajectory(*e.prepared, nothing, {}), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
