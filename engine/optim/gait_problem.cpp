#include "optim/gait_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "dynamics/gradient_clones.hpp"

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

std::string at(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " t=%.3fs", t);
  return buf;
}

/// Corners of a sole of length L and width w in its own frame (origin at the toe middle).
std::array<Eigen::Vector3d, 4> soleCorners(double L, double w) {
  return {Eigen::Vector3d(0, w / 2, 0), Eigen::Vector3d(0, -w / 2, 0),
          Eigen::Vector3d(-L, w / 2, 0), Eigen::Vector3d(-L, -w / 2, 0)};
}
const char* kCornerNames[4] = {"toe left", "toe right", "heel left", "heel right"};

double sgn(double v) {
  return v >= 0 ? 1.0 : -1.0;
}

/// Swing-sole corners are bounded below by this profile, s = t / T_s.
double clearanceBound(const GeometricLimits& g, double s) {
  return g.swing_clearance_m * 4 * s * (1 - s);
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

/// The gradient rows of one sample's joint constraints, written in place: for joint i, rows
/// 4i … 4i + 3 of g (np columns each) are its torque (dY's row 6 + i times the sign of τ_i),
/// |qd_i| (sign sgn_qd[i]) and q_i twice (the range's lower and upper bound). A joint's value
/// and rate depend on the intermediate configurations only through their entry i (weights
/// w_{1+m}), and on qd(T_s) and the pose through row i of bq, bqd (12x19 row-major, [qdT | pose]).
GS_GRADIENT_CLONES void jointRows(const double* __restrict dY, const double* __restrict sgn_tau,
                                  const double* __restrict sgn_qd, const double* __restrict wq,
                                  const double* __restrict wqd, int n, const double* __restrict bq,
                                  const double* __restrict bqd, double* __restrict g, int np) {
  const int o = J * (n - 1);
  for (int i = 0; i < J; ++i) {
    double* gt = g + 4 * np * i;
    double* gv = gt + np;
    double* glo = gv + np;
    double* gup = glo + np;
    const double st = sgn_tau[i], sv = sgn_qd[i];
    const double* yt = dY + np * (6 + i);
    for (int l = 0; l < np; ++l) gt[l] = st * yt[l];
    for (int l = 0; l < o; ++l) gv[l] = glo[l] = gup[l] = 0.0;
    for (int m = 0; m < n - 1; ++m) {
      gv[J * m + i] = sv * wqd[1 + m];
      glo[J * m + i] = gup[J * m + i] = wq[1 + m];
    }
    for (int l = 0; l < 19; ++l) {
      gv[o + l] = sv * bqd[19 * i + l];
      glo[o + l] = gup[o + l] = bq[19 * i + l];
    }
  }
}

/// Gradient rows as linear combinations of source rows: dst row o (of `nout`, `dst_stride`
/// apart) = Σ_s coef[kSrc o + s] · src row s (of kSrc, `src_stride` apart), np columns each;
/// with `accumulate`, added to dst instead. The force, CoP and swing-sole corner rows of a
/// sample from 5 rows, the cost gradient from the 12 torque rows (evaluate()). Row by row,
/// each row's coefficients broadcast once.
template <int kSrc>
GS_GRADIENT_CLONES void combineRows(const double* __restrict src, int src_stride,
                                    const double* __restrict coef, int nout, double* __restrict dst,
                                    int dst_stride, int np, bool accumulate) {
  using simd::V4;
  const int np4 = np & ~3;
  for (int o = 0; o < nout; ++o) {
    const double* c = coef + kSrc * o;
    double* y = dst + dst_stride * o;
    for (int l = 0; l < np4; l += 4) {
      V4 sum;
      if (accumulate) {
        GS_LOAD4(sum, y + l);
      } else {
        sum = V4{};
      }
      for (int s = 0; s < kSrc; ++s) {
        V4 x;
        GS_LOAD4(x, src + src_stride * s + l);
        sum += c[s] * x;
      }
      GS_STORE4(y + l, sum);
    }
    for (int l = np4; l < np; ++l) {
      double sum = accumulate ? y[l] : 0.0;
      for (int s = 0; s < kSrc; ++s) sum += c[s] * src[src_stride * s + l];
      y[l] = sum;
    }
  }
}

/// The swing sole's rows [v_y; v_z; ω] per P (dL, 5 x np row-major) from those rows L (5x12) of
/// its Jacobian: L w_{1+m} for the intermediate configurations, L bq for [qdT | pose]
/// (bq 12x19 row-major, jointRows()).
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
                         const JointLimitSet& limits)
    : chain_(chain), settings_(s), limits_(limits), param_(model, chain, s.timing) {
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
  layout_ = buildLayout();
  lateral_sign_ = swingSideSign(chain);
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

// The order here is the order in which evaluate() writes the values; evaluate() checks the count.
std::shared_ptr<const ConstraintLayout> GaitProblem::buildLayout() const {
  auto layout = std::make_shared<ConstraintLayout>();
  ConstraintLayout& out = *layout;
  const int N = settings_.timing.samples;
  const double Ts = settings_.timing.step_duration_s;
  const ContactSettings& c = settings_.contact;
  const GeometricLimits& g = settings_.geometry;
  out.reserve(61 * static_cast<size_t>(N) + 20);
  auto add = [&](const char* family, std::string name, double bound, Sense sense) {
    out.push_back({family, std::move(name), bound, sense});
  };
  auto jn = [&](int i) { return chain_.joints()[i].name; };
  for (int k = 0; k < N; ++k) {
    const std::string t = at(param_.sampleTime_s(k));
    for (int i = 0; i < kChainJoints; ++i) {
      add("torque", "torque " + jn(i) + t, limits_.effort_Nm[i], Sense::AtMost);  // (25)
      add("joint_velocity", "velocity " + jn(i) + t, limits_.velocity_radps[i],
          Sense::AtMost);  // (26)
      add("joint_range", "range " + jn(i) + " lower" + t, limits_.lower_rad[i], Sense::AtLeast);
      add("joint_range", "range " + jn(i) + " upper" + t, limits_.upper_rad[i],
          Sense::AtMost);  // (27)
    }
    add("normal_force", "normal force" + t, g.min_normal_force_N, Sense::AtLeast);  // (34)
    add("friction_cone", "friction" + t, 0.0, Sense::AtMost);                       // (32)
    add("cop", "CoP x front" + t, 0.0, Sense::AtMost);                              // (37)
    add("cop", "CoP x heel" + t, -c.sole_length_m, Sense::AtLeast);
    add("cop", "CoP y" + t, c.sole_width_m / 2, Sense::AtMost);  // (36)
    for (int j = 0; j < 4; ++j) {
      add("lateral_separation", std::string("swing ") + kCornerNames[j] + " y" + t,
          c.sole_width_m / 2 + g.min_lateral_gap_m, Sense::AtLeast);  // (31), all along the swing
      if (k > 0 && k < N - 1) {
        add("swing_clearance", std::string("swing ") + kCornerNames[j] + " z" + t,
            clearanceBound(g, param_.sampleTime_s(k) / Ts), Sense::AtLeast);
      }
    }
  }
  add("half_step_length", "half-step length", 1e-3, Sense::AtLeast);
  if (settings_.imposed_speed_mps > 0)
    add("imposed_speed", "speed d/T_s", settings_.imposed_speed_mps, Sense::Equal);
  add("hip_ankle_distance", "stance hip-ankle distance", g.max_hip_ankle_distance_m,
      Sense::AtMost);  // (28)
  add("hip_ankle_distance", "rear hip-ankle distance", g.max_hip_ankle_distance_m, Sense::AtMost);
  add("impulse_normal", "impulse normal", 0.0, Sense::AtLeast);     // (35)
  add("impulse_friction", "impulse friction", 0.0, Sense::AtMost);  // (33)
  for (int j = 0; j < 4; ++j) {
    add("rear_foot_takeoff", std::string("rear ") + kCornerNames[j] + " vz after impact", 0.0,
        Sense::AtLeast);
  }
  return layout;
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
  const ContactSettings& c = settings_.contact;
  const auto corners = soleCorners(c.sole_length_m, c.sole_width_m);
  const bool want = grads != nullptr;
  const int np = static_cast<int>(P.size());
  const int n = settings_.timing.segments;
  const int o_qdT = 12 * (n - 1), o_pose = 12 * n;
  const ConstraintLayout& layout = *layout_;
  const Eigen::Index nc = static_cast<Eigen::Index>(layout.size());

  ev.layout = layout_;
  ev.constraint_values.resize(nc);
  ev.torque_Nm.resize(N);
  ev.ground.resize(N);
  ev.cop_S_m.resize(N);
  ev.constraints.clear();
  double* value = ev.constraint_values.data();
  Eigen::Index row = 0;  // the constraint being written, in layout order
  GaitGradients::RowMajorMatrixXd* G = nullptr;
  if (want) {
    grads->dconstraints_dP.resize(nc, np);
    grads->dcost_dP.setZero(np);
    G = &grads->dconstraints_dP;
  }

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
  // row-major [qdT | pose] block each, whose rows jointRows() copies into gradient rows.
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
  Vector12d sgn_tau, sgn_qd;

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

    const Eigen::Index joint_rows = row;
    for (int i = 0; i < kChainJoints; ++i) {
      const double qd_i = h.qd_radps[k][i];
      value[row++] = std::abs(tau[i]);  // (25)
      value[row++] = std::abs(qd_i);    // (26)
      value[row++] = h.q_rad[k][i];     // (27), lower and upper
      value[row++] = h.q_rad[k][i];
      sgn_tau[i] = sgn(tau[i]);
      sgn_qd[i] = sgn(qd_i);
    }
    if (want) {
      jointRows(dY.data(), sgn_tau.data(), sgn_qd.data(), w_q_.col(k).data(), w_qd_.col(k).data(),
                n, bq.data(), bqd.data(), G->row(joint_rows).data(), np);
    }
    const double fx = w.force_S_N.x(), fy = w.force_S_N.y(), fz = w.force_S_N.z();
    const double mx = w.moment_S_Nm.x(), my = w.moment_S_Nm.y();
    const Eigen::Index force_rows = row;
    value[row] = fz;  // (34)
    const double ft = std::hypot(fx, fy);
    value[++row] = ft - c.friction_coefficient * fz;  // (32)
    // CoP (36)–(37), with F_z kept off zero so that a lifted foot reads as violated.
    const double fz_safe = std::max(fz, 1e-9);
    const Eigen::Vector2d cop(-my / fz_safe, mx / fz_safe);
    ev.cop_S_m[k] = fz > 0 ? cop : Eigen::Vector2d::Constant(std::nan(""));
    value[++row] = cop.x();
    value[++row] = cop.x();
    value[++row] = std::abs(cop.y());
    ++row;
    if (want) {
      // Their gradients from the rows F_x, F_y, F_z, M_x, M_y of dY
      // (x = −M_y / F_z, y = M_x / F_z).
      const double mu = c.friction_coefficient, dfz = fz > 1e-9 ? 1.0 : 0.0;
      const double ux = ft > 0 ? fx / ft : 0.0, uy = ft > 0 ? fy / ft : 0.0;
      const double cx = -(cop.x() * dfz) / fz_safe, sy = sgn(cop.y()) / fz_safe;
      const double coef[5][5] = {{0, 0, 1, 0, 0},
                                 {ux, uy, -mu, 0, 0},
                                 {0, 0, cx, 0, -1 / fz_safe},
                                 {0, 0, cx, 0, -1 / fz_safe},
                                 {0, 0, -sy * cop.y() * dfz, sy, 0}};
      combineRows<5>(dY.data(), np, &coef[0][0], 5, G->row(force_rows).data(), np, np, false);
    }
    // Swing-sole corners: clear of the ground along a profile, and of the stance foot laterally.
    const Pose& X_sole = d.X_S_body[kSwingSoleFrame];
    if (want) {  // dp = (J_v − [R c]× J_ω) dq = dv − (R c) × dw; rows v_y, v_z, ω of J dq
      const Eigen::Matrix<double, 5, 12, Eigen::RowMajor> L =
          swingSoleJacobian_S(chain_, d).bottomRows<5>();
      soleRows(L.data(), w_q_.col(k).data(), n, bq.data(), dL.data(), np);
    }
    const Eigen::Index corner_rows = row;
    double corner_coef[8][5];  // of the rows v_y, v_z, ω_x, ω_y, ω_z of dL
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d p = X_sole * corners[j];
      const Eigen::Vector3d rc = X_sole.R_AB * corners[j];
      double* cf = corner_coef[row - corner_rows];
      value[row] = lateral_sign_ * p.y();  // (31), all along the swing, on the swing leg's side
      if (want) {                          // y of v − rc × ω
        cf[0] = lateral_sign_, cf[1] = 0, cf[2] = -lateral_sign_ * rc.z(), cf[3] = 0,
        cf[4] = lateral_sign_ * rc.x();
      }
      ++row;
      if (k > 0 && k < N - 1) {
        value[row] = p.z();
        if (want) {  // z of v − rc × ω
          cf += 5;
          cf[0] = 0, cf[1] = 1, cf[2] = rc.y(), cf[3] = -rc.x(), cf[4] = 0;
        }
        ++row;
      }
    }
    if (want) {
      combineRows<5>(dL.data(), np, &corner_coef[0][0], static_cast<int>(row - corner_rows),
                     G->row(corner_rows).data(), np, np, false);
    }
    if (want) {
      const double wt = (k == 0 || k == N - 1 ? 0.5 : 1.0) * Ts / (N - 1);  // trapezoid weight
      const Vector12d c_tau = (wt * 2.0) * tau;  // dJ·d = Σ 2 w_k τ_kᵀ dτ_k
      combineRows<12>(dY.row(6).data(), np, c_tau.data(), 1, grads->dcost_dP.data(), np, np, true);
    }
  }
  ev.torque_integral_N2m2s = integral;

  // Rows that depend on P only through the double-support pose and qdT: zero elsewhere.
  auto sparseRow = [&](const Eigen::Matrix<double, 1, 7>& pose,
                       const Eigen::Matrix<double, 1, 12>* qdT) {
    G->row(row).setZero();
    G->row(row).segment<7>(o_pose) = pose;
    if (qdT) G->row(row).segment<12>(o_qdT) = *qdT;
  };
  const double dstep = h.half_step_length_m;
  Eigen::Matrix<double, 1, 7> dstep_dpose;
  if (want) dstep_dpose = dstep_dqT * QT;  // dd = J_v,x(q_T) dq_T
  value[row] = dstep;
  if (want) sparseRow(dstep_dpose, nullptr);
  ++row;
  const double dclip = std::max(dstep, 1e-3);
  ev.cost_J = integral / dclip;
  if (want) {  // J = I / d
    grads->dcost_dP /= dclip;
    if (dstep > 1e-3)
      grads->dcost_dP.segment<7>(o_pose) -= integral / (dstep * dstep) * dstep_dpose;
  }
  if (settings_.imposed_speed_mps > 0) {
    value[row] = dstep / Ts;
    if (want) sparseRow(dstep_dpose / Ts, nullptr);
    ++row;
  }

  // Double support at t = 0: hip-to-ankle distances (28). Point P on body k moves with joints
  // 1…k: dP = Σ_j a_j × (P − p_j) dq_j.
  forwardKinematics(chain_, d, h.q0);
  auto pointJacobian = [&](int k, const Eigen::Vector3d& point) {
    Eigen::Matrix<double, 3, 12> J = Eigen::Matrix<double, 3, 12>::Zero();
    for (int j = 1; j <= k; ++j) {
      const Eigen::Vector3d a = d.X_S_body[j].R_AB * chain_.joints()[j - 1].axis;
      J.col(j - 1) = a.cross(point - d.X_S_body[j].p_AB);
    }
    return J;
  };
  auto distance = [&](int hip, int ankle) {
    const Eigen::Vector3d ph = d.X_S_body[hip].p_AB, pa = d.X_S_body[ankle].p_AB;
    const double dist = (ph - pa).norm();
    value[row] = dist;
    if (want) {
      const Eigen::RowVector3d u = (ph - pa).transpose() / dist;
      sparseRow(u * (pointJacobian(hip, ph) - pointJacobian(ankle, pa)) * Q0, nullptr);
    }
    ++row;
  };
  distance(6, 1);   // stance
  distance(7, 12);  // rear

  // Impact at T_s: the impulse pushes and stays in the friction cone (33), (35); every corner
  // of the rear (old stance) sole moves up just after (the rear foot takes off).
  const Vector6d& I = h.impact.impulse_S;
  Eigen::Matrix<double, 6, 7> dI_pose;
  if (want) dI_pose = impact_d.dimpulse_dq * QT;
  value[row] = I.z();
  if (want) {
    const Eigen::Matrix<double, 1, 12> qdT = impact_d.dimpulse_dqd.row(2);
    sparseRow(dI_pose.row(2), &qdT);
  }
  ++row;
  const double it = std::hypot(I.x(), I.y());
  value[row] = it - c.friction_coefficient * I.z();
  if (want) {
    const double ux = it > 0 ? I.x() / it : 0.0, uy = it > 0 ? I.y() / it : 0.0,
                 mu = c.friction_coefficient;
    const Eigen::Matrix<double, 1, 12> qdT = ux * impact_d.dimpulse_dqd.row(0) +
                                             uy * impact_d.dimpulse_dqd.row(1) -
                                             mu * impact_d.dimpulse_dqd.row(2);
    sparseRow(ux * dI_pose.row(0) + uy * dI_pose.row(1) - mu * dI_pose.row(2), &qdT);
  }
  ++row;
  const Eigen::Vector3d v0 = h.impact.V_plus.head<3>(), w0 = h.impact.V_plus.segment<3>(3);
  Eigen::Matrix<double, 18, 7> dV_pose;
  if (want) dV_pose = impact_d.dVplus_dq * QT;
  for (int j = 0; j < 4; ++j) {
    // v_z = v0_z + (ω0 × c)_z = v0_z + ω0_x c_y − ω0_y c_x
    const Eigen::Vector3d& cj = corners[j];
    value[row] = (v0 + w0.cross(cj)).z();
    if (want) {
      const auto& Vq = impact_d.dVplus_dqd;
      const Eigen::Matrix<double, 1, 12> qdT = Vq.row(2) + cj.y() * Vq.row(3) - cj.x() * Vq.row(4);
      sparseRow(dV_pose.row(2) + cj.y() * dV_pose.row(3) - cj.x() * dV_pose.row(4), &qdT);
    }
    ++row;
  }
  if (row != nc)
    throw std::logic_error(
        "GaitProblem: the evaluation wrote a different number of constraints than the layout has");

  if (options.named_constraints) {
    ev.constraints.reserve(layout.size());
    for (Eigen::Index r = 0; r < nc; ++r) {
      const ConstraintInfo& info = layout[r];
      ev.constraints.push_back({info.family, info.name, value[r], info.bound, info.sense});
    }
  }
}

}  // namespace gs
