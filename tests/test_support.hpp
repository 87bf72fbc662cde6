#pragma once
// Shared helpers for the engine tests: the bundled model's and paper study's paths, reading a
// file whole, and random states.

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>

#include "core/types.hpp"
#include "model/chain.hpp"

namespace gs::test {

inline std::string spejblUrdf() {
  return GAITSTUDIO_SPEJBL_URDF;
}

#ifdef GAITSTUDIO_RESOURCES_DIR
/// The paper's study, resources/studies/spejbl-paper.json.
inline std::string paperStudyPath() {
  return std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json";
}
#endif

/// What `f` throws as std::invalid_argument (the words a user reads), "(accepted)" if it
/// throws nothing.
inline std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

/// A file's bytes, whole ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Random joint positions uniformly inside each joint's range, rates inside the velocity
/// limits, accelerations in ±qdd_max.
struct RandomState {
  Vector12d q, qd, qdd;
};

inline RandomState randomState(const StanceChain& chain, std::mt19937_64& rng,
                               double qdd_max = 30.0) {
  RandomState s;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < kChainJoints; ++i) {
    const JointLimits& l = chain.joints()[i].limits;
    const double lo = l.lower_rad > -1e299 ? l.lower_rad : -3.14159;
    const double hi = l.upper_rad < 1e299 ? l.upper_rad : 3.14159;
    const double v = l.velocity_radps > 0 ? l.velocity_radps : 5.0;
    s.q[i] = lo + (hi - lo) * u(rng);
    s.qd[i] = -v + 2 * v * u(rng);
    s.qdd[i] = -qdd_max + 2 * qdd_max * u(rng);
  }
  return s;
}

}  // namespace gs::test
