// The impact model: the landing sole stops dead, the impulse is what changes the robot's
// linear and angular momentum (computed here from link COM velocities, not from D), and an
// inelastic impact never adds kinetic energy.

#include <gtest/gtest.h>

#include "dynamics/impact.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

struct Momentum {
  Eigen::Vector3d linear;   // N s
  Eigen::Vector3d angular;  // about a given point, N m s
};

/// Σ m v_com and Σ (c − o) × m v_com + R I Rᵀ ω over the bodies, from forward kinematics
/// and the joint axes, for a free stance foot with twist (v_S, ω_S) and joint rates qd.
Momentum momentum(const StanceChain& c, ChainData& d, const Vector12d& q, const Vector18d& V,
                  const Eigen::Vector3d& o) {
  forwardKinematics(c, d, q);
  Momentum m{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d w = V.segment<3>(3);  // angular velocity of body k, in S
  for (int k = 0; k < kChainBodies; ++k) {
    if (k > 0) w += d.X_S_body[k].R_AB * c.joints()[k - 1].axis * V[5 + k];
    const ChainBody& b = c.bodies()[k];
    const Eigen::Vector3d com = d.X_S_body[k] * b.p_B_com_m;
    Eigen::Vector3d v = V.head<3>() + V.segment<3>(3).cross(com);
    for (int j = 1; j <= k; ++j) {
      const Eigen::Vector3d a = d.X_S_body[j].R_AB * c.joints()[j - 1].axis;
      v += V[5 + j] * a.cross(com - d.X_S_body[j].p_AB);
    }
    const Eigen::Matrix3d& R = d.X_S_body[k].R_AB;
    m.linear += b.mass_kg * v;
    m.angular += (com - o).cross(b.mass_kg * v) + R * b.I_com_B_kgm2 * R.transpose() * w;
  }
  return m;
}

TEST(Impact, LandingSoleStopsAndImpulseIsTheMomentumChange) {
  const Model model = Model::loadUrdfFile(spejblUrdf());
  for (const char* sole : {"r_sole", "l_sole"}) {
    const StanceChain chain = StanceChain::build(model, sole);
    ChainData d;
    std::mt19937_64 rng(41);
    for (int s = 0; s < 200; ++s) {
      const RandomState st = randomState(chain, rng);
      const ImpactResult r = impact(chain, d, st.q, st.qd);
      forwardKinematics(chain, d, st.q);
      const Eigen::Vector3d p_landing = d.X_S_body[kSwingSoleFrame].p_AB;
      const auto J = swingSoleJacobianFloating_S(chain, d);
      EXPECT_LT((J * r.V_plus).cwiseAbs().maxCoeff(), 1e-10) << "landing sole still moves";
      EXPECT_EQ(r.V_minus.head<6>(), Vector6d::Zero());
      EXPECT_EQ(r.V_minus.tail<12>(), st.qd);
      const Momentum before = momentum(chain, d, st.q, r.V_minus, p_landing);
      const Momentum after = momentum(chain, d, st.q, r.V_plus, p_landing);
      EXPECT_LT((after.linear - before.linear - r.impulse_S.head<3>()).norm(), 1e-9);
      EXPECT_LT((after.angular - before.angular - r.impulse_S.tail<3>()).norm(), 1e-9);
      // Inelastic: kinetic energy ½ Vᵀ D V does not grow.
      Matrix18d D;
      inertiaMatrix(chain, d, st.q, D);
      EXPECT_LE(r.V_plus.dot(D * r.V_plus), r.V_minus.dot(D * r.V_minus) * (1 + 1e-12));
    }
  }
}

TEST(Impact, ASoleThatArrivesAtRestFeelsNoImpulse) {
  const Model model = Model::loadUrdfFile(spejblUrdf());
  const StanceChain chain = StanceChain::build(model);
  ChainData d;
  std::mt19937_64 rng(42);
  const RandomState st = randomState(chain, rng);
  // Joint rates that move only the pelvis-side chain while the swing sole stays still are
  // hard to build by hand; zero rates are the simplest such case.
  const ImpactResult r = impact(chain, d, st.q, Vector12d::Zero());
  EXPECT_LT(r.impulse_S.norm(), 1e-15);
  EXPECT_LT(r.V_plus.norm(), 1e-15);
  Vector12d bad = Vector12d::Zero();
  bad[0] = std::nan("");
  EXPECT_THROW(impact(chain, d, st.q, bad), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
