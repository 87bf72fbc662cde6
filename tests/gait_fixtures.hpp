#pragma once
// A plausible (not optimal) half step for the gait tests: the rear sole 0.10 m behind, the
// pelvis between the feet, intermediate configurations on the straight line from q(0) to
// E q(0), and qd(T_s) the mean rate of that line.

#include "gait/gait_trajectory.hpp"

namespace gs::test {

inline Eigen::VectorXd plausibleParameters(const StanceChain& chain, ChainData& d, const GaitParametrization& g) {
  DoubleSupportPose p;
  p.swing_sole_x_m = -0.10;
  p.swing_sole_y_m = 0.13;
  p.pelvis_x_m = -0.14;
  p.pelvis_y_m = 0.065;
  p.pelvis_z_m = 0.25;
  const Vector12d q0 = solveDoubleSupport(chain, d, p).q;
  const Vector12d qT = g.legExchange().apply(q0);
  const int n = g.timing().segments;
  Eigen::VectorXd P(g.parameterCount());
  for (int m = 0; m < n - 1; ++m) P.segment<12>(12 * m) = q0 + (m + 1.0) / n * (qT - q0);
  P.segment<12>(12 * (n - 1)) = (qT - q0) / g.timing().step_duration_s;
  P.tail<7>() << p.swing_sole_x_m, p.swing_sole_y_m, p.swing_sole_yaw_rad, p.pelvis_x_m, p.pelvis_y_m,
      p.pelvis_z_m, p.pelvis_pitch_rad;
  return P;
}

}  // namespace gs::test
