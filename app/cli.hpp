#pragma once
// gaitstudio-cli's commands, one file each, over the engine.

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
class Validator;
}  // namespace CLI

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

/// A mistake in the command line found after parsing (a bad --speeds range, say); main prints
/// it on one line with where the command's help is, and exits 2.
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

/// `--package-path DIR`, one folder per occurrence, repeatable, appended to `into`.
void addPackagePathOption(CLI::App& command, std::vector<std::string>& into);
/// A string option's value may not be empty (so that an empty string means "not given").
void refuseEmpty(CLI::App& command);
/// For an integer option, before its range check: the value is written in base 10 (CLI11
/// alone reads 010 as 8 and takes 0x2); leading zeros are dropped.
CLI::Validator decimalInteger();

/// The biped analysis as text (inspect, init): trunk, free base, legs with each joint's
/// class and axis, soles, locked joints, symmetry, warnings.
void printBiped(const gs::BipedReport& b, const gs::SymmetryReport& sym);

/// A subcommand: each add* registers it and its options on `cli` (CLI11: generated --help,
/// checks, one error style) and returns it with what runs it once the command line has
/// parsed. The parsed options live in `run`, which must outlive the parse.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};
Command addInspect(CLI::App& cli);
Command addInit(CLI::App& cli);
Command addOptimize(CLI::App& cli);
Command addSweep(CLI::App& cli);
Command addMap(CLI::App& cli);
Command addExport(CLI::App& cli);
Command addMerge(CLI::App& cli);
/// simulate and export-mjcf (app/cli_simulate.cpp; refused in a build without MuJoCo).
Command addSimulate(CLI::App& cli);
Command addExportMjcf(CLI::App& cli);

/// map --emit-slurm (app/cli_shard.cpp): writes the Slurm job scripts for `shards` shards of
/// the map `map_args` describes (its options, paths absolute) to `dir` and says how to submit
/// them; returns the exit status.
int emitSlurmScripts(const std::vector<std::string>& map_args, int shards, int cpus_per_task,
                     const std::string& dir, const std::string& study_name);

/// "wrote N files to DIR:" and their names (relative to DIR), wrapped, on stdout: every file
/// a command wrote, named at its end.
void printWritten(const std::string& dir, const std::vector<std::string>& paths);

}  // namespace gs::cli
