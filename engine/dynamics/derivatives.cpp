// The dual-number oracle of the derivatives (derivatives.hpp): forward-mode AD through the
// templated recursion and impact, and the workspace both implementations share.

#include "dynamics/derivatives.hpp"

#include <unsupported/Eigen/AutoDiff>

#include "dynamics/impact_kernel.hpp"

namespace gs {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2 * kChainJoints, 1>>;

struct DerivativeWorkspace::Impl {
  ChainDataT<Dual> dual;
  ChainData plain;
};

DerivativeWorkspace::DerivativeWorkspace() : impl_(std::make_unique<Impl>()) {}
DerivativeWorkspace::~DerivativeWorkspace() = default;
DerivativeWorkspace::DerivativeWorkspace(DerivativeWorkspace&&) noexcept = default;
DerivativeWorkspace& DerivativeWorkspace::operator=(DerivativeWorkspace&&) noexcept = default;

void inverseDynamicsDerivativesDual(const StanceChain& chain, DerivativeWorkspace& ws,
                                    const Vector12d& q, const Vector12d& qd, const Vector12d& qdd,
                                    InverseDynamicsDerivatives& out) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd, "qd");
  detail::requireFinite(chain, qdd, "qdd");
  using DualVector = detail::JointVector<Dual>;
  DualVector qD, qdD, qddD;
  for (int i = 0; i < kChainJoints; ++i) {
    // Directions 0…11 are the joint positions, 12…23 the joint rates.
    qD[i] = Dual(q[i], 2 * kChainJoints, i);
    qdD[i] = Dual(qd[i], 2 * kChainJoints, kChainJoints + i);
    qddD[i] = Dual(qdd[i], Eigen::Matrix<double, 2 * kChainJoints, 1>::Zero());
  }
  ChainDataT<Dual>& d = ws.impl().dual;
  detail::jointRotationsT(chain, d, qD);
  const Vector3T<Dual> zero = Vector3T<Dual>::Zero();
  const Vector3T<Dual> minus_g = (-chain.g_S_mps2()).cast<Dual>();
  detail::passesT(chain, d, qdD, qddD, zero, zero, minus_g);
  for (int r = 0; r < 18; ++r) {
    const Dual& v = r < 3   ? d.ground.force_S_N[r]
                    : r < 6 ? d.ground.moment_S_Nm[r - 3]
                            : d.torque_Nm[r - 6];
    out.value[r] = v.value();
    out.d_dq.row(r) = v.derivatives().head<kChainJoints>().transpose();
    out.d_dqd.row(r) = v.derivatives().tail<kChainJoints>().transpose();
  }
  Matrix18d D;
  inertiaMatrix(chain, ws.impl().plain, q, D);
  out.d_dqdd = D.rightCols<kChainJoints>();
}

void impactDerivativesDual(const StanceChain& chain, DerivativeWorkspace& ws, const Vector12d& q,
                           const Vector12d& qd_minus, ImpactDerivatives& out) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd_minus, "qd_minus");
  detail::JointVector<Dual> qD, qdD;
  for (int i = 0; i < kChainJoints; ++i) {
    qD[i] = Dual(q[i], 2 * kChainJoints, i);
    qdD[i] = Dual(qd_minus[i], 2 * kChainJoints, kChainJoints + i);
  }
  const detail::ImpactT<Dual> r = detail::impactT(chain, ws.impl().dual, qD, qdD);
  for (int i = 0; i < 18; ++i) {
    out.V_plus[i] = r.V_plus[i].value();
    out.dVplus_dq.row(i) = r.V_plus[i].derivatives().head<kChainJoints>().transpose();
    out.dVplus_dqd.row(i) = r.V_plus[i].derivatives().tail<kChainJoints>().transpose();
  }
  for (int i = 0; i < 6; ++i) {
    out.impulse_S[i] = r.impulse_S[i].value();
    out.dimpulse_dq.row(i) = r.impulse_S[i].derivatives().head<kChainJoints>().transpose();
    out.dimpulse_dqd.row(i) = r.impulse_S[i].derivatives().tail<kChainJoints>().transpose();
  }
}

// The analytic versions (derivatives_analytic.cpp) on the workspace's plain ChainData.
void inverseDynamicsDerivatives(const StanceChain& chain, DerivativeWorkspace& ws,
                                const Vector12d& q, const Vector12d& qd, const Vector12d& qdd,
                                InverseDynamicsDerivatives& out) {
  inverseDynamicsDerivatives(chain, ws.impl().plain, q, qd, qdd, out);
}

void impactDerivatives(const StanceChain& chain, DerivativeWorkspace& ws, const Vector12d& q,
                       const Vector12d& qd_minus, ImpactDerivatives& out) {
  impactDerivatives(chain, ws.impl().plain, q, qd_minus, out);
}

}  // namespace gs
