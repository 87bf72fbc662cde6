// Study files: parseStudy (what loadStudyFile calls on the file's text), the writer's round
// trip, then PreparedStudy::prepare as the CLI and the app do, against the bundled model (the
// study's own URDF path is replaced: the fuzzer must not open arbitrary files).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "io/study.hpp"
#include "run/prepared_study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gs::Study study;
  try {
    study = gs::parseStudy(text, "fuzz.study.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // What we write we must read back, and write again the same.
  const std::string written = gs::studyToJson(study);
  gs::Study back;
  try {
    back = gs::parseStudy(written, "written.study.json");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    gs::fuzz::broken("parseStudy refuses what studyToJson wrote");
  }
  gs::fuzz::check(gs::studyToJson(back) == written, "study round trip changed the study");

  study.urdf_path = GAITSTUDIO_SPEJBL_URDF;
  try {
    const auto prepared = gs::PreparedStudy::prepare(study, "/");
    const Eigen::VectorXd P = prepared->startingPoint();
    gs::fuzz::check(P.size() == prepared->parameterCount(), "starting point of the wrong size");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
