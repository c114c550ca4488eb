// Bad input in a live convoy: crafted bad samples are dropped, counted and move no robot;
// two processes claiming one robot id; a follower whose target never comes.

#include <gtest/gtest.h>
#include <signal.h>

#include <array>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class BadInput : public ConvoyTest {};

// Waits until robot `id`'s status says its claim on the id is settled (it keeps the id
// against any other claim from then on); false after `timeout`.
bool claim_settled(std::uint32_t id, std::chrono::milliseconds timeout) {
  comm::Participant p(std::stoi(test_domain()), "twr-test-claim-watch");
  comm::Reader<twr::TrackerStatus> reader(p, comm::status_topic(id), comm::kStatusProfile);
  const auto until = std::chrono::steady_clock::now() + timeout;
  twr::TrackerStatus s;
  while (std::chrono::steady_clock::now() < until) {
    while (reader.take(s)) {
      if (s.claim_settled()) return true;
    }
    std::this_thread::sleep_for(10ms);  // polls the topic; the status decides
  }
  return false;
}

// The injector's "state|command <reason> <n>" lines.
struct Injected {
  std::array<int, 6> states{}, commands{};
};

Injected parse_injected(const std::string& log) {
  Injected out;
  std::istringstream in(log);
  std::string kind;
  std::size_t reason = 0;
  int n = 0;
  while (in >> kind) {
    if ((kind == "state" || kind == "command") && in >> reason >> n && reason < 6) {
      (kind == "state" ? out.states : out.commands)[reason] = n;
    } else {
      in.clear();
      in.ignore(1 << 20, '\n');
    }
  }
  return out;
}

// The counts of one reader (monitor JSON) against what was injected: every reason but the
// seq ones exactly; a same-seq copy can meet a robot that has moved on (then it is a seq
// going back), so those two are judged together.
void expect_counted(const nlohmann::json& drops, const std::array<int, 6>& sent) {
  int total = 0;
  for (int n : sent) total += n;
  EXPECT_EQ(drops["total"], total) << drops.dump();
  EXPECT_EQ(drops["non_finite"], sent[0]) << drops.dump();
  EXPECT_EQ(drops["out_of_limits"], sent[1]) << drops.dump();
  EXPECT_EQ(drops["wrong_id"], sent[2]) << drops.dump();
  EXPECT_EQ(drops["seq_repeated"].get<int>() + drops["seq_backwards"].get<int>(), sent[3] + sent[4])
      << drops.dump();
  EXPECT_EQ(drops["future_stamp"], sent[5]) << drops.dump();
}

TEST_F(BadInput, CraftedSamplesAreDroppedCountedAndMoveNoRobot) {
  // Given the paper's lockstep run, which equals the offline run byte for byte when
  // nothing disturbs it, and an injector writing bad states and commands on robot 1's
  // topics at every 150th step from 500 to 5000;
  // then the recording still equals the offline run (no robot moved on a bad sample),
  // the world's status counts each bad command by reason, and the follower's status each
  // bad state as a foreign writer's (the injector's participant is not the world's: its
  // states are dropped before the content checks; guard tests judge those per reason).
  const auto dir = test_dir("bad_samples");
  ASSERT_NO_FATAL_FAILURE(write_offline_paper(dir));
  ProcessGroup g(dir);
  g.start("monitor", with_domain({TWR_MONITOR_BIN, "--headless", "--until-finished", "--json",
                                  (dir / "report.json").string()}));
  g.start("injector", with_domain({TWR_INJECTOR_BIN, "--robot", "1", "--from-seq", "500",
                                   "--to-seq", "5000", "--every", "150"}));
  start_convoy(g,
               {"--lockstep", "--monitors", "2", "--scenario", "paper", "--record",
                (dir / "live.csv").string()},
               {"--profile", "paper"}, {"--controller", "2c", "--gap-s", "0", "--d0", "0"}, 1);
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  for (const char* name : {"world", "leader", "follower-1", "monitor", "injector"}) {
    EXPECT_EQ(g.exit_code(name), 0) << name << "\n" << g.report();
  }
  EXPECT_TRUE(read_file(dir / "live.csv") == read_file(dir / "offline.csv"))
      << "a bad sample changed the run";

  const Injected sent = parse_injected(g.log("injector"));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_GE(sent.states[i], 1) << "reason " << i << "\n" << g.log("injector");
    EXPECT_GE(sent.commands[i], 1) << "reason " << i;
  }
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "report.json"));
  ASSERT_TRUE(j.contains("world")) << j.dump(2);
  SCOPED_TRACE("commands at the world");
  expect_counted(j["world"]["cmd_drops"], sent.commands);
  for (const auto& r : j["robots"]) {
    if (r["id"] != 1) continue;
    SCOPED_TRACE("states at follower 1");
    ASSERT_TRUE(r.contains("state_drops")) << r.dump(2);
    int states_sent = 0;
    for (int n : sent.states) states_sent += n;
    EXPECT_EQ(r["state_drops"]["total"], states_sent) << r["state_drops"].dump();
    EXPECT_EQ(r["state_drops"]["foreign_writer"], states_sent) << r["state_drops"].dump();
    EXPECT_EQ(r["cmd_drops"], j["world"]["cmd_drops"]["total"]);
  }
  EXPECT_NE(g.log("world").find("commands dropped by the sample checks"), std::string::npos)
      << g.log("world");
}

TEST_F(BadInput, ForgedBatchEntriesAreDroppedCountedAndMoveNoRobot) {
  // Given the paper's lockstep run with --state-batch and an injector writing forged
  // batches on twr/world/states at every 150th step from 500 to 5000 (robot 1's entry
  // with a NaN, under another id, beside an entry of a robot not in the roster, with a
  // seq other than its batch's); then the recording still equals the offline run, the
  // follower drops each forged batch whole as a foreign writer's, the monitor drops the
  // bad entries by reason and shows only the roster's robots.
  const auto dir = test_dir("bad_batches");
  ASSERT_NO_FATAL_FAILURE(write_offline_paper(dir));
  ProcessGroup g(dir);
  g.start("monitor", with_domain({TWR_MONITOR_BIN, "--headless", "--until-finished", "--json",
                                  (dir / "report.json").string(), "--state-batch"}));
  g.start("injector", with_domain({TWR_INJECTOR_BIN, "--batch", "--robot", "1", "--from-seq", "500",
                                   "--to-seq", "5000", "--every", "150"}));
  start_convoy(g,
               {"--lockstep", "--monitors", "2", "--scenario", "paper", "--record",
                (dir / "live.csv").string(), "--state-batch"},
               {"--profile", "paper", "--state-batch"},
               {"--controller", "2c", "--gap-s", "0", "--d0", "0", "--state-batch"}, 1);
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  for (const char* name : {"world", "leader", "follower-1", "monitor", "injector"}) {
    EXPECT_EQ(g.exit_code(name), 0) << name << "\n" << g.report();
  }
  EXPECT_TRUE(read_file(dir / "live.csv") == read_file(dir / "offline.csv"))
      << "a forged batch changed the run";

  const Injected sent = parse_injected(g.log("injector"));
  const std::string log = g.log("injector");
  const auto extra_at = log.find("extra 1 ");
  ASSERT_NE(extra_at, std::string::npos) << log;
  EXPECT_GE(std::stoi(log.substr(extra_at + 8)), 1) << log;
  for (const std::size_t reason :
       {twr::DROP_NON_FINITE, twr::DROP_OUT_OF_LIMITS, twr::DROP_WRONG_ID}) {
    EXPECT_GE(sent.states[reason], 1) << "reason " << reason << "\n" << log;
  }
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "report.json"));
  ASSERT_EQ(j["robots"].size(), 2u) << "a robot not in the roster was shown\n" << j.dump(2);
  for (const auto& r : j["robots"]) {
    if (r["id"] != 1) continue;
    ASSERT_TRUE(r.contains("state_drops")) << r.dump(2);
    const nlohmann::json& d = r["state_drops"];
    // Every forged batch, whatever it holds, once.
    const int batches = sent.states[twr::DROP_NON_FINITE] + sent.states[twr::DROP_OUT_OF_LIMITS] +
                        sent.states[twr::DROP_WRONG_ID] + std::stoi(log.substr(extra_at + 8));
    EXPECT_EQ(d["foreign_writer"], batches) << d.dump();
    EXPECT_EQ(d["total"], batches) << d.dump();
    EXPECT_EQ(d["last"].get<std::string>().rfind("twr/world/states: foreign writer", 0), 0u)
        << d.dump();
    // The monitor drops robot 1's NaN and disagreeing entries too.
    EXPECT_GE(r["bad_samples"].get<int>(),
              sent.states[twr::DROP_NON_FINITE] + sent.states[twr::DROP_OUT_OF_LIMITS]);
  }
}

TEST_F(BadInput, ASecondFollowerWithATakenIdRefusesToStart) {
  const auto dir = test_dir("duplicate_second");
  ProcessGroup g(dir);
  const std::vector<std::string> follower{TWR_FOLLOWER_BIN, "--id", "1", "--start-timeout", "30"};
  g.start("first", with_domain(follower));
  // The first one holds the id (its status says its claim is settled) when the second starts.
  ASSERT_TRUE(claim_settled(1, 20s)) << g.report();
  g.start("second", with_domain(follower));
  ASSERT_TRUE(g.wait_for("second", 20s)) << g.report();
  EXPECT_EQ(g.exit_code("second"), 2) << g.report();
  EXPECT_NE(g.log("second").find("robot id 1 is already taken by twr-follower (pid "),
            std::string::npos)
      << g.log("second");
  EXPECT_EQ(g.exit_code("first"), -1) << "the first one must keep its id\n" << g.report();
  g.signal("first", SIGTERM);
  ASSERT_TRUE(g.wait_all(20s)) << g.report();
  EXPECT_EQ(g.exit_code("first"), 128 + SIGTERM) << g.report();
}

TEST_F(BadInput, AForgedStatusWithNoClaimDoesNotStopAFollower) {
  // A status on twr/1/status with every field but the id left zero (claim_ns 0 was the
  // earliest claim there could be, and made the follower leave).
  const auto dir = test_dir("forged_status");
  ProcessGroup g(dir);
  g.start("follower-1", with_domain({TWR_FOLLOWER_BIN, "--id", "1", "--start-timeout", "30"}));
  g.start("forger", with_domain({TWR_TEST_CMD_WRITER_BIN, "--kind", "status", "--id", "1",
                                 "--duration", "2"}));
  ASSERT_TRUE(g.wait_for("forger", 20s)) << g.report();
  EXPECT_EQ(g.exit_code("forger"), 0) << g.report();
  // The follower's claim reader matched, so it got the forged statuses (reliable).
  EXPECT_EQ(g.log("forger").find("done, 0 readers matched"), std::string::npos) << g.log("forger");
  EXPECT_NE(g.log("forger").find("readers matched"), std::string::npos) << g.log("forger");
  EXPECT_FALSE(g.wait_for("follower-1", 200ms)) << "a status with no claim took the id\n"
                                                << g.report();
  g.signal("follower-1", SIGTERM);
  ASSERT_TRUE(g.wait_all(20s)) << g.report();
  EXPECT_EQ(g.exit_code("follower-1"), 128 + SIGTERM) << g.report();
}

TEST_F(BadInput, TwoFollowersStartedAtOnceWithOneIdLeaveExactlyOne) {
  const auto dir = test_dir("duplicate_at_once");
  ProcessGroup g(dir);
  const std::vector<std::string> follower{TWR_FOLLOWER_BIN, "--id", "1", "--start-timeout", "30"};
  g.start("a", with_domain(follower));
  g.start("b", with_domain(follower));
  const auto until = std::chrono::steady_clock::now() + 20s;
  // wait_for reaps: the first to exit shows in exit_code.
  while (!g.wait_for("a", 20ms) && g.exit_code("b") == -1 && !g.wait_for("b", 20ms) &&
         std::chrono::steady_clock::now() < until) {
  }
  const std::string loser = g.exit_code("a") != -1 ? "a" : "b";
  const std::string keeper = loser == "a" ? "b" : "a";
  ASSERT_NE(g.exit_code(loser), -1) << "neither gave the id up\n" << g.report();
  EXPECT_EQ(g.exit_code(loser), 2) << g.report();
  EXPECT_NE(g.log(loser).find("robot id 1 is already taken by"), std::string::npos) << g.log(loser);
  // The keeper stays: well after both have seen each other, it is still running.
  EXPECT_FALSE(g.wait_for(keeper, 2500ms)) << g.report();
  g.signal(keeper, SIGTERM);
  ASSERT_TRUE(g.wait_all(20s)) << g.report();
  EXPECT_EQ(g.exit_code(keeper), 128 + SIGTERM) << g.report();
}

TEST_F(BadInput, AFollowerWhoseTargetIsMissingWaitsAndDoesNotMove) {
  // The world's roster has robot 0 (the leader) and robot 1 tracking it; no leader runs.
  // The world never steps, and the follower says it waits for its target and commands
  // nothing.
  const auto dir = test_dir("missing_target");
  ProcessGroup g(dir);
  g.start("world",
          with_domain({TWR_SIM_BIN, "--lockstep", "--scenario", "line", "--followers", "1",
                       "--start-timeout", "30", "--record", (dir / "world.csv").string()}));
  g.start("follower-1", with_domain({TWR_FOLLOWER_BIN, "--id", "1", "--start-timeout", "30"}));
  g.start("monitor", with_domain({TWR_MONITOR_BIN, "--headless", "--duration", "4", "--json",
                                  (dir / "report.json").string()}));
  ASSERT_TRUE(g.wait_for("monitor", 30s)) << g.report();
  ASSERT_EQ(g.exit_code("monitor"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-1"), -1) << "it must wait\n" << g.report();
  g.signal("follower-1", SIGTERM);
  g.signal("world", SIGTERM);
  ASSERT_TRUE(g.wait_all(20s)) << g.report();

  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "report.json"));
  bool seen = false;
  for (const auto& r : j["robots"]) {
    if (r["id"] != 1) continue;
    seen = true;
    ASSERT_TRUE(r.contains("status_detail")) << r.dump(2);
    EXPECT_EQ(r["status_detail"], "waiting for target 0");
    EXPECT_EQ(r["status_health"], 4);  // twr::WAITING
    EXPECT_EQ(r["commands"], 0);
    EXPECT_EQ(r["commands_sent"], 0);
  }
  EXPECT_TRUE(seen) << j.dump(2);
  EXPECT_EQ(parse_record(read_file(dir / "world.csv")).rows, 0u) << "the world stepped";
}

}  // namespace
}  // namespace twr::test
