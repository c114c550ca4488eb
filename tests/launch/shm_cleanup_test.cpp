// The launcher's removal of shared-memory files a killed child left (launch/shm_cleanup):
// never a file another convoy makes while the removal runs, never one a process the scan
// cannot see (another PID namespace) holds locked. A directory of the test's own stands
// for /dev/shm.
#include "launch/shm_cleanup.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace twr::launch {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("twr_shm_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void touch(const fs::path& p) { std::ofstream(p) << "segment\n"; }

// Another convoy of the same user makes a segment while the in-use scan runs (after the
// scan has passed its process): the removal lists the files before it scans, so the new
// one is not among those it may remove. A file of the killed child, there before the
// scan and used by nothing, is removed.
TEST(ShmCleanup, ASegmentMadeDuringTheScanIsKept) {
  const fs::path dir = fresh_dir("race");
  touch(dir / "fastrtps_old_segment");
  touch(dir / "fastrtps_port7411");
  const std::set<std::string> before{"fastrtps_port7411"};
  ShmScan scan;
  scan.dir = dir;
  scan.in_use = [&] {
    touch(dir / "fast_datasharing_01.0f.other.convoy");  // made by another convoy meanwhile
    return std::set<std::string>{};
  };
  EXPECT_EQ(remove_orphaned_segments(before, scan), 1);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_old_segment"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7411")) << "there before the run";
  EXPECT_TRUE(fs::exists(dir / "fast_datasharing_01.0f.other.convoy"))
      << "a segment made during the scan was removed";
  fs::remove_all(dir);
}

// A process in another PID namespace is in no /proc/<pid> the scan reads, but the lock it
// holds on a segment's lock file (Fast DDS holds one on <segment>_el while the segment is
// alive) shows in /proc/locks: neither the segment nor its lock files are removed.
TEST(ShmCleanup, ASegmentWhoseLockIsHeldIsKept) {
  const fs::path dir = fresh_dir("locked");
  touch(dir / "fastrtps_0123456789abcdef");
  touch(dir / "fastrtps_0123456789abcdef_el");
  touch(dir / "fastrtps_dead_segment");
  touch(dir / "fastrtps_dead_segment_el");
  const int fd = ::open((dir / "fastrtps_0123456789abcdef_el").c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  ShmScan scan;
  scan.dir = dir;
  scan.in_use = [] { return std::set<std::string>{}; };  // its holder is not seen
  EXPECT_EQ(remove_orphaned_segments({}, scan), 2);
  EXPECT_TRUE(fs::exists(dir / "fastrtps_0123456789abcdef")) << "a locked segment was removed";
  EXPECT_TRUE(fs::exists(dir / "fastrtps_0123456789abcdef_el")) << "a held lock file was removed";
  EXPECT_FALSE(fs::exists(dir / "fastrtps_dead_segment"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_dead_segment_el"));
  ::close(fd);
  fs::remove_all(dir);
}

// A data-sharing file has no lock: one that a process in another PID namespace made
// (its pid, 0x3039 = 12345, is no child of this run) is kept; one that a dead child made
// (pid 0x30b8 = 12472, in bytes 4 and 5 of the GUID prefix) is removed.
TEST(ShmCleanup, ADataSharingFileIsRemovedOnlyWhenItsOwnerIsKnownDead) {
  const fs::path dir = fresh_dir("owner");
  const std::string other = "fast_datasharing_01.0f.7f.01.39.30.e6.a6.00.00.00.00_0.0.3.3";
  const std::string dead = "fast_datasharing_01.0f.7f.01.b8.30.e6.a6.00.00.00.00_0.0.3.3";
  const std::string odd = "fast_datasharing_not.a.guid";
  for (const auto& n : {other, dead, odd}) touch(dir / n);
  ShmScan scan;
  scan.dir = dir;
  scan.in_use = [] { return std::set<std::string>{}; };  // the other's owner is not seen
  scan.owner_dead = [](std::uint16_t pid) { return pid == 12472; };
  EXPECT_EQ(remove_orphaned_segments({}, scan), 1);
  EXPECT_TRUE(fs::exists(dir / other)) << "a file of a process not known dead was removed";
  EXPECT_FALSE(fs::exists(dir / dead));
  EXPECT_TRUE(fs::exists(dir / odd)) << "a file whose owner cannot be read was removed";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twr::launch
