// Double-support inverse kinematics: the solution puts the pelvis and the rear sole where
// asked to 1e-12, its sensitivities match finite differences, and an out-of-reach pose is
// reported, not clamped.

#include <gtest/gtest.h>

#include "gait/double_support.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

DoubleSupportPose typical() {
  DoubleSupportPose p;
  p.swing_sole_x_m = -0.12;
  p.swing_sole_y_m = 0.13;
  p.swing_sole_yaw_rad = 0.05;
  p.pelvis_x_m = -0.15;
  p.pelvis_y_m = 0.06;
  p.pelvis_z_m = 0.25;
  p.pelvis_pitch_rad = 0.03;
  return p;
}

class DoubleSupport : public ::testing::Test {
 protected:
  Model model_ = Model::loadUrdfFile(spejblUrdf());
  StanceChain chain_ = StanceChain::build(model_);
  ChainData d_;
};

TEST_F(DoubleSupport, ReachesThePoseTo1e12) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 50; ++s) {
    DoubleSupportPose p = typical();
    p.swing_sole_x_m += 0.03 * u(rng);
    p.swing_sole_y_m += 0.01 * u(rng);
    p.swing_sole_yaw_rad += 0.05 * u(rng);
    p.pelvis_x_m += 0.01 * u(rng);
    p.pelvis_y_m += 0.02 * u(rng);
    p.pelvis_z_m += 0.01 * u(rng);
    p.pelvis_pitch_rad += 0.05 * u(rng);
    const DoubleSupportSolution sol = solveDoubleSupport(chain_, d_, p);
    EXPECT_LT(sol.residual, 1e-12);
    forwardKinematics(chain_, d_, sol.q);
    const Pose pelvis = pelvisPose_S(chain_, d_);
    EXPECT_LT((pelvis.p_AB - Eigen::Vector3d(p.pelvis_x_m, p.pelvis_y_m, p.pelvis_z_m)).norm(),
              1e-12);
    const Pose sole = d_.X_S_body[kSwingSoleFrame];
    EXPECT_NEAR(sole.p_AB.z(), 0.0, 1e-12);
    EXPECT_NEAR(sole.R_AB(2, 2), 1.0, 1e-12);  // flat
    EXPECT_NEAR(std::atan2(sole.R_AB(1, 0), sole.R_AB(0, 0)), p.swing_sole_yaw_rad, 1e-12);
    EXPECT_GT(sol.q[2], 0.0) << "knee bent forward, as the range asks";
  }
}

TEST_F(DoubleSupport, SensitivitiesMatchCentralDifferences) {
  const DoubleSupportPose p0 = typical();
  const DoubleSupportSolution s0 = solveDoubleSupport(chain_, d_, p0);
  const double h = 1e-6;
  for (int j = 0; j < 7; ++j) {
    auto shifted = [&](double delta) {
      DoubleSupportPose p = p0;
      double* f[7] = {&p.swing_sole_x_m, &p.swing_sole_y_m, &p.swing_sole_yaw_rad, &p.pelvis_x_m,
                      &p.pelvis_y_m,     &p.pelvis_z_m,     &p.pelvis_pitch_rad};
      *f[j] += delta;
      return solveDoubleSupport(chain_, d_, p, &s0.q).q;
    };
    const Vector12d fd = (shifted(h) - shifted(-h)) / (2 * h);
    EXPECT_LT((fd - s0.dq_dp.col(j)).cwiseAbs().maxCoeff(), 1e-6) << "parameter " << j;
  }
}

TEST_F(DoubleSupport, UnreachablePoseIsReportedNotClamped) {
  DoubleSupportPose p = typical();
  p.pelvis_z_m = 0.40;  // the legs are 0.282 m from sole to hip
  try {
    (void)solveDoubleSupport(chain_, d_, p);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable by the stance leg"), std::string::npos)
        << e.what();
  }
  p = typical();
  p.swing_sole_x_m = -0.6;
  try {
    (void)solveDoubleSupport(chain_, d_, p);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable by the swing leg"), std::string::npos)
        << e.what();
  }
  p.pelvis_z_m = std::nan("");
  EXPECT_THROW(solveDoubleSupport(chain_, d_, p), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
