// The launcher's choice of discovery, and its reading of /proc/net/udp.
#include "launch/discovery.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace twr::launch {
namespace {

using ::testing::HasSubstr;

TEST(DiscoveryPlan, AutoIsSimpleForSmallConvoysAndAServerAboveTheLimit) {
  LaunchConfig c;
  c.followers = static_cast<int>(kSimpleDiscoveryMaxFollowers);
  DiscoveryPlan p = plan_discovery(c, 40000);
  EXPECT_FALSE(p.start_server);
  EXPECT_EQ(p.server, "");
  EXPECT_THAT(p.why, HasSubstr("SIMPLE discovery (40 followers, up to 40 under auto)"));
  c.followers += 1;
  p = plan_discovery(c, 40000);
  EXPECT_TRUE(p.start_server);
  EXPECT_EQ(p.server, "127.0.0.1:40000");
  EXPECT_THAT(p.why, HasSubstr("more than 40 under auto"));
}

TEST(DiscoveryPlan, AutoBatchesTheStatesOfALargeConvoyWithoutSecurity) {
  LaunchConfig c;
  c.followers = static_cast<int>(kStateBatchMinFollowers) - 1;
  DiscoveryPlan p = plan_discovery(c, 40000);
  EXPECT_FALSE(p.state_batch);
  EXPECT_EQ(p.state_batch_why, "per-robot state topics (15 followers, batched from 16 under auto)");
  c.followers += 1;
  p = plan_discovery(c, 40000);
  EXPECT_TRUE(p.state_batch);
  EXPECT_EQ(p.state_batch_why,
            "batched states on twr/world/states (16 followers, from 16 under auto)");
  c.security = "/pki";  // the permissions grant states per robot topic
  p = plan_discovery(c, 40000);
  EXPECT_FALSE(p.state_batch);
  EXPECT_EQ(p.state_batch_why, "per-robot state topics (16 followers; with security under auto)");
  c.security.clear();
  c.state_batch = "false";
  EXPECT_FALSE(plan_discovery(c, 40000).state_batch);
  c.followers = 1;
  c.state_batch = "true";
  p = plan_discovery(c, 40000);
  EXPECT_TRUE(p.state_batch);
  EXPECT_EQ(p.state_batch_why, "batched states on twr/world/states (world.state_batch true)");
  c.discovery_server = "10.1.2.3:11811";  // with a user's server too
  EXPECT_TRUE(plan_discovery(c, 40000).state_batch);
}

TEST(DiscoveryPlan, AnExplicitModeOrAUsersServerWins) {
  LaunchConfig c;
  c.followers = 100;
  c.discovery = "simple";
  EXPECT_FALSE(plan_discovery(c, 40000).start_server);
  c.followers = 1;
  c.discovery = "server";
  EXPECT_TRUE(plan_discovery(c, 40000).start_server);
  c.discovery_server = "10.1.2.3:11811";
  const DiscoveryPlan p = plan_discovery(c, 40000);
  EXPECT_FALSE(p.start_server);
  EXPECT_EQ(p.server, "10.1.2.3:11811");
}

TEST(DiscoveryPlan, ALargeConvoyGoesOverUdpWithTheWorldAhead) {
  LaunchConfig c;
  c.followers = static_cast<int>(kSharedMemoryMaxFollowers);
  DiscoveryPlan p = plan_discovery(c, 40000);
  EXPECT_EQ(p.transport, "");  // 100 followers keep shared memory
  EXPECT_EQ(p.nice, kLargeConvoyNice);  // but need the server, and the world ahead
  c.followers += 1;
  p = plan_discovery(c, 40000);
  EXPECT_EQ(p.transport, "udp-loopback");
  EXPECT_THAT(p.transport_why, HasSubstr("101 followers, more than the 100"));
  c.transport = "shm";  // given: kept
  EXPECT_EQ(plan_discovery(c, 40000).transport, "");
  c.transport = "loopback";
  c.followers = static_cast<int>(kSimpleDiscoveryMaxFollowers);
  EXPECT_EQ(plan_discovery(c, 40000).nice, 0);  // SIMPLE: every process at the launcher's
  c.discovery = "server";
  EXPECT_EQ(plan_discovery(c, 40000).nice, 0);  // a small convoy through a server
  c.followers = 200;
  c.discovery_server = "10.1.2.3:11811";  // a user's server: not the launcher's to nice
  p = plan_discovery(c, 40000);
  EXPECT_EQ(p.nice, 0);
  EXPECT_EQ(p.transport, "udp-loopback");
}

TEST(ConvoyWaits, TheDefaultsForASmallConvoyThenGrowingWithTheChain) {
  EXPECT_EQ(convoy_waits(3).start_s, 60.0);
  EXPECT_EQ(convoy_waits(50).silence_s, 5.0);
  EXPECT_EQ(convoy_waits(250).start_s, 150.0);
  EXPECT_EQ(convoy_waits(250).silence_s, 25.0);
}

TEST(DiscoveryPlan, AServerOverSharedMemoryOnlyIsRefused) {
  LaunchConfig c;
  c.transport = "shm";
  c.discovery = "server";
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.discovery = "sometimes";
  c.transport = "loopback";
  try {
    validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("discovery must be one of auto, simple, server (got 'sometimes')"));
  }
}

TEST(UdpTable, FindsALoopbackSocketByPort) {
  const std::string table =
      "  sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  timeout inode ref pointer drops\n"
      "  123: 0100007F:2E23 00000000:0000 07 00000000:00000000 00:00000000 00000000     0        0 1 2 0 0\n"
      "  124: 00000000:1CE8 00000000:0000 07 00000000:00000000 00:00000000 00000000     0        0 1 2 0 0\n";
  EXPECT_TRUE(udp_port_bound(table, 0x2E23));
  EXPECT_FALSE(udp_port_bound(table, 0x1CE8));  // bound to 0.0.0.0, not to 127.0.0.1
  EXPECT_FALSE(udp_port_bound(table, 11812));
}

TEST(UdpTable, AFreePortIsOneNothingHolds) {
  const int port = free_udp_port();
  EXPECT_GT(port, 0);
  EXPECT_LE(port, 65535);
}

}  // namespace
}  // namespace twr::launch
