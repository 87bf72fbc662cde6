#include "gait/gait_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gs {
namespace {

GaitTiming checked(const GaitTiming& t) {
  if (!std::isfinite(t.step_duration_s) || t.step_duration_s <= 0.0) {
    throw std::invalid_argument("step duration T_s = " + std::to_string(t.step_duration_s) +
                                " s; it must be positive and finite");
  }
  if (t.segments < 1) {
    throw std::invalid_argument("spline segments n = " + std::to_string(t.segments) +
                                "; at least 1");
  }
  if (t.samples < 2) {
    throw std::invalid_argument("samples = " + std::to_string(t.samples) +
                                "; at least 2 (both ends)");
  }
  return t;
}

}  // namespace

GaitParametrization::GaitParametrization(const Model& model, const StanceChain& chain,
                                         const GaitTiming& timing)
    : chain_(chain),
      timing_(checked(timing)),
      exchange_(LegExchange::build(model, chain)),
      spline_(timing.segments, timing.step_duration_s) {}

DoubleSupportPose GaitParametrization::poseFromParameters(const Eigen::VectorXd& P, int o) {
  DoubleSupportPose p;
  p.swing_sole_x_m = P[o + 0];
  p.swing_sole_y_m = P[o + 1];
  p.swing_sole_yaw_rad = P[o + 2];
  p.pelvis_x_m = P[o + 3];
  p.pelvis_y_m = P[o + 4];
  p.pelvis_z_m = P[o + 5];
  p.pelvis_pitch_rad = P[o + 6];
  return p;
}

Eigen::VectorXd GaitParametrization::straightLineParameters(ChainData& d,
                                                            const DoubleSupportPose& p) const {
  const Vector12d q0 = solveDoubleSupport(chain_, d, p).q;
  const Vector12d qT = exchange_.apply(q0);
  const int n = timing_.segments;
  Eigen::VectorXd P(parameterCount());
  for (int m = 0; m < n - 1; ++m) P.segment<12>(12 * m) = q0 + (m + 1.0) / n * (qT - q0);
  P.segment<12>(12 * (n - 1)) = (qT - q0) / timing_.step_duration_s;
  P.tail<7>() << p.swing_sole_x_m, p.swing_sole_y_m, p.swing_sole_yaw_rad, p.pelvis_x_m,
      p.pelvis_y_m, p.pelvis_z_m, p.pelvis_pitch_rad;
  return P;
}

HalfStep GaitParametrization::evaluate(const Eigen::VectorXd& P, ChainData& d,
                                       const Vector12d* warm_ik) const {
  if (P.size() != parameterCount()) {
    throw std::invalid_argument("gait parameters: " + std::to_string(P.size()) +
                                " values, expected " + std::to_string(parameterCount()));
  }
  for (int i = 0; i < P.size(); ++i) {
    if (!std::isfinite(P[i])) {
      throw std::invalid_argument("gait parameters: P[" + std::to_string(i) + "] is not finite");
    }
  }
  const int n = timing_.segments;
  const int o_qdT = 12 * (n - 1), o_pose = 12 * n;
  HalfStep h;
  h.double_support = solveDoubleSupport(chain_, d, poseFromParameters(P, o_pose), warm_ik);
  h.q0 = h.double_support.q;
  h.qT = exchange_.apply(h.q0);  // eq. 23
  h.qdT = P.segment<12>(o_qdT);
  h.impact = impact(chain_, d, h.qT, h.qdT);            // eqs. 15–19 at t = T_s
  h.qd0 = exchange_.apply(h.impact.V_plus.tail<12>());  // eq. 24
  forwardKinematics(chain_, d, h.qT);
  h.half_step_length_m = d.X_S_body[kSwingSoleFrame].p_AB.x();

  // Spline data per joint: [q0, q_int1 … q_int(n−1), qT, qd0, qdT].
  Eigen::Matrix<double, Eigen::Dynamic, 12>& data = h.spline_data;
  data.resize(n + 3, 12);
  data.row(0) = h.q0.transpose();
  for (int m = 0; m < n - 1; ++m) data.row(1 + m) = P.segment<12>(12 * m).transpose();
  data.row(n) = h.qT.transpose();
  data.row(n + 1) = h.qd0.transpose();
  data.row(n + 2) = h.qdT.transpose();
  const int N = timing_.samples;
  Eigen::RowVectorXd wq(n + 3), wqd(n + 3), wqdd(n + 3);
  for (auto* v : {&h.q_rad, &h.qd_radps, &h.qdd_radps2}) v->reserve(N);
  h.t_s.reserve(N);
  for (int k = 0; k < N; ++k) {
    const double t = sampleTime_s(k);
    spline_.weights(t, wq, wqd, wqdd);
    h.t_s.push_back(t);
    h.q_rad.push_back((wq * data).transpose());
    h.qd_radps.push_back((wqd * data).transpose());
    h.qdd_radps2.push_back((wqdd * data).transpose());
  }
  // The end samples are the boundary values themselves, not their spline evaluation (equal to
  // rounding): files then show qd(T_s) = qd− and q(T_s) = E q(0) exactly.
  h.q_rad.front() = h.q0;
  h.qd_radps.front() = h.qd0;
  h.q_rad.back() = h.qT;
  h.qd_radps.back() = h.qdT;
  return h;
}

JointState GaitParametrization::stateAt(const HalfStep& h, double t_s) const {
  const int nd = spline_.dataSize();
  if (h.spline_data.rows() != nd) {
    throw std::invalid_argument("GaitParametrization::stateAt: the half step has " +
                                std::to_string(h.spline_data.rows()) +
                                " rows of spline data, expected " + std::to_string(nd) +
                                " (a half step of another timing?)");
  }
  const double T = timing_.step_duration_s;
  const double t = std::clamp(std::isfinite(t_s) ? t_s : 0.0, 0.0, T);
  Eigen::RowVectorXd wq(nd), wqd(nd), wqdd(nd);
  spline_.weights(t, wq, wqd, wqdd);
  JointState s{(wq * h.spline_data).transpose(), (wqd * h.spline_data).transpose(),
               (wqdd * h.spline_data).transpose()};
  if (t == 0.0) {
    s.q_rad = h.q0;
    s.qd_radps = h.qd0;
  } else if (t == T) {
    s.q_rad = h.qT;
    s.qd_radps = h.qdT;
  }
  return s;
}

}  // namespace gs
