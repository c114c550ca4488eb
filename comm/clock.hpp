// clock.hpp: the clock every latency stamp in the messages uses.
#pragma once

#include <cstdint>
#include <ctime>

namespace twr::comm {

// CLOCK_MONOTONIC now [ns]. Valid for differences between processes of one host
// only. Never throws, never allocates.
inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace twr::comm
