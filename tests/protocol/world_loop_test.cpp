// The world's rules (protocol/world_loop.hpp), in process with fake time.

#include "protocol/world_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace twr::protocol {
namespace {

constexpr std::int64_t kMs = 1'000'000;

WorldLoopConfig lockstep_config(std::size_t n = 2) {
  WorldLoopConfig c;
  c.robots = n;
  for (std::size_t i = 0; i < n; ++i) c.labels.push_back("robot " + std::to_string(i));
  c.lockstep = true;
  c.steps = 100;
  c.dt = 0.01;
  c.resend_ns = 20 * kMs;
  c.silence_ns = 5000 * kMs;
  return c;
}

WorldLoopConfig realtime_config(std::size_t n = 1) {
  WorldLoopConfig c = lockstep_config(n);
  c.lockstep = false;
  c.steps = 0;
  c.dt = 0.01;  // 100 Hz: period 10 ms
  c.cmd_timeout_ns = 500 * kMs;
  return c;
}

Command cmd(std::size_t robot, std::uint64_t writer, std::uint64_t seq, std::uint64_t state_seq,
            std::int64_t t, Mode mode = Mode::kTrack, double u = 1.0, double r = 0.1) {
  Command c;
  c.robot = robot;
  c.writer = writer;
  c.seq = seq;
  c.state_seq = state_seq;
  c.mode = mode;
  c.u = u;
  c.r = r;
  c.received_ns = t;
  return c;
}

bool has(const std::vector<Action>& a, Action::Kind kind) {
  return std::any_of(a.begin(), a.end(), [&](const Action& x) { return x.kind == kind; });
}

const Action* find(const std::vector<Action>& a, Action::Kind kind) {
  for (const Action& x : a) {
    if (x.kind == kind) return &x;
  }
  return nullptr;
}

// Lockstep: every robot answers step k with writer key 100 + i, seq k.
void answer_step(WorldLoop& loop, std::int64_t t) {
  const std::uint64_t k = loop.step();
  for (std::size_t i = 0; i < loop.size(); ++i) loop.on_command(cmd(i, 100 + i, k, k, t));
}

TEST(WorldLoop, LockstepStepsOnceEveryAnswerIsIn) {
  WorldLoop loop(lockstep_config(2));
  const auto& a0 = loop.start(0);
  ASSERT_TRUE(has(a0, Action::kPublishStates));
  EXPECT_FALSE(has(loop.on_command(cmd(0, 100, 0, 0, kMs)), Action::kStep));
  EXPECT_EQ(loop.verdict(), Verdict::kAnswer);
  EXPECT_EQ(loop.step(), 0u);
  const auto& a = loop.on_command(cmd(1, 101, 0, 0, 2 * kMs, Mode::kTrack, 0.5, -0.2));
  ASSERT_GE(a.size(), 3u);
  EXPECT_EQ(a[0].kind, Action::kRecord);
  EXPECT_EQ(a[0].k, 0u);
  EXPECT_EQ(a[1].kind, Action::kStep);
  EXPECT_EQ(a[2].kind, Action::kPublishStates);
  EXPECT_EQ(a[2].k, 1u);
  EXPECT_EQ(loop.step(), 1u);
  EXPECT_EQ(loop.plan()[1].velocity.u, 0.5);
  EXPECT_EQ(loop.plan()[1].velocity.r, -0.2);
}

TEST(WorldLoop, LockstepEndsAfterTheLastStepIsRecorded) {
  WorldLoopConfig c = lockstep_config(1);
  c.steps = 3;
  WorldLoop loop(c);
  loop.start(0);
  for (int k = 0; k < 3; ++k) answer_step(loop, k * kMs);
  const auto& a = loop.on_command(cmd(0, 100, 3, 3, 10 * kMs));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].kind, Action::kRecord);
  EXPECT_EQ(a[1].kind, Action::kEnd);
  EXPECT_EQ(a[1].code, EndCode::kFinished);
  EXPECT_TRUE(loop.ended());
}

TEST(WorldLoop, LockstepResendsWhileAnswersAreMissing) {
  WorldLoop loop(lockstep_config(2));
  loop.start(0);
  loop.on_command(cmd(0, 100, 0, 0, kMs));
  EXPECT_TRUE(loop.tick(10 * kMs).empty());  // not yet a resend period
  const auto& a = loop.tick(20 * kMs);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, Action::kResend);
  EXPECT_EQ(a[0].k, 0u);
  EXPECT_TRUE(loop.tick(30 * kMs).empty());
  EXPECT_TRUE(has(loop.tick(40 * kMs), Action::kResend));
  EXPECT_EQ(loop.resends(), 2u);
}

TEST(WorldLoop, LockstepDuplicateAnswerIsIgnored) {
  WorldLoop loop(lockstep_config(2));
  loop.start(0);
  loop.on_command(cmd(0, 100, 0, 0, kMs, Mode::kTrack, 1.0, 0.0));
  // A re-sent answer with the same seq (a repeat), and another with a new seq: neither
  // replaces the first nor counts as robot 1's answer.
  EXPECT_TRUE(loop.on_command(cmd(0, 100, 0, 0, 2 * kMs)).empty());
  EXPECT_EQ(loop.verdict(), Verdict::kIgnored);
  EXPECT_TRUE(loop.on_command(cmd(0, 100, 1, 0, 3 * kMs, Mode::kTrack, 9.0, 0.0)).empty());
  EXPECT_EQ(loop.verdict(), Verdict::kIgnored);
  EXPECT_EQ(loop.step(), 0u);
  loop.on_command(cmd(1, 101, 0, 0, 4 * kMs));
  EXPECT_EQ(loop.step(), 1u);
  EXPECT_EQ(loop.plan()[0].velocity.u, 1.0);
  EXPECT_EQ(loop.drops(), 0u);
}

TEST(WorldLoop, LockstepSilentRobotAbortsNamed) {
  WorldLoop loop(lockstep_config(2));
  loop.start(0);
  loop.on_command(cmd(0, 100, 0, 0, kMs));
  for (std::int64_t t = 20 * kMs; t <= 5000 * kMs; t += 20 * kMs) {
    loop.on_command(cmd(0, 100, 0, 0, t));  // robot 0 keeps re-sending: alive
    ASSERT_FALSE(has(loop.tick(t), Action::kEnd)) << t;
  }
  const auto& a = loop.tick(5001 * kMs);
  const Action* end = find(a, Action::kEnd);
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end->code, EndCode::kAborted);
  EXPECT_EQ(end->why, "robot 1 answered no state for 5 s (step 0)");
}

TEST(WorldLoop, LockstepRestartedWriterIsHeard) {
  // A follower killed and restarted: the new process is a new writer counting from seq
  // 0. Once the old writer has been silent for the takeover time (0.5 s) its answers are
  // taken (the old rule kept one seq per robot and ignored them: the run aborted).
  WorldLoop loop(lockstep_config(2));
  loop.start(0);
  for (int k = 0; k < 50; ++k) answer_step(loop, k * kMs);
  ASSERT_EQ(loop.step(), 50u);
  loop.on_command(cmd(0, 100, 50, 50, 60 * kMs));
  loop.on_command(cmd(1, 999, 0, 50, 61 * kMs));  // the old writer was heard 12 ms ago
  EXPECT_NE(loop.verdict(), Verdict::kAnswer);
  EXPECT_EQ(loop.step(), 50u);
  loop.on_command(cmd(1, 999, 0, 50, 560 * kMs));  // the same answer again, 511 ms on: taken
  EXPECT_EQ(loop.verdict(), Verdict::kAnswer);
  EXPECT_EQ(loop.step(), 51u);
  loop.on_command(cmd(0, 100, 51, 51, 562 * kMs));
  loop.on_command(cmd(1, 999, 1, 51, 563 * kMs));
  EXPECT_EQ(loop.step(), 52u);
  // The old writer, were it to come back, is now the other one.
  loop.on_command(cmd(1, 101, 50, 52, 564 * kMs));
  EXPECT_NE(loop.verdict(), Verdict::kAnswer);
}

TEST(WorldLoop, AnotherWritersCommandsAreNotUsedWhileTheRobotsOwnLives) {
  // An injector copying robot 0's commands: the same seq with other content, a lower
  // seq (dropped and counted, as the per-robot seq rule did), and a higher seq with a
  // plausible state_seq (not used). The robot's own commands move it.
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  loop.on_command(cmd(0, 1, 10, 0, kMs, Mode::kTrack, 1.0, 0.0));
  loop.on_command(cmd(0, 2, 10, 0, 2 * kMs, Mode::kTrack, 3.0, 0.0));
  EXPECT_EQ(loop.verdict(), Verdict::kDropped);
  EXPECT_EQ(loop.drop(), Drop::kSeqRepeated);
  loop.on_command(cmd(0, 3, 9, 0, 3 * kMs, Mode::kTrack, 3.0, 0.0));
  EXPECT_EQ(loop.drop(), Drop::kSeqBackwards);
  loop.on_command(cmd(0, 4, 11, 0, 4 * kMs, Mode::kTrack, 3.0, 0.0));
  EXPECT_EQ(loop.verdict(), Verdict::kIgnored);
  loop.tick(10 * kMs);
  EXPECT_EQ(loop.plan()[0].velocity.u, 1.0);
  EXPECT_EQ(loop.robot(0).drops_seq, 2u);
}

TEST(WorldLoop, NewWritersNeverEvictTheRobotsOwn) {
  // The table holds kMaxWriters (8) writers per robot. A forger sends one command from
  // each of 8 new writers between two of the robot's own: none of them evicts the robot's
  // writer, so none is used while it lives, and the robot's next command moves it.
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  loop.on_command(cmd(0, 1, 10, 0, kMs, Mode::kTrack, 1.0, 0.0));
  ASSERT_EQ(loop.verdict(), Verdict::kAnswer);
  for (std::uint64_t w = 0; w < 8; ++w) {
    loop.on_command(cmd(0, 200 + w, 11 + w, 0, (2 + w) * kMs, Mode::kTrack, 3.0, 0.0));
    EXPECT_TRUE(loop.verdict() == Verdict::kIgnored || loop.verdict() == Verdict::kDropped)
        << "forged writer " << 200 + w << " was used";
  }
  loop.tick(10 * kMs);
  EXPECT_EQ(loop.plan()[0].velocity.u, 1.0);
  loop.on_command(cmd(0, 1, 11, 0, 11 * kMs, Mode::kTrack, 1.5, 0.0));
  EXPECT_TRUE(loop.verdict() == Verdict::kAnswer || loop.verdict() == Verdict::kKept);
  loop.tick(20 * kMs);
  EXPECT_EQ(loop.plan()[0].velocity.u, 1.5);
}

TEST(WorldLoop, ForgedFutureStateSeqIsDroppedAndLocksNothing) {
  // A foreign writer on robot 0's topic sends seq and state_seq 1,000,000 + k: no answer
  // (the world has not published those states), counted. After it stops, the genuine
  // writer's commands are applied: robot 0 is not braked.
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  std::int64_t t = 0;
  std::uint64_t seq = 0;
  for (int k = 0; k < 200; ++k) {
    t = loop.next_deadline();
    if (k >= 50 && k < 150) {
      loop.on_command(cmd(0, 666, 1'000'000 + k, 1'000'000 + k, t - 2 * kMs));
      EXPECT_EQ(loop.verdict(), Verdict::kDropped);
    }
    loop.on_command(cmd(0, 100, seq++, loop.step(), t - kMs));
    loop.tick(t);
  }
  EXPECT_EQ(loop.robot(0).drops_unpublished, 100u);
  EXPECT_FALSE(loop.plan()[0].braking);
  EXPECT_EQ(loop.plan()[0].velocity.u, 1.0);
  EXPECT_EQ(loop.robot(0).late_steps, 0u);
}

TEST(WorldLoop, ForgedFutureStateSeqIsNoLockstepAnswer) {
  WorldLoop loop(lockstep_config(1));
  loop.start(0);
  loop.on_command(cmd(0, 666, 1'000'000, 1'000'000, kMs));
  EXPECT_EQ(loop.verdict(), Verdict::kDropped);
  EXPECT_EQ(loop.step(), 0u);
  loop.on_command(cmd(0, 100, 0, 0, 2 * kMs));
  EXPECT_EQ(loop.step(), 1u);
}

TEST(WorldLoop, SeqIsCountedPerWriter) {
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  loop.on_command(cmd(0, 1, 1'000'000, 0, kMs));  // a huge seq from one writer...
  EXPECT_EQ(loop.verdict(), Verdict::kAnswer);
  loop.on_command(cmd(0, 2, 5, 0, 600 * kMs));  // ...does not hold back another's once it is silent
  EXPECT_NE(loop.verdict(), Verdict::kDropped);
  loop.on_command(cmd(0, 2, 4, 0, 601 * kMs));  // but a writer's own seq must not go back
  EXPECT_EQ(loop.verdict(), Verdict::kDropped);
  EXPECT_EQ(loop.drop(), Drop::kSeqBackwards);
  EXPECT_EQ(loop.robot(0).drops_seq, 1u);
  loop.on_command(cmd(0, 2, 5, 0, 602 * kMs));  // and the same seq again is a repeat, kept
  EXPECT_EQ(loop.verdict(), Verdict::kKept);
}

TEST(WorldLoop, ASecondWriterIsReported) {
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  EXPECT_FALSE(has(loop.on_command(cmd(0, 1, 0, 0, kMs)), Action::kWriters));
  const auto& a = loop.on_command(cmd(0, 2, 0, 0, 2 * kMs));
  const Action* w = find(a, Action::kWriters);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->robot, 0u);
  EXPECT_EQ(w->count, 2u);
  EXPECT_EQ(loop.robot(0).writers, 2u);
  // Reported once per change, not per sample.
  EXPECT_FALSE(has(loop.on_command(cmd(0, 2, 1, 0, 3 * kMs)), Action::kWriters));
  // Writer 2 silent for longer than the window: one writer again.
  loop.on_command(cmd(0, 1, 1, 0, 1500 * kMs));
  EXPECT_EQ(loop.robot(0).writers, 1u);
}

TEST(WorldLoop, RealTimeLateStepIsCounted) {
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  // Step 0 -> 1 due at 10 ms: no command yet (late); step 1's answer in at 15 ms (in
  // time for 20 ms); step 2's answer arrives after 30 ms (late).
  loop.tick(10 * kMs);
  EXPECT_TRUE(loop.plan()[0].late);
  loop.on_command(cmd(0, 1, 0, 1, 15 * kMs));
  loop.tick(20 * kMs);
  EXPECT_FALSE(loop.plan()[0].late);
  loop.tick(30 * kMs);
  EXPECT_TRUE(loop.plan()[0].late);  // still answering state 1 at step 2
  EXPECT_EQ(loop.robot(0).late_steps, 2u);
  // A tick before the deadline does nothing; one long after it is an overrun.
  EXPECT_TRUE(loop.tick(35 * kMs).empty());
  EXPECT_TRUE(has(loop.tick(60 * kMs), Action::kStep));
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.max_lateness_ns(), 20 * kMs);
}

TEST(WorldLoop, RealTimeStaleCommandBrakes) {
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  loop.on_command(cmd(0, 1, 0, 0, 5 * kMs, Mode::kTrack, 1.0, 0.3));
  loop.tick(10 * kMs);
  EXPECT_FALSE(loop.plan()[0].braking);
  EXPECT_EQ(loop.plan()[0].velocity.u, 1.0);
  bool brake_action = false;
  for (int k = 2; k <= 52; ++k) brake_action |= has(loop.tick(k * 10 * kMs), Action::kBrake);
  // At 510 ms the command is 505 ms old: beyond the 500 ms timeout.
  EXPECT_TRUE(brake_action);
  EXPECT_TRUE(loop.plan()[0].braking);
  EXPECT_EQ(loop.plan()[0].velocity.u, 0.0);
  EXPECT_EQ(loop.plan()[0].velocity.r, 0.0);
  EXPECT_FALSE(loop.plan()[0].error.has_value());
  EXPECT_TRUE(loop.robot(0).braking);
}

TEST(WorldLoop, RealTimeRemovalAfterRemoveAfter) {
  WorldLoopConfig c = realtime_config(2);
  c.remove_after_ns = 1000 * kMs;
  WorldLoop loop(c);
  loop.start(0);
  loop.on_command(cmd(1, 2, 0, 0, 5 * kMs));
  bool removed = false;
  for (int k = 1; k <= 100; ++k) {
    loop.on_command(cmd(0, 1, k, loop.step(), k * 10 * kMs - kMs));  // robot 0 keeps answering
    const auto& a = loop.tick(k * 10 * kMs);
    const Action* r = find(a, Action::kRemove);
    if (r != nullptr) {
      EXPECT_EQ(r->robot, 1u);
      EXPECT_TRUE(has(a, Action::kPublishRoster));
      EXPECT_GT(k * 10 * kMs - 5 * kMs, 1000 * kMs);
      removed = true;
    }
  }
  EXPECT_FALSE(removed);  // 995 ms at the last tick: not yet
  EXPECT_TRUE(has(loop.tick(1010 * kMs), Action::kRemove));
  EXPECT_TRUE(loop.robot(1).removed);
  EXPECT_FALSE(loop.robot(0).removed);
}

TEST(WorldLoop, HoldIsAnAnswerAndMeansZero) {
  // Real time: a HOLD (state_seq 0) is the robot's newest word: kept with its receive time,
  // so the robot is neither braked on the timeout nor removed; it means zero.
  WorldLoopConfig c = realtime_config(1);
  c.remove_after_ns = 1000 * kMs;
  WorldLoop loop(c);
  loop.start(0);
  for (int k = 1; k <= 50; ++k) {
    loop.on_command(cmd(0, 1, k, loop.step(), k * 10 * kMs - kMs));
    loop.tick(k * 10 * kMs);
  }
  std::uint64_t seq = 100;
  for (int k = 51; k <= 300; ++k) {
    if (k % 40 == 0)
      loop.on_command(cmd(0, 1, seq++, 0, k * 10 * kMs - kMs, Mode::kHold, 1.5, 0.4));
    ASSERT_FALSE(has(loop.tick(k * 10 * kMs), Action::kRemove)) << k;
    if (k > 80) {
      EXPECT_FALSE(loop.plan()[0].braking) << k;
      EXPECT_EQ(loop.plan()[0].velocity.u, 0.0) << k;
      EXPECT_EQ(loop.plan()[0].velocity.r, 0.0) << k;
    }
  }
  // Lockstep: a HOLD answers the current step, with zero.
  WorldLoop lock(lockstep_config(1));
  lock.start(0);
  lock.on_command(cmd(0, 1, 0, 0, kMs));
  lock.on_command(cmd(0, 1, 1, 0, 2 * kMs, Mode::kHold, 1.5, 0.4));
  EXPECT_EQ(lock.verdict(), Verdict::kAnswer);
  EXPECT_EQ(lock.step(), 2u);
  EXPECT_EQ(lock.plan()[0].velocity.u, 0.0);
  EXPECT_EQ(lock.plan()[0].velocity.r, 0.0);
}

TEST(WorldLoop, BrakeMeansZeroWhateverItsSpeed) {
  const Command track = cmd(0, 1, 0, 0, 0, Mode::kTrack, 1.5, -0.3);
  EXPECT_EQ(commanded_velocity(track).u, 1.5);
  EXPECT_EQ(commanded_velocity(track).r, -0.3);
  for (Mode m : {Mode::kBrake, Mode::kHold}) {
    const core::Velocity v = commanded_velocity(cmd(0, 1, 0, 0, 0, m, 1.5, -0.3));
    EXPECT_EQ(v.u, 0.0);
    EXPECT_EQ(v.r, 0.0);
  }
  WorldLoop loop(lockstep_config(1));
  loop.start(0);
  loop.on_command(cmd(0, 1, 0, 0, kMs, Mode::kBrake, 1.5, -0.3));
  EXPECT_EQ(loop.step(), 1u);
  EXPECT_EQ(loop.plan()[0].velocity.u, 0.0);
  EXPECT_EQ(loop.plan()[0].velocity.r, 0.0);
}

TEST(WorldLoop, StopEndsTheRunStopped) {
  WorldLoop loop(realtime_config(1));
  loop.start(0);
  const auto& a = loop.stop(5 * kMs);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, Action::kEnd);
  EXPECT_EQ(a[0].code, EndCode::kStopped);
  EXPECT_TRUE(loop.tick(100 * kMs).empty());
  EXPECT_TRUE(loop.on_command(cmd(0, 1, 0, 0, 6 * kMs)).empty());
}

TEST(WorldLoop, StatusAtTenHertzOfSimTime) {
  WorldLoop loop(lockstep_config(1));  // dt 10 ms: a status every 10 steps
  loop.start(0);
  int statuses = 0;
  for (int k = 0; k < 50; ++k) {
    const auto& a = loop.on_command(cmd(0, 1, k, k, k * kMs));
    statuses += has(a, Action::kPublishStatus);
  }
  EXPECT_EQ(statuses, 6);  // at steps 1 (t = 0.01 s, the first), 10, 20, 30, 40, 50
}

TEST(WorldLoop, BadConfigNamesTheField) {
  WorldLoopConfig c = lockstep_config(1);
  c.dt = 0.0;
  try {
    WorldLoop loop(c);
    FAIL() << "accepted dt 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos) << e.what();
  }
  c = lockstep_config(1);
  c.robots = 0;
  EXPECT_THROW(WorldLoop{c}, std::invalid_argument);
}

TEST(RobotMatched, OneParticipantMustWriteTheCommandsAndReadTheStates) {
  const ParticipantKey follower = "010203", monitor = "090909", leader = "040506";
  // The follower's state reader alone, or a monitor's, matches nothing without the
  // robot's own command writer.
  EXPECT_FALSE(robot_matched({}, {monitor, follower}, nullptr));
  // A writer whose participant reads nothing (a forger) does not stand in.
  EXPECT_FALSE(robot_matched({leader}, {monitor}, nullptr));
  EXPECT_TRUE(robot_matched({follower}, {monitor, follower}, nullptr));
  // A follower must also read its target's state.
  const std::vector<ParticipantKey> target_readers{monitor, leader};
  EXPECT_FALSE(robot_matched({follower}, {follower}, &target_readers));
  const std::vector<ParticipantKey> with_follower{monitor, follower};
  EXPECT_TRUE(robot_matched({follower}, {follower}, &with_follower));
}

// --state-batch: one topic carries every state, so a robot's own and target's readers are
// the batch's; a robot's participant must still both write its commands and read it.
TEST(RobotMatched, WithBatchedStatesTheBatchsReadersStandForBoth) {
  const ParticipantKey leader = "01", follower = "02", monitor = "03";
  const std::vector<ParticipantKey> batch_readers{leader, monitor};
  EXPECT_FALSE(robot_matched({follower}, batch_readers, &batch_readers));  // not yet reading
  const std::vector<ParticipantKey> all{leader, monitor, follower};
  EXPECT_TRUE(robot_matched({follower}, all, &all));
  EXPECT_TRUE(robot_matched({leader}, all, nullptr));
  EXPECT_FALSE(robot_matched({}, all, &all));  // readers alone: no robot writes its commands
}

TEST(BatchReadersMissing, EveryRobotAndEveryMonitorReadsTheBatch) {
  EXPECT_EQ(batch_readers_missing(0, 3, 1), 4);
  EXPECT_EQ(batch_readers_missing(3, 3, 1), 1);  // the monitor is missing
  EXPECT_EQ(batch_readers_missing(4, 3, 1), 0);
  EXPECT_EQ(batch_readers_missing(5, 3, 1), 0);  // an extra reader (a tool) does not hold it
  EXPECT_EQ(batch_readers_missing(2, 2, 0), 0);
  EXPECT_EQ(batch_readers_missing(1, 2, 0), 1);
}

}  // namespace
}  // namespace twr::protocol
