// comm/endpoint_util.hpp's MatchedSet: the matched endpoints kept from listener callbacks.
// No DDS entity is created.
#include <fastdds/rtps/common/Guid.h>
#include <gtest/gtest.h>

#include "comm/endpoint_util.hpp"

namespace twr::comm::detail {
namespace {

namespace frtps = eprosima::fastrtps::rtps;

frtps::InstanceHandle_t handle_of(std::uint8_t participant, std::uint8_t entity) {
  frtps::GUID_t guid;
  guid.guidPrefix.value[0] = 0x01;
  guid.guidPrefix.value[11] = participant;
  guid.entityId.value[3] = entity;
  return frtps::InstanceHandle_t(guid);
}

TEST(MatchedSet, CountsAndNamesEachMatchedEndpoint) {
  MatchedSet set;
  set.update(handle_of(1, 4), +1, 1);
  set.update(handle_of(2, 4), +1, 2);
  EXPECT_EQ(set.count(), 2);
  ASSERT_EQ(set.participants().size(), 2u);
  set.update(handle_of(1, 4), -1, 1);
  EXPECT_EQ(set.count(), 1);
  ASSERT_EQ(set.participants().size(), 1u);
  EXPECT_EQ(set.participants()[0].substr(22, 2), "02");
}

// A read of the status between a match and its callback zeroes the change the callback
// reports; the endpoint must still be kept (the world once waited 60 s for a participant
// whose state reader had matched this way).
TEST(MatchedSet, AMatchWhoseChangeWasTakenIsStillKept) {
  MatchedSet set;
  set.update(handle_of(1, 4), +1, 1);
  set.update(handle_of(2, 4), 0, 2);
  EXPECT_EQ(set.count(), 2);
  EXPECT_EQ(set.participants().size(), 2u);
}

TEST(MatchedSet, ARepeatedMatchOfOneEndpointIsKeptOnce) {
  MatchedSet set;
  set.update(handle_of(1, 4), +1, 1);
  set.update(handle_of(1, 4), +1, 1);
  EXPECT_EQ(set.participants().size(), 1u);
  set.update(handle_of(1, 4), -1, 0);
  EXPECT_TRUE(set.participants().empty());
  EXPECT_EQ(set.count(), 0);
}

// A callback with no change and no room (every counted match is known) adds nothing.
TEST(MatchedSet, ACallbackWithoutChangeAddsNothingWhenTheSetIsComplete) {
  MatchedSet set;
  set.update(handle_of(1, 4), +1, 1);
  set.update(handle_of(2, 4), 0, 1);
  EXPECT_EQ(set.participants().size(), 1u);
}

}  // namespace
}  // namespace twr::comm::detail
