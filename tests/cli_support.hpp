#pragma once
// Running gaitstudio-cli as a user would, from the tests: a scratch folder per test, the
// exit status, standard output and standard error.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "test_support.hpp"

namespace gs::test {

struct CliRun {
  int status;
  std::string out, err;
};

inline void spit(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// Single quotes for /bin/sh.
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("gaitstudio-cli-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  /// Runs `gaitstudio-cli ARGS` (ARGS as shell words) in the scratch folder.
  CliRun run(const std::string& args) { return runProgram(quoted(GAITSTUDIO_CLI) + " " + args); }
  /// Runs a shell command line in the scratch folder.
  CliRun runProgram(const std::string& command_line) {
    const std::string cmd = "cd " + quoted(dir_.string()) + " && " + command_line + " >" +
                            quoted((dir_ / ".out").string()) + " 2>" +
                            quoted((dir_ / ".err").string());
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / ".out"), slurp(dir_ / ".err")};
  }
  std::filesystem::path dir_;
};

}  // namespace gs::test
