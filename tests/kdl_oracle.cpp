#include "kdl_oracle.hpp"

#include <stdexcept>

#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/segment.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

namespace gs::test {
namespace {

KDL::Frame toKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Vector toKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

// Same reading of <inertial> as kdl_parser: the tensor is about the COM, in the inertial frame.
KDL::RigidBodyInertia toKdl(const urdf::InertialSharedPtr& i) {
  if (!i) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = toKdl(i->origin);
  const KDL::RotationalInertia I(i->ixx, i->iyy, i->izz, i->ixy, i->ixz, i->iyz);
  const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I);
  return KDL::RigidBodyInertia(i->mass, origin.p, rotated.getRotationalInertia());
}

/// The link's own inertia plus every link hanging off it through fixed joints, in its frame.
KDL::RigidBodyInertia mergedInertia(const urdf::LinkConstSharedPtr& link) {
  KDL::RigidBodyInertia I = toKdl(link->inertial);
  for (const auto& child : link->child_links) {
    if (child->parent_joint->type != urdf::Joint::FIXED) continue;
    I = I + toKdl(child->parent_joint->parent_to_joint_origin_transform) * mergedInertia(child);
  }
  return I;
}

bool movable(const urdf::JointConstSharedPtr& j) { return j->type != urdf::Joint::FIXED; }

/// Pose of `descendant` in `ancestor` through fixed joints only.
KDL::Frame fixedPose(urdf::LinkConstSharedPtr ancestor, urdf::LinkConstSharedPtr descendant) {
  KDL::Frame X = KDL::Frame::Identity();
  while (descendant != ancestor) {
    const auto j = descendant->parent_joint;
    if (!j || movable(j)) throw std::runtime_error("oracle: no fixed path to " + descendant->name);
    X = toKdl(j->parent_to_joint_origin_transform) * X;
    descendant = descendant->getParent();
  }
  return X;
}

}  // namespace

KdlOracle buildKdlOracle(const std::string& urdf_path, const std::string& stance_sole) {
  const auto model = urdf::parseURDFFile(urdf_path);
  if (!model) throw std::runtime_error("oracle: urdfdom cannot parse " + urdf_path);
  const std::string swing_sole = stance_sole == "r_sole" ? "l_sole" : "r_sole";
  KdlOracle o;
  if (!kdl_parser::treeFromUrdfModel(*model, o.tree)) throw std::runtime_error("oracle: kdl_parser failed");

  // Movable joints from each sole up to the root, nearest the sole first.
  auto movableUp = [&](const std::string& sole) {
    std::vector<urdf::JointConstSharedPtr> out;
    for (auto l = model->getLink(sole); l->parent_joint; l = l->getParent()) {
      if (movable(l->parent_joint)) out.push_back(l->parent_joint);
    }
    return out;
  };
  const auto up_stance = movableUp(stance_sole);
  auto up_swing = movableUp(swing_sole);
  if (up_stance.size() != 6 || up_swing.size() != 6) throw std::runtime_error("oracle: not a 6+6 biped");

  using KDL::Joint;
  using KDL::Segment;
  const Joint::JointType virtuals[6] = {Joint::TransX, Joint::TransY, Joint::TransZ,
                                        Joint::RotX,   Joint::RotY,   Joint::RotZ};
  for (auto t : virtuals) o.chain.addSegment(Segment(Joint(t)));

  // Stance foot: fixed to the sole; the tip is the foot link's frame.
  const auto stance_foot = model->getLink(up_stance[0]->child_link_name);
  o.chain.addSegment(Segment("stance_foot", Joint(Joint::Fixed),
                             fixedPose(stance_foot, model->getLink(stance_sole)).Inverse(),
                             mergedInertia(stance_foot)));
  // Stance leg, reversed: T_CP(q) = Rot(a, -q) * T_PJ^-1 — a rotation about -a through the
  // child's origin, then the inverse joint origin; the tip is the parent link's frame.
  for (const auto& j : up_stance) {
    const auto parent = model->getLink(j->parent_link_name);
    o.chain.addSegment(Segment(j->name, Joint(j->name, KDL::Vector::Zero(), -toKdl(j->axis), Joint::RotAxis),
                               toKdl(j->parent_to_joint_origin_transform).Inverse(),
                               mergedInertia(parent)));
    o.joint_names.push_back(j->name);
  }
  // From the stance hip's parent (the pelvis) to the swing hip's parent: fixed joints only.
  const auto pelvis_from = model->getLink(up_stance.back()->parent_link_name);
  const auto pelvis_to = model->getLink(up_swing.back()->parent_link_name);
  if (pelvis_from != pelvis_to) throw std::runtime_error("oracle: hips on different links");
  // Swing leg, forward, exactly as kdl_parser builds a segment.
  for (auto it = up_swing.rbegin(); it != up_swing.rend(); ++it) {
    const auto& j = *it;
    const KDL::Frame X_PJ = toKdl(j->parent_to_joint_origin_transform);
    o.chain.addSegment(Segment(j->name, Joint(j->name, X_PJ.p, X_PJ.M * toKdl(j->axis), Joint::RotAxis),
                               X_PJ, mergedInertia(model->getLink(j->child_link_name))));
    o.joint_names.push_back(j->name);
  }
  const auto swing_foot = model->getLink(up_swing[0]->child_link_name);
  o.chain.addSegment(Segment("swing_sole", Joint(Joint::Fixed),
                             fixedPose(swing_foot, model->getLink(swing_sole))));
  return o;
}

}  // namespace gs::test
