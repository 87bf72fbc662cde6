#include <cmath>
#include <stdexcept>
#include <string>

#include "dynamics/dynamics.hpp"
#include "dynamics/joint_rotation.hpp"

namespace gs {

namespace detail {
void requireFinite(const StanceChain& chain, const Vector12d& v, const char* what) {
  for (int i = 0; i < kChainJoints; ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] (" +
                                  chain.joints()[i].name + ") is " + std::to_string(v[i]) +
                                  "; expected a finite number");
    }
  }
}
}  // namespace detail

void jointRotations(const StanceChain& chain, ChainData& d, const Vector12d& q) {
  detail::requireFinite(chain, q, "q");
  for (int k = 1; k <= kChainJoints; ++k) {
    const ChainJoint& j = chain.joints()[k - 1];
    const double c = std::cos(q[k - 1]);
    double s = std::sin(q[k - 1]);
    if (j.axis_kind == AxisKind::NegX || j.axis_kind == AxisKind::NegY ||
        j.axis_kind == AxisKind::NegZ) {
      s = -s;  // Rot(-e, q) = Rot(e, -q)
    }
    d.cos_q[k] = c;
    d.sin_q[k] = s;
    Eigen::Matrix3d Rj;
    switch (j.axis_kind) {
      case AxisKind::PosX:
      case AxisKind::NegX: Rj << 1, 0, 0, 0, c, -s, 0, s, c; break;
      case AxisKind::PosY:
      case AxisKind::NegY: Rj << c, 0, s, 0, 1, 0, -s, 0, c; break;
      case AxisKind::PosZ:
      case AxisKind::NegZ: Rj << c, -s, 0, s, c, 0, 0, 0, 1; break;
      case AxisKind::General:
        Rj = Eigen::AngleAxisd(q[k - 1], j.axis).toRotationMatrix();
        break;
    }
    d.R_prev[k] = j.fixed_rotation_is_identity ? Rj : Eigen::Matrix3d(j.X_prev_zero.R_AB * Rj);
  }
}

void forwardKinematics(const StanceChain& chain, ChainData& d, const Vector12d& q) {
  jointRotations(chain, d, q);
  d.X_S_body[0] = Pose{};
  for (int k = 1; k <= kChainJoints; ++k) {
    const Pose X_prev_k{d.R_prev[k], chain.joints()[k - 1].X_prev_zero.p_AB};
    d.X_S_body[k] = d.X_S_body[k - 1] * X_prev_k;
  }
  d.X_S_body[13] = d.X_S_body[12] * chain.X_swingfoot_swingsole();
}

Pose framePose_S(const StanceChain& chain, const ChainData& d, int frame) {
  if (frame < 0 || frame >= static_cast<int>(chain.frames().size())) {
    throw std::invalid_argument("framePose_S: frame index " + std::to_string(frame) +
                                " is out of range");
  }
  const ChainFrame& f = chain.frames()[frame];
  return d.X_S_body[f.body] * f.X_body_link;
}

Matrix6x12d swingSoleJacobian_S(const StanceChain& chain, const ChainData& d) {
  Matrix6x12d J;
  const Eigen::Vector3d& p_sole = d.X_S_body[13].p_AB;
  for (int k = 1; k <= kChainJoints; ++k) {
    const Eigen::Vector3d a_S = d.X_S_body[k].R_AB * chain.joints()[k - 1].axis;
    J.col(k - 1) << a_S.cross(p_sole - d.X_S_body[k].p_AB), a_S;
  }
  return J;
}

Eigen::Vector3d centerOfMass_S(const StanceChain& chain, const ChainData& d) {
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int k = 0; k < kChainBodies; ++k) {
    const ChainBody& b = chain.bodies()[k];
    h += b.mass_kg * (d.X_S_body[k] * b.p_B_com_m);
  }
  return h / chain.totalMass_kg();
}

std::optional<Eigen::Vector2d> centerOfPressure_S(const GroundWrench& w) {
  const double fz = w.force_S_N.z();
  if (!(fz > 0.0)) return std::nullopt;
  // Moment about p = (x, y, 0) has no tangential part: M_x - y F_z = 0, M_y + x F_z = 0.
  return Eigen::Vector2d(-w.moment_S_Nm.y() / fz, w.moment_S_Nm.x() / fz);
}

}  // namespace gs
