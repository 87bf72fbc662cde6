// Every numeric field of the study format set to hostile values: NaN, ±infinity (not JSON:
// `NaN`, `Infinity`, `1e999`), 0, negative, huge (1e9, 1e300), and for integers 10^8, 2^53,
// 2^63 and 3.5. Each is refused with its key path, or accepted within the limit
// docs/file-formats.md documents; an accepted one then poses a problem whose start evaluates
// to finite numbers and whose (short) solve ends in bounded time. The largest accepted
// problems are solved with their peak memory measured against a stated bound.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/study.hpp"
#include "model/model.hpp"
#include "run/prepared_study.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using json = nlohmann::json;

/// A numeric key and the range docs/file-formats.md documents for it (with the paper
/// study's other values: n = 3, so at most 21,500 / 43 = 500 samples; 50 samples, so n ≤ 20).
struct Field {
  const char* pointer;  // JSON pointer into the study
  const char* path;     // the key path messages name
  double lo, hi;
  bool lo_open = false;
  bool integer = false;
};

const Field kFields[] = {
    {"/version", "$.version", 1, 1, false, true},
    {"/timing/step_duration_s", "$.timing.step_duration_s", 0.01, 100},
    {"/timing/segments", "$.timing.segments", 1, 20, false, true},
    {"/timing/samples", "$.timing.samples", 2, 500, false, true},
    {"/speed/imposed_mps", "$.speed.imposed_mps", 0, 100, true},
    {"/contact/friction_coefficient", "$.contact.friction_coefficient", 0, 10, true},
    {"/contact/sole_length_m", "$.contact.sole_length_m", 0, 10, true},
    {"/contact/sole_width_m", "$.contact.sole_width_m", 0, 10, true},
    {"/geometry/max_hip_ankle_distance_m", "$.geometry.max_hip_ankle_distance_m", 0, 100, true},
    {"/geometry/min_lateral_gap_m", "$.geometry.min_lateral_gap_m", 0, 10},
    {"/geometry/swing_clearance_m", "$.geometry.swing_clearance_m", 0, 10},
    {"/geometry/min_normal_force_N", "$.geometry.min_normal_force_N", 0, 1e6},
    {"/joints/r_knee/lower_rad", "$.joints.r_knee.lower_rad", -1000, 1000},
    {"/joints/r_knee/upper_rad", "$.joints.r_knee.upper_rad", -1000, 1000},
    {"/joints/r_hip_pitch/velocity_radps", "$.joints.r_hip_pitch.velocity_radps", 0, 1e4, true},
    {"/joints/l_ankle_roll/effort_Nm", "$.joints.l_ankle_roll.effort_Nm", 0, 1e6, true},
    {"/solver/max_evaluations", "$.solver.max_evaluations", 1, 100000, false, true},
    {"/solver/ftol_rel", "$.solver.ftol_rel", 0, 1},
    {"/solver/xtol_rel", "$.solver.xtol_rel", 0, 1},
    {"/solver/feasibility_tolerance", "$.solver.feasibility_tolerance", 0, 1, true},
    {"/solver/subproblem_rows", "$.solver.subproblem_rows", 0, 1000000, false, true},
    // Initial guess entries: any finite number (clamped into the parameter box). Entry 5 is an
    // intermediate configuration's joint, 41 the pelvis height of the double-support pose.
    {"/initial_guess/5", "$.initial_guess[5]", -1.7e308, 1.7e308},
    {"/initial_guess/41", "$.initial_guess[41]", -1.7e308, 1.7e308},
};

/// Texts that are not JSON numbers of a double: always refused, at the key.
const char* kNotNumbers[] = {"NaN", "Infinity", "-Infinity", "1e999", "-1e999", "nan", "inf"};

/// Hostile numbers, as JSON text.
const char* kNumbers[] = {"0",
                          "-0",
                          "-1",
                          "-1e9",
                          "1e9",
                          "1e300",
                          "-1e300",
                          "1e8",
                          "3.5",
                          "100000000",
                          "9007199254740992",
                          "9223372036854775808",
                          "18446744073709551616",
                          "2.0",
                          "1e-320"};

std::string g17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

/// The paper study (URDF path absolute) with `raw` put verbatim at `pointer`; for an
/// initial-guess entry, with the default start as the initial guess.
std::string studyWith(const std::string& pointer, const std::string& raw) {
  json j = json::parse(slurp(paperStudyPath()));
  j["model"]["urdf"] = spejblUrdf();
  static const std::vector<double> guess = [] {
    const auto p = PreparedStudy::loadFile(paperStudyPath());
    const Eigen::VectorXd P = p->startingPoint();
    return std::vector<double>(P.data(), P.data() + P.size());
  }();
  if (pointer.rfind("/initial_guess", 0) == 0) j["initial_guess"] = guess;
  j[json::json_pointer(pointer)] = "@VALUE@";
  std::string text = j.dump(2);
  text.replace(text.find("\"@VALUE@\""), 9, raw);
  return text;
}

std::optional<std::string> refusal(const std::string& text, Study* out = nullptr) {
  try {
    Study s = parseStudy(text, "edited.json");
    if (out) *out = s;
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

bool documentedAccepts(const Field& f, double x) {
  if (!std::isfinite(x)) return false;
  if (f.integer && std::floor(x) != x) return false;
  return (f.lo_open ? x > f.lo : x >= f.lo) && x <= f.hi;
}

class StudyLimits : public ::testing::Test {
 protected:
  /// An accepted study poses a problem whose start evaluates finitely (or is refused, naming
  /// the key's object, by the checks that need the model: a joint override beyond the URDF's
  /// other limit), and a short solve ends in bounded time with a finite result or a failure
  /// that names its cause.
  void expectSolvable(const Field& f, const std::string& raw, Study s) {
    SCOPED_TRACE(std::string(f.path) + " = " + raw);
    std::unique_ptr<GaitProblem> problem;
    try {
      problem = std::make_unique<GaitProblem>(model_, chain_, s.problem, s.limits(chain_));
    } catch (const std::invalid_argument& e) {
      const std::string parent = std::string(f.path).substr(0, std::string(f.path).rfind('.'));
      EXPECT_NE(std::string(e.what()).find(parent), std::string::npos) << e.what();
      return;
    }
    Eigen::VectorXd P0 = defaultInitialGuess(chain_, *problem);
    if (s.initial_guess) {  // checked against the parameter box where the study meets the model
      try {
        P0 = PreparedStudy::prepare(s, ".")->startingPoint();
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind(std::string(f.path) + ": ", 0), 0u) << e.what();
        EXPECT_NE(std::string(e.what()).find("outside the parameter box"), std::string::npos)
            << e.what();
        return;
      }
    }
    SolverSettings settings = s.solver;
    settings.max_evaluations =
        std::min(settings.max_evaluations, 8);  // boundedness, not convergence
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult r = solveGait(chain_, *problem, P0, settings);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 20.0);
    EXPECT_EQ(r.message.find("non-finite"), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find("not finite"), std::string::npos) << r.message;
    if (r.status == SolveStatus::Failed) {
      EXPECT_NE(r.message.find("unreachable"), std::string::npos)
          << r.message;  // a pose entry at a box corner
    } else {
      ASSERT_FALSE(r.evaluation.step.t_s.empty());
      EXPECT_TRUE(std::isfinite(r.evaluation.cost_J));
      EXPECT_TRUE(r.evaluation.constraint_values.allFinite());
    }
  }
  Model model_ = Model::loadUrdfFile(spejblUrdf());
  StanceChain chain_ = StanceChain::build(model_);
};

TEST_F(StudyLimits,
       EveryNumericFieldRefusesHostileValuesWithItsKeyPathOrAcceptsThemWithinItsLimit) {
  int refused = 0, accepted = 0;
  for (const Field& f : kFields) {
    for (const char* raw : kNotNumbers) {
      const auto msg = refusal(studyWith(f.pointer, raw));
      ASSERT_TRUE(msg) << f.path << " = " << raw << " accepted";
      EXPECT_EQ(msg->rfind(std::string("edited.json: ") + f.path + ": not valid JSON", 0), 0u)
          << *msg;
      ++refused;
    }
    std::vector<std::string> values(std::begin(kNumbers), std::end(kNumbers));
    // The documented bounds themselves, and just past them.
    if (std::abs(f.hi) < 1e300) {
      values.push_back(g17(f.lo));
      values.push_back(g17(f.hi));
      values.push_back(g17(f.integer ? f.hi + 1 : f.hi * (1 + 1e-9) + 1e-12));
      values.push_back(g17(f.integer ? f.lo - 1 : f.lo - 1e-9 * std::max(1.0, std::abs(f.lo))));
    }
    for (const std::string& raw : values) {
      const double x = std::strtod(raw.c_str(), nullptr);
      Study s;
      const auto msg = refusal(studyWith(f.pointer, raw), &s);
      if (documentedAccepts(f, x)) {
        EXPECT_FALSE(msg) << f.path << " = " << raw << ": " << msg.value_or("");
        if (!msg) {
          ++accepted;
          // The largest problems are measured on their own below.
          const bool big = std::string(f.path) == "$.timing.samples" && x > 100;
          if (!big) expectSolvable(f, raw, s);
        }
      } else {
        ASSERT_TRUE(msg) << f.path << " = " << raw << " accepted";
        EXPECT_EQ(msg->rfind(std::string("edited.json: ") + f.path + ": ", 0), 0u) << *msg;
        ++refused;
      }
    }
  }
  std::printf(
      "[          ] %d hostile values refused with their key path, %d accepted and solved\n",
      refused, accepted);
}

TEST_F(StudyLimits, IntegerMessagesShowTheValueWritten) {
  EXPECT_NE(refusal(studyWith("/timing/samples", "9223372036854775808"))
                ->find("9223372036854775808 is out of range"),
            std::string::npos);
  EXPECT_NE(refusal(studyWith("/timing/samples", "3.5"))
                ->find("$.timing.samples: expected an integer, found 3.5"),
            std::string::npos);
  EXPECT_NE(
      refusal(studyWith("/timing/samples", "\"50\""))->find("expected an integer, found string"),
      std::string::npos);
  Study s;
  EXPECT_FALSE(refusal(studyWith("/timing/samples", "60.0"), &s));
  EXPECT_EQ(s.problem.timing.samples, 60);
  // NaN is named where it is, inside arrays too, with a hint.
  const auto nan = refusal(studyWith("/initial_guess/7", "NaN"));
  EXPECT_NE(nan->find("edited.json: $.initial_guess[7]: not valid JSON"), std::string::npos)
      << *nan;
  EXPECT_NE(nan->find("JSON has no NaN or infinity"), std::string::npos) << *nan;
  const auto overflow = refusal(studyWith("/contact/sole_width_m", "-1e999"));
  EXPECT_NE(overflow->find("$.contact.sole_width_m: not valid JSON"), std::string::npos)
      << *overflow;
  EXPECT_NE(overflow->find("number overflow"), std::string::npos) << *overflow;
  // A truncated file names where it stopped.
  const std::string text = studyWith("/contact/sole_width_m", "0.11");
  const auto cut = refusal(text.substr(0, text.find("\"sole_width_m\"") + 16));
  EXPECT_EQ(cut->rfind("edited.json: $.contact.sole_width_m: not valid JSON", 0), 0u) << *cut;
}

TEST_F(StudyLimits, SamplesTimesParametersIsLimitedWithItsReason) {
  // n = 20 (247 parameters): 87 samples are the most; 88 are refused, naming both keys' values.
  Study s;
  json j = json::parse(studyWith("/timing/segments", "20"));
  j.erase("initial_guess");
  j["timing"]["samples"] = 87;
  EXPECT_FALSE(refusal(j.dump(), &s));
  j["timing"]["samples"] = 88;
  const auto msg = refusal(j.dump());
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("edited.json: $.timing.samples: 88 samples with 20 segments (247 parameters) "
                      "is too large"),
            std::string::npos)
      << *msg;
  EXPECT_NE(msg->find("at most 87 samples with 20 segments"), std::string::npos) << *msg;
  // GaitProblem refuses the same when posed directly (the app's editor, a program).
  GaitProblemSettings big;
  big.timing.segments = 20;
  big.timing.samples = 88;
  EXPECT_THROW(GaitProblem(model_, chain_, big, JointLimitSet::fromChain(chain_)),
               std::invalid_argument);
  big.timing.samples = 50;
  big.timing.step_duration_s = 1e9;
  EXPECT_THROW(GaitProblem(model_, chain_, big, JointLimitSet::fromChain(chain_)),
               std::invalid_argument);
}

/// Resident-set peak of this process since the last reset (VmHWM), in bytes; resets it.
long peakResidentBytes(bool reset) {
  std::ifstream status("/proc/self/status");
  long kb = -1;
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) kb = std::stol(line.substr(6));
  }
  if (reset) std::ofstream("/proc/self/clear_refs") << "5";
  return kb * 1024;
}

TEST_F(StudyLimits, TheLargestAcceptedProblemsSolveInBoundedMemoryAndTime) {
#ifdef GAITSTUDIO_SANITIZER_BUILD
  GTEST_SKIP()
      << "a memory and time measurement; sanitizers multiply both (the code paths are those of the "
         "smaller problems above)";
#endif
  // The two corners of samples x parameters <= 21,500: many samples (500, n = 3) and many
  // intermediate configurations (87 samples, n = 20). Each is posed, its start evaluated with
  // gradients, and solved for 2 evaluations (SLSQP's first iteration and line-search step: its
  // workspace is allocated at the start). Stated bounds: 256 MiB of peak resident memory above
  // the baseline, 60 s (one SLSQP iteration at 500 samples took 14 s on a loaded 2-core machine).
  constexpr long kBoundBytes = 256L << 20;
  for (const auto& [samples, segments] : {std::pair{500, 3}, std::pair{87, 20}}) {
    GaitProblemSettings settings;
    settings.timing.samples = samples;
    settings.timing.segments = segments;
    peakResidentBytes(true);
    const long base = peakResidentBytes(false);
    const auto t0 = std::chrono::steady_clock::now();
    const GaitProblem problem(model_, chain_, settings, JointLimitSet::fromChain(chain_));
    const Eigen::VectorXd P0 = defaultInitialGuess(chain_, problem);
    ChainData d;
    GaitGradients g;
    GaitEvaluation ev;
    problem.evaluate(P0, d, EvaluationOptions{}, ev, &g);
    const double prepare_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(std::isfinite(ev.cost_J));
    EXPECT_TRUE(g.dconstraints_dP.allFinite());
    SolverSettings solver;
    solver.max_evaluations = 2;
    const auto t1 = std::chrono::steady_clock::now();
    const SolveResult r = solveGait(chain_, problem, P0, solver);
    const double solve_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    const long peak = peakResidentBytes(false) - base;
    std::printf(
        "[          ] %d samples, n = %d (%d parameters, %zu constraints): pose + evaluate %.2f s, "
        "2 evaluations (%d iterations) %.2f s, peak resident +%.0f MiB\n",
        samples, segments, problem.parametrization().parameterCount(),
        problem.constraintLayout().size(), prepare_s, r.iterations, solve_s, peak / 1048576.0);
    // Two evaluations prove nothing about convergence; a failure must still name its cause.
    if (r.status == SolveStatus::Failed) {
      EXPECT_NE(r.message.find("NLopt"), std::string::npos) << r.message;
    }
    EXPECT_LT(peak, kBoundBytes);
    EXPECT_LT(prepare_s + solve_s, 60.0);
  }
}

}  // namespace
}  // namespace gs::test
