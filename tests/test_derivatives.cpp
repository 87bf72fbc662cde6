// Exact derivatives of the inverse dynamics and the impact against central differences, every
// component, at random states; and the analytic derivatives (the default) against the
// dual-number oracle to 1e-9, every component.

#include <gtest/gtest.h>

#include <algorithm>

#include "dynamics/derivatives.hpp"
#include "dynamics/impact.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

Vector18d idVector(const StanceChain& c, ChainData& d, const Vector12d& q, const Vector12d& qd,
                   const Vector12d& qdd) {
  inverseDynamics(c, d, q, qd, qdd);
  Vector18d v;
  v << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
  return v;
}

TEST(Derivatives, InverseDynamicsMatchesCentralDifferences) {
  for (const std::string& urdf :
       {spejblUrdf(), std::string(GAITSTUDIO_TEST_DATA_DIR) + "/general_biped.urdf"}) {
    const Model m = Model::loadUrdfFile(urdf);
    const StanceChain c = StanceChain::build(m);
    ChainData d;
    DerivativeWorkspace ws;
    std::mt19937_64 rng(71);
    double worst = 0;
    for (int s = 0; s < 50; ++s) {
      const RandomState st = randomState(c, rng);
      InverseDynamicsDerivatives D;
      D.d_dq.setConstant(std::nan(""));
      inverseDynamicsDerivatives(c, ws, st.q, st.qd, st.qdd, D);
      EXPECT_LT((D.value - idVector(c, d, st.q, st.qd, st.qdd)).cwiseAbs().maxCoeff(), 1e-12);
      const double h = 1e-6;
      for (int j = 0; j < 12; ++j) {
        const Vector12d e = Vector12d::Unit(j) * h;
        const Vector18d fq =
            (idVector(c, d, st.q + e, st.qd, st.qdd) - idVector(c, d, st.q - e, st.qd, st.qdd)) /
            (2 * h);
        const Vector18d fqd =
            (idVector(c, d, st.q, st.qd + e, st.qdd) - idVector(c, d, st.q, st.qd - e, st.qdd)) /
            (2 * h);
        const Vector18d fqdd =
            (idVector(c, d, st.q, st.qd, st.qdd + e) - idVector(c, d, st.q, st.qd, st.qdd - e)) /
            (2 * h);
        for (int r = 0; r < 18; ++r) {
          // relative 1e-6 on each component, with an absolute floor for near-zero entries
          for (const auto& [exact, fd] :
               {std::pair{D.d_dq(r, j), fq[r]}, std::pair{D.d_dqd(r, j), fqd[r]},
                std::pair{D.d_dqdd(r, j), fqdd[r]}}) {
            const double err = std::abs(exact - fd) / std::max(1.0, std::abs(fd));
            if (!(err <= worst)) worst = err;
          }
        }
      }
    }
    EXPECT_LT(worst, 1e-6) << urdf;
  }
}

TEST(Derivatives, ImpactMatchesCentralDifferences) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain c = StanceChain::build(m);
  ChainData d;
  DerivativeWorkspace ws;
  std::mt19937_64 rng(72);
  auto outputs = [&](const Vector12d& q, const Vector12d& qd) {
    const ImpactResult r = impact(c, d, q, qd);
    Eigen::Matrix<double, 24, 1> v;
    v << r.V_plus, r.impulse_S;
    return v;
  };
  double worst = 0;
  for (int s = 0; s < 20; ++s) {
    const RandomState st = randomState(c, rng);
    ImpactDerivatives D;
    impactDerivatives(c, ws, st.q, st.qd, D);
    Eigen::Matrix<double, 24, 1> value;
    value << D.V_plus, D.impulse_S;
    EXPECT_LT((value - outputs(st.q, st.qd)).cwiseAbs().maxCoeff(), 1e-12);
    const double h = 1e-6;
    for (int j = 0; j < 12; ++j) {
      const Vector12d e = Vector12d::Unit(j) * h;
      const auto fq = ((outputs(st.q + e, st.qd) - outputs(st.q - e, st.qd)) / (2 * h)).eval();
      const auto fqd = ((outputs(st.q, st.qd + e) - outputs(st.q, st.qd - e)) / (2 * h)).eval();
      Eigen::Matrix<double, 24, 1> exact_q, exact_qd;
      exact_q << D.dVplus_dq.col(j), D.dimpulse_dq.col(j);
      exact_qd << D.dVplus_dqd.col(j), D.dimpulse_dqd.col(j);
      for (int r = 0; r < 24; ++r) {
        for (const auto& [exact, fd] :
             {std::pair{exact_q[r], fq[r]}, std::pair{exact_qd[r], fqd[r]}}) {
          const double err = std::abs(exact - fd) / std::max(1.0, std::abs(fd));
          if (!(err <= worst)) worst = err;
        }
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
}

/// Largest |a − b| / max(1, |b|) over all components.
template <class A, class B>
double worstRelative(const A& a, const B& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

TEST(Derivatives, AnalyticInverseDynamicsMatchesDualNumbers) {
  for (const std::string& urdf :
       {spejblUrdf(), std::string(GAITSTUDIO_TEST_DATA_DIR) + "/general_biped.urdf"}) {
    const Model m = Model::loadUrdfFile(urdf);
    const StanceChain c = StanceChain::build(m);
    ChainData d, ref;
    DerivativeWorkspace ws;
    std::mt19937_64 rng(73);
    double worst = 0;
    for (int s = 0; s < 200; ++s) {
      const RandomState st = randomState(c, rng);
      InverseDynamicsDerivatives exact, oracle;
      exact.d_dq.setConstant(std::nan(""));
      exact.d_dqd.setConstant(std::nan(""));
      exact.d_dqdd.setConstant(std::nan(""));
      inverseDynamicsDerivatives(c, d, st.q, st.qd, st.qdd, exact);
      inverseDynamicsDerivativesDual(c, ws, st.q, st.qd, st.qdd, oracle);
      ASSERT_TRUE(exact.d_dq.allFinite() && exact.d_dqd.allFinite() && exact.d_dqdd.allFinite());
      worst = std::max({worst, worstRelative(exact.d_dq, oracle.d_dq),
                        worstRelative(exact.d_dqd, oracle.d_dqd),
                        worstRelative(exact.d_dqdd, oracle.d_dqdd)});
      // Values, torques, ground wrench and poses left in the data are inverseDynamics' and
      // forwardKinematics', bit for bit (the gait problem relies on it).
      EXPECT_EQ(exact.value, idVector(c, ref, st.q, st.qd, st.qdd));
      EXPECT_EQ(d.torque_Nm, ref.torque_Nm);
      forwardKinematics(c, ref, st.q);
      for (int k = 0; k < 14; ++k) {
        EXPECT_EQ(d.X_S_body[k].R_AB, ref.X_S_body[k].R_AB);
        EXPECT_EQ(d.X_S_body[k].p_AB, ref.X_S_body[k].p_AB);
      }
    }
    EXPECT_LT(worst, 1e-9) << urdf;
  }
}

TEST(Derivatives, AnalyticImpactMatchesDualNumbers) {
  for (const std::string& urdf :
       {spejblUrdf(), std::string(GAITSTUDIO_TEST_DATA_DIR) + "/general_biped.urdf"}) {
    const Model m = Model::loadUrdfFile(urdf);
    const StanceChain c = StanceChain::build(m);
    ChainData d, ref;
    DerivativeWorkspace ws;
    std::mt19937_64 rng(74);
    double worst = 0;
    for (int s = 0; s < 50; ++s) {
      const RandomState st = randomState(c, rng);
      ImpactDerivatives exact, oracle;
      exact.dVplus_dq.setConstant(std::nan(""));
      exact.dimpulse_dq.setConstant(std::nan(""));
      impactDerivatives(c, d, st.q, st.qd, exact);
      impactDerivativesDual(c, ws, st.q, st.qd, oracle);
      ASSERT_TRUE(exact.dVplus_dq.allFinite() && exact.dimpulse_dq.allFinite());
      worst = std::max({worst, worstRelative(exact.dVplus_dq, oracle.dVplus_dq),
                        worstRelative(exact.dVplus_dqd, oracle.dVplus_dqd),
                        worstRelative(exact.dimpulse_dq, oracle.dimpulse_dq),
                        worstRelative(exact.dimpulse_dqd, oracle.dimpulse_dqd)});
      const ImpactResult plain = impact(c, ref, st.q, st.qd);
      EXPECT_EQ(exact.V_plus, plain.V_plus);
      EXPECT_EQ(exact.impulse_S, plain.impulse_S);
    }
    EXPECT_LT(worst, 1e-9) << urdf;
  }
}

TEST(Derivatives, NonFiniteInputIsRefused) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain c = StanceChain::build(m);
  DerivativeWorkspace ws;
  InverseDynamicsDerivatives D;
  Vector12d q = Vector12d::Zero();
  q[4] = std::nan("");
  EXPECT_THROW(inverseDynamicsDerivatives(c, ws, q, Vector12d::Zero(), Vector12d::Zero(), D),
               std::invalid_argument);
  ChainData d;
  EXPECT_THROW(inverseDynamicsDerivatives(c, d, Vector12d::Zero(), q, Vector12d::Zero(), D),
               std::invalid_argument);
  ImpactDerivatives I;
  EXPECT_THROW(impactDerivatives(c, d, q, Vector12d::Zero(), I), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
