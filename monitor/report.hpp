#pragma once
// The headless monitor's end-of-run statistics, as JSON.

#include <string>

#include "monitor/model.hpp"

namespace twr::monitor {

/// Per robot: role, target, samples, state rate, hop/loop latency percentiles, period
/// jitter, errors, late steps, health; plus the world's status. Pretty-printed JSON.
std::string json_report(const Snapshot& snapshot, int domain, double duration_s);

}  // namespace twr::monitor
