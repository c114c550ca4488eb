// replay.hpp: what twr-replay plays (no DDS): the recording's channels that --topics
// selects, and the pace.
#pragma once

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

}  // namespace twr::recording
