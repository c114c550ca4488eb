// The sample checks: each reason, the lockstep re-send, and the counts.

#include "guard/sample_guard.hpp"
#include "guard/message_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace twr::guard {
namespace {

constexpr std::int64_t kNow = 5'000'000'000;  // [ns]

twr::RobotState state(std::uint32_t id, std::uint64_t seq) {
  twr::RobotState s;
  s.id(id);
  s.seq(seq);
  s.sim_time(static_cast<double>(seq) * 0.001);
  s.stamp_ns(kNow - 1000);
  s.x(1.0);
  s.y(2.0);
  s.psi(0.5);
  s.u(1.0);
  s.r(0.2);
  return s;
}

twr::VelocityCommand command(std::uint32_t id, std::uint64_t seq) {
  twr::VelocityCommand c;
  c.id(id);
  c.seq(seq);
  c.state_seq(seq);
  c.state_stamp_ns(kNow - 2000);
  c.stamp_ns(kNow - 1000);
  c.u(1.0);
  c.r(-0.5);
  c.mode(twr::TRACK);
  return c;
}

TEST(StateGuard, AcceptsIncreasingSeqsAndTreatsARestampedResendAsARepeat) {
  StateGuard g(3);
  EXPECT_EQ(g.check(state(3, 0), kNow).kind, Verdict::kNew);
  EXPECT_EQ(g.check(state(3, 1), kNow).kind, Verdict::kNew);
  twr::RobotState again = state(3, 1);
  again.stamp_ns(kNow - 10);  // the world's re-send: same state, new stamp
  EXPECT_EQ(g.check(again, kNow).kind, Verdict::kRepeat);
  EXPECT_EQ(g.drops().total, 0u);
}

TEST(StateGuard, DropsEachBadKindAndCountsItsReason) {
  // Given a guard on robot 3's topic with a 1.5 m/s wheel limit, b = 0.3 m, 5 % margin
  // (|u| + |r| b / 2 may reach 1.575 m/s), holding seq 10.
  StateGuard g(3, {1.5, 0.3, 0.05, true, 50'000'000});
  ASSERT_EQ(g.check(state(3, 10), kNow).kind, Verdict::kNew);
  struct Case {
    twr::RobotState s;
    twr::DropReason reason;
  };
  twr::RobotState nan = state(3, 11);
  nan.x(std::numeric_limits<double>::quiet_NaN());
  twr::RobotState inf = state(3, 11);
  inf.r(std::numeric_limits<double>::infinity());
  twr::RobotState fast = state(3, 11);
  fast.u(1.5);
  fast.r(1.0);  // 1.5 + 1.0 * 0.15 = 1.65 m/s > 1.575
  twr::RobotState repeated = state(3, 10);
  repeated.x(1.5);
  twr::RobotState future = state(3, 11);
  future.stamp_ns(kNow + 60'000'000);  // 60 ms ahead, tolerance 50 ms
  const Case cases[] = {
      {nan, twr::DROP_NON_FINITE},        {inf, twr::DROP_NON_FINITE},
      {fast, twr::DROP_OUT_OF_LIMITS},    {state(4, 11), twr::DROP_WRONG_ID},
      {repeated, twr::DROP_SEQ_REPEATED}, {state(3, 9), twr::DROP_SEQ_BACKWARDS},
      {future, twr::DROP_FUTURE_STAMP},
  };
  for (const Case& c : cases) {
    const Verdict v = g.check(c.s, kNow);
    EXPECT_EQ(v.kind, Verdict::kDrop) << reason_name(c.reason);
    EXPECT_EQ(v.reason, c.reason) << reason_name(c.reason);
  }
  EXPECT_EQ(g.drops().total, 7u);
  EXPECT_EQ(g.drops().by_reason[twr::DROP_NON_FINITE], 2u);
  EXPECT_EQ(g.drops().by_reason[twr::DROP_FUTURE_STAMP], 1u);
  EXPECT_EQ(g.drops().last_reason, twr::DROP_FUTURE_STAMP);
  // Then nothing dropped was taken as the last good sample: seq 11 is still new.
  EXPECT_EQ(g.check(state(3, 11), kNow).kind, Verdict::kNew);
}

TEST(StateGuard, ASimTimeBeyondAnyRunIsOutOfLimits) {
  // A huge sim_time would reach a double -> int64 conversion in the robot's status rule
  // (undefined behaviour beyond 2^63 / 10 Hz): the guard drops it. 10^9 s (31 years) is
  // accepted, just above is not.
  StateGuard g(3);
  twr::RobotState s = state(3, 1);
  s.sim_time(kMaxSimTime);
  EXPECT_EQ(g.check(s, kNow).kind, Verdict::kNew);
  for (const double t : {std::nextafter(kMaxSimTime, INFINITY), 1.0e19, 1.0e300,
                         std::numeric_limits<double>::max()}) {
    s.seq(s.seq() + 1);
    s.sim_time(t);
    const Verdict v = g.check(s, kNow);
    EXPECT_EQ(v.kind, Verdict::kDrop) << t;
    EXPECT_EQ(v.reason, twr::DROP_OUT_OF_LIMITS) << t;
  }
}

TEST(StateGuard, AForeignWriterDropIsCountedAndNamed) {
  StateGuard g(1);
  ASSERT_EQ(g.check(state(1, 7), kNow).kind, Verdict::kNew);
  g.count_drop(twr::DROP_FOREIGN_WRITER, 1ull << 62, g.last_seq());
  EXPECT_EQ(g.drops().by_reason[twr::DROP_FOREIGN_WRITER], 1u);
  twr::SampleDrops out;
  to_idl(g.drops(), "twr/1/state", out);
  EXPECT_EQ(out.last_detail(), "twr/1/state: foreign writer, seq 4611686018427387904 (last good 7)");
  EXPECT_EQ(g.check(state(1, 8), kNow).kind, Verdict::kNew);  // the counter did not move
}

TEST(StateGuard, WithinTheMarginAndWithoutALimitIsAccepted) {
  StateGuard limited(1, {1.5, 0.3, 0.05, true, 50'000'000});
  twr::RobotState s = state(1, 0);
  s.u(1.5);
  s.r(0.5);  // 1.5 + 0.075 = 1.575 m/s: on the margin
  EXPECT_EQ(limited.check(s, kNow).kind, Verdict::kNew);
  StateGuard unlimited(1);
  s.seq(1);
  s.r(-72.0);  // the paper's first 2c command, no limits
  EXPECT_EQ(unlimited.check(s, kNow).kind, Verdict::kNew);
  s.seq(2);
  s.u(kMaxPlausibleSpeed * 2);
  EXPECT_EQ(unlimited.check(s, kNow).reason, twr::DROP_OUT_OF_LIMITS);
}

TEST(StateGuard, StampsAreNotJudgedWhenWritersMayBeOnOtherHosts) {
  StateLimits l;
  l.check_stamps = false;
  StateGuard g(1, l);
  twr::RobotState s = state(1, 0);
  s.stamp_ns(kNow + 3'600'000'000'000);
  EXPECT_EQ(g.check(s, kNow).kind, Verdict::kNew);
}

TEST(StateGuard, ResetStartsTheSeqOver) {
  StateGuard g(1);
  ASSERT_EQ(g.check(state(1, 100), kNow).kind, Verdict::kNew);
  g.reset();
  EXPECT_EQ(g.check(state(1, 0), kNow).kind, Verdict::kNew);
}

TEST(CommandGuard, AnIdenticalResendIsARepeatAnOtherWithTheSameSeqIsDropped) {
  CommandGuard g(2);
  ASSERT_EQ(g.check(command(2, 4), kNow).kind, Verdict::kNew);
  EXPECT_EQ(g.check(command(2, 4), kNow).kind, Verdict::kRepeat);
  twr::VelocityCommand other = command(2, 4);
  other.u(0.9);
  EXPECT_EQ(g.check(other, kNow).reason, twr::DROP_SEQ_REPEATED);
  EXPECT_EQ(g.check(command(2, 3), kNow).reason, twr::DROP_SEQ_BACKWARDS);
  EXPECT_EQ(g.check(command(2, 5), kNow).kind, Verdict::kNew);
}

TEST(CommandGuard, DropsBadNumbersIdsModesAndStamps) {
  CommandGuard g(2);
  twr::VelocityCommand nan = command(2, 1);
  nan.r(std::nan(""));
  twr::VelocityCommand bad_error = command(2, 1);
  bad_error.has_error(true);
  bad_error.y_e(std::numeric_limits<double>::infinity());
  twr::VelocityCommand huge = command(2, 1);
  huge.u(1e6);
  twr::VelocityCommand mode = command(2, 1);
  mode.mode(static_cast<twr::CommandMode>(7));
  twr::VelocityCommand future_state = command(2, 1);
  future_state.state_stamp_ns(kNow + 1'000'000'000);
  EXPECT_EQ(g.check(nan, kNow).reason, twr::DROP_NON_FINITE);
  EXPECT_EQ(g.check(bad_error, kNow).reason, twr::DROP_NON_FINITE);
  EXPECT_EQ(g.check(huge, kNow).reason, twr::DROP_OUT_OF_LIMITS);
  EXPECT_EQ(g.check(mode, kNow).reason, twr::DROP_OUT_OF_LIMITS);
  EXPECT_EQ(g.check(command(1, 1), kNow).reason, twr::DROP_WRONG_ID);
  EXPECT_EQ(g.check(future_state, kNow).reason, twr::DROP_FUTURE_STAMP);
  EXPECT_EQ(g.drops().total, 6u);
}

TEST(DropCounts, MergedSumsAndKeepsTheLaterLastDrop) {
  DropCounts a, b;
  a.add(twr::DROP_WRONG_ID, 5, 4);
  b.add(twr::DROP_SEQ_BACKWARDS, 2, 9);
  b.add(twr::DROP_SEQ_BACKWARDS, 3, 9);
  const DropCounts m = DropCounts::merged(a, b);
  EXPECT_EQ(m.total, 3u);
  EXPECT_EQ(m.by_reason[twr::DROP_WRONG_ID], 1u);
  EXPECT_EQ(m.by_reason[twr::DROP_SEQ_BACKWARDS], 2u);
  EXPECT_EQ(m.last_reason, twr::DROP_SEQ_BACKWARDS);
  twr::SampleDrops idl;
  to_idl(m, "twr/1/state", idl);
  EXPECT_EQ(idl.total(), 3u);
  EXPECT_EQ(idl.last_detail().to_string(), "twr/1/state: seq backwards, seq 3 (last good 9)");
}

}  // namespace
}  // namespace twr::guard

namespace twr::guard {
namespace {

TEST(StateGuard, AStampBeforeTheClocksZeroIsDropped) {
  // CLOCK_MONOTONIC is never negative: a stamp far in the past is forged, and now - stamp
  // would overflow in the latency figures.
  StateGuard g(3);
  twr::RobotState s = state(3, 1);
  s.stamp_ns(std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(g.check(s, kNow).kind, Verdict::kDrop);
  EXPECT_EQ(g.drops().by_reason[twr::DROP_OUT_OF_LIMITS], 1u);
  CommandGuard c(2);
  twr::VelocityCommand cmd = command(2, 1);
  cmd.state_stamp_ns(-1);
  EXPECT_EQ(c.check(cmd, kNow).reason, twr::DROP_OUT_OF_LIMITS);
  cmd = command(2, 1);
  cmd.stamp_ns(std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(c.check(cmd, kNow).reason, twr::DROP_OUT_OF_LIMITS);
}

twr::Roster good_roster() {
  twr::Roster r;
  twr::RosterEntry e;
  e.id(0);
  e.target(-1);
  r.robots().push_back(e);
  r.dt(0.01);
  r.max_wheel_speed(1.5);
  r.track_width(0.3);
  return r;
}

TEST(RosterCheck, AcceptsAWorldsRosterAndNamesWhatIsWrong) {
  EXPECT_EQ(roster_fault(good_roster()), "");
  twr::Roster no_limit = good_roster();
  no_limit.max_wheel_speed(std::numeric_limits<double>::infinity());  // the paper's: none
  EXPECT_EQ(roster_fault(no_limit), "");
  struct Case {
    void (*edit)(twr::Roster&);
    const char* needle;
  };
  const Case cases[] = {
      {[](twr::Roster& r) { r.max_wheel_speed(0.0); }, "max_wheel_speed"},
      {[](twr::Roster& r) { r.max_wheel_speed(-1.0); }, "max_wheel_speed"},
      {[](twr::Roster& r) { r.max_wheel_speed(std::nan("")); }, "max_wheel_speed"},
      {[](twr::Roster& r) { r.track_width(0.0); }, "track_width"},
      {[](twr::Roster& r) { r.track_width(std::numeric_limits<double>::infinity()); }, "track_width"},
      {[](twr::Roster& r) { r.dt(-0.01); }, "dt"},
      {[](twr::Roster& r) { r.robots()[0].target(-7); }, "target"},
  };
  for (const Case& c : cases) {
    twr::Roster r = good_roster();
    c.edit(r);
    EXPECT_NE(roster_fault(r).find(c.needle), std::string::npos) << c.needle << ": " << roster_fault(r);
  }
}

TEST(StatusCheck, AcceptsAStatusAndNamesWhatIsWrong) {
  twr::TrackerStatus s;
  s.id(2);
  s.target(1);
  EXPECT_EQ(status_fault(s, 2), "");
  EXPECT_NE(status_fault(s, 3).find("id"), std::string::npos);
  twr::TrackerStatus nan = s;
  nan.spacing_l2(std::nan(""));
  EXPECT_NE(status_fault(nan, 2).find("non-finite"), std::string::npos);
  twr::TrackerStatus target = s;
  target.target(-9);
  EXPECT_NE(status_fault(target, 2).find("target"), std::string::npos);
}

}  // namespace
}  // namespace twr::guard

namespace twr::guard {
namespace {

TEST(Printable, ReceivedTextCarriesNoTerminalControl) {
  // ESC [ 2 J clears a terminal, BEL rings, CR rewrites the line, 0x9b is an 8-bit CSI,
  // 0xc3 0xa9 a UTF-8 letter: each byte outside 0x20-0x7e becomes '?'.
  EXPECT_EQ(printable("run \x1b[2J\x07" "done\r\n\x9b" "31m\xc3\xa9"), "run ?[2J?done???31m??");
  EXPECT_EQ(printable("world stopped by SIGINT"), "world stopped by SIGINT");
  twr::Roster r;
  r.detail("\x1b]0;owned\x07");  // an OSC that would set the terminal's title
  make_printable(r);
  EXPECT_EQ(r.detail().to_string(), "?]0;owned?");
  twr::TrackerStatus s;
  s.controller("2c\x1b[1m");
  s.detail("waiting\x1b[A");
  s.state_drops().last_detail("twr/1/state\x1b[K");
  make_printable(s);
  EXPECT_EQ(s.controller().to_string(), "2c?[1m");
  EXPECT_EQ(s.detail().to_string(), "waiting?[A");
  EXPECT_EQ(s.state_drops().last_detail().to_string(), "twr/1/state?[K");
  twr::WorldStatus w;
  w.cmd_drops().last_detail("\x1b" "c");
  make_printable(w);
  EXPECT_EQ(w.cmd_drops().last_detail().to_string(), "?c");
}

}  // namespace
}  // namespace twr::guard
