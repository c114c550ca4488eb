#pragma once
// Children started elsewhere through a `runner:` (docs/hosts.md): the command words put
// before a child's argv (["ssh", "-tt", "robot3"], ["ip", "netns", "exec", "ns3"]). The
// launcher supervises such a child by the local process it starts (the runner's: ssh, or
// the program itself after `ip netns exec`), and its own checks of the local network (the
// domain probe, its own Discovery Server on 127.0.0.1, /dev/shm) say nothing about the
// other side: this file decides what applies.

#include <optional>
#include <string>
#include <vector>

#include "launch/discovery.hpp"
#include "launch/launch_config.hpp"
#include "launch/supervisor.hpp"

namespace twr::launch {

/// The runner child `name` ("world", "leader", "follower-3", "monitor") is started
/// through: its own key, else its group's (followers.runner), else the file's default
/// runner. nullopt: started here (no runner, or `runner: local`).
std::optional<Runner> runner_of(const LaunchConfig& c, const std::string& name);

/// The convoy's children ("world", "leader", "follower-<id>"..., "monitor").
std::vector<std::string> child_names(const LaunchConfig& c);

/// The children that start through a runner, as "world (ip netns exec ns-a)".
std::vector<std::string> children_through_runners(const LaunchConfig& c);

/// `child` (argv[0]: the launcher's path to `program`, e.g. "twr-sim") started through
/// `r`: argv[0] becomes r.programs/program (or the bare name for programs PATH; the
/// launcher's path when programs is empty) and r.command goes in front, its first word
/// found in `path` (a PATH value) unless it holds a '/'. Throws std::invalid_argument
/// naming r.field when the runner's program is found nowhere.
void run_through(ChildSpec& child, const Runner& r, const std::string& program,
                 const std::string& path);

/// Throws std::invalid_argument when a child starts through a runner while the plan is a
/// Discovery Server of the launcher's own (it listens on 127.0.0.1 of the launcher's
/// host, out of the other side's reach), naming the child and what to give instead.
void check_runner_discovery(const LaunchConfig& c, const DiscoveryPlan& plan);

/// A warning when children start through runners on a transport that stays on one host
/// (loopback, shm, udp-loopback, lossy-udp): a runner on another host cannot reach the
/// others over it. Empty otherwise (also for a udp:<interface> transport).
std::string runner_transport_warning(const LaunchConfig& c);

}  // namespace twr::launch
