#pragma once
// Mirror symmetry for the half-step gait (docs/own-robot.md, "Symmetry"): the leg exchange E
// maps one half step onto the next only if the robot is its own mirror image about the
// trunk's y = 0 plane (the root frame of the reduced model). Real CAD exports are symmetric
// only nearly; the gait uses the mirror average of each body pair, and refuses a robot
// asymmetric beyond the tolerances below with the largest differences named.

#include <string>
#include <vector>

#include "model/chain.hpp"
#include "model/model.hpp"

namespace gs {

/// Joint origins, axes and sole frames must mirror to this (m; for unit axes, the same number).
inline constexpr double kMirrorGeometryTolerance_m = 1e-6;
/// Masses, centres of mass and inertias must mirror to this, relative to the body's largest
/// value of that quantity (the larger mass; for the COM the larger of its distance from the
/// body frame's origin and the body's radius of gyration, at least 1 cm; the largest inertia
/// entry). 0.5 %: CAD exports of real robots
/// mirror to a few tenths of a percent.
inline constexpr double kMirrorMassTolerance = 5e-3;

struct Asymmetry {
  std::string where;      ///< e.g. "bodies 'r_foot' / 'l_foot'"
  std::string quantity;   ///< "mass", "centre of mass", "inertia", "joint origin", "axis", "sole"
  std::string a, b;       ///< both values, as text with units
  double relative = 0.0;  ///< the difference over its scale (geometry: in metres)
};

struct SymmetryReport {
  bool symmetrised = false;          ///< the chain's bodies were replaced by the mirror average
  double largest_mass_relative = 0;  ///< largest relative mass-property difference found
  double largest_geometry_m = 0;     ///< largest geometric difference found (m)
  std::vector<Asymmetry> largest;    ///< the largest differences, largest first (at most 5)
  /// One line: "mirror-averaged; largest asymmetry 0.33 % (inertia of bodies 'r_shin' / 'l_shin')".
  std::string summary() const;
};

/// Checks `chain` against its mirror image and returns it with every body pair (k, 12 − k)
/// and the trunk (6, its own mirror) replaced by their mirror average, so that the leg
/// exchange holds exactly. Throws std::invalid_argument beyond the tolerances, listing the
/// largest differences (both values) and saying that asymmetric robots need a full-cycle
/// gait, which GaitStudio does not do yet; `report` is filled in then too.
StanceChain symmetrise(const Model& model, const StanceChain& chain,
                       SymmetryReport* report = nullptr);

/// How chain joint i and its mirror 11 − i turn, read from their axes as symmetrise reads
/// them: σ_i = +1 where the mirror image of joint i's axis is joint 11 − i's (pitch, knee),
/// −1 where it is its negation (roll, yaw); q_{11−i} = σ_i q_i is the mirrored posture, and
/// a range [lo, hi] mirrors to [lo, hi] or [−hi, −lo]. (LegExchange's σ, without its checks.)
Vector12d mirrorSigns(const Model& model, const StanceChain& chain);

}  // namespace gs
