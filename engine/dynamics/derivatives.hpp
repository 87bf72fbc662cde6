#pragma once
// Exact derivatives of the single-support inverse dynamics (paper eqs. 2–10) with respect to
// q and qd, by forward-mode automatic differentiation of the same templated recursion
// (kernels.hpp) with dual numbers carrying 24 directions; with respect to qdd they are the
// columns of D (the recursion is linear in qdd). For the gait problem's exact gradients.

#include <memory>

#include "dynamics/dynamics.hpp"

namespace gs {

/// Rows: ground force (3, N), ground moment about S (3, N m), joint torques (12, N m), as in
/// the V ordering; columns: the 12 joints in chain order.
struct InverseDynamicsDerivatives {
  Eigen::Matrix<double, 18, kChainJoints> d_dq;    ///< per rad
  Eigen::Matrix<double, 18, kChainJoints> d_dqd;   ///< per rad/s
  Eigen::Matrix<double, 18, kChainJoints> d_dqdd;  ///< per rad/s^2 (= D's joint columns)
  Vector18d value;                                  ///< [force; moment; torques] at the point
};

/// Workspace for the dual-number recursion (about 100 kB); one per thread, built once.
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
/// the joint rates qd⁻ just before touchdown (dual numbers through the same impact code).
struct ImpactDerivatives {
  Vector18d V_plus;                                        ///< as ImpactResult::V_plus
  Vector6d impulse_S;                                      ///< as ImpactResult::impulse_S
  Eigen::Matrix<double, 18, kChainJoints> dVplus_dq, dVplus_dqd;
  Eigen::Matrix<double, 6, kChainJoints> dimpulse_dq, dimpulse_dqd;
};

void impactDerivatives(const StanceChain& chain, DerivativeWorkspace& ws, const Vector12d& q,
                       const Vector12d& qd_minus, ImpactDerivatives& out);

/// Fills `out` at (q, qd, qdd). Throws std::invalid_argument on non-finite input.
void inverseDynamicsDerivatives(const StanceChain& chain, DerivativeWorkspace& ws, const Vector12d& q,
                                const Vector12d& qd, const Vector12d& qdd, InverseDynamicsDerivatives& out);

}  // namespace gs
