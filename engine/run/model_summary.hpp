#pragma once
// The numbers an engineer checks first about a biped model, at the zero posture.

#include <optional>
#include <string>
#include <vector>

#include "model/chain.hpp"
#include "model/mesh.hpp"

namespace gs {

struct ModelSummary {
  struct LinkMass {
    std::string name;
    double mass_kg;  ///< 0 for a massless frame
  };
  struct ChainJointInfo {
    std::string name;
    Eigen::Vector3d
        axis_S;  ///< chain axis in S at the zero posture (stance leg: URDF axis reversed)
    Eigen::Vector3d axis_urdf;
    bool reversed;
    JointLimits limits;
  };
  std::string robot_name;
  std::string urdf_path;
  std::vector<LinkMass> links;
  double total_mass_kg = 0.0;
  double gravity_mps2 = 9.81;
  std::string stance_sole, swing_sole;
  std::vector<std::string> bodies;  ///< chain bodies, stance foot first
  std::vector<ChainJointInfo> chain;
  double stance_leg_length_m = 0.0;  ///< hip joint centre to ankle joint centre
  double swing_leg_length_m = 0.0;
  double hip_height_m = 0.0;  ///< hip joint centre above the stance sole plane
  double hip_width_m = 0.0;   ///< between the two hip joint centres
  Eigen::Vector3d p_S_swingsole_m = Eigen::Vector3d::Zero();  ///< swing sole origin in S
  /// From the stance foot's visual meshes, projected on the sole plane (absent without meshes).
  std::optional<double> sole_length_m, sole_width_m;
  std::optional<Eigen::Vector2d> p_S_sole_min_m, p_S_sole_max_m;
  std::size_t mesh_count = 0, triangle_count = 0;
};

/// Summarises `model` rooted at `chain`'s stance sole; `meshes` from loadModelMeshes.
ModelSummary summarize(const Model& model, const StanceChain& chain,
                       const std::vector<LinkVisual>& meshes);

}  // namespace gs
