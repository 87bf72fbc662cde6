#include "kdl_oracle.hpp"

#include <set>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/segment.hpp>
#include <kdl_parser/kdl_parser.hpp>

namespace gs::test {
namespace {

KDL::Frame toKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Vector toKdl(const urdf::Vector3& v) {
  return KDL::Vector(v.x, v.y, v.z);
}

// Same reading of <inertial> as kdl_parser: the tensor is about the COM, in the inertial frame.
KDL::RigidBodyInertia toKdl(const urdf::InertialSharedPtr& i) {
  if (!i) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = toKdl(i->origin);
  const KDL::RotationalInertia I(i->ixx, i->iyy, i->izz, i->ixy, i->ixz, i->iyz);
  const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I);
  return KDL::RigidBodyInertia(i->mass, origin.p, rotated.getRotationalInertia());
}

/// The pose of a joint's child frame in its parent at position q (held there).
KDL::Frame jointPose(const urdf::JointConstSharedPtr& j, double q) {
  const KDL::Frame origin = toKdl(j->parent_to_joint_origin_transform);
  KDL::Vector axis = toKdl(j->axis);
  switch (j->type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      axis.Normalize();
      return origin * KDL::Frame(KDL::Rotation::Rot2(axis, q));
    case urdf::Joint::PRISMATIC: axis.Normalize(); return origin * KDL::Frame(axis * q);
    default: return origin;
  }
}

/// The link's own inertia plus every link hanging off it (through fixed joints, and through
/// movable ones held at their `locked` position), in its frame, leaving out the links on the
/// sole-to-sole path (they get segments of their own).
KDL::RigidBodyInertia mergedInertia(const urdf::LinkConstSharedPtr& link,
                                    const std::set<std::string>& path,
                                    const std::map<std::string, double>* locked = nullptr) {
  KDL::RigidBodyInertia I = toKdl(link->inertial);
  for (const auto& child : link->child_links) {
    if (path.count(child->name)) continue;
    const auto& j = child->parent_joint;
    if (j->type != urdf::Joint::FIXED && locked == nullptr) continue;
    double q = 0.0;
    if (locked != nullptr) {
      if (auto it = locked->find(j->name); it != locked->end()) q = it->second;
    }
    I = I + jointPose(j, q) * mergedInertia(child, path, locked);
  }
  return I;
}

bool movable(const urdf::JointConstSharedPtr& j) {
  return j->type != urdf::Joint::FIXED;
}

}  // namespace

KdlOracle buildKdlOracle(const std::string& urdf_path, const std::string& stance_sole) {
  const std::string swing_sole = stance_sole == "r_sole" ? "l_sole" : "r_sole";
  return buildKdlOracle(urdf_path, OracleSole{stance_sole}, OracleSole{swing_sole}, {});
}

KdlOracle buildKdlOracle(const std::string& urdf_path, const OracleSole& stance,
                         const OracleSole& swing,
                         const std::map<std::string, double>& locked_positions) {
  const auto model = urdf::parseURDFFile(urdf_path);
  if (!model) throw std::runtime_error("oracle: urdfdom cannot parse " + urdf_path);
  const std::string& stance_sole = stance.link;
  const std::string& swing_sole = swing.link;
  // SPEJBL's own sole frames: only fixed joints hang off the chain; any other robot: every
  // movable joint off it is held.
  const std::map<std::string, double>* locked = &locked_positions;
  if (locked_positions.empty()) locked = nullptr;
  KdlOracle o;
  if (!kdl_parser::treeFromUrdfModel(*model, o.tree))
    throw std::runtime_error("oracle: kdl_parser failed");

  // Every joint from each sole up to where the legs meet, nearest the sole first; fixed
  // joints on the way get fixed segments, so transforms and inertias compose across them.
  auto jointsUp = [&](const std::string& sole) {
    std::vector<urdf::JointConstSharedPtr> out;
    for (auto l = model->getLink(sole); l->parent_joint; l = l->getParent())
      out.push_back(l->parent_joint);
    return out;
  };
  auto up_stance = jointsUp(stance_sole);
  auto up_swing = jointsUp(swing_sole);
  // Drop the common part above the pelvis (the links both paths share).
  while (!up_stance.empty() && !up_swing.empty() && up_stance.back() == up_swing.back()) {
    up_stance.pop_back();
    up_swing.pop_back();
  }
  std::set<std::string> path{stance_sole, swing_sole};
  for (const auto& j : up_stance) path.insert(j->parent_link_name);
  for (const auto& j : up_swing) path.insert(j->parent_link_name);

  using KDL::Joint;
  using KDL::Segment;
  const Joint::JointType virtuals[6] = {Joint::TransX, Joint::TransY, Joint::TransZ,
                                        Joint::RotX,   Joint::RotY,   Joint::RotZ};
  for (auto t : virtuals) o.chain.addSegment(Segment(Joint(t)));
  o.chain.addSegment(Segment("stance_sole", Joint(Joint::Fixed), stance.X_link_sole.Inverse(),
                             mergedInertia(model->getLink(stance_sole), path, locked)));
  // Stance leg, reversed: T_CP(q) = Rot(a, -q) * T_PJ^-1 — a rotation about -a through the
  // child's origin, then the inverse joint origin; the tip is the parent link's frame.
  for (const auto& j : up_stance) {
    const auto parent = model->getLink(j->parent_link_name);
    const Joint kj = movable(j)
                         ? Joint(j->name, KDL::Vector::Zero(), -toKdl(j->axis), Joint::RotAxis)
                         : Joint(j->name, Joint::Fixed);
    o.chain.addSegment(Segment(j->name, kj, toKdl(j->parent_to_joint_origin_transform).Inverse(),
                               mergedInertia(parent, path, locked)));
    if (movable(j)) o.joint_names.push_back(j->name);
  }
  // Swing leg, forward, exactly as kdl_parser builds a segment.
  for (auto it = up_swing.rbegin(); it != up_swing.rend(); ++it) {
    const auto& j = *it;
    const KDL::Frame X_PJ = toKdl(j->parent_to_joint_origin_transform);
    const Joint kj = movable(j) ? Joint(j->name, X_PJ.p, X_PJ.M * toKdl(j->axis), Joint::RotAxis)
                                : Joint(j->name, Joint::Fixed);
    o.chain.addSegment(Segment(j->name, kj, X_PJ,
                               mergedInertia(model->getLink(j->child_link_name), path, locked)));
    if (movable(j)) o.joint_names.push_back(j->name);
  }
  if (!(swing.X_link_sole == KDL::Frame::Identity())) {
    o.chain.addSegment(Segment("swing_sole", Joint(Joint::Fixed), swing.X_link_sole,
                               KDL::RigidBodyInertia::Zero()));
  }
  if (o.joint_names.size() != 12) throw std::runtime_error("oracle: not a 6+6 biped");
  return o;
}

}  // namespace gs::test
