// replay.hpp: what twr-replay plays (no DDS): the recording's channels that --topics
// selects, and the pace.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcap/mcap.hpp"

namespace twr::recording {

// True if `topic` matches `pattern`: equal, or `pattern` with '*' standing for any run of
// characters within one level ("twr/*/state", "twr/1/*").
bool topic_matches(const std::string& pattern, const std::string& topic);

// The channel ids whose topic one of `patterns` matches (all when empty). Throws
// std::invalid_argument naming a pattern that matches no channel, with the file's topics.
std::set<std::uint16_t> select_channels(const std::map<std::uint16_t, mcap::Channel>& channels,
                                        const std::vector<std::string>& patterns);

// The replay's clock: a message logged at `log_time` is due at `start` plus its time after
// the first log time `t0`, divided by `rate` [ns].
std::int64_t due_ns(std::int64_t start, std::uint64_t t0, std::uint64_t log_time, double rate);
// A recorded stamp mapped to the replay's clock as the log times are [ns].
std::int64_t restamp_ns(std::int64_t start, std::uint64_t t0, std::int64_t stamp, double rate);

}  // namespace twr::recording
