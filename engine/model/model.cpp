#include "model/model.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace gs {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

std::string fmtDouble(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Collects urdfdom's error and warning lines while it parses, so that they end up in our
/// message instead of on stderr. console_bridge's handler is process-wide by its design, so
/// the capture is serialised by a mutex; nothing else in the engine touches it.
class UrdfdomLogCapture : public console_bridge::OutputHandler {
 public:
  UrdfdomLogCapture() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~UrdfdomLogCapture() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomLogCapture(const UrdfdomLogCapture&) = delete;
  UrdfdomLogCapture& operator=(const UrdfdomLogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    std::string& into = level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR ? errors_ : text_;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!into.empty()) into += "; ";
      into += text;
    }
  }
  const std::string& text() const { return text_; }
  /// Error-level lines: urdfdom sometimes logs an error (e.g. "mass [nan] is not a float") and
  /// still returns a model with zeros in place of what it could not read.
  const std::string& errors() const { return errors_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::string text_, errors_;
};

/// Structural checks on the raw XML, before urdfdom sees it, so that every refusal names
/// the element at fault (urdfdom itself reports some of these only as "not a valid tree").
void precheckXml(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    fail(source, std::string("malformed XML at line ") + std::to_string(doc.ErrorLineNum()) + ": " +
                     doc.ErrorStr());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) fail(source, "no <robot> root element");

  // urdfdom (3.x, Debian 12) reports a value it cannot parse by handing the value itself to
  // console_bridge as a printf format (CONSOLE_BRIDGE_logError(e.what()) in parsePose,
  // parseBox, …): a '%' there ("0 0 1.57%n") makes it read or write through garbage
  // pointers, a crash found by fuzz_urdf. No number, vector or name in a URDF holds a '%';
  // a mesh filename may (a URL escape such as %20) and is never reported that way. Every
  // element is visited, iteratively (a deep tree must not exhaust the stack).
  for (std::vector<const tinyxml2::XMLElement*> stack = {robot}; !stack.empty();) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::strchr(a->Value(), '%') == nullptr || std::strcmp(a->Name(), "filename") == 0)
        continue;
      fail(source,
           "line " + std::to_string(e->GetLineNum()) + ": <" + e->Name() + "> attribute " +
               a->Name() +
               " holds a '%', which no URDF number, vector or name contains (urdfdom would read it "
               "as a format directive when it reports the value)");
    }
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      stack.push_back(c);
  }

  std::set<std::string> links;
  for (auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* n = e->Attribute("name");
    if (n == nullptr || *n == '\0') {
      fail(source, "a <link> at line " + std::to_string(e->GetLineNum()) + " has no name");
    }
    if (!links.insert(n).second) fail(source, std::string("duplicate link name '") + n + "'");
  }
  if (links.empty()) fail(source, "the robot has no <link>");

  std::set<std::string> joints;
  std::map<std::string, std::string> parent_joint_of;  // child link -> joint
  std::map<std::string, std::string> parent_link_of;   // child link -> parent link
  for (auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* n = e->Attribute("name");
    const std::string line = std::to_string(e->GetLineNum());
    if (n == nullptr || *n == '\0') fail(source, "a <joint> at line " + line + " has no name");
    const std::string jn = n;
    if (!joints.insert(jn).second) fail(source, "duplicate joint name '" + jn + "'");
    auto linkAttr = [&](const char* tag) -> std::string {
      const tinyxml2::XMLElement* t = e->FirstChildElement(tag);
      const char* l = t ? t->Attribute("link") : nullptr;
      if (l == nullptr) fail(source, "joint '" + jn + "' has no <" + tag + " link=…>");
      if (links.count(l) == 0) {
        fail(source, "joint '" + jn + "' names " + tag + " link '" + l + "', which does not exist");
      }
      return l;
    };
    const std::string parent = linkAttr("parent");
    const std::string child = linkAttr("child");
    if (parent == child)
      fail(source, "joint '" + jn + "' connects link '" + parent + "' to itself");
    auto [it, fresh] = parent_joint_of.emplace(child, jn);
    if (!fresh) {
      fail(source, "link '" + child + "' is the child of two joints, '" + it->second + "' and '" +
                       jn + "' (a kinematic loop; a URDF must be a tree)");
    }
    parent_link_of[child] = parent;
  }

  std::vector<std::string> roots;
  std::map<std::string, std::vector<std::string>> children_of;
  for (const auto& [child, parent] : parent_link_of) children_of[parent].push_back(child);
  for (const auto& l : links) {
    if (parent_link_of.count(l) == 0) roots.push_back(l);
  }
  // Every link must be reached walking down from a root; a link on a cycle (or below one)
  // never is. One walk down, then at most one walk up: O(links log links) however deep.
  std::set<std::string> reached(roots.begin(), roots.end());
  for (std::vector<std::string> stack = roots; !stack.empty();) {
    const std::string l = std::move(stack.back());
    stack.pop_back();
    const auto it = children_of.find(l);
    if (it == children_of.end()) continue;
    for (const std::string& c : it->second) {
      if (reached.insert(c).second) stack.push_back(c);
    }
  }
  for (const auto& l : links) {
    if (reached.count(l)) continue;
    std::set<std::string> seen;  // walking up from an unreached link ends on its cycle
    std::string cur = l;
    while (seen.insert(cur).second) cur = parent_link_of.at(cur);
    fail(source, "the joints form a loop through link '" + cur + "' (joint '" +
                     parent_joint_of[cur] + "'); a URDF must be a tree");
  }
  if (roots.size() != 1) {
    std::string names;
    for (const auto& r : roots) names += (names.empty() ? "" : ", ") + r;
    fail(source, std::to_string(roots.size()) + " root links (" + names +
                     "); a URDF needs exactly one link that is no joint's child");
  }
}

bool finite3(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

Pose toPose(const urdf::Pose& p, const std::string& source, const std::string& where) {
  double qx, qy, qz, qw;
  p.rotation.getQuaternion(qx, qy, qz, qw);
  if (!finite3(p.position.x, p.position.y, p.position.z) || !finite3(qx, qy, qz) ||
      !std::isfinite(qw)) {
    fail(source, where + ": <origin> has a non-finite number");
  }
  Pose X;
  X.p_AB = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.R_AB = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  return X;
}

JointType toJointType(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return JointType::Revolute;
    case urdf::Joint::CONTINUOUS: return JointType::Continuous;
    case urdf::Joint::PRISMATIC: return JointType::Prismatic;
    case urdf::Joint::FLOATING: return JointType::Floating;
    case urdf::Joint::PLANAR: return JointType::Planar;
    default: return JointType::Fixed;
  }
}

Inertial checkedInertial(const urdf::Inertial& in, const std::string& source,
                         const std::string& link) {
  const std::string where = "link '" + link + "'";
  if (!std::isfinite(in.mass) || in.mass <= 0.0) {
    fail(source, where + ": mass " + fmtDouble(in.mass) + " kg; a body's mass must be positive");
  }
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) fail(source, where + ": <inertia> has a non-finite entry");
  const Pose X_L_inertial = toPose(in.origin, source, where + " <inertial>");
  Inertial out;
  out.mass_kg = in.mass;
  out.p_L_com_m = X_L_inertial.p_AB;
  out.I_com_L_kgm2 = X_L_inertial.R_AB * I * X_L_inertial.R_AB.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(out.I_com_L_kgm2);
  const Eigen::Vector3d& ev = eig.eigenvalues();
  const std::string moments = " (principal moments " + fmtDouble(ev(0)) + ", " + fmtDouble(ev(1)) +
                              ", " + fmtDouble(ev(2)) + " kg m^2)";
  if (ev.minCoeff() <= 0.0)
    fail(source, where + ": inertia tensor is not positive definite" + moments);
  // Every rigid body has I1 + I2 >= I3 for its principal moments (sorted ascending here);
  // a small relative slack admits tensors rounded when exported.
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-6)) {
    fail(source, where +
                     ": inertia tensor breaks the triangle inequality I1 + I2 >= I3, so no rigid "
                     "body has it" +
                     moments);
  }
  return out;
}

/// Resolves a mesh URI: a plain or file:// path (relative to the URDF's folder), or
/// package://NAME/rest, where NAME is looked for among the URDF's parent folders and in the
/// folders of ROS_PACKAGE_PATH (after the caller's `package_paths`). Returns "" and says why
/// in `error` when it cannot.
std::string resolveMeshUri(const std::string& uri, const std::string& base_dir,
                           const std::vector<std::string>& package_paths, std::string& error) {
  namespace fs = std::filesystem;
  std::string file = uri;
  if (file.rfind("file://", 0) == 0) file = file.substr(7);
  if (file.rfind("package://", 0) != 0) {
    fs::path p(file);
    if (p.is_relative()) p = fs::path(base_dir) / p;
    return p.lexically_normal().string();
  }
  const std::string rest = file.substr(10);
  const auto slash = rest.find('/');
  const std::string pkg = rest.substr(0, slash);
  const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
  std::vector<fs::path> candidates;
  for (const std::string& dir : package_paths) {
    if (dir.empty()) continue;
    if (fs::path(dir).filename() == pkg) candidates.push_back(dir);
    candidates.push_back(fs::path(dir) / pkg);
  }
  for (fs::path d = fs::path(base_dir).lexically_normal(); !d.empty(); d = d.parent_path()) {
    if (d.filename() == pkg) candidates.push_back(d);
    if (d == d.parent_path()) break;
  }
  if (const char* rpp = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream ss(rpp);
    for (std::string dir; std::getline(ss, dir, ':');) {
      if (dir.empty()) continue;
      if (fs::path(dir).filename() == pkg) candidates.push_back(dir);
      candidates.push_back(fs::path(dir) / pkg);
    }
  }
  std::error_code ec;
  for (const fs::path& c : candidates) {
    if (fs::is_directory(c, ec)) return (c / inside).lexically_normal().string();
  }
  error = "package '" + pkg +
          "' not found (looked for a folder of that name in the package paths given" +
          std::string(package_paths.empty() ? " (none)" : "") +
          ", above the URDF and in ROS_PACKAGE_PATH)";
  return "";
}

}  // namespace

const char* toString(JointType type) {
  switch (type) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Floating: return "floating";
    case JointType::Planar: return "planar";
  }
  return "unknown";
}

Model Model::loadUrdfFile(const std::string& path, const std::vector<std::string>& package_paths) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw std::invalid_argument(path + ": no such file");
  if (std::filesystem::is_directory(status))
    throw std::invalid_argument(path + ": is a directory, not a URDF file");
  if (!std::filesystem::is_regular_file(status))
    throw std::invalid_argument(path + ": is not a regular file");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw std::invalid_argument(path + ": cannot read the URDF file: " + ec.message());
  if (bytes == 0) throw std::invalid_argument(path + ": the URDF file is empty");
  if (bytes > kMaxUrdfFileBytes) {
    throw std::invalid_argument(path + ": the URDF file is " + std::to_string(bytes) +
                                " bytes, more than the " + std::to_string(kMaxUrdfFileBytes) +
                                " we accept");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(path + ": cannot read the URDF file");
  const std::filesystem::path abs = std::filesystem::absolute(path).lexically_normal();
  return loadUrdfString(text.str(), abs.string(), abs.parent_path().string(), package_paths);
}

namespace {

/// urdfdom's links own their children (shared_ptr), so dropping the model of a deep chain
/// frees it recursively, one call frame per link: a 2·10^5-link chain (within our file size
/// limit) overflows an 8 MiB stack. Cutting those edges first lets the flat link map free
/// every link on its own, on every way out of loadUrdfString.
class FlatUrdfRelease {
 public:
  explicit FlatUrdfRelease(urdf::ModelInterfaceSharedPtr& m) : m_(m) {}
  ~FlatUrdfRelease() {
    if (!m_) return;
    for (auto& [name, link] : m_->links_) {
      if (link) link->child_links.clear();
    }
    m_.reset();
  }
  FlatUrdfRelease(const FlatUrdfRelease&) = delete;
  FlatUrdfRelease& operator=(const FlatUrdfRelease&) = delete;

 private:
  urdf::ModelInterfaceSharedPtr& m_;
};

}  // namespace

Model Model::loadUrdfString(const std::string& xml, const std::string& source,
                            const std::string& base_dir,
                            const std::vector<std::string>& package_paths) {
  precheckXml(xml, source);
  urdf::ModelInterfaceSharedPtr urdf;
  const FlatUrdfRelease release_flat(urdf);
  std::string urdfdom_log, urdfdom_errors;
  {
    UrdfdomLogCapture capture;
    urdf = urdf::parseURDF(xml);
    urdfdom_log = capture.text();
    urdfdom_errors = capture.errors();
  }
  if (!urdf || !urdfdom_errors.empty()) {
    std::string why = urdfdom_errors;
    if (!urdfdom_log.empty()) why += (why.empty() ? "" : "; ") + urdfdom_log;
    fail(source, "urdfdom refused the robot" + (why.empty() ? std::string() : ": " + why));
  }

  Model m;
  m.name_ = urdf->getName();
  m.source_ = source;
  std::map<std::string, int> link_index;
  for (const auto& [name, l] : urdf->links_) {
    Link link;
    link.name = name;
    if (l->inertial) link.inertial = checkedInertial(*l->inertial, source, name);
    for (const auto& v : l->visual_array) {
      if (!v || !v->geometry || v->geometry->type != urdf::Geometry::MESH) continue;
      const auto& mesh = static_cast<const urdf::Mesh&>(*v->geometry);
      VisualMesh vm;
      vm.uri = mesh.filename;
      vm.mesh_path = resolveMeshUri(mesh.filename, base_dir, package_paths, vm.resolve_error);
      vm.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      if (!vm.scale.allFinite()) fail(source, "link '" + name + "': mesh scale is not finite");
      vm.X_L_visual = toPose(v->origin, source, "link '" + name + "' <visual>");
      if (v->material) {
        vm.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b,
                                  v->material->color.a);
      }
      link.meshes.push_back(std::move(vm));
    }
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      const std::string where = "link '" + name + "' <collision>";
      CollisionShape shape;
      shape.X_L_shape = toPose(c->origin, source, where);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          shape.kind = CollisionShape::Kind::Box;
          shape.box_size_m = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          if (!shape.box_size_m.allFinite() || shape.box_size_m.minCoeff() < 0.0) {
            fail(source, where + ": box size must be finite and not negative");
          }
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.kind = CollisionShape::Kind::Cylinder;
          shape.radius_m = cy.radius;
          shape.length_m = cy.length;
          if (!std::isfinite(cy.radius) || !std::isfinite(cy.length) || cy.radius < 0.0 ||
              cy.length < 0.0) {
            fail(source, where + ": cylinder radius and length must be finite and not negative");
          }
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sp = static_cast<const urdf::Sphere&>(*c->geometry);
          shape.kind = CollisionShape::Kind::Sphere;
          shape.radius_m = sp.radius;
          if (!std::isfinite(sp.radius) || sp.radius < 0.0)
            fail(source, where + ": sphere radius must be finite and not negative");
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
          shape.kind = CollisionShape::Kind::Mesh;
          shape.uri = mesh.filename;
          shape.mesh_path =
              resolveMeshUri(mesh.filename, base_dir, package_paths, shape.resolve_error);
          shape.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
          if (!shape.scale.allFinite()) fail(source, where + ": mesh scale is not finite");
          break;
        }
        default: continue;
      }
      link.collisions.push_back(std::move(shape));
    }
    link_index[name] = static_cast<int>(m.links_.size());
    m.links_.push_back(std::move(link));
  }
  for (const auto& [name, j] : urdf->joints_) {
    Joint joint;
    joint.name = name;
    joint.type = toJointType(j->type);
    joint.parent_link = link_index.at(j->parent_link_name);
    joint.child_link = link_index.at(j->child_link_name);
    joint.X_parent_joint =
        toPose(j->parent_to_joint_origin_transform, source, "joint '" + name + "'");
    if (joint.type != JointType::Fixed && joint.type != JointType::Floating) {
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-9) {
        fail(source, "joint '" + name + "': axis (" + fmtDouble(axis.x()) + ", " +
                         fmtDouble(axis.y()) + ", " + fmtDouble(axis.z()) + ") has no direction");
      }
      joint.axis_J = axis.normalized();
    }
    if (j->limits) {
      const auto& l = *j->limits;
      if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || !std::isfinite(l.velocity) ||
          !std::isfinite(l.effort)) {
        fail(source, "joint '" + name + "': <limit> has a non-finite value");
      }
      if (l.velocity < 0.0 || l.effort < 0.0) {
        fail(source, "joint '" + name + "': <limit> velocity and effort must not be negative");
      }
      if (joint.type == JointType::Revolute || joint.type == JointType::Prismatic) {
        if (l.lower > l.upper) {
          fail(source, "joint '" + name + "': <limit> lower " + fmtDouble(l.lower) +
                           " is above upper " + fmtDouble(l.upper));
        }
        joint.limits.lower_rad = l.lower;
        joint.limits.upper_rad = l.upper;
      }
      joint.limits.velocity_radps = l.velocity;
      joint.limits.effort_Nm = l.effort;
      joint.has_limits = true;
    }
    if (j->mimic) {
      const auto& mi = *j->mimic;
      if (!std::isfinite(mi.multiplier) || !std::isfinite(mi.offset)) {
        fail(source, "joint '" + name + "': <mimic> has a non-finite multiplier or offset");
      }
      if (urdf->joints_.count(mi.joint_name) == 0) {
        fail(source, "joint '" + name + "': <mimic> names joint '" + mi.joint_name +
                         "', which does not exist");
      }
      joint.mimic = Joint::Mimic{mi.joint_name, mi.multiplier, mi.offset};
    }
    const int ji = static_cast<int>(m.joints_.size());
    m.links_[joint.child_link].parent_joint = ji;
    m.links_[joint.parent_link].child_joints.push_back(ji);
    m.joints_.push_back(std::move(joint));
  }
  m.root_ = link_index.at(urdf->getRoot()->name);
  return m;
}

Model Model::withPointMasses(const std::vector<PointMass>& masses) const {
  Model m = *this;
  // d·d E − d dᵀ: the inertia of a unit mass at offset d, about the origin of d.
  auto shift = [](const Eigen::Vector3d& d) -> Eigen::Matrix3d {
    return d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
  };
  for (const PointMass& pm : masses) {
    if (pm.link < 0 || pm.link >= static_cast<int>(m.links_.size()))
      throw std::invalid_argument("a point mass on link index " + std::to_string(pm.link) +
                                  ", which the model does not have");
    if (!std::isfinite(pm.mass_kg) || pm.mass_kg < 0.0 || !pm.p_L_m.allFinite())
      throw std::invalid_argument("a point mass on link '" +
                                  m.links_[static_cast<size_t>(pm.link)].name +
                                  "' with a negative or non-finite mass or position");
    if (pm.mass_kg == 0.0) continue;
    Link& link = m.links_[static_cast<size_t>(pm.link)];
    const Inertial old = link.inertial.value_or(Inertial{});
    Inertial now;
    now.mass_kg = old.mass_kg + pm.mass_kg;
    now.p_L_com_m = (old.mass_kg * old.p_L_com_m + pm.mass_kg * pm.p_L_m) / now.mass_kg;
    now.I_com_L_kgm2 = old.I_com_L_kgm2 + old.mass_kg * shift(old.p_L_com_m - now.p_L_com_m) +
                       pm.mass_kg * shift(pm.p_L_m - now.p_L_com_m);
    link.inertial = now;
  }
  return m;
}

Model Model::withLockedJoints(const std::vector<std::pair<int, double>>& locked, int root,
                              const std::vector<ExtraFrame>& extra) const {
  Model m = *this;
  for (const auto& [ji, value] : locked) {
    Joint& j = m.joints_.at(static_cast<size_t>(ji));
    Pose motion;
    if (j.type == JointType::Revolute || j.type == JointType::Continuous) {
      motion.R_AB = Eigen::AngleAxisd(value, j.axis_J).toRotationMatrix();
    } else if (j.type == JointType::Prismatic) {
      motion.p_AB = value * j.axis_J;
    }
    j.X_parent_joint = j.X_parent_joint * motion;
    j.type = JointType::Fixed;
  }
  for (const ExtraFrame& f : extra) {
    Link link;
    link.name = f.name;
    link.parent_joint = static_cast<int>(m.joints_.size());
    Joint j;
    j.name = f.name + "_joint";
    j.type = JointType::Fixed;
    j.parent_link = f.parent_link;
    j.child_link = static_cast<int>(m.links_.size());
    j.X_parent_joint = f.X_parent_frame;
    m.links_[static_cast<size_t>(f.parent_link)].child_joints.push_back(link.parent_joint);
    m.links_.push_back(std::move(link));
    m.joints_.push_back(std::move(j));
  }
  if (root != m.root_) {
    // Drop every link and joint not below `root`; indices are renumbered.
    std::vector<int> keep_link(m.links_.size(), -1), keep_joint(m.joints_.size(), -1);
    std::vector<Link> links;
    std::vector<Joint> joints;
    std::vector<int> stack{root};
    keep_link[static_cast<size_t>(root)] = 0;
    links.push_back(m.links_[static_cast<size_t>(root)]);
    std::vector<int> order{root};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      for (int ji : m.links_[static_cast<size_t>(l)].child_joints) {
        const int c = m.joints_[static_cast<size_t>(ji)].child_link;
        keep_joint[static_cast<size_t>(ji)] = static_cast<int>(joints.size());
        joints.push_back(m.joints_[static_cast<size_t>(ji)]);
        keep_link[static_cast<size_t>(c)] = static_cast<int>(links.size());
        links.push_back(m.links_[static_cast<size_t>(c)]);
        stack.push_back(c);
      }
    }
    for (Link& l : links) {
      l.parent_joint = l.parent_joint >= 0 ? keep_joint[static_cast<size_t>(l.parent_joint)] : -1;
      std::vector<int> children;
      for (int ji : l.child_joints) children.push_back(keep_joint[static_cast<size_t>(ji)]);
      l.child_joints = std::move(children);
    }
    for (Joint& j : joints) {
      j.parent_link = keep_link[static_cast<size_t>(j.parent_link)];
      j.child_link = keep_link[static_cast<size_t>(j.child_link)];
    }
    m.links_ = std::move(links);
    m.joints_ = std::move(joints);
    m.root_ = 0;
  }
  return m;
}

int Model::linkIndex(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Model::jointIndex(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double Model::totalMass_kg() const {
  double m = 0.0;
  for (const auto& l : links_) {
    if (l.inertial) m += l.inertial->mass_kg;
  }
  return m;
}

std::vector<Pose> Model::zeroPosePoses() const {
  std::vector<Pose> X_root(links_.size());
  std::vector<int> stack{root_};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    for (int ji : links_[l].child_joints) {
      const Joint& j = joints_[ji];
      X_root[j.child_link] = X_root[l] * j.X_parent_joint;
      stack.push_back(j.child_link);
    }
  }
  return X_root;
}

}  // namespace gs
