// gaitstudio-cli: the headless front end over the engine. Subcommands init, inspect, optimize,
// sweep, export; `gaitstudio-cli --help` and `gaitstudio-cli COMMAND --help` list their options
// (parsed by CLI11). Exit status: see cli.hpp (0 success, 1 not converged, 2 bad input or
// usage; init: 0 the study is ready to solve, 1 it was written but needs leg limits set, 2 bad
// input).

#include <csignal>
#include <filesystem>
#include <sstream>

#include <unistd.h>
#include <cstdlib>
#include <iostream>

#include <CLI/CLI.hpp>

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

void addPackagePathOption(CLI::App& command, std::vector<std::string>& into) {
  command
      .add_option("--package-path", into,
                  "Where package://NAME/... meshes are looked for (NAME or its parent), after "
                  "the study's package_paths; repeatable")
      ->type_name("DIR")
      ->expected(1)
      ->allow_extra_args(false)  // `--package-path a b`: b is not a second folder
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void refuseEmpty(CLI::App& command) {
  for (CLI::Option* o : command.get_options()) {
    if (o->get_type_size() == 0 || o->get_name() == "--help") continue;  // flags
    o->check(CLI::Validator(
        [](std::string& value) {
          return value.empty() ? std::string("an empty value (give a path or leave the option out)")
                               : std::string();
        },
        "", "non-empty"));
  }
}

CLI::Validator decimalInteger() {
  return CLI::Validator(
      [](std::string& value) {
        const bool digits =
            !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
        if (!digits) return "'" + value + "' is not a whole number";
        value.erase(0, std::min(value.find_first_not_of('0'), value.size() - 1));
        return std::string();
      },
      "", "base 10");
}

void printWritten(const std::string& dir, const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::printf("wrote %zu file%s to %s:\n", paths.size(), paths.size() == 1 ? "" : "s", dir.c_str());
  std::string line = " ";
  for (const std::string& p : paths) {
    const std::string name = fs::path(p).lexically_relative(dir).string();
    const std::string shown = name.empty() || name.rfind("..", 0) == 0 ? p : name;
    if (line.size() > 1 && line.size() + 1 + shown.size() > 96) {
      std::printf("%s\n", line.c_str());
      line = " ";
    }
    line += " " + shown;
  }
  if (line.size() > 1) std::printf("%s\n", line.c_str());
}

}  // namespace gs::cli

namespace {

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
  CLI::App cli{"Optimal walking gaits of 3D bipeds, headless: the engine of the GaitStudio app.",
               "gaitstudio-cli"};
  cli.set_version_flag("--version", std::string("gaitstudio-cli ") + GAITSTUDIO_VERSION);
  cli.require_subcommand(1, 1);
  // An option given twice: the last one counts (as a wrapper script's later word overrides an
  // earlier one). The subcommands inherit this.
  cli.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cli.get_formatter()->column_width(28);
  const std::vector<Command> commands = {addInit(cli),  addInspect(cli), addOptimize(cli),
                                         addSweep(cli), addMap(cli),     addMerge(cli),
                                         addExport(cli), addSimulate(cli),
                                         addExportMjcf(cli)};
  // After the subcommands: they would inherit it.
  cli.footer(
      "Run 'gaitstudio-cli COMMAND --help' for a command's options.\n"
      "Exit status: 0 success (optimize: converged; init: ready to solve), 1 solved but not\n"
      "converged (init: written but leg limits still to set), 2 bad input or usage, or a failed\n"
      "write (one line on stderr, nothing written). README.md, \"Using the CLI\", has more.\n");
  // Where a mistake's help is: the command's own when one was named.
  auto seeHelp = [&] {
    for (const Command& c : commands) {
      if (c.app->parsed()) return " (see gaitstudio-cli " + c.app->get_name() + " --help)";
    }
    return std::string(" (see gaitstudio-cli --help)");
  };
  // A first word that is neither an option nor a command: say which word.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const Command& c : commands) known = known || c.app->get_name() == argv[1];
    if (!known) {
      std::cerr << "gaitstudio-cli: unknown command '" << oneLine(argv[1])
                << "' (init, inspect, optimize, sweep, map, merge or export; see gaitstudio-cli "
                   "--help)\n";
      return kExitBadInput;
    }
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);  // --help, --version: on stdout, status 0
    std::cerr << "gaitstudio-cli: " << oneLine(e.what()) << seeHelp() << "\n";
    return kExitBadInput;
  }
  try {
    for (const Command& c : commands) {
      if (c.app->parsed()) return c.run();
    }
    throw UsageError("no command given");
  } catch (const UsageError& e) {
    std::cerr << "gaitstudio-cli: " << oneLine(e.what()) << seeHelp() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "gaitstudio-cli: error: " << oneLine(e.what()) << "\n";
    return kExitBadInput;
  }
}
