// The world's rules (protocol/world_loop.hpp) in multi-process convoys: a foreign writer
// on a robot's command topic, a lockstep follower killed and restarted, two writers on
// one topic reported. The foreign writer is twr_test_cmd_writer (a Fast DDS participant
// of its own), or twr_cyclone_cmd_writer (a Cyclone DDS one, tests/integration/cyclone).
// Judged from the world's sim-time recording, its status topic (twr/world/status: what it
// counted) and its output, never from sleeps.

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "convoy_fixture.hpp"
#include "status_watch.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

#ifdef TWR_CYCLONE_CMD_WRITER_BIN
// Waits until the named child's log holds `text`.
bool wait_for_log(const ProcessGroup& g, const std::string& name, const std::string& text,
                  std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (g.log(name).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// The line of `log` holding `text` ("" when none).
std::string line_with(const std::string& log, const std::string& text) {
  const std::size_t at = log.find(text);
  if (at == std::string::npos) return {};
  const std::size_t start = log.rfind('\n', at) == std::string::npos ? 0 : log.rfind('\n', at) + 1;
  return log.substr(start, log.find('\n', at) - start);
}

// Every entry of /dev/shm (whoever made it).
std::set<std::string> shm_entries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec))
    out.insert(e.path().filename().string());
  return out;
}
#endif

class WorldRules : public ConvoyTest {
 protected:
  void TearDown() override {
    launch::remove_orphaned_segments(shm_before_);  // a SIGKILLed process's, if any
    ConvoyTest::TearDown();
  }
};

TEST_F(WorldRules, AForeignWriterOnARobotsCommandsLocksNothingOnceItStops) {
  // A 200 Hz convoy (leader + 1 follower) over UDP; from sim t = 2 s a foreign writer
  // sends robot 1's commands for 2 s with seq and state_seq 1,000,000 + k. They answer
  // states the world has not published: dropped. Robot 1 moves with its follower's
  // commands throughout, and is never braked once the foreign writer has stopped.
  const auto dir = test_dir("world_rules_hijack");
  const auto record = dir / "world.csv";
  ProcessGroup g(dir);
  WorldStatusWatch world_status(comm::Transport::udp_loopback());  // what the world counts
  start_convoy_over_udp(g,
                        {"--scenario", "line", "--followers", "1", "--rate", "200", "--duration",
                         "8", "--line-spacing", "1", "--record", record.string()},
                        {"--profile", "circle", "--radius", "3"},
                        {"--controller", "2c", "--d0", "1"}, 1);
  ASSERT_TRUE(wait_for_recorded_time(record, 2.0, 60s)) << g.report();
  g.start("foreign", with_domain(joined({TWR_TEST_CMD_WRITER_BIN, "--id", "1", "--duration", "2",
                                         "--forge-from", "1000000", "--u", "0", "--r", "0"},
                                        kUdp)));
  ASSERT_TRUE(g.wait_for("foreign", 30s)) << g.report();
  const double t_end = recorded_sim_time(record);  // the world's sim time when it had stopped
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("foreign"), 0) << g.report();
  EXPECT_NE(g.log("foreign").find("1 readers matched"), std::string::npos) << g.report();

  const Record rec = parse_record(read_file(record));
  const auto& r1 = rec.robots.at(1);
  ASSERT_LT(t_end + 1.0, r1.back().t) << "the foreign writer stopped too late to judge";
  std::size_t braked_during = 0, braked_after = 0;
  for (const Sample& s : r1) {
    ASSERT_LT(s.answered_seq, 1'000'000) << "a forged command was applied at t = " << s.t;
    if (s.t > 1.0 && s.t <= t_end + 0.2) braked_during += s.braking;
    if (s.t > t_end + 0.2) {
      braked_after += s.braking;
      EXPECT_FALSE(s.braking) << "robot 1 braked at t = " << s.t << " (foreign writer gone at "
                              << t_end << ")";
    }
  }
  std::printf("foreign writer gone at sim t = %.2f s; robot 1 braked %zu steps before, %zu after\n",
              t_end, braked_during, braked_after);
  EXPECT_GT(std::abs(r1.back().u), 0.5);  // tracking
  // The world's final status (step 1600: 8 s at 200 Hz) counts the foreign commands among
  // robot 1's dropped ones.
  const auto final_status = world_status.wait_for_step(1600, 10s);
  ASSERT_TRUE(final_status) << "no final world status (" << world_status.received()
                            << " received)\n"
                            << g.report();
  const auto drops = WorldStatusWatch::robot_drops(*final_status, 1);
  ASSERT_TRUE(drops) << "the world's status lists no robot 1";
  std::printf("world status at step %llu: robot 1's commands dropped %llu; all commands: %s\n",
              static_cast<unsigned long long>(final_status->seq()),
              static_cast<unsigned long long>(*drops),
              WorldStatusWatch::drops_text(final_status->cmd_drops()).c_str());
  EXPECT_GT(*drops, 0u) << "no foreign command reached the world: the checks above could not fail";
  const std::string log = g.log("world");
  EXPECT_NE(log.find("robot 1 (follower of 0): 2 writers on twr/1/cmd"), std::string::npos) << log;
}

TEST_F(WorldRules, ACycloneDdsWriterOnARobotsCommandsLocksNothingOnceItStops) {
#ifndef TWR_CYCLONE_CMD_WRITER_BIN
  GTEST_SKIP() << skip_note(
      "Cyclone DDS (cyclonedds-dev, cyclonedds-tools: its library and idlc) was not found when "
      "this build was configured: no twr_cyclone_cmd_writer; scripts/install-deps installs it");
#else
  // As AForeignWriterOnARobotsCommandsLocksNothingOnceItStops, with a peer of another DDS
  // implementation: a Cyclone DDS participant (its types generated by idlc from
  // idl/twr.idl) joins the 200 Hz convoy over UDP on 127.0.0.1 from sim t = 2 s and, once
  // the world's and the monitor's readers of twr/1/cmd have matched it, writes robot 1's
  // commands for 2 s with seq and state_seq 1,000,000 + k. The world must decode them
  // (they pass its field checks, so it counts a second writer) and drop every one (they
  // answer states it has not published); robot 1 must move with its follower's commands
  // again once the Cyclone writer has stopped, and converge.
  const std::set<std::string> shm_before = shm_entries();
  const auto dir = test_dir("world_rules_cyclone");
  const auto record = dir / "world.csv";
  const auto report = dir / "monitor.json";
  {
    ProcessGroup g(dir);
    WorldStatusWatch world_status(comm::Transport::udp_loopback());  // what the world counts
    start_convoy_over_udp(
        g,
        {"--scenario", "line", "--followers", "1", "--rate", "200", "--duration", "10",
         "--line-spacing", "1", "--cmd-timeout", "0.5", "--record", record.string()},
        {"--profile", "circle", "--radius", "3"}, {"--controller", "2c", "--d0", "1"}, 1);
    g.start(
        "monitor",
        with_domain(joined(
            {TWR_MONITOR_BIN, "--headless", "--until-finished", "--json", report.string()}, kUdp)));
    ASSERT_TRUE(wait_for_recorded_time(record, 2.0, 60s)) << g.report();
    g.start("cyclone",
            with_domain({TWR_CYCLONE_CMD_WRITER_BIN, "--id", "1", "--duration", "2", "--readers",
                         "2", "--forge-from", "1000000", "--u", "0", "--r", "0"}));
    ASSERT_TRUE(wait_for_log(g, "cyclone", "matched 2 readers on twr/1/cmd", 40s)) << g.report();
    const double t_start = recorded_sim_time(record);  // the world's sim time when it was matched
    ASSERT_TRUE(g.wait_for("cyclone", 30s)) << g.report();
    const double t_end = recorded_sim_time(record);  // the world's sim time when it had stopped
    ASSERT_TRUE(g.wait_all(60s)) << g.report();
    ASSERT_EQ(g.exit_code("world"), 0) << g.report();
    ASSERT_EQ(g.exit_code("cyclone"), 0) << g.report();
    EXPECT_EQ(g.exit_code("monitor"), 0) << g.report();
    EXPECT_EQ(g.exit_code("leader"), 0) << g.report();
    EXPECT_EQ(g.exit_code("follower-1"), 0) << g.report();

    const std::string written_line = line_with(g.log("cyclone"), "commands written");
    ASSERT_FALSE(written_line.empty()) << g.report();
    const long long written =
        std::atoll(written_line.c_str() + written_line.find("done, ") + std::strlen("done, "));
    const std::string log = g.log("world");
    // The Cyclone samples arrived, decoded: the world heard a second writer (a sample that
    // fails the field checks never reaches the writer count) and dropped its commands.
    EXPECT_NE(log.find("robot 1 (follower of 0): 2 writers on twr/1/cmd"), std::string::npos)
        << log;
    // The world's final status (step 2000: 10 s at 200 Hz) counts them among robot 1's
    // dropped commands, and no more commands dropped than were written.
    const auto final_status = world_status.wait_for_step(2000, 10s);
    ASSERT_TRUE(final_status) << "no final world status (" << world_status.received()
                              << " received)\n"
                              << g.report();
    const auto robot1 = WorldStatusWatch::robot_drops(*final_status, 1);
    ASSERT_TRUE(robot1) << "the world's status lists no robot 1";
    const auto drops = static_cast<long long>(final_status->cmd_drops().total());
    std::printf(
        "world status at step %llu: commands dropped %lld (robot 1's %llu) of %lld written\n",
        static_cast<unsigned long long>(final_status->seq()), drops,
        static_cast<unsigned long long>(*robot1), written);
    EXPECT_GT(*robot1, 0u);
    EXPECT_LE(drops, written);

    const Record rec = parse_record(read_file(record));
    const auto& r1 = rec.robots.at(1);
    ASSERT_LT(t_end + 2.0, r1.back().t) << "the Cyclone writer stopped too late to judge";
    std::size_t braked_during = 0, braked_after = 0;
    double first_braked_after = -1.0;
    for (const Sample& s : r1) {
      ASSERT_LT(s.answered_seq, 1'000'000) << "a forged command was applied at t = " << s.t;
      if (s.t >= t_start && s.t <= t_end + 0.5) braked_during += s.braking;
      if (s.t > t_end + 0.5 && s.braking) {  // after the hijack's end plus the command timeout
        if (braked_after++ == 0) first_braked_after = s.t;
      }
    }
    EXPECT_EQ(braked_after, 0u) << "robot 1 braked from sim t = " << first_braked_after
                                << " (the Cyclone writer gone at " << t_end << ")";
    // Converged at the end: robot 1's error over the last 0.5 s of sim time, every sample
    // with one (not braking), their median under 1 mm. A late step of a loaded machine
    // moves a few samples (14 mm for three steps in one run), not the median.
    std::vector<double> err;
    std::size_t without_error = 0;
    for (const Sample& s : r1) {
      if (s.t < r1.back().t - 0.5) continue;
      const double e = std::hypot(s.x_e, s.y_e);
      if (std::isfinite(e)) {
        err.push_back(e);
      } else {
        ++without_error;
      }
    }
    EXPECT_EQ(without_error, 0u) << "steps of robot 1 with no error (braked) in the last 0.5 s";
    ASSERT_FALSE(err.empty()) << "robot 1 moved with no command in the last 0.5 s";
    std::sort(err.begin(), err.end());
    EXPECT_LT(err[err.size() / 2], 1e-3) << "robot 1's median error over the last 0.5 s";
    EXPECT_GT(std::abs(r1.back().u), 0.5);  // moving

    // What the world reported of the drops (its status, as the monitor read it): the
    // rule's drops only (an unpublished state counts as out of limits), none for a field
    // that decoded wrong, and the last one names a forged seq.
    const nlohmann::json j = nlohmann::json::parse(read_file(report));
    const auto& cd = j.at("world").at("cmd_drops");
    EXPECT_EQ(cd.at("total").get<long long>(), drops) << cd.dump();
    EXPECT_EQ(cd.at("out_of_limits").get<long long>(), drops) << cd.dump();
    const std::string last = cd.at("last").get<std::string>();
    EXPECT_NE(last.find("twr/1/cmd: out of limits, seq 100"), std::string::npos) << last;
    std::printf(
        "Cyclone DDS writer matched at sim t = %.2f s, gone at %.2f s; %lld commands written, "
        "%lld dropped by the world (last: %s); robot 1 braked %zu steps during the hijack, %zu "
        "after; median error over the last 0.5 s %.2g m\n",
        t_start, t_end, written, drops, last.c_str(), braked_during, braked_after,
        err[err.size() / 2]);
  }
  // Cyclone DDS shares no memory with anyone (its iceoryx transport is off): nothing new
  // in /dev/shm once every process has gone.
  const std::set<std::string> used = launch::shm_in_use();
  for (const std::string& e : shm_entries()) {
    EXPECT_TRUE(shm_before.count(e) || used.count(e)) << "left in /dev/shm: " << e;
  }
#endif
}

TEST_F(WorldRules, ACycloneDdsForgerOfTheLeadersStatesLocksNoRobotOut) {
#ifndef TWR_CYCLONE_CMD_WRITER_BIN
  GTEST_SKIP() << skip_note(
      "Cyclone DDS (cyclonedds-dev, cyclonedds-tools: its library and idlc) was not found when "
      "this build was configured: no twr_cyclone_cmd_writer; scripts/install-deps installs it");
#else
  // A real-time circle run at 100 Hz over UDP on 127.0.0.1, leader and 2 followers. From
  // sim t = 4 s a Cyclone DDS participant writes well-formed states of robot 0 on
  // twr/0/state for 1 s, the k-th with seq 2^62 + k, once the leader's and follower 1's
  // readers have matched it. Both robots must drop every one as a foreign writer's
  // (counted in their status), never brake after it has gone (a robot that had taken seq
  // 2^62 as its last would drop every genuine state after it and brake for good), and
  // follower 1 must converge again.
  const auto dir = test_dir("world_rules_cyclone_states");
  const auto record = dir / "world.csv";
  ProcessGroup g(dir);
  RobotStatusWatch leader_status(0, comm::Transport::udp_loopback());
  RobotStatusWatch follower_status(1, comm::Transport::udp_loopback());
  start_convoy_over_udp(g,
                        {"--scenario", "line", "--followers", "2", "--rate", "100", "--duration",
                         "12", "--line-spacing", "1", "--record", record.string()},
                        {"--profile", "circle", "--radius", "3"}, {"--controller", "2c", "--d0", "1"},
                        2);
  ASSERT_TRUE(wait_for_recorded_time(record, 4.0, 60s)) << g.report();
  g.start("cyclone", with_domain({TWR_CYCLONE_CMD_WRITER_BIN, "--topic", "state", "--id", "0",
                                  "--duration", "1", "--readers", "2", "--forge-from",
                                  "4611686018427387904"}));
  ASSERT_TRUE(wait_for_log(g, "cyclone", "matched 2 readers on twr/0/state", 40s)) << g.report();
  const double t_start = recorded_sim_time(record);
  ASSERT_TRUE(g.wait_for("cyclone", 30s)) << g.report();
  const double t_end = recorded_sim_time(record);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  for (const char* name : {"world", "leader", "follower-1", "follower-2", "cyclone"}) {
    EXPECT_EQ(g.exit_code(name), 0) << name << "\n" << g.report();
  }
  const std::string written_line = line_with(g.log("cyclone"), "states written");
  ASSERT_FALSE(written_line.empty()) << g.report();
  const long long written =
      std::atoll(written_line.c_str() + written_line.find("done, ") + std::strlen("done, "));

  // Judged on the world's sim-time recording: from the forger's end plus the robots'
  // timeouts (0.5 s stale states, 0.5 s stale commands at the world) no robot brakes.
  const Record rec = parse_record(read_file(record));
  for (int id : {0, 1, 2}) {
    const auto& r = rec.robots.at(id);
    ASSERT_LT(t_end + 2.0, r.back().t) << "the forger stopped too late to judge";
    std::size_t braked_after = 0;
    double first = -1.0;
    for (const Sample& s : r) {
      if (s.t > t_end + 1.0 && s.braking && braked_after++ == 0) first = s.t;
    }
    EXPECT_EQ(braked_after, 0u) << "robot " << id << " braked from sim t = " << first
                                << " (the forger gone at " << t_end << ")";
    EXPECT_GT(std::abs(r.back().u), 0.5) << "robot " << id << " stands at the end";
  }
  const auto& r1 = rec.robots.at(1);
  EXPECT_LT(std::hypot(r1.back().x_e, r1.back().y_e), 0.01) << "follower 1 did not converge";

  // Each robot counted the forged states it received as a foreign writer's, nothing else.
  const auto has_foreign = [](const twr::TrackerStatus& st) {
    return st.state_drops().by_reason()[twr::DROP_FOREIGN_WRITER] > 0;
  };
  for (RobotStatusWatch* w : {&leader_status, &follower_status}) {
    const auto st = w->wait_for(has_foreign, 10s);
    ASSERT_TRUE(st) << "no status counts a foreign writer's state";
    const auto& d = st->state_drops();
    const auto foreign = static_cast<long long>(d.by_reason()[twr::DROP_FOREIGN_WRITER]);
    EXPECT_LE(foreign, written);
    EXPECT_EQ(static_cast<long long>(d.total()), foreign) << WorldStatusWatch::drops_text(d);
    const std::string detail(d.last_detail());
    const auto seq_at = detail.find("twr/0/state: foreign writer, seq ");
    ASSERT_NE(seq_at, std::string::npos) << detail;
    EXPECT_GE(std::stoull(detail.substr(seq_at + std::strlen("twr/0/state: foreign writer, seq "))),
              1ull << 62)
        << detail;
    std::printf("robot %u: %lld of %lld forged states dropped as a foreign writer's (%s)\n",
                st->id(), foreign, written, std::string(d.last_detail()).c_str());
  }
  EXPECT_NE(g.log("leader").find("not the world's"), std::string::npos) << g.log("leader");
  std::printf("forger matched at sim t = %.2f s, gone at %.2f s, %lld states written\n", t_start,
              t_end, written);
#endif
}

TEST_F(WorldRules, LockstepFollowerKilledAndRestartedFinishes) {
  // Lockstep, leader + 2 followers over UDP. Follower 1 is SIGKILLed once the recording
  // passes sim t = 2 s and started again: the world, stalled at its step, hears the new
  // process (a new writer counting from seq 0) and the run finishes.
  const auto dir = test_dir("world_rules_lockstep_restart");
  const auto record = dir / "world.csv";
  ProcessGroup g(dir);
  start_convoy_over_udp(
      g,
      {"--lockstep", "--scenario", "line", "--followers", "2", "--dt", "0.01", "--duration", "15",
       "--line-spacing", "1", "--silence-timeout", "60", "--record", record.string()},
      {"--profile", "circle", "--radius", "3"}, {"--controller", "2c", "--d0", "1"}, 2);
  ASSERT_TRUE(wait_for_recorded_time(record, 2.0, 60s)) << g.report();
  g.signal("follower-1", SIGKILL);
  ASSERT_TRUE(g.wait_for("follower-1", 10s)) << g.report();
  const double t_kill = recorded_sim_time(record);
  g.start("follower-1-again",
          with_domain(
              joined({TWR_FOLLOWER_BIN, "--id", "1", "--controller", "2c", "--d0", "1"}, kUdp)));
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("leader"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-2"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-1-again"), 0) << g.report();
  const Record rec = parse_record(read_file(record));
  ASSERT_LT(t_kill, 14.0) << "the run had finished before the kill";
  for (const auto& [id, r] : rec.robots) EXPECT_EQ(r.size(), 1501u) << "robot " << id;
  std::printf("follower 1 killed at sim t = %.2f s, the restarted one answered to the end\n",
              t_kill);
}

TEST_F(WorldRules, TwoWritersOnOneRobotsCommandsAreReported) {
  // A second writer on robot 1's command topic (plausible commands, state_seq 0) while
  // its follower runs: the world says so on stderr.
  const auto dir = test_dir("world_rules_two_writers");
  const auto record = dir / "world.csv";
  ProcessGroup g(dir);
  start_convoy(g,
               {"--scenario", "line", "--followers", "1", "--rate", "100", "--duration", "8",
                "--line-spacing", "1", "--record", record.string()},
               {"--profile", "circle", "--radius", "3"}, {"--controller", "2c", "--d0", "1"}, 1);
  ASSERT_TRUE(wait_for_recorded_time(record, 1.0, 60s)) << g.report();
  // 3 s: long enough to match the world's reader on a loaded machine (samples written
  // before the match are lost).
  g.start("second", with_domain({TWR_TEST_CMD_WRITER_BIN, "--id", "1", "--duration", "3"}));
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  ASSERT_NE(g.log("second").find("done, 1 readers matched"), std::string::npos) << g.report();
  EXPECT_NE(g.log("world").find("robot 1 (follower of 0): 2 writers on twr/1/cmd"),
            std::string::npos)
      << g.log("world");
  EXPECT_NE(g.log("world").find("up to 2 writers at once on one robot's command topic"),
            std::string::npos)
      << g.log("world");
}

TEST_F(WorldRules, NoReaderOrForeignWriterStandsInForAMissingFollower) {
  // Follower 2 is missing; a foreign writer writes its commands and a monitor reads every
  // state topic, so each topic has the endpoint counts the world waits for. The world
  // matches per robot (one participant writes twr/2/cmd and reads twr/2/state and
  // twr/1/state): it never steps, and its discovery timeout names robot 2.
  const auto dir = test_dir("world_rules_no_stand_in");
  const auto record = dir / "world.csv";
  ProcessGroup g(dir);
  g.start("world",
          with_domain({TWR_SIM_BIN, "--scenario", "line", "--followers", "2", "--rate", "100",
                       "--duration", "2", "--start-timeout", "8", "--record", record.string()}));
  g.start("leader", with_domain({TWR_LEADER_BIN, "--profile", "circle", "--radius", "3"}));
  g.start("follower-1",
          with_domain({TWR_FOLLOWER_BIN, "--id", "1", "--controller", "2c", "--d0", "1"}));
  g.start("foreign", with_domain({TWR_TEST_CMD_WRITER_BIN, "--id", "2", "--duration", "30"}));
  g.start("monitor", with_domain({TWR_MONITOR_BIN, "--headless", "--duration", "30"}));
  ASSERT_TRUE(g.wait_for("world", 60s)) << g.report();
  for (const char* name : {"leader", "follower-1", "foreign", "monitor"}) g.signal(name, SIGTERM);
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
  EXPECT_EQ(g.exit_code("world"), 1) << g.report();
  const std::string log = g.log("world");
  EXPECT_NE(
      log.find(
          "robot 2 (follower of 1): no participant both writes twr/2/cmd and reads twr/2/state and "
          "twr/1/state"),
      std::string::npos)
      << log;
  EXPECT_EQ(log.find("robot 1 (follower of 0): no"), std::string::npos) << log;
  EXPECT_LT(recorded_sim_time(record), 0.0) << "the world stepped";
}

}  // namespace
}  // namespace twr::test
