// twr-injector (tests only): writes crafted bad samples on one robot's state and
// command topics during a live run, next to the world and the robot, and prints how many
// of each kind it wrote.
//
//   twr-injector --domain D --robot 1 --from-seq 500 --to-seq 5000 --every 150
//
// From the genuine samples it reads (its own checks keep out what it writes itself), at
// every `every`-th world step in [from, to) it writes one bad state and one bad command,
// cycling through: NaN, beyond the limits, another id, the same seq with other content,
// a lower seq, a stamp 10 s ahead. A state is copied from the newest genuine state k once
// the robot has answered k; a command from the robot's newest genuine command, aimed at
// the next step (state_seq k + 1) so that the world would apply it if it took it. It
// also reads every state topic of the roster, so a world started with --monitors waits
// for it. Exits when the roster says the run ended; prints "state|command <reason> <n>" per
// twr::DropReason value of a sample's content. Its participant is not the world's, so a
// robot drops every state it writes as a foreign writer's, whatever the content; the world
// judges its commands per writer, by content and seq.
//
// With --batch (twr-sim --state-batch) it reads twr/world/states instead and writes
// forged batches there, copied from the newest genuine batch k once the robot has
// answered k, cycling through: the robot's entry with a NaN x ("state 0"), the robot's
// entry under another id, so that the batch has none for the robot ("state 2"), an extra
// entry for a robot not in the roster, the rest genuine ("extra 1": the robot does not use
// it, a monitor drops it), and the robot's entry with a seq other than the batch's
// ("state 1"); no commands.

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"
#include "guard/sample_guard.hpp"
#include "guard/state_batch.hpp"

namespace {

constexpr std::int64_t kAhead = 10'000'000'000;  // future stamps [ns]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The faults of a sample's content, cycled through (DROP_FOREIGN_WRITER is not one: a robot
// drops every state of the injector's participant as foreign, whatever its content).
constexpr std::size_t kKinds = static_cast<std::size_t>(twr::DROP_FUTURE_STAMP) + 1;

twr::RobotState bad_state(twr::RobotState s, twr::DropReason kind, std::uint32_t other_id) {
  switch (kind) {
    case twr::DROP_NON_FINITE:
      s.x(kNaN);
      break;
    case twr::DROP_OUT_OF_LIMITS:
      s.u(500.0);
      s.seq(s.seq() + 1);
      break;
    case twr::DROP_WRONG_ID:
      s.id(other_id);
      s.seq(s.seq() + 1);
      break;
    case twr::DROP_SEQ_REPEATED:
      s.x(s.x() + 1.0);
      break;
    case twr::DROP_SEQ_BACKWARDS:
      s.seq(s.seq() - 1);
      break;
    case twr::DROP_FUTURE_STAMP:
      s.seq(s.seq() + 1);
      s.stamp_ns(twr::comm::monotonic_ns() + kAhead);
      break;
    case twr::DROP_FOREIGN_WRITER:  // not a content fault: every sample of the injector is one
      break;
  }
  return s;
}

twr::VelocityCommand bad_command(twr::VelocityCommand c, twr::DropReason kind,
                                 std::uint32_t other_id) {
  c.state_seq(c.state_seq() + 1);  // the step the world waits for next
  c.stamp_ns(twr::comm::monotonic_ns());
  c.u(c.u() + 0.5);
  const std::uint64_t seq = c.seq();
  c.seq(seq + 1);
  switch (kind) {
    case twr::DROP_NON_FINITE:
      c.r(kNaN);
      break;
    case twr::DROP_OUT_OF_LIMITS:
      c.u(1e6);
      break;
    case twr::DROP_WRONG_ID:
      c.id(other_id);
      break;
    case twr::DROP_SEQ_REPEATED:
      c.seq(seq);
      break;
    case twr::DROP_SEQ_BACKWARDS:
      c.seq(seq - 1);
      break;
    case twr::DROP_FUTURE_STAMP:
      c.stamp_ns(twr::comm::monotonic_ns() + kAhead);
      break;
    case twr::DROP_FOREIGN_WRITER:
      break;
  }
  return c;
}

// The forged batch of `kind` (0..3, see the top) from genuine batch `b`.
twr::StateBatch bad_batch(twr::StateBatch b, int kind, std::uint32_t robot) {
  for (twr::RobotState& e : b.states()) {
    if (e.id() != robot) continue;
    if (kind == 0) e.x(kNaN);
    if (kind == 1) e.id(robot + 7);
    if (kind == 3) e.seq(e.seq() + 1);
    if (kind == 2) {
      twr::RobotState extra = e;
      extra.id(robot + 7);
      b.states().push_back(extra);
      break;
    }
  }
  return b;
}

// --batch: see the top. Returns the exit code. Event-driven: the readers' callbacks keep
// the newest genuine batch and command and the run's end, and the loop wakes on each.
int run_batch(twr::comm::Participant& p, unsigned robot, std::uint64_t from, std::uint64_t to,
              unsigned every, double timeout_s) {
  std::mutex mutex;
  std::condition_variable arrived;
  twr::guard::StateGuard filter(robot);
  twr::guard::CommandGuard cmd_filter(robot);
  std::optional<twr::StateBatch> batch;
  std::optional<twr::VelocityCommand> cmd;
  bool finished = false;
  const auto changed = [&](auto&& update) {
    {
      std::lock_guard lock(mutex);
      update();
    }
    arrived.notify_all();
  };
  twr::comm::Writer<twr::StateBatch> out(p, twr::comm::state_batch_topic(),
                                         twr::comm::kStateProfile);
  // Its own forgeries arrive too: the checks keep them out.
  twr::comm::Reader<twr::StateBatch> in(
      p, twr::comm::state_batch_topic(), twr::comm::kStateProfile, {},
      [&](const twr::StateBatch& b) {
        changed([&] {
          const twr::guard::BatchPick pick = twr::guard::pick_entries(b, robot, std::nullopt);
          if (pick.own && b.states().size() <= 256 &&
              filter.check(*pick.own, twr::comm::monotonic_ns()).kind == twr::guard::Verdict::kNew)
            batch = b;
        });
      });
  twr::comm::Reader<twr::Roster> roster(
      p, twr::comm::roster_topic(), twr::comm::kRosterProfile, {}, [&](const twr::Roster& r) {
        changed(
            [&] { finished = r.state() == twr::RUN_FINISHED || r.state() == twr::RUN_ABORTED; });
      });
  twr::comm::Reader<twr::VelocityCommand> cmd_in(
      p, twr::comm::cmd_topic(robot), twr::comm::kCmdProfile, {},
      [&](const twr::VelocityCommand& c) {
        changed([&] {
          if (cmd_filter.check(c, twr::comm::monotonic_ns()).kind == twr::guard::Verdict::kNew)
            cmd = c;
        });
      });
  std::array<int, 4> sent{};
  std::uint64_t next = from;
  int kind = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::unique_lock lock(mutex);
  // Once the robot has answered batch k: k is what it holds.
  const auto due = [&] {
    return finished || (batch && cmd && cmd->state_seq() >= batch->seq() && batch->seq() >= next &&
                        batch->seq() < to);
  };
  while (arrived.wait_until(lock, end, due) && !finished) {
    const twr::StateBatch forged = bad_batch(*batch, kind, robot);
    next = batch->seq() + every;
    lock.unlock();  // the write may hand the forgery to `in` on this thread
    out.write(forged);
    lock.lock();
    ++sent[static_cast<std::size_t>(kind)];
    kind = (kind + 1) % 4;
  }
  std::printf("state 0 %d\nstate 2 %d\nextra 1 %d\nstate 1 %d\n", sent[0], sent[1], sent[2],
              sent[3]);
  return finished ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-injector: bad samples on one robot's topics (tests only)"};
  int domain = 0;
  unsigned robot = 1, every = 150;
  std::uint64_t from = 500, to = 5000;
  double timeout_s = 60.0;
  app.add_option("--domain", domain)->required();
  app.add_option("--robot", robot);
  app.add_option("--from-seq", from);
  app.add_option("--to-seq", to);
  app.add_option("--every", every)->check(CLI::PositiveNumber);
  app.add_option("--timeout", timeout_s);
  bool batch = false;
  app.add_flag("--batch", batch, "forge batches on twr/world/states (twr-sim --state-batch)");
  CLI11_PARSE(app, argc, argv);

  twr::comm::Participant p(domain, "twr-injector");
  if (batch) return run_batch(p, robot, from, to, every, timeout_s);
  twr::comm::Writer<twr::RobotState> state_out(p, twr::comm::state_topic(robot),
                                               twr::comm::kStateProfile);
  twr::comm::Writer<twr::VelocityCommand> cmd_out(p, twr::comm::cmd_topic(robot),
                                                  twr::comm::kCmdProfile);
  twr::comm::Reader<twr::Roster> roster(p, twr::comm::roster_topic(), twr::comm::kRosterProfile);
  twr::comm::Reader<twr::VelocityCommand> cmd_in(p, twr::comm::cmd_topic(robot),
                                                 twr::comm::kCmdProfile);
  std::vector<std::unique_ptr<twr::comm::Reader<twr::RobotState>>> states;
  std::size_t own = 0;  // index in states of the robot's topic

  twr::guard::StateGuard state_filter(robot);
  twr::guard::CommandGuard cmd_filter(robot);
  std::optional<twr::RobotState> state;
  std::optional<twr::VelocityCommand> cmd;
  std::array<int, kKinds> states_sent{}, cmds_sent{};
  std::uint64_t next = from;
  std::size_t kind = 0;
  const std::int64_t end = twr::comm::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  bool finished = false;
  std::optional<std::pair<twr::VelocityCommand, std::size_t>> pending;  // a bad command to send
  while (!finished && twr::comm::monotonic_ns() < end) {
    for (twr::Roster r; roster.take(r);) {
      if (states.empty() && !r.robots().empty()) {
        for (const twr::RosterEntry& e : r.robots()) {
          states.push_back(std::make_unique<twr::comm::Reader<twr::RobotState>>(
              p, twr::comm::state_topic(e.id()), twr::comm::kStateProfile));
          if (e.id() == robot) own = states.size() - 1;
        }
      }
      finished = r.state() == twr::RUN_FINISHED || r.state() == twr::RUN_ABORTED;
    }
    const std::int64_t now = twr::comm::monotonic_ns();
    for (std::size_t i = 0; i < states.size(); ++i) {  // the others: read to be counted as a reader
      for (twr::RobotState s; states[i]->take(s);) {
        if (i == own && state_filter.check(s, now).kind == twr::guard::Verdict::kNew) state = s;
      }
    }
    for (twr::VelocityCommand c; cmd_in.take(c);) {
      if (cmd_filter.check(c, now).kind == twr::guard::Verdict::kNew) cmd = c;
    }
    // Once the robot has answered state k: k is what it holds.
    if (state && cmd && !pending && cmd->state_seq() >= state->seq() && state->seq() >= next &&
        state->seq() < to) {
      state_out.write(bad_state(*state, static_cast<twr::DropReason>(kind), robot + 7));
      ++states_sent[kind];
      pending = {*cmd, kind};
      kind = (kind + 1) % kKinds;
      next = state->seq() + every;
    }
    // The bad command only once the world has stepped past the genuine one it copies:
    // then the world holds the genuine one, and a copy cannot overtake it on the way.
    if (pending && state && state->seq() > pending->first.state_seq()) {
      cmd_out.write(
          bad_command(pending->first, static_cast<twr::DropReason>(pending->second), robot + 7));
      ++cmds_sent[pending->second];
      pending.reset();
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  for (std::size_t i = 0; i < kKinds; ++i) {
    std::printf("state %zu %d\ncommand %zu %d\n", i, states_sent[i], i, cmds_sent[i]);
  }
  return finished ? 0 : 1;
}
