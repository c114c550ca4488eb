#include "launch/shm_cleanup.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace twr::launch {
namespace fs = std::filesystem;

namespace {

bool is_fastdds(const std::string& n) {
  return n.rfind("fastrtps_", 0) == 0 || n.rfind("fast_datasharing_", 0) == 0 ||
         n.rfind("sem.fastrtps_", 0) == 0;
}

}  // namespace

std::set<std::string> shm_in_use() {
  std::set<std::string> used;
  const std::string prefix = "/dev/shm/";
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      const std::string target = fs::read_symlink(fd.path(), link_ec).string();
      if (!link_ec && target.rfind(prefix, 0) == 0) used.insert(target.substr(prefix.size()));
    }
    std::ifstream maps(proc.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(prefix);
      if (at != std::string::npos) {
        std::string name = line.substr(at + prefix.size());
        if (const auto sp = name.find(' '); sp != std::string::npos) name.resize(sp);
        used.insert(name);
      }
    }
  }
  return used;
}

std::set<std::string> fastdds_shm_entries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const std::string n = e.path().filename().string();
    if (is_fastdds(n)) out.insert(n);
  }
  return out;
}

int remove_orphaned_segments(const std::set<std::string>& before) {
  const std::set<std::string> used = shm_in_use();
  int removed = 0;
  for (const std::string& n : fastdds_shm_entries()) {
    if (before.count(n) || used.count(n)) continue;
    std::error_code ec;
    if (fs::remove(fs::path("/dev/shm") / n, ec)) ++removed;
  }
  return removed;
}

}  // namespace twr::launch
