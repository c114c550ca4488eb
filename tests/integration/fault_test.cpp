// Process faults in a real-time convoy (200 Hz): a robot process killed mid-run, and one
// restarted. The kill is triggered once the world's recording reaches a sim time; the outcome
// is judged from that recording (sim time, answered_seq, braking), never from sleeps.

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "convoy_fixture.hpp"
#include "core/spacing.hpp"
#include "status_watch.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

constexpr double kDt = 0.005;          // 200 Hz
constexpr double kCmdTimeout = 0.5;    // the world's default [s]
constexpr double kD0 = 1.0;            // the followers' standstill distance [m]

// The step at which robot r's last command was first applied (its process went away).
std::size_t last_command_step(const std::vector<Sample>& r) {
  const long long final_seq = r.back().answered_seq;
  std::size_t k = 0;
  while (k < r.size() && r[k].answered_seq != final_seq) ++k;
  return k;
}

// The world's worst step lateness [s], from its closing line ("... overruns (worst 812 us
// late) ..."); NaN when the log has none.
double worst_lateness_s(const std::string& world_log) {
  const std::string key = "(worst ";
  const auto at = world_log.rfind(key);
  if (at == std::string::npos) return NAN;
  try {
    return std::stod(world_log.substr(at + key.size())) * 1e-6;
  } catch (const std::exception&) {
    return NAN;
  }
}

// The first run of braked steps of a robot: where it starts and the first step after it
// (0 when there is none, or it lasts to the end).
std::pair<std::size_t, std::size_t> first_braking(const std::vector<Sample>& r) {
  std::size_t start = 0;
  for (std::size_t k = 1; k < r.size(); ++k) {
    if (r[k].braking && !r[k - 1].braking && start == 0) start = k;
    if (start && !r[k].braking && r[k - 1].braking) return {start, k};
  }
  return {start, 0};
}

double distance(const Sample& a, const Sample& b) { return std::hypot(a.x - b.x, a.y - b.y); }

class Fault : public ConvoyTest {
 protected:
  // A SIGKILLed process leaves its shared-memory files; remove those nothing uses, as the
  // launcher does after a killed child.
  void TearDown() override {
    launch::remove_orphaned_segments(shm_before_);
    ConvoyTest::TearDown();
  }
  void removed_robot_is_replaced(bool batch);
};

// A robot that never hears the world says, in its error, which participants it did
// discover: here the leader's, and no world's (none was started).
TEST_F(Fault, ARobotWithoutAWorldNamesTheParticipantsItDiscovered) {
  const auto dir = test_dir("fault_no_world");
  ProcessGroup g(dir);
  g.start("leader", with_domain({TWR_LEADER_BIN, "--start-timeout", "20"}));
  g.start("follower-1", with_domain({TWR_FOLLOWER_BIN, "--id", "1", "--start-timeout", "3"}));
  ASSERT_TRUE(g.wait_for("follower-1", 30s)) << g.report();
  EXPECT_EQ(g.exit_code("follower-1"), 1) << g.report();
  const std::string log = g.log("follower-1");
  EXPECT_NE(log.find("no state from the world on domain " + test_domain() + " within 3 s"), std::string::npos)
      << log;
  EXPECT_NE(log.find("participant(s) discovered: twr-leader"), std::string::npos) << log;
  g.signal("leader", SIGTERM);
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
}

TEST_F(Fault, LeaderKilledTheConvoyStopsBehindItSafely) {
  // Leader + 2 followers (2c, gap 1 s, d0 1 m) on a circle; the leader is SIGKILLed at
  // about t = 4 s. Its robot is braked when its command times out; the followers stop
  // behind their stopped targets at no less than d0 - 0.1 m, every robot at rest
  // (|u|, |r| < 0.01) within the timeout plus 1 s, plus 2 h (1 s at the default headway) per
  // place in the chain: a headway reference behind a stopped target brakes at the constant
  // rate that stops it d0 behind, from its gap d0 + h u (docs/spacing.md). Over UDP (kUdp),
  // as every test here that SIGKILLs one process while the others run.
  const auto dir = test_dir("fault_leader_killed");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_convoy_over_udp(g,
                        {"--scenario", "line", "--followers", "2", "--rate", "200", "--duration",
                         "10", "--line-spacing", "1", "--record", record.string()},
                        {"--profile", "circle", "--radius", "3"},
                        {"--controller", "2c", "--d0", "1"}, 2);
  ASSERT_TRUE(wait_for_recorded_time(record, 4.0, 60s)) << g.report();
  g.signal("leader", SIGKILL);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();  // 3 would be a collision
  EXPECT_EQ(g.exit_code("leader"), 128 + SIGKILL);

  const Record rec = parse_record(read_file(record));
  const auto& r0 = rec.robots.at(0);
  const std::size_t k_kill = last_command_step(r0);
  ASSERT_LT(k_kill + 600, r0.size()) << "the leader was not killed early enough";
  const double t_kill = r0[k_kill].t;
  std::printf("leader's last command applied at t = %.3f s\n", t_kill);
  // Braked on the timeout.
  std::size_t k_brake = k_kill;
  while (k_brake < r0.size() && !r0[k_brake].braking) ++k_brake;
  ASSERT_LT(k_brake, r0.size());
  // The world brakes at the first step whose start (on its clock) is more than the timeout
  // after the last command was received, and that command was received between the start
  // of the step before t_kill and the start of t_kill's. In sim time that is the timeout
  // within one step, plus as much as a step started late: a late brake step makes it
  // early, a late t_kill step late. The world prints its worst lateness at the end.
  const double late = worst_lateness_s(g.log("world"));
  ASSERT_TRUE(std::isfinite(late)) << g.log("world");
  std::printf("braked %.3f s after it, the world's worst step lateness %.3f ms\n",
              r0[k_brake].t - t_kill, late * 1e3);
  EXPECT_NEAR(r0[k_brake].t - t_kill, kCmdTimeout, kDt + late + 1e-9) << g.log("world");
  // At rest in time, and never closer than d0 - 0.1 to the robot ahead.
  for (const auto& [id, r] : rec.robots) {
    const double t_rest = t_kill + kCmdTimeout + 1.0 + 2.0 * core::Spacing{}.gap_s * id;
    double settled_at = NAN;
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (id > 0) {
        EXPECT_GE(distance(r[k], rec.robots.at(id - 1)[k]), kD0 - 0.1) << "robot " << id << " at t = " << r[k].t;
      }
      if (r[k].t < t_rest) continue;
      EXPECT_LT(std::abs(r[k].u), 0.01) << "robot " << id << " at t = " << r[k].t;
      EXPECT_LT(std::abs(r[k].r), 0.01) << "robot " << id << " at t = " << r[k].t;
    }
    for (std::size_t k = k_kill; k < r.size(); ++k) {
      if (std::abs(r[k].u) < 0.01 && std::abs(r[k].r) < 0.01 && std::isnan(settled_at)) settled_at = r[k].t;
      if (std::abs(r[k].u) >= 0.01 || std::abs(r[k].r) >= 0.01) settled_at = NAN;
    }
    std::printf("robot %d at rest from %.2f s after the kill, %.3f m behind the robot ahead\n", id,
                settled_at - t_kill, id > 0 ? distance(r.back(), rec.robots.at(id - 1).back()) : 0.0);
  }
}

TEST_F(Fault, FollowerKilledIsBrakedAndARestartResumesTheConvoy) {
  // Leader + 3 followers; follower 2 is SIGKILLed at about t = 3 s and started again with
  // the same id at about t = 6 s. Robot 2 is braked on its command timeout, robot 3 stops
  // behind it, and within 2 s of the restart's first command both move again. Over UDP.
  const auto dir = test_dir("fault_follower_restart");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_convoy_over_udp(g,
                        {"--scenario", "line", "--followers", "3", "--rate", "200", "--duration",
                         "12", "--line-spacing", "1", "--record", record.string()},
                        {"--profile", "circle", "--radius", "4"},
                        {"--controller", "2c", "--d0", "1"}, 3);
  ASSERT_TRUE(wait_for_recorded_time(record, 3.0, 60s)) << g.report();
  g.signal("follower-2", SIGKILL);
  ASSERT_TRUE(wait_for_recorded_time(record, 6.0, 30s)) << g.report();
  g.start("follower-2-again",
          with_domain(
              joined({TWR_FOLLOWER_BIN, "--id", "2", "--controller", "2c", "--d0", "1"}, kUdp)));
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-2-again"), 0) << g.report();

  const Record rec = parse_record(read_file(record));
  const auto& r2 = rec.robots.at(2);
  const auto& r3 = rec.robots.at(3);
  // The gap in robot 2's answers: the last command of the killed process, then the first
  // of the new one.
  const auto [k_kill, k_back] = first_braking(r2);
  ASSERT_GT(k_kill, 0u) << "robot 2 was never braked";
  ASSERT_GT(k_back, k_kill) << "robot 2 never got a command again";
  std::printf("robot 2 braked from t = %.3f s, commanded again from t = %.3f s\n", r2[k_kill].t, r2[k_back].t);
  // Stopped: robot 2 and the robot behind it come to rest before the restart.
  bool stopped2 = false, stopped3 = false;
  for (std::size_t k = k_kill; k < k_back; ++k) {
    stopped2 = stopped2 || std::abs(r2[k].u) < 0.01;
    stopped3 = stopped3 || std::abs(r3[k].u) < 0.01;
    EXPECT_GE(distance(r3[k], r2[k]), kD0 - 0.1) << "t = " << r3[k].t;
  }
  EXPECT_TRUE(stopped2);
  EXPECT_TRUE(stopped3);
  // Moving on within 2 s of the new process's first command.
  const std::size_t k_moving = k_back + static_cast<std::size_t>(2.0 / kDt);
  ASSERT_LT(k_moving, r2.size());
  EXPECT_GT(std::abs(r2[k_moving].u), 0.1);
  EXPECT_GT(std::abs(r3[k_moving].u), 0.1);
}

TEST_F(Fault, AFollowerFrozenForOneSecondIsBrakedAndRecovers) {
  // Follower 1 is stopped (SIGSTOP) at about t = 3 s and continued (SIGCONT) 1 s later
  // (the world runs in real time). Its commands go stale: the world brakes robot 1 after the
  // timeout; once the process runs again it answers again and robot 1 tracks on to the end.
  const auto dir = test_dir("fault_frozen");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  // UDP: a process stopped while it holds a shared-memory segment's mutex would stall the
  // world (and Fast DDS 2.9 aborts it once the mutex times out), so the world's clock, on
  // which the freeze is timed, would depend on the frozen process.
  start_convoy_over_udp(g,
                        {"--scenario", "line", "--followers", "1", "--rate", "100", "--duration",
                         "10", "--line-spacing", "1", "--record", record.string()},
                        {"--profile", "circle", "--radius", "3"},
                        {"--controller", "2c", "--d0", "1"}, 1);
  ASSERT_TRUE(wait_for_recorded_time(record, 3.0, 60s)) << g.report();
  g.signal("follower-1", SIGSTOP);
  // Frozen for one second of the world's (real-time) clock, as its recording shows.
  const bool frozen_a_second = wait_for_recorded_time(record, recorded_sim_time(record) + 1.0, 30s);
  g.signal("follower-1", SIGCONT);
  ASSERT_TRUE(frozen_a_second) << g.report();
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-1"), 0) << g.report();

  const Record rec = parse_record(read_file(record));
  const auto& r1 = rec.robots.at(1);
  const auto [k_brake, k_back] = first_braking(r1);
  ASSERT_GT(k_brake, 0u) << "a frozen follower must be braked";
  ASSERT_GT(k_back, k_brake) << "the follower never answered again";
  std::printf("robot 1 braked from t = %.2f s to t = %.2f s\n", r1[k_brake].t, r1[k_back].t);
  // Stale after the timeout: the last applied command before the freeze is 0.5 s older.
  std::size_t k_last = k_brake;
  while (k_last > 0 && r1[k_last - 1].answered_seq == r1[k_brake].answered_seq) --k_last;
  // Within one step (0.01 s at 100 Hz) plus the world's worst lateness, as for the leader.
  const double late = worst_lateness_s(g.log("world"));
  ASSERT_TRUE(std::isfinite(late)) << g.log("world");
  EXPECT_NEAR(r1[k_brake].t - r1[k_last].t, kCmdTimeout, 0.01 + late + 1e-9) << g.log("world");
  EXPECT_GT(std::abs(r1.back().u), 0.5);  // tracking again
  EXPECT_LT(std::abs(r1.back().x_e) + std::abs(r1.back().y_e), 0.05);
}

// scripts/kill-survival, the measurement of docs/faults.md's "Killed processes and shared
// memory": a bad value is refused, named; one run over UDP (follower 2 SIGKILLed) ends with
// the world finished and the tally printed.
TEST_F(Fault, KillSurvivalScriptRunsAConvoyAndRefusesBadInput) {
  const auto dir = test_dir("fault_kill_survival");
  ProcessGroup g(dir);
  g.start("bad", {TWR_KILL_SURVIVAL_SCRIPT, "--runs", "0"});
  ASSERT_TRUE(g.wait_for("bad", 30s)) << g.report();
  EXPECT_EQ(g.exit_code("bad"), 2) << g.report();
  EXPECT_NE(g.log("bad").find("--runs must be a whole number from 1 to 10000 (got '0')"),
            std::string::npos)
      << g.report();
  if (geteuid() != 0) {
    GTEST_SKIP() << skip_note(
        "scripts/kill-survival runs in scripts/isolated, which needs root (euid " +
        std::to_string(geteuid()) + ")");
  }
  // Configure's probe of scripts/isolated (tests/CMakeLists.txt): no namespaces can be made.
  if (const char* why = std::getenv("TWR_NO_ISOLATION"); why != nullptr && *why != '\0') {
    GTEST_SKIP() << skip_note(std::string("scripts/kill-survival runs in scripts/isolated: ") + why);
  }
  g.start("one", {TWR_KILL_SURVIVAL_SCRIPT, "--runs", "1", "--load", "0", "--transport",
                  "udp-loopback", "--domain", test_domain(), "--build", TWR_BUILD_DIR});
  ASSERT_TRUE(g.wait_for("one", 90s)) << g.report();
  EXPECT_EQ(g.exit_code("one"), 0) << g.report();
  const std::string out = g.log("one");
  EXPECT_NE(out.find("run 1 of 1: world finished"), std::string::npos) << out;
  EXPECT_NE(out.find("transport udp-loopback, 0 busy loops: the world finished 1 of 1 runs, was "
                     "ended by a signal "
                     "in 0, exited with an error in 0"),
            std::string::npos)
      << out;
}

TEST_F(Fault, WorldKilledRobotsHoldThenResumeOrStayAsConfigured) {
  // Leader + 2 followers at 100 Hz; the world is SIGKILLed at about t = 3 s. The robots
  // see their states stop and hold (zero command; they say why). A new world starts: the
  // leader and follower 1 resume; follower 2 (--on-world-restart stay) stays stopped until
  // SIGUSR1, then moves too. Judged from the second world's recording.
  const auto dir = test_dir("fault_world_killed");
  const auto record = dir / "second.csv";
  ProcessGroup g(dir);
  // Over UDP (kUdp): a world SIGKILLed inside a shared-memory exchange could take the robots
  // with it.
  const std::vector<std::string> world =
      joined({TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line", "--followers", "2",
              "--rate", "100", "--line-spacing", "1"},
             kUdp);
  const auto first_record = dir / "first.csv";
  std::vector<std::unique_ptr<RobotStatusWatch>> status;  // robots 0, 1, 2
  for (std::uint32_t id = 0; id < 3; ++id) {
    status.push_back(std::make_unique<RobotStatusWatch>(id, comm::Transport::udp_loopback()));
  }
  std::vector<std::string> first = world;
  first.insert(first.end(), {"--duration", "60", "--record", first_record.string()});
  g.start("world", with_domain(first));
  g.start("leader",
          with_domain(joined({TWR_LEADER_BIN, "--profile", "circle", "--radius", "3"}, kUdp)));
  g.start("follower-1", with_domain(joined({TWR_FOLLOWER_BIN, "--id", "1", "--d0", "1"}, kUdp)));
  g.start("follower-2",
          with_domain(joined(
              {TWR_FOLLOWER_BIN, "--id", "2", "--d0", "1", "--on-world-restart", "stay"}, kUdp)));
  ASSERT_TRUE(wait_for_recorded_time(first_record, 3.0, 60s)) << g.report();
  g.signal("world", SIGKILL);
  // Each robot's status says it holds (stale input: no state from the world).
  for (std::uint32_t id = 0; id < 3; ++id) {
    const auto held =
        status[id]->wait_for_health(twr::STALE_INPUT, "no state from the world for", 10s);
    const auto latest = status[id]->latest();
    EXPECT_TRUE(held) << "robot " << id << " does not hold; its latest status: "
                      << (latest ? latest->detail() : std::string("none")) << "\n"
                      << g.report();
  }
  std::vector<std::string> second = world;
  second.insert(second.end(), {"--duration", "8", "--record", record.string()});
  g.start("world-2", with_domain(second));
  // Follower 2's status says it stays stopped in the new world until SIGUSR1.
  ASSERT_TRUE(status[2]->wait_for_health(twr::WAITING, "stopped: the world restarted", 30s))
      << g.report();
  ASSERT_TRUE(wait_for_recorded_time(record, 4.0, 30s)) << g.report();
  g.signal("follower-2", SIGUSR1);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  EXPECT_EQ(g.exit_code("world-2"), 0) << g.report();
  for (const char* robot : {"leader", "follower-1", "follower-2"}) EXPECT_EQ(g.exit_code(robot), 0) << g.report();
  for (const char* robot : {"leader", "follower-1", "follower-2"}) {  // each said why it held
    EXPECT_NE(g.log(robot).find("holding (zero command) until a world runs"), std::string::npos)
        << g.log(robot);
  }
  EXPECT_NE(g.log("follower-2").find("staying stopped until SIGUSR1"), std::string::npos);
  EXPECT_NE(g.log("follower-1").find("resuming"), std::string::npos);
  EXPECT_NE(g.log("follower-2").find("told to resume"), std::string::npos);

  const Record rec = parse_record(read_file(record));
  const auto& r1 = rec.robots.at(1);
  const auto& r2 = rec.robots.at(2);
  // The leader and follower 1 drive the second run; robot 2 is still until told, then moves.
  EXPECT_GT(std::abs(rec.robots.at(0).back().u), 0.5);
  EXPECT_GT(std::abs(r1.back().u), 0.5);
  std::size_t first_move = r2.size();
  for (std::size_t k = 0; k < r2.size(); ++k) {
    if (std::abs(r2[k].u) > 1e-6) {
      first_move = k;
      break;
    }
  }
  ASSERT_LT(first_move, r2.size()) << "robot 2 never moved";
  std::printf("second world: robot 2 still until t = %.2f s, then moving\n", r2[first_move].t);
  EXPECT_GT(r2[first_move].t, 3.0);  // not before it was told (about t = 4 s)
  EXPECT_GT(std::abs(r2.back().u), 0.3);
}

// With `batch`, every process reads (and the world writes) one twr/world/states sample per
// step: the re-target is another entry of the same batch.
void Fault::removed_robot_is_replaced(bool batch) {
  // Leader + 3 followers; the world removes a robot whose commands stopped for 1 s
  // (--remove-after 1). Follower 2 is SIGKILLed at about t = 3 s: robot 2 leaves the world
  // and the roster gives robot 3 its target, robot 1. Follower 3 (--on-target-lost
  // retarget) tracks robot 1 from then on (the default, hold, would stop it). Over UDP.
  const auto dir = test_dir(batch ? "fault_retarget_batch" : "fault_retarget");
  const std::vector<std::string> mode = batch ? joined({"--state-batch"}, kUdp) : kUdp;
  const auto with_mode = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), mode.begin(), mode.end());
    return with_domain(argv);
  };
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  g.start("world",
          with_mode({TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line", "--followers", "3",
                     "--rate", "100", "--duration", "14", "--line-spacing", "1", "--remove-after",
                     "1", "--record", record.string()}));
  g.start("leader", with_mode({TWR_LEADER_BIN, "--profile", "circle", "--radius", "4"}));
  for (int i = 1; i <= 3; ++i) {
    std::vector<std::string> f{TWR_FOLLOWER_BIN, "--id", std::to_string(i), "--d0", "1"};
    if (i == 3) f.insert(f.end(), {"--on-target-lost", "retarget"});
    g.start("follower-" + std::to_string(i), with_mode(f));
  }
  ASSERT_TRUE(wait_for_recorded_time(record, 3.0, 60s)) << g.report();
  g.signal("follower-2", SIGKILL);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-3"), 0) << g.report();
  EXPECT_NE(g.log("world").find("left the world"), std::string::npos) << g.log("world");
  EXPECT_NE(g.log("follower-3").find("target 2 left the world: now tracking 1"), std::string::npos)
      << g.log("follower-3");

  const Record rec = parse_record(read_file(record));
  const auto& r1 = rec.robots.at(1);
  const auto& r2 = rec.robots.at(2);
  const auto& r3 = rec.robots.at(3);
  ASSERT_LT(r2.size(), r3.size()) << "robot 2 never left the recording";
  const double t_left = r2.back().t;
  std::printf("robot 2 left the world at t = %.2f s\n", t_left);
  // Robot 3 moves on behind robot 1 and tracks its new reference.
  EXPECT_GT(std::abs(r3.back().u), 0.5);
  EXPECT_LT(std::abs(r3.back().x_e) + std::abs(r3.back().y_e), 0.05);
  const double d = distance(r3.back(), r1.back());
  EXPECT_GT(d, 0.9);
  EXPECT_LT(d, 2.5);
}

TEST_F(Fault, ARobotRemovedFromTheWorldIsReplacedByItsTargetForTheRobotBehind) {
  removed_robot_is_replaced(false);
}

TEST_F(Fault, WithBatchedStatesARemovedRobotIsReplacedByItsTarget) {
  removed_robot_is_replaced(true);
}

TEST_F(Fault, AHoldingRobotStaysInTheWorldAndStandsStill) {
  // Leader + 3 followers holding when their target leaves (the default); the world
  // removes a robot whose commands stopped for 1 s (--remove-after 1). Follower 1 is
  // SIGKILLed at about t = 3 s: robot 1 leaves, robot 2 holds (zero HOLD commands). The
  // HOLD is an answer: robots 2 and 3 stay in the world to the end, and stand still. Over
  // UDP.
  const auto dir = test_dir("fault_hold_stays");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  g.start("world", with_domain(joined(
                       {TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line", "--followers",
                        "3", "--rate", "100", "--duration", "8", "--line-spacing", "1",
                        "--remove-after", "1", "--record", record.string()},
                       kUdp)));
  g.start("leader",
          with_domain(joined({TWR_LEADER_BIN, "--profile", "circle", "--radius", "4"}, kUdp)));
  for (int i = 1; i <= 3; ++i) {
    g.start("follower-" + std::to_string(i),
            with_domain(joined({TWR_FOLLOWER_BIN, "--id", std::to_string(i), "--d0", "1"}, kUdp)));
  }
  ASSERT_TRUE(wait_for_recorded_time(record, 3.0, 60s)) << g.report();
  g.signal("follower-1", SIGKILL);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  const std::string world_log = g.log("world");
  EXPECT_NE(world_log.find("robot 1 (follower of 0) left the world"), std::string::npos) << world_log;
  EXPECT_EQ(world_log.find("robot 2 (follower of"), std::string::npos) << world_log;
  EXPECT_EQ(world_log.find("robot 3 (follower of"), std::string::npos) << world_log;
  EXPECT_NE(g.log("follower-2").find("target 1 left the world: holding"), std::string::npos) << g.log("follower-2");

  const Record rec = parse_record(read_file(record));
  const auto& r0 = rec.robots.at(0);
  ASSERT_LT(rec.robots.at(1).size(), r0.size()) << "robot 1 never left the recording";
  for (int id : {2, 3}) {
    SCOPED_TRACE("robot " + std::to_string(id));
    const auto& r = rec.robots.at(id);
    EXPECT_EQ(r.size(), r0.size()) << "left the world at t = " << r.back().t;
    // Standing still by the end: braked to zero, and not moved over the last second.
    EXPECT_LT(std::abs(r.back().u), 0.01);
    EXPECT_LT(std::abs(r.back().r), 0.01);
    const Sample& before = r[r.size() - 101];
    EXPECT_LT(distance(before, r.back()), 0.01);
  }
}

TEST_F(Fault, ARobotStoppedBySigtermHoldsAtOnce) {
  // Follower 2 is stopped by SIGTERM at about t = 3 s, with a command timeout of 3 s: its
  // last word is a HOLD, which the world applies at once (no tracking command applied
  // until the timeout brakes it).
  const auto dir = test_dir("fault_sigterm_hold");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_convoy(g,
               {"--scenario", "line", "--followers", "2", "--rate", "200", "--duration", "5",
                "--line-spacing", "1", "--cmd-timeout", "3", "--record", record.string()},
               {"--profile", "circle", "--radius", "3"}, {"--d0", "1"}, 2);
  ASSERT_TRUE(wait_for_recorded_time(record, 3.0, 60s)) << g.report();
  g.signal("follower-2", SIGTERM);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-2"), 128 + SIGTERM) << g.report();

  const Record rec = parse_record(read_file(record));
  const auto& r2 = rec.robots.at(2);
  // The HOLD applied from the exit on: the final run of answers to no state (answered_seq 0;
  // a world stall under load can make an earlier one, while the robot held for a moment).
  std::size_t k_hold = r2.size();
  while (k_hold > 0 && r2[k_hold - 1].answered_seq == 0) --k_hold;
  ASSERT_LT(k_hold, r2.size()) << "no HOLD from robot 2 was applied after its exit (last answer "
                               << r2.back().answered_seq << " at t = " << r2.back().t << " s)";
  ASSERT_GT(k_hold, 0u);
  const std::size_t k_track = k_hold - 1;  // its last tracking answer
  ASSERT_GT(r2[k_track].answered_seq, 0);
  std::printf("robot 2: last tracking answer at t = %.3f s, HOLD applied from t = %.3f s\n", r2[k_track].t,
              r2[k_hold].t);
  EXPECT_GT(r2[k_hold].t, 2.5);  // after the SIGTERM (sent at t >= 3 s by the world's clock)
  // Within 0.2 s of the last state it answered (not at the 3 s timeout).
  EXPECT_LT(r2[k_hold].t - static_cast<double>(r2[k_track].answered_seq) * kDt, 0.2);
  EXPECT_EQ(r2[k_hold].braking, 0);  // a command, not the timeout
  EXPECT_LT(std::abs(r2.back().u), 0.01);
}

TEST_F(Fault, AFollowerAtATenthOfAHertzStopsAtOnce) {
  // A follower whose controller runs at 0.1 Hz: its timer waits 10 s between calls. SIGTERM
  // must end it well within the launcher's 3 s grace, not at the end of the period.
  const auto dir = test_dir("fault_slow_stop");
  ProcessGroup g(dir);
  const auto record = dir / "live.csv";
  start_convoy(g,
               {"--scenario", "line", "--followers", "1", "--rate", "100", "--duration", "60",
                "--record", record.string()},
               {"--profile", "circle", "--radius", "3"}, {"--rate", "0.1"}, 1);
  ASSERT_TRUE(wait_for_recorded_time(record, 2.0, 60s)) << g.report();
  const auto t0 = std::chrono::steady_clock::now();
  g.signal("follower-1", SIGTERM);
  ASSERT_TRUE(g.wait_for("follower-1", 10s)) << g.report();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("follower at 0.1 Hz exited %.2f s after SIGTERM\n", took);
  EXPECT_LT(took, 1.5);
  EXPECT_EQ(g.exit_code("follower-1"), 128 + SIGTERM) << g.report();
  g.signal("world", SIGINT);
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
}

}  // namespace
}  // namespace twr::test
