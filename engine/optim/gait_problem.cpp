#include "optim/gait_problem.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gs {
namespace {

void requirePositive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(v) + "; it must be positive and finite");
  }
}
void requireNonNegative(double v, const char* what) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(v) + "; it must be finite and >= 0");
  }
}

std::string at(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " t=%.3fs", t);
  return buf;
}

/// Corners of a sole of length L and width w in its own frame (origin at the toe middle).
std::array<Eigen::Vector3d, 4> soleCorners(double L, double w) {
  return {Eigen::Vector3d(0, w / 2, 0), Eigen::Vector3d(0, -w / 2, 0), Eigen::Vector3d(-L, w / 2, 0),
          Eigen::Vector3d(-L, -w / 2, 0)};
}
const char* kCornerNames[4] = {"toe left", "toe right", "heel left", "heel right"};

}  // namespace

JointLimitSet JointLimitSet::fromChain(const StanceChain& chain) {
  JointLimitSet s;
  for (int i = 0; i < kChainJoints; ++i) {
    const JointLimits& l = chain.joints()[i].limits;
    s.lower_rad[i] = l.lower_rad;
    s.upper_rad[i] = l.upper_rad;
    s.velocity_radps[i] = l.velocity_radps;
    s.effort_Nm[i] = l.effort_Nm;
  }
  return s;
}

double GaitEvaluation::maxViolation() const {
  double v = 0.0;
  for (const Constraint& c : constraints) v = std::max(v, -c.margin());
  return v;
}

GaitProblem::GaitProblem(const Model& model, const StanceChain& chain, const GaitProblemSettings& s,
                         const JointLimitSet& limits)
    : chain_(chain), settings_(s), limits_(limits), param_(model, chain, s.timing) {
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
      throw std::invalid_argument("joint '" + j + "': lower limit " + std::to_string(limits.lower_rad[i]) +
                                  " is not below upper limit " + std::to_string(limits.upper_rad[i]));
    }
    requirePositive(limits.velocity_radps[i], ("joint '" + j + "' velocity limit").c_str());
    requirePositive(limits.effort_Nm[i], ("joint '" + j + "' effort limit").c_str());
  }
}

GaitEvaluation GaitProblem::evaluate(const Eigen::VectorXd& P, ChainData& d, const Vector12d* warm_ik) const {
  return evaluateImpl(P, d, nullptr, nullptr, warm_ik);
}

GaitEvaluation GaitProblem::evaluate(const Eigen::VectorXd& P, ChainData& d, DerivativeWorkspace& ws,
                                     GaitGradients& gradients, const Vector12d* warm_ik) const {
  return evaluateImpl(P, d, &ws, &gradients, warm_ik);
}

GaitEvaluation GaitProblem::evaluateImpl(const Eigen::VectorXd& P, ChainData& d, DerivativeWorkspace* ws,
                                         GaitGradients* grads, const Vector12d* warm_ik) const {
  using Eigen::MatrixXd;
  using Eigen::RowVectorXd;
  GaitEvaluation ev;
  ev.step = param_.evaluate(P, d, warm_ik);
  const HalfStep& h = ev.step;
  const int N = static_cast<int>(h.t_s.size());
  const double Ts = settings_.timing.step_duration_s;
  const ContactSettings& c = settings_.contact;
  const GeometricLimits& g = settings_.geometry;
  const auto corners = soleCorners(c.sole_length_m, c.sole_width_m);
  const bool want = grads != nullptr;
  const int np = static_cast<int>(P.size());
  const int n = settings_.timing.segments;
  const int o_qdT = 12 * (n - 1), o_pose = 12 * n;
  auto& out = ev.constraints;
  out.reserve(static_cast<size_t>(70 * N + 20));  // 61 per sample + the clearance rows + the rest
  std::vector<RowVectorXd> rows;  // gradient row of each constraint, when wanted
  if (want) rows.reserve(out.capacity());
  const RowVectorXd no_row;
  auto add = [&](const char* family, std::string name, double value, double bound, Sense sense,
                 const RowVectorXd& row) {
    out.push_back({family, std::move(name), value, bound, sense});
    if (want) rows.push_back(row);
  };
  auto jn = [&](int i) { return chain_.joints()[i].name; };
  const Matrix12d& E = param_.legExchange().E();

  // --- Derivatives of the spline data with respect to P (12 x |P| each), when wanted.
  //     data rows: q0, q_int1 … q_int(n−1), qT, qd0, qdT.
  std::vector<MatrixXd> ddata;
  MatrixXd dqT, dqdT, dVplus, dimpulse;
  ImpactDerivatives impact_d;
  if (want) {
    MatrixXd dq0 = MatrixXd::Zero(12, np);
    dq0.middleCols(o_pose, 7) = h.double_support.dq_dp;
    dqT = E * dq0;
    dqdT = MatrixXd::Zero(12, np);
    dqdT.middleCols(o_qdT, 12).setIdentity();
    impactDerivatives(chain_, *ws, h.qT, h.qdT, impact_d);
    dVplus = impact_d.dVplus_dq * dqT + impact_d.dVplus_dqd * dqdT;
    dimpulse = impact_d.dimpulse_dq * dqT + impact_d.dimpulse_dqd * dqdT;
    const MatrixXd dqd0 = E * dVplus.bottomRows(12);
    ddata.push_back(dq0);
    for (int m = 0; m < n - 1; ++m) {
      MatrixXd dm = MatrixXd::Zero(12, np);
      dm.middleCols(12 * m, 12).setIdentity();
      ddata.push_back(dm);
    }
    ddata.push_back(dqT);
    ddata.push_back(dqd0);
    ddata.push_back(dqdT);
  }
  RowVectorXd wq(n + 3), wqd(n + 3), wqdd(n + 3);
  MatrixXd dq_k(12, np), dqd_k(12, np), dqdd_k(12, np), dY(18, np), dcost_integral = MatrixXd::Zero(1, np);
  InverseDynamicsDerivatives id_d;

  std::vector<double> integrand(N);
  for (int k = 0; k < N; ++k) {
    const double t = h.t_s[k];
    inverseDynamics(chain_, d, h.q_rad[k], h.qd_radps[k], h.qdd_radps2[k]);
    const Vector12d tau = d.torque_Nm;
    const GroundWrench w = d.ground;
    ev.torque_Nm.push_back(tau);
    ev.ground.push_back(w);
    integrand[k] = tau.squaredNorm();
    if (want) {
      // x_k = W_k · data (spline rows), then dY_k = ∂Y/∂q dq_k + ∂Y/∂qd dqd_k + ∂Y/∂qdd dqdd_k.
      param_.spline().weights(t, wq, wqd, wqdd);
      dq_k.setZero();
      dqd_k.setZero();
      dqdd_k.setZero();
      for (int r = 0; r < n + 3; ++r) {
        dq_k += wq[r] * ddata[r];
        dqd_k += wqd[r] * ddata[r];
        dqdd_k += wqdd[r] * ddata[r];
      }
      inverseDynamicsDerivatives(chain_, *ws, h.q_rad[k], h.qd_radps[k], h.qdd_radps2[k], id_d);
      dY = id_d.d_dq * dq_k + id_d.d_dqd * dqd_k + id_d.d_dqdd * dqdd_k;
    }
    auto dtau = [&](int i) { return want ? RowVectorXd(dY.row(6 + i)) : no_row; };
    auto sgn = [](double v) { return v >= 0 ? 1.0 : -1.0; };
    for (int i = 0; i < kChainJoints; ++i) {
      add("torque", "torque " + jn(i) + at(t), std::abs(tau[i]), limits_.effort_Nm[i], Sense::AtMost,
          want ? RowVectorXd(sgn(tau[i]) * dtau(i)) : no_row);  // (25)
      add("joint_velocity", "velocity " + jn(i) + at(t), std::abs(h.qd_radps[k][i]), limits_.velocity_radps[i],
          Sense::AtMost, want ? RowVectorXd(sgn(h.qd_radps[k][i]) * dqd_k.row(i)) : no_row);  // (26)
      add("joint_range", "range " + jn(i) + " lower" + at(t), h.q_rad[k][i], limits_.lower_rad[i], Sense::AtLeast,
          want ? RowVectorXd(dq_k.row(i)) : no_row);
      add("joint_range", "range " + jn(i) + " upper" + at(t), h.q_rad[k][i], limits_.upper_rad[i], Sense::AtMost,
          want ? RowVectorXd(dq_k.row(i)) : no_row);  // (27)
    }
    const double fx = w.force_S_N.x(), fy = w.force_S_N.y(), fz = w.force_S_N.z();
    const double mx = w.moment_S_Nm.x(), my = w.moment_S_Nm.y();
    add("normal_force", "normal force" + at(t), fz, g.min_normal_force_N, Sense::AtLeast,
        want ? RowVectorXd(dY.row(2)) : no_row);  // (34)
    const double ft = std::hypot(fx, fy);
    add("friction_cone", "friction" + at(t), ft - c.friction_coefficient * fz, 0.0, Sense::AtMost,
        want ? RowVectorXd((ft > 0 ? (fx * dY.row(0) + fy * dY.row(1)) / ft : RowVectorXd(RowVectorXd::Zero(np))) -
                           c.friction_coefficient * dY.row(2))
             : no_row);  // (32)
    // CoP (36)–(37), with F_z kept off zero so that a lifted foot reads as violated.
    const double fz_safe = std::max(fz, 1e-9);
    const Eigen::Vector2d cop(-my / fz_safe, mx / fz_safe);
    ev.cop_S_m.push_back(fz > 0 ? cop : Eigen::Vector2d::Constant(std::nan("")));
    RowVectorXd dcopx, dcopy;
    if (want) {  // x = −M_y / F_z, y = M_x / F_z
      const RowVectorXd dfz = fz > 1e-9 ? RowVectorXd(dY.row(2)) : RowVectorXd(RowVectorXd::Zero(np));
      dcopx = (-dY.row(4) - cop.x() * dfz) / fz_safe;
      dcopy = (dY.row(3) - cop.y() * dfz) / fz_safe;
    }
    add("cop", "CoP x front" + at(t), cop.x(), 0.0, Sense::AtMost, dcopx);
    add("cop", "CoP x heel" + at(t), cop.x(), -c.sole_length_m, Sense::AtLeast, dcopx);
    add("cop", "CoP y" + at(t), std::abs(cop.y()), c.sole_width_m / 2, Sense::AtMost,
        want ? RowVectorXd(sgn(cop.y()) * dcopy) : no_row);
    // Swing-sole corners: clear of the ground along a profile, and of the stance foot laterally.
    forwardKinematics(chain_, d, h.q_rad[k]);
    const Pose& X_sole = d.X_S_body[13];
    Matrix6x12d Js;
    if (want) Js = swingSoleJacobian_S(chain_, d);
    const double s = t / Ts;
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d p = X_sole * corners[j];
      MatrixXd dp;
      if (want) {  // dp = (J_v − [R c]× J_ω) dq
        const Eigen::Vector3d rc = X_sole.R_AB * corners[j];
        Eigen::Matrix3d rcx;
        rcx << 0, -rc.z(), rc.y(), rc.z(), 0, -rc.x(), -rc.y(), rc.x(), 0;
        dp = (Js.topRows<3>() - rcx * Js.bottomRows<3>()) * dq_k;
      }
      add("lateral_separation", std::string("swing ") + kCornerNames[j] + " y" + at(t), p.y(),
          c.sole_width_m / 2 + g.min_lateral_gap_m, Sense::AtLeast,
          want ? RowVectorXd(dp.row(1)) : no_row);  // (31), all along the swing
      if (k > 0 && k < N - 1) {
        add("swing_clearance", std::string("swing ") + kCornerNames[j] + " z" + at(t), p.z(),
            g.swing_clearance_m * 4 * s * (1 - s), Sense::AtLeast, want ? RowVectorXd(dp.row(2)) : no_row);
      }
    }
    if (want) {
      const double wt = (k == 0 || k == N - 1 ? 0.5 : 1.0) * Ts / (N - 1);  // trapezoid weight
      dcost_integral += wt * 2.0 * tau.transpose() * dY.bottomRows(12);
    }
  }
  // J = (1/d) ∫ ΓᵀΓ dt, trapezoid rule on the uniform samples  (eq. 44)
  double integral = 0.0;
  for (int k = 0; k + 1 < N; ++k) integral += 0.5 * (integrand[k] + integrand[k + 1]) * (h.t_s[k + 1] - h.t_s[k]);
  ev.torque_integral_N2m2s = integral;
  const double dstep = h.half_step_length_m;
  RowVectorXd dstep_dP;
  if (want) {  // d = x of the swing sole at q(T_s): dd = J_v,x(q_T) dq_T
    forwardKinematics(chain_, d, h.qT);
    dstep_dP = swingSoleJacobian_S(chain_, d).row(0) * dqT;
  }
  add("half_step_length", "half-step length", dstep, 1e-3, Sense::AtLeast, dstep_dP);
  const double dclip = std::max(dstep, 1e-3);
  ev.cost_J = integral / dclip;
  if (want) {  // J = I / d
    grads->dcost_dP = dcost_integral / dclip;
    if (dstep > 1e-3) grads->dcost_dP -= integral / (dstep * dstep) * dstep_dP;
  }
  if (settings_.imposed_speed_mps > 0) {
    add("imposed_speed", "speed d/T_s", dstep / Ts, settings_.imposed_speed_mps, Sense::Equal,
        want ? RowVectorXd(dstep_dP / Ts) : no_row);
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
  auto distance = [&](int hip, int ankle, const char* name) {
    const Eigen::Vector3d ph = d.X_S_body[hip].p_AB, pa = d.X_S_body[ankle].p_AB;
    const double dist = (ph - pa).norm();
    RowVectorXd row;
    if (want) {
      const Eigen::RowVector3d u = (ph - pa).transpose() / dist;
      row = u * (pointJacobian(hip, ph) - pointJacobian(ankle, pa)) * ddata[0];
    }
    add("hip_ankle_distance", name, dist, g.max_hip_ankle_distance_m, Sense::AtMost, row);
  };
  distance(6, 1, "stance hip-ankle distance");
  distance(7, 12, "rear hip-ankle distance");

  // Impact at T_s: the impulse pushes and stays in the friction cone (33), (35); every corner
  // of the rear (old stance) sole moves up just after (the rear foot takes off).
  const Vector6d& I = h.impact.impulse_S;
  add("impulse_normal", "impulse normal", I.z(), 0.0, Sense::AtLeast, want ? RowVectorXd(dimpulse.row(2)) : no_row);
  const double it = std::hypot(I.x(), I.y());
  add("impulse_friction", "impulse friction", it - c.friction_coefficient * I.z(), 0.0, Sense::AtMost,
      want ? RowVectorXd((it > 0 ? (I.x() * dimpulse.row(0) + I.y() * dimpulse.row(1)) / it
                                 : RowVectorXd(RowVectorXd::Zero(np))) -
                         c.friction_coefficient * dimpulse.row(2))
           : no_row);
  const Eigen::Vector3d v0 = h.impact.V_plus.head<3>(), w0 = h.impact.V_plus.segment<3>(3);
  for (int j = 0; j < 4; ++j) {
    // v_z = v0_z + (ω0 × c)_z = v0_z + ω0_x c_y − ω0_y c_x
    const Eigen::Vector3d& cj = corners[j];
    add("rear_foot_takeoff", std::string("rear ") + kCornerNames[j] + " vz after impact",
        (v0 + w0.cross(cj)).z(), 0.0, Sense::AtLeast,
        want ? RowVectorXd(dVplus.row(2) + cj.y() * dVplus.row(3) - cj.x() * dVplus.row(4)) : no_row);
  }
  if (want) {
    grads->dconstraints_dP.resize(static_cast<Eigen::Index>(rows.size()), np);
    for (size_t r = 0; r < rows.size(); ++r) grads->dconstraints_dP.row(static_cast<Eigen::Index>(r)) = rows[r];
  }
  return ev;
}

}  // namespace gs
