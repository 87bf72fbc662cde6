#include "dynamics/impact.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "dynamics/joint_rotation.hpp"

namespace gs {

Eigen::Matrix<double, 6, kFloatingDofs> swingSoleJacobianFloating_S(const StanceChain& chain,
                                                                    const ChainData& d) {
  Eigen::Matrix<double, 6, kFloatingDofs> J = Eigen::Matrix<double, 6, kFloatingDofs>::Zero();
  const Eigen::Vector3d& p = d.X_S_body[13].p_AB;
  // v_sole = v_S + ω_S × p + J_v qd,  ω_sole = ω_S + J_ω qd   (eq. 20)
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // −[p]×
  J.block<3, 3>(3, 3).setIdentity();
  J.rightCols<kChainJoints>() = swingSoleJacobian_S(chain, d);
  return J;
}

ImpactResult impact(const StanceChain& chain, ChainData& d, const Vector12d& q,
                    const Vector12d& qd_minus) {
  detail::requireFinite(chain, qd_minus, "qd_minus");
  Matrix18d D;
  inertiaMatrix(chain, d, q, D);  // also runs forwardKinematics at q
  const Eigen::Matrix<double, kFloatingDofs, 6> D_f = swingSoleJacobianFloating_S(chain, d).transpose();
  ImpactResult r;
  r.V_minus << Vector6d::Zero(), qd_minus;
  const Eigen::LLT<Matrix18d> llt(D);
  const Eigen::Matrix<double, kFloatingDofs, 6> Dinv_Df = llt.solve(D_f);
  const Eigen::Matrix<double, 6, 6> A = D_f.transpose() * Dinv_Df;  // D_fᵀ D⁻¹ D_f
  r.landing_twist_minus_S = D_f.transpose() * r.V_minus;
  const Vector6d I_Rf = A.llt().solve(r.landing_twist_minus_S);    // eq. 18
  r.V_plus = r.V_minus - Dinv_Df * I_Rf;                            // eq. 19
  r.impulse_S = -I_Rf;
  return r;
}

}  // namespace gs
