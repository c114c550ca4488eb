// libFuzzer target: the launch file loader. Any input either loads (and then validates
// or not) or throws std::invalid_argument; nothing else may escape.

#include <stdexcept>

#include "launch/launch_config.hpp"
#include "yaml_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twr::fuzz::InputFile file(data, size);
  try {
    const twr::launch::LaunchConfig c = twr::launch::read_launch_file(file.path());
    twr::launch::validate(c);
    (void)twr::launch::followers_of(c);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
