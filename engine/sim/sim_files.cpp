// sim.json, sim.csv and the CLI's summary of a simulation (docs/simulation.md).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "run/result.hpp"
#include "sim/simulation.hpp"

namespace gs {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

nlohmann::json finiteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

std::string fmt(const char* format, double x) {
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

}  // namespace

std::string simulationJson(const PreparedStudy& prepared, const SimulationResult& sim) {
  const SimulationOptions& o = sim.options;
  const SimulationReport& r = sim.report;
  nlohmann::json j;
  j["format"] = "gaitstudio.simulation";
  j["version"] = 1;
  j["simulator"] = "MuJoCo " + fmt("%.3g", mj_version() / 100.0);
  j["solve"] = {{"status", sim.solve_status}, {"cost_J", sim.cost_J}};
  j["model"] = {{"urdf", prepared.urdfPath()},
                {"stance_sole", prepared.chain().stanceSole()},
                {"mass_kg", prepared.chain().totalMass_kg()}};
  j["options"] = {{"steps", o.steps},
                  {"timestep_s", o.timestep_s},
                  {"friction_scale", o.friction_scale},
                  {"friction_coefficient",
                   o.friction_scale * prepared.study().problem.contact.friction_coefficient},
                  {"trunk_mass_scale", o.trunk_mass_scale},
                  {"actuator_delay_s", o.actuator_delay_s},
                  {"armature_kgm2", o.armature_kgm2},
                  {"fall_height_fraction", o.fall_height_fraction},
                  {"fall_tilt_rad", o.fall_tilt_rad}};
  j["gains"] = {{"kp_Nm_per_rad", sim.gains.kp_Nm_per_rad},
                {"kd_Nms_per_rad", sim.gains.kd_Nms_per_rad},
                {"how", sim.gains.how}};
  nlohmann::json rep = {
      {"completed", r.completed},
      {"walked_all", r.walked_all},
      {"verdict", r.verdict},
      {"steps_requested", r.steps_requested},
      {"steps_walked", r.steps_walked},
      {"simulated_time_s", r.simulated_time_s},
      {"fall_time_s", r.fall_time_s ? nlohmann::json(*r.fall_time_s) : nlohmann::json()},
      {"fall_reason", r.fall_reason},
      {"planned_distance_m", r.planned_distance_m},
      {"reached_distance_m", r.reached_distance_m},
      {"planned_direction_rad", r.planned_direction_rad},
      {"reached_direction_rad", r.reached_direction_rad},
      {"planned_heading_rad", r.planned_heading_rad},
      {"reached_heading_rad", r.reached_heading_rad},
      {"lateral_deviation_m", r.lateral_deviation_m},
      {"max_slip_m", r.max_slip_m},
      {"slip_per_step_m", r.slip_per_step_m},
      {"cop_rms_difference_m", r.cop_rms_difference_m},
      {"cop_peak_difference_m", r.cop_peak_difference_m},
      {"force_rms_difference_N", r.force_rms_difference_N},
      {"force_peak_difference_N", r.force_peak_difference_N},
      {"stance_unloaded_fraction", r.stance_unloaded_fraction},
      {"clipped_fraction", r.clipped_fraction},
      {"any_joint_clipped_fraction", r.any_joint_clipped_fraction},
      {"wall_time_s", r.wall_time_s}};
  nlohmann::json joints = nlohmann::json::array();
  for (const JointTracking& t : r.joints) {
    joints.push_back({{"joint", t.joint},
                      {"kp_Nm_per_rad", t.kp_Nm_per_rad},
                      {"kd_Nms_per_rad", t.kd_Nms_per_rad},
                      {"rms_error_rad", t.rms_error_rad},
                      {"peak_error_rad", t.peak_error_rad},
                      {"rms_torque_difference_Nm", t.rms_torque_difference_Nm},
                      {"peak_applied_torque_Nm", t.peak_applied_torque_Nm},
                      {"peak_planned_torque_Nm", t.peak_planned_torque_Nm},
                      {"effort_limit_Nm", finiteOrNull(t.effort_limit_Nm)},
                      {"clipped_fraction", t.clipped_fraction}});
  }
  rep["joints"] = joints;
  j["report"] = rep;
  return j.dump(2) + "\n";
}

std::string simulationCsv(const SimulationResult& sim) {
  const SimulationTrace& tr = sim.trace;
  std::ostringstream s;
  s << "t_s,step,stance";
  for (const std::string& j : tr.joints) s << ",q_ref_" << j << "_rad,q_" << j << "_rad";
  for (const std::string& j : tr.joints) {
    s << ",torque_planned_" << j << "_Nm,torque_applied_" << j << "_Nm";
  }
  s << ",trunk_x_m,trunk_y_m,trunk_z_m,trunk_qw,trunk_qx,trunk_qy,trunk_qz"
    << ",trunk_planned_x_m,trunk_planned_y_m,trunk_planned_z_m"
    << ",stance_force_x_N,stance_force_y_N,stance_force_z_N"
    << ",planned_force_x_N,planned_force_y_N,planned_force_z_N"
    << ",cop_x_m,cop_y_m,planned_cop_x_m,planned_cop_y_m,swing_force_z_N\n";
  for (std::size_t k = 0; k < tr.t_s.size(); ++k) {
    s << csvNumber(tr.t_s[k], 9) << ',' << tr.step[k] << ','
      << (tr.stance[k] ? sim.second_stance_sole : sim.first_stance_sole);
    for (int i = 0; i < kChainJoints; ++i) {
      s << ',' << csvNumber(tr.q_ref_rad[k][i], 9) << ',' << csvNumber(tr.q_rad[k][i], 9);
    }
    for (int i = 0; i < kChainJoints; ++i) {
      s << ',' << csvNumber(tr.torque_planned_Nm[k][i], 9) << ','
        << csvNumber(tr.torque_applied_Nm[k][i], 9);
    }
    const Pose& X = tr.X_W_trunk[k];
    const Eigen::Quaterniond q(X.R_AB);
    s << ',' << csvNumber(X.p_AB.x(), 9) << ',' << csvNumber(X.p_AB.y(), 9) << ','
      << csvNumber(X.p_AB.z(), 9) << ',' << csvNumber(q.w(), 9) << ',' << csvNumber(q.x(), 9) << ','
      << csvNumber(q.y(), 9) << ',' << csvNumber(q.z(), 9);
    const Pose& P = tr.X_W_trunk_planned[k];
    s << ',' << csvNumber(P.p_AB.x(), 9) << ',' << csvNumber(P.p_AB.y(), 9) << ','
      << csvNumber(P.p_AB.z(), 9);
    for (const Eigen::Vector3d* f : {&tr.force_sole_N[k], &tr.force_planned_N[k]}) {
      s << ',' << csvNumber(f->x(), 9) << ',' << csvNumber(f->y(), 9) << ','
        << csvNumber(f->z(), 9);
    }
    s << ',' << csvNumber(tr.cop_sole_m[k].x(), 9) << ',' << csvNumber(tr.cop_sole_m[k].y(), 9)
      << ',' << csvNumber(tr.cop_planned_m[k].x(), 9) << ','
      << csvNumber(tr.cop_planned_m[k].y(), 9) << ',' << csvNumber(tr.swing_contact_force_N[k], 9)
      << '\n';
  }
  return s.str();
}

std::string simulationSummary(const SimulationResult& sim) {
  const SimulationReport& r = sim.report;
  const SimulationOptions& o = sim.options;
  std::ostringstream s;
  s << "MuJoCo: " << r.verdict << "\n";
  s << "  simulated " << fmt("%.3f", r.simulated_time_s) << " s in " << fmt("%.2f", r.wall_time_s)
    << " s; timestep " << fmt("%g", o.timestep_s * 1e3) << " ms";
  if (o.friction_scale != 1.0) s << ", friction x" << fmt("%g", o.friction_scale);
  if (o.trunk_mass_scale != 1.0) s << ", trunk mass x" << fmt("%g", o.trunk_mass_scale);
  if (o.armature_kgm2 > 0.0) s << ", armature " << fmt("%g", o.armature_kgm2) << " kg m^2";
  if (o.actuator_delay_s > 0.0)
    s << ", actuator delay " << fmt("%g", o.actuator_delay_s * 1e3) << " ms";
  s << "\n  gains: " << sim.gains.how << "\n";
  s << "  trunk: " << fmt("%.3f", r.reached_distance_m) << " m forward of the planned "
    << fmt("%.3f", r.planned_distance_m) << " m, " << fmt("%+.3f", r.lateral_deviation_m)
    << " m sideways; direction of travel " << fmt("%+.1f", r.reached_direction_rad * kRadToDeg)
    << "° (planned " << fmt("%+.1f", r.planned_direction_rad * kRadToDeg) << "°), yaw at the end "
    << fmt("%+.1f", r.reached_heading_rad * kRadToDeg) << "° (planned "
    << fmt("%+.1f", r.planned_heading_rad * kRadToDeg) << "°)\n";
  s << "  stance foot slip: at most " << fmt("%.1f", r.max_slip_m * 1e3) << " mm in a half step\n";
  s << "  stance CoP vs plan: RMS " << fmt("%.1f", r.cop_rms_difference_m * 1e3) << " mm, peak "
    << fmt("%.1f", r.cop_peak_difference_m * 1e3) << " mm; ground force vs plan: RMS "
    << fmt("%.2f", r.force_rms_difference_N) << " N, peak "
    << fmt("%.2f", r.force_peak_difference_N) << " N; stance foot unloaded "
    << fmt("%.1f", 100 * r.stance_unloaded_fraction) << " % of the time\n";
  s << "  joint             RMS err  peak err   RMS dtau   peak tau (plan)   clipped\n";
  for (const JointTracking& j : r.joints) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "  %-16s %6.2f°  %7.2f°  %6.3f N m  %6.3f (%6.3f) N m  %5.1f %%\n",
                  j.joint.c_str(), j.rms_error_rad * kRadToDeg, j.peak_error_rad * kRadToDeg,
                  j.rms_torque_difference_Nm, j.peak_applied_torque_Nm, j.peak_planned_torque_Nm,
                  100 * j.clipped_fraction);
    s << line;
  }
  return s.str();
}

void writeSimulationFiles(const PreparedStudy& prepared, const SimulationResult& sim,
                          const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument("cannot create the folder '" + dir + "': " + ec.message());
  writeFilesAtomically({{(fs::path(dir) / "sim.json").string(), simulationJson(prepared, sim)},
                        {(fs::path(dir) / "sim.csv").string(), simulationCsv(sim)}});
}

}  // namespace gs
