// The real-time world's command rule, in process (no DDS, time passed in).

#include "sim_world/command_slot.hpp"

#include <gtest/gtest.h>

namespace twr::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

twr::VelocityCommand command(std::uint64_t seq, std::uint64_t state_seq, twr::CommandMode mode,
                             double u, double r) {
  twr::VelocityCommand c;
  c.id(2);
  c.seq(seq);
  c.state_seq(state_seq);
  c.mode(mode);
  c.u(u);
  c.r(r);
  return c;
}

TEST(CommandSlot, KeepsTheNewestAnswer) {
  CommandSlot s;
  EXPECT_TRUE(s.offer(command(1, 10, twr::TRACK, 1.0, 0.0), 100 * kMs));
  EXPECT_FALSE(s.offer(command(2, 9, twr::TRACK, 2.0, 0.0), 110 * kMs));  // an older state's answer
  EXPECT_EQ(s.cmd->state_seq(), 10u);
  EXPECT_EQ(s.received_ns, 100 * kMs);
  EXPECT_TRUE(s.offer(command(3, 11, twr::TRACK, 1.0, 0.0), 120 * kMs));
  EXPECT_EQ(s.received_ns, 120 * kMs);
}

TEST(CommandSlot, AHoldIsAnAnswerAndIsKept) {
  // A holding robot's HOLD carries state_seq 0: kept (and its receive time), so the world
  // sees the robot as alive and does not remove it as silent.
  CommandSlot s;
  ASSERT_TRUE(s.offer(command(7, 500, twr::TRACK, 1.0, 0.2), 100 * kMs));
  EXPECT_TRUE(s.offer(command(8, 0, twr::HOLD, 0.0, 0.0), 600 * kMs));
  EXPECT_EQ(s.cmd->mode(), twr::HOLD);
  EXPECT_EQ(s.received_ns, 600 * kMs);
  EXPECT_TRUE(s.offer(command(9, 0, twr::HOLD, 0.0, 0.0), 1100 * kMs));
  EXPECT_EQ(s.received_ns, 1100 * kMs);
  // Tracking again after the hold.
  EXPECT_TRUE(s.offer(command(10, 3, twr::TRACK, 0.5, 0.0), 1200 * kMs));
  EXPECT_EQ(s.cmd->mode(), twr::TRACK);
}

TEST(CommandSlot, HoldAndBrakeMeanZeroWhateverTheirSpeed) {
  const core::Velocity track = commanded_velocity(command(1, 1, twr::TRACK, 1.5, -0.3));
  EXPECT_EQ(track.u, 1.5);
  EXPECT_EQ(track.r, -0.3);
  for (twr::CommandMode mode : {twr::HOLD, twr::BRAKE}) {
    const core::Velocity v = commanded_velocity(command(1, 1, mode, 1.5, -0.3));
    EXPECT_EQ(v.u, 0.0) << static_cast<int>(mode);
    EXPECT_EQ(v.r, 0.0) << static_cast<int>(mode);
  }
}

}  // namespace
}  // namespace twr::sim
