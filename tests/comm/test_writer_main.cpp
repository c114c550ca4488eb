// twr_comm_test_writer: helper process for multiprocess_test.cpp.
//
// Usage: twr_comm_test_writer <domain> <id> <samples> <participants> [transport [profile]]
// Joins <domain> with <transport> (default: loopback), waits until it has discovered
// <participants>-1 others and a reader of twr/<id>/state matched, writes <samples>
// RobotState samples 2 ms apart with <profile> (default "status": reliable, each
// acknowledged before the next; "state": best-effort), then stays until its stdin
// closes, so the others can finish too.
// Exit codes: 0 ok, 1 usage/exception, 2 discovery timeout, 3 match timeout,
// 4 ack timeout, 5 stdin never closed, 6 a peer announced a discovery locator off
// this host (neither UDPv4 127.0.0.1 nor SHM).
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"

namespace {

using namespace std::chrono_literals;
using namespace twr::comm;

// Blocks until stdin reaches EOF or `timeout` passes; true on EOF.
bool wait_stdin_closed(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  char buffer[64];
  while (std::chrono::steady_clock::now() < end) {
    pollfd fd{STDIN_FILENO, POLLIN, 0};
    if (poll(&fd, 1, 100) > 0 && read(STDIN_FILENO, buffer, sizeof buffer) <= 0) return true;
  }
  return false;
}

bool loopback_only(const Participant& participant) {
  for (const auto& peer : participant.peers()) {
    for (const auto& l : peer.metatraffic_locators) {
      if (l.rfind("UDPv4:[127.0.0.1]:", 0) != 0 && l.rfind("SHM:", 0) != 0) return false;
    }
  }
  return true;
}

int run(int domain, std::uint32_t id, int samples, std::size_t participants,
        const Transport& transport, const std::string& profile) {
  Participant participant(domain, "twr-test-writer-" + std::to_string(id), transport);
  Writer<twr::RobotState> writer(participant, state_topic(id), profile);
  if (!participant.wait_for_peers(participants - 1, 20s)) return 2;
  if (!writer.wait_for_matched(1, 20s)) return 3;
  for (int i = 0; i < samples; ++i) {
    twr::RobotState s;
    s.id(id);
    s.seq(static_cast<std::uint64_t>(i));
    s.stamp_ns(monotonic_ns());
    s.x(static_cast<double>(id) + 0.125 * static_cast<double>(i));
    if (!writer.write(s) || !writer.wait_for_acknowledgments(5s)) return 4;
    std::this_thread::sleep_for(2ms);
  }
  if (!wait_stdin_closed(40s)) return 5;
  return loopback_only(participant) ? 0 : 6;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || argc > 7) {
    std::fprintf(stderr,
                 "usage: %s <domain> <id> <samples> <participants> [transport [profile]]\n",
                 argv[0]);
    return 1;
  }
  try {
    const Transport transport = argc > 5 ? parse_transport(argv[5]) : Transport::loopback();
    const std::string profile = argc > 6 ? argv[6] : kStatusProfile;
    return run(std::stoi(argv[1]), static_cast<std::uint32_t>(std::stoul(argv[2])),
               std::stoi(argv[3]), std::stoul(argv[4]), transport, profile);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr_comm_test_writer: %s\n", e.what());
    return 1;
  }
}
