// The engine against KDL on the same URDF: kinematics, inverse dynamics with the ground
// wrench, the 18x18 inertia matrix and the swing-sole Jacobian, over random states.

#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/treefksolverpos_recursive.hpp>

#include <cstdio>
#include <map>
#include <tuple>

#include "dynamics/dynamics.hpp"
#include "kdl_oracle.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

constexpr int kStates = 1000;

Pose fromKdl(const KDL::Frame& f) {
  Pose X;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.R_AB(r, c) = f.M(r, c);
    X.p_AB[r] = f.p[r];
  }
  return X;
}

/// |a − b| folded into `worst` so that a NaN on either side makes `worst` NaN (std::max
/// would drop it), and the final EXPECT_LT then fails.
void fold(double& worst, double a, double b) {
  const double e = std::abs(a - b);
  if (!(e <= worst)) worst = e;
}

template <class A, class B>
double worstDifference(const A& a, const B& b) {
  double worst = 0;
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < a.cols(); ++j) fold(worst, a(i, j), b(i, j));
  }
  return worst;
}

KDL::JntArray chainQ(const Vector12d& q) {
  KDL::JntArray a(18);
  for (int i = 0; i < 12; ++i) a(6 + i) = q[i];
  return a;
}

/// (URDF, stance sole): SPEJBL, and a general biped with rotated joint origins, off-axis
/// joint axes and a massive link fixed mid-leg (tests/data/make_general_biped.py).
using Case = std::tuple<std::string, std::string>;

std::string generalBiped() {
  return std::string(GAITSTUDIO_TEST_DATA_DIR) + "/general_biped.urdf";
}

class KdlOracleTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const auto& [urdf, sole] = GetParam();
    model_ = std::make_unique<Model>(Model::loadUrdfFile(urdf));
    chain_ = std::make_unique<StanceChain>(StanceChain::build(*model_, sole));
    oracle_ = buildKdlOracle(urdf, sole);
    ASSERT_EQ(oracle_.chain.getNrOfJoints(), 18u);
    for (int i = 0; i < 12; ++i) ASSERT_EQ(oracle_.joint_names[i], chain_->joints()[i].name);
  }
  std::unique_ptr<Model> model_;
  std::unique_ptr<StanceChain> chain_;
  KdlOracle oracle_;
  ChainData data_;
};

TEST_P(KdlOracleTest, ChainForwardKinematicsMatchesPlainTreeWalk) {
  KDL::ChainFkSolverPos_recursive chain_fk(oracle_.chain);
  KDL::TreeFkSolverPos_recursive tree_fk(oracle_.tree);
  std::map<std::string, unsigned> tree_index;
  for (const auto& [name, el] : oracle_.tree.getSegments()) {
    const KDL::Segment& seg = GetTreeElementSegment(el);
    if (seg.getJoint().getType() != KDL::Joint::Fixed)
      tree_index[seg.getJoint().getName()] = GetTreeElementQNr(el);
  }
  const std::string stance = std::get<1>(GetParam()), swing = chain_->swingSole();
  std::mt19937_64 rng(1);
  for (int s = 0; s < 200; ++s) {
    const RandomState st = randomState(*chain_, rng);
    KDL::JntArray qt(oracle_.tree.getNrOfJoints());
    for (int i = 0; i < 12; ++i) qt(tree_index.at(chain_->joints()[i].name)) = st.q[i];
    KDL::Frame T_base_stance, T_base_swing, T_base_torso, T_chain;
    ASSERT_GE(tree_fk.JntToCart(qt, T_base_stance, stance), 0);
    ASSERT_GE(tree_fk.JntToCart(qt, T_base_swing, swing), 0);
    ASSERT_GE(tree_fk.JntToCart(qt, T_base_torso, "torso"), 0);
    ASSERT_GE(chain_fk.JntToCart(chainQ(st.q), T_chain), 0);
    const Pose tree_swing = fromKdl(T_base_stance.Inverse() * T_base_swing);
    const Pose kdl_chain_swing = fromKdl(T_chain);
    forwardKinematics(*chain_, data_, st.q);
    const Pose ours_swing = data_.X_S_body[kSwingSoleFrame];
    const Pose ours_torso = framePose_S(*chain_, data_, chain_->frameIndex("torso"));
    const Pose tree_torso = fromKdl(T_base_stance.Inverse() * T_base_torso);
    // The oracle's chain against the tree walk, then ours against both.
    EXPECT_LT(worstDifference(kdl_chain_swing.p_AB, tree_swing.p_AB), 1e-12);
    EXPECT_LT(worstDifference(kdl_chain_swing.R_AB, tree_swing.R_AB), 1e-12);
    EXPECT_LT(worstDifference(ours_swing.p_AB, tree_swing.p_AB), 1e-12);
    EXPECT_LT(worstDifference(ours_swing.R_AB, tree_swing.R_AB), 1e-12);
    EXPECT_LT(worstDifference(ours_torso.p_AB, tree_torso.p_AB), 1e-12);
    EXPECT_LT(worstDifference(ours_torso.R_AB, tree_torso.R_AB), 1e-12);
  }
}

TEST_P(KdlOracleTest, InverseDynamicsAndGroundWrenchMatchKdlRne) {
  KDL::ChainIdSolver_RNE rne(oracle_.chain, KDL::Vector(0, 0, -9.81));
  std::mt19937_64 rng(2);
  double worst_torque = 0, worst_wrench = 0;
  for (int s = 0; s < kStates; ++s) {
    const RandomState st = randomState(*chain_, rng);
    KDL::JntArray qd(18), qdd(18), tau(18);
    for (int i = 0; i < 12; ++i) {
      qd(6 + i) = st.qd[i];
      qdd(6 + i) = st.qdd[i];
    }
    KDL::Wrenches fext(oracle_.chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(rne.CartToJnt(chainQ(st.q), qd, qdd, fext, tau), 0);
    data_ = ChainData{};  // every output NaN: an unwritten one fails below
    inverseDynamics(*chain_, data_, st.q, st.qd, st.qdd);
    for (int i = 0; i < 12; ++i) fold(worst_torque, data_.torque_Nm[i], tau(6 + i));
    for (int i = 0; i < 3; ++i) {
      fold(worst_wrench, data_.ground.force_S_N[i], tau(i));
      fold(worst_wrench, data_.ground.moment_S_Nm[i], tau(3 + i));
    }
  }
  EXPECT_LT(worst_torque, 1e-9) << "worst joint torque difference (N m)";
  EXPECT_LT(worst_wrench, 1e-9) << "worst ground wrench difference (N, N m)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", worst_torque);
  RecordProperty("worst_torque_diff_Nm", buf);
  std::snprintf(buf, sizeof buf, "%.3g", worst_wrench);
  RecordProperty("worst_wrench_diff", buf);
}

TEST_P(KdlOracleTest, InertiaMatrixByBothMethodsMatchesKdlJntToMass) {
  KDL::ChainDynParam dyn(oracle_.chain, KDL::Vector(0, 0, -9.81));
  std::mt19937_64 rng(3);
  double worst_crba = 0, worst_wo = 0, worst_between = 0;
  Matrix18d D_crba, D_wo;
  for (int s = 0; s < kStates; ++s) {
    const RandomState st = randomState(*chain_, rng);
    KDL::JntSpaceInertiaMatrix H(18);
    ASSERT_GE(dyn.JntToMass(chainQ(st.q), H), 0);
    D_crba.setConstant(std::nan(""));
    D_wo.setConstant(std::nan(""));
    inertiaMatrix(*chain_, data_, st.q, D_crba);
    inertiaMatrixWalkerOrin(*chain_, data_, st.q, D_wo);
    fold(worst_crba, worstDifference(D_crba, H.data), 0.0);
    fold(worst_wo, worstDifference(D_wo, H.data), 0.0);
    fold(worst_between, worstDifference(D_crba, D_wo), 0.0);
  }
  EXPECT_LT(worst_crba, 1e-12);
  EXPECT_LT(worst_wo, 1e-12);
  EXPECT_LT(worst_between, 1e-12);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g / %.3g / %.3g", worst_crba, worst_wo, worst_between);
  RecordProperty("worst_D_diff_crba_wo_between", buf);
}

TEST_P(KdlOracleTest, SwingSoleJacobianMatchesKdl) {
  KDL::ChainJntToJacSolver jac(oracle_.chain);
  std::mt19937_64 rng(4);
  for (int s = 0; s < 200; ++s) {
    const RandomState st = randomState(*chain_, rng);
    KDL::Jacobian J(18);
    ASSERT_GE(jac.JntToJac(chainQ(st.q), J), 0);
    forwardKinematics(*chain_, data_, st.q);
    const Matrix6x12d ours = swingSoleJacobian_S(*chain_, data_);
    EXPECT_LT(worstDifference(ours, J.data.rightCols<12>()), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(BothStanceSoles, KdlOracleTest,
                         ::testing::Combine(::testing::Values(spejblUrdf(), generalBiped()),
                                            ::testing::Values("r_sole", "l_sole")));

TEST(GeneralBiped, TakesTheGeneralCodePaths) {
  const Model m = Model::loadUrdfFile(generalBiped());
  const StanceChain c = StanceChain::build(m);
  int general = 0, rotated = 0;
  for (const ChainJoint& j : c.joints()) {
    general += j.axis_kind == AxisKind::General;
    rotated += !j.fixed_rotation_is_identity;
  }
  EXPECT_EQ(general, 2);
  EXPECT_GE(rotated, 3);
  // The mid-leg fixed link is merged into the shin's body.
  bool merged = false;
  for (const ChainBody& b : c.bodies()) {
    for (const auto& l : b.links) merged |= l == "r_shin_mid" && b.name == "r_shin";
  }
  EXPECT_TRUE(merged);
}

}  // namespace
}  // namespace gs::test
