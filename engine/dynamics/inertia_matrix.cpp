// The 18x18 inertia matrix of the free-stance-foot model by the composite-rigid-body
// algorithm, everything expressed in S at the S origin (velocity ordering [v_S; ω_S; qd]).

#include "dynamics/dynamics.hpp"

namespace gs {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

const Matrix18d& inertiaMatrix(const StanceChain& chain, ChainData& d, const Vector12d& q,
                               Matrix18d& D) {
  forwardKinematics(chain, d, q);
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  // Composite bodies k…12, accumulated from the swing foot: mass, first moment h = Σ m c,
  // inertia about the S origin I_O = Σ (R I_com R^T + m ([c]^T [c])).
  for (int k = kChainBodies - 1; k >= 0; --k) {
    const ChainBody& b = chain.bodies()[k];
    const Pose& X = d.X_S_body[k];
    const Eigen::Vector3d c = X * b.p_B_com_m;
    const Eigen::Matrix3d I_O = X.R_AB * b.I_com_B_kgm2 * X.R_AB.transpose() +
                                b.mass_kg * (c.squaredNorm() * I3 - c * c.transpose());
    d.comp_mass_kg[k] = b.mass_kg;
    d.comp_h_S_kgm[k] = b.mass_kg * c;
    d.comp_I_S_kgm2[k] = I_O;
    if (k + 1 < kChainBodies) {
      d.comp_mass_kg[k] += d.comp_mass_kg[k + 1];
      d.comp_h_S_kgm[k] += d.comp_h_S_kgm[k + 1];
      d.comp_I_S_kgm2[k] += d.comp_I_S_kgm2[k + 1];
    }
  }
  // Base block: the spatial inertia of the whole robot at the S origin.
  const Eigen::Matrix3d H = skew(d.comp_h_S_kgm[0]);
  D.block<3, 3>(0, 0) = d.comp_mass_kg[0] * I3;
  D.block<3, 3>(0, 3) = -H;
  D.block<3, 3>(3, 0) = H;
  D.block<3, 3>(3, 3) = 0.5 * (d.comp_I_S_kgm2[0] + d.comp_I_S_kgm2[0].transpose());  // exact symmetry
  for (int k = 1; k <= kChainJoints; ++k) {
    const Eigen::Vector3d a = d.X_S_body[k].R_AB * chain.joints()[k - 1].axis;
    d.motion_S[k] << d.X_S_body[k].p_AB.cross(a), a;  // s_k = [p × a; a]
  }
  for (int j = 1; j <= kChainJoints; ++j) {
    const Eigen::Vector3d v = d.motion_S[j].head<3>();
    const Eigen::Vector3d w = d.motion_S[j].tail<3>();
    const Eigen::Vector3d& h = d.comp_h_S_kgm[j];
    // F_j = I^c_j s_j: momentum of the composite j…12 moving with joint j alone.
    Vector6d F;
    F << d.comp_mass_kg[j] * v - h.cross(w), h.cross(v) + d.comp_I_S_kgm2[j] * w;
    D.block<6, 1>(0, 5 + j) = F;
    D.block<1, 6>(5 + j, 0) = F.transpose();
    for (int i = 1; i <= j; ++i) {
      const double Dij = d.motion_S[i].dot(F);  // D_ij = s_i^T I^c_j s_j, i <= j
      D(5 + i, 5 + j) = Dij;
      D(5 + j, 5 + i) = Dij;
    }
  }
  return D;
}

double kineticEnergy_J(const StanceChain& chain, ChainData& d, const Vector12d& q,
                       const Vector12d& qd) {
  Matrix18d D;
  inertiaMatrix(chain, d, q, D);
  return 0.5 * qd.dot(D.bottomRightCorner<12, 12>() * qd);
}

}  // namespace gs
