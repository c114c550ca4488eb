// Transport choices: flag parsing, each transport carrying a sample, and the
// default profile's reach (discovery on 127.0.0.1 only, user data on SHM only).
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"
#include "inbox.hpp"

namespace twr::comm {
namespace {

using namespace std::chrono_literals;

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(Transport, ParsesFlagValues) {
  EXPECT_EQ(parse_transport("loopback").kind, TransportKind::kLoopback);
  EXPECT_EQ(parse_transport("shm").kind, TransportKind::kShm);
  EXPECT_EQ(parse_transport("udp-loopback").kind, TransportKind::kUdpLoopback);
  const Transport eth = parse_transport("udp:eth0");
  EXPECT_EQ(eth.kind, TransportKind::kUdpInterface);
  EXPECT_EQ(eth.interface, "eth0");
  EXPECT_EQ(to_string(eth), "udp:eth0");
  EXPECT_EQ(to_string(Transport{}), "loopback");
  try {
    parse_transport("multicast");
    FAIL() << "unknown transport accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("multicast"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_transport("udp:"), std::invalid_argument);
}

TEST(Transport, UnknownInterfaceIsRejectedByName) {
  try {
    Participant p(TWR_TEST_DOMAIN_UDP_INTERFACE, "twr-test-bad-if",
                  Transport::udp_interface("twr-no-such-if0"));
    FAIL() << "participant created on a missing interface";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("twr-no-such-if0"), std::string::npos) << e.what();
  }
}

// Given two participants on `transport`, when one writes a roster (reliable,
// transient-local), then the other receives it intact.
void expect_roster_delivered(int domain, const Transport& transport) {
  Participant a(domain, "twr-test-a", transport);
  Participant b(domain, "twr-test-b", transport);
  Writer<twr::Roster> writer(a, roster_topic(), kRosterProfile);
  test::Inbox<twr::Roster> inbox;
  Reader<twr::Roster> reader(b, roster_topic(), kRosterProfile, {}, inbox.callback());
  ASSERT_TRUE(writer.wait_for_matched(1, 10s)) << to_string(transport);
  twr::Roster roster;
  roster.dt(0.01);
  roster.epoch(42);
  ASSERT_TRUE(writer.write(roster));
  ASSERT_TRUE(inbox.wait_for(1, 5s)) << to_string(transport);
  EXPECT_EQ(inbox.samples().front().epoch(), 42u);
  EXPECT_EQ(inbox.samples().front().dt(), 0.01);  // copied, not computed: exact
}

TEST(Transport, ShmOnlyDelivers) { expect_roster_delivered(TWR_TEST_DOMAIN_SHM, Transport::shm()); }

TEST(Transport, UdpLoopbackDelivers) {
  expect_roster_delivered(TWR_TEST_DOMAIN_UDP_LOOPBACK, Transport::udp_loopback());
}

TEST(Transport, UdpOnLoopbackInterfaceDelivers) {
  // "lo" is 127.0.0.1: the named-interface path, without leaving this machine.
  expect_roster_delivered(TWR_TEST_DOMAIN_UDP_INTERFACE, Transport::udp_interface("lo"));
}

// Given two participants with the default transport, when they discover each other,
// then every discovery locator is UDPv4 on 127.0.0.1 (no multicast, no other
// interface) and every user-data locator is shared memory, so a sample is sent once
// (SHM) and never also over UDP (DESIGN.md: SHM + UDP side by side doubled samples).
TEST(Transport, DefaultIsLoopbackDiscoveryAndShmData) {
  Participant a(TWR_TEST_DOMAIN_LOCATORS, "twr-test-locators-a");
  Participant b(TWR_TEST_DOMAIN_LOCATORS, "twr-test-locators-b");
  ASSERT_TRUE(a.wait_for_peers(1, 10s));
  ASSERT_TRUE(b.wait_for_peers(1, 10s));
  for (const Participant* p : {&a, &b}) {
    const auto peers = p->peers();
    ASSERT_EQ(peers.size(), 1u);
    ASSERT_FALSE(peers[0].metatraffic_locators.empty());
    ASSERT_FALSE(peers[0].user_locators.empty());
    for (const auto& l : peers[0].metatraffic_locators) {
      EXPECT_TRUE(starts_with(l, "UDPv4:[127.0.0.1]:")) << peers[0].name << ": " << l;
    }
    for (const auto& l : peers[0].user_locators) {
      EXPECT_TRUE(starts_with(l, "SHM:")) << peers[0].name << ": " << l;
    }
  }
  EXPECT_EQ(a.peers()[0].name, "twr-test-locators-b");
}

}  // namespace
}  // namespace twr::comm
