// endpoint_util.hpp: internal helpers shared by writer.cpp and reader.cpp.
#pragma once

#include <fastdds/rtps/common/Time_t.h>

#include <chrono>
#include <thread>

namespace twr::comm::detail {

// A std::chrono duration as a Fast DDS Duration_t (saturating at ~68 years).
inline eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds ns) {
  const auto sec = std::chrono::duration_cast<std::chrono::seconds>(ns);
  const auto rest = ns - sec;
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(sec.count()),
                                        static_cast<std::uint32_t>(rest.count()));
}

// Polls `done` every 5 ms until it returns true or `timeout` passes.
template <class Predicate>
bool poll_until(Predicate done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace twr::comm::detail
