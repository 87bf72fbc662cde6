#pragma once
// The cyclic half step walked over consecutive half steps, in a world frame (paper Fig. 4,
// eqs. 23–24): what the 3D playback and the robot-ready export both follow.
//  * half step 0: stance on the study's stance sole (chain A), joints q(t);
//  * half step 1: stance on the other sole (chain B). Its posture is the mirror image of half
//    step 0's: the URDF joint values are E q(t) written in chain A's order (E maps a posture
//    onto its mirror image with the legs' roles swapped, so at t = 0 it equals q(T_s), the
//    posture the previous half step ended in); chainBFromA re-orders them into chain B's
//    order by URDF joint, so the chain B forward kinematics is the engine's own;
//  * half step m + 1 stands where half step m's swing sole landed:
//    X_W_S(m+1) = X_W_S(m) · X_S_swingsole(m, T_s).
// World frame W = the first stance sole's frame S at t = 0 (REP 103: x forward, y left, z up).

#include <array>
#include <string>

#include "core/types.hpp"
#include "gait/leg_exchange.hpp"
#include "model/chain.hpp"
#include "model/model.hpp"

namespace gs {

class WalkFrames {
 public:
  WalkFrames() = default;
  /// Both stance chains of `model`: A on `stance_sole` (even half steps), B on the other sole
  /// (odd). Throws std::invalid_argument (from StanceChain::build) if the model is no biped,
  /// or if a joint of one chain is not on the other.
  WalkFrames(const Model& model, const std::string& stance_sole);

  const StanceChain& chain(bool first_sole) const { return first_sole ? chain_a_ : chain_b_; }
  /// u, URDF joint values listed in chain A's order, re-ordered into chain B's order.
  Vector12d chainBFromA(const Vector12d& u_chainA) const;
  /// Half step 0's last posture q(T_s) (chain A order) and E: fixes where every later half
  /// step's stance sole lies. Until then every half step stands on W.
  void setLanding(const Matrix12d& leg_exchange, const Vector12d& q_end_rad);
  /// Where half step m's stance sole lies in W.
  Pose X_W_stanceSole(int half_step) const;

 private:
  StanceChain chain_a_, chain_b_;
  /// perm_b_from_a_[i] = index in chain A's order of chain B's joint i (the same URDF joint).
  std::array<int, kChainJoints> perm_b_from_a_{};
  /// Swing sole at the end of a half step in its stance sole frame, for even (A) and odd (B)
  /// half steps.
  Pose X_S_landing_a_, X_S_landing_b_;
};

}  // namespace gs
