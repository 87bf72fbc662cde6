// gaitstudio-cli: the headless front end over the engine.
//   gaitstudio-cli init     --urdf PATH [--package-path DIR]... [--out STUDY.json] [--force]
//   gaitstudio-cli inspect  [--urdf PATH | --study FILE] [--package-path DIR]...
//                           [--stance r_sole|l_sole] [--json]
//   gaitstudio-cli optimize [--study FILE] [--package-path DIR]... [--out DIR]
//                           [--warm-start RESULT] [--plots] [--quiet]
//   gaitstudio-cli sweep    --speeds FROM:TO:STEP [--study FILE] [--package-path DIR]...
//                           [--jobs N] [--out DIR] [--refine K] [--refine-points P] [--plots]
//                           [--quiet]
// Exit status: see cli.hpp (0 success, 1 not converged, 2 bad input or usage; init: 0 the
// study is ready to solve, 1 it was written but needs leg limits set, 2 bad input).

#include <csignal>
#include <filesystem>

#include <unistd.h>
#include <cstdlib>
#include <iostream>

#include "cli.hpp"

namespace gs::cli {

std::string defaultUrdf() {
  if (const char* dir = std::getenv("GAITSTUDIO_MODELS_DIR"))
    return std::string(dir) + "/spejbl/spejbl.urdf";
  return GAITSTUDIO_DEFAULT_URDF;
}

std::string defaultStudy() {
  if (const char* dir = std::getenv("GAITSTUDIO_RESOURCES_DIR"))
    return std::string(dir) + "/studies/spejbl-paper.json";
  return GAITSTUDIO_DEFAULT_STUDY;
}

std::atomic<bool>& interruptFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
/// The first signal asks the solve to stop; the handler then steps aside, so a second one
/// ends the program at once (signal() is async-signal-safe).
extern "C" void onInterrupt(int sig) {
  interruptFlag().store(true);
  std::signal(sig, SIG_DFL);
}
}  // namespace

void installInterruptHandler() {
  static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");
  interruptFlag();  // constructed before any signal can arrive
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

void checkOutputFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  while (!p.empty() && !fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p)
    p = p.parent_path();
  if (!fs::is_directory(p, ec))
    throw std::invalid_argument("--out " + dir + ": " + p.string() + " is not a folder");
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw std::invalid_argument("--out " + dir + ": " + p.string() + " is not writable");
}

const std::string& optionValue(const std::vector<std::string>& args, size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

int positiveInt(const std::string& option, const std::string& text) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < 1 || v > 100000)
    throw UsageError(option + " '" + text + "': expected a positive integer");
  return static_cast<int>(v);
}

}  // namespace gs::cli

namespace {

const char* kUsage =
    "usage: gaitstudio-cli init --urdf PATH [--package-path DIR]... [--out STUDY.json] [--force]\n"
    "       gaitstudio-cli inspect [--urdf PATH | --study FILE] [--package-path DIR]... [--stance "
    "r_sole|l_sole]\n"
    "                              [--json]\n"
    "       gaitstudio-cli optimize [--study FILE] [--package-path DIR]... [--out DIR] "
    "[--warm-start RESULT.json]\n"
    "                               [--plots] [--quiet]\n"
    "       gaitstudio-cli sweep --speeds FROM:TO:STEP [--study FILE] [--package-path DIR]... "
    "[--jobs N] [--out DIR]\n"
    "                            [--refine K] [--refine-points P] [--plots] [--quiet]\n"
    "  --package-path  a folder where package://NAME/... mesh URIs are looked for (NAME itself or "
    "its\n"
    "                  parent), after the study's model.package_paths; repeatable\n"
    "  --refine K, --refine-points P  past the last feasible grid speed, K rounds (default 4) "
    "each\n"
    "           solving P speeds (default 2) side by side; P = 1 is bisection\n"
    "  --plots  also write the charts as PNG and SVG next to the results (plot-*.png, plot-*.svg;\n"
    "           docs/file-formats.md); draws offscreen, no display needed";

/// One line, whatever the message holds.
std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gs::cli;
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw UsageError("no command given");
    if (args[0] == "--help" || args[0] == "-h") {
      std::cout << kUsage << "\n";
      return 0;
    }
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "inspect") return inspect(rest);
    if (args[0] == "init") return init(rest);
    if (args[0] == "optimize") return optimize(rest);
    if (args[0] == "sweep") return sweep(rest);
    throw UsageError("unknown command '" + args[0] + "'");
  } catch (const UsageError& e) {
    std::cerr << "gaitstudio-cli: " << oneLine(e.what()) << " (see gaitstudio-cli --help)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "gaitstudio-cli: error: " << oneLine(e.what()) << "\n";
    return kExitBadInput;
  }
}
