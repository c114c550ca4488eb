// The monitor's model, fed by hand (no DDS, no terminal).

#include "monitor/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "monitor/report.hpp"

namespace twr::monitor {
namespace {

constexpr std::int64_t kMs = 1'000'000;

twr::Roster roster(bool lockstep, twr::RunState state = twr::RUN_ACTIVE) {
  twr::Roster r;
  for (int i = 0; i < 3; ++i) {
    twr::RosterEntry e;
    e.id(static_cast<std::uint32_t>(i));
    e.role(i == 0 ? twr::LEADER : twr::FOLLOWER);
    e.target(i - 1);
    r.robots().push_back(e);
  }
  r.dt(0.01);
  r.lockstep(lockstep);
  r.epoch(1);
  r.state(state);
  r.max_wheel_speed(1.5);
  r.track_width(0.3);
  return r;
}

twr::RobotState state(std::uint32_t id, std::uint64_t seq, double x, double y, std::int64_t stamp) {
  twr::RobotState s;
  s.id(id);
  s.seq(seq);
  s.sim_time(0.01 * static_cast<double>(seq));
  s.x(x);
  s.y(y);
  s.stamp_ns(stamp);
  return s;
}

TEST(MonitorModel, GapHopLatencyAndRate) {
  // Robot 1 at (0, 0) follows robot 0 at (3, 4): gap 5 m. States every 10 ms, each
  // received 100 us after its stamp: hop 100 us, rate 100 Hz.
  Model m;
  m.on_roster(roster(false));
  for (int k = 0; k < 50; ++k) {
    const std::int64_t t = 1000 * kMs + k * 10 * kMs;
    m.on_state(state(0, k, 3.0, 4.0, t), t + 100'000);
    m.on_state(state(1, k, 0.0, 0.0, t), t + 100'000);
  }
  m.tick(1000 * kMs + 49 * 10 * kMs + kMs);
  const Snapshot s = m.snapshot(0);
  ASSERT_EQ(s.robots.size(), 3u);
  const RobotView& r1 = s.robots[1];
  EXPECT_NEAR(r1.gap_m, 5.0, 1e-12);
  EXPECT_NEAR(r1.state_rate_hz, 100.0, 1e-6);
  EXPECT_EQ(r1.states, 50u);
  EXPECT_NEAR(r1.state_hop.p50, 101.0, 0.0);  // the 1 us bin [100, 101)
  EXPECT_EQ(r1.state_hop.n, 50u);
  EXPECT_EQ(r1.health, Health::kStale);  // no command yet (real time): stale
  EXPECT_EQ(s.robots[2].health, Health::kWaiting);  // robot 2 never sent a state
}

TEST(MonitorModel, HealthFollowsTheAgeOfTheData) {
  Model m;
  m.on_roster(roster(false));
  const std::int64_t t0 = 5000 * kMs;
  m.on_state(state(1, 1, 0, 0, t0), t0);
  twr::VelocityCommand c;
  c.id(1);
  c.seq(1);
  c.state_seq(1);
  c.state_stamp_ns(t0);
  c.stamp_ns(t0);
  m.on_command(c, t0);
  m.tick(t0 + 10 * kMs);  // 10 ms < 3 periods of 10 ms
  EXPECT_EQ(m.snapshot(0).robots[1].health, Health::kOk);
  m.tick(t0 + 50 * kMs);  // 50 ms > 30 ms
  EXPECT_EQ(m.snapshot(0).robots[1].health, Health::kStale);
  m.tick(t0 + 2500 * kMs);  // > 2 s
  EXPECT_EQ(m.snapshot(0).robots[1].health, Health::kLost);
  const Snapshot s = m.snapshot(0);
  bool alerted = false;
  for (const Alert& a : s.alerts) alerted |= a.text.find("robot 1: LOST") != std::string::npos;
  EXPECT_TRUE(alerted);
  m.on_roster(roster(false, twr::RUN_FINISHED));
  m.tick(t0 + 2600 * kMs);
  EXPECT_EQ(m.snapshot(0).robots[1].health, Health::kStopped);
}

TEST(MonitorModel, LockstepIsNeverStale) {
  // A lockstep world waits for the slowest robot: wall-clock age means nothing there.
  Model m;
  m.on_roster(roster(true));
  m.on_state(state(1, 1, 0, 0, 0), 0);
  m.tick(10'000 * kMs);
  EXPECT_EQ(m.snapshot(0).robots[1].health, Health::kOk);
}

TEST(MonitorModel, AlertsOnCloseRobotsAndBadSamples) {
  Model m(Thresholds{3.0, 2.0, 0.5, 0.3});
  m.on_roster(roster(false));
  m.on_state(state(0, 1, 0.0, 0.0, 0), 0);
  m.on_state(state(1, 1, 0.2, 0.0, 0), 0);  // 0.2 m < 0.3 m
  m.on_state(state(2, 1, NAN, 0.0, 0), 0);
  const Snapshot s = m.snapshot(0);
  int close = 0, bad = 0;
  for (const Alert& a : s.alerts) {
    close += a.text.find("robots 0 and 1 closer than 0.30 m") != std::string::npos;
    bad += a.text.find("robot 2: bad state sample dropped") != std::string::npos;
  }
  EXPECT_EQ(close, 1);
  EXPECT_EQ(bad, 1);
  EXPECT_EQ(s.robots[2].bad_samples, 1u);
  EXPECT_FALSE(s.robots[2].state);
}

TEST(MonitorReport, JsonCarriesThePerRobotFigures) {
  Model m;
  m.on_roster(roster(true));
  m.on_state(state(0, 7, 1.5, -2.0, 0), 250'000);  // hop 250 us
  const nlohmann::json j = nlohmann::json::parse(json_report(m.snapshot(0), 42, 1.0));
  EXPECT_EQ(j["domain"], 42);
  ASSERT_EQ(j["robots"].size(), 3u);
  EXPECT_EQ(j["robots"][0]["role"], "leader");
  EXPECT_EQ(j["robots"][0]["last_state"]["seq"], 7);
  EXPECT_EQ(j["robots"][0]["last_state"]["x"], 1.5);
  EXPECT_EQ(j["robots"][0]["state_hop"]["n"], 1);
  EXPECT_EQ(j["robots"][0]["state_hop"]["p50_us"], 251.0);
  EXPECT_TRUE(j["robots"][1]["gap_m"].is_null());
}

TEST(MonitorModel, DropsFromStatusWorldAndItsOwnChecksAreCountedAlertedAndReported) {
  Model m;
  m.on_roster(roster(true));
  twr::TrackerStatus st;
  st.id(1);
  st.state_drops().total(3);
  st.state_drops().by_reason()[twr::DROP_WRONG_ID] = 3;
  st.state_drops().last_detail("twr/1/state: wrong id, seq 7 (last good 6)");
  m.on_status(1, st);
  twr::WorldStatus w;
  w.robots().resize(1);
  w.robots()[0].id(2);
  w.robots()[0].cmd_drops(2);
  w.cmd_drops().total(2);
  w.cmd_drops().by_reason()[twr::DROP_NON_FINITE] = 2;
  m.on_world(w);
  m.on_dropped(0, "state", twr::DROP_FUTURE_STAMP, 5 * kMs);
  const Snapshot s = m.snapshot(10 * kMs);
  std::string alerts;
  for (const Alert& a : s.alerts) alerts += a.text + "\n";
  EXPECT_NE(alerts.find("robot 1: 3 state samples dropped (twr/1/state: wrong id"),
            std::string::npos)
      << alerts;
  EXPECT_NE(alerts.find("world: 2 commands dropped"), std::string::npos) << alerts;
  EXPECT_NE(alerts.find("robot 0: state sample dropped (future stamp)"), std::string::npos)
      << alerts;
  const nlohmann::json j = nlohmann::json::parse(json_report(s, 7, 1.0));
  EXPECT_EQ(j["world"]["cmd_drops"]["non_finite"], 2);
  EXPECT_EQ(j["robots"][0]["bad_samples"], 1);
  EXPECT_EQ(j["robots"][1]["state_drops"]["wrong_id"], 3);
  EXPECT_EQ(j["robots"][2]["cmd_drops"], 2);
}

TEST(MonitorModel, ASecondWriterOnARobotsCommandsIsAlertedOnceAndReported) {
  Model m;
  m.on_roster(roster(false));
  twr::WorldStatus w;
  w.robots().resize(2);
  w.robots()[0].id(0);
  w.robots()[0].cmd_writers(1);
  w.robots()[1].id(1);
  w.robots()[1].cmd_writers(2);
  m.on_world(w);
  m.on_world(w);  // the same count again: no second alert
  const Snapshot s = m.snapshot(10 * kMs);
  int said = 0;
  std::string alerts;
  for (const Alert& a : s.alerts) {
    alerts += a.text + "\n";
    said += a.text == "robot 1: 2 writers on twr/1/cmd (something besides the robot writes its commands)";
  }
  EXPECT_EQ(said, 1) << alerts;
  EXPECT_EQ(alerts.find("robot 0:"), std::string::npos) << alerts;
  const nlohmann::json j = nlohmann::json::parse(json_report(s, 7, 1.0));
  EXPECT_EQ(j["robots"][1]["cmd_writers"], 2);
}

TEST(MonitorModel, AStatusBelongsToTheRobotOfItsTopicNotToTheIdInsideIt) {
  // Follower 3 (allowed to write twr/3/status only) writes a status claiming to be
  // robot 1: robot 1 keeps its own status, robot 3 counts a bad sample.
  Model m;
  twr::Roster r = roster(true);
  r.robots().push_back(r.robots().back());
  r.robots().back().id(3);
  r.robots().back().target(2);
  m.on_roster(r);
  twr::TrackerStatus genuine;
  genuine.id(1);
  genuine.commands_sent(10);
  m.on_status(1, genuine);
  twr::TrackerStatus forged;
  forged.id(1);
  forged.commands_sent(999);
  forged.detail("forged by robot 3");
  m.on_status(3, forged);
  const Snapshot s = m.snapshot(0);
  ASSERT_EQ(s.robots.size(), 4u);
  ASSERT_TRUE(s.robots[1].status.has_value());
  EXPECT_EQ(s.robots[1].status->commands_sent(), 10u);
  EXPECT_EQ(s.robots[1].bad_samples, 0u);
  EXPECT_FALSE(s.robots[3].status.has_value());
  EXPECT_EQ(s.robots[3].bad_samples, 1u);
  std::string alerts;
  for (const Alert& a : s.alerts) alerts += a.text + "\n";
  EXPECT_NE(alerts.find("robot 3: status sample dropped (it claims id 1)"), std::string::npos)
      << alerts;
}

TEST(MonitorModel, StringRatioIsEachFollowersSpacingL2OverItsTargets) {
  // Followers 1 and 2 report the L2 norms of their spacing errors; robot 2's ratio is
  // 0.3 / 0.2, robot 1's target is the leader (no ratio).
  Model m;
  m.on_roster(roster(true));
  for (const auto& [id, l2] : {std::pair{1u, 0.2}, std::pair{2u, 0.3}}) {
    twr::TrackerStatus st;
    st.id(id);
    st.target(static_cast<std::int32_t>(id) - 1);
    st.spacing_l2(l2);
    m.on_status(id, st);
  }
  const Snapshot s = m.snapshot(0);
  EXPECT_TRUE(std::isnan(s.robots[1].string_ratio));
  EXPECT_NEAR(s.robots[2].string_ratio, 1.5, 1e-12);
  const nlohmann::json j = nlohmann::json::parse(json_report(s, 1, 1.0));
  EXPECT_NEAR(j["robots"][2]["string_ratio"].get<double>(), 1.5, 1e-12);
  EXPECT_FALSE(j["robots"][1].contains("string_ratio"));
  EXPECT_NEAR(j["robots"][2]["spacing_l2"].get<double>(), 0.3, 1e-12);
}

TEST(MonitorModel, SafetyFilterBindsAreAlertedOnceAndReported) {
  Model m;
  m.on_roster(roster(true));
  twr::TrackerStatus st;
  st.id(2);
  st.target(1);
  st.gap(0.62);
  st.safety_binds(5);
  st.safety_bound(true);
  m.on_status(2, st);
  st.safety_binds(6);
  m.on_status(2, st);  // still bound: no second alert
  const Snapshot s = m.snapshot(0);
  int alerts = 0;
  for (const Alert& a : s.alerts) alerts += a.text == "robot 2: safety filter caps its speed (gap 0.62 m)";
  EXPECT_EQ(alerts, 1);
  const nlohmann::json j = nlohmann::json::parse(json_report(s, 1, 1.0));
  EXPECT_EQ(j["robots"][2]["safety_binds"], 6);
}

TEST(MonitorModel, ARosterWithBadLimitsIsDroppedAndCounted) {
  // A roster whose wheel limit is 0 would make every state look out of limits: it is
  // dropped, counted and shown as an alert; the good roster before it stays.
  Model m;
  m.on_roster(roster(false));
  twr::Roster bad = roster(false);
  bad.epoch(2);
  bad.max_wheel_speed(0.0);
  m.on_roster(bad);
  const Snapshot s = m.snapshot(0);
  ASSERT_TRUE(s.roster);
  EXPECT_EQ(s.roster->epoch(), 1u);
  EXPECT_EQ(s.bad_rosters, 1u);
  ASSERT_FALSE(s.alerts.empty());
  EXPECT_NE(s.alerts.back().text.find("max_wheel_speed"), std::string::npos) << s.alerts.back().text;
  const nlohmann::json j = nlohmann::json::parse(json_report(s, 1, 1.0));
  EXPECT_EQ(j["bad_rosters"], 1);
}

TEST(MonitorModel, InvalidUtf8InAStatusDoesNotBreakTheReport) {
  Model m;
  m.on_roster(roster(true));
  twr::TrackerStatus st;
  st.id(1);
  st.target(0);
  st.detail(std::string("bad \xff\xfe bytes"));
  st.controller(std::string("\xc3"));
  m.on_status(1, st);
  std::string text;
  ASSERT_NO_THROW(text = json_report(m.snapshot(0), 1, 1.0));
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_NE(j["robots"][1]["status_detail"].get<std::string>().find("bad "), std::string::npos);
}

TEST(MonitorModel, ReadersAreBoundedWhateverTheRostersName) {
  // Rosters that name ever new ids (a forged roster, or many runs): the monitor follows
  // at most kMaxRobots of them.
  Model m;
  for (std::uint32_t base = 0; base < 4 * Model::kMaxRobots; base += 100) {
    twr::Roster r = roster(false);
    r.epoch(base + 1);
    r.robots().clear();
    for (std::uint32_t i = 0; i < 100; ++i) {
      twr::RosterEntry e;
      e.id(base + i);
      e.target(-1);
      r.robots().push_back(e);
    }
    m.on_roster(r);
  }
  EXPECT_LE(m.followed(), Model::kMaxRobots);
  // A world after all those rosters is followed whole: the ids of the newest roster, not
  // the ghosts of every roster before it (which filled the cap and left it unfollowed).
  twr::Roster world = roster(false);
  world.epoch(99999);
  world.robots().clear();
  for (std::uint32_t id : {7000u, 7001u, 7002u}) {  // ids no roster before named
    twr::RosterEntry e;
    e.id(id);
    e.target(id == 7000u ? -1 : static_cast<std::int32_t>(id) - 1);
    world.robots().push_back(e);
  }
  m.on_roster(world);
  EXPECT_EQ(m.roster_ids(), (std::vector<std::uint32_t>{7000, 7001, 7002}));
  EXPECT_EQ(m.followed(), 3u);
}

}  // namespace
}  // namespace twr::monitor
