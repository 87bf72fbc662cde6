#pragma once
// Applying R_{k-1,k}(q_k) and its transpose without building products of full matrices:
// a principal axis with an identity fixed rotation needs four multiplications, not nine.
// Internal to the dynamics algorithms; templated on the scalar (double or a dual number).

#include "dynamics/data.hpp"
#include "model/chain.hpp"

namespace gs::detail {

/// R^T v: a vector of body k-1's frame expressed in body k's frame.
template <class S, class V>
inline Vector3T<S> rotT(const ChainJoint& j, const ChainDataT<S>& d, int k, const V& v) {
  if (!j.fixed_rotation_is_identity || j.axis_kind == AxisKind::General) {
    return d.R_prev[k].transpose() * v;
  }
  const S& c = d.cos_q[k];
  const S& s = d.sin_q[k];
  switch (j.axis_kind) {
    case AxisKind::PosX:
    case AxisKind::NegX: return Vector3T<S>(v.x(), c * v.y() + s * v.z(), -s * v.y() + c * v.z());
    case AxisKind::PosY:
    case AxisKind::NegY: return Vector3T<S>(c * v.x() - s * v.z(), v.y(), s * v.x() + c * v.z());
    default: return Vector3T<S>(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z());
  }
}

/// R v: a vector of body k's frame expressed in body k-1's frame.
template <class S, class V>
inline Vector3T<S> rot(const ChainJoint& j, const ChainDataT<S>& d, int k, const V& v) {
  if (!j.fixed_rotation_is_identity || j.axis_kind == AxisKind::General) {
    return d.R_prev[k] * v;
  }
  const S& c = d.cos_q[k];
  const S& s = d.sin_q[k];
  switch (j.axis_kind) {
    case AxisKind::PosX:
    case AxisKind::NegX: return Vector3T<S>(v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z());
    case AxisKind::PosY:
    case AxisKind::NegY: return Vector3T<S>(c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z());
    default: return Vector3T<S>(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
  }
}

/// Throws std::invalid_argument naming the first non-finite entry of a joint vector.
void requireFinite(const StanceChain& chain, const Vector12d& v, const char* what);

}  // namespace gs::detail
