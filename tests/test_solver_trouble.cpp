// Solver trouble: a NaN or an infinity appearing mid-solve, a model whose inertia matrix is
// singular, a study whose double-support pose is unreachable. Each run ends, promptly, with
// status Failed and a message naming the cause; what it returns is consistent (a finite
// evaluation of the returned point, or none), and the result writer turns it into a result
// file that says "failed". The CLI's exit codes for the same are in test_cli_optimize.cpp
// (CliOptimize.SolverTroubleExitsOneAndWritesNothingOrAFailedResult).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include "model/model.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/sweep.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

/// The paper's problem, except that from its k-th evaluation on (or at the k-th only) one
/// quantity is replaced by `poison`: the test seam of GaitProblem::evaluate.
class PoisonedProblem : public GaitProblem {
 public:
  enum class Where { Cost, Constraint, Gradient };
  PoisonedProblem(const GaitProblem& base, int k, Where where, double poison, bool persistent)
      : GaitProblem(base), k_(k), where_(where), poison_(poison), persistent_(persistent) {}
  using GaitProblem::evaluate;
  void evaluate(const Eigen::VectorXd& P, ChainData& d, const EvaluationOptions& options,
                GaitEvaluation& ev, GaitGradients* g, const Vector12d* warm) const override {
    GaitProblem::evaluate(P, d, options, ev, g, warm);
    ++calls_;
    if (calls_ < k_ || (!persistent_ && poisoned_ > 0)) return;
    if (where_ == Where::Gradient && g == nullptr) return;  // the next call with gradients
    ++poisoned_;
    switch (where_) {
      case Where::Cost: ev.cost_J = poison_; break;
      case Where::Constraint:
        ev.constraint_values[kConstraint] = poison_;
        if (!ev.constraints.empty()) ev.constraints[kConstraint].value = poison_;
        break;
      case Where::Gradient: g->dconstraints_dP(kConstraint, 3) = poison_; break;
    }
  }
  int calls() const { return calls_; }
  static constexpr Eigen::Index kConstraint =
      13;  // sample 0's torque of the second joint (layout order)

 private:
  int k_;
  Where where_;
  double poison_;
  bool persistent_;
  mutable int calls_ = 0, poisoned_ = 0;
};

/// Every number of a finite evaluation is finite (the CoP of an unloaded foot excepted).
void expectFinite(const GaitEvaluation& ev) {
  EXPECT_TRUE(std::isfinite(ev.cost_J));
  EXPECT_TRUE(ev.constraint_values.allFinite());
  for (const Constraint& c : ev.constraints) EXPECT_TRUE(std::isfinite(c.value)) << c.name;
  for (const Vector12d& t : ev.torque_Nm) EXPECT_TRUE(t.allFinite());
}

class SolverTrouble : public ::testing::Test {
 protected:
  std::unique_ptr<PreparedStudy> paper_ = PreparedStudy::loadFile(paperStudyPath());
  const GaitProblem& problem() const { return paper_->problem(); }
};

TEST_F(SolverTrouble, ANonFiniteValueMidSolveEndsItAsFailedNamingTheValue) {
  using W = PoisonedProblem::Where;
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  const std::string torque =
      paper_->problem().constraintLayout()[PoisonedProblem::kConstraint].name;
  struct Case {
    W where;
    double poison;
    std::string expect;  // in the message
  };
  const Case cases[] = {
      {W::Cost, nan, "the cost J is nan"},
      {W::Cost, inf, "the cost J is inf"},
      {W::Constraint, nan, "constraint '" + torque + "' is nan"},
      {W::Constraint, -inf, "constraint '" + torque + "' is -inf"},
      {W::Gradient, nan, "the gradient of constraint '" + torque + "' has a non-finite entry"},
  };
  const Eigen::VectorXd P0 = paper_->startingPoint();
  const SolveResult clean = solveGait(paper_->chain(), problem(), P0, paper_->study().solver);
  ASSERT_GT(clean.evaluations, 40) << "the clean solve must run past the poisoned evaluation";
  constexpr int k = 25;
  for (const Case& c : cases) {
    const PoisonedProblem poisoned(problem(), k, c.where, c.poison, false);
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult r = solveGait(paper_->chain(), poisoned, P0, paper_->study().solver);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SCOPED_TRACE(c.expect);
    EXPECT_EQ(r.status, SolveStatus::Failed) << r.message;
    EXPECT_NE(r.message.find("gave a non-finite value: " + c.expect), std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("evaluation "), std::string::npos) << r.message;
    // Stopped at once: no evaluation past the poisoned call (calls also count the start and
    // gradient-only repeats, so the solver's count is below k), and the returned point is
    // finite and evaluated.
    EXPECT_LE(r.evaluations, k) << r.message;
    EXPECT_LT(s, 5.0);
    ASSERT_FALSE(r.evaluation.step.t_s.empty()) << r.message;
    EXPECT_TRUE(r.P.allFinite());
    expectFinite(r.evaluation);
    // The result writer says what happened and writes only numbers or null.
    const nlohmann::json j = nlohmann::json::parse(resultToJson(*paper_, r));
    EXPECT_EQ(j["solution"]["status"], "failed");
    EXPECT_EQ(j["solution"]["message"], r.message);
    EXPECT_TRUE(j["solution"]["cost_J"].is_number());
  }
}

TEST_F(SolverTrouble, APersistentNanLeavesNothingToWrite) {
  // NaN from the 10th evaluation on: the returned point cannot be re-evaluated finitely either.
  const PoisonedProblem poisoned(problem(), 10, PoisonedProblem::Where::Cost,
                                 std::numeric_limits<double>::quiet_NaN(), true);
  const SolveResult r =
      solveGait(paper_->chain(), poisoned, paper_->startingPoint(), paper_->study().solver);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("the cost J is nan"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("no point could be re-evaluated"), std::string::npos) << r.message;
  EXPECT_TRUE(r.evaluation.step.t_s.empty());
  // From the very first evaluation: the start itself.
  const PoisonedProblem at_start(problem(), 1, PoisonedProblem::Where::Cost,
                                 std::numeric_limits<double>::quiet_NaN(), true);
  const SolveResult s =
      solveGait(paper_->chain(), at_start, paper_->startingPoint(), paper_->study().solver);
  EXPECT_EQ(s.status, SolveStatus::Failed);
  EXPECT_EQ(s.message, "the starting point's evaluation is not finite: the cost J is nan");
  EXPECT_TRUE(s.evaluation.step.t_s.empty());
  EXPECT_EQ(s.evaluations, 0);
  EXPECT_EQ(at_start.calls(), 1);
}

/// The bundled URDF with both feet (left-right symmetry is required) given `mass` and a
/// diagonal inertia `inertia`, written beside a copy of the meshes in `dir`.
fs::path footVariant(const fs::path& dir, const std::string& mass, const std::string& inertia) {
  fs::create_directories(dir);
  if (!fs::exists(dir / "meshes")) {
    fs::copy(fs::path(spejblUrdf()).parent_path() / "meshes", dir / "meshes",
             fs::copy_options::recursive);
  }
  std::ifstream in(spejblUrdf());
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  for (const char* foot : {"<link name=\"r_foot\">", "<link name=\"l_foot\">"}) {
    const size_t at = urdf.find(foot);
    const size_t end = urdf.find("</link>", at);
    std::string link = urdf.substr(at, end - at);
    link = std::regex_replace(link, std::regex("<mass value=\"[^\"]*\"/>"),
                              "<mass value=\"" + mass + "\"/>");
    link = std::regex_replace(link, std::regex("<inertia [^/]*/>"),
                              "<inertia ixx=\"" + inertia + "\" ixy=\"0\" ixz=\"0\" iyy=\"" +
                                  inertia + "\" iyz=\"0\" izz=\"" + inertia + "\"/>");
    urdf.replace(at, end - at, link);
  }
  const fs::path file = dir / "feet.urdf";
  std::ofstream(file) << urdf;
  return file;
}

class SolverTroubleFiles : public SolverTrouble {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gaitstudio-trouble-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SolverTroubleFiles, ASingularInertiaMatrixEndsAsFailedNamingTheJoint) {
  // Feet of 1e-30 kg: the loader accepts them (positive mass, positive definite inertia), but
  // the swing ankle roll then moves ~1e-33 kg m^2 and the impact's 18 x 18 inertia matrix is
  // singular to double precision.
  Study study = paper_->study();
  study.urdf_path = footVariant(dir_, "1e-30", "1e-40").string();
  const auto prepared = PreparedStudy::prepare(study, dir_.string());
  const auto t0 = std::chrono::steady_clock::now();
  const SolveResult r =
      solveGait(prepared->chain(), prepared->problem(), prepared->startingPoint(), study.solver);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(
      r.message.find(
          "the starting point cannot be evaluated: impact at touchdown: the inertia matrix D"),
      std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("singular"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("joint 'l_ankle_roll' moves the least inertia"), std::string::npos)
      << r.message;
  EXPECT_TRUE(r.evaluation.step.t_s.empty());
  // Feet of zero mass are refused where they enter, naming the link.
  study.urdf_path = footVariant(dir_, "0", "1e-4").string();
  try {
    (void)PreparedStudy::prepare(study, dir_.string());
    FAIL() << "accepted a massless foot";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link 'l_foot': mass 0 kg"), std::string::npos)
        << e.what();
  }
  // And a zero inertia with a positive mass.
  study.urdf_path = footVariant(dir_, "0.3", "0").string();
  try {
    (void)PreparedStudy::prepare(study, dir_.string());
    FAIL() << "accepted a foot without inertia";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
}

/// The default start with its double-support pose moved to box corners no leg reaches: the
/// rear sole a leg length behind, the pelvis half a leg length ahead, at full height.
Eigen::VectorXd unreachableStart(const PreparedStudy& p) {
  Eigen::VectorXd P = p.startingPoint();
  const ParameterBounds b = defaultParameterBounds(p.chain(), p.problem());
  const Eigen::Index o = P.size() - 7;
  P[o + 0] = b.lower[o + 0];  // rear sole x
  P[o + 1] = b.upper[o + 1];  // rear sole y
  P[o + 3] = b.upper[o + 3];  // pelvis x
  P[o + 5] = b.upper[o + 5];  // pelvis z
  return P;
}

TEST_F(SolverTrouble, AnUnreachableDoubleSupportPoseEndsAsFailedNamingIt) {
  const Eigen::VectorXd P0 = unreachableStart(*paper_);
  const auto t0 = std::chrono::steady_clock::now();
  const SolveResult r = solveGait(paper_->chain(), problem(), P0, paper_->study().solver);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find(
                "the starting point cannot be evaluated: double-support pose unreachable by the"),
            std::string::npos)
      << r.message;
  EXPECT_TRUE(r.evaluation.step.t_s.empty());
  EXPECT_EQ(r.evaluations, 0);
  // A start far outside the box is evaluated as given (and reported), not moved into it.
  Eigen::VectorXd far = P0;
  far.tail<7>() *= 1e6;
  far[far.size() - 7] = -1e300;
  const SolveResult f = solveGait(paper_->chain(), problem(), far, paper_->study().solver);
  EXPECT_EQ(f.status, SolveStatus::Failed);
  EXPECT_NE(f.message.find("double-support pose unreachable"), std::string::npos) << f.message;
  // A start with a NaN entry is a failed run too, naming the entry.
  Eigen::VectorXd bad = paper_->startingPoint();
  bad[4] = std::numeric_limits<double>::quiet_NaN();
  const SolveResult n = solveGait(paper_->chain(), problem(), bad, paper_->study().solver);
  EXPECT_EQ(n.status, SolveStatus::Failed);
  EXPECT_NE(n.message.find("P[4] is not finite"), std::string::npos) << n.message;
  // A sweep whose every speed starts there: every point failed, none feasible, no exception.
  SweepSettings sweep;
  sweep.speeds_mps = {0.2, 0.3};
  sweep.refine_steps = 0;
  Study study = paper_->study();
  study.initial_guess = std::vector<double>(P0.data(), P0.data() + P0.size());
  const auto prepared =
      PreparedStudy::prepare(study, fs::path(paperStudyPath()).parent_path().string());
  const SweepResult sw = runSpeedSweep(*prepared, sweep);
  ASSERT_EQ(sw.points.size(), 2u);
  for (const SweepPoint& p : sw.points) {
    EXPECT_EQ(p.result.status, SolveStatus::Failed);
    EXPECT_FALSE(p.feasible);
    EXPECT_NE(p.result.message.find("unreachable"), std::string::npos) << p.result.message;
  }
  EXPECT_TRUE(std::isnan(sw.largest_feasible_speed_mps));
}

}  // namespace
}  // namespace gs::test
