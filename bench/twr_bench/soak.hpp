// soak.hpp: a long real-time run: memory growth per process after warm-up, and whether
// deadline misses come in bursts.
#pragma once

#include <nlohmann/json.hpp>

#include "bench/twr_bench/common.hpp"

namespace twr::bench {

struct SoakOptions {
  int followers = 10;
  double minutes = 10.0;
  double rate_hz = 100.0;
  double warmup_s = 60.0;     // RSS growth counts from here
  double sample_s = 10.0;     // RSS sampling period
  double rss_limit_kb = 1024;  // growth target per process after warm-up
};

nlohmann::json run_soak(Context& ctx, const SoakOptions& o);

}  // namespace twr::bench
