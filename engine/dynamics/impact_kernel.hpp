#pragma once
// The impact of eqs. 15–19 once, templated on the scalar (double, or dual numbers for its
// derivatives). Internal; impact.hpp is the checked entry point.

#include <Eigen/Cholesky>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dynamics/kernels.hpp"

namespace gs::detail {

template <class S>
using Vector18T = Eigen::Matrix<S, kFloatingDofs, 1>;
template <class S>
using Vector6T = Eigen::Matrix<S, 6, 1>;

/// 6x18 Jacobian of the swing sole with a free stance foot, [v; ω] of its origin in S
/// (eq. 20 in S), at the poses already in d.
template <class S>
Eigen::Matrix<S, 6, kFloatingDofs> swingSoleJacobianFloatingT(const StanceChain& chain,
                                                              const ChainDataT<S>& d) {
  Eigen::Matrix<S, 6, kFloatingDofs> J = Eigen::Matrix<S, 6, kFloatingDofs>::Zero();
  const Vector3T<S>& p = d.X_S_body[kSwingSoleFrame].p_AB;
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
  Vector6T<S> impulse_S;  ///< ground on the landing sole: [N s; N m s about its origin], in S
  Vector6T<S> landing_twist_minus_S;  ///< the landing sole's twist before impact
};

/// The impact's linear system at q, kept for the analytic derivatives (derivatives_analytic.cpp).
template <class S>
struct ImpactSystemT {
  Vector18T<S> V_minus;
  Eigen::Matrix<S, kFloatingDofs, kFloatingDofs> D;
  Eigen::Matrix<S, kFloatingDofs, 6> D_f;  ///< transpose of the landing sole's 6x18 Jacobian
  Eigen::LLT<Eigen::Matrix<S, kFloatingDofs, kFloatingDofs>> llt_D;
  Eigen::Matrix<S, kFloatingDofs, 6> Dinv_Df;
  Eigen::LLT<Eigen::Matrix<S, 6, 6>> llt_A;  ///< of A = D_fᵀ D⁻¹ D_f
  Vector6T<S> I_Rf;                          ///< the sole's impulse on the ground (eq. 18)
};

/// I_Rf = (D_fᵀ D⁻¹ D_f)⁻¹ D_fᵀ V⁻,  V⁺ = V⁻ − D⁻¹ D_f I_Rf;  the impulse on the sole is −I_Rf.
template <class S>
ImpactT<S> impactT(const StanceChain& chain, ChainDataT<S>& d, const JointVector<S>& q,
                   const JointVector<S>& qd_minus, ImpactSystemT<S>& sys) {
  jointRotationsT(chain, d, q);
  forwardKinematicsPassT(chain, d);
  inertiaMatrixPassT(chain, d, sys.D);
  sys.D_f = swingSoleJacobianFloatingT(chain, d).transpose();
  sys.V_minus << Vector6T<S>::Zero(), qd_minus;
  sys.llt_D.compute(sys.D);
  sys.Dinv_Df = sys.llt_D.solve(sys.D_f);
  sys.llt_A.compute(sys.D_f.transpose() * sys.Dinv_Df);  // D_fᵀ D⁻¹ D_f
  ImpactT<S> r;
  r.landing_twist_minus_S = sys.D_f.transpose() * sys.V_minus;
  sys.I_Rf = sys.llt_A.solve(r.landing_twist_minus_S);  // eq. 18
  r.V_plus = sys.V_minus - sys.Dinv_Df * sys.I_Rf;      // eq. 19
  r.impulse_S = -sys.I_Rf;
  return r;
}

template <class S>
ImpactT<S> impactT(const StanceChain& chain, ChainDataT<S>& d, const JointVector<S>& q,
                   const JointVector<S>& qd_minus) {
  ImpactSystemT<S> sys;
  return impactT(chain, d, q, qd_minus, sys);
}

/// Below this reciprocal condition number (1-norm estimate) D or A is taken as singular: the
/// impact's velocities would carry no correct digit. SPEJBL's D is near 1e-4 (docs/dynamics.md).
inline constexpr double kImpactMinRcond = 1e-12;

/// Throws std::runtime_error, naming the cause, when the impact's systems cannot be solved: D
/// (the 18 x 18 inertia matrix of the chain with a free stance foot) or A = D_fᵀ D⁻¹ D_f
/// singular or not positive definite. A body with (almost) no mass or inertia makes D so: the
/// message names the joint whose diagonal entry of D (the inertia it moves) is smallest.
inline void requireSolvableImpact(const StanceChain& chain, const ImpactSystemT<double>& sys) {
  const bool d_ok = sys.llt_D.info() == Eigen::Success && sys.llt_D.rcond() >= kImpactMinRcond;
  if (d_ok && sys.llt_A.info() == Eigen::Success && sys.llt_A.rcond() >= kImpactMinRcond) return;
  std::ostringstream m;
  if (!d_ok) {
    int j = 0;
    for (int i = 1; i < kChainJoints; ++i) {
      if (sys.D(6 + i, 6 + i) < sys.D(6 + j, 6 + j)) j = i;
    }
    m << "impact at touchdown: the inertia matrix D (18 x 18, free stance foot) is singular ("
      << (sys.llt_D.info() == Eigen::Success
              ? "reciprocal condition number " + std::to_string(sys.llt_D.rcond())
              : std::string("not positive definite"))
      << "); joint '" << chain.joints()[j].name << "' moves the least inertia, "
      << sys.D(6 + j, 6 + j) << " kg m^2: a link with (almost) no mass or inertia?";
  } else {
    m << "impact at touchdown: the landing sole's impulse system D_f^T D^-1 D_f is singular ("
      << (sys.llt_A.info() == Eigen::Success
              ? "reciprocal condition number " + std::to_string(sys.llt_A.rcond())
              : std::string("not positive definite"))
      << ")";
  }
  throw std::runtime_error(m.str());
}

}  // namespace gs::detail
