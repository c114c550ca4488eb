// The RTPS port room of a domain (comm/rtps_ports.hpp) and the launcher's check of it.
#include "launch/port_room.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "comm/rtps_ports.hpp"

namespace twr::launch {
namespace {

using ::testing::HasSubstr;

TEST(RtpsPorts, FollowTheSpecificationsFormula) {
  // DDS-RTPS 9.6.1.1: user unicast port = PB + DG * domain + d3 + PG * participant id.
  EXPECT_EQ(comm::highest_rtps_port(0, 1), 7411);
  EXPECT_EQ(comm::highest_rtps_port(1, 3), 7400 + 250 + 11 + 4);
  EXPECT_EQ(comm::highest_rtps_port(232, 63), 65535);
  EXPECT_EQ(comm::max_participant_ids(232), 63);
  EXPECT_EQ(comm::max_participant_ids(231), 188);
  EXPECT_EQ(comm::max_participant_ids(0), (65535 - 7411) / 2 + 1);
  EXPECT_EQ(comm::max_participant_ids(300), 0);
  EXPECT_EQ(comm::max_domain_for(106), 231);
  EXPECT_EQ(comm::max_domain_for(1'000'000), -1);
}

TEST(PortRoom, PeerRangeIsEveryProcessAndAMarginWithinFastDdsBounds) {
  EXPECT_EQ(peer_range(1), 32u);    // Fast DDS's default is the floor
  EXPECT_EQ(peer_range(26), 32u);
  EXPECT_EQ(peer_range(27), 33u);   // 27 followers + world, leader, monitor, probe + 2
  EXPECT_EQ(peer_range(100), 106u);
  EXPECT_EQ(peer_range(500), 120u);
}

TEST(PortRoom, AConvoyThatFitsItsDomainPasses) {
  LaunchConfig c;
  c.followers = 100;
  c.domain = 0;
  EXPECT_NO_THROW(check_port_room(c));
  c.domain = 231;
  EXPECT_NO_THROW(check_port_room(c));
  c.followers = 57;
  c.domain = 232;
  EXPECT_NO_THROW(check_port_room(c));
}

TEST(PortRoom, AConvoyPastTheDomainsPortsNamesTheDomainAndTheConvoyThatFit) {
  LaunchConfig c;
  c.followers = 100;
  c.domain = 232;
  try {
    check_port_room(c);
    FAIL() << "100 followers on domain 232 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("domain 232 has no room for 100 followers"));
    EXPECT_THAT(e.what(), HasSubstr("ports up to 65621, past 65535"));
    EXPECT_THAT(e.what(), HasSubstr("the largest domain for this convoy is 231"));
    EXPECT_THAT(e.what(), HasSubstr("domain 232 holds at most 57 followers"));
  }
  c.followers = 58;
  EXPECT_THROW(check_port_room(c), std::invalid_argument);
}

}  // namespace
}  // namespace twr::launch

namespace twr::launch {
namespace {

TEST(PortRoom, SimpleDiscoveryIsRefusedForMoreFollowersThanItReaches) {
  LaunchConfig c;
  c.discovery = "simple";
  c.followers = static_cast<int>(kMaxSimpleFollowers);
  EXPECT_NO_THROW(check_port_room(c));
  c.followers += 1;
  try {
    check_port_room(c);
    FAIL() << "115 followers with simple discovery accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("discovery simple reaches at most 114 followers"));
  }
  c.discovery = "auto";
  EXPECT_NO_THROW(check_port_room(c));  // a Discovery Server
}

}  // namespace
}  // namespace twr::launch
