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
//   i ≥ j:  ∂τ_i/∂q_j = r_i·ψ_j − s_i·φ_j,   ∂τ_i/∂qd_j = r_i·S_j + 2 s_i·ψ_j,
//           ∂τ_i/∂qdd_j = s_i·S_j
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
#include "dynamics/lanes.hpp"

namespace gs {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Matrix18x12d = Eigen::Matrix<double, 18, kChainJoints>;
using RowMatrix18x12d = InverseDynamicsDerivatives::Matrix18x12;

/// A spatial motion [lin; ang] or force [force; moment about the S origin], in S, for the
/// impact's derivatives; rneaPartials runs on four lanes of the same algebra (lanes.hpp).
struct Spatial {
  Vector3d lin = Vector3d::Zero();
  Vector3d ang = Vector3d::Zero();
  Vector6d stacked() const {
    Vector6d r;
    r << lin, ang;
    return r;
  }
};
inline Spatial operator+(const Spatial& x, const Spatial& y) {
  return {x.lin + y.lin, x.ang + y.ang};
}
inline Spatial operator-(const Spatial& x, const Spatial& y) {
  return {x.lin - y.lin, x.ang - y.ang};
}
inline Spatial operator*(double s, const Spatial& x) {
  return {s * x.lin, s * x.ang};
}
inline double dot(const Spatial& x, const Spatial& y) {
  return x.lin.dot(y.lin) + x.ang.dot(y.ang);
}

/// m × n: a motion's cross product with a motion.
inline Spatial crossMotion(const Spatial& m, const Spatial& n) {
  return {m.ang.cross(n.lin) + m.lin.cross(n.ang), m.ang.cross(n.ang)};
}

/// m ×* f: a motion's cross product with a force.
inline Spatial crossForce(const Spatial& m, const Spatial& f) {
  return {m.ang.cross(f.lin), m.ang.cross(f.ang) + m.lin.cross(f.lin)};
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

/// The torque rows (6–17) of the three row-major 18x12 partial matrices from the per-joint
/// vectors (JointSoa; i the row's joint, j the column's, both 0-based here):
///   j ≤ i:  ∂τ_i/∂q_j = r_i·ψ_j − s_i·φ_j,  ∂τ_i/∂qd_j = r_i·S_j + 2 s_i·ψ_j,
///           ∂τ_i/∂qdd_j = s_i·S_j
///   j > i:  S_i·∂F_j/∂q_j,  S_i·∂F_j/∂qd_j,  S_i·s_j (= s_j·S_i, D is symmetric).
/// Each row runs over its columns in blocks of four: one formula for a block wholly on one side
/// of the diagonal, both and a selection for the block that holds it; fixed-length loops that
/// vectorise (2 or 4 doubles a time, GS_GRADIENT_CLONES).
GS_GRADIENT_CLONES void torquePartials(const JointSoa& S, const JointSoa& psi, const JointSoa& phi,
                                       const JointSoa& r, const JointSoa& s, const JointSoa& dFq,
                                       const JointSoa& dFqd, double* dq, double* dqd,
                                       double* dqdd) {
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

/// The recursion's per-body inputs in lanes (lanes.hpp): body k (0…12) at lane k, lanes 13–15
/// zero, so that every body loop runs in four blocks of four.
constexpr int kLanes = 16;
struct BodyLanes {
  double R[9][kLanes];     ///< R_S_k, entry (r, c) at row 3r + c
  double p[3][kLanes];     ///< origin of body k in S
  double m[1][kLanes];     ///< mass
  double com[3][kLanes];   ///< COM of body k in its own frame
  double Icom[6][kLanes];  ///< inertia about the COM in body axes: xx yy zz xy xz yz
  double S[6][kLanes];     ///< joint k's motion in S (zero for body 0)
  double qd[1][kLanes];    ///< joint k's rate (zero for body 0)
  double qdd[1][kLanes];   ///< joint k's acceleration (zero for body 0)
};

/// The per-joint vectors torquePartials reads, in JointSoa form.
struct JointLanes {
  JointSoa S, psi, phi, r, s, dFq, dFqd;
};

// Rows of the composite (k…12) quantities, one lane per body.
constexpr int kCompM = 0, kCompH = 1, kCompJ = 4, kCompHdot = 10, kCompJdot = 13, kCompMu = 19,
              kCompF = 25, kCompRows = 31;

/// The recursion of rneaPartials on lanes: the bodies' inertias, momenta, forces and İ four
/// bodies at a time, their composites, then ψ, φ, r, s, ∂F four joints at a time. The
/// velocity and acceleration prefix sums and the composite suffix sums stay scalar (each step
/// needs the one before).
GS_GRADIENT_CLONES void rneaLanes(const BodyLanes& in, const double (&a0)[6], JointLanes& out) {
  using namespace lanes;
  double v[6][kLanes] = {}, acc[6][kLanes] = {}, inc[6][kLanes];
  // v_k = v_{k−1} + S_k qd_k
  for (int k = 1; k < kChainBodies; ++k) {
    for (int c = 0; c < 6; ++c) v[c][k] = v[c][k - 1] + in.qd[0][k] * in.S[c][k];
  }
  // a_k = a_{k−1} + S_k qdd_k + v_k × S_k qd_k: the increments four bodies at a time, then the sum
  for (int k = 0; k < kLanes; k += 4) {
    const Sp S = loadSp(in.S, 0, k), vk = loadSp(v, 0, k);
    L1 qd, qdd;
    load(qd.v, in.qd, 0, k);
    load(qdd.v, in.qdd, 0, k);
    storeSp(inc, 0, k, qdd * S + crossMotion(vk, qd * S));
  }
  for (int c = 0; c < 6; ++c) acc[c][0] = a0[c];
  for (int k = 1; k < kChainBodies; ++k) {
    for (int c = 0; c < 6; ++c) acc[c][k] = acc[c][k - 1] + inc[c][k];
  }
  // Each body's spatial inertia I_k in S, momentum I_k v_k, force I_k a_k + v_k ×* I_k v_k,
  // and İ_k.
  double comp[kCompRows][kLanes];
  for (int k = 0; k < kLanes; k += 4) {
    const V3 R0 = load3(in.R, 0, k), R1 = load3(in.R, 3, k), R2 = load3(in.R, 6, k);  // rows of R
    const V3 com = load3(in.com, 0, k);
    L1 m;
    load(m.v, in.m, 0, k);
    const V3 c = V3{dot(R0, com).v, dot(R1, com).v, dot(R2, com).v} + load3(in.p, 0, k);
    const V3 h = m * c;
    // J = R I_com Rᵀ + m (|c|² 1 − c cᵀ); row r of R I_com is (I_com R_r)ᵀ, I_com being symmetric
    const Sym3 Icom = loadSym3(in.Icom, 0, k);
    const V3 T0 = Icom * R0, T1 = Icom * R1, T2 = Icom * R2;
    const V4 cc = dot(c, c).v;
    Sym3 J;
    J.xx = dot(T0, R0).v + m.v * (cc - c.x * c.x);
    J.yy = dot(T1, R1).v + m.v * (cc - c.y * c.y);
    J.zz = dot(T2, R2).v + m.v * (cc - c.z * c.z);
    J.xy = dot(T0, R1).v - m.v * (c.x * c.y);
    J.xz = dot(T0, R2).v - m.v * (c.x * c.z);
    J.yz = dot(T1, R2).v - m.v * (c.y * c.z);
    const Inertia I{m.v, h, J};
    const Sp vk = loadSp(v, 0, k), ak = loadSp(acc, 0, k);
    const Sp mu = I * vk;
    const Sp F = I * ak + crossForce(vk, mu);
    // İ = v ×* I − I v×: ḣ = m v_lin + ω × h, J̇ = Y + Yᵀ with Y = [ω]× J − h v_linᵀ + (v_lin·h) 1;
    // W_c = ω × (column c of J) is column c of [ω]× J.
    const V3& w = vk.ang;
    const V3& vl = vk.lin;
    const V3 hdot = m * vl + cross(w, h);
    const V3 W0 = cross(w, V3{J.xx, J.xy, J.xz}), W1 = cross(w, V3{J.xy, J.yy, J.yz}),
             W2 = cross(w, V3{J.xz, J.yz, J.zz});
    const V4 vh = dot(vl, h).v;
    Sym3 Jdot;
    Jdot.xx = 2.0 * (W0.x - h.x * vl.x + vh);
    Jdot.yy = 2.0 * (W1.y - h.y * vl.y + vh);
    Jdot.zz = 2.0 * (W2.z - h.z * vl.z + vh);
    Jdot.xy = W1.x + W0.y - h.x * vl.y - h.y * vl.x;
    Jdot.xz = W2.x + W0.z - h.x * vl.z - h.z * vl.x;
    Jdot.yz = W2.y + W1.z - h.y * vl.z - h.z * vl.y;
    store(comp, kCompM, k, m.v);
    store3(comp, kCompH, k, h);
    storeSym3(comp, kCompJ, k, J);
    store3(comp, kCompHdot, k, hdot);
    storeSym3(comp, kCompJdot, k, Jdot);
    storeSp(comp, kCompMu, k, mu);
    storeSp(comp, kCompF, k, F);
  }
  // Composites k…12 (only k ≥ 1 are read).
  for (int k = kChainBodies - 2; k >= 1; --k) {
    for (int c = 0; c < kCompRows; ++c) comp[c][k] += comp[c][k + 1];
  }
  // Per joint j: the derivatives of F_j (also W's), and r_j, s_j for the torques; joint j at
  // lane j of the body rows and at column j − 1 of the outputs.
  for (int j = 1; j <= kChainJoints; j += 4) {
    const Sp S = loadSp(in.S, 0, j), vp = loadSp(v, 0, j - 1), ap = loadSp(acc, 0, j - 1);
    Inertia Ic;
    load(Ic.m, comp, kCompM, j);
    Ic.h = load3(comp, kCompH, j);
    Ic.J = loadSym3(comp, kCompJ, j);
    const V3 hdot = load3(comp, kCompHdot, j);
    const Sym3 Jdot = loadSym3(comp, kCompJdot, j);
    const Sp mu = loadSp(comp, kCompMu, j), F = loadSp(comp, kCompF, j);
    const Sp psi = crossMotion(vp, S);
    const Sp phi = crossMotion(psi, vp) + crossMotion(S, ap);
    const Sp IdS = rateTimes(hdot, Jdot, S), muS = crossForce(S, mu);
    storeSp(out.S, 0, j - 1, S);
    storeSp(out.psi, 0, j - 1, psi);
    storeSp(out.phi, 0, j - 1, phi);
    storeSp(out.s, 0, j - 1, Ic * S);
    storeSp(out.r, 0, j - 1, IdS - muS);  // M^cᵀ S_j: İ is symmetric and μ⊼ skew
    storeSp(out.dFq, 0, j - 1,
            crossForce(S, F) + rateTimes(hdot, Jdot, psi) + crossForce(psi, mu) - Ic * phi);
    storeSp(out.dFqd, 0, j - 1, IdS + muS + 2.0 * (Ic * psi));
  }
}

/// The partial derivatives of [W; τ] of the recursion above with respect to q, qd and qdd,
/// at the poses already in d, with the stance foot at rest (v_0 = 0) and of spatial
/// acceleration a0, into `out` (row-major, as InverseDynamicsDerivatives).
struct Partials {
  RowMatrix18x12d &d_dq, &d_dqd, &d_dqdd;
};
void rneaPartials(const StanceChain& chain, const ChainData& d,
                  const std::array<Spatial, kChainBodies>& S, const Vector12d& qd,
                  const Vector12d& qdd, const Spatial& a0, const Partials& out) {
  BodyLanes in;  // every lane is written below: lanes 13–15 zero, then the bodies
  auto pad = [](auto& rows) {
    for (auto& row : rows) std::fill(row + kChainBodies, row + kLanes, 0.0);
  };
  pad(in.R), pad(in.p), pad(in.m), pad(in.com), pad(in.Icom), pad(in.S), pad(in.qd), pad(in.qdd);
  for (int c = 0; c < 6; ++c) in.S[c][0] = 0.0;
  in.qd[0][0] = in.qdd[0][0] = 0.0;
  for (int k = 0; k < kChainBodies; ++k) {
    const Pose& X = d.X_S_body[k];
    const ChainBody& b = chain.bodies()[k];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) in.R[3 * r + c][k] = X.R_AB(r, c);
      in.p[r][k] = X.p_AB[r];
      in.com[r][k] = b.p_B_com_m[r];
    }
    in.m[0][k] = b.mass_kg;
    const Matrix3d& Ib = b.I_com_B_kgm2;
    const double sym[6] = {Ib(0, 0), Ib(1, 1), Ib(2, 2), Ib(0, 1), Ib(0, 2), Ib(1, 2)};
    for (int c = 0; c < 6; ++c) in.Icom[c][k] = sym[c];
    if (k >= 1) {
      for (int c = 0; c < 3; ++c) {
        in.S[c][k] = S[k].lin[c];
        in.S[3 + c][k] = S[k].ang[c];
      }
      in.qd[0][k] = qd[k - 1];
      in.qdd[0][k] = qdd[k - 1];
    }
  }
  const double a0_lanes[6] = {a0.lin.x(), a0.lin.y(), a0.lin.z(),
                              a0.ang.x(), a0.ang.y(), a0.ang.z()};
  JointLanes j;
  rneaLanes(in, a0_lanes, j);
  // The wrench rows (0–5) are ∂F_1/∂(q_j, qd_j) and D's s_j: the SoA arrays themselves.
  std::copy(&j.dFq[0][0], &j.dFq[0][0] + 6 * kChainJoints, out.d_dq.data());
  std::copy(&j.dFqd[0][0], &j.dFqd[0][0] + 6 * kChainJoints, out.d_dqd.data());
  std::copy(&j.s[0][0], &j.s[0][0] + 6 * kChainJoints, out.d_dqdd.data());
  torquePartials(j.S, j.psi, j.phi, j.r, j.s, j.dFq, j.dFqd, out.d_dq.data(), out.d_dqd.data(),
                 out.d_dqdd.data());
}
}  // namespace

void inverseDynamicsDerivatives(const StanceChain& chain, ChainData& d, const Vector12d& q,
                                const Vector12d& qd, const Vector12d& qdd,
                                InverseDynamicsDerivatives& out) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd, "qd");
  detail::requireFinite(chain, qdd, "qdd");
  // The values by the same calls as inverseDynamics and forwardKinematics (bit-identical).
  const Vector3d zero = Vector3d::Zero();
  detail::jointRotationsT(chain, d, q);
  detail::passesT<double>(chain, d, qd, qdd, zero, zero, -chain.g_S_mps2());
  detail::forwardKinematicsPassT(chain, d);
  out.value << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
  const Spatial a0{-chain.g_S_mps2(),
                   zero};  // the fixed stance foot accelerates at −g (gravity folded in)
  rneaPartials(chain, d, jointMotions(chain, d), qd, qdd, a0,
               Partials{out.d_dq, out.d_dqd, out.d_dqdd});
}

// The impact solves D (V⁺ − V⁻) + D_f I = 0 and D_fᵀ V⁺ = 0 (the landing sole stops); I is the
// sole's impulse on the ground I_Rf. Differentiating at fixed V⁻ (for q):
//   [D  D_f; D_fᵀ 0] [∂V⁺; ∂I] = [−∂D (V⁺ − V⁻) − ∂D_f I;  −∂D_fᵀ V⁺]
// and for qd⁻ (∂V⁻ = e): ∂I = A⁻¹ D_fᵀ e, ∂V⁺ = e − D⁻¹ D_f ∂I, with A = D_fᵀ D⁻¹ D_f.
// ∂D x at fixed x = V⁺ − V⁻ is ∂/∂q of the recursion with zero velocity and accelerations x
// (D x is the inertial wrench and torques of the acceleration x). D_f = J_fᵀ with
// J_f V = T(p) (V_base + Σ S_k qd_k), p the landing sole's origin,
// T(p) y = [y_lin − p × y_ang; y_ang]; so D_f I = [Ŵ; S_k·Ŵ] with
// Ŵ = Tᵀ I = [I_lin; I_ang + p × I_lin] (the impulse moved to the origin).
void impactDerivatives(const StanceChain& chain, ChainData& d, const Vector12d& q,
                       const Vector12d& qd_minus, ImpactDerivatives& out) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd_minus, "qd_minus");
  detail::ImpactSystemT<double> sys;
  const detail::ImpactT<double> r = detail::impactT(chain, d, q, qd_minus, sys);
  detail::requireSolvableImpact(chain, sys);
  out.V_plus = r.V_plus;
  out.impulse_S = r.impulse_S;

  // qd⁻
  const Eigen::Matrix<double, 6, kChainJoints> dI_dqd =
      sys.llt_A.solve(sys.D_f.bottomRows<kChainJoints>().transpose());
  out.dVplus_dqd = -sys.Dinv_Df * dI_dqd;
  out.dVplus_dqd.bottomRows<kChainJoints>().diagonal().array() += 1.0;
  out.dimpulse_dqd = -dI_dqd;

  // q
  const std::array<Spatial, kChainBodies> S = jointMotions(chain, d);
  const Vector18d dV = r.V_plus - sys.V_minus;
  RowMatrix18x12d dDx_dq, dDx_dqd, dDx_dqdd;  // only the first is used
  rneaPartials(chain, d, S, Vector12d::Zero(), dV.tail<kChainJoints>(),
               Spatial{dV.head<3>(), dV.segment<3>(3)}, Partials{dDx_dq, dDx_dqd, dDx_dqdd});
  const Vector3d I_lin = sys.I_Rf.head<3>();
  const Vector3d p = d.X_S_body[kSwingSoleFrame].p_AB;
  const Spatial W{I_lin, sys.I_Rf.tail<3>() + p.cross(I_lin)};
  // The landing sole's spatial velocity after impact, joint by joint:
  // prefix[k] = V⁺_base + Σ_{l≤k} S_l qd⁺_l.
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
    for (int k = 1; k <= kChainJoints; ++k)
      dDf_I[5 + k] = dot(S[k], dW) - (k > j ? dot(S[k], SjW) : 0.0);
    B.col(j - 1) = -(dDx_dq.col(j - 1) + dDf_I);
    // ∂(J_f V⁺)/∂q_j = ∂T V_s + T ∂V_s, with ∂V_s = S_j × Σ_{k>j} S_k qd⁺_k; C holds its negative.
    const Spatial dVs = crossMotion(S[j], Vs - prefix[j]);
    C.col(j - 1) << pdot.cross(Vs.ang) - dVs.lin + p.cross(dVs.ang), -dVs.ang;
  }
  const Eigen::Matrix<double, 6, kChainJoints> dI_dq =
      sys.llt_A.solve(sys.Dinv_Df.transpose() * B - C);
  out.dVplus_dq = sys.llt_D.solve(B) - sys.Dinv_Df * dI_dq;
  out.dimpulse_dq = -dI_dq;
}

}  // namespace gs
