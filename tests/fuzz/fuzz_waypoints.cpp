// libFuzzer target: the leader's waypoints file, then the profile built from it. Loads
// or throws std::invalid_argument.

#include <stdexcept>

#include "cli/convoy_flags.hpp"
#include "yaml_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twr::fuzz::InputFile file(data, size);
  try {
    twr::core::WaypointProfile w = twr::cli::read_waypoints(file.path());
    twr::core::LeaderProfile profile(w, {}, 10.0, 0.5);
    for (double t = 0.0; t <= 10.0; t += 0.5) {
      const twr::core::Velocity v = profile.at(t);
      if (!std::isfinite(v.u) || !std::isfinite(v.r)) __builtin_trap();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
