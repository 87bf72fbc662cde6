// The half step built from its parameters is cyclic: q(T_s) = E q(0) and qd(0) = E qd+, the
// samples include both ends, and the splines pass through the intermediate configurations.

#include <gtest/gtest.h>

#include "gait/gait_trajectory.hpp"
#include "gait_test_fixture.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using GaitTrajectory = GaitTestFixture;

TEST_F(GaitTrajectory, HalfStepIsCyclic) {
  for (int n : {2, 3, 5}) {
    const GaitParametrization g(model_, chain_, {0.58, n, 50});
    EXPECT_EQ(g.parameterCount(), 12 * (n - 1) + 19);
    const Eigen::VectorXd P = plausibleParameters(g);
    const HalfStep h = g.evaluate(P, d_);
    ASSERT_EQ(h.t_s.size(), 50u);
    EXPECT_EQ(h.t_s.front(), 0.0);
    EXPECT_EQ(h.t_s.back(), 0.58);
    const Matrix12d& E = g.legExchange().E();
    EXPECT_LT((h.q_rad.back() - E * h.q_rad.front()).cwiseAbs().maxCoeff(), 1e-9);  // eq. 23
    EXPECT_LT((h.qd_radps.front() - E * h.impact.V_plus.tail<12>()).cwiseAbs().maxCoeff(),
              1e-9);  // eq. 24
    EXPECT_LT((h.qd_radps.back() - P.segment<12>(12 * (n - 1))).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((h.impact.V_minus.tail<12>() - h.qd_radps.back()).cwiseAbs().maxCoeff(), 1e-12);
    // Both feet flat on the ground at t = 0 and t = T_s; the rear foot 0.10 m behind.
    forwardKinematics(chain_, d_, h.q_rad.front());
    EXPECT_NEAR(d_.X_S_body[kSwingSoleFrame].p_AB.x(), -0.10, 1e-12);
    EXPECT_NEAR(d_.X_S_body[kSwingSoleFrame].p_AB.z(), 0.0, 1e-12);
    forwardKinematics(chain_, d_, h.q_rad.back());
    EXPECT_NEAR(d_.X_S_body[kSwingSoleFrame].p_AB.z(), 0.0, 1e-12);
    EXPECT_NEAR(h.half_step_length_m, 0.10, 1e-12);
  }
}

TEST_F(GaitTrajectory, SplinesPassThroughTheIntermediateConfigurations) {
  const GaitParametrization g(model_, chain_,
                              {0.6, 3, 7});  // samples at k T/6 hit the knots T/3, 2T/3
  const Eigen::VectorXd P = plausibleParameters(g);
  const HalfStep h = g.evaluate(P, d_);
  EXPECT_LT((h.q_rad[2] - P.segment<12>(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((h.q_rad[4] - P.segment<12>(12)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(GaitTrajectory, BadInputIsRefused) {
  EXPECT_THROW(GaitParametrization(model_, chain_, {0.0, 3, 50}), std::invalid_argument);
  EXPECT_THROW(GaitParametrization(model_, chain_, {-1.0, 3, 50}), std::invalid_argument);
  EXPECT_THROW(GaitParametrization(model_, chain_, {0.58, 0, 50}), std::invalid_argument);
  EXPECT_THROW(GaitParametrization(model_, chain_, {0.58, 3, 1}), std::invalid_argument);
  const GaitParametrization g(model_, chain_, {0.58, 3, 50});
  EXPECT_THROW(g.evaluate(Eigen::VectorXd::Zero(42), d_), std::invalid_argument);
  Eigen::VectorXd P = plausibleParameters(g);
  P[5] = std::nan("");
  EXPECT_THROW(g.evaluate(P, d_), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
