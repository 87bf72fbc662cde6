#pragma once
// Applying R_{k-1,k}(q_k) and its transpose without building products of full matrices:
// a principal axis with an identity fixed rotation needs four multiplications, not nine.
// Internal to the dynamics algorithms.

#include "dynamics/data.hpp"
#include "model/chain.hpp"

namespace gs::detail {

/// R^T v: a vector of body k-1's frame expressed in body k's frame.
inline Eigen::Vector3d rotT(const ChainJoint& j, const ChainData& d, int k, const Eigen::Vector3d& v) {
  if (!j.fixed_rotation_is_identity || j.axis_kind == AxisKind::General) {
    return d.R_prev[k].transpose() * v;
  }
  const double c = d.cos_q[k], s = d.sin_q[k];
  switch (j.axis_kind) {
    case AxisKind::PosX:
    case AxisKind::NegX: return {v.x(), c * v.y() + s * v.z(), -s * v.y() + c * v.z()};
    case AxisKind::PosY:
    case AxisKind::NegY: return {c * v.x() - s * v.z(), v.y(), s * v.x() + c * v.z()};
    default: return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
  }
}

/// R v: a vector of body k's frame expressed in body k-1's frame.
inline Eigen::Vector3d rot(const ChainJoint& j, const ChainData& d, int k, const Eigen::Vector3d& v) {
  if (!j.fixed_rotation_is_identity || j.axis_kind == AxisKind::General) {
    return d.R_prev[k] * v;
  }
  const double c = d.cos_q[k], s = d.sin_q[k];
  switch (j.axis_kind) {
    case AxisKind::PosX:
    case AxisKind::NegX: return {v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z()};
    case AxisKind::PosY:
    case AxisKind::NegY: return {c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z()};
    default: return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
  }
}

/// Throws std::invalid_argument naming the first non-finite entry of a joint vector.
void requireFinite(const StanceChain& chain, const Vector12d& v, const char* what);

}  // namespace gs::detail
