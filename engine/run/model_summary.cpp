#include "run/model_summary.hpp"

#include <limits>

#include "dynamics/dynamics.hpp"

namespace gs {

ModelSummary summarize(const Model& model, const StanceChain& chain,
                       const std::vector<LinkVisual>& meshes) {
  ModelSummary s;
  s.robot_name = model.name();
  s.urdf_path = model.source();
  for (const Link& l : model.links())
    s.links.push_back({l.name, l.inertial ? l.inertial->mass_kg : 0.0});
  s.total_mass_kg = chain.totalMass_kg();
  s.gravity_mps2 = -chain.g_S_mps2().z();
  s.stance_sole = chain.stanceSole();
  s.swing_sole = chain.swingSole();
  for (const ChainBody& b : chain.bodies()) s.bodies.push_back(b.name);

  ChainData d;
  forwardKinematics(chain, d, Vector12d::Zero());
  for (int k = 1; k <= kChainJoints; ++k) {
    const ChainJoint& j = chain.joints()[k - 1];
    s.chain.push_back({j.name, d.X_S_body[k].R_AB * j.axis, model.joints()[j.urdf_joint].axis_J,
                       j.reversed, j.limits});
  }
  // Joint k's centre is body k's origin: ankle = joint 1 (12), hip = joint 6 (7).
  const Eigen::Vector3d stance_ankle = d.X_S_body[kStanceAnkleBody].p_AB,
                        stance_hip = d.X_S_body[kTrunkBody].p_AB;
  const Eigen::Vector3d swing_hip = d.X_S_body[kSwingHipBody].p_AB,
                        swing_ankle = d.X_S_body[kSwingFootBody].p_AB;
  s.stance_leg_length_m = (stance_hip - stance_ankle).norm();
  s.swing_leg_length_m = (swing_hip - swing_ankle).norm();
  s.hip_height_m = stance_hip.z();
  s.hip_width_m = (swing_hip - stance_hip).norm();
  s.p_S_swingsole_m = d.X_S_body[kSwingSoleFrame].p_AB;

  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  bool any = false;
  for (const LinkVisual& v : meshes) {
    ++s.mesh_count;
    s.triangle_count += v.mesh.triangleCount();
    const ChainFrame& f = chain.frames()[v.link];
    if (f.body != 0) continue;
    const Pose X_S_mesh = d.X_S_body[0] * f.X_body_link * v.X_L_visual;
    for (const Eigen::Vector3f& p : v.mesh.positions_m) {
      const Eigen::Vector3d p_S = X_S_mesh * p.cast<double>();
      lo = lo.cwiseMin(p_S.head<2>());
      hi = hi.cwiseMax(p_S.head<2>());
      any = true;
    }
  }
  if (any) {
    s.sole_length_m = hi.x() - lo.x();
    s.sole_width_m = hi.y() - lo.y();
    s.p_S_sole_min_m = lo;
    s.p_S_sole_max_m = hi;
  }
  return s;
}

}  // namespace gs
