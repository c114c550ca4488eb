#include "recording/replay.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace twr::recording {

namespace {

// One level of a pattern against one level of a topic (neither holds a '/'): '*' stands for
// any run of characters. Greedy, going back to the last '*' on a mismatch: O(|p| |t|) at
// worst, linear in |t| for a given pattern.
bool level_matches(std::string_view p, std::string_view t) {
  std::size_t i = 0, j = 0;
  std::size_t star = std::string_view::npos, star_t = 0;
  while (j < t.size()) {
    if (i < p.size() && p[i] == '*') {
      star = i++;
      star_t = j;
    } else if (i < p.size() && p[i] == t[j]) {
      ++i;
      ++j;
    } else if (star != std::string_view::npos) {
      i = star + 1;
      j = ++star_t;
    } else {
      return false;
    }
  }
  while (i < p.size() && p[i] == '*') ++i;
  return i == p.size();
}

}  // namespace

bool topic_matches(const std::string& pattern, const std::string& topic) {
  std::string_view p = pattern, t = topic;
  while (true) {
    const std::size_t ps = p.find('/'), ts = t.find('/');
    if (!level_matches(p.substr(0, ps), t.substr(0, ts))) return false;
    if (ps == std::string_view::npos || ts == std::string_view::npos) {
      return ps == std::string_view::npos && ts == std::string_view::npos;
    }
    p.remove_prefix(ps + 1);
    t.remove_prefix(ts + 1);
  }
}

std::set<std::uint16_t> select_channels(const std::map<std::uint16_t, mcap::Channel>& channels,
                                        const std::vector<std::string>& patterns) {
  std::set<std::uint16_t> out;
  for (const auto& [id, c] : channels) {
    if (patterns.empty()) out.insert(id);
  }
  for (const std::string& pattern : patterns) {
    bool any = false;
    for (const auto& [id, c] : channels) {
      if (topic_matches(pattern, c.topic)) {
        out.insert(id);
        any = true;
      }
    }
    if (!any) {
      std::string topics;
      for (const auto& [id, c] : channels) topics += (topics.empty() ? "" : ", ") + c.topic;
      throw std::invalid_argument("--topics: '" + pattern +
                                  "' matches no topic of the recording (" +
                                  (topics.empty() ? std::string("it has none") : topics) + ")");
    }
  }
  return out;
}

namespace {

// start + offset, held within the range of std::int64_t (offset: any double). The sum is
// taken in long double, which holds every std::int64_t exactly where it is wider than
// double; where it is not, the bounds round up to 2^63 and a sum below them still fits.
std::int64_t add_held(std::int64_t start, double offset) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  if (std::isnan(offset)) return start;
  const long double sum = static_cast<long double>(start) + static_cast<long double>(offset);
  if (sum >= static_cast<long double>(kMax)) return kMax;
  if (sum <= static_cast<long double>(kMin)) return kMin;
  return static_cast<std::int64_t>(sum);
}

}  // namespace

std::int64_t due_ns(std::int64_t start, std::uint64_t t0, std::uint64_t log_time, double rate) {
  const double after =
      log_time >= t0 ? static_cast<double>(log_time - t0) : -static_cast<double>(t0 - log_time);
  return add_held(start, after / rate);
}

std::int64_t restamp_ns(std::int64_t start, std::uint64_t t0, std::int64_t stamp, double rate) {
  return add_held(start, (static_cast<double>(stamp) - static_cast<double>(t0)) / rate);
}

}  // namespace twr::recording
