#pragma once
// Exact derivatives of the single-support inverse dynamics (paper eqs. 2–10) and of the
// impact (eqs. 15–19) with respect to q and qd; with respect to qdd the inverse dynamics'
// are the columns of D (the recursion is linear in qdd). For the gait problem's exact
// gradients.
//
// Two implementations compute the same numbers:
//  * analytic, the default (derivatives_analytic.cpp): closed forms of the derivatives of the
//    Newton–Euler recursion written with spatial vectors in S (in the manner of Carpentier &
//    Mansard 2018): two O(n) sweeps, then O(n²) dot products of 6-vectors. The impact's come
//    from differentiating its KKT conditions, with ∂(D x)/∂q from the same closed forms.
//  * dual numbers, the test oracle (`…Dual`, derivatives.cpp): forward-mode automatic
//    differentiation with 24 directions through the same templated recursion (kernels.hpp)
//    that computes the values. About 15–30 times slower; kept to check the closed forms.

#include <memory>

#include "dynamics/dynamics.hpp"

namespace gs {

/// Rows: ground force (3, N), ground moment about S (3, N m), joint torques (12, N m), as in
/// the V ordering; columns: the 12 joints in chain order. Row-major: the gait problem's chain
/// rule reads them row by row.
struct InverseDynamicsDerivatives {
  using Matrix18x12 = Eigen::Matrix<double, 18, kChainJoints, Eigen::RowMajor>;
  Matrix18x12 d_dq;    ///< per rad
  Matrix18x12 d_dqd;   ///< per rad/s
  Matrix18x12 d_dqdd;  ///< per rad/s^2 (= D's joint columns)
  Vector18d value;     ///< [force; moment; torques] at the point
};

/// Workspace for the dual-number oracle (about 100 kB); one per thread, built once. The
/// analytic functions use it only for its plain ChainData.
class DerivativeWorkspace {
 public:
  DerivativeWorkspace();
  ~DerivativeWorkspace();
  DerivativeWorkspace(DerivativeWorkspace&&) noexcept;
  DerivativeWorkspace& operator=(DerivativeWorkspace&&) noexcept;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// The impact's outputs and their exact derivatives with respect to the configuration q and
/// the joint rates qd⁻ just before touchdown.
struct ImpactDerivatives {
  Vector18d V_plus;    ///< as ImpactResult::V_plus
  Vector6d impulse_S;  ///< as ImpactResult::impulse_S
  Eigen::Matrix<double, 18, kChainJoints> dVplus_dq, dVplus_dqd;
  Eigen::Matrix<double, 6, kChainJoints> dimpulse_dq, dimpulse_dqd;
};

/// Fills `out` at (q, qd, qdd), analytically. Also leaves in `data` exactly what
/// inverseDynamics and forwardKinematics at q leave there (torques, ground wrench, every
/// body pose, bit for bit), so a caller needing values, poses and derivatives calls only
/// this. Throws std::invalid_argument on non-finite input.
void inverseDynamicsDerivatives(const StanceChain& chain, ChainData& data, const Vector12d& q,
                                const Vector12d& qd, const Vector12d& qdd,
                                InverseDynamicsDerivatives& out);

/// The same, with the workspace's ChainData as scratch.
void inverseDynamicsDerivatives(const StanceChain& chain, DerivativeWorkspace& ws,
                                const Vector12d& q, const Vector12d& qd, const Vector12d& qdd,
                                InverseDynamicsDerivatives& out);

/// The same numbers by dual numbers (the oracle of the analytic version).
void inverseDynamicsDerivativesDual(const StanceChain& chain, DerivativeWorkspace& ws,
                                    const Vector12d& q, const Vector12d& qd, const Vector12d& qdd,
                                    InverseDynamicsDerivatives& out);

/// The impact at (q, qd⁻) and its derivatives, analytically; V_plus and impulse_S are those
/// of impact(). `data` is scratch (left at the forward kinematics of q). Throws
/// std::invalid_argument on non-finite input, std::runtime_error as impact() for a singular D.
void impactDerivatives(const StanceChain& chain, ChainData& data, const Vector12d& q,
                       const Vector12d& qd_minus, ImpactDerivatives& out);

/// The same, with the workspace's ChainData as scratch.
void impactDerivatives(const StanceChain& chain, DerivativeWorkspace& ws, const Vector12d& q,
                       const Vector12d& qd_minus, ImpactDerivatives& out);

/// The same numbers by dual numbers through the impact's template (the oracle).
void impactDerivativesDual(const StanceChain& chain, DerivativeWorkspace& ws, const Vector12d& q,
                           const Vector12d& qd_minus, ImpactDerivatives& out);

}  // namespace gs
