#pragma once
// The study's robot as a MuJoCo model (MJCF, docs/simulation.md): the engine's reduced model
// (locked joints welded at their posture) written as MuJoCo bodies, one per rigid group of
// links, with the merged mass, COM and inertia of the URDF's links (not the mirror average the
// solve may use: the simulated robot is the real one); a hinge per leg joint with the URDF's
// axis and range; a box collision geom per sole (the study's length and width, origin of S at
// the toe middle, −L_p ≤ x ≤ 0, as the CoP constraint reads it) with the study's friction
// coefficient; a ground plane; one torque actuator per leg joint, limited to its effort limit.
//
// Two roots:
//  * FreeTrunk (the simulation, export-mjcf): a free joint on the trunk link, bodies in their
//    URDF link frames.
//  * StanceSole (the inverse-dynamics check): the stance foot at the world origin, its body
//    frame the stance sole frame S, on a free joint, and the stance leg's joints traversed
//    from foot to trunk (the hinge coordinate is still the URDF joint position). With the
//    free joint at rest, MuJoCo's inverse dynamics gives the ground's wrench on the stance
//    foot in S as the free joint's generalized force.
// MuJoCo types stay in sim/; this header is plain C++.

#include <string>
#include <vector>

#include "run/prepared_study.hpp"

namespace gs {

struct MjcfOptions {
  enum class Root { FreeTrunk, StanceSole };
  Root root = Root::FreeTrunk;
  std::string stance_sole;      ///< StanceSole root: "r_sole" or "l_sole"; empty: the study's
  double timestep_s = 5e-4;     ///< (0, 1 ms]
  double friction_scale = 1.0;  ///< μ in the model = scale · the study's μ (robustness runs)
  /// Mass, first moment and inertia of the trunk body (the trunk link with every link locked
  /// onto it) multiplied by this (robustness runs: 1.1 = 10 % more torso mass).
  double trunk_mass_scale = 1.0;
  bool visual_meshes = false;      ///< a visual geom per loaded mesh (meshes/<name>.stl)
  double sole_thickness_m = 0.01;  ///< the sole box's height above the sole plane
  /// Passive damping of each leg hinge (N m s/rad, chain order; empty: none). MuJoCo's Euler
  /// integrator treats joint damping implicitly: the simulation's Kd goes here (and Kd q̇ back
  /// into the command), so that the rate feedback is stable at any gain.
  std::vector<double> joint_damping_Nms_per_rad;
  /// Rotor inertia reflected at each leg hinge (kg m², MuJoCo's joint armature; 0: none, as
  /// a URDF gives none). A geared servo's is its rotor's times the gear ratio squared.
  double armature_kgm2 = 0.0;
  /// The motors' ctrlrange is ± the effort limit (export-mjcf). The simulation clamps the
  /// law's torque itself and turns this off.
  bool actuator_ctrlrange = true;
};

/// One mesh the MJCF refers to: its file name under meshes/ and the binary STL bytes
/// (vertices in metres, in the mesh's own frame, the URDF scale applied).
struct MjcfMesh {
  std::string file_name;
  std::string stl_bytes;
};

struct MjcfRobot {
  std::string xml;                         ///< the MJCF text
  std::vector<MjcfMesh> meshes;            ///< visual_meshes only
  std::vector<std::string> mesh_warnings;  ///< meshes that could not be read (left out)
  /// The 12 leg joints (hinge and actuator names = URDF joint names) in chain order of the
  /// study's stance chain.
  std::vector<std::string> leg_joints;
  std::string trunk_body;     ///< the MJCF body of the trunk link
  std::string sole_geoms[2];  ///< the sole boxes: [0] r_sole's, [1] l_sole's
  std::string sole_sites[2];  ///< sites at S of each sole (z up, x forward)
  /// Every MJCF body (named by the URDF link its frame is), and the URDF links merged in it.
  std::vector<std::pair<std::string, std::vector<std::string>>> bodies;
};

/// Throws std::invalid_argument for bad options (a timestep outside (0, 1 ms], a scale that
/// is not a positive number) naming the option.
MjcfRobot buildMjcf(const PreparedStudy& prepared, const MjcfOptions& options = {});

/// export-mjcf: writes `dir`/robot.xml and `dir`/meshes/*.stl (the folder is created if
/// missing; each file atomically). Returns what was written.
MjcfRobot writeMjcf(const PreparedStudy& prepared, const std::string& dir,
                    const MjcfOptions& options);

}  // namespace gs
