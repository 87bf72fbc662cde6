#include "gait/double_support.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace gs {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

constexpr double kTolerance = 1e-12;
constexpr int kMaxIterations = 60;

/// Pose error of `X` against `target`: [p_t − p; log(R_t Rᵀ)], in S.
Vector6d poseError(const Pose& target, const Pose& X) {
  Vector6d e;
  const Eigen::AngleAxisd aa(target.R_AB * X.R_AB.transpose());
  e << target.p_AB - X.p_AB, aa.angle() * aa.axis();
  return e;
}

/// Jacobian columns [a × (p − p_k); a] of a point p rigidly on the chain beyond joints
/// first…last (1-based), in S.
Matrix6d pointJacobian(const StanceChain& c, const ChainData& d, int first,
                       const Eigen::Vector3d& p) {
  Matrix6d J;
  for (int i = 0; i < 6; ++i) {
    const int k = first + i;
    const Eigen::Vector3d a = d.X_S_body[k].R_AB * c.joints()[k - 1].axis;
    J.col(i) << a.cross(p - d.X_S_body[k].p_AB), a;
  }
  return J;
}

int rootLinkFrame(const StanceChain& c) {
  return c.frameIndex(c.bodies()[kTrunkBody].name);
}

}  // namespace

Pose pelvisPose_S(const StanceChain& chain, const ChainData& data) {
  return framePose_S(chain, data, rootLinkFrame(chain));
}

DoubleSupportSolution solveDoubleSupport(const StanceChain& chain, ChainData& d,
                                         const DoubleSupportPose& p, const Vector12d* warm_start) {
  const double vals[7] = {p.swing_sole_x_m, p.swing_sole_y_m, p.swing_sole_yaw_rad, p.pelvis_x_m,
                          p.pelvis_y_m,     p.pelvis_z_m,     p.pelvis_pitch_rad};
  for (double v : vals) {
    if (!std::isfinite(v))
      throw std::invalid_argument("double-support pose: a parameter is not finite");
  }
  Pose pelvis_target;
  pelvis_target.p_AB = Eigen::Vector3d(p.pelvis_x_m, p.pelvis_y_m, p.pelvis_z_m);
  pelvis_target.R_AB =
      Eigen::AngleAxisd(p.pelvis_pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Pose sole_target;
  sole_target.p_AB = Eigen::Vector3d(p.swing_sole_x_m, p.swing_sole_y_m, 0.0);
  sole_target.R_AB =
      Eigen::AngleAxisd(p.swing_sole_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  DoubleSupportSolution s;
  if (warm_start != nullptr) {
    s.q = *warm_start;
  } else {
    for (int i = 0; i < kChainJoints; ++i) {
      const JointLimits& l = chain.joints()[i].limits;
      // One-sided joints (knees) start a quarter into their range, off the straight singularity.
      s.q[i] = (l.lower_rad >= 0.0 && l.upper_rad < 1e299)
                   ? l.lower_rad + 0.25 * (l.upper_rad - l.lower_rad)
                   : std::clamp(0.0, l.lower_rad, l.upper_rad);
    }
  }
  const Pose X_b6_root = chain.frames()[rootLinkFrame(chain)].X_body_link;

  // Newton on one leg: joints first…first+5 move `point` (a function of the FK) to `target`.
  auto solveLeg = [&](int first, const Pose& target, auto&& current, const char* leg) {
    double err = 0;
    for (int it = 0; it < kMaxIterations; ++it) {
      forwardKinematics(chain, d, s.q);
      const Pose X = current();
      const Vector6d e = poseError(target, X);
      err = e.cwiseAbs().maxCoeff();
      if (err < kTolerance) return;
      const Matrix6d J = pointJacobian(chain, d, first, X.p_AB);
      const Eigen::FullPivLU<Matrix6d> lu(J);
      if (lu.rank() < 6) break;
      s.q.segment<6>(first - 1) += lu.solve(e);
      ++s.iterations;
    }
    forwardKinematics(chain, d, s.q);
    err = poseError(target, current()).cwiseAbs().maxCoeff();
    if (!(err < kTolerance)) {  // NaN too: a target far out (1e300 m) makes Newton's error NaN
      std::ostringstream m;
      m << "double-support pose unreachable by the " << leg << " leg: pose error " << err
        << " left after Newton (pelvis at (" << p.pelvis_x_m << ", " << p.pelvis_y_m << ", "
        << p.pelvis_z_m << ") m, pitch " << p.pelvis_pitch_rad << " rad; rear sole at ("
        << p.swing_sole_x_m << ", " << p.swing_sole_y_m << ") m, yaw " << p.swing_sole_yaw_rad
        << " rad)";
      throw std::runtime_error(m.str());
    }
    s.residual = std::max(s.residual, err);
  };
  solveLeg(
      kStanceAnkleJoint, pelvis_target, [&] { return d.X_S_body[kTrunkBody] * X_b6_root; },
      "stance");
  solveLeg(
      kSwingHipJoint, sole_target, [&] { return d.X_S_body[kSwingSoleFrame]; }, "swing");

  // Sensitivities: J_s dq_s = dT_pelvis/dp,  J_w dq_w = dT_sole/dp − J_ws dq_s.
  forwardKinematics(chain, d, s.q);
  const Matrix6d J_s =
      pointJacobian(chain, d, kStanceAnkleJoint, (d.X_S_body[kTrunkBody] * X_b6_root).p_AB);
  const Eigen::Vector3d p_sole = d.X_S_body[kSwingSoleFrame].p_AB;
  const Matrix6d J_ws = pointJacobian(chain, d, kStanceAnkleJoint, p_sole);
  const Matrix6d J_w = pointJacobian(chain, d, kSwingHipJoint, p_sole);
  Eigen::Matrix<double, 6, 7> dTp =
      Eigen::Matrix<double, 6, 7>::Zero();  // pelvis target twist per p
  dTp(0, 3) = dTp(1, 4) = dTp(2, 5) = 1.0;
  dTp(4, 6) = 1.0;                                                        // pitch about y
  Eigen::Matrix<double, 6, 7> dTs = Eigen::Matrix<double, 6, 7>::Zero();  // sole target twist per p
  dTs(0, 0) = dTs(1, 1) = 1.0;
  dTs(5, 2) = 1.0;  // yaw about z
  const Eigen::Matrix<double, 6, 7> dqs = J_s.fullPivLu().solve(dTp);
  s.dq_dp.topRows<6>() = dqs;
  s.dq_dp.bottomRows<6>() = J_w.fullPivLu().solve(dTs - J_ws * dqs);
  return s;
}

}  // namespace gs
