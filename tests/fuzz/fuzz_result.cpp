// result.json as a warm start: parseResultParameters (what readResultParameters calls on the
// file's text), then the fit check against a prepared study (warmStartFromParameters, what
// warmStartFromResult does after reading), as `gaitstudio-cli optimize --warm-start` does.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "io/study.hpp"
#include "run/prepared_study.hpp"
#include "run/result.hpp"

namespace {
const gs::PreparedStudy& paperStudy() {
  static const std::unique_ptr<gs::PreparedStudy> p = [] {
    gs::Study s;
    s.urdf_path = GAITSTUDIO_SPEJBL_URDF;
    return gs::PreparedStudy::prepare(s, "/");
  }();
  return *p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const gs::PreparedStudy& prepared = paperStudy();
  const std::string text(reinterpret_cast<const char*>(data), size);
  gs::ResultParameters r;
  try {
    r = gs::parseResultParameters(text, "fuzz.result.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  gs::fuzz::check(r.parameters.allFinite(), "non-finite parameter accepted");
  try {
    const Eigen::VectorXd P = gs::warmStartFromParameters(prepared, r, "fuzz.result.json");
    gs::fuzz::check(P.size() == prepared.parameterCount(), "warm start of the wrong size");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
