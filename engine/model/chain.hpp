#pragma once
// The biped as one serial chain rooted at the stance sole (paper section 2.2): body 0 is the
// stance foot, body 12 the swing foot, joint k (1…12) moves body k relative to body k-1.
// Stance-leg joints are traversed against their URDF direction; joint positions are still
// the URDF joint positions, so any URDF tool can replay them.

#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "model/model.hpp"

namespace gs {

/// Largest distance of any link from the root at the zero posture that a model may have (m).
inline constexpr double kMaxModelExtent_m = 1000.0;

/// How a joint axis lies in its body frame; the principal cases get specialised rotations.
enum class AxisKind : unsigned char { PosX, NegX, PosY, NegY, PosZ, NegZ, General };

struct ChainJoint {
  std::string name;       ///< URDF joint name
  int urdf_joint = -1;    ///< index into Model::joints()
  bool reversed = false;  ///< true on the stance leg (traversed child → parent)
  /// Pose of body k's frame in body k-1's frame at q_k = 0. The full pose is
  /// X_{k-1,k}(q_k) = X_prev_zero * Rot(axis, q_k).
  Pose X_prev_zero;
  bool fixed_rotation_is_identity = false;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in body k's frame
  AxisKind axis_kind = AxisKind::General;
  JointLimits limits;  ///< copied from the URDF joint (positions are URDF positions)
};

struct ChainBody {
  std::string name;                ///< the URDF link the body frame is attached to
  std::vector<std::string> links;  ///< every URDF link rigidly merged into this body
  double mass_kg = 0.0;
  Eigen::Vector3d ms_B_kgm = Eigen::Vector3d::Zero();      ///< first moment m·p_com about B origin
  Eigen::Matrix3d J_B_kgm2 = Eigen::Matrix3d::Zero();      ///< inertia about B origin, B axes
  Eigen::Vector3d p_B_com_m = Eigen::Vector3d::Zero();     ///< COM in B
  Eigen::Matrix3d I_com_B_kgm2 = Eigen::Matrix3d::Zero();  ///< inertia about COM, B axes
};

/// Where a URDF link sits on the chain: rigidly on body `body`, at pose X_body_link.
struct ChainFrame {
  int body = -1;
  Pose X_body_link;
};

/// Immutable; built once per (model, stance sole), shared freely between threads.
class StanceChain {
 public:
  /// Builds the chain from `stance_sole` to the other sole. The model must be a biped: two
  /// legs of exactly 6 revolute joints each between the pelvis (the soles' common ancestor,
  /// any name) and the soles, every other joint fixed (analyseBiped, model/biped.hpp, makes
  /// such a model from any humanoid URDF). Soles are found as links named "r_sole" and
  /// "l_sole". Throws std::invalid_argument naming what was found otherwise, and naming any
  /// chain body with no mass (a link with no <inertial> moved by a joint).
  static StanceChain build(const Model& model, const std::string& stance_sole = "r_sole");

  const std::array<ChainJoint, kChainJoints>& joints() const { return joints_; }
  const std::array<ChainBody, kChainBodies>& bodies() const { return bodies_; }
  const std::string& stanceSole() const { return stance_sole_; }
  const std::string& swingSole() const { return swing_sole_; }
  /// Swing sole frame in the swing foot body frame (body 12).
  const Pose& X_swingfoot_swingsole() const { return X_B12_swing_sole_; }
  /// Stance sole frame S is body 0's frame.
  /// Every URDF link's place on the chain (indexed like Model::links()).
  const std::vector<ChainFrame>& frames() const { return frames_; }
  const std::vector<std::string>& linkNames() const { return link_names_; }
  /// -1 if the link does not exist.
  int frameIndex(const std::string& link) const;
  double totalMass_kg() const { return total_mass_kg_; }
  /// The same chain with other mass properties per body (their names and links unchanged):
  /// the mirror average of model/symmetry.hpp. Each body's mass, p_B_com_m and I_com_B_kgm2
  /// are taken; ms_B_kgm and J_B_kgm2 are recomputed from them.
  StanceChain withMassProperties(const std::array<ChainBody, kChainBodies>& bodies) const;
  /// Gravity in S: the stance sole lies flat, z up (REP 103).
  const Eigen::Vector3d& g_S_mps2() const { return g_S_; }

 private:
  std::array<ChainJoint, kChainJoints> joints_;
  std::array<ChainBody, kChainBodies> bodies_;
  std::string stance_sole_, swing_sole_;
  Pose X_B12_swing_sole_;
  std::vector<ChainFrame> frames_;
  std::vector<std::string> link_names_;
  double total_mass_kg_ = 0.0;
  Eigen::Vector3d g_S_ = Eigen::Vector3d(0.0, 0.0, -9.81);
};

/// The sole that is not `sole` ("r_sole" <-> "l_sole"); throws for any other name.
std::string otherSole(const std::string& sole);

}  // namespace gs
