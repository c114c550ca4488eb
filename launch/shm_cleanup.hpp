#pragma once
// Fast DDS shared-memory files a killed process leaves in /dev/shm.

#include <set>
#include <string>

namespace twr::launch {

/// Names in /dev/shm that Fast DDS makes: fastrtps_*, fast_datasharing_*, sem.fastrtps_*.
std::set<std::string> fastdds_shm_entries();

/// Every /dev/shm name that some process has open or mapped (from /proc/<pid>/fd and
/// /proc/<pid>/maps).
std::set<std::string> shm_in_use();

/// Removes the entries that are not in `before` and that no process has open or mapped
/// (scanned from /proc/<pid>/fd and /proc/<pid>/maps): what this run's killed children
/// left, never a live participant's. Returns how many it removed.
int remove_orphaned_segments(const std::set<std::string>& before);

}  // namespace twr::launch
