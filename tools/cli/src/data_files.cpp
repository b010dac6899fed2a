#include "airtube/cli/data_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace airtube::cli {

namespace {
// Folders above the program to look in: bin/ in an install, build/tools/nodes/ at most in a
// build tree.
constexpr int kLevelsUp = 4;
}  // namespace

std::string dataDir() {
  namespace fs = std::filesystem;
  if (const char* given = std::getenv("AIRTUBE_DATA_DIR"); given != nullptr && *given != '\0') {
    return given;
  }
  std::error_code ec;
  fs::path here = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  here = here.parent_path();
  for (int level = 0; level <= kLevelsUp && !here.empty(); ++level) {
    const fs::path candidate = here / "share" / "airtube";
    if (fs::is_directory(candidate, ec)) return candidate.string();
    if (here == here.root_path()) break;
    here = here.parent_path();
  }
  return {};
}

std::string dataFile(const std::string& relative) {
  const std::string dir = dataDir();
  return dir.empty() ? relative : dir + "/" + relative;
}

}  // namespace airtube::cli
