#pragma once
// gaitstudio-cli's commands, one file each, over the engine.

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace gs {
struct BipedReport;
struct SymmetryReport;
}  // namespace gs

namespace gs::cli {

/// Exit statuses: 0 success (optimize: converged), 1 solved but not converged (infeasible,
/// iteration limit, cancelled, failed; results written if any point could be evaluated), 2 bad
/// input or usage, or a failure to write the results (one line on stderr, nothing written).
inline constexpr int kExitNotConverged = 1;
inline constexpr int kExitBadInput = 2;

/// A mistake in the command line; main prints it with the usage.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The bundled SPEJBL URDF and paper study (GAITSTUDIO_MODELS_DIR / GAITSTUDIO_RESOURCES_DIR
/// override the build tree's folders).
std::string defaultUrdf();
std::string defaultStudy();

/// Set by SIGINT / SIGTERM: solves stop at their next evaluation and keep their best point.
std::atomic<bool>& interruptFlag();
void installInterruptHandler();

/// Refuses (std::invalid_argument, as bad input) an output folder that cannot be written:
/// it, or its nearest existing ancestor, must be a writable folder. Creates nothing.
void checkOutputFolder(const std::string& dir);

/// The value after option args[i] (advancing i); throws UsageError if there is none.
const std::string& optionValue(const std::vector<std::string>& args, size_t& i);
/// A positive integer option value.
int positiveInt(const std::string& option, const std::string& text);

/// The biped analysis as text (inspect, init): trunk, free base, legs with each joint's
/// class and axis, soles, locked joints, symmetry, warnings.
void printBiped(const gs::BipedReport& b, const gs::SymmetryReport& sym);

int inspect(const std::vector<std::string>& args);
int init(const std::vector<std::string>& args);
int optimize(const std::vector<std::string>& args);
int sweep(const std::vector<std::string>& args);

}  // namespace gs::cli
