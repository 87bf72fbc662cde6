#pragma once
// The constraint families of the gait problem, one file each in this directory
// (optim/constraint_family.hpp says what a family is; registry.cpp lists them in layout
// order). Helpers shared by their files.

#include <cstdio>
#include <memory>
#include <string>

#include "optim/constraint_family.hpp"

namespace gs::constraints {

/// " t=0.116s": the sample time in a row's name.
inline std::string atTime(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " t=%.3fs", t_s);
  return buf;
}

/// +1 for v ≥ 0, −1 below: the derivative of |v| (taken as +1 at 0).
inline double signOf(double v) {
  return v >= 0 ? 1.0 : -1.0;
}

/// Gradient rows as linear combinations of source rows: dst row o (of `nout`, `dst_stride`
/// doubles apart) = Σ_s coef[5 o + s] · src row s (of 5, `src_stride` apart), np columns
/// each. The force and CoP rows from dY's rows F_x, F_y, F_z, M_x, M_y; the swing-sole corner
/// rows from dL.
void combineRows5(const double* src, int src_stride, const double* coef, int nout, double* dst,
                  int dst_stride, int np);
/// The same with 12 source rows, added to dst: the cost gradient from dY's torque rows.
void accumulateRows12(const double* src, int src_stride, const double* coef, double* dst, int np);

std::shared_ptr<const ConstraintFamily> torqueFamily();             // (25)
std::shared_ptr<const ConstraintFamily> jointVelocityFamily();      // (26)
std::shared_ptr<const ConstraintFamily> jointRangeFamily();         // (27)
std::shared_ptr<const ConstraintFamily> normalForceFamily();        // (34)
std::shared_ptr<const ConstraintFamily> frictionConeFamily();       // (32)
std::shared_ptr<const ConstraintFamily> copFamily();                // (36), (37)
std::shared_ptr<const ConstraintFamily> lateralSeparationFamily();  // (31)
std::shared_ptr<const ConstraintFamily> swingClearanceFamily();     // section 3.3, swing corners
std::shared_ptr<const ConstraintFamily> halfStepLengthFamily();
std::shared_ptr<const ConstraintFamily> imposedSpeedFamily();      // Fig. 8
std::shared_ptr<const ConstraintFamily> hipAnkleDistanceFamily();  // (28)
std::shared_ptr<const ConstraintFamily> impulseNormalFamily();     // (35)
std::shared_ptr<const ConstraintFamily> impulseFrictionFamily();   // (33)
std::shared_ptr<const ConstraintFamily> rearFootTakeoffFamily();   // section 3.3, impact
std::shared_ptr<const ConstraintFamily> actuatorEnvelopeFamily();  // servo torque-speed envelope

}  // namespace gs::constraints
