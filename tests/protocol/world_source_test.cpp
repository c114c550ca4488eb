// Whose states and rosters a robot believes (protocol/world_source.hpp), in process with
// fake time.

#include "protocol/world_source.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace twr::protocol {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint64_t kWorld = 0x1111, kForger = 0x6666, kNewWorld = 0x2222;
using V = WorldSource::Verdict;

TEST(WorldSource, NoStateIsBelievedBeforeARoster) {
  WorldSource s(500 * kMs);
  EXPECT_EQ(s.on_state(kWorld, kMs), V::kUnknown);
  EXPECT_EQ(s.foreign(), 0u);
  EXPECT_EQ(s.on_roster(kWorld, 2 * kMs), V::kNewWorld);
  EXPECT_EQ(s.world(), kWorld);
  EXPECT_EQ(s.on_state(kWorld, 3 * kMs), V::kWorld);
}

TEST(WorldSource, AForeignWritersStatesAreDroppedAndCountedWhileTheWorldLives) {
  // A forger writes states for 1 s beside the world's, which go on every 10 ms: every
  // forged one is foreign, every genuine one the world's, and the forger's roster too is
  // kept, not believed.
  WorldSource s(500 * kMs);
  s.on_roster(kWorld, 0);
  for (std::int64_t t = 10 * kMs; t <= 1000 * kMs; t += 10 * kMs) {
    EXPECT_EQ(s.on_state(kForger, t - kMs), V::kForeign);
    EXPECT_EQ(s.on_state(kWorld, t), V::kWorld);
  }
  EXPECT_EQ(s.on_roster(kForger, 1001 * kMs), V::kForeign);
  EXPECT_EQ(s.foreign(), 100u);
  EXPECT_EQ(s.foreign_rosters(), 1u);
  EXPECT_EQ(s.last_foreign(), kForger);
  // The world goes on: the kept roster is void, no tick makes the forger the world.
  EXPECT_EQ(s.on_state(kWorld, 1010 * kMs), V::kWorld);
  EXPECT_EQ(s.on_roster(kWorld, 1020 * kMs), V::kWorld);
  EXPECT_FALSE(s.candidate());
  EXPECT_FALSE(s.tick(5000 * kMs));
  EXPECT_EQ(s.world(), kWorld);
}

TEST(WorldSource, ARestartedWorldIsBelievedOnceTheOldOneIsSilent) {
  // The world is killed at 1 s; a new one writes its roster at 1.2 s (kept: the old one
  // has been silent only 0.2 s) and becomes the world at the first tick from 1.5 s on.
  WorldSource s(500 * kMs);
  s.on_roster(kWorld, 0);
  s.on_state(kWorld, 1000 * kMs);
  EXPECT_EQ(s.on_roster(kNewWorld, 1200 * kMs), V::kForeign);
  EXPECT_EQ(s.on_state(kNewWorld, 1210 * kMs), V::kForeign);
  EXPECT_FALSE(s.tick(1450 * kMs));
  EXPECT_TRUE(s.tick(1500 * kMs));
  EXPECT_EQ(s.world(), kNewWorld);
  EXPECT_FALSE(s.candidate());
  EXPECT_EQ(s.on_state(kNewWorld, 1510 * kMs), V::kWorld);
  EXPECT_EQ(s.on_state(kWorld, 1520 * kMs), V::kForeign);  // the old one, were it back
  // A roster that comes after the old world's silence is believed at once.
  WorldSource late(500 * kMs);
  late.on_roster(kWorld, 0);
  EXPECT_EQ(late.on_roster(kNewWorld, 600 * kMs), V::kNewWorld);
  EXPECT_EQ(late.world(), kNewWorld);
}

TEST(WorldSource, BadTakeoverTimeIsRefusedNamed) {
  EXPECT_THROW(
      {
        try {
          WorldSource s(0);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "WorldSource: takeover_ns must be > 0 (got 0)");
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace twr::protocol
