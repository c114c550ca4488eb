// convoy.hpp: benchmarks of whole convoys (twr-sim, twr-leader, twr-follower and
// twr-monitor as separate processes): own state hop against the floor, scaling with
// the number of followers, and lockstep speed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/twr_bench/common.hpp"
#include "bench/twr_bench/floor.hpp"

namespace twr::bench {

// What the world prints at the end of a run (sim_world/sim_main.cpp).
struct WorldSummary {
  std::optional<double> matched_s;  // "every endpoint matched after X s"
  bool complete = false;            // the "N steps in X s" line was there
  double steps = 0, wall_s = 0, steps_per_s = 0;
  double late = 0, overruns = 0, worst_us = 0, braked = 0;
  double loop_p50_us = 0, loop_p99_us = 0, loop_max_us = 0;
};
WorldSummary parse_world_log(const std::string& text);

// ---- hop ----
struct HopOptions {
  std::vector<int> rates{100, 1000};
  int reps = 5;
  double duration_s = 8.0;  // sim time per convoy run; the floor sends as many samples
};
nlohmann::json run_hop(Context& ctx, const HopOptions& o);

// ---- scale ----
struct ScaleOptions {
  std::vector<int> sizes{1, 4, 16, 32, 64, 100};
  double rate_hz = 100.0;
  double duration_s = 10.0;
};
nlohmann::json run_scale(Context& ctx, const ScaleOptions& o);

// ---- lockstep ----
struct LockstepOptions {
  std::vector<int> followers{1, 19};
  int steps = 5000;
  int reps = 3;
};
nlohmann::json run_lockstep(Context& ctx, const LockstepOptions& o);

// ---- floor (standalone) ----
struct FloorOptions {
  std::vector<int> rates{100, 1000};
  int samples = 0;  // 0: 10 s worth at each rate (3 s with --quick)
};
nlohmann::json run_floor_command(Context& ctx, const FloorOptions& o);

}  // namespace twr::bench
