// protocol::RobotLoop: every rule of a robot process, in process, with fake time (no DDS).

#include "protocol/robot_loop.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace twr::protocol {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kT0 = 1000 * kS;  // the fake CLOCK_MONOTONIC at the robot's start
constexpr std::uint64_t kKey = 1000;

// A loop with a control function that counts its calls and answers u = 1 + seq.
struct Robot {
  explicit Robot(LoopConfig c = leader()) : config(c), loop(c, make_hooks(), kT0) {}

  static LoopConfig leader() {
    LoopConfig c;
    c.id = 0;
    c.process_name = "twr-leader";
    c.controller = "profile line";
    c.claim_key = kKey;
    return c;
  }
  static LoopConfig follower(std::uint32_t id = 1, std::uint32_t target = 0) {
    LoopConfig c = leader();
    c.id = id;
    c.target = target;
    c.process_name = "twr-follower-" + std::to_string(id);
    c.controller = "las";
    return c;
  }

  Hooks make_hooks() {
    Hooks h;
    h.control = [this](const State& own, const State* target, const StepClock&) {
      ++calls;
      Decision d;
      d.command.u = 1.0 + static_cast<double>(own.seq);
      d.command.r = target ? 0.5 : 0.0;
      d.command.mode = mode;
      d.compute_us = 10.0;
      return d;
    };
    h.input = [this](bool own, const State&, const StepClock&) {
      ++(own ? own_inputs : target_inputs);
    };
    h.new_run = [this] { ++new_runs; };
    return h;
  }

  // The world's state of robot `id` at step k (dt 0.01 s), written 100 us before `now`.
  static State state(std::uint32_t id, std::uint64_t k, std::int64_t now) {
    State s;
    s.id = id;
    s.seq = k;
    s.sim_time = 0.01 * static_cast<double>(k);
    s.stamp_ns = now - 100'000;
    s.x = static_cast<double>(k);
    return s;
  }
  Actions own(std::uint64_t k, std::int64_t now) {
    return loop.on_state(true, state(config.id, k, now), now);
  }
  Actions target(std::uint64_t k, std::int64_t now) {
    return loop.on_state(false, state(*config.target, k, now), now);
  }
  // A roster with this robot (and its target, unless dropped) in it.
  RosterIn roster(std::uint64_t epoch, bool lockstep = true) const {
    RosterIn r;
    r.lockstep = lockstep;
    r.epoch = epoch;
    r.state = RunState::kActive;
    if (config.target)
      r.robots.push_back({*config.target, static_cast<std::int32_t>(*config.target) - 1});
    r.robots.push_back({config.id, config.target ? static_cast<std::int32_t>(*config.target) : -1});
    return r;
  }

  LoopConfig config;
  Mode mode = Mode::kTrack;
  int calls = 0, own_inputs = 0, target_inputs = 0, new_runs = 0;
  RobotLoop loop;
};

bool all_zero_hold(const std::vector<Command>& cmds) {
  for (const Command& c : cmds) {
    if (c.mode != Mode::kHold || c.u != 0.0 || c.r != 0.0) return false;
  }
  return !cmds.empty();
}

bool has_note(const Actions& a, const std::string& text) {
  for (const std::string& n : a.notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(RobotLoop, AnswersAStepOnceAndResendsTheSameCommandWhenTheWorldResends) {
  Robot r;
  const Actions first = r.own(0, kT0 + 10 * kMs);
  ASSERT_EQ(first.commands.size(), 1u);
  const Command c = first.commands[0];
  EXPECT_EQ(c.state_seq, 0u);
  EXPECT_EQ(c.seq, 0u);
  EXPECT_EQ(c.mode, Mode::kTrack);
  EXPECT_DOUBLE_EQ(c.u, 1.0);
  EXPECT_EQ(r.loop.phase(), Phase::kTracking);
  // The lockstep world re-sends state 0 (a new stamp): the same command again, no control call.
  const Actions again = r.own(0, kT0 + 30 * kMs);
  ASSERT_EQ(again.commands.size(), 1u);
  EXPECT_EQ(again.commands[0].seq, c.seq);
  EXPECT_EQ(again.commands[0].stamp_ns, c.stamp_ns);
  EXPECT_DOUBLE_EQ(again.commands[0].u, c.u);
  EXPECT_EQ(r.calls, 1);
  EXPECT_EQ(r.own_inputs, 1) << "a repeated state is no new input";
  const Actions next = r.own(1, kT0 + 40 * kMs);
  ASSERT_EQ(next.commands.size(), 1u);
  EXPECT_EQ(next.commands[0].seq, 1u);
  EXPECT_EQ(next.commands[0].state_seq, 1u);
  EXPECT_EQ(r.calls, 2);
}

TEST(RobotLoop, IgnoresOlderSteps) {
  Robot r;
  ASSERT_EQ(r.own(5, kT0 + kMs).commands.size(), 1u);
  const Actions old = r.own(3, kT0 + 2 * kMs);
  EXPECT_TRUE(old.commands.empty());
  EXPECT_EQ(r.calls, 1);
  EXPECT_EQ(r.own_inputs, 1);
}

TEST(RobotLoop, AFollowerAnswersOnlyWhenItsOwnAndTheTargetsStateAreOfOneStep) {
  Robot r(Robot::follower());
  EXPECT_TRUE(r.own(0, kT0 + kMs).commands.empty());
  const Actions a = r.target(0, kT0 + 2 * kMs);
  ASSERT_EQ(a.commands.size(), 1u);
  EXPECT_EQ(a.commands[0].state_seq, 0u);
  EXPECT_DOUBLE_EQ(a.commands[0].r, 0.5) << "the control function saw the target";
  // The target's state first this time: the answer comes with the own state.
  EXPECT_TRUE(r.target(1, kT0 + 3 * kMs).commands.empty());
  EXPECT_EQ(r.own(1, kT0 + 4 * kMs).commands.size(), 1u);
  EXPECT_EQ(r.calls, 2);
}

TEST(RobotLoop, ALostTargetStateLeavesItsStepUnansweredAndALateOneIsTooOld) {
  Robot r(Robot::follower());
  r.target(0, kT0 + kMs);
  ASSERT_EQ(r.own(0, kT0 + kMs).commands.size(), 1u);
  // Step 1's target state is lost: own state 1 waits; step 2 pairs and is answered.
  EXPECT_TRUE(r.own(1, kT0 + 11 * kMs).commands.empty());
  EXPECT_TRUE(r.own(2, kT0 + 21 * kMs).commands.empty());
  const Actions two = r.target(2, kT0 + 22 * kMs);
  ASSERT_EQ(two.commands.size(), 1u);
  EXPECT_EQ(two.commands[0].state_seq, 2u);
  // Step 1's target state arrives late: older than the newest, nothing acts on it.
  EXPECT_TRUE(r.target(1, kT0 + 23 * kMs).commands.empty());
  EXPECT_EQ(r.calls, 2);
}

TEST(RobotLoop, RateModeRunsTheControllerOnTicksOnTheNewestStates) {
  LoopConfig c = Robot::leader();
  c.rate_hz = 10.0;
  Robot r(c);
  EXPECT_EQ(r.loop.next_tick_ns(kT0), kT0 + 50 * kMs)
      << "the 50 ms tick comes before the 100 ms control";
  EXPECT_TRUE(r.own(0, kT0 + 10 * kMs).commands.empty());
  EXPECT_TRUE(r.own(1, kT0 + 20 * kMs).commands.empty());
  EXPECT_TRUE(r.loop.tick(kT0 + 50 * kMs).commands.empty());
  EXPECT_EQ(r.loop.next_tick_ns(kT0 + 60 * kMs), kT0 + 100 * kMs);
  const Actions a = r.loop.tick(kT0 + 100 * kMs);
  ASSERT_EQ(a.commands.size(), 1u);
  EXPECT_EQ(a.commands[0].state_seq, 1u);
  // No new state since: the next control time passes without a command.
  EXPECT_TRUE(r.loop.tick(kT0 + 200 * kMs).commands.empty());
  r.own(2, kT0 + 250 * kMs);
  EXPECT_EQ(r.loop.tick(kT0 + 300 * kMs).commands.size(), 1u);
  EXPECT_EQ(r.calls, 2);
}

TEST(RobotLoop, RejectsARateBelowOneTenthHertz) {
  LoopConfig c = Robot::leader();
  c.rate_hz = 0.05;
  EXPECT_THROW(RobotLoop(c, Hooks{}, kT0), std::invalid_argument);
}

TEST(RobotLoop, NoStateWithinTheStartTimeoutIsAnError) {
  LoopConfig c = Robot::leader();
  c.start_timeout_s = 2.0;
  c.domain = 42;
  Robot r(c);
  EXPECT_FALSE(r.loop.tick(kT0 + 2 * kS).exit);
  const Actions a = r.loop.tick(kT0 + 2 * kS + kMs);
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kError);
  EXPECT_NE(a.exit->why.find("no state from the world on domain 42 within 2 s"), std::string::npos)
      << a.exit->why;
  EXPECT_EQ(r.loop.phase(), Phase::kDone);
  EXPECT_TRUE(r.own(0, kT0 + 3 * kS).commands.empty()) << "done: nothing more";
}

TEST(RobotLoop, SilenceWithWorldLostExitIsAnErrorAfterTheSilenceTimeout) {
  LoopConfig c = Robot::leader();
  c.world_lost = LoopConfig::WorldLost::kExit;
  c.silence_timeout_s = 5.0;
  Robot r(c);
  r.own(0, kT0 + kS);
  EXPECT_FALSE(r.loop.tick(kT0 + 5 * kS).exit);
  EXPECT_TRUE(r.loop.tick(kT0 + 5 * kS).commands.empty()) << "no hold with exit";
  const Actions a = r.loop.tick(kT0 + 6 * kS + kMs);
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kError);
  EXPECT_EQ(a.exit->why, "the world went silent: no state for 5 s");
}

TEST(RobotLoop, SilenceHoldsWritingZeroHoldCommandsEveryHalfSecondUntilStatesComeBack) {
  Robot r;
  r.own(0, kT0);
  EXPECT_TRUE(r.loop.tick(kT0 + 500 * kMs).commands.empty()) << "not yet stale";
  const Actions a = r.loop.tick(kT0 + 550 * kMs);
  EXPECT_EQ(r.loop.phase(), Phase::kHolding);
  EXPECT_EQ(a.commands.size(), 2u) << "a zero HOLD, written twice";
  EXPECT_TRUE(all_zero_hold(a.commands));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(a.status->health, Health::kStaleInput);
  EXPECT_NE(a.status->detail.find("no state from the world for 0.5 s: holding"), std::string::npos)
      << a.status->detail;
  EXPECT_TRUE(has_note(a, "holding (zero command) until a world runs"));
  EXPECT_TRUE(r.loop.tick(kT0 + 1000 * kMs).commands.empty()) << "once per 500 ms";
  const Actions b = r.loop.tick(kT0 + 1050 * kMs);
  EXPECT_TRUE(all_zero_hold(b.commands));
  EXPECT_TRUE(b.notes.empty()) << "announced once";
  // The world comes back: tracking again.
  EXPECT_EQ(r.own(1, kT0 + 1100 * kMs).commands.size(), 1u);
  EXPECT_EQ(r.loop.phase(), Phase::kTracking);
}

TEST(RobotLoop, ANewWorldAfterALostOneResumes) {
  Robot r;
  r.loop.on_roster(r.roster(1), kT0);
  r.own(0, kT0);
  r.own(1, kT0 + 10 * kMs);
  r.loop.tick(kT0 + 600 * kMs);
  ASSERT_EQ(r.loop.phase(), Phase::kHolding);
  const Actions a = r.loop.on_roster(r.roster(2), kT0 + 2 * kS);
  EXPECT_TRUE(has_note(a, "a new world run (epoch 2): resuming"));
  EXPECT_EQ(r.new_runs, 1) << "the follower's history goes";
  EXPECT_EQ(r.loop.phase(), Phase::kTracking);
  // The new world starts again at step 0: answered, with TRACK.
  const Actions s = r.own(0, kT0 + 2 * kS + 10 * kMs);
  ASSERT_EQ(s.commands.size(), 1u);
  EXPECT_EQ(s.commands[0].mode, Mode::kTrack);
  EXPECT_EQ(s.commands[0].state_seq, 0u);
}

TEST(RobotLoop, ANewWorldWithStayAnswersZeroHoldUntilResumed) {
  LoopConfig c = Robot::leader();
  c.resume_on_new_world = false;
  Robot r(c);
  r.loop.on_roster(r.roster(1), kT0);
  r.own(0, kT0);
  EXPECT_TRUE(r.loop.on_resume(kT0 + kMs).notes.empty()) << "a resume while tracking means nothing";
  r.loop.tick(kT0 + 600 * kMs);
  const Actions a = r.loop.on_roster(r.roster(2), kT0 + kS);
  EXPECT_TRUE(has_note(a, "staying stopped until SIGUSR1"));
  EXPECT_EQ(r.loop.phase(), Phase::kStopped);
  const Actions s = r.own(0, kT0 + kS + 10 * kMs);
  EXPECT_TRUE(all_zero_hold(s.commands)) << "stopped: the tracker runs, the robot stays";
  EXPECT_EQ(r.calls, 2);
  ASSERT_TRUE(s.status);
  EXPECT_EQ(s.status->health, Health::kWaiting);
  EXPECT_EQ(s.status->detail, "stopped: the world restarted; SIGUSR1 resumes");
  EXPECT_TRUE(all_zero_hold(r.own(1, kT0 + kS + 20 * kMs).commands)) << "still stopped";
  EXPECT_TRUE(has_note(r.loop.on_resume(kT0 + kS + 25 * kMs), "told to resume"));
  EXPECT_EQ(r.loop.phase(), Phase::kTracking);
  const Actions t = r.own(2, kT0 + kS + 30 * kMs);
  ASSERT_EQ(t.commands.size(), 1u);
  EXPECT_EQ(t.commands[0].mode, Mode::kTrack);
}

TEST(RobotLoop, RetargetsWhenTheRosterDropsTheTarget) {
  LoopConfig c = Robot::follower(2, 1);
  c.retarget_on_lost = true;
  Robot r(c);
  r.loop.on_roster(r.roster(1), kT0);
  r.target(0, kT0 + kMs);
  ASSERT_EQ(r.own(0, kT0 + kMs).commands.size(), 1u);
  RosterIn without;   // robot 1 left; robot 2 now tracks the robot 1 tracked (0)
  without.epoch = 1;  // the same run (only the first roster of a run sets the epoch here)
  without.lockstep = true;
  without.state = RunState::kActive;
  without.robots = {{0, -1}, {2, 0}};
  const Actions a = r.loop.on_roster(without, kT0 + 10 * kMs);
  ASSERT_TRUE(a.retarget);
  EXPECT_EQ(*a.retarget, 0u);
  EXPECT_EQ(r.loop.target(), 0u);
  EXPECT_TRUE(has_note(a, "target 1 left the world: now tracking 0"));
  EXPECT_FALSE(a.exit);
  EXPECT_EQ(r.new_runs, 1);
  // Answers again once the new target's state pairs with its own.
  EXPECT_TRUE(r.own(1, kT0 + 20 * kMs).commands.empty());
  EXPECT_EQ(
      r.loop.on_state(false, Robot::state(0, 1, kT0 + 21 * kMs), kT0 + 21 * kMs).commands.size(),
      1u);
}

TEST(RobotLoop, HoldsWhenTheTargetLeavesAndRetargetIsOff) {
  Robot r(Robot::follower(2, 1));
  r.loop.on_roster(r.roster(1), kT0);
  RosterIn without = r.roster(1);
  without.robots = {{0, -1}, {2, 0}};
  const Actions a = r.loop.on_roster(without, kT0 + 10 * kMs);
  EXPECT_FALSE(a.retarget);
  EXPECT_FALSE(a.exit);
  EXPECT_EQ(r.loop.phase(), Phase::kHolding);
  EXPECT_TRUE(all_zero_hold(a.commands));
  EXPECT_TRUE(has_note(a, "target 1 left the world: holding (zero command)"));
  // Own states go on; no answer without the target, the hold goes on every 500 ms.
  EXPECT_TRUE(r.own(0, kT0 + 20 * kMs).commands.empty());
  EXPECT_EQ(r.loop.phase(), Phase::kHolding);
  EXPECT_TRUE(all_zero_hold(r.loop.tick(kT0 + 520 * kMs).commands));
}

TEST(RobotLoop, ARosterThatNamesAnotherTargetIsAnError) {
  Robot r(Robot::follower(2, 1));
  RosterIn roster = r.roster(1);
  roster.robots = {{0, -1}, {1, 0}, {2, 0}};  // robot 1 is there, but 2 tracks 0
  const Actions a = r.loop.on_roster(roster, kT0);
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kError);
  EXPECT_EQ(a.exit->why, "the world's roster has robot 2 tracking 0, this process tracks 1");
  Robot missing;
  RosterIn none = missing.roster(1);
  none.robots = {{5, -1}};
  ASSERT_TRUE(missing.loop.on_roster(none, kT0).exit);
}

TEST(RobotLoop, AFollowerLooksAtNoStateUntilTheRosterSaysTheWorldsMode) {
  LoopConfig c = Robot::follower();
  c.wait_for_roster = true;
  Robot r(c);
  EXPECT_FALSE(r.loop.accepts_states());
  r.target(0, kT0 + kMs);
  EXPECT_TRUE(r.own(0, kT0 + kMs).commands.empty());
  EXPECT_EQ(r.own_inputs + r.target_inputs, 0);
  r.loop.on_roster(r.roster(1), kT0 + 2 * kMs);
  EXPECT_TRUE(r.loop.accepts_states());
  r.target(0, kT0 + 3 * kMs);
  EXPECT_EQ(r.own(0, kT0 + 3 * kMs).commands.size(), 1u);
}

TEST(RobotLoop, ClaimASettledClaimantKeepsTheIdAndTheNewcomerLeaves) {
  Robot r(Robot::follower());
  const Actions a =
      r.loop.on_claim(ClaimIn{kKey + 5, true, "twr-follower (pid 77)"}, kT0 + 100 * kMs);
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kIdInUse);
  EXPECT_EQ(a.exit->why,
            "robot id 1 is already taken by twr-follower (pid 77), which holds it; this process "
            "does not start");
  EXPECT_EQ(r.loop.phase(), Phase::kDone);
}

TEST(RobotLoop, ClaimARunningRobotIsNeverEvicted) {
  Robot r;
  r.own(0, kT0 + 10 * kMs);
  ASSERT_EQ(r.loop.phase(), Phase::kTracking);
  EXPECT_FALSE(r.loop.claim_settled(kT0 + kClaimSettleNs - 1));
  ASSERT_TRUE(r.loop.claim_settled(kT0 + kClaimSettleNs));
  // A late duplicate that says it is settled too, with a lower key: this robot goes on.
  const Actions a = r.loop.on_claim(ClaimIn{1, true, "twr-leader (pid 99)"}, kT0 + kClaimSettleNs);
  EXPECT_FALSE(a.exit);
  EXPECT_TRUE(has_note(a, "this process holds the id and goes on"));
  EXPECT_TRUE(r.loop.on_claim(ClaimIn{1, true, "twr-leader (pid 99)"}, kT0 + 2 * kS).notes.empty())
      << "reported once per claimant";
  EXPECT_EQ(r.own(1, kT0 + 2 * kS).commands.size(), 1u);
  // Its status says it holds the id: the duplicate reads that and leaves.
  const Actions tick = r.loop.on_dropped(kT0 + 2 * kS);
  ASSERT_TRUE(tick.status);
  EXPECT_TRUE(tick.status->claim_settled);
  EXPECT_EQ(tick.status->claim_key, kKey);
}

TEST(RobotLoop, ClaimAForgedStatusWithNoClaimIsIgnored) {
  // A status with its claim fields left zero (the old claim_ns = 0 forgery), even before
  // this robot's claim settles.
  Robot r;
  EXPECT_FALSE(r.loop.on_claim(ClaimIn{0, true, "process (pid 0)"}, kT0 + kMs).exit);
  EXPECT_FALSE(r.loop.on_claim(ClaimIn{0, false, "process (pid 0)"}, kT0 + kMs).exit);
  EXPECT_EQ(r.own(0, kT0 + 2 * kMs).commands.size(), 1u);
}

TEST(RobotLoop, ClaimOfTwoStartedAtOnceTheLowerKeyStays) {
  Robot low(Robot::follower());
  EXPECT_FALSE(
      low.loop.on_claim(ClaimIn{kKey + 1, false, "twr-follower (pid 2)"}, kT0 + 100 * kMs).exit);
  EXPECT_FALSE(low.loop.on_claim(ClaimIn{kKey, false, "itself"}, kT0 + 100 * kMs).exit)
      << "its own status";
  Robot high(Robot::follower());
  const Actions a =
      high.loop.on_claim(ClaimIn{kKey - 1, false, "twr-follower (pid 1)"}, kT0 + 100 * kMs);
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kIdInUse);
  EXPECT_NE(a.exit->why.find(
                "robot id 1 is already taken by twr-follower (pid 1), started at the same time"),
            std::string::npos)
      << a.exit->why;
}

TEST(RobotLoop, SilentAfterWritesNoAnswerFromThatSimTimeOn) {
  LoopConfig c = Robot::leader();
  c.silent_after_s = 0.045;
  Robot r(c);
  EXPECT_EQ(r.own(4, kT0 + kMs).commands.size(), 1u);  // sim time 0.04
  const Actions silent = r.own(5, kT0 + 2 * kMs);      // 0.05
  EXPECT_TRUE(silent.commands.empty());
  EXPECT_TRUE(r.own(5, kT0 + 3 * kMs).commands.empty()) << "no re-send either";
  EXPECT_EQ(r.calls, 2) << "the robot keeps running";
  EXPECT_EQ(r.loop.commands_sent(), 2u);
  // A stop still writes its HOLD.
  EXPECT_TRUE(all_zero_hold(r.loop.on_stop(15, kT0 + 4 * kMs).commands));
}

TEST(RobotLoop, AStopWritesAZeroHoldThenExits128PlusTheSignal) {
  Robot r;
  r.own(0, kT0 + kMs);
  const Actions a = r.loop.on_stop(15, kT0 + 2 * kMs);
  EXPECT_EQ(a.commands.size(), 2u);
  EXPECT_TRUE(all_zero_hold(a.commands));
  EXPECT_EQ(a.commands[0].seq, 1u) << "the next command seq";
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kEnd);
  EXPECT_EQ(a.exit->code, 128 + 15);
  EXPECT_FALSE(r.loop.on_stop(2, kT0 + 3 * kMs).exit) << "exits once";
}

TEST(RobotLoop, TheRosterSaysFinishedExit0OrAbortedExit2) {
  Robot done;
  RosterIn finished = done.roster(1);
  finished.state = RunState::kFinished;
  const Actions a = done.loop.on_roster(finished, kT0);
  ASSERT_TRUE(a.exit);
  EXPECT_EQ(a.exit->kind, Exit::Kind::kEnd);
  EXPECT_EQ(a.exit->code, 0);
  Robot aborted;
  RosterIn abort = aborted.roster(1);
  abort.state = RunState::kAborted;
  abort.detail = "robot 3 sent no command";
  const Actions b = aborted.loop.on_roster(abort, kT0);
  ASSERT_TRUE(b.exit);
  EXPECT_EQ(b.exit->code, 2);
  EXPECT_TRUE(has_note(b, "the world aborted the run: robot 3 sent no command"));
}

TEST(RobotLoop, TheStatusComesAt10HzOfSimTimeOnAnswers) {
  Robot r;
  int statuses = 0;
  for (std::uint64_t k = 0; k < 100; ++k) {  // 1 s of sim time at dt 0.01
    const Actions a = r.own(k, kT0 + static_cast<std::int64_t>(k) * kMs);
    if (a.status) {
      ++statuses;
      EXPECT_EQ(a.status->state_seq % 10, 0u) << "at the 0.1 s ticks";
      EXPECT_EQ(a.status->health, Health::kOk);
      EXPECT_EQ(a.status->commands_sent, k + 1);
      EXPECT_DOUBLE_EQ(a.status->loop_mean_us, 10.0);
      EXPECT_EQ(a.status->controller, "profile line");
    }
  }
  EXPECT_EQ(statuses, static_cast<int>(kStatusRateHz));
}

TEST(RobotLoop, BeforeItsFirstAnswerTheStatusSaysWhatTheRobotWaitsFor) {
  Robot r(Robot::follower());
  const Actions first = r.loop.start(kT0);
  ASSERT_TRUE(first.status);
  EXPECT_EQ(first.status->health, Health::kWaiting);
  EXPECT_EQ(first.status->detail, "waiting for the world");
  EXPECT_EQ(first.status->claim_key, kKey);
  EXPECT_FALSE(first.status->claim_settled);
  EXPECT_FALSE(r.loop.tick(kT0 + 400 * kMs).status) << "every 500 ms";
  r.own(0, kT0 + 450 * kMs);
  const Actions later = r.loop.tick(kT0 + 500 * kMs);
  ASSERT_TRUE(later.status);
  EXPECT_EQ(later.status->detail, "waiting for target 0");
  // A dropped sample: the status again at once.
  const Actions drop = r.loop.on_dropped(kT0 + 510 * kMs);
  ASSERT_TRUE(drop.status);
  const Actions settled = r.loop.tick(kT0 + kClaimSettleNs + 10 * kMs);
  ASSERT_TRUE(settled.status);
  EXPECT_TRUE(settled.status->claim_settled);
}

TEST(RobotLoop, HopAndJitterComeFromThePassedInTimes) {
  Robot r;
  for (std::uint64_t k = 0; k < 11; ++k) {
    const std::int64_t now = kT0 + static_cast<std::int64_t>(k) * 10 * kMs;
    r.loop.on_state(true, Robot::state(0, k, now), now);  // written 100 us before now
  }
  const Actions a = r.loop.on_dropped(kT0 + 200 * kMs);
  ASSERT_TRUE(a.status);
  EXPECT_NEAR(a.status->hop_p50_us, 100.0, 1.0);
  EXPECT_NEAR(a.status->hop_max_us, 100.0, 1.0);
  EXPECT_NEAR(a.status->jitter_us, 0.0, 1.0) << "every 10 ms exactly";
}

}  // namespace
}  // namespace twr::protocol
