#pragma once
// Reading a whole text file the program was given (a result or sweep file), with the
// checks every reader needs: it must be a regular file, no larger than a cap.

#include <cstdint>
#include <string>

namespace gs {

/// The bytes of `path`. Throws std::invalid_argument naming it: "no such <kind> file", "not a
/// regular file", "larger than <max_mib> MiB", "cannot read the <kind> file".
std::string readTextFile(const std::string& path, std::uintmax_t max_mib, const std::string& kind);

}  // namespace gs
