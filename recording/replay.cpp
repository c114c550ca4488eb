#include "recording/replay.hpp"

#include <stdexcept>

namespace twr::recording {

bool topic_matches(const std::string& pattern, const std::string& topic) {
  std::size_t p = 0, t = 0;
  while (p < pattern.size()) {
    if (pattern[p] == '*') {
      ++p;
      // '*' matches within one level: try every end up to the next '/'.
      for (std::size_t end = t;; ++end) {
        if (topic_matches(pattern.substr(p), topic.substr(end))) return true;
        if (end == topic.size() || topic[end] == '/') return false;
      }
    }
    if (t == topic.size() || pattern[p] != topic[t]) return false;
    ++p;
    ++t;
  }
  return t == topic.size();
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

}  // namespace twr::recording
