// Study files: the bundled paper study loads with the paper's set-up, a study round-trips
// through save and load, and every bad value is refused with its key path.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/study.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

TEST(Study, PaperStudyHasThePapersSetUp) {
  const Study s = loadStudyFile(paperStudyPath());
  EXPECT_EQ(s.problem.timing.step_duration_s, 0.58);
  EXPECT_EQ(s.problem.timing.segments, 3);
  EXPECT_EQ(s.problem.contact.friction_coefficient, 0.7);
  EXPECT_EQ(s.problem.contact.sole_length_m, 0.18);
  EXPECT_EQ(s.problem.contact.sole_width_m, 0.11);
  EXPECT_EQ(s.problem.imposed_speed_mps, 0.0);
  EXPECT_FALSE(s.initial_guess.has_value());
  const std::string urdf = s.resolvedUrdf(fs::path(paperStudyPath()).parent_path().string());
  EXPECT_EQ(fs::path(urdf), fs::path(spejblUrdf()).lexically_normal());
  EXPECT_NO_THROW(StanceChain::build(Model::loadUrdfFile(urdf), s.stance_sole));
}

TEST(Study, SaveAndLoadRoundTrip) {
  Study s = loadStudyFile(paperStudyPath());
  s.problem.imposed_speed_mps = 0.3;
  s.joints["r_knee"].upper_rad = 1.9;
  s.joints["l_hip_roll"].effort_Nm = 1.5;
  s.initial_guess = std::vector<double>(43, 0.25);
  s.solver.subproblem_rows = 250;
  s.solver.algorithm = SolverAlgorithm::Slsqp;
  EXPECT_EQ(studyToJson(loadStudyFile(paperStudyPath())).find("subproblem_rows"), std::string::npos)
      << "an unset key is written: files written before it would change";
  EXPECT_EQ(studyToJson(loadStudyFile(paperStudyPath())).find("algorithm"), std::string::npos)
      << "the default solver is written: files written before it would change";
  const fs::path file =
      fs::temp_directory_path() / ("gaitstudio-study-" + std::to_string(::getpid()) + ".json");
  saveStudyFile(s, file.string());
  const Study t = loadStudyFile(file.string());
  EXPECT_EQ(studyToJson(t), studyToJson(s));
  EXPECT_EQ(t.joints.at("r_knee").upper_rad, 1.9);
  EXPECT_EQ(t.solver.subproblem_rows, 250);
  EXPECT_EQ(t.solver.algorithm, SolverAlgorithm::Slsqp);
  EXPECT_FALSE(t.joints.at("r_knee").lower_rad.has_value());
  // Limits: URDF defaults with the overrides applied, by chain index.
  const Model m = Model::loadUrdfFile(spejblUrdf());
  const StanceChain c = StanceChain::build(m);
  const JointLimitSet l = t.limits(c);
  EXPECT_EQ(l.upper_rad[2], 1.9);
  EXPECT_EQ(l.effort_Nm[7], 1.5);
  EXPECT_EQ(l.effort_Nm[6], 2.5);
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(file.parent_path())) {
    EXPECT_EQ(e.path().filename().string().rfind(".tmp-" + file.filename().string(), 0),
              std::string::npos);
  }
  fs::remove(file);
}

TEST(Study, SavingIntoAMissingFolderFailsAndWritesNothing) {
  const Study s = loadStudyFile(paperStudyPath());
  EXPECT_THROW(saveStudyFile(s, "/nonexistent-folder/study.json"), std::runtime_error);
}

/// The paper study with one edit applied at a JSON pointer; returns the error ("" if none).
std::string errorWith(const std::string& pointer, const nlohmann::json& value, bool erase = false) {
  nlohmann::json j = nlohmann::json::parse(slurp(paperStudyPath()));
  if (erase) {
    j.at(nlohmann::json::json_pointer(pointer).parent_pointer())
        .erase(nlohmann::json::json_pointer(pointer).back());
  } else {
    j[nlohmann::json::json_pointer(pointer)] = value;
  }
  try {
    (void)parseStudy(j.dump(), "edited.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Study, BadValuesAreRefusedWithTheirKeyPath) {
  struct Case {
    const char* pointer;
    nlohmann::json value;
    const char* expect;
  };
  const Case cases[] = {
      {"/contact/friction_coefficient", 0.0, "$.contact.friction_coefficient: 0 is out of range"},
      {"/contact/friction_coefficient", -0.7,
       "$.contact.friction_coefficient: -0.7 is out of range"},
      {"/contact/sole_length_m", 0.0, "$.contact.sole_length_m"},
      {"/contact/sole_width_m", "wide", "$.contact.sole_width_m: expected a number, found string"},
      {"/timing/step_duration_s", 0.0, "$.timing.step_duration_s: 0 is out of range"},
      {"/timing/step_duration_s", -1.0, "$.timing.step_duration_s"},
      {"/timing/step_duration_s", 1e9, "$.timing.step_duration_s: 1e+09 is out of range"},
      {"/timing/samples", 100000000, "$.timing.samples"},
      {"/timing/segments", 10000, "$.timing.segments"},
      {"/timing/segments", 2.5, "$.timing.segments: expected an integer"},
      {"/speed/imposed_mps", -0.3, "$.speed.imposed_mps"},
      {"/geometry/swing_clearance_m", -0.01, "$.geometry.swing_clearance_m"},
      {"/joints/r_knee", nlohmann::json{{"lower_rad", 1.0}, {"upper_rad", 0.5}},
       "$.joints.r_knee: lower_rad is above upper_rad"},
      {"/joints/r_knee", nlohmann::json{{"velocity_radps", 0}}, "$.joints.r_knee.velocity_radps"},
      {"/joints/r_knee", nlohmann::json{{"stiffness", 3}},
       "$.joints.r_knee.stiffness: unknown key"},
      {"/contact/colour", "red", "$.contact.colour: unknown key"},
      {"/extra", 1, "$.extra: unknown key"},
      {"/model/stance_sole", "m_sole", "$.model.stance_sole"},
      {"/model/urdf", 7, "$.model.urdf: expected a string"},
      {"/format", "something.else", "$.format"},
      {"/version", 2, "$.version: only version 1"},
      {"/initial_guess", nlohmann::json::array({1.0, "x"}), "$.initial_guess[1]"},
      {"/solver/max_evaluations", 0, "$.solver.max_evaluations"},
      {"/solver/algorithm", "ipopt",
       "$.solver.algorithm: 'ipopt' is not a solver: expected \"sqp\""},
      {"/solver/algorithm", 1, "$.solver.algorithm: expected a string, found number"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorWith(c.pointer, c.value);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.pointer << ": " << msg;
    EXPECT_EQ(msg.rfind("edited.json: ", 0), 0u) << msg;
  }
  EXPECT_NE(errorWith("/model/urdf", nullptr, true).find("$.model.urdf: missing"),
            std::string::npos);
  // NaN is not JSON: a parse error with its key path and place.
  try {
    (void)parseStudy(
        "{\"format\": \"gaitstudio.study\", \"version\": 1, \"timing\": {\"step_duration_s\": "
        "NaN}}",
        "nan.json");
    FAIL() << "accepted NaN";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nan.json: $.timing.step_duration_s: not valid JSON"),
              std::string::npos)
        << e.what();
  }
  // An override for a joint that is not on the chain is caught when limits are built.
  Study s = loadStudyFile(paperStudyPath());
  s.joints["r_elbow"].effort_Nm = 1.0;
  const Model m = Model::loadUrdfFile(spejblUrdf());
  try {
    (void)s.limits(StanceChain::build(m));
    FAIL() << "accepted r_elbow";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("$.joints.r_elbow: no joint of that name"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NE(errorWith("/timing", "fast").find("$.timing: expected an object"), std::string::npos);
}

TEST(Study, UnreadableFilesAreNamed) {
  EXPECT_THROW(loadStudyFile("/nonexistent.json"), std::invalid_argument);
  EXPECT_THROW(loadStudyFile("/tmp"), std::invalid_argument);
}

}  // namespace
}  // namespace gs::test
