#pragma once
// What a secure convoy's followers must be allowed to read, and whether the PKI grants
// it: a follower reads its target's state and, when it re-targets on a lost target
// (twr-follower --on-target-lost retarget), the states of the chain ahead.

#include <string>
#include <vector>

#include "launch/launch_config.hpp"

namespace twr::launch {

/// Whether follower `f` re-targets when its target leaves (--on-target-lost retarget in
/// its args).
bool retargets(const FollowerSpec& f);

/// The robots whose states follower `f` of `c` reads besides its own: its target and,
/// if it re-targets, its target's target and so on up to the leader (or a robot that is
/// not a follower of `c`).
std::vector<int> tracked_robots(const LaunchConfig& c, const FollowerSpec& f);

/// The topic patterns of the <subscribe> rules of a permissions document (the XML, or
/// the S/MIME text of scripts/make-pki's permissions.p7s, which holds it in the clear).
std::vector<std::string> subscribe_patterns(const std::string& permissions);

/// Under security (c.security set), what the PKI lacks for this convoy, one entry per
/// gap: "follower-3 may not read twr/1/state", "follower-5 has no bundle (...)".
/// Empty: every follower may read every state it tracks.
std::vector<std::string> missing_grants(const LaunchConfig& c);

}  // namespace twr::launch
