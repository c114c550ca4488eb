// The monitor's CSV sink, in process (no DDS): what a reader still delivering after the
// end writes, and how often the file reaches the disk.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "monitor/link.hpp"

namespace twr::monitor {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "twr_sample_log_" + name;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

twr::RobotState state(std::uint64_t seq) {
  twr::RobotState s;
  s.id(1);
  s.seq(seq);
  return s;
}

std::size_t rows(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(SampleLog, ASampleAfterCloseIsNotWritten) {
  // A reader that delivers once the log is closed (a listener still running at the end)
  // changes nothing: the file holds what came before the close.
  const std::string path = temp_path("after_close.csv");
  SampleLog log(path);
  log.state(state(1), 10 * kMs);
  log.close();
  log.state(state(2), 20 * kMs);
  twr::VelocityCommand c;
  c.id(1);
  log.command(c, 30 * kMs);
  log.close();                          // twice: nothing more
  EXPECT_EQ(rows(read_all(path)), 2u);  // header and the state of seq 1
}

TEST(SampleLog, RowsReachTheFileAtLeastEvery100MsOfReceiveTime) {
  const std::string path = temp_path("flush.csv");
  SampleLog log(path);
  log.state(state(1), 1000 * kMs);  // the first row: out at once
  EXPECT_EQ(rows(read_all(path)), 2u);
  log.state(state(2), 1050 * kMs);  // 50 ms later: may wait in the buffer
  log.state(state(3), 1101 * kMs);  // 101 ms after the last flush: out
  EXPECT_EQ(rows(read_all(path)), 4u);
  log.close();
}

}  // namespace
}  // namespace twr::monitor
