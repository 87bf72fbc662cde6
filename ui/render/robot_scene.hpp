#pragma once
// What the 3D view shows, without any GL: the robot's visuals and stick figure posed in the
// world at a playback time over N half steps. Multi-step playback follows the cyclic gait's
// leg exchange as the engine's WalkFrames does (engine/gait/walk.hpp), half step 0 with
// q(t) = GaitViewData::qAt(t). World frame W = the first stance sole's frame S (REP 103:
// x forward, y left, z up).
// A RobotScene is a value: built once from a Model, shared read-only; poseAt allocates only
// its result.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dynamics/dynamics.hpp"
#include "gait/walk.hpp"
#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::ui {

/// The robot at one instant, in the world frame W (m).
struct RobotPose {
  int half_step = 0;                    ///< m, 0-based
  double t_in_step_s = 0.0;             ///< time inside half step m, in [0, T_s]
  bool stance_is_first_sole = true;     ///< m even: stance on the study's stance sole
  Vector12d q_rad = Vector12d::Zero();  ///< joint values in the current stance chain's order
  /// Pose of every visual, indexed like RobotScene::visuals():
  /// X_W_visual = X_W_S · X_S_link · X_L_visual.
  std::vector<Pose> X_W_visual;
  /// Stick figure, one polyline in chain order: the stance sole origin, the 12 joint origins
  /// (stance ankle roll … swing ankle roll), the swing sole origin. 14 points in W (m).
  std::vector<Eigen::Vector3d> p_W_chain_m;
  /// The trunk: from the pelvis (the root link's origin) to the trunk body's centre of mass,
  /// doubled (about the top of the torso). 2 points in W (m).
  std::vector<Eigen::Vector3d> p_W_trunk_m;
  Eigen::Vector3d p_W_com_m = Eigen::Vector3d::Zero();  ///< the whole robot's centre of mass
  Pose X_W_stance_sole;                                 ///< S of half step m in W
  Pose X_W_swing_sole;
};

/// A walk recorded sample by sample (a simulation), which the 3D view can play instead of the
/// gait's own motion (GaitGlView::setRecordedWalk): per sample its time, half step and stance
/// sole, the trunk's pose and the joints in chain A order (RobotScene::poseFromTrunk); and
/// optionally a second motion drawn as the ghost (the plan) and the stance foot's contact
/// force at its CoP, both in the stance sole's own frame.
struct RecordedWalk {
  std::vector<double> t_s;            ///< increasing, from 0 (s)
  std::vector<int> half_step;         ///< m, 0-based
  std::vector<int> stance;            ///< 0: the study's stance sole (chain A's), 1: the other
  std::vector<Pose> X_W_trunk;        ///< the root link in W
  std::vector<Vector12d> q_rad;       ///< chain A order
  std::vector<Pose> X_W_trunk_ghost;  ///< empty: no ghost
  std::vector<Vector12d> q_ghost_rad;
  std::vector<Eigen::Vector2d> cop_stance_m;    ///< empty, or per sample (NaN: no load)
  std::vector<Eigen::Vector3d> force_stance_N;  ///< with cop_stance_m
  bool empty() const { return t_s.empty(); }
  bool hasGhost() const { return !X_W_trunk_ghost.empty(); }
  /// The last sample at or before t (the first before it, the last after the end).
  std::size_t sampleAt(double t_s_query) const;
  /// Throws std::invalid_argument naming the first array whose length is not t_s's.
  void check() const;
};

class RobotScene {
 public:
  /// Builds both stance chains (stance on "r_sole" and on "l_sole") of `model` and keeps the
  /// visuals. Throws std::invalid_argument (from StanceChain::build) if the model is no biped,
  /// or naming the visual whose link index is out of range.
  RobotScene(const Model& model, std::vector<LinkVisual> visuals);
  /// The same with the meshes read from disk (loadModelMeshes). Without `warnings`, throws
  /// std::invalid_argument naming the link and the mesh file that cannot be read; with it,
  /// such a link is drawn as its inertia-equivalent box and the warning is added there.
  static RobotScene load(const Model& model, std::vector<std::string>* warnings = nullptr);

  /// The gait to play back; empty view data plays the zero posture on r_sole. Throws
  /// std::invalid_argument if the view data's stance sole or joint names do not match this
  /// model's chain.
  void setGait(const GaitViewData& gait);
  bool hasGait() const { return has_gait_; }
  /// T_s (s); 0 without a gait.
  double stepDuration_s() const { return step_duration_s_; }

  /// The pose at playback time t (s) over `half_steps` ≥ 1 half steps; t is clamped into
  /// [0, half_steps · T_s]. At t = m T_s exactly (0 < m < half_steps) half step m is shown
  /// at its start (the same posture as half step m − 1's end).
  RobotPose poseAt(double t_s, int half_steps = 1) const;
  /// The pose of half step m at time t_in_step (s, clamped into [0, T_s]).
  RobotPose poseInStep(int half_step, double t_in_step_s) const;

  /// The robot posed by its trunk instead of its stance sole: the root link (the trunk the
  /// legs hang from) at X_W_trunk and the joints at q (chain A order: the study's stance
  /// chain, whatever foot stands), as a simulator reports it. `stance_on_first_sole` says
  /// which sole is the stance one (X_W_stance_sole, the stick figure's start and q_rad's
  /// order follow it); half_step and t_in_step_s are copied into the pose. Needs no gait.
  RobotPose poseFromTrunk(const Pose& X_W_trunk, const Vector12d& q_chainA_rad,
                          bool stance_on_first_sole = true, int half_step = 0,
                          double t_in_step_s = 0.0) const;

  /// Where half step m's stance sole lies in W.
  Pose X_W_stanceSole(int half_step) const;
  /// Joint values (chain B order) of the mirrored half step at time t: E q(t) re-ordered by
  /// URDF joint from chain A's order into chain B's.
  Vector12d mirroredQ(const Vector12d& q_chainA) const;

  const std::vector<LinkVisual>& visuals() const { return visuals_; }
  /// Chain A (stance on the study's stance sole, even half steps) and chain B (odd).
  const StanceChain& chain(bool first_sole) const { return walk_.chain(first_sole); }
  /// Axis-aligned box around every visual's vertices at this pose (W, m); the stick figure if
  /// there are no visuals.
  Eigen::AlignedBox3d bounds(const RobotPose& pose) const;
  /// The box around the robot over the whole playback (sampled every T_s / 8).
  Eigen::AlignedBox3d playbackBounds(int half_steps) const;

 private:
  void rebuildChains(const std::string& stance_sole);

  Model model_;
  std::vector<LinkVisual> visuals_;
  WalkFrames walk_;
  int root_frame_ = -1;  ///< the model's root link (the pelvis)
  bool has_gait_ = false;
  GaitViewData gait_;
  double step_duration_s_ = 0.0;
};

}  // namespace gs::ui
