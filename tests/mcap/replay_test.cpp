// twr-replay's arithmetic on hostile recordings (no DDS): log times and stamps of any
// value, topic names of any length; and the CDR deserializer on a buffer above 4 GiB.
#include "recording/replay.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <string>

#include "comm/cdr.hpp"

namespace {

using namespace twr;
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
constexpr std::uint64_t kUMax = std::numeric_limits<std::uint64_t>::max();

TEST(ReplayPace, DueTimesScaleByTheRateAndSaturate) {
  EXPECT_EQ(recording::due_ns(100, 1000, 3000, 2.0), 1100);
  EXPECT_EQ(recording::due_ns(100, 1000, 1000, 0.01), 100);
  // A log time 2^64 - 1 ns after the first, and 2^62 ns at a hundredth of the pace: due
  // at the end of the clock, not before the replay's start.
  EXPECT_EQ(recording::due_ns(0, 0, kUMax, 1.0), kMax);
  EXPECT_EQ(recording::due_ns(1'000'000'000, 0, std::uint64_t{1} << 62, 0.01), kMax);
  EXPECT_EQ(recording::due_ns(kMax - 10, 0, 1000, 1.0), kMax);
  // Later log times are never due earlier.
  std::int64_t last = kMin;
  for (std::uint64_t log = 1; log != 0 && log < kUMax / 2; log *= 3) {
    const std::int64_t due = recording::due_ns(5'000'000'000, 1, log, 0.5);
    EXPECT_GE(due, last) << log;
    last = due;
  }
}

TEST(ReplayPace, StampsOfAnyValueMapWithoutOverflow) {
  EXPECT_EQ(recording::restamp_ns(1000, 500, 700, 2.0), 1100);
  EXPECT_EQ(recording::restamp_ns(1000, 500, 300, 2.0), 900);
  EXPECT_EQ(recording::restamp_ns(0, 1'000'000'000'000'000'000, kMin, 1.0), kMin);
  EXPECT_EQ(recording::restamp_ns(kMax - 10, 0, kMax, 1.0), kMax);
  EXPECT_EQ(recording::restamp_ns(-100, kUMax, kMin, 0.01), kMin);
}

// '*' within one level, in time linear in the topic's length (a name of 1 MB, a pattern of
// stars that matches nothing in the end).
TEST(ReplayTopics, PatternsMatchInTimeLinearInTheNameLength) {
  EXPECT_TRUE(recording::topic_matches("twr/*/state", "twr/12/state"));
  EXPECT_TRUE(recording::topic_matches("twr/*", "twr/roster"));
  EXPECT_TRUE(recording::topic_matches("*a*b", "xaxxb"));
  EXPECT_TRUE(recording::topic_matches("t*", "t"));
  EXPECT_FALSE(recording::topic_matches("twr/*", "twr/1/state"));
  EXPECT_FALSE(recording::topic_matches("*/state", "twr/1/state"));
  EXPECT_FALSE(recording::topic_matches("twr/*/cmd", "twr/1/state"));
  EXPECT_FALSE(recording::topic_matches("a*b", "ab/b"));
  const std::string name(1'000'000, 'a');
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(recording::topic_matches("*b", name));
  EXPECT_FALSE(recording::topic_matches("*a*a*a*a*a*a*b", name));
  EXPECT_TRUE(recording::topic_matches("*a*a*a", name));
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took, std::chrono::milliseconds(500))
      << std::chrono::duration_cast<std::chrono::milliseconds>(took).count() << " ms";
}

// More than 4 GiB of bytes (zero pages, mapped unbacked): refused, none copied.
TEST(CdrSize, DeserializeRefusesMoreBytesThanAPayloadHolds) {
  const std::size_t size = (std::size_t{1} << 32) + 16;
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  twr::RobotState s;
  EXPECT_FALSE(comm::deserialize(std::span(static_cast<const std::uint8_t*>(p), size), s));
  ::munmap(p, size);
}

}  // namespace
