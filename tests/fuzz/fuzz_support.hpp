#pragma once
// Shared by the fuzz targets: a finding is anything but the documented refusal
// (std::invalid_argument). Another exception escaping, or a broken invariant, aborts so that
// libFuzzer records the input.

#include <cstdio>
#include <cstdlib>

namespace gs::fuzz {

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

inline void check(bool ok, const char* what) {
  if (!ok) broken(what);
}

}  // namespace gs::fuzz
