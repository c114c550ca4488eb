// twr-forger (tests only): an on-path attacker on the loopback interface. It holds no
// credential and no DDS participant: it captures the UDP datagrams of one DDS domain
// with a raw AF_PACKET socket (root only: exit 77 with the reason otherwise), and sends
// each one that carries a user sample back to the port it went to, from its own UDP
// socket on 127.0.0.1, twice:
//
//   - replayed as captured;
//   - forged: the sample changed so that a receiver that took it would apply it as new
//     and show it. Robot R's command (plain RTPS DATA, payload id R, VelocityCommand's
//     size) gets its writer sequence number + 2^32 and its seq and state_seq with bit 40
//     flipped (the world then records the forged state_seq as the step the robot's
//     command answered: 2^40 or more, a step no run reaches). A protected submessage
//     (SEC_PREFIX, SEC_BODY, SEC_POSTFIX: DDS Security) gets the same bits flipped in its
//     AES-GCM ciphertext at the offsets they have in a plain DATA whose payload is
//     protected too (GCM encrypts in counter mode, so a flipped ciphertext bit flips the
//     same plaintext bit): without the MACs' checks the receiver would decrypt a command
//     whose state_seq has bit 40 flipped. Any flipped bit fails the MACs, whatever the
//     exact layout.
//
//   twr-forger --domain D --robot 1 --duration 8
//
// Prints "capturing" once its raw socket is open; at the end (--duration, or SIGTERM /
// SIGINT) "replayed N", "forged plain M", "forged protected K" and the destination
// ports, then exits 0.

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

constexpr int kSkipCode = 77;  // SKIP_RETURN_CODE in CMake
// VelocityCommand in plain CDR (little-endian): id @0, seq @8, state_seq @16, ... psi_e
// @80, 88 bytes; after the 4-byte encapsulation header.
constexpr std::size_t kEncapsulation = 4;
constexpr std::size_t kCommandPayload = kEncapsulation + 88;
constexpr std::size_t kSeqByte5 = kEncapsulation + 8 + 5;        // bit 40 of seq
constexpr std::size_t kStateSeqByte5 = kEncapsulation + 16 + 5;  // bit 40 of state_seq
// In a DATA submessage: header 4, extraFlags 2, octetsToInlineQos 2, readerId 4,
// writerId 4, writerSN (high int32, low uint32) 8; the payload follows the inline QoS.
constexpr std::size_t kSnHigh = 16;
constexpr std::size_t kDataFixed = 24;
// A payload protected by the builtin AES-GCM-GMAC plugin: CryptoHeader (transformation
// kind 4, key id 4, session id 4, IV suffix 8) and the ciphertext's length (4).
constexpr std::size_t kCryptoHeader = 20 + 4;

constexpr std::uint8_t kData = 0x15, kSecBody = 0x30, kSecPrefix = 0x31;

struct Counts {
  long replayed = 0, forged_plain = 0, forged_protected = 0;
  std::map<int, long> ports;
};

std::uint16_t u16(const std::string& d, std::size_t at, bool little) {
  const auto b = [&](std::size_t i) {
    return static_cast<std::uint16_t>(static_cast<unsigned char>(d[i]));
  };
  return little ? static_cast<std::uint16_t>(b(at) | b(at + 1) << 8)
                : static_cast<std::uint16_t>(b(at) << 8 | b(at + 1));
}
std::uint32_t u32(const std::string& d, std::size_t at, bool little) {
  return little ? std::uint32_t{u16(d, at, true)} | std::uint32_t{u16(d, at + 2, true)} << 16
                : std::uint32_t{u16(d, at, false)} << 16 | u16(d, at + 2, false);
}

// Flips what makes a command of robot `robot` new and visible. Returns whether the
// message held one (a plain DATA, or a protected submessage).
bool forge(std::string& d, std::uint32_t robot, Counts& c) {
  if (d.size() < 20 || d.compare(0, 4, "RTPS") != 0) return false;
  bool plain = false, protected_ = false;
  for (std::size_t at = 20; at + 4 <= d.size();) {
    const std::uint8_t id = static_cast<std::uint8_t>(d[at]);
    const bool little = (static_cast<unsigned char>(d[at + 1]) & 1) != 0;
    std::size_t length = u16(d, at + 2, little);
    if (length == 0) length = d.size() - at - 4;  // the last submessage: to the end
    const std::size_t end = at + 4 + length;
    if (end > d.size()) break;
    if (id == kData && length >= kDataFixed) {
      const std::uint8_t writer_kind = static_cast<std::uint8_t>(d[at + 15]);
      const bool inline_qos = (static_cast<unsigned char>(d[at + 1]) & 2) != 0;
      const std::size_t payload = at + 8 + u16(d, at + 6, little);
      // User writers only (entity kind 0x02/0x03; builtin ones have the top bits set),
      // no inline QoS, a VelocityCommand of this robot in plain little-endian CDR.
      if ((writer_kind & 0xc0) == 0 && !inline_qos && little && end - payload >= kCommandPayload &&
          end - payload < kCommandPayload + 4 && d[payload] == 0 && d[payload + 1] == 1 &&
          u32(d, payload + kEncapsulation, true) == robot) {
        d[at + kSnHigh] = static_cast<char>(d[at + kSnHigh] ^ 1);  // writerSN + 2^32
        d[payload + kSeqByte5] = static_cast<char>(d[payload + kSeqByte5] ^ 1);
        d[payload + kStateSeqByte5] = static_cast<char>(d[payload + kStateSeqByte5] ^ 1);
        plain = true;
      }
    } else if (id == kSecBody && at >= 24 && static_cast<std::uint8_t>(d[at - 24]) == kSecPrefix) {
      // SEC_BODY: the ciphertext's length (big-endian) and the ciphertext of the whole
      // plain submessage; flip the bits where a DATA of a command has them.
      const std::size_t text = at + 8;
      const std::size_t pay = text + kDataFixed + kCryptoHeader;
      if (pay + kStateSeqByte5 < end) {
        d[text + kSnHigh] = static_cast<char>(d[text + kSnHigh] ^ 1);
        d[pay + kSeqByte5] = static_cast<char>(d[pay + kSeqByte5] ^ 1);
        d[pay + kStateSeqByte5] = static_cast<char>(d[pay + kStateSeqByte5] ^ 1);
        protected_ = true;
      }
    }
    at = end;
  }
  c.forged_plain += plain;
  c.forged_protected += protected_;
  return plain || protected_;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-forger: replays and forges a DDS domain's datagrams on lo (tests only)"};
  int domain = 0;
  std::uint32_t robot = 1;
  double duration = 8.0;
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--robot", robot, "the robot whose plain commands are forged")
      ->capture_default_str();
  app.add_option("--duration", duration, "how long to capture and send [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const int lo = 7400 + 250 * domain, hi = lo + 250;  // Fast DDS's port map
  const int cap = ::socket(AF_PACKET, SOCK_DGRAM | SOCK_CLOEXEC, htons(ETH_P_IP));
  if (cap < 0) {
    std::printf("SKIPPED: a raw AF_PACKET socket on lo needs CAP_NET_RAW (root): %s\n",
                std::strerror(errno));
    return kSkipCode;
  }
  sockaddr_ll ll{};
  ll.sll_family = AF_PACKET;
  ll.sll_protocol = htons(ETH_P_IP);
  ll.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
  if (ll.sll_ifindex == 0 || ::bind(cap, reinterpret_cast<const sockaddr*>(&ll), sizeof ll) != 0) {
    std::printf("twr-forger: cannot bind the raw socket to lo: %s\n", std::strerror(errno));
    return 1;
  }
  const int out = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in self{};
  self.sin_family = AF_INET;
  self.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t self_len = sizeof self;
  if (out < 0 || ::bind(out, reinterpret_cast<const sockaddr*>(&self), sizeof self) != 0 ||
      ::getsockname(out, reinterpret_cast<sockaddr*>(&self), &self_len) != 0) {
    std::printf("twr-forger: cannot open a UDP socket on 127.0.0.1: %s\n", std::strerror(errno));
    return 1;
  }
  const int own_port = ntohs(self.sin_port);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::printf("capturing\n");
  std::fflush(stdout);

  Counts c;
  const auto send_to = [&](const std::string& d, int port) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    return ::sendto(out, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                    sizeof to) == static_cast<ssize_t>(d.size());
  };
  std::vector<unsigned char> buf(1 << 17);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
  while (!g_stop && std::chrono::steady_clock::now() < end) {
    pollfd p{cap, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    sockaddr_ll from{};
    socklen_t from_len = sizeof from;
    const ssize_t n =
        ::recvfrom(cap, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &from_len);
    // lo shows each datagram twice: as sent (PACKET_OUTGOING) and as received.
    if (n < static_cast<ssize_t>(sizeof(iphdr)) || from.sll_pkttype == PACKET_OUTGOING) continue;
    iphdr ip;
    std::memcpy(&ip, buf.data(), sizeof ip);
    const std::size_t ihl = ip.ihl * 4u;
    if (ip.version != 4 || ip.protocol != IPPROTO_UDP ||
        static_cast<std::size_t>(n) < ihl + sizeof(udphdr)) {
      continue;
    }
    udphdr udp;
    std::memcpy(&udp, buf.data() + ihl, sizeof udp);
    const int dport = ntohs(udp.dest), sport = ntohs(udp.source);
    if (dport < lo || dport >= hi || sport == own_port) continue;
    const std::string d(reinterpret_cast<const char*>(buf.data() + ihl + sizeof(udphdr)),
                        static_cast<std::size_t>(n) - ihl - sizeof(udphdr));
    std::string f = d;
    if (!forge(f, robot, c)) continue;
    if (send_to(d, dport)) ++c.replayed;
    send_to(f, dport);
    ++c.ports[dport];
  }
  std::printf("replayed %ld\nforged plain %ld\nforged protected %ld\nto ports", c.replayed,
              c.forged_plain, c.forged_protected);
  for (const auto& [port, count] : c.ports) std::printf(" %d:%ld", port, count);
  std::printf("\n");
  ::close(out);
  ::close(cap);
  return 0;
}
