#pragma once
// Finding the biped in any URDF (docs/own-robot.md): the free base, the two six-joint legs
// found by structure, left and right read from the geometry, every other movable joint
// locked at a posture and merged into the link it hangs from, and a sole frame on each foot
// (the URDF's own r_sole / l_sole, the study's, or one derived from the foot's collision
// geometry). The result is a reduced Model that StanceChain takes as it takes SPEJBL's:
// exactly the 12 leg joints movable, links "r_sole" and "l_sole" on the feet.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace gs {

/// A sole given by the study (`model.feet.right` / `.left`): the frame S in a foot link.
struct SoleOverride {
  std::string link;                                   ///< a link rigidly on the foot
  Eigen::Vector3d xyz_m = Eigen::Vector3d::Zero();    ///< S's origin in that link
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();  ///< S's orientation in that link (URDF rpy)
  double length_m = 0.0, width_m = 0.0;  ///< 0: the study's contact.sole_length_m / _width_m
};

/// A payload given by the study (`model.payloads.<name>`): a point mass fixed in a link.
struct Payload {
  std::string link;
  double mass_kg = 0.0;
  Eigen::Vector3d p_link_m = Eigen::Vector3d::Zero();  ///< its position in the link's frame
};

struct BipedSettings {
  std::map<std::string, double> locked_joints;  ///< joint name → position (rad or m)
  std::optional<SoleOverride> right_sole, left_sole;
  std::map<std::string, Payload> payloads;  ///< by name
};

/// Tilt of a foot's lowest face from the trunk's horizontal allowed at the zero posture.
inline constexpr double kMaxSoleTilt_rad = 0.0175;  // 1 degree
/// Collision points within this height of a foot's lowest point are its contact footprint.
inline constexpr double kSoleContactTolerance_m = 5e-4;

struct LockedJoint {
  std::string name;
  JointType type = JointType::Fixed;
  double value = 0.0;  ///< rad or m
  std::string
      source;  ///< "study", "default (0, clamped into the range)", "mimics 'j'", "free base"
  std::string hangs_from;       ///< the link its subtree is merged into
  double merged_mass_kg = 0.0;  ///< mass of its subtree
};

struct SoleInfo {
  std::string foot_link;   ///< the leg's last moving link
  std::string frame_link;  ///< the link S is fixed in (the foot link or one rigid with it)
  Pose X_link_sole;        ///< S in frame_link
  double length_m = 0.0, width_m = 0.0;  ///< 0 when unknown (a URDF sole frame: the study's sizes)
  double tilt_rad = 0.0;                 ///< lowest face's tilt at the zero posture (derived soles)
  std::string source;  ///< "URDF frame 'r_sole'", "study", "collision box of 'r_foot'", …
};

struct LegInfo {
  std::string side;                 ///< "right" or "left"
  std::vector<std::string> joints;  ///< the six, trunk → foot
  std::vector<std::string>
      classes;  ///< per joint: yaw, roll, pitch or oblique (axis in the trunk frame)
  std::vector<Eigen::Vector3d> axes_trunk;  ///< unit axes in the trunk frame at the zero posture
};

/// A leg joint's limit that the URDF leaves out or fills with a placeholder (no <limit>,
/// velocity ≥ 100 rad/s, effort ≥ 1000 N m on a robot under 50 kg, lower = upper, a
/// continuous joint). The solve bounds torque, speed and range by these, so it needs each one
/// set in the study's "joints" section (missingLimits in io/study.hpp).
struct LimitIssue {
  std::string joint;
  /// The study key that settles it: "range" (lower_rad and upper_rad), "velocity_radps",
  /// "effort_Nm".
  std::string field;
  std::string what;  ///< e.g. "velocity limit 1000 rad/s looks like a placeholder"
};

/// What the analysis found, for `inspect`, `init`, the app and the result file.
struct BipedReport {
  std::string trunk;      ///< the link where the legs meet
  std::string free_base;  ///< e.g. "joint 'floating_base' (floating) from 'world'"; empty: none
  std::array<LegInfo, 2> legs;    ///< [0] right, [1] left
  std::array<SoleInfo, 2> soles;  ///< [0] right (r_sole), [1] left (l_sole)
  std::vector<LockedJoint> locked;
  std::vector<std::string> warnings;
  std::vector<LimitIssue> limit_issues;  ///< also among the warnings
  double total_mass_kg = 0.0;    ///< the URDF's links below the free base, payloads included
  double payload_mass_kg = 0.0;  ///< the study's payloads
  double leg_length_m = 0.0;     ///< hip (first leg joint) to ankle (last), at the zero posture
};

struct Biped {
  Model model;  ///< the reduced model: 12 movable joints, links r_sole and l_sole
  BipedReport report;
};

/// Analyses `urdf` and reduces it. Throws std::invalid_argument naming the model, the
/// joints or links at fault and why (no two six-joint legs, a third leg, a parallel leg, an
/// unknown or leg joint in `locked_joints`, a posture outside a joint's range, a foot that
/// is not flat, a sole that cannot be derived, a payload on a link the URDF does not have or
/// that is dropped with the free base, …). Payloads are added to the reduced model's links
/// (Model::withPointMasses) after the analysis, which they do not change.
Biped analyseBiped(const Model& urdf, const BipedSettings& settings = {});

/// The axis class of a unit axis in the trunk frame: "pitch" (±y), "roll" (±x), "yaw" (±z)
/// within 1e-6, else "oblique".
std::string axisClass(const Eigen::Vector3d& axis_trunk);

}  // namespace gs
