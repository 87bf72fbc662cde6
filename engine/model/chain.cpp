#include "model/chain.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace gs {
namespace {

[[noreturn]] void fail(const Model& m, const std::string& what) {
  throw std::invalid_argument(m.source() + ": " + what);
}

bool isMovable(JointType t) {
  return t != JointType::Fixed;
}

/// Joints from `link` up to the root, nearest first.
std::vector<int> jointsToRoot(const Model& m, int link) {
  std::vector<int> out;
  for (int j = m.links()[link].parent_joint; j >= 0;
       j = m.links()[m.joints()[j].parent_link].parent_joint) {
    out.push_back(j);
  }
  return out;
}

std::string joinNames(const Model& m, const std::vector<int>& joints) {
  std::string s;
  for (int j : joints) s += (s.empty() ? "" : ", ") + m.joints()[j].name;
  return s.empty() ? "none" : s;
}

/// Snaps an axis that is a signed unit vector to exactly that vector.
AxisKind classifyAxis(Eigen::Vector3d& a) {
  constexpr double tol = 1e-12;
  const AxisKind pos[3] = {AxisKind::PosX, AxisKind::PosY, AxisKind::PosZ};
  const AxisKind neg[3] = {AxisKind::NegX, AxisKind::NegY, AxisKind::NegZ};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    if ((a - e).norm() < tol) {
      a = e;
      return pos[i];
    }
    if ((a + e).norm() < tol) {
      a = -e;
      return neg[i];
    }
  }
  return AxisKind::General;
}

}  // namespace

std::string otherSole(const std::string& sole) {
  if (sole == "r_sole") return "l_sole";
  if (sole == "l_sole") return "r_sole";
  throw std::invalid_argument("stance sole '" + sole + "': expected 'r_sole' or 'l_sole'");
}

int StanceChain::frameIndex(const std::string& link) const {
  auto it = std::find(link_names_.begin(), link_names_.end(), link);
  return it == link_names_.end() ? -1 : static_cast<int>(it - link_names_.begin());
}

StanceChain StanceChain::withMassProperties(
    const std::array<ChainBody, kChainBodies>& bodies) const {
  StanceChain c = *this;
  c.total_mass_kg_ = 0.0;
  for (int b = 0; b < kChainBodies; ++b) {
    ChainBody& body = c.bodies_[b];
    body.mass_kg = bodies[b].mass_kg;
    body.p_B_com_m = bodies[b].p_B_com_m;
    body.I_com_B_kgm2 = 0.5 * (bodies[b].I_com_B_kgm2 + bodies[b].I_com_B_kgm2.transpose());
    const Eigen::Vector3d& p = body.p_B_com_m;
    body.ms_B_kgm = body.mass_kg * p;
    body.J_B_kgm2 =
        body.I_com_B_kgm2 +
        body.mass_kg * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
    c.total_mass_kg_ += body.mass_kg;
  }
  return c;
}

StanceChain StanceChain::build(const Model& m, const std::string& stance_sole) {
  const std::string swing_sole = otherSole(stance_sole);
  const int stance = m.linkIndex(stance_sole);
  const int swing = m.linkIndex(swing_sole);
  for (const auto& [name, idx] : {std::pair{stance_sole, stance}, std::pair{swing_sole, swing}}) {
    if (idx < 0) {
      fail(m, "no sole frame '" + name +
                  "': a biped needs links named 'r_sole' and 'l_sole' "
                  "(fixed to each foot, at the middle of the toe edge, z up; analyseBiped derives "
                  "them from the feet)");
    }
  }

  // Paths to the root; the pelvis is where they meet.
  const std::vector<int> up_stance = jointsToRoot(m, stance);
  const std::vector<int> up_swing = jointsToRoot(m, swing);
  auto linkAbove = [&](int j) { return m.joints()[j].parent_link; };
  std::vector<int> ancestors_stance{stance};
  for (int j : up_stance) ancestors_stance.push_back(linkAbove(j));
  std::vector<char> is_stance_ancestor(m.links().size(),
                                       0);  // O(1) lookups: chains may be 10^5 deep
  for (int l : ancestors_stance) is_stance_ancestor[l] = 1;
  int lca = -1;
  size_t swing_depth = 0;
  {
    int cur = swing;
    for (size_t i = 0;; ++i) {
      if (is_stance_ancestor[cur]) {
        lca = cur;
        swing_depth = i;
        break;
      }
      cur = linkAbove(up_swing[i]);
    }
  }
  const size_t stance_depth =
      std::find(ancestors_stance.begin(), ancestors_stance.end(), lca) - ancestors_stance.begin();
  std::vector<int> leg_stance(up_stance.begin(),
                              up_stance.begin() + stance_depth);                 // sole → pelvis
  std::vector<int> leg_swing(up_swing.begin(), up_swing.begin() + swing_depth);  // sole → pelvis
  auto movableOnly = [&](const std::vector<int>& v) {
    std::vector<int> out;
    for (int j : v) {
      if (isMovable(m.joints()[j].type)) out.push_back(j);
    }
    return out;
  };
  const std::vector<int> mov_stance = movableOnly(leg_stance);
  std::vector<int> mov_swing = movableOnly(leg_swing);
  const std::string pelvis = m.links()[lca].name;
  for (const auto& [sole, mov] :
       {std::pair{stance_sole, mov_stance}, std::pair{swing_sole, mov_swing}}) {
    if (mov.size() != 6) {
      fail(m, "the leg from '" + pelvis + "' to '" + sole + "' has " + std::to_string(mov.size()) +
                  " movable joints (" + joinNames(m, mov) + "); a biped leg needs exactly 6");
    }
    for (int j : mov) {
      const JointType t = m.joints()[j].type;
      if (t != JointType::Revolute && t != JointType::Continuous) {
        fail(m, "joint '" + m.joints()[j].name + "' is " + toString(t) +
                    "; the legs need revolute joints");
      }
    }
  }
  std::reverse(mov_swing.begin(), mov_swing.end());  // now pelvis → swing sole
  for (size_t j = 0; j < m.joints().size(); ++j) {
    const int ji = static_cast<int>(j);
    if (!isMovable(m.joints()[j].type)) continue;
    if (std::find(mov_stance.begin(), mov_stance.end(), ji) == mov_stance.end() &&
        std::find(mov_swing.begin(), mov_swing.end(), ji) == mov_swing.end()) {
      fail(m, "joint '" + m.joints()[j].name + "' (" + toString(m.joints()[j].type) +
                  ") moves link '" + m.links()[m.joints()[j].child_link].name +
                  "', which is off the sole-to-sole chain; only fixed joints may hang off the legs "
                  "and the pelvis");
    }
  }

  // Rigid groups: a link belongs to the group of the nearest movable joint above it. Found
  // from the root down, parents before children, so that a deep chain costs O(links).
  const size_t nl = m.links().size();
  std::vector<int> rigid_root(nl, -1);
  {
    rigid_root[m.rootLink()] = m.rootLink();
    std::vector<int> stack{m.rootLink()};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      for (int ji : m.links()[l].child_joints) {
        const int child = m.joints()[ji].child_link;
        rigid_root[child] = isMovable(m.joints()[ji].type) ? child : rigid_root[l];
        stack.push_back(child);
      }
    }
  }

  StanceChain c;
  c.stance_sole_ = stance_sole;
  c.swing_sole_ = swing_sole;
  std::array<int, kChainBodies> body_root{};  // rigid root link of each body
  std::array<Pose, kChainBodies> W_F;         // body frames in the root frame, zero posture
  const std::vector<Pose> W = m.zeroPosePoses();
  body_root[0] = rigid_root[stance];
  W_F[0] = W[stance];
  for (int k = 1; k <= kChainJoints; ++k) {
    const bool rev = k <= 6;
    const int ji = rev ? mov_stance[k - 1] : mov_swing[k - 7];
    const Joint& uj = m.joints()[ji];
    ChainJoint& cj = c.joints_[k - 1];
    cj.name = uj.name;
    cj.urdf_joint = ji;
    cj.reversed = rev;
    cj.limits = uj.limits;
    if (rev) {
      // Body k is the URDF parent; its chain frame is the joint frame, fixed in the parent.
      body_root[k] = rigid_root[uj.parent_link];
      W_F[k] = W[uj.parent_link] * uj.X_parent_joint;
      cj.axis = -uj.axis_J;
    } else {
      body_root[k] = uj.child_link;
      W_F[k] = W[uj.child_link];
      cj.axis = uj.axis_J;
    }
    cj.X_prev_zero = W_F[k - 1].inverse() * W_F[k];
    if ((cj.X_prev_zero.R_AB - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12) {
      cj.X_prev_zero.R_AB.setIdentity();
      cj.fixed_rotation_is_identity = true;
    }
    cj.axis_kind = classifyAxis(cj.axis);
  }

  // Merge every link into its body: mass, first moment and inertia about the body origin.
  std::vector<int> body_of_root(nl, -1);
  for (int b = 0; b < kChainBodies; ++b) body_of_root[body_root[b]] = b;
  c.frames_.resize(nl);
  c.link_names_.resize(nl);
  for (size_t l = 0; l < nl; ++l) {
    const int b = body_of_root[rigid_root[l]];
    const Link& link = m.links()[l];
    c.link_names_[l] = link.name;
    c.frames_[l] = {b, W_F[b].inverse() * W[l]};
    ChainBody& body = c.bodies_[b];
    body.links.push_back(link.name);
    if (!link.inertial) continue;
    const Pose& X_BL = c.frames_[l].X_body_link;
    const double mass = link.inertial->mass_kg;
    const Eigen::Vector3d p = X_BL * link.inertial->p_L_com_m;
    const Eigen::Matrix3d Ic = X_BL.R_AB * link.inertial->I_com_L_kgm2 * X_BL.R_AB.transpose();
    // J_B = I_com + m ([p]^T [p])   (parallel-axis theorem)
    body.J_B_kgm2 +=
        Ic + mass * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
    body.ms_B_kgm += mass * p;
    body.mass_kg += mass;
  }
  for (int b = 0; b < kChainBodies; ++b) {
    ChainBody& body = c.bodies_[b];
    body.name = m.links()[body_root[b]].name;
    if (!(body.mass_kg > 0.0)) {
      const int pj = m.links()[body_root[b]].parent_joint;
      const std::string by = pj >= 0 ? "child of joint '" + m.joints()[pj].name + "'" : "the root";
      std::string links;
      for (const auto& n : body.links) links += (links.empty() ? "" : ", ") + n;
      fail(m, "link '" + body.name + "' (" + by + "; with its fixed links: " + links +
                  ") has no mass: every body between two joints needs an <inertial>");
    }
    body.p_B_com_m = body.ms_B_kgm / body.mass_kg;
    const Eigen::Vector3d& p = body.p_B_com_m;
    body.I_com_B_kgm2 =
        body.J_B_kgm2 -
        body.mass_kg * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
    c.total_mass_kg_ += body.mass_kg;
  }
  // Finite, sane geometry everywhere (an origin of 1e308 parses, then overflows in products).
  auto tooFar = [&](int l) {
    return !W[l].p_AB.allFinite() || W[l].p_AB.norm() > kMaxModelExtent_m;
  };
  for (size_t l = 0; l < nl; ++l) {
    const int pj = m.links()[l].parent_joint;
    if (tooFar(static_cast<int>(l)) &&
        (pj < 0 || !tooFar(linkAbove(pj)))) {  // name the first one out
      std::ostringstream msg;
      msg << "link '" << m.links()[l].name << "' lies " << W[l].p_AB.norm()
          << " m from the root at the zero posture"
          << (pj >= 0 ? " (joint '" + m.joints()[pj].name + "')" : std::string())
          << ", more than the " << kMaxModelExtent_m << " m we accept for a robot";
      fail(m, msg.str());
    }
  }
  for (const ChainJoint& j : c.joints_) {
    if (!j.X_prev_zero.p_AB.allFinite() || !j.X_prev_zero.R_AB.allFinite()) {
      fail(m, "joint '" + j.name + "': its origin puts the chain at a non-finite pose");
    }
  }
  for (const ChainBody& b : c.bodies_) {
    if (!b.J_B_kgm2.allFinite() || !b.p_B_com_m.allFinite()) {
      fail(m, "link '" + b.name + "': its mass properties are not finite in the chain frame");
    }
  }
  // Both soles flat and z up like the root at the zero posture, below the pelvis: gravity in
  // S is taken as −z, so a sole frame turned over would turn gravity over too.
  for (const int sole : {stance, swing}) {
    const Eigen::Vector3d z = W[sole].R_AB.col(2);
    if (z.z() < 1.0 - 1e-9) {
      fail(
          m,
          "sole frame '" + m.links()[sole].name +
              "' is not z-up at the zero posture (its z axis is (" + std::to_string(z.x()) + ", " +
              std::to_string(z.y()) + ", " + std::to_string(z.z()) +
              ") in the root frame); a sole frame lies on the sole plane with z out of the ground");
    }
    if (W[sole].p_AB.z() >= W[lca].p_AB.z()) {
      fail(m,
           "sole frame '" + m.links()[sole].name + "' is not below the pelvis at the zero posture");
    }
  }
  c.X_B12_swing_sole_ = c.frames_[swing].X_body_link;
  if (c.frames_[swing].body != kChainBodies - 1 || c.frames_[stance].body != 0) {
    fail(m, "the soles are not rigidly attached to the feet");
  }
  return c;
}

}  // namespace gs
