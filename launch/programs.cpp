#include "launch/programs.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace twr::launch {
namespace fs = std::filesystem;

namespace {

bool runnable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

fs::path self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : self;
}

bool runs_from(const fs::path& build_dir) {
  const fs::path self = self_executable();
  if (self.empty() || build_dir.empty()) return false;
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(build_dir, ec);
  if (ec) return false;
  const fs::path rel = self.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

std::string find_program(const std::string& name, const std::string& built_at) {
  std::ostringstream looked;
  const fs::path self = self_executable();
  if (!self.empty()) {
    const fs::path sibling = self.parent_path() / name;
    if (runnable(sibling)) return sibling.string();
    looked << " " << sibling.string() << ",";
  }
  if (!built_at.empty() && runs_from(TWR_BUILD_DIR)) {
    if (runnable(built_at)) return built_at;
    looked << " " << built_at << ",";
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (runnable(candidate)) return fs::absolute(candidate).string();
  }
  looked << " PATH";
  throw std::runtime_error(name + " not found (looked in" + looked.str() + ")");
}

}  // namespace twr::launch
