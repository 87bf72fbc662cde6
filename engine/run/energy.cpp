#include "run/energy.hpp"

#include <algorithm>
#include <stdexcept>

namespace gs {

GaitEnergy gaitEnergy(const std::vector<double>& t_s, const std::vector<Vector12d>& torque_Nm,
                      const std::vector<Vector12d>& qd_radps, const JointLimitSet& limits,
                      double distance_m, double weight_N) {
  const size_t K = t_s.size();
  if (torque_Nm.size() != K || qd_radps.size() != K)
    throw std::invalid_argument(
        "gaitEnergy: the samples' times, torques and rates differ in count");
  const bool electrical = limits.hasMotorConstants();
  std::vector<double> positive(K, 0.0), negative(K, 0.0), joule(K, 0.0);
  for (size_t k = 0; k < K; ++k) {
    for (int j = 0; j < kChainJoints; ++j) {
      const double power_W = torque_Nm[k][j] * qd_radps[k][j];
      positive[k] += std::max(power_W, 0.0);
      negative[k] += std::min(power_W, 0.0);
      if (electrical) {
        const double N = limits.gear_ratio[j] > 0 ? limits.gear_ratio[j] : 1.0;
        const double current_A = torque_Nm[k][j] / (N * limits.torque_constant_NmpA[j]);
        joule[k] += limits.winding_resistance_ohm[j] * current_A * current_A;
      }
    }
  }
  auto integral = [&](const std::vector<double>& f) {
    double sum = 0.0;
    for (size_t k = 0; k + 1 < K; ++k) sum += 0.5 * (f[k] + f[k + 1]) * (t_s[k + 1] - t_s[k]);
    return sum;
  };
  GaitEnergy e;
  e.positive_work_J = integral(positive);
  e.negative_work_J = integral(negative);
  const bool moves = distance_m > 0 && weight_N > 0;
  if (moves) {
    e.positive_work_per_m_J_per_m = e.positive_work_J / distance_m;
    e.mechanical_cost_of_transport = e.positive_work_J / (weight_N * distance_m);
  }
  if (electrical) {
    e.joule_loss_J = integral(joule);
    e.electrical_energy_J = e.positive_work_J + e.joule_loss_J;
    e.peak_electrical_power_W = 0.0;
    for (size_t k = 0; k < K; ++k)
      e.peak_electrical_power_W = std::max(e.peak_electrical_power_W, positive[k] + joule[k]);
    const double T_s = K > 1 ? t_s.back() - t_s.front() : 0.0;
    if (T_s > 0) e.mean_electrical_power_W = e.electrical_energy_J / T_s;
    if (moves) {
      e.electrical_energy_per_m_J_per_m = e.electrical_energy_J / distance_m;
      e.cost_of_transport = e.electrical_energy_J / (weight_N * distance_m);
    }
  }
  return e;
}

}  // namespace gs
