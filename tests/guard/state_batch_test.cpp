// Picking a robot's entries from a twr::StateBatch (twr-sim --state-batch): the own and
// the target's, each dropped with a reason when missing, doubled or forged, and then the
// robot's StateGuard on what was picked.

#include "guard/state_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "guard/sample_guard.hpp"

namespace twr::guard {
namespace {

constexpr std::int64_t kNow = 5'000'000'000;  // [ns]

twr::RobotState entry(std::uint32_t id, std::uint64_t seq) {
  twr::RobotState s;
  s.id(id);
  s.seq(seq);
  s.sim_time(static_cast<double>(seq) * 0.01);
  s.stamp_ns(kNow - 1000);
  s.x(static_cast<double>(id));
  s.u(1.0);
  return s;
}

// Robots 0..n-1 at step seq, in order.
twr::StateBatch batch(std::uint64_t seq, std::uint32_t n) {
  twr::StateBatch b;
  b.seq(seq);
  b.sim_time(static_cast<double>(seq) * 0.01);
  b.stamp_ns(kNow - 1000);
  for (std::uint32_t id = 0; id < n; ++id) b.states().push_back(entry(id, seq));
  return b;
}

TEST(StateBatchPick, TakesTheOwnAndTheTargetsEntriesByIdInAnyOrder) {
  twr::StateBatch b = batch(7, 4);
  std::swap(b.states()[0], b.states()[3]);
  const BatchPick p = pick_entries(b, 2, 1);
  ASSERT_NE(p.own, nullptr);
  ASSERT_NE(p.target, nullptr);
  EXPECT_FALSE(p.own_drop);
  EXPECT_FALSE(p.target_drop);
  EXPECT_EQ(p.own->id(), 2u);
  EXPECT_EQ(p.own->x(), 2.0);
  EXPECT_EQ(p.target->id(), 1u);
  EXPECT_EQ(p.target->seq(), 7u);
}

TEST(StateBatchPick, TheLeaderTakesOnlyItsOwn) {
  const twr::StateBatch b = batch(0, 3);  // the pick points into it
  const BatchPick p = pick_entries(b, 0, std::nullopt);
  ASSERT_NE(p.own, nullptr);
  EXPECT_EQ(p.own->id(), 0u);
  EXPECT_EQ(p.target, nullptr);
  EXPECT_FALSE(p.target_drop);
}

TEST(StateBatchPick, ReTargetingIsAnotherIdFromTheSameBatch) {
  const twr::StateBatch b = batch(3, 4);
  EXPECT_EQ(pick_entries(b, 3, 2).target->id(), 2u);
  EXPECT_EQ(pick_entries(b, 3, 1).target->id(), 1u);  // robot 2 left: track its target
}

TEST(StateBatchPick, AMissingEntryIsAWrongIdDropNamed) {
  twr::StateBatch b = batch(5, 3);
  b.states().erase(b.states().begin() + 1);  // robot 1's
  const BatchPick target_missing = pick_entries(b, 2, 1);
  ASSERT_NE(target_missing.own, nullptr);  // the own entry is still used
  EXPECT_EQ(target_missing.target, nullptr);
  EXPECT_EQ(target_missing.target_drop, twr::DROP_WRONG_ID);
  EXPECT_FALSE(target_missing.own_drop);
  EXPECT_EQ(target_missing.detail, "no entry for robot 1");
  const BatchPick own_missing = pick_entries(b, 1, 0);
  EXPECT_EQ(own_missing.own, nullptr);
  EXPECT_EQ(own_missing.own_drop, twr::DROP_WRONG_ID);
  ASSERT_NE(own_missing.target, nullptr);
  EXPECT_EQ(pick_entries(twr::StateBatch{}, 0, std::nullopt).own_drop, twr::DROP_WRONG_ID);
}

TEST(StateBatchPick, AnIdTwiceIsAWrongIdDrop) {
  twr::StateBatch b = batch(5, 3);
  twr::RobotState forged = entry(2, 5);
  forged.x(100.0);
  b.states().push_back(forged);
  const BatchPick p = pick_entries(b, 2, 1);
  EXPECT_EQ(p.own, nullptr);
  EXPECT_EQ(p.own_drop, twr::DROP_WRONG_ID);
  EXPECT_EQ(p.detail, "two entries for robot 2");
  ASSERT_NE(p.target, nullptr);
}

TEST(StateBatchPick, AnEntryThatDisagreesWithItsBatchIsDropped) {
  for (int field = 0; field < 3; ++field) {
    SCOPED_TRACE(field);
    twr::StateBatch b = batch(9, 2);
    twr::RobotState& e = b.states()[1];
    if (field == 0) e.seq(10);
    if (field == 1) e.sim_time(0.5);
    if (field == 2) e.stamp_ns(e.stamp_ns() + 1);
    const BatchPick p = pick_entries(b, 1, 0);
    EXPECT_EQ(p.own, nullptr);
    EXPECT_EQ(p.own_drop, twr::DROP_OUT_OF_LIMITS);
    EXPECT_NE(p.target, nullptr);
    EXPECT_EQ(entry_fault(b, b.states()[0]), std::nullopt);
  }
  twr::StateBatch nan = batch(9, 2);
  nan.sim_time(std::numeric_limits<double>::quiet_NaN());
  for (auto& e : nan.states()) e.sim_time(nan.sim_time());
  EXPECT_EQ(pick_entries(nan, 1, 0).own_drop, twr::DROP_NON_FINITE);
  EXPECT_EQ(pick_entries(nan, 1, 0).target_drop, twr::DROP_NON_FINITE);
}

// What the robot does with a pick: each entry through its topic's guard; a forged value
// in one entry is dropped and counted there, the other entry still passes.
TEST(StateBatchPick, APickedEntryWithANaNIsDroppedByTheGuardAndCounted) {
  StateGuard own(2), target(1);
  twr::StateBatch b = batch(4, 3);
  b.states()[1].x(std::numeric_limits<double>::quiet_NaN());
  const BatchPick p = pick_entries(b, 2, 1);
  ASSERT_NE(p.own, nullptr);
  ASSERT_NE(p.target, nullptr);  // picked: the field checks are the guard's
  EXPECT_EQ(target.check(*p.target, kNow).kind, Verdict::kDrop);
  EXPECT_EQ(target.drops().by_reason[twr::DROP_NON_FINITE], 1u);
  EXPECT_EQ(own.check(*p.own, kNow).kind, Verdict::kNew);
  EXPECT_EQ(own.drops().total, 0u);
  // The lockstep world's re-send of the same step (a new stamp) is a repeat, not a drop.
  twr::StateBatch again = batch(4, 3);
  again.stamp_ns(kNow - 500);
  for (auto& e : again.states()) e.stamp_ns(kNow - 500);
  EXPECT_EQ(own.check(*pick_entries(again, 2, 1).own, kNow).kind, Verdict::kRepeat);
}

}  // namespace
}  // namespace twr::guard
