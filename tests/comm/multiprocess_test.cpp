// Multi-process: 5 helper processes (twr_comm_test_writer) and this one, 6
// participants in 6 processes on the default loopback-only profile. Every process
// must discover all 5 others (with Fast DDS's default maxInitialPeersRange of 4,
// participants 5+ were never discovered: docs/design.md "Fast DDS behaviour the design
// relies on") and every sample must arrive.
//
// Data paths: one helper writes state from another process (in-process pairs use
// Fast DDS's intra-process delivery, which proves nothing about transports), and
// this process checks what carried it: the writer's announced data-sharing QoS and
// locators, and which /dev/shm files this process mapped while receiving (a reader
// maps a data-sharing writer's pool to read samples from it; the SHM transport maps
// segments named fastrtps_*).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/transport.hpp"

extern char** environ;

namespace twr::comm {
namespace {

using namespace std::chrono_literals;

constexpr int kHelpers = 5;
constexpr int kSamples = 20;

// The helper processes this test started; kills (SIGKILL) and reaps only those
// still running when it goes out of scope.
class Helpers {
 public:
  ~Helpers() {
    close_stdin();
    bool killed = false;
    for (pid_t pid : pids_) {
      if (pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        killed = true;
      }
    }
    // A killed Fast DDS process leaves its /dev/shm segments; remove unused ones.
    if (killed) (void)std::system("fastdds shm clean > /dev/null 2>&1");
  }

  // Starts one helper with stdin on the shared pipe. Returns false on failure.
  bool spawn(const std::vector<std::string>& args) {
    if (pipe_[0] < 0 && pipe2(pipe_, O_CLOEXEC) != 0) return false;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipe_[0], STDIN_FILENO);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return false;
    pids_.push_back(pid);
    return true;
  }

  // Closing the pipe's write end tells every helper to finish.
  void close_stdin() {
    for (int& fd : pipe_) {
      if (fd >= 0) close(fd);
      fd = -1;
    }
  }

  // Waits (bounded) for every helper to exit; returns their exit codes (-1: still
  // running at the deadline or killed by a signal). Reaped helpers are forgotten.
  std::vector<int> wait_all(std::chrono::milliseconds timeout) {
    std::vector<int> codes(pids_.size(), -1);
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (std::size_t i = 0; i < pids_.size(); ++i) {
      while (pids_[i] > 0) {
        int status = 0;
        const pid_t r = waitpid(pids_[i], &status, WNOHANG);
        if (r == pids_[i]) {
          codes[i] = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
          pids_[i] = -1;
        } else if (std::chrono::steady_clock::now() >= end) {
          break;
        } else {
          std::this_thread::sleep_for(10ms);
        }
      }
    }
    return codes;
  }

 private:
  std::vector<pid_t> pids_;
  int pipe_[2] = {-1, -1};
};

TEST(MultiProcess, SixParticipantsDiscoverEachOtherOnLoopbackAndDeliverAll) {
  const int domain = TWR_TEST_DOMAIN_MULTIPROCESS;
  Participant monitor(domain, "twr-test-monitor");

  std::mutex mutex;
  std::map<std::uint32_t, std::set<std::uint64_t>> seqs;  // id -> seqs received
  int bad_values = 0;
  std::vector<std::unique_ptr<Reader<twr::RobotState>>> readers;
  for (std::uint32_t id = 1; id <= kHelpers; ++id) {
    readers.push_back(std::make_unique<Reader<twr::RobotState>>(
        monitor, state_topic(id), kStatusProfile, ReaderOptions{},
        [&, id](const twr::RobotState& s) {
          const std::lock_guard lock(mutex);
          // x = id + 0.125 seq, exact in binary: copied values compare exactly.
          if (s.id() != id || s.x() != id + 0.125 * static_cast<double>(s.seq())) ++bad_values;
          seqs[id].insert(s.seq());
        }));
  }

  Helpers helpers;
  for (int id = 1; id <= kHelpers; ++id) {
    ASSERT_TRUE(helpers.spawn({TWR_COMM_TEST_WRITER, std::to_string(domain), std::to_string(id),
                               std::to_string(kSamples), std::to_string(kHelpers + 1)}));
  }

  // One bound for discovery and data together (30 s), then 15 s for the helpers to
  // exit: below ctest's 60 s TIMEOUT even when everything fails.
  const auto end = std::chrono::steady_clock::now() + 30s;
  EXPECT_TRUE(monitor.wait_for_peers(kHelpers, 30s)) << "discovered " << monitor.peer_count();
  const auto all_in = [&] {
    const std::lock_guard lock(mutex);
    for (std::uint32_t id = 1; id <= kHelpers; ++id) {
      if (seqs[id].size() < static_cast<std::size_t>(kSamples)) return false;
    }
    return true;
  };
  while (!all_in() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(20ms);

  helpers.close_stdin();
  const auto codes = helpers.wait_all(15s);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    EXPECT_EQ(codes[i], 0) << "helper id " << i + 1 << " (see exit codes in test_writer_main)";
  }
  {
    const std::lock_guard lock(mutex);
    for (std::uint32_t id = 1; id <= kHelpers; ++id) {
      EXPECT_EQ(seqs[id].size(), static_cast<std::size_t>(kSamples)) << "from helper " << id;
    }
    EXPECT_EQ(bad_values, 0);
  }
  for (const auto& peer : monitor.peers()) {
    for (const auto& l : peer.metatraffic_locators) {
      EXPECT_EQ(l.rfind("UDPv4:[127.0.0.1]:", 0), 0u) << peer.name << ": " << l;
    }
  }
}

// The /dev/shm files this process has mapped now (names, from /proc/self/maps).
std::set<std::string> shm_mappings() {
  std::set<std::string> out;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  const std::string dir = "/dev/shm/";
  while (std::getline(maps, line)) {
    const auto at = line.find(dir);
    if (at == std::string::npos) continue;
    std::string name = line.substr(at + dir.size());
    if (const auto sp = name.find(' '); sp != std::string::npos) name.resize(sp);
    out.insert(name);
  }
  return out;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

// What carried state samples from a helper process to this one.
struct DataPath {
  std::size_t received = 0;
  std::optional<RemoteEndpoint> writer;  // the helper's state writer, as announced
  std::set<std::string> mapped;          // /dev/shm files newly mapped here while receiving
  int helper_exit = -1;
};

// Given a helper process writing state (profile "state", best-effort) on
// `transport`, when this process reads it on the same transport, then report the path.
DataPath observe_state_path(int domain, const Transport& transport) {
  constexpr std::uint32_t kId = 1;
  constexpr int kStateSamples = 300;  // 2 ms apart: ~0.6 s of traffic
  DataPath path;
  // Fast DDS keeps some segments of earlier (deleted) participants of this process
  // mapped: count only what this participant maps.
  const std::set<std::string> before = shm_mappings();
  Participant participant(domain, "twr-test-path-reader", transport);
  std::atomic<std::size_t> received{0};
  Reader<twr::RobotState> reader(participant, state_topic(kId), kStateProfile, ReaderOptions{},
                                 [&](const twr::RobotState&) { ++received; });
  Helpers helpers;
  EXPECT_TRUE(helpers.spawn({TWR_COMM_TEST_WRITER, std::to_string(domain), std::to_string(kId),
                             std::to_string(kStateSamples), "2", to_string(transport),
                             kStateProfile}));
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (received < 50 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(10ms);
  }
  for (const auto& name : shm_mappings()) {  // while the writer is still matched
    if (before.count(name) == 0) path.mapped.insert(name);
  }
  path.received = received;
  for (const auto& e : participant.remote_endpoints()) {
    if (e.writer && e.topic == state_topic(kId)) path.writer = e;
  }
  helpers.close_stdin();
  path.helper_exit = helpers.wait_all(15s).at(0);
  return path;
}

// "fast_datasharing_<guid prefix>_<entity id>": a data-sharing writer's pool.
std::string data_sharing_segment(const RemoteEndpoint& writer) {
  std::string name = writer.guid;
  if (const auto bar = name.find('|'); bar != std::string::npos) name[bar] = '_';
  return "fast_datasharing_" + name;
}

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

// Default transport: state between processes goes by data-sharing (the reader maps
// the writer's pool), and the writer announces SHM as its only user-data locator.
TEST(DataPath, DefaultDeliversStateByDataSharing) {
  const DataPath path = observe_state_path(TWR_TEST_DOMAIN_MULTIPROCESS, Transport::loopback());
  EXPECT_EQ(path.helper_exit, 0);
  EXPECT_GE(path.received, 50u);
  ASSERT_TRUE(path.writer.has_value()) << "helper's state writer not discovered";
  EXPECT_TRUE(path.writer->data_sharing);
  EXPECT_FALSE(path.writer->data_sharing_domains.empty());
  EXPECT_EQ(path.mapped.count(data_sharing_segment(*path.writer)), 1u)
      << "expected " << data_sharing_segment(*path.writer) << " mapped; mapped: "
      << joined(path.mapped);
  for (const auto& l : path.writer->locators) EXPECT_TRUE(starts_with(l, "SHM:")) << l;
}

// --transport shm: state goes over the SHM transport only; data-sharing is off, so no
// data-sharing pool is mapped.
TEST(DataPath, ShmDeliversStateOverShmTransportWithoutDataSharing) {
  const DataPath path = observe_state_path(TWR_TEST_DOMAIN_SHM, Transport::shm());
  EXPECT_EQ(path.helper_exit, 0);
  EXPECT_GE(path.received, 50u);
  ASSERT_TRUE(path.writer.has_value()) << "helper's state writer not discovered";
  EXPECT_FALSE(path.writer->data_sharing);
  ASSERT_FALSE(path.writer->locators.empty());
  for (const auto& l : path.writer->locators) EXPECT_TRUE(starts_with(l, "SHM:")) << l;
  bool shm_transport = false;
  for (const auto& name : path.mapped) {
    EXPECT_FALSE(starts_with(name, "fast_datasharing_")) << name;
    shm_transport = shm_transport || starts_with(name, "fastrtps_");
  }
  EXPECT_TRUE(shm_transport) << "no SHM transport segment mapped: " << joined(path.mapped);
}

// --transport udp-loopback: state goes by UDP on 127.0.0.1 only. The writer announces
// data-sharing off and UDPv4 127.0.0.1 locators only, and this process maps no
// shared memory of Fast DDS at all (no data-sharing pool, no SHM transport segment).
TEST(DataPath, UdpLoopbackDeliversStateByUdpOnly) {
  const DataPath path =
      observe_state_path(TWR_TEST_DOMAIN_UDP_LOOPBACK, Transport::udp_loopback());
  EXPECT_EQ(path.helper_exit, 0);
  EXPECT_GE(path.received, 50u);
  ASSERT_TRUE(path.writer.has_value()) << "helper's state writer not discovered";
  EXPECT_FALSE(path.writer->data_sharing);
  ASSERT_FALSE(path.writer->locators.empty());
  for (const auto& l : path.writer->locators) {
    EXPECT_TRUE(starts_with(l, "UDPv4:[127.0.0.1]:")) << l;
  }
  for (const auto& name : path.mapped) {
    EXPECT_FALSE(starts_with(name, "fast_datasharing_") || starts_with(name, "fastrtps_"))
        << "mapped " << name;
  }
}

}  // namespace
}  // namespace twr::comm
