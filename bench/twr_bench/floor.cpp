#include "bench/twr_bench/floor.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "cli/shutdown.hpp"
#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"
#include "core/latency.hpp"

namespace twr::bench {
namespace {

// The floor's topic: the convoy's state topic of robot 1 (on a domain of its own).
const std::uint32_t kFloorRobot = 1;

struct Collected {
  std::mutex mutex;
  core::LatencyHistogram hop;           // write -> delivery callback [us]
  core::LatencyHistogram interarrival;  // between deliveries [us]
  std::int64_t last_ns = 0;
  std::uint64_t newest = 0;
  bool any = false;
  int received = 0;
};

}  // namespace

int floor_warmup(double rate_hz) {
  return std::max(20, static_cast<int>(std::lround(0.2 * rate_hz)));
}

int floor_peer_main(int domain, double rate_hz, int samples, int warmup) {
  cli::install_shutdown_handlers();
  comm::Participant participant(domain, "twr-bench-floor-writer");
  comm::Writer<twr::RobotState> writer(participant, comm::state_topic(kFloorRobot),
                                       comm::kStateProfile);
  if (!writer.wait_for_matched(1, std::chrono::seconds(30))) {
    std::fprintf(stderr, "twr-bench floor-peer: no reader matched within 30 s on domain %d\n", domain);
    return 1;
  }
  // The reader matches the writer a little after the writer matched it; the warm-up
  // samples cover what it misses.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto period = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  const std::int64_t t0 = comm::monotonic_ns() + period;
  twr::RobotState s;
  s.id(kFloorRobot);
  const int total = warmup + samples;
  for (int k = 0; k < total; ++k) {
    const std::int64_t due = t0 + static_cast<std::int64_t>(k) * period;
    timespec ts{static_cast<time_t>(due / 1'000'000'000), static_cast<long>(due % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      if (cli::shutdown_requested()) return 130;
    }
    if (cli::shutdown_requested()) return 130;
    s.seq(static_cast<std::uint64_t>(k));
    s.sim_time(static_cast<double>(k) / rate_hz);
    s.x(0.001 * k);
    s.stamp_ns(comm::monotonic_ns());
    writer.write(s);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return 0;
}

FloorResult run_floor(Context& ctx, double rate_hz, int samples) {
  FloorResult r;
  r.rate_hz = rate_hz;
  r.samples = samples;
  r.warmup = floor_warmup(rate_hz);
  r.domain = ctx.domain();
  r.load = load_average();
  Collected c;
  const auto warmup = static_cast<std::uint64_t>(r.warmup);
  {
    comm::Participant participant(r.domain, "twr-bench-floor-reader");
    comm::Reader<twr::RobotState> reader(
        participant, comm::state_topic(kFloorRobot), comm::kStateProfile, comm::ReaderOptions{},
        [&c, warmup](const twr::RobotState& s) {
          const std::int64_t now = comm::monotonic_ns();  // where a follower takes it
          std::lock_guard lock(c.mutex);
          if (c.any && s.seq() <= c.newest) return;
          c.any = true;
          c.newest = s.seq();
          if (s.seq() < warmup) {
            c.last_ns = now;
            return;
          }
          c.hop.add(static_cast<double>(now - s.stamp_ns()) * 1e-3);
          if (c.last_ns != 0) c.interarrival.add(static_cast<double>(now - c.last_ns) * 1e-3);
          c.last_ns = now;
          ++c.received;
        });
    const std::string tag = "floor-" + std::to_string(static_cast<int>(rate_hz)) + "hz-d" +
                            std::to_string(r.domain) + "-" + std::to_string(ctx.next);
    Child peer("floor-peer",
               {self_exe(), "floor-peer", "--domain", std::to_string(r.domain), "--rate",
                std::to_string(rate_hz), "--samples", std::to_string(samples), "--warmup",
                std::to_string(r.warmup)},
               ctx.log_path(tag));
    const double expect_s = static_cast<double>(samples + r.warmup) / rate_hz + 40.0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(expect_s);
    while (peer.running()) {
      check_interrupt();
      if (std::chrono::steady_clock::now() > end) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    peer.stop();
    r.peer = peer.describe();
    ctx.after_run({&peer});
    if (peer.status() != 0) {
      throw std::runtime_error("floor-peer " + r.peer + " (log: " + peer.log() + ")");
    }
  }
  std::lock_guard lock(c.mutex);
  r.received = c.received;
  r.p50_us = c.hop.percentile(0.5);
  r.p90_us = c.hop.percentile(0.9);
  r.p99_us = c.hop.percentile(0.99);
  r.p999_us = std::min(c.hop.percentile(0.999), c.hop.max());
  r.max_us = c.hop.max();
  r.mean_us = c.hop.mean();
  r.jitter_sd_us = c.interarrival.stddev();
  r.jitter_p99_p50_us = c.interarrival.percentile(0.99) - c.interarrival.percentile(0.5);
  return r;
}

nlohmann::json to_json(const FloorResult& r) {
  return {{"rate_hz", r.rate_hz},     {"samples", r.samples},   {"received", r.received},
          {"warmup", r.warmup},       {"p50_us", r.p50_us},     {"p90_us", r.p90_us},
          {"p99_us", r.p99_us},       {"p999_us", r.p999_us},   {"max_us", r.max_us},
          {"mean_us", r.mean_us},     {"jitter_us", {{"stddev", r.jitter_sd_us},
                                                    {"p99_minus_p50", r.jitter_p99_p50_us}}},
          {"load", r.load},           {"domain", r.domain}};
}

void print_floor(const std::vector<FloorResult>& rows) {
  Table t({"rate [Hz]", "N", "received", "p50 [us]", "p90 [us]", "p99 [us]", "p99.9 [us]",
           "max [us]", "jitter sd [us]", "jitter p99-p50 [us]", "load"});
  for (const FloorResult& r : rows) {
    t.row({fmt(r.rate_hz), std::to_string(r.samples), std::to_string(r.received), fmt(r.p50_us),
           fmt(r.p90_us), fmt(r.p99_us), fmt(r.p999_us), fmt(r.max_us), fmt(r.jitter_sd_us, 1),
           fmt(r.jitter_p99_p50_us), fmt(r.load, 2)});
  }
  std::printf("floor: raw RobotState writer -> reader, two processes, \"state\" profile, "
              "loopback (data-sharing); one-way latency stamp before write() -> delivery callback\n\n");
  t.print();
}

}  // namespace twr::bench
