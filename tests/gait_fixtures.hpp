#pragma once
// A plausible (not optimal) half step for the gait tests: the rear sole 0.10 m behind, the
// pelvis between the feet, intermediate configurations on the straight line from q(0) to
// E q(0), and qd(T_s) the mean rate of that line.

#include "gait/gait_trajectory.hpp"

namespace gs::test {

inline Eigen::VectorXd plausibleParameters(const StanceChain& /*chain*/, ChainData& d,
                                           const GaitParametrization& g) {
  DoubleSupportPose p;
  p.swing_sole_x_m = -0.10;
  p.swing_sole_y_m = 0.13;
  p.pelvis_x_m = -0.14;
  p.pelvis_y_m = 0.065;
  p.pelvis_z_m = 0.25;
  return g.straightLineParameters(d, p);
}

}  // namespace gs::test
