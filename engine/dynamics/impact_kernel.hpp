#pragma once
// The impact of eqs. 15–19 once, templated on the scalar (double, or dual numbers for its
// derivatives). Internal; impact.hpp is the checked entry point.

#include <Eigen/Cholesky>

#include "dynamics/kernels.hpp"

namespace gs::detail {

template <class S>
using Vector18T = Eigen::Matrix<S, kFloatingDofs, 1>;
template <class S>
using Vector6T = Eigen::Matrix<S, 6, 1>;

/// 6x18 Jacobian of the swing sole with a free stance foot, [v; ω] of its origin in S
/// (eq. 20 in S), at the poses already in d.
template <class S>
Eigen::Matrix<S, 6, kFloatingDofs> swingSoleJacobianFloatingT(const StanceChain& chain, const ChainDataT<S>& d) {
  Eigen::Matrix<S, 6, kFloatingDofs> J = Eigen::Matrix<S, 6, kFloatingDofs>::Zero();
  const Vector3T<S>& p = d.X_S_body[13].p_AB;
  // v_sole = v_S + ω_S × p + J_v qd,  ω_sole = ω_S + J_ω qd   (eq. 20)
  J.template block<3, 3>(0, 0).setIdentity();
  J.template block<3, 3>(0, 3) = -skewT<S>(p);
  J.template block<3, 3>(3, 3).setIdentity();
  J.template rightCols<kChainJoints>() = swingSoleJacobianT(chain, d);
  return J;
}

template <class S>
struct ImpactT {
  Vector18T<S> V_plus;
  Vector6T<S> impulse_S;              ///< ground on the landing sole: [N s; N m s about its origin], in S
  Vector6T<S> landing_twist_minus_S;  ///< the landing sole's twist before impact
};

/// I_Rf = (D_fᵀ D⁻¹ D_f)⁻¹ D_fᵀ V⁻,  V⁺ = V⁻ − D⁻¹ D_f I_Rf;  the impulse on the sole is −I_Rf.
template <class S>
ImpactT<S> impactT(const StanceChain& chain, ChainDataT<S>& d, const JointVector<S>& q, const JointVector<S>& qd_minus) {
  jointRotationsT(chain, d, q);
  forwardKinematicsPassT(chain, d);
  Eigen::Matrix<S, kFloatingDofs, kFloatingDofs> D;
  inertiaMatrixPassT(chain, d, D);
  const Eigen::Matrix<S, kFloatingDofs, 6> D_f = swingSoleJacobianFloatingT(chain, d).transpose();
  Vector18T<S> V_minus;
  V_minus << Vector6T<S>::Zero(), qd_minus;
  const Eigen::LLT<Eigen::Matrix<S, kFloatingDofs, kFloatingDofs>> llt(D);
  const Eigen::Matrix<S, kFloatingDofs, 6> Dinv_Df = llt.solve(D_f);
  const Eigen::Matrix<S, 6, 6> A = D_f.transpose() * Dinv_Df;  // D_fᵀ D⁻¹ D_f
  ImpactT<S> r;
  r.landing_twist_minus_S = D_f.transpose() * V_minus;
  const Vector6T<S> I_Rf = A.llt().solve(r.landing_twist_minus_S);  // eq. 18
  r.V_plus = V_minus - Dinv_Df * I_Rf;                                // eq. 19
  r.impulse_S = -I_Rf;
  return r;
}

}  // namespace gs::detail
