// Writer/Reader between two participants on one domain (default transport): the
// four topic kinds' profiles, exact round trips, late joiners, deadlines.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <thread>

#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"
#include "inbox.hpp"

namespace twr::comm {
namespace {

using namespace std::chrono_literals;

constexpr int kSamples = 50;

// Sample i of a test run: values chosen to need every bit of a double.
twr::RobotState make_state(std::uint64_t i) {
  twr::RobotState s;
  s.id(7);
  s.seq(i);
  s.sim_time(static_cast<double>(i) * 0.01);
  s.stamp_ns(monotonic_ns());
  s.x(1.0 / 3.0 + static_cast<double>(i));
  s.y(-2.0 / 7.0);
  s.psi(3.141592653589793 - 1e-9 * static_cast<double>(i));
  s.u(0.5);
  s.r(-1e-300);
  return s;
}

// State is best-effort: not every sample must arrive, but those that do are the
// ones sent, bit for bit (round trip of copied values: exact comparison intended).
TEST(PubSub, StateArrivesBestEffortAndRoundTripsExactly) {
  Participant world(TWR_TEST_DOMAIN_STATE, "twr-test-world");
  Participant follower(TWR_TEST_DOMAIN_STATE, "twr-test-follower-7");
  Writer<twr::RobotState> writer(world, state_topic(7), kStateProfile);
  test::Inbox<twr::RobotState> inbox;
  Reader<twr::RobotState> reader(follower, state_topic(7), kStateProfile, {}, inbox.callback());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));

  std::map<std::uint64_t, twr::RobotState> sent;
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    sent[i] = make_state(i);
    ASSERT_TRUE(writer.write(sent[i]));
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(inbox.wait_for(1, 5s));
  inbox.wait_for(kSamples, 1s);  // the rest, as far as they come (best effort: some may not)
  const auto got = inbox.samples();
  EXPECT_LE(got.size(), sent.size());
  for (const auto& s : got) {
    ASSERT_EQ(sent.count(s.seq()), 1u) << "unknown seq " << s.seq();
    EXPECT_EQ(s, sent[s.seq()]) << "seq " << s.seq();
  }
}

// Status is reliable: each of 50 samples, once acknowledged, is in the reader and
// take() returns exactly it (strings included).
TEST(PubSub, StatusIsReliableAndTakeReturnsEverySample) {
  Participant follower(TWR_TEST_DOMAIN_STATUS, "twr-test-follower-2");
  Participant monitor(TWR_TEST_DOMAIN_STATUS, "twr-test-monitor");
  Writer<twr::TrackerStatus> writer(follower, status_topic(2), kStatusProfile);
  Reader<twr::TrackerStatus> reader(monitor, status_topic(2), kStatusProfile);
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  twr::TrackerStatus none;
  EXPECT_FALSE(reader.take(none));  // non-blocking when empty

  for (std::uint64_t i = 0; i < kSamples; ++i) {
    twr::TrackerStatus s;
    s.id(2);
    s.target(1);
    s.state_seq(i);
    s.gap(0.25 * static_cast<double>(i));
    s.controller("las");
    s.commands_sent(i + 1);
    s.health(i % 2 == 0 ? twr::OK : twr::STALE_INPUT);
    s.detail("sample " + std::to_string(i));
    ASSERT_TRUE(writer.write(s));
    ASSERT_TRUE(writer.wait_for_acknowledgments(2s)) << "sample " << i;
    twr::TrackerStatus got;
    ASSERT_TRUE(reader.take(got)) << "sample " << i;
    EXPECT_EQ(got, s) << "sample " << i;
    EXPECT_FALSE(reader.take(got)) << "duplicate of sample " << i;
  }
}

// Given a roster written before a reader exists, when a participant joins late,
// then it receives the latest roster only (transient-local, keep-last 1).
TEST(PubSub, RosterReachesLateJoiner) {
  Participant world(TWR_TEST_DOMAIN_ROSTER, "twr-test-world");
  Writer<twr::Roster> writer(world, roster_topic(), kRosterProfile);
  for (std::uint64_t epoch : {6u, 7u}) {
    twr::Roster roster;
    for (std::uint32_t id = 0; id < 3; ++id) {
      twr::RosterEntry e;
      e.id(id);
      e.role(id == 0 ? twr::LEADER : twr::FOLLOWER);
      e.target(static_cast<std::int32_t>(id) - 1);
      roster.robots().push_back(e);
    }
    roster.dt(0.01);
    roster.lockstep(true);
    roster.epoch(epoch);
    ASSERT_TRUE(writer.write(roster));
  }

  Participant late(TWR_TEST_DOMAIN_ROSTER, "twr-test-late-follower");
  test::Inbox<twr::Roster> inbox;
  Reader<twr::Roster> reader(late, roster_topic(), kRosterProfile, {}, inbox.callback());
  ASSERT_TRUE(inbox.wait_for(1, 10s));
  // A sample written now arrives after whatever history the reader was given (reliable,
  // in order): once it is in, an older roster would have shown up before it.
  twr::Roster newer;
  newer.epoch(8);
  ASSERT_TRUE(writer.write(newer));
  ASSERT_TRUE(inbox.wait_for(2, 10s));
  auto got = inbox.samples();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].epoch(), 8u);
  got.pop_back();
  EXPECT_EQ(got[0].epoch(), 7u);
  ASSERT_EQ(got[0].robots().size(), 3u);
  EXPECT_EQ(got[0].robots()[0].role(), twr::LEADER);
  EXPECT_EQ(got[0].robots()[2].target(), 1);
  EXPECT_TRUE(got[0].lockstep());
}

// Given a reader requesting a 50 ms deadline, when the writer stops writing, then
// the deadline-missed callback fires (within a bounded wait).
TEST(PubSub, DeadlineMissedIsReported) {
  Participant world(TWR_TEST_DOMAIN_DEADLINE, "twr-test-world");
  Participant sim(TWR_TEST_DOMAIN_DEADLINE, "twr-test-sim");
  Writer<twr::VelocityCommand> writer(world, cmd_topic(1), kCmdProfile, {.deadline = 50ms});
  std::atomic<std::uint32_t> missed{0};
  Reader<twr::VelocityCommand> reader(
      sim, cmd_topic(1), kCmdProfile,
      {.deadline = 50ms, .on_deadline_missed = [&](std::uint32_t total) { missed = total; }});
  // Best-effort: the reader drops samples from a writer it has not matched yet, and
  // matching is not symmetric in time, so wait for both sides.
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));
  twr::VelocityCommand cmd;
  cmd.id(1);
  cmd.mode(twr::BRAKE);
  ASSERT_TRUE(writer.write(cmd));
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (missed == 0 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  EXPECT_GT(missed.load(), 0u);
  twr::VelocityCommand got;
  EXPECT_TRUE(reader.take(got));
  EXPECT_EQ(got.mode(), twr::BRAKE);
}

// A reader requesting a shorter deadline than the writer offers does not match.
TEST(PubSub, IncompatibleDeadlineDoesNotMatch) {
  Participant world(TWR_TEST_DOMAIN_DEADLINE, "twr-test-world-2");
  Participant sim(TWR_TEST_DOMAIN_DEADLINE, "twr-test-sim-2");
  Writer<twr::VelocityCommand> writer(world, cmd_topic(9), kCmdProfile, {.deadline = 500ms});
  Reader<twr::VelocityCommand> reader(sim, cmd_topic(9), kCmdProfile, {.deadline = 50ms});
  ASSERT_TRUE(world.wait_for_peers(1, 10s));
  EXPECT_FALSE(writer.wait_for_matched(1, 1s));
  EXPECT_EQ(reader.matched(), 0);
}

}  // namespace
}  // namespace twr::comm
