#include <cmath>
#include <stdexcept>
#include <string>

#include "dynamics/dynamics.hpp"
#include "dynamics/kernels.hpp"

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
  detail::jointRotationsT(chain, d, q);
}

void forwardKinematics(const StanceChain& chain, ChainData& d, const Vector12d& q) {
  jointRotations(chain, d, q);
  detail::forwardKinematicsPassT(chain, d);
}

void forwardKinematicsFromRotations(const StanceChain& chain, ChainData& d) {
  detail::forwardKinematicsPassT(chain, d);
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
  return detail::swingSoleJacobianT(chain, d);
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
