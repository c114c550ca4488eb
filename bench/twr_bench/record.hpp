// record.hpp: twr-bench record, the cost of recording (--mcap) a real-time convoy.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bench/twr_bench/common.hpp"

namespace twr::bench {

struct RecordOptions {
  int followers = 3;
  double rate_hz = 100.0;
  double duration_s = 20.0;
  int reps = 3;
  std::string compression = "zstd";
};
nlohmann::json run_record(Context& ctx, const RecordOptions& o);

}  // namespace twr::bench
