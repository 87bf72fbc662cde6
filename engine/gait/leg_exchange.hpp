#pragma once
// The leg exchange E of the cyclic gait (paper eqs. 23–24): the next half step is the mirror
// image, about the pelvis's sagittal plane (y = 0 of the root frame), of the current one with
// the legs' roles swapped. In chain coordinates E is anti-diagonal: (E q)_i = σ_i q_{11−i},
// σ = +1 for joints whose axis is normal to the mirror plane (pitch, knee) and −1 for joints
// whose axis lies in it (roll, yaw), as read from the model, not from joint names.

#include <Eigen/Core>

#include "model/chain.hpp"
#include "model/model.hpp"

namespace gs {

using Matrix12d = Eigen::Matrix<double, kChainJoints, kChainJoints>;

class LegExchange {
 public:
  /// Checks that the model is left-right symmetric (joint origins, axes, body masses, COMs,
  /// inertias and the soles mirror onto each other to 1e-9) and builds E. Throws
  /// std::invalid_argument naming the first asymmetric joint or body.
  static LegExchange build(const Model& model, const StanceChain& chain);

  const Matrix12d& E() const { return E_; }
  /// σ_i of the anti-diagonal.
  const Vector12d& signs() const { return sigma_; }
  Vector12d apply(const Vector12d& q) const { return E_ * q; }

 private:
  Matrix12d E_ = Matrix12d::Zero();
  Vector12d sigma_ = Vector12d::Zero();
};

}  // namespace gs
