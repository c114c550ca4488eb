// Transport choices: flag parsing, each transport carrying a sample, and the
// default profile's reach (discovery on 127.0.0.1 only, user data on SHM only).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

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

TEST(Transport, ParsesIpv4AndPort) {
  const Ipv4Port p = parse_ipv4_port("10.77.0.1:11811");
  EXPECT_EQ(p.address, "10.77.0.1");
  EXPECT_EQ(p.port, 11811u);
  for (const char* bad : {"10.77.0.1", "10.77.0.1:", "10.77.0.1:0", "10.77.0.1:65536", "host:11811",
                          "10.77.0.1:118x", ":11811"}) {
    SCOPED_TRACE(bad);
    EXPECT_FALSE(try_parse_ipv4_port(bad));
    EXPECT_THROW(parse_ipv4_port(bad), std::invalid_argument);
  }
}

TEST(Transport, SecurityFilesAreNamedByIdentityAndAMissingOneIsNamed) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "twr_security_files";
  std::filesystem::create_directories(dir / "ca");
  std::filesystem::create_directories(dir / "follower-3");
  for (const auto& f :
       {dir / "ca" / "cert.pem", dir / "governance.p7s", dir / "follower-3" / "cert.pem",
        dir / "follower-3" / "key.pem", dir / "follower-3" / "permissions.p7s"}) {
    std::ofstream(f) << "x";
  }
  const SecurityFiles f = security_files({dir.string(), "follower-3"});
  EXPECT_EQ(f.identity_ca, (dir / "ca" / "cert.pem").string());
  EXPECT_EQ(f.permissions_ca, f.identity_ca);
  EXPECT_EQ(f.private_key, (dir / "follower-3" / "key.pem").string());
  EXPECT_EQ(f.permissions, (dir / "follower-3" / "permissions.p7s").string());
  try {
    security_files({dir.string(), "follower-4"});
    FAIL() << "a missing identity was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("follower-4/cert.pem"), std::string::npos) << e.what();
  }
  Transport secure = Transport::loopback();
  secure.security = {dir.string(), "follower-3"};
  EXPECT_FALSE(allows_data_sharing(secure));  // the crypto plugin must see every sample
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
// (SHM) and never also over UDP (SHM + UDP side by side doubled samples: docs/design.md
// "Fast DDS behaviour the design relies on").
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

// Given a writer in `a` and a reader in `b` on `topic` (same transport), the writer as
// `b` discovered it and the reader as `a` discovered it.
template <class T>
std::pair<RemoteEndpoint, RemoteEndpoint> announced_pair(Participant& a, Participant& b,
                                                         const std::string& topic,
                                                         const char* profile) {
  Writer<T> writer(a, topic, profile);
  Reader<T> reader(b, topic, profile);
  EXPECT_TRUE(a.wait_for_remote_endpoints(topic, 1, 10s)) << topic;
  EXPECT_TRUE(b.wait_for_remote_endpoints(topic, 1, 10s)) << topic;
  std::pair<RemoteEndpoint, RemoteEndpoint> out;
  for (const auto& e : b.remote_endpoints()) {
    if (e.topic == topic && e.writer) out.first = e;
  }
  for (const auto& e : a.remote_endpoints()) {
    if (e.topic == topic && !e.writer) out.second = e;
  }
  EXPECT_TRUE(out.first.writer) << topic << ": writer not discovered";
  EXPECT_FALSE(out.second.guid.empty()) << topic << ": reader not discovered";
  return out;
}

// The data-sharing choice follows the transport: only the default (loopback) lets the
// hot topics (state, cmd) pair up for data-sharing; shm and udp-loopback announce
// data-sharing off on every endpoint, and their user-data locators are of their
// transport only. (What actually carries samples between processes: multiprocess_test.)
TEST(Transport, DataSharingOnlyOnLoopback) {
  struct Case {
    int domain;
    Transport transport;
    const char* locator_prefix;
  };
  for (const Case& c :
       {Case{TWR_TEST_DOMAIN_LOCATORS, Transport::loopback(), "SHM:"},
        Case{TWR_TEST_DOMAIN_SHM, Transport::shm(), "SHM:"},
        Case{TWR_TEST_DOMAIN_UDP_LOOPBACK, Transport::udp_loopback(), "UDPv4:[127.0.0.1]:"}}) {
    SCOPED_TRACE(to_string(c.transport));
    const bool loopback = c.transport.kind == TransportKind::kLoopback;
    EXPECT_EQ(allows_data_sharing(c.transport), loopback);
    Participant a(c.domain, "twr-test-ds-a", c.transport);
    Participant b(c.domain, "twr-test-ds-b", c.transport);
    const auto state = announced_pair<twr::RobotState>(a, b, state_topic(1), kStateProfile);
    const auto cmd = announced_pair<twr::VelocityCommand>(a, b, cmd_topic(1), kCmdProfile);
    const auto roster = announced_pair<twr::Roster>(a, b, roster_topic(), kRosterProfile);
    EXPECT_EQ(shares_data(state.first, state.second), loopback);
    EXPECT_EQ(shares_data(cmd.first, cmd.second), loopback);
    for (const auto* pair : {&state, &cmd, &roster}) {
      for (const RemoteEndpoint* e : {&pair->first, &pair->second}) {
        if (!loopback) {
          EXPECT_FALSE(e->data_sharing) << e->topic;
        }
        ASSERT_FALSE(e->locators.empty()) << e->topic;
        for (const auto& l : e->locators) {
          EXPECT_TRUE(starts_with(l, c.locator_prefix)) << e->topic << ": " << l;
        }
      }
    }
  }
}

}  // namespace
}  // namespace twr::comm
