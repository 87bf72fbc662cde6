// The registry of constraint families, and what every family shares: the row declarations'
// scale rule, the sole's corners, the Step rows' sparse gradient.

#include <cmath>
#include <stdexcept>

#include "optim/constraints/families.hpp"

namespace gs {

const ConstraintFamilies& constraintFamilies() {
  using namespace constraints;
  // Layout order within each scope (constraint_family.hpp): changing it changes the rows
  // SLSQP sees, so the digits of every solve.
  static const ConstraintFamilies families = {
      torqueFamily(),
      jointVelocityFamily(),
      jointRangeFamily(),
      normalForceFamily(),
      frictionConeFamily(),
      copFamily(),
      lateralSeparationFamily(),
      swingClearanceFamily(),
      halfStepLengthFamily(),
      imposedSpeedFamily(),
      hipAnkleDistanceFamily(),
      impulseNormalFamily(),
      impulseFrictionFamily(),
      rearFootTakeoffFamily(),
      // Last, so that a study without actuators keeps every other row where it was.
      actuatorEnvelopeFamily(),
  };
  return families;
}

std::array<Eigen::Vector3d, 4> soleCorners_m(double L, double w) {
  return {Eigen::Vector3d(0, w / 2, 0), Eigen::Vector3d(0, -w / 2, 0),
          Eigen::Vector3d(-L, w / 2, 0), Eigen::Vector3d(-L, -w / 2, 0)};
}
const char* const kSoleCornerNames[4] = {"toe left", "toe right", "heel left", "heel right"};

namespace {
/// A row's scale: |bound| (or a two-sided row's half width), unless that is at most 1e-3
/// (a bound of zero): then the family's reference magnitude.
double scaleOf(double magnitude, double reference) {
  return magnitude <= 1e-3 ? reference : magnitude;
}
}  // namespace

void RowDeclarations::push(std::string name, double bound, Sense sense, double scale, bool pairs) {
  ConstraintInfo info;
  info.family = std::string(family_);
  info.name = std::move(name);
  info.bound = bound;
  info.sense = sense;
  info.scale = scale;
  info.subject = subject_;
  info.sample = sample_;
  info.pairs_with_next = pairs;
  out_.push_back(std::move(info));
  ++count_;
}

void RowDeclarations::oneSided(std::string name, double bound, Sense sense, double reference) {
  push(std::move(name), bound, sense, scaleOf(std::abs(bound), reference), false);
}

void RowDeclarations::interval(std::string first_name, double first_bound, Sense first_sense,
                               std::string second_name, double second_bound, Sense second_sense,
                               double reference) {
  if (first_sense == second_sense || first_sense == Sense::Equal || second_sense == Sense::Equal)
    throw std::logic_error("RowDeclarations::interval: needs one AtLeast and one AtMost row");
  const double lower = first_sense == Sense::AtLeast ? first_bound : second_bound;
  const double upper = first_sense == Sense::AtLeast ? second_bound : first_bound;
  if (!(lower < upper)) {  // equal bounds (or NaN): two one-sided rows
    oneSided(std::move(first_name), first_bound, first_sense, reference);
    oneSided(std::move(second_name), second_bound, second_sense, reference);
    return;
  }
  const double scale = scaleOf(0.5 * std::abs(upper - lower), reference);
  push(std::move(first_name), first_bound, first_sense, scale, true);
  push(std::move(second_name), second_bound, second_sense, scale, false);
}

void StepData::sparseRow(double* row, const Eigen::Matrix<double, 1, 7>& pose,
                         const Eigen::Matrix<double, 1, 12>* qdT) const {
  Eigen::Map<Eigen::RowVectorXd> g(row, np);
  g.setZero();
  g.segment<7>(o_pose) = pose;
  if (qdT) g.segment<12>(o_qdT) = *qdT;
}

}  // namespace gs
