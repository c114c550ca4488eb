#pragma once
// The results of twr-design as JSON (nlohmann) and as text.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "design/gains.hpp"
#include "design/maps.hpp"
#include "design/tune.hpp"

namespace twr::design {

/// The settings of a sweep: grid and simulation options (an infinite limit is null).
nlohmann::json settings_json(const Grid& grid, const SimOptions& sim);

/// One run: counts, fractions, the slowest settling time and the fraction by psi_e layer.
nlohmann::json roa_run_json(const RoaRun& run);
/// One line of text for a run.
std::string roa_run_text(const RoaRun& run, const SimOptions& sim);

nlohmann::json gains_json(const GainsReport& report);

nlohmann::json evaluation_json(const Evaluation& e);
nlohmann::json tune_json(const TuneResult& result, const TuneOptions& options);
/// A markdown table: the best design found beside 2c and 3c.
std::string tune_text(const TuneResult& result, const TuneOptions& options);

}  // namespace twr::design
