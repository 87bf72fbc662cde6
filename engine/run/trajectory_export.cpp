#include "run/trajectory_export.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "dynamics/dynamics.hpp"
#include "gait/walk.hpp"
#include "run/result.hpp"

namespace gs {
namespace {

constexpr double kMaxRate_Hz = 1e5;
constexpr int kMaxSteps = 1000;
constexpr double kMaxRows = 1e7;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string number(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace

void checkTrajectoryExportOptions(const TrajectoryExportOptions& o, double T_s) {
  if (!std::isfinite(o.rate_Hz) || !(o.rate_Hz > 0.0) || o.rate_Hz > kMaxRate_Hz) {
    throw std::invalid_argument(
        "the export rate must be a number of samples per second above 0 "
        "and at most 100000 Hz; it is " +
        number(o.rate_Hz));
  }
  if (o.steps < 1 || o.steps > kMaxSteps) {
    throw std::invalid_argument("the export needs 1 to 1000 steps; it is " +
                                std::to_string(o.steps));
  }
  if (!std::isfinite(T_s) || !(T_s > 0.0)) {
    throw std::invalid_argument("the gait's step duration T_s is " + number(T_s) +
                                "; an export needs T_s > 0");
  }
  // trajectorySampleCount's count, in double: T_s may be anything here.
  const double rows = std::floor(o.steps * T_s * o.rate_Hz + 1e-9) + 1.0;
  if (rows > kMaxRows) {
    throw std::invalid_argument("the export would have " + number(rows) + " rows (" +
                                std::to_string(o.steps) + " steps of " + number(T_s) + " s at " +
                                number(o.rate_Hz) +
                                " Hz); at most 10000000: lower the rate or the steps");
  }
}

long long trajectorySampleCount(const TrajectoryExportOptions& o, double T_s) {
  return static_cast<long long>(std::floor(o.steps * T_s * o.rate_Hz + 1e-9)) + 1;
}

ExportedTrajectory exportTrajectory(const PreparedStudy& prepared, const SolveResult& result,
                                    const TrajectoryExportOptions& options) {
  const GaitParametrization& param = prepared.problem().parametrization();
  const double T = param.timing().step_duration_s;
  checkTrajectoryExportOptions(options, T);
  const HalfStep& h = result.evaluation.step;
  if (h.t_s.empty() || h.spline_data.rows() != param.spline().dataSize()) {
    throw std::invalid_argument("the solve has no gait to export (it ended " +
                                std::string(toString(result.status)) +
                                " before its first evaluation)");
  }
  const Model& model = prepared.model();
  const StanceChain& chain_a = prepared.chain();
  WalkFrames walk(model, chain_a.stanceSole());
  const Matrix12d& E = param.legExchange().E();
  walk.setLanding(E, h.qT);

  ExportedTrajectory x;
  x.options = options;
  x.step_duration_s = T;
  x.first_stance_sole = chain_a.stanceSole();
  x.base_link = model.links()[static_cast<std::size_t>(model.rootLink())].name;
  x.second_stance_sole = otherSole(x.first_stance_sole);
  // The leg joints by leg, right then left, each from the trunk to the foot (the biped
  // analysis's legs): column c is chain A's joint order_a[c].
  std::array<int, kChainJoints> order_a{};
  int c = 0;
  for (const char* side : {"right", "left"}) {
    for (const LegInfo& leg : prepared.biped().legs) {
      if (leg.side != side) continue;
      for (const std::string& name : leg.joints) {
        for (int i = 0; i < kChainJoints; ++i) {
          if (chain_a.joints()[i].name == name && c < kChainJoints) order_a[c++] = i;
        }
      }
    }
  }
  if (c != kChainJoints) {
    throw std::invalid_argument("the biped analysis names " + std::to_string(c) +
                                " of the chain's 12 leg joints; cannot order the columns");
  }
  for (int i : order_a) {
    x.joint_names.push_back(chain_a.joints()[i].name);
    x.joint_is_prismatic.push_back(false);
  }
  x.leg_joints = kChainJoints;
  std::vector<double> locked_values;
  for (const LockedJoint& j : prepared.biped().locked) {
    if (j.type != JointType::Revolute && j.type != JointType::Continuous &&
        j.type != JointType::Prismatic)
      continue;
    x.joint_names.push_back(j.name);
    x.joint_is_prismatic.push_back(j.type == JointType::Prismatic);
    locked_values.push_back(j.value);
  }
  const int joints = static_cast<int>(x.joint_names.size());
  const auto samples = static_cast<int>(trajectorySampleCount(options, T));
  x.t_s.reserve(samples);
  x.step.reserve(samples);
  x.X_W_base.reserve(samples);
  x.p_W_com_m.reserve(samples);
  x.position.resize(samples, joints);
  x.velocity.resize(samples, joints);
  const double angle = options.degrees ? kRadToDeg : 1.0;
  ChainData data;
  int last_m = -1;
  Pose X_W_S;
  for (int k = 0; k < samples; ++k) {
    const double t = k / options.rate_Hz;
    int m = static_cast<int>(std::floor(t / T + 1e-9));
    m = std::clamp(m, 0, options.steps - 1);
    const double t_in = std::clamp(t - m * T, 0.0, T);
    const JointState s = param.stateAt(h, t_in);
    const bool first = m % 2 == 0;
    // URDF joint values in chain A's order: q(t) on even steps, E q(t) on odd ones.
    const Vector12d u = first ? s.q_rad : Vector12d(E * s.q_rad);
    const Vector12d ud = first ? s.qd_radps : Vector12d(E * s.qd_radps);
    for (int c = 0; c < kChainJoints; ++c) {
      x.position(k, c) = angle * u[order_a[c]];
      x.velocity(k, c) = angle * ud[order_a[c]];
    }
    for (int c = kChainJoints; c < joints; ++c) {
      const double v = locked_values[c - kChainJoints];
      x.position(k, c) = x.joint_is_prismatic[c] ? v : angle * v;
      x.velocity(k, c) = 0.0;
    }
    if (m != last_m) {
      X_W_S = walk.X_W_stanceSole(m);
      last_m = m;
    }
    const StanceChain& chain = walk.chain(first);
    forwardKinematics(chain, data, first ? u : walk.chainBFromA(u));
    x.t_s.push_back(t);
    x.step.push_back(m);
    x.X_W_base.push_back(X_W_S * framePose_S(chain, data, model.rootLink()));
    x.p_W_com_m.push_back(X_W_S * centerOfMass_S(chain, data));
  }
  return x;
}

std::string trajectoryCsv(const ExportedTrajectory& x) {
  std::string out = "t_s,step,stance_sole";
  const bool deg = x.options.degrees;
  const auto joints = static_cast<int>(x.joint_names.size());
  for (int c = 0; c < joints; ++c)
    out += ",q_" + x.joint_names[c] + (x.joint_is_prismatic[c] ? "_m" : deg ? "_deg" : "_rad");
  for (int c = 0; c < joints; ++c)
    out += ",qd_" + x.joint_names[c] +
           (x.joint_is_prismatic[c] ? "_mps"
            : deg                   ? "_degps"
                                    : "_radps");
  out += ",base_x_m,base_y_m,base_z_m,base_qw,base_qx,base_qy,base_qz,com_x_m,com_y_m,com_z_m\n";
  for (std::size_t k = 0; k < x.t_s.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    out += csvNumber(x.t_s[k], 12) + ',' + std::to_string(x.step[k]) + ',' +
           (x.step[k] % 2 == 0 ? x.first_stance_sole : x.second_stance_sole);
    for (int c = 0; c < joints; ++c) out += ',' + csvNumber(x.position(r, c), 12);
    for (int c = 0; c < joints; ++c) out += ',' + csvNumber(x.velocity(r, c), 12);
    const Pose& X = x.X_W_base[k];
    Eigen::Quaterniond q(X.R_AB);
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign throughout: w >= 0
    for (double v : {X.p_AB.x(), X.p_AB.y(), X.p_AB.z(), q.w(), q.x(), q.y(), q.z()})
      out += ',' + csvNumber(v, 12);
    for (double v : {x.p_W_com_m[k].x(), x.p_W_com_m[k].y(), x.p_W_com_m[k].z()})
      out += ',' + csvNumber(v, 12);
    out += '\n';
  }
  return out;
}

}  // namespace gs
