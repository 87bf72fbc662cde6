// Physical identities the dynamics must obey, checked along smooth random trajectories:
// power balance against the energy, Newton and Euler for the whole robot against the ground
// wrench, D symmetric positive definite, and the zero-posture geometry of the model README.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "dynamics/dynamics.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "run/model_summary.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

/// q(t) = centre + amplitude * sin(ω t + φ) per joint, inside the joint ranges.
struct SmoothTrajectory {
  Vector12d centre, amplitude, omega, phase;
  SmoothTrajectory(const StanceChain& c, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < kChainJoints; ++i) {
      const JointLimits& l = c.joints()[i].limits;
      centre[i] = 0.5 * (l.lower_rad + l.upper_rad);
      amplitude[i] = 0.4 * (l.upper_rad - l.lower_rad) * u(rng);
      omega[i] = 2.0 + 6.0 * u(rng);
      phase[i] = 6.283 * u(rng);
    }
  }
  Vector12d q(double t) const { return centre + amplitude.cwiseProduct(sinv(t)); }
  Vector12d qd(double t) const { return amplitude.cwiseProduct(omega).cwiseProduct(cosv(t)); }
  Vector12d qdd(double t) const {
    return -amplitude.cwiseProduct(omega).cwiseProduct(omega).cwiseProduct(sinv(t));
  }
  Vector12d sinv(double t) const { return (omega * t + phase).array().sin().matrix(); }
  Vector12d cosv(double t) const { return (omega * t + phase).array().cos().matrix(); }
};

class Physics : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>(Model::loadUrdfFile(spejblUrdf()));
    chain_ = std::make_unique<StanceChain>(StanceChain::build(*model_, GetParam()));
  }
  /// Total energy (J): kinetic from D, potential m g z_com, stance foot fixed on the ground.
  double energy(const Vector12d& q, const Vector12d& qd) {
    const double ke = kineticEnergy_joule(*chain_, data_, q, qd);
    forwardKinematics(*chain_, data_, q);
    return ke - chain_->totalMass_kg() * chain_->g_S_mps2().dot(centerOfMass_S(*chain_, data_));
  }
  Eigen::Vector3d com(const Vector12d& q) {
    forwardKinematics(*chain_, data_, q);
    return centerOfMass_S(*chain_, data_);
  }
  /// Angular momentum about the S origin (fixed foot): rows 3–5 of D times V.
  Eigen::Vector3d angularMomentum(const Vector12d& q, const Vector12d& qd) {
    Matrix18d D;
    inertiaMatrix(*chain_, data_, q, D);
    return D.block<3, 12>(3, 6) * qd;
  }
  std::unique_ptr<Model> model_;
  std::unique_ptr<StanceChain> chain_;
  ChainData data_;
};

TEST_P(Physics, JointPowerEqualsRateOfTotalEnergy) {
  std::mt19937_64 rng(11);
  for (int traj = 0; traj < 5; ++traj) {
    const SmoothTrajectory tr(*chain_, rng);
    const double h = 1e-5;
    double worst = 0, scale = 0;
    for (double t = 0; t <= 1.0; t += 0.01) {
      inverseDynamics(*chain_, data_, tr.q(t), tr.qd(t), tr.qdd(t));
      const double power_W = data_.torque_Nm.dot(tr.qd(t));  // the fixed foot does no work
      const double dEdt =
          (energy(tr.q(t + h), tr.qd(t + h)) - energy(tr.q(t - h), tr.qd(t - h))) / (2 * h);
      worst = std::max(worst, std::abs(power_W - dEdt));
      scale = std::max(scale, std::abs(power_W));
    }
    EXPECT_GT(scale, 0.1) << "trajectory too gentle to test anything";
    EXPECT_LT(worst, 1e-6 * std::max(1.0, scale)) << "power " << scale << " W";
  }
  // Integrated form: E(T) - E(0) = ∫ Γ·qd dt (Simpson, 4000 intervals).
  const SmoothTrajectory tr(*chain_, rng);
  const int N = 4000;
  const double T = 1.0, dt = T / N;
  double work_J = 0;
  for (int i = 0; i <= N; ++i) {
    const double t = i * dt;
    inverseDynamics(*chain_, data_, tr.q(t), tr.qd(t), tr.qdd(t));
    const double w = (i == 0 || i == N) ? 1 : (i % 2 ? 4 : 2);
    work_J += w * data_.torque_Nm.dot(tr.qd(t)) * dt / 3;
  }
  EXPECT_NEAR(energy(tr.q(T), tr.qd(T)) - energy(tr.q(0), tr.qd(0)), work_J, 1e-9);
}

TEST_P(Physics, GroundWrenchIsNewtonAndEulerForTheWholeRobot) {
  std::mt19937_64 rng(12);
  const double M = chain_->totalMass_kg();
  const Eigen::Vector3d g = chain_->g_S_mps2();
  for (int traj = 0; traj < 5; ++traj) {
    const SmoothTrajectory tr(*chain_, rng);
    for (double t = 0; t <= 1.0; t += 0.05) {
      inverseDynamics(*chain_, data_, tr.q(t), tr.qd(t), tr.qdd(t));
      const GroundWrench w = data_.ground;
      // F = M (c̈ - g), c̈ by central differences of the forward kinematics.
      const double h = 1e-4;
      const Eigen::Vector3d c0 = com(tr.q(t));
      const Eigen::Vector3d cdd = (com(tr.q(t + h)) - 2 * c0 + com(tr.q(t - h))) / (h * h);
      EXPECT_LT((w.force_S_N - M * (cdd - g)).norm(), 1e-5);
      // M_O = dH_O/dt - c × M g  (moments about the fixed S origin).
      const double hh = 1e-6;
      const Eigen::Vector3d dH = (angularMomentum(tr.q(t + hh), tr.qd(t + hh)) -
                                  angularMomentum(tr.q(t - hh), tr.qd(t - hh))) /
                                 (2 * hh);
      EXPECT_LT((w.moment_S_Nm - (dH - c0.cross(M * g))).norm(), 1e-6);
    }
  }
}

TEST_P(Physics, InverseDynamicsIsDTimesAccelerationPlusGravity) {
  std::mt19937_64 rng(13);
  Matrix18d D;
  for (int s = 0; s < 200; ++s) {
    const RandomState st = randomState(*chain_, rng);
    const Vector18d G = gravityVector(*chain_, data_, st.q);
    inertiaMatrix(*chain_, data_, st.q, D);
    inverseDynamics(*chain_, data_, st.q, Vector12d::Zero(), st.qdd);
    Vector18d lhs;
    lhs << data_.ground.force_S_N, data_.ground.moment_S_Nm, data_.torque_Nm;
    EXPECT_LT((lhs - (D.rightCols<12>() * st.qdd + G)).cwiseAbs().maxCoeff(), 1e-11);
    // The stance foot carries the whole weight when nothing moves.
    EXPECT_NEAR(G[2], chain_->totalMass_kg() * 9.81, 1e-12);
  }
}

// With a free stance foot, power balance for the Coriolis vector: Vᵀ C = ½ Vᵀ (dD/dt) V,
// dD/dt by central differences along q + qd t (D depends on q only, not on the foot's pose).
TEST_P(Physics, CoriolisVectorSatisfiesThePowerBalance) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix18d Dp, Dm;
  for (int s = 0; s < 200; ++s) {
    const RandomState st = randomState(*chain_, rng);
    Vector18d V;
    for (int i = 0; i < 6; ++i) V[i] = u(rng);
    V.tail<12>() = st.qd;
    const Vector18d C = coriolisVector(*chain_, data_, st.q, V);
    const double h = 1e-6;
    inertiaMatrix(*chain_, data_, st.q + h * st.qd, Dp);
    inertiaMatrix(*chain_, data_, st.q - h * st.qd, Dm);
    const double half_VDdotV = 0.5 * V.dot((Dp - Dm) / (2 * h) * V);
    EXPECT_NEAR(V.dot(C), half_VDdotV, 1e-7 * std::max(1.0, std::abs(half_VDdotV)));
  }
  // A foot that only translates, with the joints still, feels no Coriolis force.
  Vector18d V = Vector18d::Zero();
  V.head<3>() << 0.3, -0.2, 0.1;
  EXPECT_LT(coriolisVector(*chain_, data_, Vector12d::Constant(0.1), V).norm(), 1e-15);
}

TEST_P(Physics, InertiaMatrixIsSymmetricPositiveDefinite) {
  std::mt19937_64 rng(14);
  Matrix18d D;
  double min_eig = 1e300;
  Matrix18d D_wo;
  for (int s = 0; s < 1000; ++s) {
    const RandomState st = randomState(*chain_, rng);
    inertiaMatrix(*chain_, data_, st.q, D);
    // CRBA writes both triangles from one value; Walker–Orin builds D column by column, so
    // its symmetry is a real check of the Newton–Euler recursion.
    inertiaMatrixWalkerOrin(*chain_, data_, st.q, D_wo);
    ASSERT_TRUE(D_wo.allFinite());
    EXPECT_LT((D_wo - D_wo.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_EQ(Eigen::LLT<Matrix18d>(D_wo).info(), Eigen::Success);
    ASSERT_TRUE(D.allFinite());
    EXPECT_EQ((D - D.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(Eigen::LLT<Matrix18d>(D).info(), Eigen::Success);
    min_eig =
        std::min(min_eig, Eigen::SelfAdjointEigenSolver<Matrix18d>(D).eigenvalues().minCoeff());
    EXPECT_NEAR(D(0, 0), chain_->totalMass_kg(), 1e-14);
  }
  EXPECT_GT(min_eig, 0.0);
}

TEST_P(Physics, CenterOfPressureOfAStillRobotIsUnderItsCenterOfMass) {
  std::mt19937_64 rng(15);
  for (int s = 0; s < 100; ++s) {
    const RandomState st = randomState(*chain_, rng);
    inverseDynamics(*chain_, data_, st.q, Vector12d::Zero(), Vector12d::Zero());
    const auto cop = centerOfPressure_S(data_.ground);
    ASSERT_TRUE(cop.has_value());
    const Eigen::Vector3d c = com(st.q);
    EXPECT_NEAR((*cop - c.head<2>()).norm(), 0.0, 1e-12);
  }
  GroundWrench lifted;
  lifted.force_S_N = Eigen::Vector3d(1, 0, -0.5);
  lifted.moment_S_Nm = Eigen::Vector3d::Zero();
  EXPECT_FALSE(centerOfPressure_S(lifted).has_value());
}

INSTANTIATE_TEST_SUITE_P(BothStanceSoles, Physics, ::testing::Values("r_sole", "l_sole"));

// The zero-posture numbers of models/spejbl/README.md ("Zero-posture geometry").
TEST(SpejblGeometry, ZeroPostureMatchesTheModelReadme) {
  const Model m = Model::loadUrdfFile(spejblUrdf());
  for (const char* sole : {"r_sole", "l_sole"}) {
    const StanceChain c = StanceChain::build(m, sole);
    const ModelSummary s = summarize(m, c, loadModelMeshes(m));
    const double side = std::string(sole) == "r_sole" ? 1.0 : -1.0;
    EXPECT_LT((s.p_S_swingsole_m - Eigen::Vector3d(0, side * 0.13, 0)).norm(), 1e-15) << sole;
    EXPECT_NEAR(s.stance_leg_length_m, 0.24, 1e-15);
    EXPECT_NEAR(s.swing_leg_length_m, 0.24, 1e-15);
    EXPECT_NEAR(s.hip_height_m, 0.282, 1e-15);
    EXPECT_NEAR(s.hip_width_m, 0.13, 1e-15);
    EXPECT_NEAR(s.total_mass_kg, 2.11, 1e-12);
    ASSERT_TRUE(s.sole_length_m.has_value());
    EXPECT_NEAR(*s.sole_length_m, 0.18, 1e-7);  // meshes are single precision
    EXPECT_NEAR(*s.sole_width_m, 0.11, 1e-7);
    // S sits at the middle of the toe edge: the sole spans x in [-0.18, 0], y in ±0.055.
    EXPECT_NEAR(s.p_S_sole_max_m->x(), 0.0, 1e-7);
    EXPECT_NEAR(s.p_S_sole_min_m->x(), -0.18, 1e-7);
    EXPECT_NEAR(s.p_S_sole_min_m->y() + s.p_S_sole_max_m->y(), 0.0, 1e-7);
  }
}

}  // namespace
}  // namespace gs::test
