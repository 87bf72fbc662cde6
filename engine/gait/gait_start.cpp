#include "gait/gait_start.hpp"

namespace gs {

JointLimitSet JointLimitSet::fromChain(const StanceChain& chain) {
  JointLimitSet s;
  for (int i = 0; i < kChainJoints; ++i) {
    const JointLimits& l = chain.joints()[i].limits;
    s.lower_rad[i] = l.lower_rad;
    s.upper_rad[i] = l.upper_rad;
    s.velocity_radps[i] = l.velocity_radps;
    s.effort_Nm[i] = l.effort_Nm;
  }
  return s;
}

double swingSideSign(const StanceChain& chain) {
  ChainData d;
  forwardKinematics(chain, d, Vector12d::Zero());
  return d.X_S_body[kSwingSoleFrame].p_AB.y() >= 0.0 ? 1.0 : -1.0;
}

namespace {

struct ZeroPosture {
  double leg_m, hip_width_m, hip_height_m, ankle_x_m;
};

ZeroPosture zeroPosture(const StanceChain& chain) {
  ChainData d;
  forwardKinematics(chain, d, Vector12d::Zero());
  return {(d.X_S_body[kTrunkBody].p_AB - d.X_S_body[kStanceAnkleBody].p_AB).norm(),
          (d.X_S_body[kSwingHipBody].p_AB - d.X_S_body[kTrunkBody].p_AB).norm(),
          d.X_S_body[kTrunkBody].p_AB.z(), d.X_S_body[kStanceAnkleBody].p_AB.x()};
}

}  // namespace

ParameterBounds ParameterBounds::defaults(const StanceChain& chain,
                                          const GaitParametrization& param,
                                          const JointLimitSet& limits) {
  const int n = param.timing().segments;
  const int np = param.parameterCount();
  ParameterBounds b;
  b.lower.resize(np);
  b.upper.resize(np);
  for (int m = 0; m < n - 1; ++m) {
    for (int i = 0; i < 12; ++i) {
      b.lower[12 * m + i] = limits.lower_rad[i];
      b.upper[12 * m + i] = limits.upper_rad[i];
    }
  }
  for (int i = 0; i < 12; ++i) {
    const double v = limits.velocity_radps[i];
    b.lower[12 * (n - 1) + i] = -v;
    b.upper[12 * (n - 1) + i] = v;
  }
  const ZeroPosture z = zeroPosture(chain);
  const int o = 12 * n;
  // The lateral entries (rear sole y, pelvis y) on the swing leg's side: mirrored for a left
  // stance foot.
  const double s = swingSideSign(chain);
  double lo[7] = {-z.leg_m,
                  0.5 * z.hip_width_m,
                  -0.3,
                  z.ankle_x_m - z.leg_m,
                  -0.5 * z.hip_width_m,
                  0.5 * z.hip_height_m,
                  -0.3};
  double hi[7] = {-0.01,
                  2.0 * z.hip_width_m,
                  0.3,
                  z.ankle_x_m + 0.5 * z.leg_m,
                  1.5 * z.hip_width_m,
                  z.hip_height_m,
                  0.3};
  if (s < 0) {
    for (int i : {1, 4}) {
      const double l = lo[i];
      lo[i] = -hi[i];
      hi[i] = -l;
    }
  }
  for (int i = 0; i < 7; ++i) {
    b.lower[o + i] = lo[i];
    b.upper[o + i] = hi[i];
  }
  return b;
}

Eigen::VectorXd defaultInitialGuess(const StanceChain& chain, const GaitParametrization& param) {
  const ZeroPosture z = zeroPosture(chain);
  DoubleSupportPose p;
  p.swing_sole_x_m = -0.4 * z.leg_m;
  const double s = swingSideSign(chain);  // the swing leg's side of the stance sole
  p.swing_sole_y_m = s * z.hip_width_m;
  p.pelvis_x_m = z.ankle_x_m + 0.5 * p.swing_sole_x_m;
  p.pelvis_y_m = s * 0.5 * z.hip_width_m;
  p.pelvis_z_m = 0.89 * z.hip_height_m;
  ChainData d;
  return param.straightLineParameters(d, p);
}

}  // namespace gs
