#include "gait/walk.hpp"

#include <stdexcept>

#include "dynamics/dynamics.hpp"

namespace gs {

WalkFrames::WalkFrames(const Model& model, const std::string& stance_sole)
    : chain_a_(StanceChain::build(model, stance_sole)),
      chain_b_(StanceChain::build(model, otherSole(stance_sole))) {
  for (int i = 0; i < kChainJoints; ++i) {
    const int urdf = chain_b_.joints()[i].urdf_joint;
    int found = -1;
    for (int j = 0; j < kChainJoints; ++j) {
      if (chain_a_.joints()[j].urdf_joint == urdf) found = j;
    }
    if (found < 0) {
      throw std::invalid_argument("joint '" + chain_b_.joints()[i].name + "' of the " +
                                  chain_b_.stanceSole() + " chain is not on the " + stance_sole +
                                  " chain");
    }
    perm_b_from_a_[i] = found;
  }
}

Vector12d WalkFrames::chainBFromA(const Vector12d& u) const {
  Vector12d q_b;
  for (int i = 0; i < kChainJoints; ++i) q_b[i] = u[perm_b_from_a_[i]];
  return q_b;
}

void WalkFrames::setLanding(const Matrix12d& E, const Vector12d& q_end) {
  ChainData data;
  forwardKinematics(chain_a_, data, q_end);
  X_S_landing_a_ = data.X_S_body[kChainBodies];
  forwardKinematics(chain_b_, data, chainBFromA(E * q_end));
  X_S_landing_b_ = data.X_S_body[kChainBodies];
}

Pose WalkFrames::X_W_stanceSole(int half_step) const {
  Pose X;
  for (int m = 0; m < half_step; ++m) X = X * (m % 2 == 0 ? X_S_landing_a_ : X_S_landing_b_);
  return X;
}

}  // namespace gs
