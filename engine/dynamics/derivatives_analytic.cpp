// Analytic derivatives of the inverse dynamics and of the impact (derivatives.hpp).
//
// The Newton–Euler recursion is rewritten here with spatial vectors expressed in S at the S
// origin, in the V ordering: motions [linear; angular] (the velocity of the body point at the
// S origin, the angular velocity) and forces [force; moment about the S origin]. With S_j the
// motion of joint j ([p_j × a_j; a_j]), v_k and a_k the spatial velocity and acceleration of
// body k (a_0 the stance foot's: −g for a fixed foot), I_k its spatial inertia in S:
//   v_k = v_{k−1} + S_k qd_k,   a_k = a_{k−1} + S_k qdd_k + v_k × S_k qd_k,
//   f_k = I_k a_k + v_k ×* I_k v_k,   F_k = Σ_{l≥k} f_l,   τ_k = S_kᵀ F_k,   W = F_0.
// A change of q_j rotates everything beyond joint j about S_j (∂S_k = S_j × S_k,
// ∂I_k = S_j ×* I_k − I_k S_j ×, for k ≥ j), which gives, with composite (k…12) sums
// I^c, F and M^c = Σ (İ_l + (I_l v_l) ⊼), where İ = v ×* I − I v× and x ×* μ = (μ⊼) x:
//   ψ_j = v_{j−1} × S_j (= v_j × S_j),   φ_j = ψ_j × v_{j−1} + S_j × a_{j−1},
//   ∂F_k/∂q_j  = S_j ×* F_k + M^c_k ψ_j − I^c_k φ_j           (k ≥ j)
//   ∂F_k/∂qd_j = M^c_k S_j + 2 I^c_k ψ_j                      (k ≥ j)
// and for τ_i the rotation of S_i cancels S_j ×* F_i, so with r_i = M^cᵀ_i S_i, s_i = I^c_i S_i:
//   i ≥ j:  ∂τ_i/∂q_j = r_i·ψ_j − s_i·φ_j,   ∂τ_i/∂qd_j = r_i·S_j + 2 s_i·ψ_j,   ∂τ_i/∂qdd_j = s_i·S_j
//   i < j:  S_i· (the derivatives of F_j), since bodies i…j−1 do not move with q_j or qd_j;
//   and ∂W/∂q_j, ∂W/∂qd_j are those of F_j for the same reason.
// These are the closed forms of Carpentier & Mansard, "Analytical derivatives of rigid body
// dynamics algorithms" (RSS 2018), specialised to a chain; the dual-number versions in
// derivatives.cpp are their oracle (tests/test_derivatives.cpp).

#include <algorithm>
#include <array>

#include "dynamics/derivatives.hpp"
#include "dynamics/gradient_clones.hpp"
#include "dynamics/impact_kernel.hpp"

namespace gs {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Matrix18x12d = Eigen::Matrix<double, 18, kChainJoints>;
using RowMatrix18x12d = InverseDynamicsDerivatives::Matrix18x12;

/// A spatial motion [lin; ang] or force [force; moment about the S origin], in S. Two 3-vectors
/// rather than one Eigen 6-vector: the cross products work on the halves, and split halves
/// compile to far fewer instructions (measured: 1.8 µs against 3.3 µs for rneaPartials).
struct Spatial {
  Vector3d lin = Vector3d::Zero();
  Vector3d ang = Vector3d::Zero();
  Vector6d stacked() const {
    Vector6d r;
    r << lin, ang;
    return r;
  }
};
inline Spatial operator+(const Spatial& x, const Spatial& y) { return {x.lin + y.lin, x.ang + y.ang}; }
inline Spatial operator-(const Spatial& x, const Spatial& y) { return {x.lin - y.lin, x.ang - y.ang}; }
inline Spatial operator*(double s, const Spatial& x) { return {s * x.lin, s * x.ang}; }
inline double dot(const Spatial& x, const Spatial& y) { return x.lin.dot(y.lin) + x.ang.dot(y.ang); }

/// m × n: a motion's cross product with a motion.
inline Spatial crossMotion(const Spatial& m, const Spatial& n) {
  return {m.ang.cross(n.lin) + m.lin.cross(n.ang), m.ang.cross(n.ang)};
}

/// m ×* f: a motion's cross product with a force.
inline Spatial crossForce(const Spatial& m, const Spatial& f) {
  return {m.ang.cross(f.lin), m.ang.cross(f.ang) + m.lin.cross(f.lin)};
}

inline Matrix3d skew(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// A spatial inertia at the S origin: mass m, first moment h = m c and rotational inertia J
/// about the origin, all in S. Its time derivative İ has the same form with m = 0, so the
/// same type holds both.
struct SpatialInertia {
  double m = 0.0;
  Vector3d h = Vector3d::Zero();
  Matrix3d J = Matrix3d::Zero();

  Spatial operator*(const Spatial& x) const { return {m * x.lin - h.cross(x.ang), h.cross(x.lin) + J * x.ang}; }
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    J += o.J;
    return *this;
  }
};

/// İ = v ×* I − I v× for a body moving with spatial velocity v: ḣ = m v_lin + ω × h,
/// J̇ = Y + Yᵀ with Y = [ω]× J − h v_linᵀ + (v_lin·h) 1.
SpatialInertia rate(const SpatialInertia& I, const Spatial& v) {
  SpatialInertia r;
  r.h = I.m * v.lin + v.ang.cross(I.h);
  Matrix3d Y = skew(v.ang) * I.J - I.h * v.lin.transpose();
  Y.diagonal().array() += v.lin.dot(I.h);
  r.J = Y + Y.transpose();
  return r;
}

/// Motion subspaces S_k of the joints (index 1…12) in S, at the poses in d.
std::array<Spatial, kChainBodies> jointMotions(const StanceChain& chain, const ChainData& d) {
  std::array<Spatial, kChainBodies> S;
  for (int k = 1; k <= kChainJoints; ++k) {
    const Vector3d a = d.X_S_body[k].R_AB * chain.joints()[k - 1].axis;
    S[k] = {d.X_S_body[k].p_AB.cross(a), a};
  }
  return S;
}

/// Joint j's spatial 6-vectors in SoA form: component c (0–2 linear, 3–5 angular) at [c][j − 1],
/// so that a loop over the joints runs over contiguous numbers.
using JointSoa = double[6][kChainJoints];
void toSoa(const std::array<Spatial, kChainBodies>& x, JointSoa& out) {
  for (int j = 1; j <= kChainJoints; ++j) {
    for (int c = 0; c < 3; ++c) {
      out[c][j - 1] = x[j].lin[c];
      out[3 + c][j - 1] = x[j].ang[c];
    }
  }
}

/// The torque rows (6–17) of the three row-major 18x12 partial matrices from the per-joint
/// vectors (JointSoa; i the row's joint, j the column's, both 0-based here):
///   j ≤ i:  ∂τ_i/∂q_j = r_i·ψ_j − s_i·φ_j,  ∂τ_i/∂qd_j = r_i·S_j + 2 s_i·ψ_j,  ∂τ_i/∂qdd_j = s_i·S_j
///   j > i:  S_i·∂F_j/∂q_j,  S_i·∂F_j/∂qd_j,  S_i·s_j (= s_j·S_i, D is symmetric).
/// Each row runs over its columns in blocks of four: one formula for a block wholly on one side
/// of the diagonal, both and a selection for the block that holds it; fixed-length loops that
/// vectorise (2 or 4 doubles a time, GS_GRADIENT_CLONES).
GS_GRADIENT_CLONES void torquePartials(const JointSoa& S, const JointSoa& psi, const JointSoa& phi, const JointSoa& r,
                                       const JointSoa& s, const JointSoa& dFq, const JointSoa& dFqd, double* dq,
                                       double* dqd, double* dqdd) {
  using simd::V4;
  for (int i = 0; i < kChainJoints; ++i) {
    double* row_q = dq + kChainJoints * (6 + i);
    double* row_qd = dqd + kChainJoints * (6 + i);
    double* row_qdd = dqdd + kChainJoints * (6 + i);
    for (int j0 = 0; j0 < kChainJoints; j0 += 4) {
      const bool lower = j0 <= i, upper = j0 + 3 > i;  // the block holds columns ≤ i / > i
      V4 a_q = {}, a_qd = {}, a_qdd = {}, b_q = {}, b_qd = {}, b_qdd = {};
      if (lower) {
        for (int c = 0; c < 6; ++c) {
          const double ri = r[c][i], si = s[c][i], si2 = 2.0 * s[c][i];
          V4 ps, ph, Sj;
          GS_LOAD4(ps, &psi[c][j0]);
          GS_LOAD4(ph, &phi[c][j0]);
          GS_LOAD4(Sj, &S[c][j0]);
          a_q += ri * ps - si * ph;
          a_qd += ri * Sj + si2 * ps;
          a_qdd += si * Sj;
        }
      }
      if (upper) {
        for (int c = 0; c < 6; ++c) {
          const double Si = S[c][i];
          V4 fq, fqd, sj;
          GS_LOAD4(fq, &dFq[c][j0]);
          GS_LOAD4(fqd, &dFqd[c][j0]);
          GS_LOAD4(sj, &s[c][j0]);
          b_q += Si * fq;
          b_qd += Si * fqd;
          b_qdd += Si * sj;
        }
      }
      if (!upper) {
        GS_STORE4(row_q + j0, a_q);
        GS_STORE4(row_qd + j0, a_qd);
        GS_STORE4(row_qdd + j0, a_qdd);
      } else if (!lower) {
        GS_STORE4(row_q + j0, b_q);
        GS_STORE4(row_qd + j0, b_qd);
        GS_STORE4(row_qdd + j0, b_qdd);
      } else {
        for (int l = 0; l < 4; ++l) {
          const bool below = j0 + l <= i;
          row_q[j0 + l] = below ? a_q[l] : b_q[l];
          row_qd[j0 + l] = below ? a_qd[l] : b_qd[l];
          row_qdd[j0 + l] = below ? a_qdd[l] : b_qdd[l];
        }
      }
    }
  }
}

/// The partial derivatives of [W; τ] of the recursion above with respect to q, qd and qdd,
/// at the poses already in d, with the stance foot at rest (v_0 = 0) and of spatial
/// acceleration a0, into `out` (row-major, as InverseDynamicsDerivatives).
struct Partials {
  RowMatrix18x12d &d_dq, &d_dqd, &d_dqdd;
};
void rneaPartials(const StanceChain& chain, const ChainData& d, const std::array<Spatial, kChainBodies>& S_in,
                  const Vector12d& qd, const Vector12d& qdd, const Spatial& a0, const Partials& out) {
  // A local copy: the compiler then knows that no store aliases an input. The recursion works
  // on locals only; `out` is written at the end, from the SoA arrays (an earlier version that
  // wrote through references as it went was about 30 % slower than one returning a fresh
  // local, which then cost a 5 kB copy per call).
  const std::array<Spatial, kChainBodies> S = S_in;
  std::array<Spatial, kChainBodies> v, acc, F, mu_c;
  std::array<SpatialInertia, kChainBodies> I_c, Idot_c;
  // Forward: velocities, accelerations, and each body's inertia, momentum, force and İ.
  for (int k = 0; k < kChainBodies; ++k) {
    if (k == 0) {
      v[0] = Spatial{};
      acc[0] = a0;
    } else {
      const Spatial vj = qd[k - 1] * S[k];
      v[k] = v[k - 1] + vj;
      acc[k] = acc[k - 1] + qdd[k - 1] * S[k] + crossMotion(v[k], vj);
    }
    const ChainBody& b = chain.bodies()[k];
    const Pose& X = d.X_S_body[k];
    const Vector3d c = X * b.p_B_com_m;
    SpatialInertia& I = I_c[k];
    I.m = b.mass_kg;
    I.h = b.mass_kg * c;
    I.J = X.R_AB * b.I_com_B_kgm2 * X.R_AB.transpose() + b.mass_kg * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
    mu_c[k] = I * v[k];
    F[k] = I * acc[k] + crossForce(v[k], mu_c[k]);
    Idot_c[k] = rate(I, v[k]);
  }
  // Backward: composites k…12.
  for (int k = kChainBodies - 2; k >= 0; --k) {
    I_c[k] += I_c[k + 1];
    Idot_c[k] += Idot_c[k + 1];
    mu_c[k] = mu_c[k] + mu_c[k + 1];
    F[k] = F[k] + F[k + 1];
  }
  // Per joint j: the derivatives of F_j (also W's), and r_j, s_j for the torques.
  std::array<Spatial, kChainBodies> psi, phi, r, s, dF_dq, dF_dqd;
  for (int j = 1; j <= kChainJoints; ++j) {
    psi[j] = crossMotion(v[j - 1], S[j]);
    phi[j] = crossMotion(psi[j], v[j - 1]) + crossMotion(S[j], acc[j - 1]);
    s[j] = I_c[j] * S[j];
    const Spatial IdS = Idot_c[j] * S[j], muS = crossForce(S[j], mu_c[j]);
    r[j] = IdS - muS;  // M^cᵀ S_j: İ is symmetric and μ⊼ skew
    dF_dq[j] = crossForce(S[j], F[j]) + Idot_c[j] * psi[j] + crossForce(psi[j], mu_c[j]) - I_c[j] * phi[j];
    dF_dqd[j] = IdS + muS + 2.0 * (I_c[j] * psi[j]);
  }
  // The wrench rows (0–5) are ∂F_1/∂(q_j, qd_j) and D's s_j: the SoA arrays themselves.
  JointSoa S_soa, psi_soa, phi_soa, r_soa, s_soa, dFq_soa, dFqd_soa;
  toSoa(S, S_soa);
  toSoa(psi, psi_soa);
  toSoa(phi, phi_soa);
  toSoa(r, r_soa);
  toSoa(s, s_soa);
  toSoa(dF_dq, dFq_soa);
  toSoa(dF_dqd, dFqd_soa);
  std::copy(&dFq_soa[0][0], &dFq_soa[0][0] + 6 * kChainJoints, out.d_dq.data());
  std::copy(&dFqd_soa[0][0], &dFqd_soa[0][0] + 6 * kChainJoints, out.d_dqd.data());
  std::copy(&s_soa[0][0], &s_soa[0][0] + 6 * kChainJoints, out.d_dqdd.data());
  torquePartials(S_soa, psi_soa, phi_soa, r_soa, s_soa, dFq_soa, dFqd_soa, out.d_dq.data(), out.d_dqd.data(),
                 out.d_dqdd.data());
}

}  // namespace

void inverseDynamicsDerivatives(const StanceChain& chain, ChainData& d, const Vector12d& q, const Vector12d& qd,
                                const Vector12d& qdd, InverseDynamicsDerivatives& out) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd, "qd");
  detail::requireFinite(chain, qdd, "qdd");
  // The values by the same calls as inverseDynamics and forwardKinematics (bit-identical).
  const Vector3d zero = Vector3d::Zero();
  detail::jointRotationsT(chain, d, q);
  detail::passesT<double>(chain, d, qd, qdd, zero, zero, -chain.g_S_mps2());
  detail::forwardKinematicsPassT(chain, d);
  out.value << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
  const Spatial a0{-chain.g_S_mps2(), zero};  // the fixed stance foot accelerates at −g (gravity folded in)
  rneaPartials(chain, d, jointMotions(chain, d), qd, qdd, a0, Partials{out.d_dq, out.d_dqd, out.d_dqdd});
}

// The impact solves D (V⁺ − V⁻) + D_f I = 0 and D_fᵀ V⁺ = 0 (the landing sole stops); I is the
// sole's impulse on the ground I_Rf. Differentiating at fixed V⁻ (for q):
//   [D  D_f; D_fᵀ 0] [∂V⁺; ∂I] = [−∂D (V⁺ − V⁻) − ∂D_f I;  −∂D_fᵀ V⁺]
// and for qd⁻ (∂V⁻ = e): ∂I = A⁻¹ D_fᵀ e, ∂V⁺ = e − D⁻¹ D_f ∂I, with A = D_fᵀ D⁻¹ D_f.
// ∂D x at fixed x = V⁺ − V⁻ is ∂/∂q of the recursion with zero velocity and accelerations x
// (D x is the inertial wrench and torques of the acceleration x). D_f = J_fᵀ with
// J_f V = T(p) (V_base + Σ S_k qd_k), p the landing sole's origin, T(p) y = [y_lin − p × y_ang; y_ang];
// so D_f I = [Ŵ; S_k·Ŵ] with Ŵ = Tᵀ I = [I_lin; I_ang + p × I_lin] (the impulse moved to the origin).
void impactDerivatives(const StanceChain& chain, ChainData& d, const Vector12d& q, const Vector12d& qd_minus,
                       ImpactDerivatives& out) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd_minus, "qd_minus");
  detail::ImpactSystemT<double> sys;
  const detail::ImpactT<double> r = detail::impactT(chain, d, q, qd_minus, sys);
  detail::requireSolvableImpact(chain, sys);
  out.V_plus = r.V_plus;
  out.impulse_S = r.impulse_S;

  // qd⁻
  const Eigen::Matrix<double, 6, kChainJoints> dI_dqd = sys.llt_A.solve(sys.D_f.bottomRows<kChainJoints>().transpose());
  out.dVplus_dqd = -sys.Dinv_Df * dI_dqd;
  out.dVplus_dqd.bottomRows<kChainJoints>().diagonal().array() += 1.0;
  out.dimpulse_dqd = -dI_dqd;

  // q
  const std::array<Spatial, kChainBodies> S = jointMotions(chain, d);
  const Vector18d dV = r.V_plus - sys.V_minus;
  RowMatrix18x12d dDx_dq, dDx_dqd, dDx_dqdd;  // only the first is used
  rneaPartials(chain, d, S, Vector12d::Zero(), dV.tail<kChainJoints>(), Spatial{dV.head<3>(), dV.segment<3>(3)},
               Partials{dDx_dq, dDx_dqd, dDx_dqdd});
  const Vector3d I_lin = sys.I_Rf.head<3>();
  const Vector3d p = d.X_S_body[13].p_AB;
  const Spatial W{I_lin, sys.I_Rf.tail<3>() + p.cross(I_lin)};
  // The landing sole's spatial velocity after impact, joint by joint: prefix[k] = V⁺_base + Σ_{l≤k} S_l qd⁺_l.
  std::array<Spatial, kChainBodies> prefix;
  prefix[0] = {r.V_plus.head<3>(), r.V_plus.segment<3>(3)};
  for (int k = 1; k <= kChainJoints; ++k) prefix[k] = prefix[k - 1] + r.V_plus[5 + k] * S[k];
  const Spatial& Vs = prefix[kChainJoints];
  Matrix18x12d B;                            // right-hand sides, first block
  Eigen::Matrix<double, 6, kChainJoints> C;  // second block
  for (int j = 1; j <= kChainJoints; ++j) {
    const Vector3d pdot = S[j].ang.cross(p - d.X_S_body[j].p_AB);  // ∂p/∂q_j
    const Spatial dW{Vector3d::Zero(), pdot.cross(I_lin)};
    const Spatial SjW = crossForce(S[j], W);
    Vector18d dDf_I;  // ∂(D_f I)/∂q_j: S_k (k > j) turns with the joint, Ŵ moves with p
    dDf_I.head<6>() = dW.stacked();
    for (int k = 1; k <= kChainJoints; ++k) dDf_I[5 + k] = dot(S[k], dW) - (k > j ? dot(S[k], SjW) : 0.0);
    B.col(j - 1) = -(dDx_dq.col(j - 1) + dDf_I);
    // ∂(J_f V⁺)/∂q_j = ∂T V_s + T ∂V_s, with ∂V_s = S_j × Σ_{k>j} S_k qd⁺_k; C holds its negative.
    const Spatial dVs = crossMotion(S[j], Vs - prefix[j]);
    C.col(j - 1) << pdot.cross(Vs.ang) - dVs.lin + p.cross(dVs.ang), -dVs.ang;
  }
  const Eigen::Matrix<double, 6, kChainJoints> dI_dq = sys.llt_A.solve(sys.Dinv_Df.transpose() * B - C);
  out.dVplus_dq = sys.llt_D.solve(B) - sys.Dinv_Df * dI_dq;
  out.dimpulse_dq = -dI_dq;
}

}  // namespace gs
