// The launcher's checked writes of its own files (launch/files.hpp) on a device that takes
// nothing (/dev/full: ENOSPC) and on a file past the process's size limit (EFBIG).
#include "launch/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>

namespace twr::launch {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(LauncherFiles, AWriteToAFullDeviceNamesTheFileAndTheErrno) {
  EXPECT_EQ(write_whole_file("/dev/full", "{}\n"),
            "writing '/dev/full' failed: No space left on device (errno 28)");
  EXPECT_TRUE(fs::exists("/dev/full")) << "a device is never removed";
  EXPECT_THAT(write_whole_file("/nonexistent-dir/summary.json", "{}"),
              HasSubstr("cannot open '/nonexistent-dir/summary.json' for writing: No such file"));
}

TEST(LauncherFiles, AFileNotWrittenWholeIsRemovedAndOneWrittenWholeStays) {
  const fs::path path =
      fs::temp_directory_path() / ("twr_launcher_files_" + std::to_string(::getpid()) + ".json");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string big = write_whole_file(path.string(), std::string(5000, 'x'));
  const std::string fits = write_whole_file(path.string() + ".small", std::string(500, 'x'));
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, handler);
  EXPECT_EQ(big, "writing '" + path.string() + "' failed: File too large (errno 27)");
  EXPECT_FALSE(fs::exists(path)) << "a cut file was left";
  EXPECT_EQ(fits, "");
  EXPECT_EQ(fs::file_size(path.string() + ".small"), 500U);
  fs::remove(path.string() + ".small");
}

}  // namespace
}  // namespace twr::launch
