#include "run/study_defaults.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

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

ScaledStudy scaledStudy(const BipedReport& report, double mesh_sole_length_m, double mesh_sole_width_m) {
  const double L = report.leg_length_m;
  if (!(L > 0) || !std::isfinite(L)) {
    throw std::invalid_argument("the leg length (hip to ankle at the zero posture) is " + std::to_string(L) +
                                " m: nothing to scale the study by");
  }
  using R = ReferenceGait;
  ScaledStudy out;
  const double r = L / R::leg_length_m;
  out.scale = r;
  Study& s = out.study;
  GaitTiming& t = s.problem.timing;
  t.step_duration_s = roundTo(R::step_duration_s * std::sqrt(r), 0.01);
  out.rules.push_back(fmt("T_s %.2f s = %.2f s x sqrt(L / 0.24 m) (equal Froude number), to 0.01 s", t.step_duration_s,
                          R::step_duration_s, 0));
  GeometricLimits& g = s.problem.geometry;
  g.max_hip_ankle_distance_m = roundTo(R::max_hip_ankle_distance_m * r, 0.005);
  out.rules.push_back(fmt("max hip-ankle distance %.3f m = %.3f m x L / 0.24 m, to 5 mm", g.max_hip_ankle_distance_m,
                          R::max_hip_ankle_distance_m, 0));
  g.min_lateral_gap_m = roundTo(R::min_lateral_gap_m * r, 0.001);
  g.swing_clearance_m = roundTo(R::swing_clearance_m * r, 0.001);
  out.rules.push_back(fmt("lateral gap %.3f m and swing clearance %.3f m = %.3f m x L / 0.24 m, to 1 mm",
                          g.min_lateral_gap_m, g.swing_clearance_m, R::min_lateral_gap_m));
  ContactSettings& c = s.problem.contact;
  const SoleInfo& sole = report.soles[0];
  if (sole.length_m > 0 && sole.width_m > 0) {
    c.sole_length_m = roundTo(sole.length_m, 0.001);
    c.sole_width_m = roundTo(sole.width_m, 0.001);
    out.rules.push_back(fmt("sole %.3f x %.3f m: the derived sole (", c.sole_length_m, c.sole_width_m, 0) + sole.source +
                        "), to 1 mm");
  } else if (mesh_sole_length_m > 0 && mesh_sole_width_m > 0) {
    c.sole_length_m = roundTo(mesh_sole_length_m, 0.001);
    c.sole_width_m = roundTo(mesh_sole_width_m, 0.001);
    out.rules.push_back(fmt("sole %.3f x %.3f m: the stance foot's meshes around S, to 1 mm", c.sole_length_m,
                            c.sole_width_m, 0));
  } else {
    c.sole_length_m = roundTo(R::sole_length_m * r, 0.001);
    c.sole_width_m = roundTo(R::sole_width_m * r, 0.001);
    out.rules.push_back(fmt("sole %.3f x %.3f m: GUESSED, SPEJBL's 0.18 x 0.11 m x L / 0.24 m (the foot has no "
                            "geometry to measure; set contact.sole_length_m and sole_width_m)",
                            c.sole_length_m, c.sole_width_m, 0));
  }
  out.rules.push_back("friction 0.7, 3 spline segments, 50 samples, the solver's defaults and its default start "
                      "(already scaled by the leg length, hip width and hip height): as the paper's study");
  for (const LockedJoint& l : report.locked) {
    if (l.source.rfind("mimics", 0) == 0) continue;                              // follows its leader
    if (l.type == JointType::Floating || l.type == JointType::Planar) continue;  // held at its origin: nothing to lock
    s.biped.locked_joints[l.name] = l.value;
  }
  return out;
}

}  // namespace gs
