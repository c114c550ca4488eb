// What an eavesdropper on the network sees: the UDP datagrams of a convoy on the
// loopback interface, captured with a raw AF_PACKET socket (root only; the test skips
// with the reason otherwise) and filtered on the ports of the test's DDS domain, so
// that no other traffic is counted. Without --secure the wire shows a robot's position
// (a state's x as its 8 little-endian bytes) and topic names; with --secure it shows
// neither, except the topic names of each participant's permissions document, which
// the DDS Security authentication handshake sends in the clear.

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

constexpr int kSkipCode = 77;  // SKIP_RETURN_CODE in CMake

// Every UDP datagram to a port in [lo, hi) on the loopback interface, from start() to
// stop(). The socket sees each datagram twice (sent and received); both are kept.
class LoopbackCapture {
 public:
  LoopbackCapture(int lo, int hi) : lo_(lo), hi_(hi) {
    fd_ = ::socket(AF_PACKET, SOCK_DGRAM | SOCK_CLOEXEC, htons(ETH_P_IP));
    if (fd_ < 0) {
      error_ = errno;
      return;
    }
    int rcvbuf = 8 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf);
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_IP);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (addr.sll_ifindex == 0 ||
        ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      error_ = errno;
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~LoopbackCapture() {
    stop();
    if (fd_ >= 0) ::close(fd_);
  }
  /// errno of the socket's creation (EPERM without CAP_NET_RAW); 0 when it is open.
  int error() const { return error_; }

  void start() {
    thread_ = std::thread([this] {
      std::vector<unsigned char> buf(1 << 17);
      while (!stop_) {
        pollfd p{fd_, POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
        if (n > 0) keep(buf.data(), static_cast<std::size_t>(n));
      }
    });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<std::string> datagrams() const {
    std::lock_guard lock(mutex_);
    return datagrams_;
  }

 private:
  void keep(const unsigned char* ip, std::size_t n) {
    if (n < sizeof(iphdr)) return;
    iphdr h;
    std::memcpy(&h, ip, sizeof h);
    const std::size_t ihl = h.ihl * 4u;
    if (h.version != 4 || h.protocol != IPPROTO_UDP || n < ihl + sizeof(udphdr)) return;
    udphdr u;
    std::memcpy(&u, ip + ihl, sizeof u);
    const int port = ntohs(u.dest);
    if (port < lo_ || port >= hi_) return;
    std::lock_guard lock(mutex_);
    datagrams_.emplace_back(reinterpret_cast<const char*>(ip + ihl + sizeof(udphdr)),
                            n - ihl - sizeof(udphdr));
  }

  int lo_, hi_;
  int fd_ = -1;
  int error_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<std::string> datagrams_;
};

// Robot 1 starts at x = -0.7071234567 (twr-sim --line-spacing) and moves off it; the
// world's recording holds every x it published (%.17g: the very doubles).
const char* const kSpacingText = "0.7071234567";

std::string le_bytes(double v) {
  static_assert(std::endian::native == std::endian::little);
  std::string out(sizeof v, '\0');
  std::memcpy(out.data(), &v, sizeof v);
  return out;
}

struct Seen {
  std::size_t datagrams = 0;
  std::size_t postfixes = 0;                // SEC_POSTFIX submessages (DDS Security 7.3.6.5)
  std::size_t receiver_macs = 0;            // ... with at least one receiver-specific MAC
  std::size_t with_x = 0;                   // datagrams holding one of robot 1's x
  std::size_t with_topic = 0;               // ... the name "twr/1/state"
  std::size_t topic_outside_handshake = 0;  // ... that name outside an authentication handshake
};

// Walks the submessages of an RTPS message and counts its SEC_POSTFIX (id 0x32) ones, and
// those whose receiver_specific_macs sequence is not empty: the builtin AES-GCM-GMAC
// plugin writes the common MAC (16 bytes) and then the sequence's length as a big-endian
// uint32, then 20 bytes per receiver.
void count_postfixes(const std::string& d, Seen& s) {
  if (d.size() < 20 || d.compare(0, 4, "RTPS") != 0) return;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(d[i]); };
  for (std::size_t at = 20; at + 4 <= d.size();) {
    const bool little = (byte(at + 1) & 1) != 0;
    const std::size_t length =
        little ? (byte(at + 2) | byte(at + 3) << 8) : (byte(at + 2) << 8 | byte(at + 3));
    const std::size_t body = at + 4;
    if (byte(at) == 0x32 && body + 20 <= d.size()) {
      ++s.postfixes;
      const std::uint32_t macs = std::uint32_t{byte(body + 16)} << 24 | byte(body + 17) << 16 |
                                 byte(body + 18) << 8 | byte(body + 19);
      if (macs > 0) ++s.receiver_macs;
    }
    if (length == 0) break;  // the last submessage: it runs to the end
    at = body + length;
  }
}

// `xs`: the 8-byte images (CDR, little-endian on this host) of robot 1's x.
Seen look(const std::vector<std::string>& datagrams, const std::set<std::string>& xs) {
  Seen s;
  s.datagrams = datagrams.size();
  for (const std::string& d : datagrams) {
    count_postfixes(d, s);
    for (std::size_t at = 0; at + 8 <= d.size(); ++at) {
      if (xs.count(d.substr(at, 8))) {
        ++s.with_x;
        break;
      }
    }
    if (d.find("twr/1/state") != std::string::npos) {
      ++s.with_topic;
      // The PKI-DH handshake messages carry the signed permissions document as the
      // binary property "c.perm" (DDS Security 1.1, 9.3.2.5).
      if (d.find("c.perm") == std::string::npos) ++s.topic_outside_handshake;
    }
  }
  return s;
}

class Capture : public ConvoyTest {
 protected:
  // World (real time, 100 Hz, 3 s), leader and follower 1 over UDP on 127.0.0.1, each
  // with `dds(name)` appended; what the datagrams on this domain's ports showed while
  // they ran.
  Seen run(const std::string& label,
           const std::function<std::vector<std::string>(std::string)>& dds) {
    const auto dir = test_dir(label);
    const int base = 7400 + 250 * std::stoi(test_domain());  // Fast DDS's port map
    LoopbackCapture cap(base, base + 250);
    if (cap.error() != 0) {
      std::printf("SKIPPED: a raw AF_PACKET socket on lo needs CAP_NET_RAW (root): %s\n",
                  std::strerror(cap.error()));
      std::fflush(stdout);
      std::_Exit(kSkipCode);
    }
    cap.start();
    ProcessGroup g(dir);
    const auto with = [&](std::vector<std::string> argv, const std::string& name) {
      argv.insert(argv.end(), {"--transport", "udp-loopback"});
      const auto extra = dds(name);
      argv.insert(argv.end(), extra.begin(), extra.end());
      return with_domain(argv);
    };
    g.start("world", with({TWR_SIM_BIN, "--start-timeout", "60", "--scenario", "line",
                           "--followers", "1", "--line-spacing", kSpacingText, "--rate", "100",
                           "--duration", "3", "--record", (dir / "live.csv").string()},
                          "world"));
    g.start("leader", with({TWR_LEADER_BIN, "--profile", "circle", "--radius", "3"}, "leader"));
    g.start("follower-1", with({TWR_FOLLOWER_BIN, "--id", "1"}, "follower-1"));
    EXPECT_TRUE(g.wait_all(90s)) << g.report();
    cap.stop();
    EXPECT_EQ(g.exit_code("world"), 0) << g.report();
    // The convoy really ran: robot 1 received commands and moved off its start.
    const Record rec = parse_record(read_file(dir / "live.csv"));
    const auto& r = rec.robots.at(1);
    EXPECT_GT(r.size(), 100u);
    std::set<std::string> xs;
    for (const Sample& p : r) {
      if (p.x != 0.0) xs.insert(le_bytes(p.x));
    }
    if (!r.empty()) {
      EXPECT_GT(std::hypot(r.back().x - r.front().x, r.back().y - r.front().y), 0.05)
          << "robot 1 did not move";
    }
    return look(cap.datagrams(), xs);
  }
};

TEST_F(Capture, WithoutSecurityTheWireShowsStatesAndTopicNames) {
  const Seen s =
      run("capture_plain", [](const std::string&) { return std::vector<std::string>{}; });
  std::printf(
      "plain: %zu datagrams, %zu with one of robot 1's x, %zu with 'twr/1/state', %zu "
      "SEC_POSTFIX\n",
      s.datagrams, s.with_x, s.with_topic, s.postfixes);
  EXPECT_GT(s.datagrams, 100u);
  EXPECT_GT(s.with_x, 100u);  // about one state of robot 1 per world step
  EXPECT_GT(s.topic_outside_handshake, 0u);
  EXPECT_EQ(s.postfixes, 0u);
}

TEST_F(Capture, WithSecurityNoStateAndNoTopicOutsideTheHandshakeIsOnTheWire) {
  const Seen s = run("capture_secure", [](const std::string& name) {
    return std::vector<std::string>{
        "--secure", (std::filesystem::path(TWR_TEST_PKI) / "bundles" / name).string()};
  });
  std::printf(
      "secure: %zu datagrams, %zu with one of robot 1's x, %zu with 'twr/1/state' (%zu "
      "outside the handshake), %zu SEC_POSTFIX (%zu with receiver-specific MACs)\n",
      s.datagrams, s.with_x, s.with_topic, s.topic_outside_handshake, s.postfixes, s.receiver_macs);
  EXPECT_GT(s.datagrams, 100u);
  EXPECT_EQ(s.with_x, 0u);
  EXPECT_EQ(s.topic_outside_handshake, 0u);
  // Protected submessages, and those of states and commands authenticated per receiver
  // (governance: ENCRYPT_WITH_ORIGIN_AUTHENTICATION for twr/*/state and twr/*/cmd).
  EXPECT_GT(s.postfixes, 0u);
  EXPECT_GT(s.receiver_macs, 0u);
}

}  // namespace
}  // namespace twr::test
