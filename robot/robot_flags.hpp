#pragma once
// twr-leader's and twr-follower's flags: the parser setup each program uses, and the argv
// a launcher gives it, so that the two cannot drift (tests/launch's round trip).

#include <CLI/CLI.hpp>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cli/controller_flags.hpp"
#include "cli/convoy_flags.hpp"
#include "cli/dds_flags.hpp"
#include "robot/node_flags.hpp"

namespace twr::robot {

/// How long a robot waits for the world's first state, and for the next one, before it
/// gives up (exit) or holds: --start-timeout and --silence-timeout (NodeFlags' defaults).
struct WaitOptions {
  double start_s = NodeFlags{}.start_timeout_s;
  double silence_s = NodeFlags{}.silence_timeout_s;
  bool operator==(const WaitOptions&) const = default;
};

/// Every twr-leader flag, as parsed.
struct LeaderFlags {
  NodeFlags node;
  cli::ProfileFlags profile;
  unsigned id = 0;
  std::optional<double> duration;  ///< [s]
};
void add_leader_flags(CLI::App& app, LeaderFlags& flags);

/// What a launcher sets of the leader.
struct LeaderOptions {
  std::string profile = "paper";
  double speed = 1.0, radius = 3.0;
  std::string waypoints_file;  ///< empty: none
  cli::DdsFlags dds;
  WaitOptions wait{};  ///< passed only where it differs from the defaults
  bool state_batch = false;  ///< --state-batch
  bool operator==(const LeaderOptions&) const = default;
};
/// twr-leader's argv for `o` (without the program).
std::vector<std::string> leader_args(const LeaderOptions& o);
LeaderOptions leader_options_of(const LeaderFlags& f);

/// Every twr-follower flag, as parsed.
struct FollowerFlags {
  NodeFlags node;
  cli::ControllerFlags controller;
  cli::SpacingFlags spacing;
  cli::SafetyFlags safety;
  cli::ImpairmentFlags impairment;
  unsigned id = 1;
  std::optional<unsigned> target;  ///< default id - 1
  double silent_after = std::numeric_limits<double>::infinity();
};
void add_follower_flags(CLI::App& app, FollowerFlags& flags);

/// What a launcher sets of a follower.
struct FollowerOptions {
  unsigned id = 1;
  std::optional<unsigned> target;
  std::string controller = "2c";
  double gap_s = core::Spacing{}.gap_s, d0 = core::Spacing{}.d0;
  double rate = 0.0;  ///< [Hz]; 0: answer every state
  cli::ImpairmentFlags impairment;
  cli::DdsFlags dds;
  WaitOptions wait{};  ///< passed only where it differs from the defaults
  bool state_batch = false;  ///< --state-batch
  bool operator==(const FollowerOptions&) const = default;
};
/// twr-follower's argv for `o` (without the program); the impairment flags only when
/// they differ from none.
std::vector<std::string> follower_args(const FollowerOptions& o);
FollowerOptions follower_options_of(const FollowerFlags& f);

}  // namespace twr::robot
