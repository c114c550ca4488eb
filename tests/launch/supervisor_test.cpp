// The launcher's child supervisor and run summary, in process (shell children, no DDS).

#include "launch/supervisor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "launch/summary.hpp"

namespace twr::launch {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("twr_supervisor_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Polls the supervisor until the child's log holds `needle` (bounded).
bool wait_for_line(Supervisor& sup, const fs::path& log, const std::string& needle) {
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < end) {
    sup.poll(20);
    if (read_all(log).find(needle) != std::string::npos) return true;
  }
  return false;
}

TEST(Supervisor, AChildRunsAtItsNicenessAndSaysWhenItCannot) {
  const fs::path dir = fresh_dir("nice");
  Supervisor sup(dir.string(), false);
  // The child prints its niceness + 100 (text its command line, which heads the log, lacks).
  const std::vector<std::string> shell{"/bin/sh", "-c", "n=$(nice); echo \"niceness $((n + 100))\""};
  const auto printed = [](int nice) { return "niceness " + std::to_string(nice + 100); };
  const int base = getpriority(PRIO_PROCESS, 0);
  ChildSpec lower{"lower", shell};
  lower.nice = std::min(base + 5, 19);  // a lower priority needs no privilege
  sup.start(lower);
  ASSERT_TRUE(wait_for_line(sup, dir / "lower.log", printed(lower.nice))) << read_all(dir / "lower.log");
  EXPECT_THAT(read_all(dir / "lower.log"), ::testing::Not(HasSubstr("not set")));
  // A higher priority needs CAP_SYS_NICE (or RLIMIT_NICE): without it the child says so
  // and runs at the launcher's.
  rlimit limit{0, 0};
  const bool unprivileged = geteuid() != 0 && getrlimit(RLIMIT_NICE, &limit) == 0 && limit.rlim_cur == 0;
  ChildSpec higher{"higher", shell};
  higher.nice = -10;
  sup.start(higher);
  if (unprivileged) {
    ASSERT_TRUE(wait_for_line(sup, dir / "higher.log", printed(base))) << read_all(dir / "higher.log");
    EXPECT_THAT(read_all(dir / "higher.log"), HasSubstr("higher: niceness -10 not set (it needs CAP_SYS_NICE)"));
  } else if (geteuid() == 0) {
    EXPECT_TRUE(wait_for_line(sup, dir / "higher.log", printed(-10))) << read_all(dir / "higher.log");
  }
  sup.stop_all(2000ms);
}

TEST(Supervisor, AChildThatCrashesWhileStoppingIsNamedWithItsSignal) {
  const fs::path dir = fresh_dir("crash_on_stop");
  Supervisor sup(dir.string(), false);
  // On SIGTERM it dies by SIGSEGV, as a process writing to a closed sink would.
  sup.start(
      {"crasher",
       {"/bin/sh", "-c", "trap 'kill -SEGV $$' TERM; echo ready; while :; do sleep 0.02; done"}});
  sup.start({"clean",
             {"/bin/sh", "-c", "trap 'exit 143' TERM; echo ready; while :; do sleep 0.02; done"}});
  ASSERT_TRUE(wait_for_line(sup, dir / "crasher.log", "ready"));
  ASSERT_TRUE(wait_for_line(sup, dir / "clean.log", "ready"));
  sup.stop_all(5000ms);
  EXPECT_EQ(sup.exit_of("crasher").signal, SIGSEGV);
  EXPECT_THAT(sup.exit_of("crasher").describe(), HasSubstr("SIGSEGV"));
  EXPECT_THAT(sup.crashed_while_stopping(), ::testing::ElementsAre("crasher"));
}

TEST(Supervisor, AChildKilledAfterTheGraceIsNotACrash) {
  const fs::path dir = fresh_dir("killed");
  Supervisor sup(dir.string(), false);
  sup.start(
      {"stubborn", {"/bin/sh", "-c", "trap '' TERM; echo ready; while :; do sleep 0.02; done"}});
  ASSERT_TRUE(wait_for_line(sup, dir / "stubborn.log", "ready"));
  EXPECT_TRUE(sup.stop_all(200ms));
  EXPECT_EQ(sup.exit_of("stubborn").signal, SIGKILL);
  EXPECT_TRUE(sup.crashed_while_stopping().empty());
}

TEST(Supervisor, AnUnterminatedLineIsWrittenInBoundedPieces) {
  // 200 000 bytes without an end of line, then the child waits: the supervisor keeps at
  // most kMaxLine of it and writes it out in pieces while the child still runs.
  const fs::path dir = fresh_dir("long_line");
  Supervisor sup(dir.string(), false);
  sup.start({"chatty", {"/bin/sh", "-c", "head -c 200000 /dev/zero | tr '\\0' x; exec sleep 30"}});
  const auto end = std::chrono::steady_clock::now() + 20s;
  std::error_code ec;
  while (std::chrono::steady_clock::now() < end && fs::file_size(dir / "chatty.log", ec) < 3 * Supervisor::kMaxLine) {
    sup.poll(20);
  }
  EXPECT_TRUE(sup.running("chatty"));
  EXPECT_GE(fs::file_size(dir / "chatty.log", ec), 3 * Supervisor::kMaxLine);
  sup.stop_all(2000ms);
  std::string log = read_all(dir / "chatty.log");
  // The first line names the command started; the child's output follows.
  ASSERT_EQ(log.rfind("twr-convoy: command: ", 0), 0u) << log.substr(0, 200);
  log.erase(0, log.find('\n') + 1);
  EXPECT_EQ(std::count(log.begin(), log.end(), 'x'), 200000);  // nothing lost
  EXPECT_LE(log.find('\n'), Supervisor::kMaxLine);             // in pieces
}

TEST(Supervisor, ATerminalsLineEndsAreWrittenAsPlainOnes) {
  // A child through `ssh -tt` writes on a remote terminal, which ends its lines with \r\n.
  const fs::path dir = fresh_dir("crlf");
  Supervisor sup(dir.string(), false);
  sup.start({"remote", {"/bin/sh", "-c", "printf 'one\\r\\ntwo\\r\\n\\rthree\\n'"}});
  while (sup.running("remote")) sup.poll(20);
  std::string log = read_all(dir / "remote.log");
  log.erase(0, log.find('\n') + 1);  // the command line
  EXPECT_EQ(log, "one\ntwo\n\rthree\n");  // only a \r that ends a line goes
}

const char* kHeader = "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e";

TEST(Summary, WithoutTheMonitorsReportItSaysSo) {
  const fs::path dir = fresh_dir("summary_no_monitor");
  std::ofstream(dir / "world.csv") << kHeader << "\n0,0,,0,0,0,1,0,,,\n0,1,0,-1,0,0,1,0,0,0,0\n";
  const Summary s = summarize({(dir / "world.csv").string(), (dir / "monitor.json").string()});
  const nlohmann::json j = nlohmann::json::parse(s.json);
  EXPECT_THAT(j.value("monitor_report", ""), HasSubstr("missing"));
  EXPECT_THAT(j.value("monitor_report", ""), HasSubstr((dir / "monitor.json").string()));
  EXPECT_THAT(s.table, HasSubstr("no monitor report"));
}

TEST(Summary, ARecordingWithACutRowIsSummarizedAndSaysSo) {
  const fs::path dir = fresh_dir("summary_cut");
  std::ofstream(dir / "world.csv")
      << kHeader << "\n0,0,,0,0,0,1,0,,,\n0,1,0,-1,0,0,1,0,0,0,0\n0.01,0,,0.0";
  std::ofstream(dir / "monitor.json") << R"({"robots": []})";
  const Summary s = summarize({(dir / "world.csv").string(), (dir / "monitor.json").string()});
  const nlohmann::json j = nlohmann::json::parse(s.json);
  EXPECT_EQ(j["steps"], 1);
  EXPECT_EQ(j["cut_rows"], 1);
  EXPECT_THAT(s.table, HasSubstr("1 row cut"));
  EXPECT_FALSE(j.contains("monitor_report"));
}

}  // namespace
}  // namespace twr::launch
