#pragma once
// An immutable robot description loaded from URDF (urdfdom), checked where it enters.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace gs {

/// Mass properties of one URDF link, in that link's frame L.
struct Inertial {
  double mass_kg = 0.0;
  Eigen::Vector3d p_L_com_m = Eigen::Vector3d::Zero();     ///< COM position in L
  Eigen::Matrix3d I_com_L_kgm2 = Eigen::Matrix3d::Zero();  ///< about the COM, axes of L
};

/// One <visual> element that draws a mesh file.
struct VisualMesh {
  std::string mesh_path;      ///< absolute path; empty when the URI could not be resolved
  std::string uri;            ///< as written in the URDF
  std::string resolve_error;  ///< why mesh_path is empty (unknown package:// name)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Pose X_L_visual;  ///< visual origin in the link frame L
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);
};

/// One <collision> element, in its link's frame L.
struct CollisionShape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Eigen::Vector3d box_size_m =
      Eigen::Vector3d::Zero();  ///< Box: edge lengths along the shape's axes
  double radius_m = 0.0;        ///< Cylinder, Sphere
  double length_m = 0.0;        ///< Cylinder: along the shape's z
  std::string mesh_path;        ///< Mesh: absolute path; empty when the URI could not be resolved
  std::string uri;              ///< Mesh: as written in the URDF
  std::string resolve_error;    ///< Mesh: why mesh_path is empty
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< Mesh
  Pose X_L_shape;                                   ///< the shape's origin in the link frame L
};

struct Link {
  std::string name;
  std::optional<Inertial> inertial;  ///< absent: a massless frame (e.g. a sole frame)
  std::vector<VisualMesh> meshes;
  std::vector<CollisionShape> collisions;
  int parent_joint = -1;  ///< index into Model::joints(), -1 for the root
  std::vector<int> child_joints;
};

enum class JointType { Fixed, Revolute, Continuous, Prismatic, Floating, Planar };
const char* toString(JointType type);

struct JointLimits {
  double lower_rad = -1e300;  ///< position range (rad); ±1e300 when the joint has none
  double upper_rad = 1e300;
  double velocity_radps = 0.0;  ///< 0 when the URDF gives none
  double effort_Nm = 0.0;       ///< 0 when the URDF gives none
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Pose X_parent_joint;  ///< joint frame in the parent link frame (URDF <origin>)
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();  ///< unit axis in the joint frame
  JointLimits limits;
  bool has_limits = false;  ///< the URDF gave a <limit> element
  /// <mimic>: this joint's position is multiplier · q(joint) + offset.
  struct Mimic {
    std::string joint;
    double multiplier = 1.0;
    double offset = 0.0;
  };
  std::optional<Mimic> mimic;
};

/// Largest URDF file we read (bytes).
inline constexpr std::uintmax_t kMaxUrdfFileBytes = 16u << 20;

/// A URDF robot as loaded; never changed after loading, safe to share between threads.
class Model {
 public:
  /// Loads and checks a URDF file. Throws std::invalid_argument naming the file, and the
  /// link or joint at fault, on malformed XML, dangling references, loops, several
  /// roots, bad masses or inertias, non-finite numbers or zero-length axes.
  /// `package_paths`: folders searched for package://NAME/… mesh URIs (each folder is NAME
  /// itself or holds a folder NAME), before the URDF's own parent folders and ROS_PACKAGE_PATH.
  static Model loadUrdfFile(const std::string& path,
                            const std::vector<std::string>& package_paths = {});
  /// Same, from text; `source` names it in messages, `base_dir` resolves relative meshes.
  static Model loadUrdfString(const std::string& xml, const std::string& source,
                              const std::string& base_dir,
                              const std::vector<std::string>& package_paths = {});

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  ///< path or label it came from
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int rootLink() const { return root_; }
  /// -1 if absent
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  /// Sum of link masses (kg).
  double totalMass_kg() const;
  /// Pose of every link in the root frame with every joint at zero.
  std::vector<Pose> zeroPosePoses() const;

  /// A copy with some joints made fixed at a position (rad or m; a floating or planar joint
  /// at the identity), with `root` as the new root (a link whose parent joints up to the old
  /// root are all dropped with the links above it: the free base's dummy links), and with
  /// `extra` fixed frames added (name, parent link, pose in it). Used by the biped analysis
  /// (model/biped.hpp); the result is a valid tree like any loaded model.
  struct ExtraFrame {
    std::string name;
    int parent_link = -1;
    Pose X_parent_frame;
  };
  Model withLockedJoints(const std::vector<std::pair<int, double>>& locked, int root,
                         const std::vector<ExtraFrame>& extra) const;

  /// A point mass fixed in a link: a payload (model.payloads in the study).
  struct PointMass {
    int link = -1;
    double mass_kg = 0.0;
    Eigen::Vector3d p_L_m = Eigen::Vector3d::Zero();  ///< its position in the link frame L
  };
  /// A copy with each point mass added to its link's inertial: the masses summed, the COM
  /// their weighted mean, the inertia about the new COM by the parallel-axis theorem (the
  /// point has none of its own). A link without an inertial gets one. A mass of 0 changes
  /// nothing, exactly. Throws std::invalid_argument on a bad link index or a mass that is
  /// negative or not finite.
  Model withPointMasses(const std::vector<PointMass>& masses) const;

 private:
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  int root_ = -1;
};

}  // namespace gs
