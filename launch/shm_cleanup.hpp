#pragma once
// Fast DDS shared-memory files a killed process leaves in /dev/shm.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>

namespace twr::launch {

/// Names in `dir` that Fast DDS makes: fastrtps_*, fast_datasharing_*, sem.fastrtps_*.
std::set<std::string> fastdds_shm_entries(const std::filesystem::path& dir = "/dev/shm");

/// Every /dev/shm name that some process has open or mapped (from /proc/<pid>/fd and
/// /proc/<pid>/maps).
std::set<std::string> shm_in_use();

/// Where remove_orphaned_segments looks, and how it finds the names in use.
struct ShmScan {
  std::filesystem::path dir = "/dev/shm";
  std::function<std::set<std::string>()> in_use = shm_in_use;
  /// When set, a data-sharing file (fast_datasharing_<GUID prefix>_<entity>, which has no
  /// lock of its own) is removed only if the process that made it is known dead:
  /// owner_dead(p) with p the low 16 bits of its pid, which Fast DDS writes into bytes 4
  /// and 5 (little-endian) of the GUID prefix. A file of a process the scan cannot see (in
  /// another PID namespace) is then kept. Unset: the scan and the locks alone decide.
  std::function<bool(std::uint16_t)> owner_dead = {};
};

/// Removes the entries that are not in `before` and that no process has open or mapped
/// (scanned from /proc/<pid>/fd and /proc/<pid>/maps): what this run's killed children
/// left, never a live participant's. The entries are listed before the scan, so one made
/// while it runs (another convoy's) is kept; a segment any of whose files (the segment,
/// <segment>_el, <segment>_sl, sem.<segment>_mutex) some process holds a lock on
/// (/proc/locks, which shows the holders of every PID namespace) is kept with all its
/// files. Returns how many it removed.
int remove_orphaned_segments(const std::set<std::string>& before, const ShmScan& scan = {});

}  // namespace twr::launch
