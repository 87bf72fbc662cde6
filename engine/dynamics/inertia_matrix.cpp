// The 18x18 inertia matrix of the free-stance-foot model by the composite-rigid-body
// algorithm, everything expressed in S at the S origin (velocity ordering [v_S; ω_S; qd]).

#include "dynamics/dynamics.hpp"
#include "dynamics/kernels.hpp"

namespace gs {
const Matrix18d& inertiaMatrix(const StanceChain& chain, ChainData& d, const Vector12d& q,
                               Matrix18d& D) {
  forwardKinematics(chain, d, q);
  detail::inertiaMatrixPassT(chain, d, D);
  return D;
}

double kineticEnergy_joule(const StanceChain& chain, ChainData& d, const Vector12d& q,
                           const Vector12d& qd) {
  Matrix18d D;
  inertiaMatrix(chain, d, q, D);
  return 0.5 * qd.dot(D.bottomRightCorner<12, 12>() * qd);
}

}  // namespace gs
