// libFuzzer target: the world's robots file. Loads or throws std::invalid_argument.

#include <stdexcept>

#include "sim_world/world_file.hpp"
#include "yaml_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twr::fuzz::InputFile file(data, size);
  try {
    (void)twr::sim::read_world_file(file.path(), twr::sim::Scenario{});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
