// The pieces under the CLI's files: atomic group writes (all or nothing, no temporaries
// left), the speed grid parser, a prepared study's limits reaching the solver's bounds, and
// refusals of result files that cannot warm-start a study.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/sweep.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;

class ResultIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gaitstudio-io-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  size_t entries() {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  Study paperStudy() {
    Study s = loadStudyFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json");
    s.urdf_path = spejblUrdf();
    return s;
  }
  fs::path dir_;
};

TEST_F(ResultIo, GroupWritesAreAllOrNothing) {
  writeFileAtomically((dir_ / "a.txt").string(), "old a");
  // The second file's folder does not exist: nothing is replaced, no temporary is left.
  EXPECT_THROW(writeFilesAtomically(
                   {{(dir_ / "a.txt").string(), "new a"}, {(dir_ / "no" / "b.txt").string(), "b"}}),
               std::runtime_error);
  EXPECT_EQ(read(dir_ / "a.txt"), "old a");
  EXPECT_EQ(entries(), 1u);
  // Replacing works, and leaves exactly the targets.
  writeFilesAtomically({{(dir_ / "a.txt").string(), "new a"},
                        {(dir_ / "b.txt").string(), std::string(1 << 20, 'x')}});
  EXPECT_EQ(read(dir_ / "a.txt"), "new a");
  EXPECT_EQ(fs::file_size(dir_ / "b.txt"), 1u << 20);
  EXPECT_EQ(entries(), 2u);
  // A target that is a folder, or a target named twice, is refused before anything is written
  // or replaced: the message names it, no temporary is left.
  fs::create_directories(dir_ / "c.txt");
  for (const auto& group : std::vector<std::vector<std::pair<std::string, std::string>>>{
           {{(dir_ / "a.txt").string(), "newer a"}, {(dir_ / "c.txt").string(), "c"}},
           {{(dir_ / "a.txt").string(), "newer a"}, {(dir_ / "." / "a.txt").string(), "again"}}}) {
    try {
      writeFilesAtomically(group);
      ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(group[1].first), std::string::npos) << e.what();
    }
    EXPECT_EQ(read(dir_ / "a.txt"), "new a");
    EXPECT_EQ(entries(), 3u);
  }
}

TEST_F(ResultIo, SpeedGrid) {
  const auto v = parseSpeedRange("0.10:0.40:0.02");
  ASSERT_EQ(v.size(), 16u);
  EXPECT_EQ(v.front(), 0.10);
  EXPECT_NEAR(v.back(), 0.40, 1e-15);
  EXPECT_EQ(parseSpeedRange("0.3:0.3:0.1").size(), 1u);
  for (const char* bad :
       {"", "0.1:0.2", "0.1:0.2:0.1:0.1", "x:0.2:0.1", "0.1:0.2:0", "0.2:0.1:0.1", "0:0.2:0.1",
        "0.1:0.2:-0.1", "0.1:nan:0.1", "0.1:0.2:1e-9", "0.1 :0.2:0.1"}) {
    EXPECT_THROW(parseSpeedRange(bad), std::invalid_argument) << bad;
  }
}

TEST_F(ResultIo, StudyLimitsReachTheSolversBounds) {
  Study s = paperStudy();
  s.joints["r_knee"].velocity_radps = 3.0;
  s.joints["l_hip_pitch"].upper_rad = 0.25;
  const auto p = PreparedStudy::prepare(s, dir_.string());
  const ParameterBounds b = defaultParameterBounds(p->chain(), p->problem());
  const int n = s.problem.timing.segments;
  EXPECT_EQ(b.upper[12 * (n - 1) + 2], 3.0);  // qd(T_s) of r_knee (chain index 2)
  EXPECT_EQ(b.lower[12 * (n - 1) + 2], -3.0);
  for (int m = 0; m < n - 1; ++m)
    EXPECT_EQ(b.upper[12 * m + 8], 0.25);  // l_hip_pitch (chain index 8)
  EXPECT_EQ(p->limits().velocity_radps[2], 3.0);
  EXPECT_TRUE(fs::path(p->urdfPath()).is_absolute());
}

TEST_F(ResultIo, ResultsThatCannotWarmStartAreRefusedByName) {
  const auto p = PreparedStudy::prepare(paperStudy(), dir_.string());
  auto refuse = [&](const std::string& text, const std::string& expect) {
    const fs::path f = dir_ / "r.json";
    std::ofstream(f) << text;
    try {
      warmStartFromResult(*p, f.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("r.json"), std::string::npos) << e.what();
    }
  };
  const std::string joints =
      R"("joints": ["r_ankle_roll","r_ankle_pitch","r_knee","r_hip_pitch","r_hip_roll","r_hip_yaw",)"
      R"("l_hip_yaw","l_hip_roll","l_hip_pitch","l_knee","l_ankle_pitch","l_ankle_roll"])";
  std::string params = "[";
  for (int i = 0; i < 43; ++i) params += (i ? ",0.1" : "0.1");
  params += "]";
  refuse("not json", "not valid JSON");
  refuse(R"({"format": "gaitstudio.study", "version": 1})", "$.format");
  refuse(R"({"format": "gaitstudio.result", "version": 2})", "$.version");
  refuse(R"({"format": "gaitstudio.result", "version": 1, "solution": {}})",
         "$.solution.parameters");
  refuse(R"({"format": "gaitstudio.result", "version": 1, "solution": {"parameters": [1, "x"]}})",
         "$.solution.parameters[1]");
  refuse(
      R"({"format": "gaitstudio.result", "version": 1, "solution": {"parameters": )" + params +
          R"(}, "model": {"joints": ["a"], "stance_sole": "r_sole"}, "study": {"timing": {"segments": 3}}})",
      "$.model.joints");
  refuse(R"({"format": "gaitstudio.result", "version": 1, "solution": {"parameters": )" + params +
             R"(}, "model": {)" + joints +
             R"(, "stance_sole": "l_sole"}, "study": {"timing": {"segments": 3}}})",
         "$.model.stance_sole");
  refuse(R"({"format": "gaitstudio.result", "version": 1, "solution": {"parameters": )" + params +
             R"(}, "model": {)" + joints +
             R"(, "stance_sole": "r_sole"}, "study": {"timing": {"segments": 4}}})",
         "$.study.timing.segments");
  refuse(
      R"({"format": "gaitstudio.result", "version": 1, "solution": {"parameters": [1, 2]}, "model": {)" +
          joints + R"(, "stance_sole": "r_sole"}, "study": {"timing": {"segments": 3}}})",
      "2 parameters");
  // And the good case: the parameters come back as written.
  const fs::path f = dir_ / "ok.json";
  std::ofstream(f)
      << R"({"format": "gaitstudio.result", "version": 1, "solution": {"parameters": )" + params +
             R"(}, "model": {)" + joints +
             R"(, "stance_sole": "r_sole"}, "study": {"timing": {"segments": 3}}})";
  const Eigen::VectorXd P = warmStartFromResult(*p, f.string());
  ASSERT_EQ(P.size(), 43);
  EXPECT_EQ(P[42], 0.1);
}

TEST_F(ResultIo, EveryBundledStudyPrepares) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies")) {
    if (e.path().extension() != ".json") continue;
    const auto p = PreparedStudy::loadFile(e.path().string());
    EXPECT_EQ(p->startingPoint().size(), p->parameterCount()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 2);
}

}  // namespace
}  // namespace gs::test
