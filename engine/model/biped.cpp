#include "model/biped.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "model/mesh.hpp"

namespace gs {
namespace {

constexpr double kPi = 3.14159265358979323846;
/// A foot is an end of the movable tree whose lowest point lies within this fraction of the
/// robot's height of the lowest end's: feet without collision geometry are found by their
/// link origin (the ankle, 5–10 % of a humanoid's height up), hands hanging at the sides are
/// near half its height.
constexpr double kFootLevelFraction = 0.15;

[[noreturn]] void fail(const Model& m, const std::string& what) {
  throw std::invalid_argument(m.source() + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool isLegType(JointType t) {
  return t == JointType::Revolute || t == JointType::Continuous;
}
bool isMovable(JointType t) {
  return t == JointType::Revolute || t == JointType::Continuous || t == JointType::Prismatic;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// +1 when a name says left, −1 right, 0 neither (l_, left_, L_, _l, Left, …).
int sideFromName(const std::string& name) {
  const std::string n = lower(name);
  auto starts = [&](const std::string& p) { return n.rfind(p, 0) == 0; };
  auto ends = [&](const std::string& p) {
    return n.size() >= p.size() && n.compare(n.size() - p.size(), p.size(), p) == 0;
  };
  const bool left = n.find("left") != std::string::npos || starts("l_") || ends("_l") ||
                    n.find("_l_") != std::string::npos;
  const bool right = n.find("right") != std::string::npos || starts("r_") || ends("_r") ||
                     n.find("_r_") != std::string::npos;
  if (left == right) return 0;
  return left ? 1 : -1;
}

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& n : v) s += (s.empty() ? "'" : ", '") + n + "'";
  return s.empty() ? "none" : s;
}

}  // namespace

std::string axisClass(const Eigen::Vector3d& a) {
  const Eigen::Vector3d u = a.normalized();
  constexpr double tol = 1e-6;
  if (std::abs(std::abs(u.y()) - 1.0) < tol) return "pitch";
  if (std::abs(std::abs(u.x()) - 1.0) < tol) return "roll";
  if (std::abs(std::abs(u.z()) - 1.0) < tol) return "yaw";
  return "oblique";
}

Biped analyseBiped(const Model& m, const BipedSettings& settings) {
  const auto& links = m.links();
  const auto& joints = m.joints();
  const size_t nl = links.size();
  BipedReport report;

  // --- The free base: massless dummy roots and a floating or planar root joint. ----------
  int root = m.rootLink();
  std::vector<std::string> dropped;
  while (links[root].child_joints.size() == 1) {
    const Joint& j = joints[links[root].child_joints[0]];
    const bool free_joint = j.type == JointType::Floating || j.type == JointType::Planar;
    if (links[root].inertial && !free_joint) break;
    if (!links[root].inertial && isMovable(j.type))
      break;  // a massless root moved by a real joint: keep
    if (links[root].inertial) {
      report.warnings.push_back("link '" + links[root].name + "' above the " + toString(j.type) +
                                " joint '" + j.name + "' has a mass of " +
                                num(links[root].inertial->mass_kg) +
                                " kg; it is dropped with the free base");
    }
    dropped.push_back("joint '" + j.name + "' (" + toString(j.type) + ") from '" +
                      links[root].name + "'");
    root = j.child_link;
  }
  for (const auto& d : dropped) report.free_base += (report.free_base.empty() ? "" : ", ") + d;

  // Links below the new root, parents first.
  std::vector<int> order{root};
  std::vector<char> kept(nl, 0);
  kept[root] = 1;
  for (size_t i = 0; i < order.size(); ++i) {
    for (int ji : links[order[i]].child_joints) {
      order.push_back(joints[ji].child_link);
      kept[joints[ji].child_link] = 1;
    }
  }
  // Poses at the zero posture in the new root's frame, and rigid groups (movable joints cut).
  std::vector<Pose> W(nl);
  std::vector<int> group(nl, -1);
  group[root] = root;
  for (size_t i = 1; i < order.size(); ++i) {
    const int l = order[i];
    const Joint& j = joints[links[l].parent_joint];
    W[l] = W[j.parent_link] * j.X_parent_joint;
    group[l] = isMovable(j.type) ? l : group[j.parent_link];
  }

  // --- Lowest points of each rigid group at the zero posture. -----------------------------
  std::vector<std::vector<Eigen::Vector3d>> points(nl);  // per link, root frame
  std::map<std::string, TriangleMesh> meshes;            // collision meshes read, by path
  std::map<int, std::pair<bool, std::string>>
      mesh_error;  // per link: its first unusable collision mesh (found?, why)
  std::map<std::string, std::string> unreadable;  // mesh path → why it was not read
  auto shapePoints = [&](int l, const CollisionShape& c, std::vector<Eigen::Vector3d>& out) {
    const Pose X = W[l] * c.X_L_shape;
    switch (c.kind) {
      case CollisionShape::Kind::Box:
        for (int k = 0; k < 8; ++k) {
          const Eigen::Vector3d h = 0.5 * c.box_size_m;
          out.push_back(X * Eigen::Vector3d((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                                            (k & 4) ? h.z() : -h.z()));
        }
        break;
      case CollisionShape::Kind::Sphere:
        out.push_back(X.p_AB - Eigen::Vector3d(0, 0, c.radius_m));
        break;
      case CollisionShape::Kind::Cylinder: {
        const Eigen::Vector3d axis = X.R_AB.col(2);
        // Lowest rim points: the disk direction that points most down, or a ring when vertical.
        Eigen::Vector3d down =
            Eigen::Vector3d(0, 0, -1) - axis * axis.dot(Eigen::Vector3d(0, 0, -1));
        for (double e : {-0.5, 0.5}) {
          const Eigen::Vector3d centre = X.p_AB + e * c.length_m * axis;
          if (down.norm() > 1e-9) {
            out.push_back(centre + c.radius_m * down.normalized());
          } else {
            for (int k = 0; k < 16; ++k) {
              const double a = 2 * kPi * k / 16;
              out.push_back(centre + c.radius_m * (std::cos(a) * X.R_AB.col(0) +
                                                   std::sin(a) * X.R_AB.col(1)));
            }
          }
        }
        break;
      }
      case CollisionShape::Kind::Mesh: {
        if (c.mesh_path.empty()) {
          report.warnings.push_back("link '" + links[l].name + "': collision mesh '" + c.uri +
                                    "' not found: " + c.resolve_error);
          mesh_error.emplace(
              l, std::make_pair(false, "'" + c.uri + "' not found: " + c.resolve_error));
          break;
        }
        auto it = meshes.find(c.mesh_path);
        if (it == meshes.end()) {
          try {
            it = meshes.emplace(c.mesh_path, loadMesh(c.mesh_path, c.scale)).first;
          } catch (const std::invalid_argument& e) {
            report.warnings.push_back("link '" + links[l].name + "': collision mesh not read (" +
                                      e.what() + ")");
            unreadable[c.mesh_path] = e.what();
            it = meshes.emplace(c.mesh_path, TriangleMesh{}).first;
          }
        }
        if (const auto u = unreadable.find(c.mesh_path);
            u != unreadable.end()) {  // also for a link sharing it
          mesh_error.emplace(
              l, std::make_pair(true, "'" + c.uri + "' could not be read (" + u->second + ")"));
          break;
        }
        for (const Eigen::Vector3f& v : it->second.positions_m) out.push_back(X * v.cast<double>());
        break;
      }
    }
  };
  for (int l : order) {
    for (const CollisionShape& c : links[l].collisions) shapePoints(l, c, points[l]);
  }
  std::vector<double> low(nl, 1e300);   // per group
  double top = -1e300, bottom = 1e300;  // of the whole robot
  for (int l : order) {
    double z = W[l].p_AB.z();
    if (!points[l].empty()) {
      z = 1e300;
      for (const auto& p : points[l]) z = std::min(z, p.z());
    }
    for (const auto& p : points[l]) top = std::max(top, p.z());
    top = std::max(top, W[l].p_AB.z());
    low[group[l]] = std::min(low[group[l]], z);
    bottom = std::min(bottom, z);
  }
  const double height = std::max(top - bottom, 1e-6);

  // --- The feet: the ends of the movable tree (rigid groups with no moving joint below them)
  // whose lowest point is (nearly) the lowest of all ends. --------------------------------
  std::vector<char> has_moving_below(nl, 0);
  for (size_t i = order.size(); i-- > 1;) {
    const int l = order[i];
    const Joint& j = joints[links[l].parent_joint];
    if (isMovable(j.type) || has_moving_below[l]) has_moving_below[j.parent_link] = 1;
  }
  std::vector<int> ends;
  double end_bottom = 1e300;
  for (int l : order) {
    // An end: a group whose subtree has no moving joint (has_moving_below of its root link).
    if (group[l] != l || l == root || has_moving_below[l]) continue;
    ends.push_back(l);
    end_bottom = std::min(end_bottom, low[l]);
  }
  auto isAncestor = [&](int a, int b) {  // link a above link b (or equal)
    for (int cur = b;; cur = joints[links[cur].parent_joint].parent_link) {
      if (cur == a) return true;
      if (cur == root || links[cur].parent_joint < 0) return false;
    }
  };
  std::vector<int> feet;
  for (int e : ends) {
    if (low[e] <= end_bottom + kFootLevelFraction * height) feet.push_back(e);
  }
  auto movableAbove = [&](int l,
                          int stop) {  // movable joints from link l up to `stop`, nearest first
    std::vector<int> out;
    for (int cur = l; cur != stop && links[cur].parent_joint >= 0;
         cur = joints[links[cur].parent_joint].parent_link) {
      if (isMovable(joints[links[cur].parent_joint].type)) out.push_back(links[cur].parent_joint);
    }
    return out;
  };
  auto names = [&](const std::vector<int>& js) {
    std::vector<std::string> v;
    v.reserve(js.size());
    for (int j : js) v.push_back(joints[j].name);
    return v;
  };
  const std::string why =
      "the method needs two serial legs of six revolute joints each from the trunk to a foot (a "
      "12-joint chain from sole to sole)";
  if (feet.size() != 2) {
    std::string found;
    for (int f : feet) {
      found += (found.empty() ? "" : "; ") + std::string("'") + links[f].name +
               "' (lowest point z = " + num(low[f]) + " m, moved by " +
               joinNames(names(movableAbove(f, root))) + ")";
    }
    if (feet.size() > 2) {
      fail(m, std::to_string(feet.size()) +
                  " feet at the robot's lowest level at the zero posture: " + found +
                  "; a third leg is not a biped: " + why);
    }
    fail(m, (feet.empty() ? std::string("no foot found") : "only one foot found: " + found) +
                " at the robot's lowest level at the zero posture; " + why);
  }

  // --- The trunk, the legs, left and right. -----------------------------------------------
  int trunk = feet[0];
  while (!isAncestor(trunk, feet[1])) trunk = joints[links[trunk].parent_joint].parent_link;
  report.trunk = links[trunk].name;
  std::array<std::vector<int>, 2> leg;  // trunk → foot, per found foot
  for (int k = 0; k < 2; ++k) {
    leg[k] = movableAbove(feet[k], trunk);
    std::reverse(leg[k].begin(), leg[k].end());
    if (leg[k].size() != 6) {
      fail(m, "the leg from '" + links[trunk].name + "' to the foot '" + links[feet[k]].name +
                  "' has " + std::to_string(leg[k].size()) + " moving joints (" +
                  joinNames(names(leg[k])) + "); " + why);
    }
    for (int j : leg[k]) {
      if (!isLegType(joints[j].type)) {
        fail(m, "joint '" + joints[j].name + "' on the leg to '" + links[feet[k]].name + "' is " +
                    toString(joints[j].type) + "; " + why);
      }
      if (joints[j].mimic) {
        fail(m, "joint '" + joints[j].name + "' on the leg to '" + links[feet[k]].name +
                    "' mimics '" + joints[j].mimic->joint +
                    "': a coupled (parallel or closed-chain) leg; " + why);
      }
    }
  }
  std::set<int> leg_joints;
  for (const auto& l : leg) leg_joints.insert(l.begin(), l.end());
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].mimic && leg_joints.count(m.jointIndex(joints[j].mimic->joint))) {
      fail(m, "joint '" + joints[j].name + "' mimics the leg joint '" + joints[j].mimic->joint +
                  "': a parallel or closed-chain leg; " + why);
    }
  }
  // No moving branch off a leg below the trunk (a parallel linkage, a toe on a branch).
  for (int l : order) {
    const int pj = links[l].parent_joint;
    if (pj < 0 || !kept[l] || !isMovable(joints[pj].type) || leg_joints.count(pj)) continue;
    for (int k = 0; k < 2; ++k) {
      const int first_child = joints[leg[k][0]].child_link;
      if (isAncestor(first_child, l)) {
        fail(m, "joint '" + joints[pj].name + "' moves link '" + links[l].name +
                    "', a branch off the leg between '" + links[trunk].name + "' and '" +
                    links[feet[k]].name + "': a parallel or branched leg; " + why);
      }
    }
  }
  const Pose W_trunk = W[trunk];
  const double y0 = (W_trunk.inverse() * W[feet[0]]).p_AB.y(),
               y1 = (W_trunk.inverse() * W[feet[1]]).p_AB.y();
  if (!(std::abs(y0 - y1) > 1e-6) || (y0 > 0) == (y1 > 0)) {
    fail(m, "cannot tell left from right: the feet '" + links[feet[0]].name + "' and '" +
                links[feet[1]].name + "' lie at y = " + num(y0) + " and " + num(y1) +
                " m in the trunk '" + links[trunk].name +
                "' frame at the zero posture (left is y > 0)");
  }
  const int right = y0 < y1 ? 0 : 1;  // index into feet/leg of the right foot
  const std::array<int, 2> foot{feet[right], feet[1 - right]};
  const std::array<std::vector<int>, 2> legs{leg[right], leg[1 - right]};
  report.total_mass_kg = 0.0;
  for (int l : order) {
    if (links[l].inertial) report.total_mass_kg += links[l].inertial->mass_kg;
  }
  for (int s = 0; s < 2; ++s) {
    LegInfo& info = report.legs[s];
    info.side = s == 0 ? "right" : "left";
    int votes = sideFromName(links[foot[s]].name);
    for (int j : legs[s]) {
      const Joint& uj = joints[j];
      info.joints.push_back(uj.name);
      votes += sideFromName(uj.name);
      const Eigen::Vector3d a =
          W_trunk.R_AB.transpose() * (W[uj.parent_link].R_AB * uj.X_parent_joint.R_AB * uj.axis_J);
      info.axes_trunk.push_back(a.normalized());
      info.classes.push_back(axisClass(a));
    }
    if ((s == 0 && votes > 0) || (s == 1 && votes < 0)) {
      report.warnings.push_back("the leg to '" + links[foot[s]].name + "' is the " + info.side +
                                " leg by the geometry (y " + (s == 0 ? "<" : ">") +
                                " 0 in the trunk frame), but its names say " +
                                (s == 0 ? "left" : "right"));
    }
  }
  {
    const Joint& hip = joints[legs[0].front()];
    const Joint& ankle = joints[legs[0].back()];
    report.leg_length_m = ((W[hip.parent_link] * hip.X_parent_joint).p_AB -
                           (W[ankle.parent_link] * ankle.X_parent_joint).p_AB)
                              .norm();
  }

  // --- Locked joints: every other movable joint, at the study's posture. -------------------
  for (const auto& [name, value] : settings.locked_joints) {
    const int j = m.jointIndex(name);
    if (j < 0)
      fail(m, "model.locked_joints names '" + name + "', which is not a joint of the URDF");
    if (leg_joints.count(j))
      fail(m, "model.locked_joints names '" + name + "', a leg joint: the legs' 12 joints move");
    if (!isMovable(joints[j].type)) {
      fail(m, "model.locked_joints names '" + name + "', a " +
                  std::string(toString(joints[j].type)) + " joint: there is nothing to lock");
    }
    if (!kept[joints[j].child_link])
      fail(m, "model.locked_joints names '" + name + "', which is part of the free base");
    if (!std::isfinite(value))
      fail(m, "model.locked_joints." + name + ": the posture is not finite");
    const JointLimits& L = joints[j].limits;
    if (joints[j].type != JointType::Continuous &&
        (value < L.lower_rad - 1e-12 || value > L.upper_rad + 1e-12)) {
      fail(m, "model.locked_joints." + name + ": " + num(value) + " is outside the joint's range " +
                  num(L.lower_rad) + " … " + num(L.upper_rad));
    }
  }
  std::map<int, double> value_of;
  std::vector<std::pair<int, double>> locked;
  std::function<double(int, int)> posture = [&](int j, int depth) -> double {
    if (auto it = value_of.find(j); it != value_of.end()) return it->second;
    const Joint& uj = joints[j];
    double v = 0.0;
    std::string source;
    if (auto it = settings.locked_joints.find(uj.name); it != settings.locked_joints.end()) {
      v = it->second;
      source = "study";
    } else if (uj.mimic && depth < 64 && m.jointIndex(uj.mimic->joint) >= 0 &&
               !leg_joints.count(m.jointIndex(uj.mimic->joint))) {
      v = uj.mimic->multiplier * posture(m.jointIndex(uj.mimic->joint), depth + 1) +
          uj.mimic->offset;
      source = "mimics '" + uj.mimic->joint + "'";
    } else {
      if (uj.type != JointType::Continuous)
        v = std::clamp(0.0, uj.limits.lower_rad, uj.limits.upper_rad);
      source = v == 0.0 ? "default (0)" : "default (0 clamped into the range)";
    }
    value_of[j] = v;
    LockedJoint lj;
    lj.name = uj.name;
    lj.type = uj.type;
    lj.value = v;
    lj.source = source;
    lj.hangs_from = links[uj.parent_link].name;
    std::vector<int> stack{uj.child_link};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      if (links[l].inertial) lj.merged_mass_kg += links[l].inertial->mass_kg;
      for (int c : links[l].child_joints) stack.push_back(joints[c].child_link);
    }
    report.locked.push_back(lj);
    return v;
  };
  for (int l : order) {
    const int pj = links[l].parent_joint;
    if (pj < 0 || l == root) continue;
    const JointType t = joints[pj].type;
    if (leg_joints.count(pj)) continue;
    if (isMovable(t)) {
      locked.emplace_back(pj, posture(pj, 0));
    } else if (t == JointType::Floating || t == JointType::Planar) {
      locked.emplace_back(pj, 0.0);
      LockedJoint lj;
      lj.name = joints[pj].name;
      lj.type = t;
      lj.source = "held at its origin";
      lj.hangs_from = links[joints[pj].parent_link].name;
      report.locked.push_back(lj);
    }
  }
  for (const LockedJoint& lj : report.locked) {
    const int j = m.jointIndex(lj.name);
    if (joints[j].type != JointType::Continuous && joints[j].type != JointType::Floating &&
        joints[j].type != JointType::Planar &&
        (lj.value < joints[j].limits.lower_rad - 1e-9 ||
         lj.value > joints[j].limits.upper_rad + 1e-9)) {
      fail(m, "joint '" + lj.name + "' (" + lj.source + ") would be locked at " + num(lj.value) +
                  ", outside its range " + num(joints[j].limits.lower_rad) + " … " +
                  num(joints[j].limits.upper_rad) + "; set it in model.locked_joints");
    }
  }

  // --- Soles. ------------------------------------------------------------------------------
  std::vector<Model::ExtraFrame> extra;
  const char* sole_names[2] = {"r_sole", "l_sole"};
  for (int s = 0; s < 2; ++s) {
    SoleInfo& sole = report.soles[s];
    sole.foot_link = links[foot[s]].name;
    const std::optional<SoleOverride>& over = s == 0 ? settings.right_sole : settings.left_sole;
    const int existing = m.linkIndex(sole_names[s]);
    const char* key = s == 0 ? "model.feet.right" : "model.feet.left";
    if (over) {
      const int l = m.linkIndex(over->link);
      if (l < 0 || !kept[l])
        fail(m, std::string(key) + ".link: '" + over->link + "' is not a link of the robot");
      if (group[l] != foot[s]) {
        fail(m, std::string(key) + ".link: '" + over->link + "' is not rigidly on the " +
                    report.legs[s].side + " foot '" + sole.foot_link + "'");
      }
      sole.frame_link = over->link;
      sole.X_link_sole.p_AB = over->xyz_m;
      sole.X_link_sole.R_AB = (Eigen::AngleAxisd(over->rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(over->rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(over->rpy_rad.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
      sole.length_m = over->length_m;
      sole.width_m = over->width_m;
      sole.source = "study";
      if (existing >= 0) {
        fail(m, std::string(key) + ": the URDF already has a link '" + sole_names[s] +
                    "'; the sole frame is that link (remove the override)");
      }
      extra.push_back({sole_names[s], l, sole.X_link_sole});
      continue;
    }
    if (existing >= 0) {
      if (!kept[existing] || group[existing] != foot[s]) {
        fail(m, std::string("link '") + sole_names[s] + "' is not rigidly on the " +
                    report.legs[s].side + " foot '" + sole.foot_link +
                    "' (found by the geometry: y " + (s == 0 ? "<" : ">") +
                    " 0 in the trunk frame)");
      }
      sole.frame_link = sole_names[s];
      sole.source = std::string("URDF frame '") + sole_names[s] + "'";
      continue;
    }
    // Derived from the foot's collision geometry, in the trunk's axes.
    std::vector<Eigen::Vector3d> pts;  // trunk frame
    std::vector<std::string> kinds;
    int boxes = 0, spheres = 0, cylinders = 0, mesh_shapes = 0;
    double box_tilt = 0.0;
    for (int l : order) {
      if (group[l] != foot[s]) continue;
      for (const CollisionShape& c : links[l].collisions) {
        switch (c.kind) {
          case CollisionShape::Kind::Box: {
            ++boxes;
            // The face most facing down: its tilt from the trunk's −z.
            const Eigen::Matrix3d R = W_trunk.R_AB.transpose() * (W[l] * c.X_L_shape).R_AB;
            double best = 0.0;
            for (int a = 0; a < 3; ++a) best = std::max(best, std::abs(R.col(a).z()));
            box_tilt = std::max(box_tilt, std::acos(std::min(1.0, best)));
            break;
          }
          case CollisionShape::Kind::Sphere: ++spheres; break;
          case CollisionShape::Kind::Cylinder: ++cylinders; break;
          case CollisionShape::Kind::Mesh: ++mesh_shapes; break;
        }
      }
      for (const auto& p : points[l]) pts.push_back(W_trunk.inverse() * p);
    }
    if (pts.empty() && mesh_shapes > 0) {
      std::pair<bool, std::string> why{true, "which could not be used"};
      for (int l : order) {
        if (group[l] == foot[s] && mesh_error.count(l)) {
          why = mesh_error.at(l);
          break;
        }
      }
      const std::string sole_key = std::string(key) + ": link, xyz, rpy, length_m, width_m";
      fail(m, "the " + report.legs[s].side + " foot '" + sole.foot_link +
                  "' is modelled by a collision mesh, " + why.second +
                  ", and the URDF has no sole frame '" + sole_names[s] + "': " +
                  (why.first ? "mend or replace the mesh (STL, OBJ or Collada), or give the sole "
                               "in the study (" +
                                   sole_key + ")"
                             : "give the mesh's package folder (model.package_paths in the study, "
                               "or --package-path "
                               "on the command line) or the sole in the study (" +
                                   sole_key + ")"));
    }
    if (pts.empty()) {
      fail(m, "the " + report.legs[s].side + " foot '" + sole.foot_link +
                  "' has no collision geometry and the URDF no sole frame '" + sole_names[s] +
                  "': give the sole in the study (" + key + ": link, xyz, rpy, length_m, width_m)");
    }
    double zmin = 1e300;
    for (const auto& p : pts) zmin = std::min(zmin, p.z());
    std::vector<Eigen::Vector3d> contact;
    for (const auto& p : pts) {
      if (p.z() <= zmin + kSoleContactTolerance_m) contact.push_back(p);
    }
    Eigen::Vector3d lo = contact[0], hi = contact[0];
    for (const auto& p : contact) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    double tilt = box_tilt;
    if (spheres >= 3 && boxes == 0 && mesh_shapes == 0 && cylinders == 0) {
      // The plane through the spheres' lowest points: least squares z = a x + b y + c.
      Eigen::MatrixXd A(static_cast<Eigen::Index>(pts.size()), 3);
      Eigen::VectorXd z(static_cast<Eigen::Index>(pts.size()));
      for (size_t i = 0; i < pts.size(); ++i) {
        A.row(static_cast<Eigen::Index>(i)) << pts[i].x(), pts[i].y(), 1.0;
        z[static_cast<Eigen::Index>(i)] = pts[i].z();
      }
      const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(z);
      tilt = std::atan(std::hypot(abc.x(), abc.y()));
    }
    std::string what = boxes       ? "collision box"
                       : spheres   ? std::to_string(spheres) + " collision spheres"
                       : cylinders ? "collision cylinder"
                                   : "collision mesh";
    if (boxes + spheres + cylinders + mesh_shapes > 1 &&
        !(spheres && !boxes && !cylinders && !mesh_shapes)) {
      what = "collision geometry";
    }
    const double length = hi.x() - lo.x(), width = hi.y() - lo.y();
    if (tilt > kMaxSoleTilt_rad || length < 1e-3 || width < 1e-3) {
      std::ostringstream msg;
      msg << "the " << report.legs[s].side << " foot '" << sole.foot_link
          << "' is not flat at the zero posture: its " << what << " touches the ground over "
          << length * 1e3 << " x " << width * 1e3 << " mm";
      if (tilt > kMaxSoleTilt_rad)
        msg << ", its lowest face tilted by " << tilt * 180 / kPi << " degrees (at most "
            << kMaxSoleTilt_rad * 180 / kPi << " allowed)";
      msg << "; give the sole in the study (" << key << ": link, xyz, rpy, length_m, width_m)";
      fail(m, msg.str());
    }
    Pose S_trunk;  // S in the trunk frame: middle of the front edge, trunk axes, z up
    S_trunk.p_AB = Eigen::Vector3d(hi.x(), 0.5 * (lo.y() + hi.y()), zmin);
    sole.frame_link = sole.foot_link;
    sole.X_link_sole = W[foot[s]].inverse() * (W_trunk * S_trunk);
    if ((sole.X_link_sole.R_AB - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12)
      sole.X_link_sole.R_AB.setIdentity();
    sole.length_m = length;
    sole.width_m = width;
    sole.tilt_rad = tilt;
    sole.source = what + " of '" + sole.foot_link + "'";
    extra.push_back({sole_names[s], foot[s], sole.X_link_sole});
  }

  // Limits as real URDFs have them: none, or placeholders.
  for (int s = 0; s < 2; ++s) {
    for (int j : legs[s]) {
      const Joint& uj = joints[j];
      const JointLimits& L = uj.limits;
      std::vector<LimitIssue> issues;
      auto issue = [&](const char* field, std::string what) {
        issues.push_back({uj.name, field, std::move(what)});
      };
      const std::string none = uj.has_limits ? "no " : "no <limit>, so no ";
      if (L.velocity_radps <= 0.0)
        issue("velocity_radps", none + "velocity limit");
      else if (L.velocity_radps >= 100.0)
        issue("velocity_radps",
              "velocity limit " + num(L.velocity_radps) + " rad/s looks like a placeholder");
      if (L.effort_Nm <= 0.0)
        issue("effort_Nm", none + "effort limit");
      else if (L.effort_Nm >= 1000.0 && report.total_mass_kg < 50.0)
        issue("effort_Nm", "effort limit " + num(L.effort_Nm) +
                               " N m looks like a placeholder on a robot of " +
                               num(report.total_mass_kg) + " kg");
      if (uj.type == JointType::Revolute && L.lower_rad == L.upper_rad)
        issue("range", "lower = upper = " + num(L.lower_rad) + " rad");
      if (uj.type == JointType::Continuous) issue("range", "continuous (no range)");
      for (const LimitIssue& i : issues) {
        report.warnings.push_back("joint '" + uj.name + "': " + i.what);
        report.limit_issues.push_back(i);
      }
    }
  }

  Model reduced = m.withLockedJoints(locked, root, extra);
  std::vector<Model::PointMass> masses;
  for (const auto& [name, p] : settings.payloads) {
    const int l = reduced.linkIndex(p.link);
    if (l < 0) {
      throw std::invalid_argument(
          "payload '" + name + "': " +
          (m.linkIndex(p.link) >= 0
               ? "link '" + p.link + "' is above the free base (" + report.free_base +
                     ") and dropped with it; put the payload on the trunk or a link below it"
               : "no link '" + p.link + "' in the URDF"));
    }
    masses.push_back({l, p.mass_kg, p.p_link_m});
    report.payload_mass_kg += p.mass_kg;
  }
  report.total_mass_kg += report.payload_mass_kg;
  Biped out{masses.empty() ? std::move(reduced) : reduced.withPointMasses(masses),
            std::move(report)};
  return out;
}

}  // namespace gs
