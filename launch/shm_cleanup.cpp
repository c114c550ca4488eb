#include "launch/shm_cleanup.hpp"

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <tuple>

namespace twr::launch {
namespace fs = std::filesystem;

namespace {

bool is_fastdds(const std::string& n) {
  return n.rfind("fastrtps_", 0) == 0 || n.rfind("fast_datasharing_", 0) == 0 ||
         n.rfind("sem.fastrtps_", 0) == 0;
}

// The name of the segment a file belongs to: Fast DDS keeps a segment's lock files beside
// it (<segment>_el, <segment>_sl) and its named mutex as sem.<segment>_mutex.
std::string segment_of(std::string n) {
  if (n.rfind("sem.", 0) == 0) n.erase(0, 4);
  for (const char* suffix : {"_el", "_sl", "_mutex"}) {
    const std::string s = suffix;
    if (n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0) {
      n.resize(n.size() - s.size());
      break;
    }
  }
  return n;
}

// The low 16 bits of the pid in a data-sharing file's GUID prefix
// (fast_datasharing_01.0f.H0.H1.P0.P1.R0.R1.00.00.00.00_<entity>); nullopt when the name
// does not hold one.
std::optional<std::uint16_t> datasharing_pid(const std::string& n) {
  const std::string prefix = "fast_datasharing_";
  if (n.rfind(prefix, 0) != 0) return std::nullopt;
  unsigned bytes[6] = {};
  std::size_t at = prefix.size();
  for (unsigned& b : bytes) {
    if (at + 2 > n.size() || !std::isxdigit(static_cast<unsigned char>(n[at])) ||
        !std::isxdigit(static_cast<unsigned char>(n[at + 1])) ||
        (at + 2 < n.size() && n[at + 2] != '.'))
      return std::nullopt;
    b = static_cast<unsigned>(std::stoul(n.substr(at, 2), nullptr, 16));
    at += 3;
  }
  return static_cast<std::uint16_t>(bytes[4] | (bytes[5] << 8));
}

using Inode = std::tuple<unsigned, unsigned, unsigned long long>;  // major, minor, inode

// Every file some process holds a lock on. /proc/locks lists every lock of the host,
// whatever PID namespace its holder is in (which /proc/<pid> shows none of); a field
// reads MAJOR:MINOR:INODE (device numbers in hex).
std::set<Inode> locked_inodes() {
  std::set<Inode> out;
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      unsigned major = 0, minor = 0;
      unsigned long long ino = 0;
      char c1 = 0, c2 = 0;
      std::istringstream f(w);
      if (std::count(w.begin(), w.end(), ':') == 2 && f >> std::hex >> major >> c1 >> minor >> c2 >>
                                                          std::dec >> ino &&
          c1 == ':' && c2 == ':') {
        out.emplace(major, minor, ino);
        break;
      }
    }
  }
  return out;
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

std::set<std::string> fastdds_shm_entries(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (is_fastdds(n)) out.insert(n);
  }
  return out;
}

int remove_orphaned_segments(const std::set<std::string>& before, const ShmScan& scan) {
  // Listed before the scan: a file made while the scan runs (another convoy's) is never a
  // candidate, so no file is removed that the scan could not have seen in use.
  const std::set<std::string> listed = fastdds_shm_entries(scan.dir);
  const std::set<std::string> used = scan.in_use();
  const std::set<Inode> locked = locked_inodes();
  std::set<std::string> held;  // segments one of whose files someone holds locked
  for (const std::string& n : listed) {
    struct stat st {};
    if (::stat((scan.dir / n).c_str(), &st) == 0 &&
        locked.count({major(st.st_dev), minor(st.st_dev), static_cast<unsigned long long>(st.st_ino)}))
      held.insert(segment_of(n));
  }
  int removed = 0;
  for (const std::string& n : listed) {
    if (before.count(n) || used.count(n) || held.count(segment_of(n))) continue;
    if (scan.owner_dead && n.rfind("fast_datasharing_", 0) == 0) {
      const auto pid = datasharing_pid(n);
      if (!pid || !scan.owner_dead(*pid)) continue;  // its owner may live, unseen
    }
    std::error_code ec;
    if (fs::remove(scan.dir / n, ec)) ++removed;
  }
  return removed;
}

}  // namespace twr::launch
