// twr-bench headway: the smallest string-stable time headway, measured with the offline
// runner, next to the one the linearised analysis predicts (docs/spacing.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace twr::bench {

struct HeadwayOptions {
  std::vector<std::string> controllers{"1a", "1b", "2c", "3a", "3c"};
  std::vector<double> delays_ms{0, 50, 100};  // uncompensated input delay
  int followers = 10;                         // the chain behind a stop-and-go leader
  double dt = 0.01;                           // [s]
  double duration_s = 40.0;                   // [s]
  double d0 = 0.5;                            // [m]
};

/// Prints the table and returns it as JSON. Pure computation: no processes, no DDS.
nlohmann::json run_headway(const HeadwayOptions& o);

}  // namespace twr::bench
