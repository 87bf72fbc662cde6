// Coriolis and centrifugal vector C(V, q) of the free-stance-foot model (paper eq. 13),
// from the same Newton–Euler recursion, as the paper suggests after eq. 25.

#include "dynamics/dynamics.hpp"

namespace gs {

Vector18d coriolisVector(const StanceChain& chain, ChainData& d, const Vector12d& q,
                         const Vector18d& V) {
  if (!V.allFinite()) {
    throw std::invalid_argument("coriolisVector: V has a non-finite entry");
  }
  const Eigen::Vector3d v0 = V.head<3>(), w0 = V.segment<3>(3);
  const Vector12d qd = V.tail<12>();
  // dV/dt = 0 with V expressed in the moving foot frame S: the S origin's classical
  // acceleration is then ω0 × v0 (d/dt of a body-frame velocity), and g = 0.
  inverseDynamicsFloating(chain, d, q, qd, Vector12d::Zero(), w0, Eigen::Vector3d::Zero(),
                          w0.cross(v0));
  Vector18d C;
  C << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
  return C;
}

}  // namespace gs
