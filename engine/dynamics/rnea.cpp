// Newton–Euler inverse dynamics rooted at the stance foot (Khalil & Dombre's form of
// Luh–Walker–Paul, paper section 2.3), with the paper's misprints read through: in (5)/(6)
// U_j = ω̂̇_j + ω̂_j ω̂_j and F_j = M_j V̇_j + U_j MS_j; in (8) the last term is MS_j × V̇_j (the
// paper prints a double-dotted ω); (10) for a revolute joint is Γ_j = m_jᵀ a_j, friction and
// rotor inertia neglected. The recursion itself is detail::passesT in kernels.hpp; these are
// the checked entry points.

#include "dynamics/dynamics.hpp"
#include "dynamics/kernels.hpp"

namespace gs {
namespace {

using Eigen::Vector3d;

void passes(const StanceChain& chain, ChainData& d, const Vector12d& qd, const Vector12d& qdd,
            const Vector3d& w0, const Vector3d& wd0, const Vector3d& vd0) {
  detail::passesT<double>(chain, d, qd, qdd, w0, wd0, vd0);
}

}  // namespace

void inverseDynamics(const StanceChain& chain, ChainData& d, const Vector12d& q,
                     const Vector12d& qd, const Vector12d& qdd) {
  detail::requireFinite(chain, qd, "qd");
  detail::requireFinite(chain, qdd, "qdd");
  jointRotations(chain, d, q);
  passes(chain, d, qd, qdd, Vector3d::Zero(), Vector3d::Zero(), -chain.g_S_mps2());
}

void inverseDynamicsFloating(const StanceChain& chain, ChainData& d, const Vector12d& q,
                             const Vector12d& qd, const Vector12d& qdd, const Vector3d& w0_S,
                             const Vector3d& wd0_S, const Vector3d& vd0_S) {
  detail::requireFinite(chain, qd, "qd");
  detail::requireFinite(chain, qdd, "qdd");
  if (!w0_S.allFinite() || !wd0_S.allFinite() || !vd0_S.allFinite()) {
    throw std::invalid_argument(
        "inverseDynamicsFloating: base velocity or acceleration is not finite");
  }
  jointRotations(chain, d, q);
  passes(chain, d, qd, qdd, w0_S, wd0_S, vd0_S);
}

Vector18d gravityVector(const StanceChain& chain, ChainData& d, const Vector12d& q) {
  inverseDynamics(chain, d, q, Vector12d::Zero(), Vector12d::Zero());
  Vector18d G;
  G << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
  return G;
}

const Matrix18d& inertiaMatrixWalkerOrin(const StanceChain& chain, ChainData& d, const Vector12d& q,
                                         Matrix18d& D) {
  jointRotations(chain, d, q);  // once for all 18 columns
  const Vector12d zero = Vector12d::Zero();
  const Vector3d z3 = Vector3d::Zero();
  for (int i = 0; i < kFloatingDofs; ++i) {
    // Column i = [R_FR; Γ] with V = 0, g = 0, V̇ = e_i   (eq. 25)
    Vector12d qdd = zero;
    Vector3d vd0 = z3, wd0 = z3;
    if (i < 3) {
      vd0[i] = 1.0;
    } else if (i < 6) {
      wd0[i - 3] = 1.0;
    } else {
      qdd[i - 6] = 1.0;
    }
    passes(chain, d, zero, qdd, z3, wd0, vd0);
    D.col(i) << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
  }
  return D;
}

}  // namespace gs
