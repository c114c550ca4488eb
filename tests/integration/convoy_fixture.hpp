#pragma once
// Shared by the multi-process convoy tests: starting a convoy on this test's own DDS
// domain, reading the world's recording, and checking that /dev/shm is left clean.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "launch/shm_cleanup.hpp"
#include "process_group.hpp"

namespace twr::test {

/// The transport of the tests that SIGKILL or stop one process while the others run. Over
/// shared memory a process killed inside a shared-memory exchange can leave a mutex of
/// its segment locked, and Fast DDS 2.9 then aborts the process on the other side once its
/// lock times out ("Interprocess mutex timeout ... owner died"; measured with
/// scripts/kill-survival, docs/faults.md). Over UDP nothing is shared.
inline const std::vector<std::string> kUdp{"--transport", "udp-loopback"};

/// `a` followed by `b`.
inline std::vector<std::string> joined(std::vector<std::string> a,
                                       const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// One row of a world recording (offline columns, plus the real-time ones when present).
struct Sample {
  double t, x, y, psi, u, r, x_e, y_e, psi_e;
  long long answered_seq = -1;  // real time: state seq the applied command answered
  int late = 0, braking = 0;
};

struct Record {
  std::map<int, std::vector<Sample>> robots;
  std::size_t rows = 0;
};

inline Record parse_record(const std::string& text) {
  Record rec;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    while (f.size() < 14) f.emplace_back();
    const auto num = [](const std::string& s) { return s.empty() ? NAN : std::stod(s); };
    Sample s{num(f[0]), num(f[3]), num(f[4]), num(f[5]), num(f[6]),
             num(f[7]), num(f[8]), num(f[9]), num(f[10])};
    s.answered_seq = f[11].empty() ? -1 : std::stoll(f[11]);
    s.late = f[12] == "1";
    s.braking = f[13] == "1";
    rec.robots[std::stoi(f[1])].push_back(s);
    ++rec.rows;
  }
  return rec;
}

/// The sim time of the last complete row of a world recording (CSV, sim time first), or -1
/// while it has none. Reads only the file's end.
inline double recorded_sim_time(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) return -1.0;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const auto end = tail.rfind('\n');
  if (end == std::string::npos || end == 0) return -1.0;
  const auto start = tail.rfind('\n', end - 1);
  if (start == std::string::npos) return -1.0;  // the header only, or a row cut at `from`
  try {
    return std::stod(tail.substr(start + 1, end - start - 1));
  } catch (const std::exception&) {
    return -1.0;  // the header
  }
}

/// Waits until the world's recording `csv` reaches sim time `t` (polled, bounded by
/// `timeout`). True if it did.
inline bool wait_for_recorded_time(const std::filesystem::path& csv, double t,
                                   std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (recorded_sim_time(csv) < t) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

class ConvoyTest : public ::testing::Test {
 protected:
  void SetUp() override { shm_before_ = launch::fastdds_shm_entries(); }
  void TearDown() override {
    // Every process this test started has exited (ProcessGroup reaped it): the shared
    // memory they made must be gone too. New files that some live process still maps
    // belong to others (another run on this machine), not to this test.
    const std::set<std::string> used = launch::shm_in_use();
    std::vector<std::string> left;
    for (const auto& e : launch::fastdds_shm_entries()) {
      if (!shm_before_.count(e) && !used.count(e)) {
        left.push_back(e);
      }
    }
    EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << left.size() << " entries, e.g. "
                              << (left.empty() ? "" : left.front());
  }

  static std::vector<std::string> with_domain(std::vector<std::string> argv) {
    argv.push_back("--domain");
    argv.push_back(test_domain());
    return argv;
  }

  /// Starts the world (with `world_args`), the leader and followers 1..n (each tracking
  /// the one ahead) as "world", "leader", "follower-<i>".
  static void start_convoy(ProcessGroup& g, const std::vector<std::string>& world_args,
                           const std::vector<std::string>& leader_args,
                           const std::vector<std::string>& follower_args, int followers) {
    // 45 s: the tests wait up to 60 s for a convoy's first steps, so a start that fails
    // ends with the world's own report (what it discovered and matched) in the log.
    std::vector<std::string> w{TWR_SIM_BIN, "--start-timeout", "45"};
    w.insert(w.end(), world_args.begin(), world_args.end());
    g.start("world", with_domain(w));
    std::vector<std::string> l{TWR_LEADER_BIN};
    l.insert(l.end(), leader_args.begin(), leader_args.end());
    g.start("leader", with_domain(l));
    for (int i = 1; i <= followers; ++i) {
      std::vector<std::string> f{TWR_FOLLOWER_BIN, "--id", std::to_string(i)};
      f.insert(f.end(), follower_args.begin(), follower_args.end());
      g.start("follower-" + std::to_string(i), with_domain(f));
    }
  }

  /// start_convoy with every process over UDP (kUdp).
  static void start_convoy_over_udp(ProcessGroup& g, const std::vector<std::string>& world_args,
                                    const std::vector<std::string>& leader_args,
                                    const std::vector<std::string>& follower_args, int followers) {
    start_convoy(g, joined(world_args, kUdp), joined(leader_args, kUdp),
                 joined(follower_args, kUdp), followers);
  }

  // The paper scenario run offline with controller 2c (the lockstep runs' reference),
  // written to `dir`/offline.csv (its own process group in `dir`/offline).
  static void write_offline_paper(const std::filesystem::path& dir) {
    ProcessGroup offline(dir / "offline");
    offline.start("offline", {TWR_SIM_BIN, "--offline", "--scenario", "paper", "--controller", "2c",
                              "--csv", (dir / "offline.csv").string()});
    ASSERT_TRUE(offline.wait_all(std::chrono::seconds(60)));
    ASSERT_EQ(offline.exit_code("offline"), 0) << offline.report();
  }

  std::set<std::string> shm_before_;
};

}  // namespace twr::test
