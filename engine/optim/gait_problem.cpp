#include "optim/gait_problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dynamics/gradient_clones.hpp"
#include "optim/constraints/families.hpp"

namespace gs {
namespace {

using Eigen::RowVectorXd;
constexpr int J = kChainJoints;

void requirePositive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(v) +
                                "; it must be positive and finite");
  }
}
void requireNonNegative(double v, const char* what) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(v) +
                                "; it must be finite and >= 0");
  }
}

/// The chain rule at one sample (see evaluate()): rows 0–4 and 6–17 of dY (row-major, np
/// columns; row 5, M_z, is read by no constraint and not written) from the row-major 18x12
/// partials A, B, C of [F; M; τ] with respect to q, qd, qdd and the sample's spline weights
/// (n + 3 each). Row by row, with m_r the row of M_r = w_q,r A + w_qd,r B + w_qdd,r C:
///   [m_1 … m_{n−1} | m_{n+2} + m_{n+1} Vd | (m_0 + m_n E) Q0 + m_{n+1} Vp]
/// Vd 12x12 and QV = [Q0; Vp] 24x8 (column 7 zero) row-major; sigma: the signs of the
/// anti-diagonal E, so (m E)_l = σ_{11−l} m_{11−l}.
GS_GRADIENT_CLONES void chainRuleSample(const double* __restrict A, const double* __restrict B,
                                        const double* __restrict C, const double* __restrict wq,
                                        const double* __restrict wqd, const double* __restrict wqdd,
                                        int n, const double* __restrict Vd,
                                        const double* __restrict QV, const double* __restrict sigma,
                                        double* __restrict dY, int np) {
  using simd::V4;
  for (int row = 0; row < 18; ++row) {
    if (row == 5) continue;
    V4 a[3], b[3], c[3];  // the row of A, B, C: 12 = 3 x 4 doubles
    for (int v = 0; v < 3; ++v) {
      GS_LOAD4(a[v], A + J * row + 4 * v);
      GS_LOAD4(b[v], B + J * row + 4 * v);
      GS_LOAD4(c[v], C + J * row + 4 * v);
    }
    double* y = dY + np * row;
    for (int m = 0; m < n - 1; ++m) {  // intermediate configurations: m_{1+m} itself
      const double x = wq[1 + m], xd = wqd[1 + m], xdd = wqdd[1 + m];
      for (int v = 0; v < 3; ++v) {
        const V4 r = x * a[v] + xd * b[v] + xdd * c[v];
        GS_STORE4(y + J * m + 4 * v, r);
      }
    }
    V4 t[3];
    double m0[J], mn[J], mqd0[J];
    for (int v = 0; v < 3; ++v) {
      const V4 r0 = wq[0] * a[v] + wqd[0] * b[v] + wqdd[0] * c[v];
      const V4 rn = wq[n] * a[v] + wqd[n] * b[v] + wqdd[n] * c[v];
      const V4 rqd0 = wq[n + 1] * a[v] + wqd[n + 1] * b[v] + wqdd[n + 1] * c[v];
      t[v] = wq[n + 2] * a[v] + wqd[n + 2] * b[v] + wqdd[n + 2] * c[v];
      GS_STORE4(m0 + 4 * v, r0);
      GS_STORE4(mn + 4 * v, rn);
      GS_STORE4(mqd0 + 4 * v, rqd0);
    }
    for (int k = 0; k < J; ++k) {  // qdT: m_{n+2} + m_{n+1} Vd
      for (int v = 0; v < 3; ++v) {
        V4 vd;
        GS_LOAD4(vd, Vd + J * k + 4 * v);
        t[v] += mqd0[k] * vd;
      }
    }
    for (int v = 0; v < 3; ++v) GS_STORE4(y + J * (n - 1) + 4 * v, t[v]);
    double mq0[J];
    for (int l = 0; l < J; ++l) mq0[l] = m0[l] + sigma[J - 1 - l] * mn[J - 1 - l];
    V4 p0 = {}, p1 = {};
    for (int k = 0; k < J; ++k) {  // pose: (m_0 + m_n E) Q0 + m_{n+1} Vp
      V4 q0, q1, v0, v1;
      GS_LOAD4(q0, QV + 8 * k);
      GS_LOAD4(q1, QV + 8 * k + 4);
      GS_LOAD4(v0, QV + 8 * (J + k));
      GS_LOAD4(v1, QV + 8 * (J + k) + 4);
      p0 += mq0[k] * q0 + mqd0[k] * v0;
      p1 += mq0[k] * q1 + mqd0[k] * v1;
    }
    GS_STORE4(y + J * n, p0);
    __builtin_memcpy(y + J * n + 4, &p1, 3 * sizeof(double));  // 7 pose columns
  }
}

/// The swing sole's rows [v_y; v_z; ω] per P (dL, 5 x np row-major) from those rows L (5x12) of
/// its Jacobian: L w_{1+m} for the intermediate configurations, L bq for [qdT | pose]
/// (bq 12x19 row-major, see evaluate()).
GS_GRADIENT_CLONES void soleRows(const double* __restrict L, const double* __restrict wq, int n,
                                 const double* __restrict bq, double* __restrict dL, int np) {
  using simd::V4;
  const int o = J * (n - 1);
  for (int r = 0; r < 5; ++r) {
    const double* l = L + J * r;
    double* y = dL + np * r;
    for (int m = 0; m < n - 1; ++m) {
      for (int c = 0; c < J; ++c) y[J * m + c] = wq[1 + m] * l[c];
    }
    V4 s0 = {}, s1 = {}, s2 = {}, s3 = {};  // columns 0–15 of the 19
    double t0 = 0, t1 = 0, t2 = 0;          // 16–18
    for (int k = 0; k < J; ++k) {
      const double* b = bq + 19 * k;
      V4 b0, b1, b2, b3;
      GS_LOAD4(b0, b);
      GS_LOAD4(b1, b + 4);
      GS_LOAD4(b2, b + 8);
      GS_LOAD4(b3, b + 12);
      s0 += l[k] * b0;
      s1 += l[k] * b1;
      s2 += l[k] * b2;
      s3 += l[k] * b3;
      t0 += l[k] * b[16];
      t1 += l[k] * b[17];
      t2 += l[k] * b[18];
    }
    GS_STORE4(y + o, s0);
    GS_STORE4(y + o + 4, s1);
    GS_STORE4(y + o + 8, s2);
    GS_STORE4(y + o + 12, s3);
    y[o + 16] = t0;
    y[o + 17] = t1;
    y[o + 18] = t2;
  }
}

}  // namespace

std::string gaitTimingLimitError(const GaitTiming& t) {
  std::ostringstream m;
  if (!(t.step_duration_s >= kMinStepDuration_s && t.step_duration_s <= kMaxStepDuration_s)) {
    m << "timing.step_duration_s: " << t.step_duration_s << " s is out of range: expected "
      << kMinStepDuration_s << " to " << kMaxStepDuration_s << " s";
  } else if (t.segments < 1 || t.segments > kMaxSegments) {
    m << "timing.segments: " << t.segments << " is out of range: expected 1 to " << kMaxSegments;
  } else if (t.samples < 2 || t.samples > kMaxSamples) {
    m << "timing.samples: " << t.samples << " is out of range: expected 2 to " << kMaxSamples;
  } else {
    const long parameters = 12L * (t.segments - 1) + 19;
    if (t.samples * parameters > kMaxSamplesTimesParameters) {
      m << "timing.samples: " << t.samples << " samples with " << t.segments << " segments ("
        << parameters
        << " parameters) is too large a problem: samples x parameters must be at most "
        << kMaxSamplesTimesParameters << ", i.e. at most "
        << kMaxSamplesTimesParameters / parameters << " samples with " << t.segments
        << " segments (the solver's memory grows with the product; docs/file-formats.md)";
    }
  }
  return m.str();
}

double GaitEvaluation::maxViolation() const {
  double v = 0.0;
  if (!constraints.empty() || layout == nullptr) {
    for (const Constraint& c : constraints) v = std::max(v, -c.margin());
    return v;
  }
  const ConstraintLayout& l = *layout;
  for (Eigen::Index i = 0; i < constraint_values.size(); ++i)
    v = std::max(v, -l[i].margin(constraint_values[i]));
  return v;
}

GaitProblem::GaitProblem(const Model& model, const StanceChain& chain, const GaitProblemSettings& s,
                         const JointLimitSet& limits, const ConstraintFamilies& families)
    : chain_(chain),
      settings_(s),
      limits_(limits),
      param_(model, chain, s.timing),
      families_(families) {
  if (const std::string e = gaitTimingLimitError(s.timing); !e.empty())
    throw std::invalid_argument(e);
  requirePositive(s.contact.friction_coefficient, "contact.friction_coefficient");
  requirePositive(s.contact.sole_length_m, "contact.sole_length_m");
  requirePositive(s.contact.sole_width_m, "contact.sole_width_m");
  requirePositive(s.geometry.max_hip_ankle_distance_m, "geometry.max_hip_ankle_distance_m");
  requireNonNegative(s.geometry.min_lateral_gap_m, "geometry.min_lateral_gap_m");
  requireNonNegative(s.geometry.swing_clearance_m, "geometry.swing_clearance_m");
  requireNonNegative(s.geometry.min_normal_force_N, "geometry.min_normal_force_N");
  requireNonNegative(s.imposed_speed_mps, "imposed_speed_mps");
  for (int i = 0; i < kChainJoints; ++i) {
    const std::string j = chain.joints()[i].name;
    if (!(limits.lower_rad[i] <= limits.upper_rad[i]) || std::isnan(limits.lower_rad[i])) {
      throw std::invalid_argument(
          "joint '" + j + "': lower limit " + std::to_string(limits.lower_rad[i]) +
          " is not below upper limit " + std::to_string(limits.upper_rad[i]));
    }
    requirePositive(limits.velocity_radps[i], ("joint '" + j + "' velocity limit").c_str());
    requirePositive(limits.effort_Nm[i], ("joint '" + j + "' effort limit").c_str());
  }
  lateral_sign_ = swingSideSign(chain);
  weight_N_ = std::max(1e-9, chain.totalMass_kg() * chain.g_S_mps2().norm());
  impulse_Ns_ = weight_N_ * s.timing.step_duration_s / std::max(1, s.timing.samples - 1);
  buildLayout();
  // The chain rule applies E by its structure (gait/leg_exchange.hpp: anti-diagonal, signs σ).
  Matrix12d anti = Matrix12d::Zero();
  for (int i = 0; i < kChainJoints; ++i) anti(i, 11 - i) = param_.legExchange().signs()[i];
  if (param_.legExchange().E() != anti)
    throw std::logic_error("GaitProblem: the leg exchange E is not anti-diagonal");
  const int N = s.timing.samples, nd = param_.spline().dataSize();
  w_q_.resize(nd, N);
  w_qd_.resize(nd, N);
  w_qdd_.resize(nd, N);
  RowVectorXd wq(nd), wqd(nd), wqdd(nd);
  for (int k = 0; k < N; ++k) {
    param_.spline().weights(param_.sampleTime_s(k), wq, wqd, wqdd);
    w_q_.col(k) = wq.transpose();
    w_qd_.col(k) = wqd.transpose();
    w_qdd_.col(k) = wqdd.transpose();
  }
}

FamilyContext GaitProblem::familyContext() const {
  const ContactSettings& c = settings_.contact;
  return {chain_,        settings_, limits_,     param_,
          lateral_sign_, weight_N_, impulse_Ns_, soleCorners_m(c.sole_length_m, c.sole_width_m)};
}

// The layout of constraint_family.hpp: sample by sample, the JointSample families joint by
// joint, the Sample families, the CornerSample families corner by corner; then the Step
// families. evaluate() hands each family its rows through placements_; the families write
// exactly the rows they declared (ConstraintFamilies.EveryDeclaredRowIsWritten, and RowBlock's
// bounds check in builds without NDEBUG).
void GaitProblem::buildLayout() {
  for (auto& v : by_scope_) v.clear();
  for (size_t f = 0; f < families_.size(); ++f) {
    if (!families_[f]) throw std::invalid_argument("GaitProblem: a constraint family is null");
    by_scope_[static_cast<int>(families_[f]->scope())].push_back(static_cast<int>(f));
  }
  const FamilyContext ctx = familyContext();
  auto layout = std::make_shared<ConstraintLayout>();
  ConstraintLayout& out = *layout;
  const int N = settings_.timing.samples, F = static_cast<int>(families_.size());
  out.reserve(61 * static_cast<size_t>(N) + 20);
  placements_.assign(static_cast<size_t>(N + 1) * F, Placement{});
  auto place = [&](int k, int f) -> Placement& {
    return placements_[static_cast<size_t>(k) * F + f];
  };
  // Rows per item, item by item (joints, corners): every item of a sample declares as many.
  auto itemGroup = [&](int k, const std::vector<int>& group, int items, auto subject) {
    const auto first = static_cast<Eigen::Index>(out.size());
    int stride = 0;
    for (int i = 0; i < items; ++i) {
      int offset = 0;
      for (int f : group) {
        RowDeclarations rows(families_[f]->name(), out, subject(i), k);
        families_[f]->declare(ctx, k, i, rows);
        Placement& p = place(k, f);
        if (i == 0) {
          p = {first + offset, 0, rows.count()};
        } else if (rows.count() != p.count) {
          throw std::logic_error(
              "GaitProblem: constraint family '" + std::string(families_[f]->name()) +
              "' declares a different number of rows for two items of one sample");
        }
        offset += rows.count();
      }
      if (i == 0) stride = offset;
    }
    for (int f : group) place(k, f).stride = stride;
  };
  // One item: sample k's rows (k = −1: the Step rows, placed at slot N).
  auto single = [&](int k, int f) {
    RowDeclarations rows(families_[f]->name(), out, std::string(), k);
    const auto first = static_cast<Eigen::Index>(out.size());
    families_[f]->declare(ctx, k, 0, rows);
    place(k < 0 ? N : k, f) = {first, rows.count(), rows.count()};
  };
  for (int k = 0; k < N; ++k) {
    itemGroup(k, by_scope_[static_cast<int>(FamilyScope::JointSample)], kChainJoints,
              [&](int i) { return chain_.joints()[i].name; });
    for (int f : by_scope_[static_cast<int>(FamilyScope::Sample)]) single(k, f);
    itemGroup(k, by_scope_[static_cast<int>(FamilyScope::CornerSample)], 4,
              [](int j) { return std::string(kSoleCornerNames[j]); });
  }
  for (int f : by_scope_[static_cast<int>(FamilyScope::Step)]) single(-1, f);
  layout_ = std::move(layout);
}

GaitEvaluation GaitProblem::evaluate(const Eigen::VectorXd& P, ChainData& d,
                                     const Vector12d* warm_ik) const {
  GaitEvaluation ev;
  evaluate(P, d, EvaluationOptions{}, ev, nullptr, warm_ik);
  return ev;
}

GaitEvaluation GaitProblem::evaluate(const Eigen::VectorXd& P, ChainData& d,
                                     DerivativeWorkspace& /*ws*/, GaitGradients& gradients,
                                     const Vector12d* warm_ik) const {
  GaitEvaluation ev;
  evaluate(P, d, EvaluationOptions{}, ev, &gradients, warm_ik);
  return ev;
}

void GaitProblem::evaluate(const Eigen::VectorXd& P, ChainData& d, const EvaluationOptions& options,
                           GaitEvaluation& ev, GaitGradients* grads,
                           const Vector12d* warm_ik) const {
  ev.step = param_.evaluate(P, d, warm_ik);
  const HalfStep& h = ev.step;
  const int N = static_cast<int>(h.t_s.size());
  const double Ts = settings_.timing.step_duration_s;
  const bool want = grads != nullptr;
  const int np = static_cast<int>(P.size());
  const int n = settings_.timing.segments;
  const int o_qdT = 12 * (n - 1), o_pose = 12 * n;
  const ConstraintLayout& layout = *layout_;
  const Eigen::Index nc = static_cast<Eigen::Index>(layout.size());
  const FamilyContext ctx = familyContext();
  const int F = static_cast<int>(families_.size());

  ev.layout = layout_;
  ev.constraint_values.resize(nc);
  ev.torque_Nm.resize(N);
  ev.ground.resize(N);
  ev.cop_S_m.resize(N);
  ev.constraints.clear();
  double* value = ev.constraint_values.data();
  GaitGradients::RowMajorMatrixXd* G = nullptr;
  if (want) {
    grads->dconstraints_dP.resize(nc, np);
    grads->dcost_dP.setZero(np);
    G = &grads->dconstraints_dP;
  }
  // Where family f writes at slot k (a sample, or N for the Step rows).
  auto block = [&](int k, int f) {
    const Placement& p = placements_[static_cast<size_t>(k) * F + f];
    const FamilyScope scope = families_[f]->scope();
    const int items = scope == FamilyScope::JointSample    ? kChainJoints
                      : scope == FamilyScope::CornerSample ? 4
                                                           : 1;
    return RowBlock{value + p.first, want ? G->row(p.first).data() : nullptr, p.stride, np, items,
                    p.count};
  };

  // --- Derivatives of the spline data [q0, q_int1 … q_int(n−1), qT, qd0, qdT] with respect to
  //     P = [q_int (12 (n−1)) | qdT (12) | pose (7)]: identities for the intermediate
  //     configurations and qdT, and four dense blocks:
  //       q0 = IK(pose):         Q0 = dq0/dpose (12x7)     qT = E q0:  QT = E Q0
  //       qd0 = E V⁺(qT, qdT):  Vp = E dV⁺/dq QT (12x7),  Vd = E dV⁺/dqd (12x12)
  const Matrix12d& E = param_.legExchange().E();
  Eigen::Matrix<double, 12, 7> Q0, QT, Vp;
  Matrix12d Vd;
  ImpactDerivatives impact_d;
  Eigen::Matrix<double, 1, kChainJoints> dstep_dqT;  // d = x of the swing sole at q(T_s)
  if (want) {
    Q0 = h.double_support.dq_dp;
    QT = E * Q0;
    impactDerivatives(chain_, d, h.qT, h.qdT, impact_d);  // leaves d at the kinematics of qT
    dstep_dqT = swingSoleJacobian_S(chain_, d).row(0);
    Vp = E * (impact_d.dVplus_dq.bottomRows<12>() * QT);
    Vd = E * impact_d.dVplus_dqd.bottomRows<12>();
  }
  // Per sample: (q, qd, qdd)(t_k) = W_k · data, so with M_r = w_q,r A + w_qd,r B + w_qdd,r C for
  // the partials A, B, C of an output with respect to q, qd, qdd, its gradient is
  //   [M_1 … M_{n−1} | M_{n+2} + M_{n+1} Vd | (M_0 + M_n E) Q0 + M_{n+1} Vp]   (QT = E Q0),
  // chainRuleSample(). The joint values and rates themselves (A = 1, or B = 1) have the blocks
  // w_r 1 for the intermediate configurations and dense ones for qdT and the pose: a 12x19
  // row-major [qdT | pose] block each (SampleData::bq, bqd), whose rows the joint families copy
  // into their gradient rows.
  using JointBlock = Eigen::Matrix<double, 12, 19, Eigen::RowMajor>;
  auto jointBlock = [&](const double* w, JointBlock& b) {
    b.leftCols<12>() = w[n + 1] * Vd;
    b.leftCols<12>().diagonal().array() += w[n + 2];
    b.rightCols<7>() = w[0] * Q0 + w[n] * QT + w[n + 1] * Vp;
  };
  Eigen::Matrix<double, 12, 12, Eigen::RowMajor> Vd_rm;
  Eigen::Matrix<double, 24, 8, Eigen::RowMajor> QV;  // [Q0; Vp], column 7 zero
  if (want) {
    Vd_rm = Vd;
    QV.setZero();
    QV.topLeftCorner<12, 7>() = Q0;
    QV.bottomLeftCorner<12, 7>() = Vp;
  }
  const Vector12d& sigma = param_.legExchange().signs();
  // Row-major: their rows are copied into gradient rows.
  Eigen::Matrix<double, 18, Eigen::Dynamic, Eigen::RowMajor> dY(18,
                                                                want ? np : 0);  // [F; M; τ] per P
  Eigen::Matrix<double, 5, Eigen::Dynamic, Eigen::RowMajor> dL(
      5, want ? np : 0);  // swing sole: [v_y; v_z; ω] per P
  JointBlock bq, bqd;     // of q(t_k) and qd(t_k)
  InverseDynamicsDerivatives id_d;
  const std::vector<int>* sample_scopes[3] = {
      &by_scope_[static_cast<int>(FamilyScope::JointSample)],
      &by_scope_[static_cast<int>(FamilyScope::Sample)],
      &by_scope_[static_cast<int>(FamilyScope::CornerSample)]};

  double integral = 0.0;  // J = (1/d) ∫ ΓᵀΓ dt, trapezoid rule on the uniform samples  (eq. 44)
  double integrand_prev = 0.0;
  for (int k = 0; k < N; ++k) {
    if (want) {
      // Values, poses and partials in one call; the values are inverseDynamics' bit for bit.
      inverseDynamicsDerivatives(chain_, d, h.q_rad[k], h.qd_radps[k], h.qdd_radps2[k], id_d);
      chainRuleSample(id_d.d_dq.data(), id_d.d_dqd.data(), id_d.d_dqdd.data(), w_q_.col(k).data(),
                      w_qd_.col(k).data(), w_qdd_.col(k).data(), n, Vd_rm.data(), QV.data(),
                      sigma.data(), dY.data(), np);
      jointBlock(w_q_.col(k).data(), bq);
      jointBlock(w_qd_.col(k).data(), bqd);
      // The swing sole: dp = (J_v − [R c]× J_ω) dq = dv − (R c) × dw; rows v_y, v_z, ω of J dq.
      const Eigen::Matrix<double, 5, 12, Eigen::RowMajor> L =
          swingSoleJacobian_S(chain_, d).bottomRows<5>();
      soleRows(L.data(), w_q_.col(k).data(), n, bq.data(), dL.data(), np);
    } else {
      inverseDynamics(chain_, d, h.q_rad[k], h.qd_radps[k], h.qdd_radps2[k]);
      forwardKinematicsFromRotations(chain_, d);  // the same q: reuse its joint rotations
    }
    const Vector12d tau = d.torque_Nm;
    const GroundWrench w = d.ground;
    ev.torque_Nm[k] = tau;
    ev.ground[k] = w;
    const double integrand = tau.squaredNorm();
    if (k > 0) integral += 0.5 * (integrand_prev + integrand) * (h.t_s[k] - h.t_s[k - 1]);
    integrand_prev = integrand;
    const double fz = w.force_S_N.z(), fz_safe = std::max(fz, 1e-9);
    ev.cop_S_m[k] = fz > 0
                        ? Eigen::Vector2d(-w.moment_S_Nm.y() / fz_safe, w.moment_S_Nm.x() / fz_safe)
                        : Eigen::Vector2d::Constant(std::nan(""));

    SampleData sample;
    sample.k = k;
    sample.samples = N;
    sample.t_s = h.t_s[k];
    sample.q_rad = &h.q_rad[k];
    sample.qd_radps = &h.qd_radps[k];
    sample.torque_Nm = &tau;
    sample.ground = &w;
    sample.X_S_sole = &d.X_S_body[kSwingSoleFrame];
    sample.segments = n;
    sample.np = np;
    if (want) {
      sample.dY = dY.data();
      sample.dL = dL.data();
      sample.bq = bq.data();
      sample.bqd = bqd.data();
      sample.wq = w_q_.col(k).data();
      sample.wqd = w_qd_.col(k).data();
    }
    for (const std::vector<int>* scope : sample_scopes) {
      for (int f : *scope) {
        if (placements_[static_cast<size_t>(k) * F + f].count == 0) continue;
        families_[f]->evaluateSample(ctx, sample, block(k, f));
      }
    }
    if (want) {
      const double wt = (k == 0 || k == N - 1 ? 0.5 : 1.0) * Ts / (N - 1);  // trapezoid weight
      const Vector12d c_tau = (wt * 2.0) * tau;  // dJ·d = Σ 2 w_k τ_kᵀ dτ_k
      constraints::accumulateRows12(dY.row(6).data(), np, c_tau.data(), grads->dcost_dP.data(), np);
    }
  }
  ev.torque_integral_N2m2s = integral;

  const double dstep = h.half_step_length_m;
  Eigen::Matrix<double, 1, 7> dstep_dpose;
  if (want) dstep_dpose = dstep_dqT * QT;  // dd = J_v,x(q_T) dq_T
  const double dclip = std::max(dstep, 1e-3);
  ev.cost_J = integral / dclip;
  if (want) {  // J = I / d
    grads->dcost_dP /= dclip;
    if (dstep > 1e-3)
      grads->dcost_dP.segment<7>(o_pose) -= integral / (dstep * dstep) * dstep_dpose;
  }

  // The half step's rows: the double support at t = 0 (kinematics at q0), the impact at T_s.
  forwardKinematics(chain_, d, h.q0);
  Eigen::Matrix<double, 6, 7> dI_pose;
  Eigen::Matrix<double, 18, 7> dV_pose;
  StepData step;
  step.step = &h;
  step.at_q0 = &d;
  step.np = np;
  step.o_qdT = o_qdT;
  step.o_pose = o_pose;
  if (want) {
    dI_pose = impact_d.dimpulse_dq * QT;
    dV_pose = impact_d.dVplus_dq * QT;
    step.Q0 = &Q0;
    step.dstep_dpose = &dstep_dpose;
    step.impact = &impact_d;
    step.dimpulse_dpose = &dI_pose;
    step.dVplus_dpose = &dV_pose;
  }
  for (int f : by_scope_[static_cast<int>(FamilyScope::Step)]) {
    if (placements_[static_cast<size_t>(N) * F + f].count == 0) continue;
    families_[f]->evaluateStep(ctx, step, block(N, f));
  }
  if (options.named_constraints) {
    ev.constraints.reserve(layout.size());
    for (Eigen::Index r = 0; r < nc; ++r) {
      const ConstraintInfo& info = layout[r];
      ev.constraints.push_back({info.family, info.name, value[r], info.bound, info.sense});
    }
  }
}

}  // namespace gs
