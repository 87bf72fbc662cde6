#include "sim/mjcf.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "io/atomic_file.hpp"
#include "model/mesh.hpp"

namespace gs {
namespace {

std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x == 0.0 ? 0.0 : x);
  return buffer;
}

std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

std::string quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string poseAttributes(const Pose& X) {
  return "pos=\"" + vec(X.p_AB) + "\" quat=\"" + quat(X.R_AB) + "\"";
}

// A rigid group of links: those joined by fixed joints. X_head_link places every member in
// the frame of the group's head (the link whose parent joint moves, or the root).
struct Group {
  int head = -1;
  std::map<int, Pose> X_head_link;
};

// Mass properties of a group in the frame of one of its links (B).
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d p_B_com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_com_B_kgm2 = Eigen::Matrix3d::Zero();
};

MassProperties merge(const Model& model, const Group& group, const Pose& X_B_head) {
  MassProperties out;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (const auto& [link, X_head_link] : group.X_head_link) {
    const auto& inertial = model.links()[static_cast<std::size_t>(link)].inertial;
    if (!inertial || inertial->mass_kg <= 0.0) continue;
    const Pose X_B_L = X_B_head * X_head_link;
    out.mass_kg += inertial->mass_kg;
    first_moment += inertial->mass_kg * (X_B_L * inertial->p_L_com_m);
  }
  if (out.mass_kg <= 0.0) return out;
  out.p_B_com_m = first_moment / out.mass_kg;
  for (const auto& [link, X_head_link] : group.X_head_link) {
    const auto& inertial = model.links()[static_cast<std::size_t>(link)].inertial;
    if (!inertial || inertial->mass_kg <= 0.0) continue;
    const Pose X_B_L = X_B_head * X_head_link;
    // I_c = Σ R I_L Rᵀ + m (|d|² 1 − d dᵀ), d = p_com,L − p_com   (parallel axes)
    const Eigen::Vector3d d = X_B_L * inertial->p_L_com_m - out.p_B_com_m;
    out.I_com_B_kgm2 +=
        X_B_L.R_AB * inertial->I_com_L_kgm2 * X_B_L.R_AB.transpose() +
        inertial->mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  out.I_com_B_kgm2 = 0.5 * (out.I_com_B_kgm2 + out.I_com_B_kgm2.transpose()).eval();
  return out;
}

// Binary STL: 80-byte header, triangle count, then per triangle a normal, three vertices and
// a 2-byte attribute, all little-endian floats.
std::string binaryStl(const TriangleMesh& mesh) {
  const auto triangles = static_cast<std::uint32_t>(mesh.triangleCount());
  std::string out(80, '\0');
  std::memcpy(out.data(), "gaitstudio export-mjcf", 22);
  auto put = [&out](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  put(&triangles, 4);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    const Eigen::Vector3f& a = mesh.positions_m[mesh.indices[3 * t]];
    const Eigen::Vector3f& b = mesh.positions_m[mesh.indices[3 * t + 1]];
    const Eigen::Vector3f& c = mesh.positions_m[mesh.indices[3 * t + 2]];
    Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() > 0.0f) n.normalize();
    for (const Eigen::Vector3f* v : std::initializer_list<const Eigen::Vector3f*>{&n, &a, &b, &c}) {
      const float xyz[3] = {v->x(), v->y(), v->z()};
      put(xyz, 12);
    }
    const std::uint16_t attribute = 0;
    put(&attribute, 2);
  }
  return out;
}

void checkOptions(const MjcfOptions& o) {
  if (!std::isfinite(o.timestep_s) || !(o.timestep_s > 0.0) || o.timestep_s > 1e-3 + 1e-15) {
    throw std::invalid_argument("the MuJoCo timestep must be above 0 and at most 1 ms; it is " +
                                num(o.timestep_s) + " s");
  }
  if (!o.joint_damping_Nms_per_rad.empty() &&
      o.joint_damping_Nms_per_rad.size() != static_cast<std::size_t>(kChainJoints)) {
    throw std::invalid_argument("the joint damping needs 12 values (chain order) or none");
  }
  for (double d : o.joint_damping_Nms_per_rad) {
    if (!std::isfinite(d) || d < 0.0) {
      throw std::invalid_argument("a joint damping must be a number >= 0; it is " + num(d));
    }
  }
  if (!std::isfinite(o.armature_kgm2) || o.armature_kgm2 < 0.0 || o.armature_kgm2 > 1e3) {
    throw std::invalid_argument("the armature must be a number of kg m² from 0 to 1000; it is " +
                                num(o.armature_kgm2));
  }
  const std::pair<const char*, double> scales[] = {{"friction scale", o.friction_scale},
                                                   {"trunk mass scale", o.trunk_mass_scale},
                                                   {"sole thickness", o.sole_thickness_m}};
  for (const auto& [what, value] : scales) {
    if (!std::isfinite(value) || !(value > 0.0) || value > 1e3) {
      throw std::invalid_argument(std::string("the ") + what +
                                  " must be a positive number (at most 1000); it is " + num(value));
    }
  }
}

class Writer {
 public:
  Writer(const PreparedStudy& prepared, const MjcfOptions& options)
      : p_(prepared), model_(prepared.model()), o_(options) {}

  MjcfRobot build() {
    checkOptions(o_);
    buildGroups();
    const StanceChain& chain = p_.chain();
    for (int i = 0; i < kChainJoints; ++i) {
      chain_index_[chain.joints()[static_cast<std::size_t>(i)].name] = i;
      robot_.leg_joints.push_back(chain.joints()[static_cast<std::size_t>(i)].name);
    }
    if (o_.visual_meshes) loadVisuals();

    std::ostringstream body;
    if (o_.root == MjcfOptions::Root::FreeTrunk) {
      const int root = model_.rootLink();
      trunk_group_ = group_of_.at(root);
      robot_.trunk_body = model_.links()[static_cast<std::size_t>(root)].name;
      emitBody(body, group_of_.at(root), root, Pose{}, -1, 2);
    } else {
      const std::string sole = o_.stance_sole.empty() ? chain.stanceSole() : o_.stance_sole;
      const int sole_link = model_.linkIndex(sole);
      if (sole_link < 0 || (sole != "r_sole" && sole != "l_sole")) {
        throw std::invalid_argument("the stance sole must be r_sole or l_sole; it is '" + sole +
                                    "'");
      }
      trunk_group_ = group_of_.at(model_.rootLink());
      robot_.trunk_body = model_.links()[static_cast<std::size_t>(model_.rootLink())].name;
      emitBody(body, group_of_.at(sole_link), sole_link, Pose{}, -1, 2);
    }

    const double mu = o_.friction_scale * p_.study().problem.contact.friction_coefficient;
    std::ostringstream x;
    x << "<mujoco model=\"" << escape(model_.name()) << "\">\n"
      << "  <!-- Written by GaitStudio from " << escape(p_.urdfPath())
      << " (docs/simulation.md). Bodies are the engine's rigid groups of URDF links, named by\n"
      << "       the link whose frame they use; masses, COMs and inertias are the URDF's merged. "
         "-->\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\""
      << (o_.visual_meshes ? " meshdir=\"meshes\"" : "") << "/>\n"
      << "  <option timestep=\"" << num(o_.timestep_s)
      << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\" cone=\"elliptic\"/>\n"
      << "  <default>\n"
      << "    <geom contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n"
      << "  </default>\n";
    if (!robot_.meshes.empty()) {
      x << "  <asset>\n";
      for (const MjcfMesh& m : robot_.meshes) {
        x << "    <mesh name=\"" << escape(stem(m.file_name)) << "\" file=\"" << escape(m.file_name)
          << "\"/>\n";
      }
      x << "  </asset>\n";
    }
    x << "  <worldbody>\n"
      << "    <light pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n"
      << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"1\" "
         "group=\"0\" condim=\"3\" friction=\""
      << num(mu) << " 0.005 0.0001\" rgba=\"0.8 0.8 0.8 1\"/>\n"
      << body.str() << "  </worldbody>\n"
      << "  <actuator>\n";
    for (const std::string& name : robot_.leg_joints) {
      const double effort = p_.limits().effort_Nm[chain_index_.at(name)];
      x << "    <motor name=\"" << escape(name) << "\" joint=\"" << escape(name) << "\" gear=\"1\"";
      if (effort > 0.0 && o_.actuator_ctrlrange)
        x << " ctrlrange=\"" << num(-effort) << " " << num(effort) << "\"";
      x << "/>\n";
    }
    x << "  </actuator>\n"
      << "</mujoco>\n";
    robot_.xml = x.str();
    return robot_;
  }

 private:
  static std::string stem(const std::string& file) {
    return std::filesystem::path(file).stem().string();
  }

  void buildGroups() {
    const auto& links = model_.links();
    const auto& joints = model_.joints();
    // Heads: the root and every child of a moving joint; members follow fixed joints.
    std::vector<int> stack = {model_.rootLink()};
    groups_.push_back({model_.rootLink(), {{model_.rootLink(), Pose{}}}});
    group_of_[model_.rootLink()] = 0;
    while (!stack.empty()) {
      const int link = stack.back();
      stack.pop_back();
      const int g = group_of_.at(link);
      for (int j : links[static_cast<std::size_t>(link)].child_joints) {
        const Joint& joint = joints[static_cast<std::size_t>(j)];
        const int child = joint.child_link;
        if (joint.type == JointType::Fixed) {
          groups_[static_cast<std::size_t>(g)].X_head_link[child] =
              groups_[static_cast<std::size_t>(g)].X_head_link.at(link) * joint.X_parent_joint;
          group_of_[child] = g;
        } else {
          if (joint.type != JointType::Revolute && joint.type != JointType::Continuous) {
            throw std::invalid_argument("joint '" + joint.name + "' is " + toString(joint.type) +
                                        "; the MuJoCo model takes hinge leg joints only");
          }
          group_of_[child] = static_cast<int>(groups_.size());
          groups_.push_back({child, {{child, Pose{}}}});
        }
        stack.push_back(child);
      }
    }
  }

  void loadVisuals() {
    std::vector<LinkVisual> visuals = loadModelMeshes(model_, &robot_.mesh_warnings);
    std::map<std::string, int> used;
    for (LinkVisual& v : visuals) {
      if (v.mesh.triangleCount() == 0) continue;
      std::string base = model_.links()[static_cast<std::size_t>(v.link)].name;
      for (char& c : base) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
      }
      const int n = used[base]++;
      std::string file = base;
      if (n > 0) {
        file.push_back('_');
        file.append(std::to_string(n));
      }
      file += ".stl";
      robot_.meshes.push_back({file, binaryStl(v.mesh)});
      visuals_by_link_[v.link].push_back({file, v.X_L_visual, v.rgba});
    }
  }

  // The MJCF body of group `g`, entered through link `entry` (its frame is the body frame),
  // at X_parent_entry in its parent body, by joint `via` (-1: the root).
  void emitBody(std::ostringstream& out, int g, int entry, const Pose& X_parent_entry, int via,
                int indent) {
    const Group& group = groups_[static_cast<std::size_t>(g)];
    const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
    const std::string name = model_.links()[static_cast<std::size_t>(entry)].name;
    const Pose X_entry_head = group.X_head_link.at(entry).inverse();
    std::vector<std::string> merged;
    for (const auto& [link, X] : group.X_head_link) {
      merged.push_back(model_.links()[static_cast<std::size_t>(link)].name);
    }
    robot_.bodies.emplace_back(name, merged);

    out << pad << "<body name=\"" << escape(name) << "\" " << poseAttributes(X_parent_entry)
        << ">\n";
    if (via < 0) {
      out << pad << "  <freejoint name=\"root\"/>\n";
    } else {
      emitJoint(out, via, entry, pad + "  ");
    }
    MassProperties mp = merge(model_, group, X_entry_head);
    if (g == trunk_group_ && o_.trunk_mass_scale != 1.0) {
      mp.mass_kg *= o_.trunk_mass_scale;
      mp.I_com_B_kgm2 *= o_.trunk_mass_scale;
    }
    if (mp.mass_kg > 0.0) {
      // The principal moments and axes, as MuJoCo stores them: given here from Eigen's
      // symmetric eigen-solver (accurate to rounding), not left to MuJoCo's own iteration over
      // a fullinertia, which stops at ~1e-8 relative for nearly equal moments (CAD inertias).
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.I_com_B_kgm2);
      Eigen::Matrix3d axes = eig.eigenvectors();
      if (axes.determinant() < 0.0) axes.col(2) *= -1.0;
      out << pad << "  <inertial pos=\"" << vec(mp.p_B_com_m) << "\" quat=\"" << quat(axes)
          << "\" mass=\"" << num(mp.mass_kg) << "\" diaginertia=\"" << vec(eig.eigenvalues())
          << "\"/>\n";
    }
    // Sole boxes and sites: S at the toe middle, −L_p ≤ x ≤ 0, |y| ≤ l_p/2, the box above z = 0.
    const ContactSettings& contact = p_.study().problem.contact;
    const double mu = o_.friction_scale * contact.friction_coefficient;
    for (int s = 0; s < 2; ++s) {
      const std::string sole = s == 0 ? "r_sole" : "l_sole";
      const int link = model_.linkIndex(sole);
      if (link < 0 || !group.X_head_link.count(link)) continue;
      const Pose X_B_S = X_entry_head * group.X_head_link.at(link);
      const Pose box{X_B_S.R_AB, X_B_S * Eigen::Vector3d(-contact.sole_length_m / 2, 0.0,
                                                         o_.sole_thickness_m / 2)};
      robot_.sole_geoms[s] = "sole_" + sole;
      robot_.sole_sites[s] = "site_" + sole;
      out << pad << "  <geom name=\"" << robot_.sole_geoms[s] << "\" type=\"box\" size=\""
          << num(contact.sole_length_m / 2) << " " << num(contact.sole_width_m / 2) << " "
          << num(o_.sole_thickness_m / 2) << "\" " << poseAttributes(box)
          << " contype=\"1\" conaffinity=\"0\" group=\"2\" condim=\"3\" friction=\"" << num(mu)
          << " 0.005 0.0001\" rgba=\"0.2 0.5 0.9 0.5\"/>\n";
      out << pad << "  <site name=\"" << robot_.sole_sites[s] << "\" " << poseAttributes(X_B_S)
          << " size=\"0.005\"/>\n";
    }
    for (const auto& [link, X_head_link] : group.X_head_link) {
      auto it = visuals_by_link_.find(link);
      if (it == visuals_by_link_.end()) continue;
      for (const Visual& v : it->second) {
        const Eigen::Vector4d& c = v.rgba;
        out << pad << "  <geom type=\"mesh\" mesh=\"" << escape(stem(v.file)) << "\" "
            << poseAttributes(X_entry_head * X_head_link * v.X_L_visual) << " rgba=\"" << num(c[0])
            << " " << num(c[1]) << " " << num(c[2]) << " " << num(c[3]) << "\"/>\n";
      }
    }
    // Neighbours by moving joints: children forward, the parent (re-rooted) backward.
    for (const auto& [link, X_head_link] : group.X_head_link) {
      const Pose X_entry_link = X_entry_head * X_head_link;
      for (int j : model_.links()[static_cast<std::size_t>(link)].child_joints) {
        const Joint& joint = model_.joints()[static_cast<std::size_t>(j)];
        if (joint.type == JointType::Fixed || j == via) continue;
        emitBody(out, group_of_.at(joint.child_link), joint.child_link,
                 X_entry_link * joint.X_parent_joint, j, indent + 1);
      }
      const int pj = model_.links()[static_cast<std::size_t>(link)].parent_joint;
      if (pj >= 0 && pj != via) {
        const Joint& joint = model_.joints()[static_cast<std::size_t>(pj)];
        if (joint.type != JointType::Fixed) {
          emitBody(out, group_of_.at(joint.parent_link), joint.parent_link,
                   X_entry_link * joint.X_parent_joint.inverse(), pj, indent + 1);
        }
      }
    }
    out << pad << "</body>\n";
  }

  // The hinge of URDF joint `j`, in the body entered through `entry`: forward (entry is the
  // URDF child) at the body origin about the URDF axis; reversed (entry is the URDF parent),
  // X_C_P(q) = Rot(a, −q) X_o⁻¹ = X_o⁻¹ · [rotation by −q about R_o a through p_o], so the
  // hinge sits at p_o about −R_o a and its coordinate is still the URDF position q.
  void emitJoint(std::ostringstream& out, int j, int entry, const std::string& pad) {
    const Joint& joint = model_.joints()[static_cast<std::size_t>(j)];
    const bool reversed = joint.parent_link == entry;
    Eigen::Vector3d pos = Eigen::Vector3d::Zero(), axis = joint.axis_J.normalized();
    if (reversed) {
      pos = joint.X_parent_joint.p_AB;
      axis = -(joint.X_parent_joint.R_AB * axis);
    }
    out << pad << "<joint name=\"" << escape(joint.name) << "\" type=\"hinge\" pos=\"" << vec(pos)
        << "\" axis=\"" << vec(axis) << "\"";
    auto it = chain_index_.find(joint.name);
    if (it != chain_index_.end() && !o_.joint_damping_Nms_per_rad.empty()) {
      out << " damping=\""
          << num(o_.joint_damping_Nms_per_rad.at(static_cast<std::size_t>(it->second))) << "\"";
    }
    if (it != chain_index_.end() && o_.armature_kgm2 > 0.0) {
      out << " armature=\"" << num(o_.armature_kgm2) << "\"";
    }
    if (it != chain_index_.end()) {
      const JointLimitSet& l = p_.limits();
      const double lo = l.lower_rad[it->second], hi = l.upper_rad[it->second];
      if (std::isfinite(lo) && std::isfinite(hi) && lo > -1e299 && hi < 1e299 && lo < hi) {
        out << " range=\"" << num(lo) << " " << num(hi) << "\"";
      }
    }
    out << "/>\n";
  }

  struct Visual {
    std::string file;
    Pose X_L_visual;
    Eigen::Vector4d rgba;
  };

  const PreparedStudy& p_;
  const Model& model_;
  MjcfOptions o_;
  MjcfRobot robot_;
  std::vector<Group> groups_;
  std::map<int, int> group_of_;
  int trunk_group_ = -1;
  std::map<std::string, int> chain_index_;
  std::map<int, std::vector<Visual>> visuals_by_link_;
};

}  // namespace

MjcfRobot buildMjcf(const PreparedStudy& prepared, const MjcfOptions& options) {
  return Writer(prepared, options).build();
}

MjcfRobot writeMjcf(const PreparedStudy& prepared, const std::string& dir,
                    const MjcfOptions& options) {
  MjcfOptions o = options;
  o.visual_meshes = true;
  MjcfRobot robot = buildMjcf(prepared, o);
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(robot.meshes.empty() ? fs::path(dir) : fs::path(dir) / "meshes", ec);
  if (ec) {
    throw std::invalid_argument("cannot create the folder '" + (fs::path(dir) / "meshes").string() +
                                "': " + ec.message());
  }
  // One group: every mesh and the model, or nothing.
  std::vector<std::pair<std::string, std::string>> files;
  for (const MjcfMesh& m : robot.meshes) {
    files.emplace_back((fs::path(dir) / "meshes" / m.file_name).string(), m.stl_bytes);
  }
  files.emplace_back((fs::path(dir) / "robot.xml").string(), robot.xml);
  writeFilesAtomically(files);
  return robot;
}

}  // namespace gs
