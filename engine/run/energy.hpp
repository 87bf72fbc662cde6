#pragma once
// The energy a gait costs (issue #16, "Servos and energy"; the formulas, with units, in
// docs/design-studies.md): the joints' mechanical work over the half step and, with every
// joint's motor constants (study joints.<joint>.gear_ratio, .torque_constant_NmpA,
// .winding_resistance_ohm), the electrical energy: the positive mechanical power (negative
// power is not recovered) plus the windings' Joule losses R i², i = Γ / (N k_t). Per metre
// walked, as a cost of transport E / (m g d), and as peak and mean electrical power.

#include <limits>
#include <vector>

#include "core/types.hpp"
#include "gait/gait_start.hpp"

namespace gs {

struct GaitEnergy {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double positive_work_J = 0.0;  ///< ∫ Σ_j max(Γ_j q̇_j, 0) dt over the half step
  double negative_work_J = 0.0;  ///< ∫ Σ_j min(Γ_j q̇_j, 0) dt (≤ 0: absorbed by the joints)
  double positive_work_per_m_J_per_m = kNaN;   ///< positive_work_J / d
  double mechanical_cost_of_transport = kNaN;  ///< positive_work_J / (m g d), no unit
  /// With every joint's motor constants (NaN otherwise):
  double joule_loss_J = kNaN;                     ///< ∫ Σ_j R_j (Γ_j / (N_j k_t,j))² dt
  double electrical_energy_J = kNaN;              ///< positive_work_J + joule_loss_J
  double electrical_energy_per_m_J_per_m = kNaN;  ///< electrical_energy_J / d
  double cost_of_transport = kNaN;                ///< electrical_energy_J / (m g d), no unit
  double peak_electrical_power_W = kNaN;  ///< max over the samples of Σ_j (max(Γ q̇, 0) + R i²)
  double mean_electrical_power_W = kNaN;  ///< electrical_energy_J / T_s
};

/// The energy of one half step sampled at `t_s` (increasing; the integrals by the trapezoid
/// rule over the samples' integrands), walking `distance_m` (the half-step length d; the
/// per-metre figures are NaN when d ≤ 0), for a robot of weight `weight_N` (m g).
GaitEnergy gaitEnergy(const std::vector<double>& t_s, const std::vector<Vector12d>& torque_Nm,
                      const std::vector<Vector12d>& qd_radps, const JointLimitSet& limits,
                      double distance_m, double weight_N);

}  // namespace gs
