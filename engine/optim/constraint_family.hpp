#pragma once
// Constraint families (issue #14, part 1). Each constraint of the gait problem, the paper's
// (25)–(37) and this tool's additions, is one ConstraintFamily: a small object that declares
// its rows (name, bound, sense, scale, and whether two rows bound one value from both sides)
// and computes their values and exact gradient rows from the kinematics and dynamics that
// GaitProblem computes once per sample (SampleData) or once per half step (StepData).
//
// The registry, constraintFamilies() (optim/constraints/registry.cpp), is the list a
// GaitProblem (optim/gait_problem.hpp) is built from by default, and everything else follows
// from the families' declarations: the constraint layout, the solver's bounds, scales and two-sided
// rows, the result file's constraints[] and the app's lists. Adding a family is one file in
// optim/constraints/ and one line in optim/constraints/registry.cpp (docs/constraints.md).
//
// Rows are laid out sample by sample. At sample k come first the families of scope
// JointSample, joint by joint (for each joint, each such family's rows in registry order),
// then those of scope Sample, then those of scope CornerSample, corner by corner; the rows of
// scope Step come after the last sample. A family writes its rows for item i (a joint, a
// sole corner, 0 otherwise) through a RowBlock, so it need not know where the other families'
// rows are.

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "dynamics/derivatives.hpp"
#include "gait/gait_start.hpp"
#include "gait/gait_trajectory.hpp"

namespace gs {

struct ContactSettings {
  double friction_coefficient = 0.7;  ///< μ of the friction cones (32), (33)
  double sole_length_m = 0.18;        ///< L_p: the CoP rectangle −L_p ≤ x ≤ 0 in S (37)
  double sole_width_m = 0.11;         ///< l_p: |y| ≤ l_p/2 in S (36)
};

struct GeometricLimits {
  double max_hip_ankle_distance_m = 0.235;  ///< l_hip of (28), each leg, in double support
  /// Gap between the soles' inner edges: every swing-sole corner keeps y ≥ l_p/2 + gap in S,
  /// the paper's (31) with a = l_p/2 + gap, applied all along the swing (no self-collision).
  double min_lateral_gap_m = 0.01;
  double swing_clearance_m =
      0.01;  ///< peak of the corners' clearance profile (constraints/swing_clearance.cpp)
  double min_normal_force_N = 0.0;  ///< no take-off (34): F_z ≥ this
};

struct GaitProblemSettings {
  GaitTiming timing;
  ContactSettings contact;
  GeometricLimits geometry;
  /// If > 0, the imposed speed d / T_s = v (m/s), an equality constraint (the Fig. 8 study).
  double imposed_speed_mps = 0.0;
};

enum class Sense { AtMost, AtLeast, Equal };

/// Distance of `value` to `bound` on the feasible side (negative: violated).
inline double constraintMargin(double value, double bound, Sense sense) {
  switch (sense) {
    case Sense::AtMost: return bound - value;
    case Sense::AtLeast: return value - bound;
    default: return -std::abs(value - bound);
  }
}

/// One scalar constraint: value ≤ bound, value ≥ bound, or value = bound.
struct Constraint {
  std::string family;  ///< "torque", "joint_velocity", "joint_range", "hip_ankle_distance", …
  std::string name;    ///< e.g. "torque r_knee t=0.116s"
  double value = 0.0;
  double bound = 0.0;
  Sense sense = Sense::AtMost;
  /// Distance to the bound on the feasible side (negative: violated).
  double margin() const { return constraintMargin(value, bound, sense); }
};

/// Everything about one constraint but its value: one row of the problem's layout, declared
/// by its family once (it depends on the settings and limits, not on P).
struct ConstraintInfo {
  std::string family;
  std::string name;
  double bound = 0.0;
  Sense sense = Sense::AtMost;
  /// The value's typical magnitude, in the row's unit: the solver hands NLopt the row
  /// divided by it (docs/constraints.md, "Scales"). Positive.
  double scale = 1.0;
  /// What the row is about: the joint of a JointSample row, the corner of a CornerSample row,
  /// what a family names ("stance", "rear", a corner) or "" (constraint_family.hpp).
  std::string subject;
  /// The sample the row belongs to; −1 for the half step's rows (scope Step).
  int sample = -1;
  /// This row and the next one bound the same value from opposite sides (a joint's range,
  /// the CoP's front and heel), with this row's bound ≠ the next one's: the solver passes them
  /// as one two-sided row. Both rows carry the pair's scale.
  bool pairs_with_next = false;
  double margin(double value) const { return constraintMargin(value, bound, sense); }
};
using ConstraintLayout = std::vector<ConstraintInfo>;

/// The sole's corners in its own frame (origin at the toe middle, x forward): toe left, toe
/// right, heel left, heel right.
std::array<Eigen::Vector3d, 4> soleCorners_m(double length_m, double width_m);
extern const char* const kSoleCornerNames[4];

/// What a family's rows are declared and computed from: fixed for one problem.
struct FamilyContext {
  const StanceChain& chain;
  const GaitProblemSettings& settings;
  const JointLimitSet& limits;
  const GaitParametrization& parametrization;
  /// swingSideSign(chain): +1 when the swing leg is on the stance sole's +y side.
  double lateral_sign = 1.0;
  double weight_N = 1.0;    ///< m g: the scale of force rows bounded by zero
  double impulse_Ns = 1.0;  ///< m g T_s / (samples − 1): the scale of impulse rows bounded by 0
  std::array<Eigen::Vector3d, 4> sole_corners_m{};  ///< soleCorners_m of the study's sole
};

/// Where a family declares its rows (ConstraintFamily::declare). The scale rule is the same
/// for every family: a row's |bound|, a two-sided row's half width, or, when that is at most
/// 1e-3 (a bound of zero), the family's `reference` magnitude in the row's unit.
class RowDeclarations {
 public:
  /// `subject`: every row's ConstraintInfo::subject until setSubject; `sample` its sample.
  RowDeclarations(std::string_view family, ConstraintLayout& out, std::string subject = {},
                  int sample = -1)
      : family_(family), out_(out), subject_(std::move(subject)), sample_(sample) {}
  /// The subject of the rows declared next (a Step family naming its rows' leg or corner).
  void setSubject(std::string subject) { subject_ = std::move(subject); }
  /// value ≤ bound, value ≥ bound or value = bound.
  void oneSided(std::string name, double bound, Sense sense, double reference = 1.0);
  /// One value bounded from both sides, as two rows in the order given (one AtLeast and one
  /// AtMost). Passed to the solver as one two-sided row when the lower bound is below the
  /// upper one; as two one-sided rows when they are equal (a locked joint: |v − mid| ≤ 0 would
  /// be a kink at its own active point).
  void interval(std::string first_name, double first_bound, Sense first_sense,
                std::string second_name, double second_bound, Sense second_sense,
                double reference = 1.0);
  int count() const { return count_; }

 private:
  void push(std::string name, double bound, Sense sense, double scale, bool pairs);
  std::string_view family_;
  ConstraintLayout& out_;
  std::string subject_;
  int sample_ = -1;
  int count_ = 0;
};

/// Where a family writes its values (and gradient rows) for one sample or for the half step:
/// its row r of item i is at offset i · stride + r from `value` (and `gradient` rows, `np`
/// doubles each, row-major). `gradient` is null for an evaluation without gradients.
/// at() and gradientRow() refuse a row outside the family's own (std::logic_error): a family
/// that wrote more rows than it declared would overwrite another family's.
struct RowBlock {
  double* value = nullptr;
  double* gradient = nullptr;
  int stride = 0;
  int np = 0;
  int items = 1;  ///< joints (12), corners (4) or 1
  int count = 0;  ///< rows per item the family declared here
  double& at(int item, int r) const {
    check(item, r);
    return value[item * stride + r];
  }
  double* gradientRow(int item, int r) const {
    check(item, r);
    return gradient + static_cast<std::ptrdiff_t>(item * stride + r) * np;
  }
  void check(int item, int r) const {
    if (item < 0 || item >= items || r < 0 || r >= count) [[unlikely]]
      throw std::logic_error("a constraint family wrote outside the rows it declared");
  }
  /// Doubles between the gradient rows of one item and the next (for a kernel writing every
  /// item's rows at once; it must stay within items × count rows).
  int gradientItemStride() const { return stride * np; }
};

/// The kinematics and dynamics of one sample, computed once and read by every family.
struct SampleData {
  int k = 0;  ///< sample index, 0 … samples − 1
  int samples = 0;
  double t_s = 0.0;  ///< sample time
  const Vector12d* q_rad = nullptr;
  const Vector12d* qd_radps = nullptr;
  const Vector12d* torque_Nm = nullptr;  ///< inverse dynamics at (q, qd, qdd)
  const GroundWrench* ground = nullptr;  ///< on the stance foot, in S
  const Pose* X_S_sole = nullptr;        ///< the swing sole in S
  // With gradients (null otherwise), every matrix row-major with np columns:
  const double* dY = nullptr;  ///< 18 rows: d[F; M; τ]/dP (row 5, M_z, not written)
  const double* dL = nullptr;  ///< 5 rows: the swing sole's d[v_y; v_z; ω]/dP (dp = v − r × ω)
  const double* bq = nullptr;  ///< 12x19 row-major: dq(t_k)/d[qdT | pose]
  const double* bqd = nullptr;  ///< 12x19 row-major: dqd(t_k)/d[qdT | pose]
  const double* wq = nullptr;   ///< spline weights of q(t_k), segments + 3
  const double* wqd = nullptr;  ///< of qd(t_k)
  int segments = 0;             ///< n: P = [q_int (12 (n − 1)) | qdT (12) | pose (7)]
  int np = 0;
};

/// The half step's boundary quantities, computed once and read by the Step families.
struct StepData {
  const HalfStep* step = nullptr;
  const ChainData* at_q0 = nullptr;  ///< forward kinematics at q(0) (double support)
  // With gradients (null otherwise), each with respect to the pose (7) and qd(T_s) (12) only:
  int np = 0;
  int o_qdT = 0, o_pose = 0;                                 ///< offsets of qdT and the pose in P
  const Eigen::Matrix<double, 12, 7>* Q0 = nullptr;          ///< dq0/dpose
  const Eigen::Matrix<double, 1, 7>* dstep_dpose = nullptr;  ///< of the half-step length d
  const ImpactDerivatives* impact = nullptr;  ///< at (qT, qdT), with respect to (qT, qdT)
  const Eigen::Matrix<double, 6, 7>* dimpulse_dpose = nullptr;  ///< impact->dimpulse_dq · QT
  const Eigen::Matrix<double, 18, 7>* dVplus_dpose = nullptr;   ///< impact->dVplus_dq · QT
  /// Writes a gradient row that depends on P only through the pose (and qd(T_s) when given).
  void sparseRow(double* row, const Eigen::Matrix<double, 1, 7>& pose,
                 const Eigen::Matrix<double, 1, 12>* qdT = nullptr) const;
};

enum class FamilyScope {
  JointSample,   ///< rows for each joint at each sample
  Sample,        ///< rows at each sample
  CornerSample,  ///< rows for each swing-sole corner at each sample
  Step,          ///< rows once per half step
};

class ConstraintFamily {
 public:
  virtual ~ConstraintFamily() = default;
  /// ConstraintInfo::family: "torque", "joint_velocity", …
  virtual std::string_view name() const = 0;
  /// Where the paper states it ("(25)"), or what it is when the paper has no number.
  virtual std::string_view source() const = 0;
  /// What a person reads: "joint velocity", "CoP".
  virtual std::string_view label() const = 0;
  /// The unit of its rows' values, bounds and margins: "N·m", "rad/s", "m", …
  virtual std::string_view unit() const = 0;
  virtual FamilyScope scope() const = 0;
  /// Declares the rows of sample k (−1 for scope Step) and item (joint or corner; 0 for the
  /// other scopes). Every item of one sample must declare the same number of rows.
  virtual void declare(const FamilyContext& ctx, int k, int item, RowDeclarations& rows) const = 0;
  /// Writes the values (and, with `rows.gradient`, gradient rows) of every item at one sample
  /// (scopes JointSample, Sample, CornerSample).
  virtual void evaluateSample(const FamilyContext& /*ctx*/, const SampleData& /*s*/,
                              const RowBlock& /*rows*/) const {}
  /// The same for scope Step.
  virtual void evaluateStep(const FamilyContext& /*ctx*/, const StepData& /*s*/,
                            const RowBlock& /*rows*/) const {}
};

/// Families are stateless: one object serves every problem and thread.
using ConstraintFamilies = std::vector<std::shared_ptr<const ConstraintFamily>>;

/// The registry: every family of the gait problem, in layout order (optim/constraints/
/// registry.cpp). A GaitProblem is built from it unless it is given another list (a test
/// adds a family that way).
const ConstraintFamilies& constraintFamilies();

}  // namespace gs
