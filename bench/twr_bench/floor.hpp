// floor.hpp: the latency floor: a raw writer -> reader of twr::RobotState in two
// processes, with the convoy's "state" QoS profile and the default transport.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/twr_bench/common.hpp"

namespace twr::bench {

struct FloorResult {
  double rate_hz = 0;
  int samples = 0;       // asked for (after the warm-up)
  int received = 0;      // of those, received
  int warmup = 0;        // samples sent first and not counted
  double p50_us = 0, p90_us = 0, p99_us = 0, p999_us = 0, max_us = 0, mean_us = 0;
  double jitter_sd_us = 0, jitter_p99_p50_us = 0;  // inter-arrival time
  double load = 0;       // 1-minute load average at the start
  int domain = 0;
  std::string peer;      // the writer process's end ("exit 0")
};

// Runs one floor measurement: this process reads, a spawned `floor-peer` writes
// `samples` (plus a warm-up) at `rate_hz`.
FloorResult run_floor(Context& ctx, double rate_hz, int samples);
// The hidden `floor-peer` subcommand: the writer side. Returns the exit status.
int floor_peer_main(int domain, double rate_hz, int samples, int warmup);
// Warm-up samples for a rate: 0.2 s worth, at least 20.
int floor_warmup(double rate_hz);

nlohmann::json to_json(const FloorResult& r);
// Prints the floor table.
void print_floor(const std::vector<FloorResult>& rows);

}  // namespace twr::bench
