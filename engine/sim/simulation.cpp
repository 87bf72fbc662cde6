#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "dynamics/dynamics.hpp"
#include "gait/walk.hpp"
#include "sim/mjcf.hpp"
#include "sim/mujoco_model.hpp"

namespace gs {
namespace {

constexpr double kG_mps2 = 9.81;
constexpr double kMjcfTimestep_s = 5e-4;           // the model the default gains are read from
constexpr double kDefaultKpPerWeightMoment = 8.0;  // Kp = 8 m g h
constexpr double kDefaultDampingRatio = 1.0;
constexpr double kProgressEvery_s = 0.01;

std::string fmt(const char* format, double x) {
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

}  // namespace

void checkSimulationOptions(const SimulationOptions& o, const std::vector<std::string>& joints) {
  if (o.steps < 1 || o.steps > 1000) {
    throw std::invalid_argument("a simulation walks 1 to 1000 half steps; it was asked for " +
                                std::to_string(o.steps));
  }
  if (!std::isfinite(o.timestep_s) || o.timestep_s < 0.0 || o.timestep_s > 1e-3 + 1e-15) {
    throw std::invalid_argument(
        "the simulation's timestep must be above 0 and at most 1 ms (0: chosen for the gains); "
        "it is " +
        fmt("%g", o.timestep_s * 1e3) + " ms");
  }
  for (const auto* gains : {&o.kp_Nm_per_rad, &o.kd_Nms_per_rad}) {
    const char* what = gains == &o.kp_Nm_per_rad ? "Kp" : "Kd";
    if (!gains->empty() && gains->size() != static_cast<std::size_t>(kChainJoints)) {
      throw std::invalid_argument(std::string("the simulation needs one ") + what +
                                  " per leg joint (12) or none (the defaults); " +
                                  std::to_string(gains->size()) + " were given");
    }
    for (std::size_t i = 0; i < gains->size(); ++i) {
      if (!std::isfinite((*gains)[i]) || (*gains)[i] < 0.0) {
        const std::string joint =
            i < joints.size() ? "joint " + joints[i] : "leg joint " + std::to_string(i);
        throw std::invalid_argument(std::string(what) + " of " + joint +
                                    " must be a number ≥ 0; it is " + fmt("%g", (*gains)[i]));
      }
    }
  }
  if (!std::isfinite(o.actuator_delay_s) || o.actuator_delay_s < 0.0 || o.actuator_delay_s > 1.0) {
    throw std::invalid_argument("the actuator delay must be 0 to 1000 ms; it is " +
                                fmt("%g", o.actuator_delay_s * 1e3) + " ms");
  }
  const double delay_steps = o.timestep_s > 0.0 ? o.actuator_delay_s / o.timestep_s : 0.0;
  if (std::abs(delay_steps - std::round(delay_steps)) > 1e-6) {
    throw std::invalid_argument("the actuator delay (" + fmt("%g", o.actuator_delay_s * 1e3) +
                                " ms) must be a whole number of timesteps (" +
                                fmt("%g", o.timestep_s * 1e3) + " ms)");
  }
  const std::pair<const char*, double> scales[] = {{"friction scale", o.friction_scale},
                                                   {"trunk mass scale", o.trunk_mass_scale}};
  for (const auto& [what, value] : scales) {
    if (!std::isfinite(value) || !(value > 0.0) || value > 1e3) {
      throw std::invalid_argument(std::string("the ") + what +
                                  " must be a positive number (at most 1000); it is " +
                                  fmt("%g", value));
    }
  }
  if (!std::isfinite(o.armature_kgm2) || o.armature_kgm2 < 0.0 || o.armature_kgm2 > 1e3) {
    throw std::invalid_argument("the armature must be a number of kg m² from 0 to 1000; it is " +
                                fmt("%g", o.armature_kgm2));
  }
  if (!std::isfinite(o.fall_height_fraction) || !(o.fall_height_fraction > 0.0) ||
      o.fall_height_fraction >= 1.0) {
    throw std::invalid_argument("the fall height fraction must be between 0 and 1; it is " +
                                fmt("%g", o.fall_height_fraction));
  }
  if (!std::isfinite(o.fall_tilt_rad) || !(o.fall_tilt_rad > 0.0) || o.fall_tilt_rad > 3.1416) {
    throw std::invalid_argument("the fall tilt must be between 0 and π rad; it is " +
                                fmt("%g", o.fall_tilt_rad));
  }
  if (!std::isfinite(o.record_rate_Hz) || o.record_rate_Hz < 0.0) {
    throw std::invalid_argument("the trace's record rate must be ≥ 0 Hz (0: every step); it is " +
                                fmt("%g", o.record_rate_Hz) + " Hz");
  }
}

namespace {

std::vector<std::string> chainJointNames(const PreparedStudy& p) {
  std::vector<std::string> names;
  for (const ChainJoint& j : p.chain().joints()) names.push_back(j.name);
  return names;
}

void checkOptions(const SimulationOptions& o) {
  checkSimulationOptions(o, {});
}

double yawOf(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

// The plan at time t of the walk: joints (chain A order, URDF values), rates, the planned
// torques, the planned ground wrench in the stance sole frame, the trunk's pose in W.
struct PlanSample {
  int step = 0;
  bool first = true;
  Vector12d q, qd, torque;
  GroundWrench ground;
  Pose X_W_trunk;
};

class Plan {
 public:
  Plan(const PreparedStudy& p, const SolveResult& r, int steps)
      : p_(p),
        h_(r.evaluation.step),
        param_(p.problem().parametrization()),
        walk_(p.model(), p.chain().stanceSole()),
        steps_(steps) {
    T_ = param_.timing().step_duration_s;
    if (h_.t_s.empty() || h_.spline_data.rows() != param_.spline().dataSize()) {
      throw std::invalid_argument("the solve has no gait to simulate (it ended " +
                                  std::string(toString(r.status)) +
                                  " before its first evaluation)");
    }
    walk_.setLanding(param_.legExchange().E(), h_.qT);
  }
  double halfStep_s() const { return T_; }
  const WalkFrames& walk() const { return walk_; }

  PlanSample at(double t) {
    PlanSample s;
    s.step = std::clamp(static_cast<int>(std::floor(t / T_ + 1e-9)), 0, steps_ - 1);
    const double t_in = std::clamp(t - s.step * T_, 0.0, T_);
    const JointState js = param_.stateAt(h_, t_in);
    s.first = s.step % 2 == 0;
    const Matrix12d& E = param_.legExchange().E();
    inverseDynamics(p_.chain(), data_, js.q_rad, js.qd_radps, js.qdd_radps2);
    s.q = s.first ? js.q_rad : Vector12d(E * js.q_rad);
    s.qd = s.first ? js.qd_radps : Vector12d(E * js.qd_radps);
    // Torque maps like the joint coordinate it is conjugate to: E Γ on the mirrored half step.
    s.torque = s.first ? data_.torque_Nm : Vector12d(E * data_.torque_Nm);
    s.ground = data_.ground;
    if (!s.first) {  // the mirror about S's x-z plane: F_y, M_x, M_z change sign
      s.ground.force_S_N.y() *= -1.0;
      s.ground.moment_S_Nm.x() *= -1.0;
      s.ground.moment_S_Nm.z() *= -1.0;
    }
    const StanceChain& chain = walk_.chain(s.first);
    forwardKinematics(chain, kin_, s.first ? s.q : walk_.chainBFromA(s.q));
    s.X_W_trunk = walk_.X_W_stanceSole(s.step) * framePose_S(chain, kin_, p_.model().rootLink());
    return s;
  }

 private:
  const PreparedStudy& p_;
  const HalfStep& h_;
  const GaitParametrization& param_;
  WalkFrames walk_;
  int steps_;
  double T_ = 0.0;
  ChainData data_, kin_;
};

// The twist of the planned trunk at t = 0⁺ by a one-sided second-order difference of its pose.
void trunkVelocity(Plan& plan, const Pose& X0, Eigen::Vector3d& v_W, Eigen::Vector3d& w_W) {
  const double e = 1e-5;
  const Pose X1 = plan.at(e).X_W_trunk, X2 = plan.at(2 * e).X_W_trunk;
  v_W = (-3.0 * X0.p_AB + 4.0 * X1.p_AB - X2.p_AB) / (2.0 * e);
  const Eigen::AngleAxisd a1(X1.R_AB * X0.R_AB.transpose()), a2(X2.R_AB * X0.R_AB.transpose());
  w_W = (4.0 * a1.angle() * a1.axis() - a2.angle() * a2.axis()) / (2.0 * e);
}

struct Indices {
  std::array<int, kChainJoints> qpos{}, dof{}, actuator{};
  int trunk_body = -1;
  std::array<int, 2> sole_geom{-1, -1}, sole_site{-1, -1};
};

Indices indicesOf(const mjModel* m, const MjcfRobot& robot) {
  Indices ix;
  for (int i = 0; i < kChainJoints; ++i) {
    const char* name = robot.leg_joints[static_cast<std::size_t>(i)].c_str();
    const int j = mj_name2id(m, mjOBJ_JOINT, name);
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name);
    if (j < 0 || a < 0) throw std::runtime_error(std::string("MuJoCo's model lacks joint ") + name);
    ix.qpos[static_cast<std::size_t>(i)] = m->jnt_qposadr[j];
    ix.dof[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
    ix.actuator[static_cast<std::size_t>(i)] = a;
  }
  ix.trunk_body = mj_name2id(m, mjOBJ_BODY, robot.trunk_body.c_str());
  for (int s = 0; s < 2; ++s) {
    ix.sole_geom[static_cast<std::size_t>(s)] =
        mj_name2id(m, mjOBJ_GEOM, robot.sole_geoms[s].c_str());
    ix.sole_site[static_cast<std::size_t>(s)] =
        mj_name2id(m, mjOBJ_SITE, robot.sole_sites[s].c_str());
  }
  if (ix.trunk_body < 0 || ix.sole_geom[0] < 0 || ix.sole_geom[1] < 0 || ix.sole_site[0] < 0 ||
      ix.sole_site[1] < 0) {
    throw std::runtime_error("MuJoCo's model lacks the trunk or a sole");
  }
  return ix;
}

// The contact wrench of the ground on sole `s` about its site, in the site's axes.
GroundWrench soleWrench(const mjModel* m, const mjData* d, const Indices& ix, int s) {
  const int geom = ix.sole_geom[static_cast<std::size_t>(s)];
  const int site = ix.sole_site[static_cast<std::size_t>(s)];
  const Eigen::Map<const Eigen::Vector3d> p_W_S(d->site_xpos + 3 * site);
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_W_S(d->site_xmat +
                                                                             9 * site);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.geom1 != geom && con.geom2 != geom) continue;
    mjtNum f[6];
    mj_contactForce(m, d, c, f);
    // f is in the contact frame (rows of con.frame: normal, then the tangents), the force of
    // geom1 on geom2 along the normal from geom1 to geom2.
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(con.frame);
    Eigen::Vector3d f_W = frame.transpose() * Eigen::Vector3d(f[0], f[1], f[2]);
    if (con.geom1 == geom) f_W = -f_W;
    const Eigen::Map<const Eigen::Vector3d> p(con.pos);
    F += f_W;
    M += (p - p_W_S).cross(f_W);
  }
  GroundWrench w;
  w.force_S_N = R_W_S.transpose() * F;
  w.moment_S_Nm = R_W_S.transpose() * M;
  return w;
}

Eigen::Vector2d copOf(const GroundWrench& w, double min_fz) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(w.force_S_N.z() > min_fz)) return {nan, nan};
  return {-w.moment_S_Nm.y() / w.force_S_N.z(), w.moment_S_Nm.x() / w.force_S_N.z()};
}

struct Accumulator {
  double sum_sq = 0.0, peak = 0.0;
  long n = 0;
  void add(double x) {
    sum_sq += x * x;
    peak = std::max(peak, std::abs(x));
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
};

}  // namespace

namespace {

// The default gains (SimulationGains) at joint positions q (chain order) and trunk pose X_W_trunk.
SimulationGains gainsAt(const PreparedStudy& prepared, const Vector12d& q, const Pose& X_W_trunk,
                        double timestep_s, double armature_kgm2) {
  MjcfOptions mo;
  mo.timestep_s = timestep_s;
  mo.armature_kgm2 = armature_kgm2;
  const MjcfRobot robot = buildMjcf(prepared, mo);
  MujocoModel mj(robot.xml);
  const Indices ix = indicesOf(mj.model(), robot);
  mjData* d = mj.data();
  for (int i = 0; i < kChainJoints; ++i) d->qpos[ix.qpos[static_cast<std::size_t>(i)]] = q[i];
  mj_forward(mj.model(), d);
  const int nv = mj.model()->nv;
  const double mass = prepared.chain().totalMass_kg();
  const double h = X_W_trunk.p_AB.z();
  const double kp = kDefaultKpPerWeightMoment * mass * kG_mps2 * h;
  SimulationGains g;
  for (int i = 0; i < kChainJoints; ++i) {
    // The joint's effective inertia 1 / (M⁻¹)_ii: what it accelerates alone when the rest of
    // the free-floating robot gives way (the least it sees; more with a foot on the ground).
    const int dof = ix.dof[static_cast<std::size_t>(i)];
    std::vector<mjtNum> e(static_cast<std::size_t>(nv), 0.0);
    e[static_cast<std::size_t>(dof)] = 1.0;
    mj_solveM(mj.model(), d, e.data(), e.data(), 1);
    const double m_eff = 1.0 / e[static_cast<std::size_t>(dof)];
    g.kp_Nm_per_rad.push_back(kp);
    g.kd_Nms_per_rad.push_back(2.0 * kDefaultDampingRatio * std::sqrt(kp * m_eff));
    g.effective_inertia_kgm2.push_back(m_eff);
  }
  g.how = "defaults: Kp = 8 m g h = " + fmt("%.4g", kp) + " N m/rad (m = " + fmt("%.4g", mass) +
          " kg, trunk height h = " + fmt("%.4g", h) +
          " m); Kd = 2 sqrt(Kp m_i), m_i = 1 / (M^-1)_ii the joint's effective inertia in "
          "MuJoCo at the start";
  return g;
}

void applyGivenGains(const SimulationOptions& options, SimulationGains& gains) {
  const bool kp_given = !options.kp_Nm_per_rad.empty(), kd_given = !options.kd_Nms_per_rad.empty();
  if (kp_given) gains.kp_Nm_per_rad = options.kp_Nm_per_rad;
  if (kd_given) {
    gains.kd_Nms_per_rad = options.kd_Nms_per_rad;
  } else if (kp_given) {  // critical damping for the given Kp, as the defaults are for theirs
    for (std::size_t i = 0; i < gains.kd_Nms_per_rad.size(); ++i) {
      gains.kd_Nms_per_rad[i] = 2.0 * kDefaultDampingRatio *
                                std::sqrt(gains.kp_Nm_per_rad[i] * gains.effective_inertia_kgm2[i]);
    }
  }
  if (kp_given && kd_given) {
    gains.how = "Kp and Kd given";
  } else if (kp_given) {
    gains.how =
        "Kp given; Kd = 2 sqrt(Kp m_i), m_i = 1 / (M^-1)_ii the joint's effective "
        "inertia in MuJoCo at the start";
  } else if (kd_given) {
    gains.how = "Kd given; " + gains.how.substr(0, gains.how.find("; Kd ="));
  }
}

// The timestep the gains need when the options leave it to us (0): the largest of 0.5, 0.25,
// 0.1, 0.05, 0.025 and 0.01 ms that keeps every joint loop within checkStability's bound and
// divides the actuator delay.
double chooseTimestep(const SimulationGains& g, const SimulationOptions& o);

// The explicit joint loop must be stable at the step: for a joint alone (its effective
// inertia m_i, the least it sees), semi-implicit Euler on m a = −Kp x − Kd v is stable for
// 2 Kd dt / m + Kp dt² / m < 4; a quarter of that is asked for (at 1 ms, SPEJBL's defaults
// give 1.55 and the nominal gait falls in half step 2; at 0.5 ms, 0.75 and it walks).
void checkStability(const SimulationGains& g, double dt, const std::vector<std::string>& joints) {
  for (std::size_t i = 0; i < g.kp_Nm_per_rad.size(); ++i) {
    const double m = g.effective_inertia_kgm2[i];
    const double margin = 2.0 * g.kd_Nms_per_rad[i] * dt / m + g.kp_Nm_per_rad[i] * dt * dt / m;
    if (margin > 1.0) {
      throw std::invalid_argument(
          "the gains of " + joints[i] + " (Kp " + fmt("%.4g", g.kp_Nm_per_rad[i]) +
          " N m/rad, Kd " + fmt("%.4g", g.kd_Nms_per_rad[i]) + " N m s/rad) are too high for a " +
          fmt("%g", dt * 1e3) + " ms step on its effective inertia of " + fmt("%.3g", m) +
          " kg m^2 (2 Kd dt/m + Kp dt^2/m = " + fmt("%.2f", margin) +
          ", at most 1): lower the gains or the timestep");
    }
  }
}

double stabilityMargin(const SimulationGains& g, std::size_t i, double dt) {
  const double m = g.effective_inertia_kgm2[i];
  return 2.0 * g.kd_Nms_per_rad[i] * dt / m + g.kp_Nm_per_rad[i] * dt * dt / m;
}

double chooseTimestep(const SimulationGains& g, const SimulationOptions& o) {
  if (o.timestep_s > 0.0) return o.timestep_s;
  for (double dt : {5e-4, 2.5e-4, 1e-4, 5e-5, 2.5e-5, 1e-5}) {
    const double delay_steps = o.actuator_delay_s / dt;
    if (std::abs(delay_steps - std::round(delay_steps)) > 1e-6) continue;
    bool stable = true;
    for (std::size_t i = 0; i < g.kp_Nm_per_rad.size(); ++i)
      stable = stable && stabilityMargin(g, i, dt) <= 1.0;
    if (stable) return dt;
  }
  return 1e-5;  // checkStability then says why it is not enough
}

// The simulated robot: the study's, changed as the options say, with no ctrlrange (the law's
// torque is clamped here, where the clipping is counted).
MjcfOptions simulatedRobotOptions(const SimulationOptions& options) {
  MjcfOptions mo;
  mo.timestep_s = options.timestep_s;
  mo.friction_scale = options.friction_scale;
  mo.trunk_mass_scale = options.trunk_mass_scale;
  mo.armature_kgm2 = options.armature_kgm2;
  mo.actuator_ctrlrange = false;
  return mo;
}

void setFreeJoint(const mjModel* m, mjData* d, const Pose& X_W_trunk, const Eigen::Vector3d& v_W,
                  const Eigen::Vector3d& w_W) {
  const int free_q = m->jnt_qposadr[0], free_v = m->jnt_dofadr[0];
  for (int k = 0; k < 3; ++k) d->qpos[free_q + k] = X_W_trunk.p_AB[k];
  const Eigen::Quaterniond q0(X_W_trunk.R_AB);
  d->qpos[free_q + 3] = q0.w();
  d->qpos[free_q + 4] = q0.x();
  d->qpos[free_q + 5] = q0.y();
  d->qpos[free_q + 6] = q0.z();
  const Eigen::Vector3d w_local = X_W_trunk.R_AB.transpose() * w_W;  // free joint: local ω
  for (int k = 0; k < 3; ++k) {
    d->qvel[free_v + k] = v_W[k];
    d->qvel[free_v + 3 + k] = w_local[k];
  }
}

}  // namespace

SimulationGains defaultSimulationGains(const PreparedStudy& prepared, const SolveResult& result,
                                       double timestep_s, double armature_kgm2) {
  SimulationOptions o;
  o.timestep_s = timestep_s;
  checkOptions(o);
  Plan plan(prepared, result, 1);
  const PlanSample s0 = plan.at(0.0);
  return gainsAt(prepared, s0.q, s0.X_W_trunk, timestep_s > 0.0 ? timestep_s : kMjcfTimestep_s,
                 armature_kgm2);
}

StandingReport simulateStanding(const PreparedStudy& prepared, double duration_s,
                                const SimulationOptions& options,
                                const std::optional<Vector12d>& posture_rad) {
  checkSimulationOptions(options, chainJointNames(prepared));
  if (!std::isfinite(duration_s) || !(duration_s > 0.0) || duration_s > 600.0) {
    throw std::invalid_argument("the standing check lasts 0 to 600 s; it is " +
                                fmt("%g", duration_s) + " s");
  }
  // The posture with the study's stance sole at W's origin.
  const Vector12d q_hold = posture_rad.value_or(Vector12d::Zero());
  if (!q_hold.allFinite()) throw std::invalid_argument("the standing posture is not finite");
  ChainData kin;
  forwardKinematics(prepared.chain(), kin, q_hold);
  const Pose X_W_trunk = framePose_S(prepared.chain(), kin, prepared.model().rootLink());
  StandingReport rep;
  rep.duration_s = duration_s;
  rep.gains = gainsAt(prepared, q_hold, X_W_trunk, kMjcfTimestep_s, options.armature_kgm2);
  applyGivenGains(options, rep.gains);
  const double dt = chooseTimestep(rep.gains, options);
  checkStability(rep.gains, dt, chainJointNames(prepared));
  SimulationOptions used = options;
  used.timestep_s = dt;
  rep.timestep_s = dt;
  const std::vector<double>& kp = rep.gains.kp_Nm_per_rad;
  const std::vector<double>& kd = rep.gains.kd_Nms_per_rad;
  const MjcfRobot robot = buildMjcf(prepared, simulatedRobotOptions(used));
  MujocoModel mj(robot.xml);
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  const Indices ix = indicesOf(m, robot);
  setFreeJoint(m, d, X_W_trunk, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int i = 0; i < kChainJoints; ++i) d->qpos[ix.qpos[static_cast<std::size_t>(i)]] = q_hold[i];
  const JointLimitSet& limits = prepared.limits();
  const long steps = std::lround(duration_s / dt);
  rep.min_sole_force_z_N[0] = rep.min_sole_force_z_N[1] = std::numeric_limits<double>::infinity();
  for (long n = 0; n <= steps; ++n) {
    mj_step1(m, d);
    Vector12d q;
    for (int i = 0; i < kChainJoints; ++i) {
      const auto u = static_cast<std::size_t>(i);
      q[i] = d->qpos[ix.qpos[u]];
      const double qd = d->qvel[ix.dof[u]];
      const double e = limits.effort_Nm[i];
      double tau = kp[u] * (q_hold[i] - q[i]) - kd[u] * qd;
      if (e > 0.0) tau = std::clamp(tau, -e, e);
      d->ctrl[ix.actuator[u]] = tau;
    }
    mj_step2(m, d);
    const Eigen::Map<const Eigen::Vector3d> p(d->xpos + 3 * ix.trunk_body);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->xmat +
                                                                           9 * ix.trunk_body);
    const double error = (q - q_hold).cwiseAbs().maxCoeff();
    rep.max_joint_error_rad = std::max(rep.max_joint_error_rad, error);
    rep.final_joint_error_rad = error;
    rep.trunk_drift_m = std::max(rep.trunk_drift_m, (p - X_W_trunk.p_AB).norm());
    rep.trunk_tilt_rad =
        std::max(rep.trunk_tilt_rad,
                 Eigen::AngleAxisd(Eigen::Matrix3d(R) * X_W_trunk.R_AB.transpose()).angle());
    if ((n + 1) * dt > duration_s - 1.0) {
      for (int s = 0; s < 2; ++s) {
        rep.min_sole_force_z_N[s] =
            std::min(rep.min_sole_force_z_N[s], soleWrench(m, d, ix, s).force_S_N.z());
      }
    }
  }
  const int free_v = m->jnt_dofadr[0];
  rep.final_trunk_speed_mps =
      Eigen::Vector3d(d->qvel[free_v], d->qvel[free_v + 1], d->qvel[free_v + 2]).norm();
  return rep;
}

SimulationResult simulateGait(const PreparedStudy& prepared, const SolveResult& result,
                              const SimulationOptions& options,
                              const SimulationProgress& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  checkSimulationOptions(options, chainJointNames(prepared));
  SimulationResult out;
  out.options = options;
  Plan plan(prepared, result, options.steps);
  const double T = plan.halfStep_s();
  out.gains = defaultSimulationGains(prepared, result, kMjcfTimestep_s, options.armature_kgm2);
  applyGivenGains(options, out.gains);
  const double dt = chooseTimestep(out.gains, options);
  checkStability(out.gains, dt, chainJointNames(prepared));
  out.options.timestep_s = dt;
  const SimulationOptions& used = out.options;
  const long total_steps = std::lround(options.steps * T / dt);
  out.solve_status = toString(result.status);
  out.first_stance_sole = prepared.chain().stanceSole();
  out.second_stance_sole = otherSole(out.first_stance_sole);
  out.cost_J = result.evaluation.cost_J;
  const std::vector<double>& kp = out.gains.kp_Nm_per_rad;
  const std::vector<double>& kd = out.gains.kd_Nms_per_rad;

  const MjcfRobot robot = buildMjcf(prepared, simulatedRobotOptions(used));
  MujocoModel mj(robot.xml);
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  const Indices ix = indicesOf(m, robot);
  const JointLimitSet& limits = prepared.limits();

  // The state at t = 0⁺: the plan's joints, rates and trunk pose and twist.
  const PlanSample s0 = plan.at(0.0);
  Eigen::Vector3d v0_W, w0_W;
  trunkVelocity(plan, s0.X_W_trunk, v0_W, w0_W);
  setFreeJoint(m, d, s0.X_W_trunk, v0_W, w0_W);
  for (int i = 0; i < kChainJoints; ++i) {
    d->qpos[ix.qpos[static_cast<std::size_t>(i)]] = s0.q[i];
    d->qvel[ix.dof[static_cast<std::size_t>(i)]] = s0.qd[i];
  }

  SimulationTrace& tr = out.trace;
  tr.joints = robot.leg_joints;
  SimulationReport& rep = out.report;
  rep.steps_requested = options.steps;
  const double weight_N = prepared.chain().totalMass_kg() * kG_mps2;
  const double min_fz = 0.01 * weight_N;
  const long record_every = options.record_rate_Hz > 0.0
                                ? std::max(1L, std::lround(1.0 / (options.record_rate_Hz * dt)))
                                : 1L;
  const long delay_steps = std::lround(options.actuator_delay_s / dt);
  std::deque<Vector12d> pending;  // commands not yet applied (the delay line)

  std::array<Accumulator, kChainJoints> err, dtorque;
  std::array<double, kChainJoints> peak_applied{}, peak_planned{};
  std::array<long, kChainJoints> clipped{};
  Accumulator cop_diff, force_diff;
  long unloaded = 0, planned_loaded = 0;
  std::vector<double> slip(static_cast<std::size_t>(options.steps), 0.0);
  Eigen::Vector2d slip_origin = Eigen::Vector2d::Zero();
  int slip_step = -1;
  bool slip_loaded = false;
  const double sole_length_m = prepared.study().problem.contact.sole_length_m;
  long any_clipped = 0;
  double next_progress = 0.0;
  const double t_end = total_steps * dt;
  long n = 0, executed = 0;
  bool fell = false, cancelled = false;
  const PlanSample* last_plan = nullptr;
  PlanSample plan_t;
  for (; n <= total_steps; ++n) {
    const double t = n * dt;
    mj_step1(m, d);
    plan_t = plan.at(t);
    last_plan = &plan_t;
    Vector12d q, qd, command;
    for (int i = 0; i < kChainJoints; ++i) {
      q[i] = d->qpos[ix.qpos[static_cast<std::size_t>(i)]];
      qd[i] = d->qvel[ix.dof[static_cast<std::size_t>(i)]];
      const auto u = static_cast<std::size_t>(i);
      command[i] = plan_t.torque[i] + kp[u] * (plan_t.q[i] - q[i]) + kd[u] * (plan_t.qd[i] - qd[i]);
    }
    // The delay line: the command applied now is the one computed delay_steps ago (the first
    // one until then).
    pending.push_back(command);
    if (static_cast<long>(pending.size()) > delay_steps + 1) pending.pop_front();
    const Vector12d delayed = pending.front();
    ++executed;
    Vector12d applied;
    bool clipped_now = false;
    for (int i = 0; i < kChainJoints; ++i) {
      const double e = limits.effort_Nm[i];
      applied[i] = e > 0.0 ? std::clamp(delayed[i], -e, e) : delayed[i];
      if (applied[i] != delayed[i]) {
        ++clipped[static_cast<std::size_t>(i)];
        clipped_now = true;
      }
      d->ctrl[ix.actuator[static_cast<std::size_t>(i)]] = applied[i];
    }
    if (clipped_now) ++any_clipped;
    mj_step2(m, d);  // constraint forces at t with this control, then the state at t + dt

    // What happened at t.
    const int stance = plan_t.first ? (prepared.chain().stanceSole() == "r_sole" ? 0 : 1)
                                    : (prepared.chain().stanceSole() == "r_sole" ? 1 : 0);
    const GroundWrench w = soleWrench(m, d, ix, stance);
    const GroundWrench w_swing = soleWrench(m, d, ix, 1 - stance);
    const Eigen::Vector2d cop = copOf(w, min_fz), cop_plan = copOf(plan_t.ground, 0.0);
    const Eigen::Map<const Eigen::Vector3d> p_trunk(d->xpos + 3 * ix.trunk_body);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_trunk(d->xmat +
                                                                                 9 * ix.trunk_body);
    // xpos/xmat are from mj_step1 at t (mj_step2 does not recompute the kinematics).
    Pose X_W_trunk{R_trunk, p_trunk};
    for (int i = 0; i < kChainJoints; ++i) {
      const auto u = static_cast<std::size_t>(i);
      err[u].add(q[i] - plan_t.q[i]);
      dtorque[u].add(applied[i] - plan_t.torque[i]);
      peak_applied[u] = std::max(peak_applied[u], std::abs(applied[i]));
      peak_planned[u] = std::max(peak_planned[u], std::abs(plan_t.torque[i]));
    }
    if (plan_t.ground.force_S_N.z() > 0.0) {
      ++planned_loaded;
      if (std::isnan(cop.x())) {
        ++unloaded;
      } else {
        cop_diff.add((cop - cop_plan).norm());
      }
      force_diff.add((w.force_S_N - plan_t.ground.force_S_N).norm());
    }
    // Slip of the sole's centre, from where it first carried load in this half step.
    const int site = ix.sole_site[static_cast<std::size_t>(stance)];
    const Eigen::Map<const Eigen::Vector3d> p_S(d->site_xpos + 3 * site);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_S(d->site_xmat +
                                                                             9 * site);
    const Eigen::Vector2d p_centre =
        (p_S + R_S * Eigen::Vector3d(-sole_length_m / 2, 0.0, 0.0)).head<2>();
    if (plan_t.step != slip_step) {
      slip_step = plan_t.step;
      slip_loaded = false;
    }
    if (!slip_loaded && w.force_S_N.z() > min_fz) {
      slip_loaded = true;
      slip_origin = p_centre;
    }
    if (slip_loaded) {
      double& s_step = slip[static_cast<std::size_t>(slip_step)];
      s_step = std::max(s_step, (p_centre - slip_origin).norm());
    }
    if (n % record_every == 0 || n == total_steps) {
      tr.t_s.push_back(t);
      tr.step.push_back(plan_t.step);
      tr.stance.push_back(plan_t.first ? 0 : 1);
      tr.q_ref_rad.push_back(plan_t.q);
      tr.q_rad.push_back(q);
      tr.qd_ref_radps.push_back(plan_t.qd);
      tr.qd_radps.push_back(qd);
      tr.torque_planned_Nm.push_back(plan_t.torque);
      tr.torque_applied_Nm.push_back(applied);
      tr.X_W_trunk.push_back(X_W_trunk);
      tr.X_W_trunk_planned.push_back(plan_t.X_W_trunk);
      tr.force_sole_N.push_back(w.force_S_N);
      tr.force_planned_N.push_back(plan_t.ground.force_S_N);
      tr.cop_sole_m.push_back(cop);
      tr.cop_planned_m.push_back(cop_plan);
      tr.swing_contact_force_N.push_back(w_swing.force_S_N.z());
    }
    // A fall: the trunk too low or tilted from the plan's.
    const double z_plan = plan_t.X_W_trunk.p_AB.z();
    const double tilt =
        std::acos(std::clamp(X_W_trunk.R_AB.col(2).dot(plan_t.X_W_trunk.R_AB.col(2)), -1.0, 1.0));
    if (X_W_trunk.p_AB.z() < options.fall_height_fraction * z_plan) {
      fell = true;
      rep.fall_reason = "the trunk is at " + fmt("%.3g", X_W_trunk.p_AB.z()) + " m, below " +
                        fmt("%.0f", 100 * options.fall_height_fraction) + " % of the planned " +
                        fmt("%.3g", z_plan) + " m";
    } else if (tilt > options.fall_tilt_rad) {
      fell = true;
      rep.fall_reason = "the trunk is tilted " + fmt("%.1f", tilt * 180 / std::numbers::pi) +
                        "° from the plan's (the limit is " +
                        fmt("%.1f", options.fall_tilt_rad * 180 / std::numbers::pi) + "°)";
    } else if (d->warning[mjWARN_BADQACC].number > 0) {
      fell = true;
      rep.fall_reason =
          "MuJoCo's accelerations became invalid (the simulation is unstable: "
          "lower the timestep or the gains)";
    }
    if (fell) {
      rep.fall_time_s = t;
      break;
    }
    if (progress && t >= next_progress) {
      next_progress = t + kProgressEvery_s;
      if (!progress(t, t_end)) {
        cancelled = true;
        break;
      }
    }
  }
  const long simulated = std::min(n, total_steps);
  rep.simulated_time_s = simulated * dt;
  rep.completed = !cancelled;
  rep.walked_all = !fell && !cancelled;
  // Half steps finished before the fall (or the cancel); a fall at the very end, t = N T_s,
  // is in the last one.
  rep.steps_walked =
      fell ? std::min(options.steps - 1, static_cast<int>(std::floor(*rep.fall_time_s / T + 1e-9)))
           : (cancelled ? std::min(options.steps - 1,
                                   static_cast<int>(std::floor(rep.simulated_time_s / T + 1e-9)))
                        : options.steps);
  const long samples = std::max(1L, executed);
  for (int i = 0; i < kChainJoints; ++i) {
    const auto u = static_cast<std::size_t>(i);
    JointTracking j;
    j.joint = robot.leg_joints[u];
    j.kp_Nm_per_rad = kp[u];
    j.kd_Nms_per_rad = kd[u];
    j.rms_error_rad = err[u].rms();
    j.peak_error_rad = err[u].peak;
    j.rms_torque_difference_Nm = dtorque[u].rms();
    j.peak_applied_torque_Nm = peak_applied[u];
    j.peak_planned_torque_Nm = peak_planned[u];
    j.effort_limit_Nm = limits.effort_Nm[i];
    j.clipped_fraction = static_cast<double>(clipped[u]) / static_cast<double>(samples);
    rep.clipped_fraction += j.clipped_fraction / kChainJoints;
    rep.any_joint_clipped_fraction =
        static_cast<double>(any_clipped) / static_cast<double>(samples);
    rep.joints.push_back(j);
  }
  const int walked_steps = std::min(options.steps, rep.steps_walked + (fell || cancelled ? 1 : 0));
  rep.slip_per_step_m.assign(slip.begin(), slip.begin() + std::max(0, walked_steps));
  for (double s : rep.slip_per_step_m) rep.max_slip_m = std::max(rep.max_slip_m, s);
  rep.cop_rms_difference_m = cop_diff.rms();
  rep.cop_peak_difference_m = cop_diff.peak;
  rep.force_rms_difference_N = force_diff.rms();
  rep.force_peak_difference_N = force_diff.peak;
  rep.stance_unloaded_fraction =
      planned_loaded ? static_cast<double>(unloaded) / static_cast<double>(planned_loaded) : 0.0;
  if (last_plan && !tr.X_W_trunk.empty()) {
    const Pose& start = tr.X_W_trunk_planned.front();
    const Pose& plan_end = tr.X_W_trunk_planned.back();
    const Pose& end = tr.X_W_trunk.back();
    // Along the plan's direction of travel (the first stance sole's x is off it by the feet's
    // yaw), and across it (positive: to the left).
    const Eigen::Vector2d planned = (plan_end.p_AB - start.p_AB).head<2>();
    const Eigen::Vector2d reached = (end.p_AB - start.p_AB).head<2>();
    const Eigen::Vector2d along =
        planned.norm() > 0.0 ? Eigen::Vector2d(planned.normalized()) : Eigen::Vector2d::UnitX();
    rep.planned_distance_m = planned.norm();
    rep.reached_distance_m = reached.dot(along);
    rep.lateral_deviation_m =
        along.x() * (reached - planned).y() - along.y() * (reached - planned).x();
    rep.planned_heading_rad = yawOf(plan_end.R_AB);
    rep.planned_direction_rad =
        std::atan2(plan_end.p_AB.y() - start.p_AB.y(), plan_end.p_AB.x() - start.p_AB.x());
    rep.reached_direction_rad =
        std::atan2(end.p_AB.y() - start.p_AB.y(), end.p_AB.x() - start.p_AB.x());
    rep.reached_heading_rad = yawOf(end.R_AB);
  }
  if (cancelled) {
    rep.verdict = "cancelled at t = " + fmt("%.3f", rep.simulated_time_s) + " s";
  } else if (fell) {
    rep.verdict = "fell at t = " + fmt("%.3f", *rep.fall_time_s) + " s, in half step " +
                  std::to_string(rep.steps_walked + 1) + " of " + std::to_string(options.steps) +
                  ": " + rep.fall_reason;
  } else {
    rep.verdict = "walked all " + std::to_string(options.steps) +
                  " half steps: " + fmt("%.3f", rep.reached_distance_m) + " m of the planned " +
                  fmt("%.3f", rep.planned_distance_m) + " m";
  }
  rep.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace gs
