#include "io/atomic_file.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace gs {
namespace {

namespace fs = std::filesystem;

/// A unique temporary name next to `target` (process id and a counter: threads of one
/// process writing into the same folder never collide).
fs::path temporaryFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return target.parent_path() /
         (".tmp-" + target.filename().string() + "-" + std::to_string(::getpid()) + "-" +
          std::to_string(counter.fetch_add(1)));
}

/// Writes the whole content and fsyncs it; false with errno set on failure.
bool writeAll(const fs::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      errno = e;
      return false;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return false;
  }
  return ::close(fd) == 0;
}

}  // namespace

void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  // Refuse what would fail or clash half-way through the renames, before writing anything.
  for (size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    if (fs::is_directory(files[i].first, ec))
      throw std::runtime_error(files[i].first + ": is a folder, not a file");
    for (size_t j = 0; j < i; ++j) {
      if (fs::path(files[j].first).lexically_normal() ==
          fs::path(files[i].first).lexically_normal()) {
        throw std::runtime_error(files[i].first + ": written twice in one group");
      }
    }
  }
  std::vector<fs::path> temps;
  auto cleanup = [&] {
    std::error_code ec;
    for (const fs::path& t : temps) fs::remove(t, ec);
  };
  for (const auto& [path, content] : files) {
    const fs::path target(path);
    if (target.filename().empty()) {
      cleanup();
      throw std::runtime_error(path + ": not a file name");
    }
    temps.push_back(temporaryFor(target));
    if (!writeAll(temps.back(), content)) {
      const std::string why = std::strerror(errno);
      cleanup();
      throw std::runtime_error(path + ": cannot write (" + why + ")");
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    fs::rename(temps[i], files[i].first, ec);
    if (ec) {
      const std::string why = ec.message();
      // Earlier targets are already replaced (complete files); remove what is left.
      for (size_t j = i; j < temps.size(); ++j) fs::remove(temps[j], ec);
      throw std::runtime_error(files[i].first + ": cannot replace the file (" + why + ")");
    }
  }
  // Make the renames themselves durable: fsync each folder once.
  std::vector<fs::path> folders;
  for (const auto& f : files) {
    fs::path dir = fs::path(f.first).parent_path();
    if (dir.empty()) dir = ".";
    if (std::find(folders.begin(), folders.end(), dir) == folders.end()) folders.push_back(dir);
  }
  for (const fs::path& dir : folders) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
      (void)::fsync(fd);  // best effort: some file systems refuse fsync on folders
      ::close(fd);
    }
  }
}

}  // namespace gs
