#include "run/study_defaults.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "run/model_summary.hpp"
#include "run/prepared_study.hpp"

namespace gs {
namespace {

/// x to a multiple of `step`, as the double nearest that decimal (0.235, not 0.23500000000000001).
double roundTo(double x, double step) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", std::round(x / step) * step);
  return std::strtod(buf, nullptr);
}

std::string fmt(const char* f, double a, double b, double c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

ScaledStudy scaledStudy(const BipedReport& report, double mesh_sole_length_m,
                        double mesh_sole_width_m) {
  const double L = report.leg_length_m;
  if (!(L > 0) || !std::isfinite(L)) {
    throw std::invalid_argument("the leg length (hip to ankle at the zero posture) is " +
                                std::to_string(L) + " m: nothing to scale the study by");
  }
  using R = ReferenceGait;
  ScaledStudy out;
  const double r = L / R::leg_length_m;
  out.scale = r;
  Study& s = out.study;
  GaitTiming& t = s.problem.timing;
  t.step_duration_s = roundTo(R::step_duration_s * std::sqrt(r), 0.01);
  out.rules.push_back(fmt("T_s %.2f s = %.2f s x sqrt(L / 0.24 m) (equal Froude number), to 0.01 s",
                          t.step_duration_s, R::step_duration_s, 0));
  GeometricLimits& g = s.problem.geometry;
  g.max_hip_ankle_distance_m = roundTo(R::max_hip_ankle_distance_m * r, 0.005);
  out.rules.push_back(fmt("max hip-ankle distance %.3f m = %.3f m x L / 0.24 m, to 5 mm",
                          g.max_hip_ankle_distance_m, R::max_hip_ankle_distance_m, 0));
  g.min_lateral_gap_m = roundTo(R::min_lateral_gap_m * r, 0.001);
  g.swing_clearance_m = roundTo(R::swing_clearance_m * r, 0.001);
  out.rules.push_back(
      fmt("lateral gap %.3f m and swing clearance %.3f m = %.3f m x L / 0.24 m, to 1 mm",
          g.min_lateral_gap_m, g.swing_clearance_m, R::min_lateral_gap_m));
  ContactSettings& c = s.problem.contact;
  const SoleInfo& sole = report.soles[0];
  if (sole.length_m > 0 && sole.width_m > 0) {
    c.sole_length_m = roundTo(sole.length_m, 0.001);
    c.sole_width_m = roundTo(sole.width_m, 0.001);
    out.rules.push_back(
        fmt("sole %.3f x %.3f m: the derived sole (", c.sole_length_m, c.sole_width_m, 0) +
        sole.source + "), to 1 mm");
  } else if (mesh_sole_length_m > 0 && mesh_sole_width_m > 0) {
    c.sole_length_m = roundTo(mesh_sole_length_m, 0.001);
    c.sole_width_m = roundTo(mesh_sole_width_m, 0.001);
    out.rules.push_back(fmt("sole %.3f x %.3f m: the stance foot's meshes around S, to 1 mm",
                            c.sole_length_m, c.sole_width_m, 0));
  } else {
    c.sole_length_m = roundTo(R::sole_length_m * r, 0.001);
    c.sole_width_m = roundTo(R::sole_width_m * r, 0.001);
    out.rules.push_back(
        fmt("sole %.3f x %.3f m: GUESSED, SPEJBL's 0.18 x 0.11 m x L / 0.24 m (the foot has no "
            "geometry to measure; set contact.sole_length_m and sole_width_m)",
            c.sole_length_m, c.sole_width_m, 0));
  }
  out.rules.push_back(
      "friction 0.7, 3 spline segments, 50 samples, the solver's defaults and its default start "
      "(already scaled by the leg length, hip width and hip height): as the paper's study");
  for (const LockedJoint& l : report.locked) {
    if (l.source.rfind("mimics", 0) == 0) continue;  // follows its leader
    if (l.type == JointType::Floating || l.type == JointType::Planar)
      continue;  // held at its origin: nothing to lock
    s.biped.locked_joints[l.name] = l.value;
  }
  return out;
}

}  // namespace gs

namespace gs {
namespace {

/// Printed to 4 decimals: what rounds to zero prints as 0.0000, never -0.0000.
double clean(double x) {
  return std::abs(x) < 5e-5 ? 0.0 : x;
}

}  // namespace

std::string describeBiped(const BipedReport& b, const SymmetryReport& sym) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4);
  o << "biped\n  trunk               " << b.trunk << "\n  free base           "
    << (b.free_base.empty() ? "none (the root link is the trunk side)" : b.free_base) << "\n";
  for (const auto& leg : b.legs) {
    o << "  " << std::left << std::setw(20) << (leg.side + " leg") << std::right;
    for (size_t i = 0; i < leg.joints.size(); ++i)
      o << (i ? ", " : "") << leg.joints[i] << " (" << leg.classes[i] << ")";
    o << "\n";
  }
  // Each joint's axis in the trunk frame at the zero posture (the trunk's x forward, y left,
  // z up: the "world" of a robot standing at its zero posture).
  for (const auto& leg : b.legs) {
    for (size_t i = 0; i < leg.joints.size() && i < leg.axes_trunk.size(); ++i) {
      const Eigen::Vector3d& a = leg.axes_trunk[i];
      o << "    " << std::left << std::setw(24) << leg.joints[i] << std::right << "axis ("
        << std::setw(7) << clean(a.x()) << "," << std::setw(7) << clean(a.y()) << ","
        << std::setw(7) << clean(a.z()) << ") in '" << b.trunk << "'  " << leg.classes[i] << "\n";
    }
  }
  for (const auto& so : b.soles) {
    o << "  sole on " << std::left << std::setw(12) << so.foot_link << std::right << "S at ("
      << clean(so.X_link_sole.p_AB.x()) << ", " << clean(so.X_link_sole.p_AB.y()) << ", "
      << clean(so.X_link_sole.p_AB.z()) << ") in '" << so.frame_link << "'";
    if (so.length_m > 0) o << ", " << so.length_m << " x " << so.width_m << " m";
    o << " (" << so.source << ")\n";
  }
  o << "  locked joints       " << b.locked.size() << "\n";
  for (const auto& l : b.locked) {
    o << "    " << std::left << std::setw(24) << l.name << std::right << std::setw(9) << l.value
      << "  " << l.source << "; " << l.merged_mass_kg << " kg merged into '" << l.hangs_from
      << "'\n";
  }
  o << "  symmetry            " << sym.summary() << "\n";
  for (const auto& w : b.warnings) o << "  warning: " << w << "\n";
  return o.str();
}

NewStudy newStudyForUrdf(const std::string& urdf_path,
                         const std::vector<std::string>& package_paths) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> packages;
  packages.reserve(package_paths.size());
  for (const std::string& d : package_paths)
    packages.push_back(fs::absolute(d, ec).lexically_normal().string());
  const std::string urdf = fs::absolute(urdf_path, ec).lexically_normal().string();
  // The analysis, as a solve does it.
  const Model urdf_model = Model::loadUrdfFile(urdf, packages);
  Biped biped = analyseBiped(urdf_model);
  const StanceChain chain = StanceChain::build(biped.model, "r_sole");
  NewStudy out;
  (void)symmetrise(biped.model, chain, &out.symmetry);  // throws for a robot beyond the tolerances
  std::vector<std::string> mesh_warnings;
  const auto meshes = loadModelMeshes(biped.model, &mesh_warnings);
  const ModelSummary summary = summarize(biped.model, chain, meshes);
  out.scaled = scaledStudy(biped.report, summary.sole_length_m.value_or(0.0),
                           summary.sole_width_m.value_or(0.0));
  Study& s = out.scaled.study;
  s.urdf_path = urdf;
  s.package_paths = packages;
  out.unsettled = s.unsettledLimits(biped.report.limit_issues);
  // It must prepare as it is (only the limits above may be left for the user).
  (void)PreparedStudy::prepare(s, fs::path(urdf).parent_path().string(),
                               PreparedStudy::Purpose::Edit);
  out.report = std::move(biped.report);
  out.report.warnings.insert(out.report.warnings.end(), mesh_warnings.begin(), mesh_warnings.end());
  out.robot_name = urdf_model.name();
  return out;
}

std::string NewStudy::defaultFileName() const {
  std::string name = std::filesystem::path(robot_name).filename().string();  // never a path
  if (name.empty() || name == "." || name == "..") name = "study";
  return name + ".json";
}

std::string NewStudy::describe() const {
  std::ostringstream o;
  o << describeBiped(report, symmetry) << "\n";
  o << std::fixed << std::setprecision(4)
    << "study defaults, scaled from the paper's SPEJBL study by the leg length L = "
    << report.leg_length_m << " m (" << std::setprecision(3) << scaled.scale << " x 0.24 m)\n";
  for (const std::string& r : scaled.rules) o << "  " << r << "\n";
  return o.str();
}

}  // namespace gs
