// The leg exchange E: built from the model's geometry, it maps a configuration rooted at one
// sole to its mirror image rooted at the other, so the poses (and dynamics) mirror exactly.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "dynamics/dynamics.hpp"
#include "gait/leg_exchange.hpp"
#include "model/model.hpp"
#include "model/symmetry.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

TEST(LegExchange, SpejblSignsFollowTheAxes) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain c = StanceChain::build(m);
  const LegExchange e = LegExchange::build(m, c);
  // Chain order: ankle_roll, ankle_pitch, knee, hip_pitch, hip_roll, hip_yaw, then mirrored.
  const double expected[12] = {-1, 1, 1, 1, -1, -1, -1, -1, 1, 1, 1, -1};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(e.signs()[i], expected[i]) << c.joints()[i].name;
  EXPECT_EQ(e.E() * e.E(), Matrix12d::Identity());  // exchanging twice changes nothing
}

// mirrorSigns (the editor's Mirror, which must not throw on a robot LegExchange refuses)
// reads the same σ as the leg exchange, on both stance soles.
TEST(LegExchange, MirrorSignsAreTheExchangesSigns) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  for (const char* sole : {"r_sole", "l_sole"}) {
    const StanceChain c = StanceChain::build(m, sole);
    EXPECT_EQ(mirrorSigns(m, c), LegExchange::build(m, c).signs()) << sole;
  }
  const Vector12d s = mirrorSigns(m, StanceChain::build(m));
  EXPECT_EQ(s, (Vector12d() << -1, 1, 1, 1, -1, -1, -1, -1, 1, 1, 1, -1).finished());
}

TEST(LegExchange, MirroredStateGivesMirroredDynamics) {
  // Rooted at r_sole with (q, qd, qdd), and at l_sole with the URDF joint values of the
  // mirror image: torques map through E and the ground wrench mirrors (y force, x and z
  // moments flip).
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain r = StanceChain::build(m, "r_sole"), l = StanceChain::build(m, "l_sole");
  const LegExchange e = LegExchange::build(m, r);
  ChainData dr, dl;
  std::mt19937_64 rng(51);
  for (int s = 0; s < 100; ++s) {
    const RandomState st = randomState(r, rng);
    // Mirror in r-chain order: E maps to URDF values of the exchanged legs, still listed in
    // r-chain order; the l chain lists the same joints reversed.
    const Vector12d qm = e.apply(st.q), qdm = e.apply(st.qd), qddm = e.apply(st.qdd);
    const Vector12d ql = qm.reverse(), qdl = qdm.reverse(), qddl = qddm.reverse();
    inverseDynamics(r, dr, st.q, st.qd, st.qdd);
    inverseDynamics(l, dl, ql, qdl, qddl);
    EXPECT_LT((e.apply(dr.torque_Nm).reverse() - dl.torque_Nm).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector3d f = dr.ground.force_S_N, mo = dr.ground.moment_S_Nm;
    EXPECT_LT((dl.ground.force_S_N - Eigen::Vector3d(f.x(), -f.y(), f.z())).norm(), 1e-12);
    EXPECT_LT((dl.ground.moment_S_Nm - Eigen::Vector3d(-mo.x(), mo.y(), -mo.z())).norm(), 1e-12);
  }
}

TEST(LegExchange, AsymmetricModelIsRefusedByName) {
  std::ifstream in(spejblUrdf());
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find("<joint name=\"l_knee\"");
  text.replace(text.find("xyz=\"0 0 -0.12\"", at), 15, "xyz=\"0 0 -0.13\"");
  const Model m = Model::loadUrdfString(text, "lopsided.urdf", ".");
  const StanceChain c = StanceChain::build(m);
  try {
    (void)LegExchange::build(m, c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("lopsided.urdf: not left-right symmetric"), std::string::npos) << msg;
    EXPECT_NE(msg.find("l_"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace gs::test
