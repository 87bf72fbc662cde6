// gaitstudio-cli inspect: the model summary (text or JSON).

#include <iomanip>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "model/chain.hpp"
#include "model/mesh.hpp"
#include "model/model.hpp"
#include "model/summary.hpp"

namespace gs::cli {
namespace {

/// Adding 0.0 turns -0.0 (from reversed axes) into 0, which reads better.
double clean(double x) { return x + 0.0; }

nlohmann::json vec(const Eigen::Vector3d& v) { return {clean(v.x()), clean(v.y()), clean(v.z())}; }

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
    nlohmann::json jj{{"name", c.name},          {"axis_S", vec(c.axis_S)},
                      {"axis_urdf", vec(c.axis_urdf)}, {"reversed", c.reversed},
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

void printText(const gs::ModelSummary& s) {
  std::cout << std::fixed << std::setprecision(4);
  std::cout << "robot        " << s.robot_name << "\nurdf         " << s.urdf_path << "\n\n";
  std::cout << "links (mass, kg)\n";
  for (const auto& l : s.links) {
    std::cout << "  " << std::left << std::setw(20) << l.name << std::right;
    if (l.mass_kg > 0) std::cout << std::setw(8) << l.mass_kg << "\n";
    else std::cout << "   frame\n";
  }
  std::cout << "  " << std::left << std::setw(20) << "total" << std::right << std::setw(8)
            << s.total_mass_kg << "\n\n";
  std::cout << "chain from " << s.stance_sole << " (S) to " << s.swing_sole
            << "; axes in S at the zero posture\n";
  std::cout << "   #  joint               axis_S                      range (rad)        vel (rad/s)  effort (N m)\n";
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
  std::cout << "  stance leg length   " << s.stance_leg_length_m << "   (hip centre to ankle centre)\n";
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

}  // namespace

int inspect(const std::vector<std::string>& args) {
  std::string urdf = defaultUrdf();
  std::string stance = "r_sole";
  bool json = false;
  for (size_t i = 0; i < args.size(); ++i) {
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
      return args[++i];
    };
    if (args[i] == "--urdf") urdf = value();
    else if (args[i] == "--stance") stance = value();
    else if (args[i] == "--json") json = true;
    else throw UsageError("unknown option '" + args[i] + "' for inspect");
  }
  const gs::Model model = gs::Model::loadUrdfFile(urdf);
  const gs::StanceChain chain = gs::StanceChain::build(model, stance);
  const auto meshes = gs::loadModelMeshes(model);
  const gs::ModelSummary s = gs::summarize(model, chain, meshes);
  if (json) {
    // Names come from the file: replace invalid UTF-8 rather than fail on it.
    std::cout << toJson(s).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    printText(s);
  }
  std::cout.flush();
  if (!std::cout) throw std::runtime_error("cannot write the summary to standard output");
  return 0;
}

}  // namespace gs::cli
