#pragma once
// The dynamics algorithms once, templated on the scalar type S: double for the engine's
// public functions (dynamics.hpp wraps these and validates inputs), a forward-mode dual
// number for exact derivatives (derivatives.hpp). Internal; no input checks here.

#include <cmath>
#include <type_traits>

#include "dynamics/joint_rotation.hpp"

namespace gs::detail {

template <class S>
using JointVector = Eigen::Matrix<S, kChainJoints, 1>;

/// Model constants (double) in the scalar S: a reference for double, so the double
/// instantiation copies nothing; a converted copy for dual numbers.
template <class S, class M>
decltype(auto) as(const M& m) {
  if constexpr (std::is_same_v<S, double>) {
    return (m);
  } else {
    return m.template cast<S>().eval();
  }
}

/// R_{k-1,k}(q_k) for every joint, sin/cos computed once.
template <class S>
void jointRotationsT(const StanceChain& chain, ChainDataT<S>& d, const JointVector<S>& q) {
  using std::cos;
  using std::sin;
  for (int k = 1; k <= kChainJoints; ++k) {
    const ChainJoint& j = chain.joints()[k - 1];
    const S c = cos(q[k - 1]);
    S s = sin(q[k - 1]);
    if (j.axis_kind == AxisKind::NegX || j.axis_kind == AxisKind::NegY ||
        j.axis_kind == AxisKind::NegZ) {
      s = -s;  // Rot(-e, q) = Rot(e, -q)
    }
    d.cos_q[k] = c;
    d.sin_q[k] = s;
    Matrix3T<S> Rj;
    const S one(1.0), zero(0.0);
    switch (j.axis_kind) {
      case AxisKind::PosX:
      case AxisKind::NegX: Rj << one, zero, zero, zero, c, -s, zero, s, c; break;
      case AxisKind::PosY:
      case AxisKind::NegY: Rj << c, zero, s, zero, one, zero, -s, zero, c; break;
      case AxisKind::PosZ:
      case AxisKind::NegZ: Rj << c, -s, zero, s, c, zero, zero, zero, one; break;
      case AxisKind::General: {
        // Rodrigues: R = I + sin q [a]x + (1 − cos q) [a]x²
        const Eigen::Vector3d& a = j.axis;
        Eigen::Matrix3d K;
        K << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
        Rj =
            Eigen::Matrix3d::Identity().cast<S>() + K.cast<S>() * s + (K * K).cast<S>() * (one - c);
        break;
      }
    }
    d.R_prev[k] =
        j.fixed_rotation_is_identity ? Rj : Matrix3T<S>(j.X_prev_zero.R_AB.cast<S>() * Rj);
  }
}

/// Poses of bodies 0…12 and the swing sole (13) in S, at the rotations already in d.
template <class S>
void forwardKinematicsPassT(const StanceChain& chain, ChainDataT<S>& d) {
  d.X_S_body[0] = PoseT<S>{};
  for (int k = 1; k <= kChainJoints; ++k) {
    const PoseT<S> X_prev_k{d.R_prev[k], chain.joints()[k - 1].X_prev_zero.p_AB.cast<S>()};
    d.X_S_body[k] = d.X_S_body[k - 1] * X_prev_k;
  }
  const Pose& X = chain.X_swingfoot_swingsole();
  d.X_S_body[kSwingSoleFrame] =
      d.X_S_body[kSwingFootBody] * PoseT<S>{X.R_AB.cast<S>(), X.p_AB.cast<S>()};
}

/// Newton–Euler forward and backward passes (paper eqs. 2–10) at the rotations in d, with
/// base angular velocity w0, angular acceleration wd0, origin acceleration vd0 (in S).
template <class S>
void passesT(const StanceChain& chain, ChainDataT<S>& d, const JointVector<S>& qd,
             const JointVector<S>& qdd, const Vector3T<S>& w0, const Vector3T<S>& wd0,
             const Vector3T<S>& vd0) {
  using Vec3 = Vector3T<S>;
  const auto& bodies = chain.bodies();
  const auto& joints = chain.joints();
  d.w_B_radps[0] = w0;
  d.wd_B_radps2[0] = wd0;
  d.vd_B_mps2[0] = vd0;
  // Total inertial force and moment of body k about its origin (eqs. 6 and 8), kept in f, n.
  auto inertial = [&](int k) {
    const ChainBody& b = bodies[k];
    const auto& ms = as<S>(b.ms_B_kgm);
    const auto& J = as<S>(b.J_B_kgm2);
    const Vec3& w = d.w_B_radps[k];
    const Vec3& wd = d.wd_B_radps2[k];
    const Vec3& vd = d.vd_B_mps2[k];
    // F = M vd + wd × MS + w × (w × MS)
    d.f_B_N[k] = S(b.mass_kg) * vd + wd.cross(ms) + w.cross(Vec3(w.cross(ms)));
    // M = J wd + w × (J w) + MS × vd
    d.n_B_Nm[k] = J * wd + w.cross(Vec3(J * w)) + ms.cross(vd);
  };
  inertial(0);
  for (int k = 1; k <= kChainJoints; ++k) {
    const ChainJoint& j = joints[k - 1];
    const auto& p = as<S>(j.X_prev_zero.p_AB);  // origin of k in k-1
    const auto& a = as<S>(j.axis);
    const Vec3 qa = qd[k - 1] * a;
    const Vec3 w_in = rotT(j, d, k, d.w_B_radps[k - 1]);
    // ω_k = R^T ω_{k-1} + qd a                                          (eq. 2)
    d.w_B_radps[k] = w_in + qa;
    // ω̇_k = R^T ω̇_{k-1} + qdd a + (R^T ω_{k-1}) × qd a                  (eq. 4)
    d.wd_B_radps2[k] = rotT(j, d, k, d.wd_B_radps2[k - 1]) + qdd[k - 1] * a + w_in.cross(qa);
    // V̇_k = R^T (V̇_{k-1} + ω̇_{k-1} × P + ω_{k-1} × (ω_{k-1} × P))        (eq. 5, U P)
    const Vec3& wp = d.w_B_radps[k - 1];
    d.vd_B_mps2[k] = rotT(
        j, d, k,
        Vec3(d.vd_B_mps2[k - 1] + d.wd_B_radps2[k - 1].cross(p) + wp.cross(Vec3(wp.cross(p)))));
    inertial(k);
  }
  // Backward (eqs. 7–9): f_k += R_{k+1} f_{k+1};
  //                     n_k += R_{k+1} n_{k+1} + P_{k+1} × R_{k+1} f_{k+1}
  for (int k = kChainJoints; k >= 1; --k) {
    const ChainJoint& j = joints[k - 1];
    d.torque_Nm[k - 1] = d.n_B_Nm[k].dot(as<S>(j.axis));  // Γ_k = n_k · a_k   (eq. 10)
    const Vec3 f_prev = rot(j, d, k, d.f_B_N[k]);
    d.f_B_N[k - 1] += f_prev;
    d.n_B_Nm[k - 1] += rot(j, d, k, d.n_B_Nm[k]) + as<S>(j.X_prev_zero.p_AB).cross(f_prev);
  }
  d.ground.force_S_N = d.f_B_N[0];
  d.ground.moment_S_Nm = d.n_B_Nm[0];
}

template <class S>
Matrix3T<S> skewT(const Vector3T<S>& v) {
  Matrix3T<S> m;
  m << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return m;
}

/// The 18x18 D by the composite-rigid-body algorithm in S, at the poses already in d.
template <class S>
void inertiaMatrixPassT(const StanceChain& chain, ChainDataT<S>& d, Eigen::Matrix<S, 18, 18>& D) {
  using Vec3 = Vector3T<S>;
  using Mat3 = Matrix3T<S>;
  const Mat3 I3 = Mat3::Identity();
  // Composite bodies k…12, accumulated from the swing foot: mass, first moment h = Σ m c,
  // inertia about the S origin I_O = Σ (R I_com R^T + m ([c]^T [c])).
  for (int k = kChainBodies - 1; k >= 0; --k) {
    const ChainBody& b = chain.bodies()[k];
    const PoseT<S>& X = d.X_S_body[k];
    const Vec3 c = X * Vec3(b.p_B_com_m.cast<S>());
    const S m(b.mass_kg);
    const Mat3 I_O = X.R_AB * b.I_com_B_kgm2.cast<S>() * X.R_AB.transpose() +
                     m * (c.squaredNorm() * I3 - c * c.transpose());
    d.comp_mass_kg[k] = m;
    d.comp_h_S_kgm[k] = m * c;
    d.comp_I_S_kgm2[k] = I_O;
    if (k + 1 < kChainBodies) {
      d.comp_mass_kg[k] += d.comp_mass_kg[k + 1];
      d.comp_h_S_kgm[k] += d.comp_h_S_kgm[k + 1];
      d.comp_I_S_kgm2[k] += d.comp_I_S_kgm2[k + 1];
    }
  }
  // Base block: the spatial inertia of the whole robot at the S origin.
  const Mat3 H = skewT<S>(d.comp_h_S_kgm[0]);
  D.template block<3, 3>(0, 0) = d.comp_mass_kg[0] * I3;
  D.template block<3, 3>(0, 3) = -H;
  D.template block<3, 3>(3, 0) = H;
  D.template block<3, 3>(3, 3) =
      S(0.5) * (d.comp_I_S_kgm2[0] + d.comp_I_S_kgm2[0].transpose());  // exact symmetry
  for (int k = 1; k <= kChainJoints; ++k) {
    const Vec3 a = d.X_S_body[k].R_AB * chain.joints()[k - 1].axis.cast<S>();
    d.motion_S[k] << d.X_S_body[k].p_AB.cross(a), a;  // s_k = [p × a; a]
  }
  for (int j = 1; j <= kChainJoints; ++j) {
    const Vec3 v = d.motion_S[j].template head<3>();
    const Vec3 w = d.motion_S[j].template tail<3>();
    const Vec3& h = d.comp_h_S_kgm[j];
    // F_j = I^c_j s_j: momentum of the composite j…12 moving with joint j alone.
    Eigen::Matrix<S, 6, 1> F;
    F << d.comp_mass_kg[j] * v - h.cross(w), h.cross(v) + d.comp_I_S_kgm2[j] * w;
    D.template block<6, 1>(0, 5 + j) = F;
    D.template block<1, 6>(5 + j, 0) = F.transpose();
    for (int i = 1; i <= j; ++i) {
      const S Dij = d.motion_S[i].dot(F);  // D_ij = s_i^T I^c_j s_j, i <= j
      D(5 + i, 5 + j) = Dij;
      D(5 + j, 5 + i) = Dij;
    }
  }
}

/// 6x12 swing-sole Jacobian in S at the poses already in d.
template <class S>
Eigen::Matrix<S, 6, kChainJoints> swingSoleJacobianT(const StanceChain& chain,
                                                     const ChainDataT<S>& d) {
  Eigen::Matrix<S, 6, kChainJoints> J;
  const Vector3T<S>& p_sole = d.X_S_body[kSwingSoleFrame].p_AB;
  for (int k = 1; k <= kChainJoints; ++k) {
    const Vector3T<S> a_S = d.X_S_body[k].R_AB * chain.joints()[k - 1].axis.cast<S>();
    J.col(k - 1) << a_S.cross(Vector3T<S>(p_sole - d.X_S_body[k].p_AB)), a_S;
  }
  return J;
}

}  // namespace gs::detail
