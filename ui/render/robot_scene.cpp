#include "ui/render/robot_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gs::ui {

std::size_t RecordedWalk::sampleAt(double t) const {
  if (t_s.empty()) return 0;
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  return it == t_s.begin() ? 0 : static_cast<std::size_t>(it - t_s.begin()) - 1;
}

void RecordedWalk::check() const {
  const std::size_t n = t_s.size();
  auto same = [n](std::size_t size, const char* what, bool optional = false) {
    if (size == n || (optional && size == 0)) return;
    throw std::invalid_argument(std::string("RecordedWalk: ") + what + " has " +
                                std::to_string(size) + " samples, t_s has " + std::to_string(n));
  };
  same(half_step.size(), "half_step");
  same(stance.size(), "stance");
  same(X_W_trunk.size(), "X_W_trunk");
  same(q_rad.size(), "q_rad");
  same(X_W_trunk_ghost.size(), "X_W_trunk_ghost", true);
  same(q_ghost_rad.size(), hasGhost() ? "q_ghost_rad" : "q_ghost_rad (without X_W_trunk_ghost)",
       !hasGhost());
  same(cop_stance_m.size(), "cop_stance_m", true);
  same(force_stance_N.size(), "force_stance_N", cop_stance_m.empty());
}

RobotScene::RobotScene(const Model& model, std::vector<LinkVisual> visuals)
    : model_(model), visuals_(std::move(visuals)) {
  for (const LinkVisual& v : visuals_) {
    if (v.link < 0 || v.link >= static_cast<int>(model_.links().size())) {
      throw std::invalid_argument("RobotScene: visual of mesh '" + v.mesh.path +
                                  "' names link index " + std::to_string(v.link) + "; the model '" +
                                  model_.name() + "' has " + std::to_string(model_.links().size()) +
                                  " links");
    }
  }
  root_frame_ = model_.rootLink();
  rebuildChains("r_sole");
}

RobotScene RobotScene::load(const Model& model, std::vector<std::string>* warnings) {
  return RobotScene(model, loadModelMeshes(model, warnings));
}

void RobotScene::rebuildChains(const std::string& stance_sole) {
  try {
    walk_ = WalkFrames(model_, stance_sole);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("RobotScene: ") + e.what());
  }
}

void RobotScene::setGait(const GaitViewData& gait) {
  if (gait.empty()) {
    has_gait_ = false;
    gait_ = GaitViewData{};
    step_duration_s_ = 0.0;
    rebuildChains("r_sole");
    return;
  }
  if (!(gait.step_duration_s > 0.0) || !std::isfinite(gait.step_duration_s)) {
    throw std::invalid_argument("RobotScene::setGait: step_duration_s is " +
                                std::to_string(gait.step_duration_s) +
                                "; expected a finite T_s > 0");
  }
  rebuildChains(gait.stance_sole);
  for (int i = 0; i < kChainJoints; ++i) {
    if (gait.joint_names[i] != walk_.chain(true).joints()[i].name) {
      throw std::invalid_argument("RobotScene::setGait: joint " + std::to_string(i) +
                                  " of the gait is '" + gait.joint_names[i] + "', the model '" +
                                  model_.name() + "' has '" + walk_.chain(true).joints()[i].name +
                                  "' there (another model?)");
    }
  }
  gait_ = gait;
  has_gait_ = true;
  step_duration_s_ = gait.step_duration_s;
  walk_.setLanding(gait_.leg_exchange, gait_.qAt(step_duration_s_));
}

Vector12d RobotScene::mirroredQ(const Vector12d& q_chainA) const {
  // u = E q: the mirror posture's URDF joint values, listed in chain A's order.
  return walk_.chainBFromA(gait_.leg_exchange * q_chainA);
}

Pose RobotScene::X_W_stanceSole(int half_step) const {
  return walk_.X_W_stanceSole(half_step);
}

RobotPose RobotScene::poseAt(double t_s, int half_steps) const {
  half_steps = std::max(1, half_steps);
  if (!has_gait_) return poseInStep(0, 0.0);
  const double T = step_duration_s_;
  const double t = std::clamp(std::isfinite(t_s) ? t_s : 0.0, 0.0, half_steps * T);
  const int m = std::min(half_steps - 1, static_cast<int>(std::floor(t / T)));
  return poseInStep(m, t - m * T);
}

RobotPose RobotScene::poseInStep(int half_step, double t_in_step_s) const {
  RobotPose p;
  p.half_step = std::max(0, half_step);
  p.t_in_step_s = has_gait_ ? std::clamp(t_in_step_s, 0.0, step_duration_s_) : 0.0;
  p.stance_is_first_sole = p.half_step % 2 == 0;
  const StanceChain& chain = walk_.chain(p.stance_is_first_sole);
  if (has_gait_) {
    const Vector12d q = gait_.qAt(p.t_in_step_s);
    p.q_rad = p.stance_is_first_sole ? q : mirroredQ(q);
  }
  ChainData data;
  forwardKinematics(chain, data, p.q_rad);
  const Pose X_W_S = X_W_stanceSole(p.half_step);
  p.X_W_stance_sole = X_W_S;
  p.X_W_swing_sole = X_W_S * data.X_S_body[kChainBodies];

  p.X_W_visual.reserve(visuals_.size());
  for (const LinkVisual& v : visuals_)
    p.X_W_visual.push_back(X_W_S * framePose_S(chain, data, v.link) * v.X_L_visual);

  p.p_W_chain_m.reserve(kChainBodies + 1);
  for (int k = 0; k <= kChainBodies; ++k) p.p_W_chain_m.push_back(X_W_S * data.X_S_body[k].p_AB);

  const ChainFrame& root = chain.frames()[root_frame_];
  const Pose X_W_root = X_W_S * data.X_S_body[root.body] * root.X_body_link;
  const Eigen::Vector3d p_W_trunk_com =
      X_W_S * data.X_S_body[root.body] * chain.bodies()[root.body].p_B_com_m;
  p.p_W_trunk_m = {X_W_root.p_AB, X_W_root.p_AB + 2.0 * (p_W_trunk_com - X_W_root.p_AB)};
  p.p_W_com_m = X_W_S * centerOfMass_S(chain, data);
  return p;
}

RobotPose RobotScene::poseFromTrunk(const Pose& X_W_trunk, const Vector12d& q_chainA_rad,
                                    bool stance_on_first_sole, int half_step,
                                    double t_in_step_s) const {
  RobotPose p;
  p.half_step = std::max(0, half_step);
  p.t_in_step_s = t_in_step_s;
  p.stance_is_first_sole = stance_on_first_sole;
  p.q_rad = stance_on_first_sole ? q_chainA_rad : walk_.chainBFromA(q_chainA_rad);
  // Chain A's kinematics from its sole S, then the whole figure moved so that the root link
  // lands on X_W_trunk: X_W_S = X_W_trunk · X_S_root⁻¹.
  const StanceChain& chain = walk_.chain(true);
  ChainData data;
  forwardKinematics(chain, data, q_chainA_rad);
  const ChainFrame& root = chain.frames()[root_frame_];
  const Pose X_S_root = data.X_S_body[root.body] * root.X_body_link;
  const Pose X_W_S = X_W_trunk * X_S_root.inverse();
  const Pose X_W_other = X_W_S * data.X_S_body[kChainBodies];
  p.X_W_stance_sole = stance_on_first_sole ? X_W_S : X_W_other;
  p.X_W_swing_sole = stance_on_first_sole ? X_W_other : X_W_S;

  p.X_W_visual.reserve(visuals_.size());
  for (const LinkVisual& v : visuals_)
    p.X_W_visual.push_back(X_W_S * framePose_S(chain, data, v.link) * v.X_L_visual);
  p.p_W_chain_m.reserve(kChainBodies + 1);
  for (int k = 0; k <= kChainBodies; ++k) p.p_W_chain_m.push_back(X_W_S * data.X_S_body[k].p_AB);
  if (!stance_on_first_sole) std::reverse(p.p_W_chain_m.begin(), p.p_W_chain_m.end());
  const Eigen::Vector3d p_W_trunk_com =
      X_W_S * data.X_S_body[root.body] * chain.bodies()[root.body].p_B_com_m;
  const Eigen::Vector3d p_W_root = X_W_trunk.p_AB;
  p.p_W_trunk_m = {p_W_root, p_W_root + 2.0 * (p_W_trunk_com - p_W_root)};
  p.p_W_com_m = X_W_S * centerOfMass_S(chain, data);
  return p;
}

Eigen::AlignedBox3d RobotScene::bounds(const RobotPose& pose) const {
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < visuals_.size() && i < pose.X_W_visual.size(); ++i) {
    const Pose& X = pose.X_W_visual[i];
    for (const Eigen::Vector3f& p : visuals_[i].mesh.positions_m) box.extend(X * p.cast<double>());
  }
  for (const Eigen::Vector3d& p : pose.p_W_chain_m) box.extend(p);
  for (const Eigen::Vector3d& p : pose.p_W_trunk_m) box.extend(p);
  return box;
}

Eigen::AlignedBox3d RobotScene::playbackBounds(int half_steps) const {
  half_steps = std::max(1, half_steps);
  if (!has_gait_) return bounds(poseInStep(0, 0.0));
  Eigen::AlignedBox3d box;
  constexpr int kPerStep = 8;
  for (int m = 0; m < half_steps; ++m) {
    for (int k = 0; k <= kPerStep; ++k)
      box.extend(bounds(poseInStep(m, step_duration_s_ * k / kPerStep)));
  }
  return box;
}

}  // namespace gs::ui
