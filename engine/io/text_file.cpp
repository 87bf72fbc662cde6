#include "io/text_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gs {

namespace fs = std::filesystem;

std::string readTextFile(const std::string& path, std::uintmax_t max_mib, const std::string& kind) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(
        path + (fs::exists(path, ec) ? ": not a regular file" : ": no such " + kind + " file"));
  }
  if (fs::file_size(path, ec) > (max_mib << 20))
    throw std::invalid_argument(path + ": larger than " + std::to_string(max_mib) + " MiB");
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::invalid_argument(path + ": cannot read the " + kind + " file");
  return text.str();
}

}  // namespace gs
