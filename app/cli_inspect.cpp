// gaitstudio-cli inspect: the model summary (text or JSON).

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "io/study.hpp"
#include "model/biped.hpp"
#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "model/symmetry.hpp"
#include "run/model_summary.hpp"
#include "run/study_defaults.hpp"

namespace gs::cli {
namespace {

/// Adding 0.0 turns -0.0 (from reversed axes) into 0, which reads better.
double clean(double x) {
  return x + 0.0;
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {clean(v.x()), clean(v.y()), clean(v.z())};
}

nlohmann::json toJson(const gs::ModelSummary& s) {
  nlohmann::json j;
  j["format"] = "gaitstudio.model-summary";
  j["version"] = 1;
  j["robot"] = s.robot_name;
  j["urdf"] = s.urdf_path;
  j["total_mass_kg"] = s.total_mass_kg;
  j["gravity_mps2"] = s.gravity_mps2;
  j["stance_sole"] = s.stance_sole;
  j["swing_sole"] = s.swing_sole;
  for (const auto& l : s.links) j["links"].push_back({{"name", l.name}, {"mass_kg", l.mass_kg}});
  j["chain_bodies"] = s.bodies;
  for (const auto& c : s.chain) {
    nlohmann::json jj{{"name", c.name},
                      {"axis_S", vec(c.axis_S)},
                      {"axis_urdf", vec(c.axis_urdf)},
                      {"reversed", c.reversed},
                      {"velocity_limit_radps", c.limits.velocity_radps},
                      {"effort_limit_Nm", c.limits.effort_Nm}};
    if (c.limits.upper_rad < 1e299) {
      jj["lower_rad"] = c.limits.lower_rad;
      jj["upper_rad"] = c.limits.upper_rad;
    }
    j["chain"].push_back(jj);
  }
  j["stance_leg_length_m"] = s.stance_leg_length_m;
  j["swing_leg_length_m"] = s.swing_leg_length_m;
  j["hip_height_m"] = s.hip_height_m;
  j["hip_width_m"] = s.hip_width_m;
  j["p_S_swingsole_m"] = vec(s.p_S_swingsole_m);
  if (s.sole_length_m) {
    j["sole"] = {{"length_m", *s.sole_length_m},
                 {"width_m", *s.sole_width_m},
                 {"p_S_min_m", {s.p_S_sole_min_m->x(), s.p_S_sole_min_m->y()}},
                 {"p_S_max_m", {s.p_S_sole_max_m->x(), s.p_S_sole_max_m->y()}}};
  } else {
    j["sole"] = nullptr;
  }
  j["meshes"] = {{"count", s.mesh_count}, {"triangles", s.triangle_count}};
  return j;
}

nlohmann::json toJson(const gs::BipedReport& b, const gs::SymmetryReport& sym) {
  nlohmann::json j;
  j["trunk"] = b.trunk;
  j["free_base"] = b.free_base.empty() ? nlohmann::json(nullptr) : nlohmann::json(b.free_base);
  j["total_mass_kg"] = b.total_mass_kg;
  j["payload_mass_kg"] = b.payload_mass_kg;
  j["leg_length_m"] = b.leg_length_m;
  for (const auto& leg : b.legs) {
    nlohmann::json jl{{"side", leg.side}};
    for (size_t i = 0; i < leg.joints.size(); ++i) {
      jl["joints"].push_back({{"name", leg.joints[i]},
                              {"class", leg.classes[i]},
                              {"axis_trunk", vec(leg.axes_trunk[i])}});
    }
    j["legs"].push_back(jl);
  }
  for (int s = 0; s < 2; ++s) {
    const auto& so = b.soles[s];
    const Eigen::Vector3d rpy = so.X_link_sole.R_AB.eulerAngles(2, 1, 0).reverse();
    j["feet"][s == 0 ? "right" : "left"] = {
        {"foot_link", so.foot_link}, {"link", so.frame_link},   {"xyz", vec(so.X_link_sole.p_AB)},
        {"rpy", vec(rpy)},           {"length_m", so.length_m}, {"width_m", so.width_m},
        {"tilt_rad", so.tilt_rad},   {"source", so.source}};
  }
  j["locked_joints"] = nlohmann::json::array();
  for (const auto& l : b.locked) {
    j["locked_joints"].push_back({{"name", l.name},
                                  {"type", gs::toString(l.type)},
                                  {"value", l.value},
                                  {"source", l.source},
                                  {"merged_into", l.hangs_from},
                                  {"merged_mass_kg", l.merged_mass_kg}});
  }
  j["symmetry"] = {{"symmetrised", sym.symmetrised},
                   {"largest_mass_relative", sym.largest_mass_relative},
                   {"largest_geometry_m", sym.largest_geometry_m},
                   {"summary", sym.summary()}};
  j["warnings"] = b.warnings;
  return j;
}

}  // namespace

void printBiped(const gs::BipedReport& b, const gs::SymmetryReport& sym) {
  std::cout << gs::describeBiped(b, sym) << "\n";
}

namespace {

void printText(const gs::ModelSummary& s) {
  std::cout << std::fixed << std::setprecision(4);
  std::cout << "robot        " << s.robot_name << "\nurdf         " << s.urdf_path << "\n\n";
  std::cout << "links (mass, kg)\n";
  for (const auto& l : s.links) {
    std::cout << "  " << std::left << std::setw(20) << l.name << std::right;
    if (l.mass_kg > 0)
      std::cout << std::setw(8) << l.mass_kg << "\n";
    else
      std::cout << "   frame\n";
  }
  std::cout << "  " << std::left << std::setw(20) << "total" << std::right << std::setw(8)
            << s.total_mass_kg << "\n\n";
  std::cout << "chain from " << s.stance_sole << " (S) to " << s.swing_sole
            << "; axes in S at the zero posture\n";
  std::cout << "   #  joint               axis_S                      range (rad)        vel "
               "(rad/s)  effort (N m)\n";
  for (size_t i = 0; i < s.chain.size(); ++i) {
    const auto& c = s.chain[i];
    std::cout << "  " << std::setw(2) << i + 1 << "  " << std::left << std::setw(18) << c.name
              << std::right << "  (" << std::setw(7) << clean(c.axis_S.x()) << "," << std::setw(7)
              << clean(c.axis_S.y()) << "," << std::setw(7) << clean(c.axis_S.z()) << ")  ";
    if (c.limits.upper_rad < 1e299) {
      std::cout << "[" << std::setw(7) << c.limits.lower_rad << "," << std::setw(7)
                << c.limits.upper_rad << "]";
    } else {
      std::cout << "      (none)     ";
    }
    std::cout << "  " << std::setw(9) << c.limits.velocity_radps << "  " << std::setw(10)
              << c.limits.effort_Nm << (c.reversed ? "   (stance leg, traversed reversed)" : "")
              << "\n";
  }
  std::cout << "\ngeometry at the zero posture (m)\n";
  std::cout << "  stance leg length   " << s.stance_leg_length_m
            << "   (hip centre to ankle centre)\n";
  std::cout << "  swing leg length    " << s.swing_leg_length_m << "\n";
  std::cout << "  hip height          " << s.hip_height_m << "   (above the stance sole)\n";
  std::cout << "  hip width           " << s.hip_width_m << "   (between the hip centres)\n";
  std::cout << "  swing sole in S     (" << clean(s.p_S_swingsole_m.x()) << ", "
            << clean(s.p_S_swingsole_m.y()) << ", " << clean(s.p_S_swingsole_m.z()) << ")\n";
  if (s.sole_length_m) {
    std::cout << "  sole                " << *s.sole_length_m << " x " << *s.sole_width_m
              << "   (length x width, from the stance foot's meshes)\n";
  } else {
    std::cout << "  sole                unknown (the stance foot has no mesh)\n";
  }
  std::cout << "  meshes              " << s.mesh_count << " (" << s.triangle_count
            << " triangles)\n";
}

struct InspectOptions {
  std::string urdf, study, stance;  // empty: not given
  std::vector<std::string> package_paths;
  bool json = false;
};

int inspect(const InspectOptions& o) {
  const std::optional<std::string> urdf_arg =
      o.urdf.empty() ? std::nullopt : std::optional<std::string>(o.urdf);
  const std::optional<std::string> study_path =
      o.study.empty() ? std::nullopt : std::optional<std::string>(o.study);
  const std::optional<std::string> stance_arg =
      o.stance.empty() ? std::nullopt : std::optional<std::string>(o.stance);
  std::vector<std::string> package_paths = o.package_paths;
  const bool json = o.json;
  // With a study, the model is found as its solve finds it: the study's URDF, package
  // paths, locked joints and soles; and the limits a solve still waits for are listed.
  std::string urdf = urdf_arg.value_or(defaultUrdf());
  std::string stance = stance_arg.value_or("r_sole");
  gs::BipedSettings settings;
  std::optional<gs::Study> study;
  if (study_path) {
    study = gs::loadStudyFile(*study_path);
    const std::string dir = std::filesystem::path(*study_path).parent_path().string();
    urdf = study->resolvedUrdf(dir.empty() ? "." : dir);
    std::vector<std::string> paths = study->resolvedPackagePaths(dir.empty() ? "." : dir);
    paths.insert(paths.end(), package_paths.begin(), package_paths.end());
    package_paths = std::move(paths);
    settings = study->biped;
    if (!stance_arg) stance = study->stance_sole;
  }
  auto analyse = [&] {
    return gs::analyseBiped(gs::Model::loadUrdfFile(urdf, package_paths), settings);
  };
  std::optional<gs::Biped> analysed;
  if (study_path) {
    try {
      analysed = analyse();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(*study_path + ": " + e.what());
    }
  } else {
    analysed = analyse();
  }
  const gs::Biped& biped = *analysed;
  const gs::Model& model = biped.model;
  const gs::StanceChain chain = gs::StanceChain::build(model, stance);
  gs::SymmetryReport sym;
  std::string symmetry_error;
  try {
    (void)gs::symmetrise(model, chain, &sym);
  } catch (const std::invalid_argument& e) {
    symmetry_error = e.what();  // shown, not fatal: inspect describes any robot
  }
  std::vector<std::string> mesh_warnings;
  const auto meshes = gs::loadModelMeshes(model, &mesh_warnings);
  gs::BipedReport report = biped.report;
  report.warnings.insert(report.warnings.end(), mesh_warnings.begin(), mesh_warnings.end());
  if (!symmetry_error.empty()) report.warnings.push_back(symmetry_error);
  if (study) {
    const std::vector<std::string> mesh_and_symmetry(
        report.warnings.begin() + static_cast<long>(biped.report.warnings.size()),
        report.warnings.end());
    report.warnings =
        study->unsettledWarnings(biped.report);  // a limit the study sets is no longer warned about
    report.warnings.insert(report.warnings.end(), mesh_and_symmetry.begin(),
                           mesh_and_symmetry.end());
    const std::vector<gs::LimitIssue> unsettled = study->unsettledLimits(report.limit_issues);
    if (!unsettled.empty())
      report.warnings.push_back("a solve of this study is refused: " +
                                gs::unsettledLimitsMessage(unsettled));
  }
  const gs::ModelSummary s = gs::summarize(model, chain, meshes);
  if (json) {
    nlohmann::json j = toJson(s);
    j["biped"] = toJson(report, sym);
    // Names come from the file: replace invalid UTF-8 rather than fail on it.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    printBiped(report, sym);
    printText(s);
  }
  std::cout.flush();
  if (!std::cout) throw std::runtime_error("cannot write the summary to standard output");
  return 0;
}

}  // namespace

Command addInspect(CLI::App& cli) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* c = cli.add_subcommand("inspect", "Show the robot as a solve sees it (URDF or study)");
  c->footer(
      "Trunk, free base, legs with each joint's class and axis, soles, locked joints, symmetry,\n"
      "mass and lengths; with --study, the robot as that study's solve finds it, and the leg\n"
      "limits a solve still waits for.\n");
  CLI::Option* urdf =
      c->add_option("--urdf", o->urdf, "A URDF (default: the bundled SPEJBL)")->type_name("PATH");
  c->add_option("--study", o->study, "A study: its URDF, package paths, locked joints and soles")
      ->type_name("FILE")
      ->excludes(urdf);
  addPackagePathOption(*c, o->package_paths);
  c->add_option("--stance", o->stance, "The stance sole (default: the study's, else r_sole)")
      ->check(CLI::IsMember({"r_sole", "l_sole"}));
  c->add_flag("--json", o->json, "The summary as JSON (format gaitstudio.model-summary)");
  refuseEmpty(*c);
  return {c, [o] { return inspect(*o); }};
}

}  // namespace gs::cli
