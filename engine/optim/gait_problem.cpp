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
  GaitEvaluation ev;
  ev.step = param_.evaluate(P, d, warm_ik);
  const HalfStep& h = ev.step;
  const int N = static_cast<int>(h.t_s.size());
  const double Ts = settings_.timing.step_duration_s;
  const ContactSettings& c = settings_.contact;
  const GeometricLimits& g = settings_.geometry;
  const auto corners = soleCorners(c.sole_length_m, c.sole_width_m);
  auto& out = ev.constraints;
  auto add = [&](const char* family, std::string name, double value, double bound, Sense sense) {
    out.push_back({family, std::move(name), value, bound, sense});
  };
  auto jn = [&](int i) { return chain_.joints()[i].name; };

  std::vector<double> integrand(N);
  for (int k = 0; k < N; ++k) {
    const double t = h.t_s[k];
    inverseDynamics(chain_, d, h.q_rad[k], h.qd_radps[k], h.qdd_radps2[k]);
    const Vector12d tau = d.torque_Nm;
    const GroundWrench w = d.ground;
    ev.torque_Nm.push_back(tau);
    ev.ground.push_back(w);
    integrand[k] = tau.squaredNorm();
    for (int i = 0; i < kChainJoints; ++i) {
      add("torque", "torque " + jn(i) + at(t), std::abs(tau[i]), limits_.effort_Nm[i], Sense::AtMost);       // (25)
      add("joint_velocity", "velocity " + jn(i) + at(t), std::abs(h.qd_radps[k][i]), limits_.velocity_radps[i],
          Sense::AtMost);                                                                                    // (26)
      add("joint_range", "range " + jn(i) + " lower" + at(t), h.q_rad[k][i], limits_.lower_rad[i], Sense::AtLeast);
      add("joint_range", "range " + jn(i) + " upper" + at(t), h.q_rad[k][i], limits_.upper_rad[i], Sense::AtMost);  // (27)
    }
    const double fz = w.force_S_N.z();
    add("normal_force", "normal force" + at(t), fz, g.min_normal_force_N, Sense::AtLeast);  // (34)
    add("friction_cone", "friction" + at(t),
        std::hypot(w.force_S_N.x(), w.force_S_N.y()) - c.friction_coefficient * fz, 0.0, Sense::AtMost);  // (32)
    // CoP (36)–(37), with F_z kept off zero so that a lifted foot reads as violated.
    const double fz_safe = std::max(fz, 1e-9);
    const Eigen::Vector2d cop(-w.moment_S_Nm.y() / fz_safe, w.moment_S_Nm.x() / fz_safe);
    ev.cop_S_m.push_back(fz > 0 ? cop : Eigen::Vector2d::Constant(std::nan("")));
    add("cop", "CoP x front" + at(t), cop.x(), 0.0, Sense::AtMost);
    add("cop", "CoP x heel" + at(t), cop.x(), -c.sole_length_m, Sense::AtLeast);
    add("cop", "CoP y" + at(t), std::abs(cop.y()), c.sole_width_m / 2, Sense::AtMost);
    // Swing-sole corners: clear of the ground along a profile, and of the stance foot laterally.
    forwardKinematics(chain_, d, h.q_rad[k]);
    const Pose& X_sole = d.X_S_body[13];
    const double s = t / Ts;
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d p = X_sole * corners[j];
      add("lateral_separation", std::string("swing ") + kCornerNames[j] + " y" + at(t), p.y(),
          c.sole_width_m / 2 + g.min_lateral_gap_m, Sense::AtLeast);  // (31), all along the swing
      if (k > 0 && k < N - 1) {
        add("swing_clearance", std::string("swing ") + kCornerNames[j] + " z" + at(t), p.z(),
            g.swing_clearance_m * 4 * s * (1 - s), Sense::AtLeast);
      }
    }
  }
  // J = (1/d) ∫ ΓᵀΓ dt, trapezoid rule on the uniform samples  (eq. 44)
  double integral = 0.0;
  for (int k = 0; k + 1 < N; ++k) integral += 0.5 * (integrand[k] + integrand[k + 1]) * (h.t_s[k + 1] - h.t_s[k]);
  ev.torque_integral_N2m2s = integral;
  const double dstep = h.half_step_length_m;
  add("half_step_length", "half-step length", dstep, 1e-3, Sense::AtLeast);
  ev.cost_J = integral / std::max(dstep, 1e-3);
  if (settings_.imposed_speed_mps > 0) {
    add("imposed_speed", "speed d/T_s", dstep / Ts, settings_.imposed_speed_mps, Sense::Equal);
  }

  // Double support at t = 0: hip-to-ankle distances (28).
  forwardKinematics(chain_, d, h.q0);
  add("hip_ankle_distance", "stance hip-ankle distance", (d.X_S_body[6].p_AB - d.X_S_body[1].p_AB).norm(),
      g.max_hip_ankle_distance_m, Sense::AtMost);
  add("hip_ankle_distance", "rear hip-ankle distance", (d.X_S_body[7].p_AB - d.X_S_body[12].p_AB).norm(),
      g.max_hip_ankle_distance_m, Sense::AtMost);

  // Impact at T_s: the impulse pushes and stays in the friction cone (33), (35); every corner
  // of the rear (old stance) sole moves up just after (the rear foot takes off).
  const Vector6d& I = h.impact.impulse_S;
  add("impulse_normal", "impulse normal", I.z(), 0.0, Sense::AtLeast);
  add("impulse_friction", "impulse friction", std::hypot(I.x(), I.y()) - c.friction_coefficient * I.z(), 0.0,
      Sense::AtMost);
  const Eigen::Vector3d v0 = h.impact.V_plus.head<3>(), w0 = h.impact.V_plus.segment<3>(3);
  for (int j = 0; j < 4; ++j) {
    add("rear_foot_takeoff", std::string("rear ") + kCornerNames[j] + " vz after impact",
        (v0 + w0.cross(corners[j])).z(), 0.0, Sense::AtLeast);
  }
  return ev;
}

}  // namespace gs
