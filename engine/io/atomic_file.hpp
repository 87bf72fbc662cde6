#pragma once
// Writing files so that a reader never sees a partial one: each file is written to a
// temporary in its own folder, flushed, and renamed over the target (rename is atomic on
// POSIX file systems). A group of files is written all-or-nothing as far as the file system
// allows: every temporary is complete before the first rename, and on any failure every
// temporary is removed and no target is touched.

#include <string>
#include <utility>
#include <vector>

namespace gs {

/// (path, content) pairs. Throws std::runtime_error naming the path on failure.
void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

inline void writeFileAtomically(const std::string& path, const std::string& content) {
  writeFilesAtomically({{path, content}});
}

}  // namespace gs
