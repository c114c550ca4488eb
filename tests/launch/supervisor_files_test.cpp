// The launcher's own writes on a device that takes none (/dev/full: every write fails
// with ENOSPC): a child's log that cannot be written is said on stderr at once, with its
// errno, once, and kept for the summary, which says what the run lost.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "launch/summary.hpp"
#include "launch/supervisor.hpp"

namespace twr::launch {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(SupervisorFiles, ALogThatCannotBeWrittenIsSaidAtOnceWithItsErrno) {
  const fs::path dir = fs::path(::testing::TempDir()) / "twr_supervisor_full_log";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_symlink("/dev/full", dir / "talker.log");  // the log lands on a full device
  ::testing::internal::CaptureStderr();
  {
    Supervisor sup(dir.string(), false);
    sup.start({"talker", {"/bin/sh", "-c", "echo one; echo two; echo last words"}});
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    bool ended = false;
    while (!ended && std::chrono::steady_clock::now() < end) {
      for (const std::string& n : sup.poll(20)) ended |= n == "talker";
    }
    ASSERT_TRUE(ended);
    ASSERT_EQ(sup.log_failures().size(), 1U);
    EXPECT_THAT(sup.log_failures()[0], HasSubstr("talker's output from then on is not in it"));
    EXPECT_EQ(sup.last_line_of("talker"), "last words");  // the lines still reach the launcher
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string said =
      "writing '" + (dir / "talker.log").string() + "' failed: No space left on device (errno 28)";
  EXPECT_THAT(err, HasSubstr(said));
  EXPECT_EQ(err.find(said), err.rfind(said)) << "said more than once: " << err;
  fs::remove_all(dir);
}

TEST(SummaryFiles, WhatTheRunLostIsInTheJsonAndTheTable) {
  const fs::path dir = fs::path(::testing::TempDir()) / "twr_summary_lost";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "world.csv") << "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e\n0,0,,0,0,0,1,0,,,\n";
  SummaryInputs in{(dir / "world.csv").string(), (dir / "monitor.json").string()};
  in.lost = {"world exited with status 1 (last said: twr-sim: error: --record: writing 'w.csv' "
             "failed at t = 0.9 s: No space left on device (errno 28))"};
  const Summary s = summarize(in);
  const nlohmann::json j = nlohmann::json::parse(s.json);
  ASSERT_TRUE(j.contains("lost"));
  EXPECT_EQ(j["lost"][0], in.lost[0]);
  EXPECT_THAT(s.table, HasSubstr("lost: " + in.lost[0]));
  EXPECT_FALSE(nlohmann::json::parse(summarize({in.recording, in.monitor_json}).json).contains("lost"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twr::launch
