// sweep.hpp: what injected input delay, jitter and loss do to a convoy's tracking, LAS
// against GAS, with and without compensation (lockstep grid, real-time spot checks), and
// string stability of a long chain behind a stop-and-go leader.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/twr_bench/common.hpp"

namespace twr::bench {

struct SweepOptions {
  std::vector<double> delays_ms{0, 10, 20, 30, 50, 75, 100, 150, 200};
  std::vector<double> losses_pct{0, 10, 20, 30, 40, 50};
  std::vector<std::string> controllers{"2c", "3c"};  // LAS, GAS
  double jitter_ms = 0.0;       // added to every delay point: U[0, jitter)
  int followers = 3;            // the delay and loss grid's chain
  int string_followers = 9;     // the string-stability chain (10 robots)
  double string_delay_ms = 100;  // its impaired runs
  double string_gap_s = 0.5;    // its spacing (the grid uses the convoy's default, 0.5 s / 0.5 m)
  std::vector<std::string> string_policies{"headway", "path-delay"};
  double string_d0 = 0.5;
  double dt = 0.01;             // world step, lockstep and real time (100 Hz) [s]
  double duration_s = 30.0;     // sim time per run [s]
  double settle_s = 12.0;       // errors count from this sim time on [s]
  double unstable_m = 0.5;      // worst max error above this (or a collision): unstable [m]
  double spot_delay_ms = 100;   // real-time spot check of each delay curve
  double spot_loss_pct = 30;    // ... and of each loss curve
  bool realtime = true;         // run the spot checks
  bool string_runs = true;
  std::string out_dir = "out/sweep";  // PNGs, their data and the gnuplot script
};

nlohmann::json run_sweep(Context& ctx, const SweepOptions& o);

}  // namespace twr::bench
