// The recorder on a file that stops taking bytes (a full disk; here the process's file
// size limit, RLIMIT_FSIZE, with SIGXFSZ ignored, so a write past it fails with EFBIG, or
// /dev/full, where every write fails with ENOSPC): the first failed write is reported at
// once with its errno, nothing more is written, and the file ends at its last complete
// chunk.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "mcap/mcap.hpp"
#include "recording/recorder.hpp"

namespace {

namespace fs = std::filesystem;
using namespace twr;

// Caps this process's file size for the scope of one test.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = SIG_DFL;
  bool ok_ = false;
};

std::vector<std::uint8_t> payload(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> b(n);
  std::uint32_t x = 2463534242U + seed;
  for (auto& v : b) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    v = static_cast<std::uint8_t>(x);
  }
  return b;
}

TEST(RecorderErrors, TheFirstFailedWriteIsReportedAtOnceAndTheFileEndsAtItsLastChunk) {
  const std::string path =
      (fs::temp_directory_path() / ("twr_recorder_errors_" + std::to_string(::getpid()) + ".mcap"))
          .string();
  std::int64_t now = 1'000'000;
  std::uintmax_t good = 0;
  std::string reported;
  {
    FileSizeLimit limit(16 * 1024);
    ASSERT_TRUE(limit.ok());
    recording::Recorder rec(path, {.compression = mcap::Compression::kNone, .chunk_ns = 100'000'000},
                            [&] { return now; });
    for (std::uint8_t k = 0; k < 4; ++k) {  // about 4 kB: one chunk that fits
      rec.record("twr/0/state", "twr::RobotState", payload(1000, k), std::nullopt);
    }
    now += 200'000'000;
    rec.tick();
    good = fs::file_size(path);
    ASSERT_LT(good, 16U * 1024U);
    for (std::uint8_t k = 0; k < 20; ++k) {  // about 20 kB: past the limit
      rec.record("twr/0/state", "twr::RobotState", payload(1000, k), std::nullopt);
    }
    now += 200'000'000;
    ::testing::internal::CaptureStderr();
    rec.tick();
    reported = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(reported.find(path), std::string::npos) << "not reported at once: '" << reported << "'";
    EXPECT_NE(reported.find("(errno 27)"), std::string::npos) << reported;  // EFBIG
    ::testing::internal::CaptureStderr();
    rec.record("twr/0/state", "twr::RobotState", payload(1000, 99), std::nullopt);
    now += 200'000'000;
    rec.tick();
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "reported more than once";
    try {
      rec.close();
      ADD_FAILURE() << "close() did not throw";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("File too large (errno 27)"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(fs::file_size(path), good) << "the file does not end at its last complete chunk";
  const mcap::File f = mcap::read_file(path);
  EXPECT_EQ(f.messages.size(), 4U) << f.cut;
  EXPECT_EQ(f.chunks, 1U) << f.cut;
  std::remove(path.c_str());
}

TEST(RecorderErrors, OnAFullDeviceTheErrorNamesTheFileAndItsErrno) {
  std::int64_t now = 1'000'000;
  recording::Recorder rec("/dev/full", {.compression = mcap::Compression::kNone}, [&] { return now; });
  rec.record("twr/0/state", "twr::RobotState", payload(100, 1), std::nullopt);
  now += 200'000'000;
  ::testing::internal::CaptureStderr();
  rec.tick();
  const std::string reported = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(reported.find("'/dev/full'"), std::string::npos) << "'" << reported << "'";
  EXPECT_NE(reported.find("No space left on device (errno 28)"), std::string::npos) << reported;
  EXPECT_THROW(rec.close(), std::runtime_error);
}

}  // namespace
