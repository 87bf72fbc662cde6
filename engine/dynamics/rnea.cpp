// Newton–Euler inverse dynamics rooted at the stance foot (Khalil & Dombre's form of
// Luh–Walker–Paul, paper section 2.3), with the paper's typos read through (PAPER-NOTES.md).

#include "dynamics/dynamics.hpp"
#include "dynamics/joint_rotation.hpp"

namespace gs {
namespace {

using Eigen::Vector3d;

/// Forward and backward passes at the rotations already in `d`.
void passes(const StanceChain& chain, ChainData& d, const Vector12d& qd, const Vector12d& qdd,
            const Vector3d& w0, const Vector3d& wd0, const Vector3d& vd0) {
  const auto& bodies = chain.bodies();
  const auto& joints = chain.joints();
  d.w[0] = w0;
  d.wd[0] = wd0;
  d.vd[0] = vd0;
  // Total inertial force and moment of body k about its origin (eqs. 6 and 8), kept in f, n.
  auto inertial = [&](int k) {
    const ChainBody& b = bodies[k];
    const Vector3d& w = d.w[k];
    const Vector3d& wd = d.wd[k];
    const Vector3d& vd = d.vd[k];
    // F = M vd + wd × MS + w × (w × MS)
    d.f[k] = b.mass_kg * vd + wd.cross(b.ms_B_kgm) + w.cross(w.cross(b.ms_B_kgm));
    // M = J wd + w × (J w) + MS × vd
    d.n[k] = b.J_B_kgm2 * wd + w.cross(b.J_B_kgm2 * w) + b.ms_B_kgm.cross(vd);
  };
  inertial(0);
  for (int k = 1; k <= kChainJoints; ++k) {
    const ChainJoint& j = joints[k - 1];
    const Vector3d& p = j.X_prev_zero.p_AB;  // origin of k in k-1
    const Vector3d qa = qd[k - 1] * j.axis;
    const Vector3d w_in = detail::rotT(j, d, k, d.w[k - 1]);
    // ω_k = R^T ω_{k-1} + qd a                                          (eq. 2)
    d.w[k] = w_in + qa;
    // ω̇_k = R^T ω̇_{k-1} + qdd a + (R^T ω_{k-1}) × qd a                  (eq. 4)
    d.wd[k] = detail::rotT(j, d, k, d.wd[k - 1]) + qdd[k - 1] * j.axis + w_in.cross(qa);
    // V̇_k = R^T (V̇_{k-1} + ω̇_{k-1} × P + ω_{k-1} × (ω_{k-1} × P))        (eq. 5, U P)
    const Vector3d& wp = d.w[k - 1];
    d.vd[k] = detail::rotT(j, d, k, d.vd[k - 1] + d.wd[k - 1].cross(p) + wp.cross(wp.cross(p)));
    inertial(k);
  }
  // Backward: f_k += R_{k+1} f_{k+1};  n_k += R_{k+1} n_{k+1} + P_{k+1} × R_{k+1} f_{k+1}  (eqs. 7–9)
  for (int k = kChainJoints; k >= 1; --k) {
    const ChainJoint& j = joints[k - 1];
    d.torque_Nm[k - 1] = d.n[k].dot(j.axis);  // Γ_k = n_k · a_k   (eq. 10)
    const Vector3d f_prev = detail::rot(j, d, k, d.f[k]);
    d.f[k - 1] += f_prev;
    d.n[k - 1] += detail::rot(j, d, k, d.n[k]) + j.X_prev_zero.p_AB.cross(f_prev);
  }
  d.ground.force_S_N = d.f[0];
  d.ground.moment_S_Nm = d.n[0];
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
    throw std::invalid_argument("inverseDynamicsFloating: base velocity or acceleration is not finite");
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

const Matrix18d& inertiaMatrixWalkerOrin(const StanceChain& chain, ChainData& d,
                                         const Vector12d& q, Matrix18d& D) {
  jointRotations(chain, d, q);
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
