#pragma once
// What twr-convoy launches: one struct, read from a YAML file and overridden by flags.
// Its keys are the rows of launch/schema.cpp (docs/launch.md shows them); examples are in
// launch/*.yaml.

#include <optional>
#include <string>
#include <vector>

#include "core/defaults.hpp"
#include "launch/expect.hpp"

namespace twr::launch {

enum class Restart { kNever, kOnFailure };

/// What a follower's input links do to its own and its target's states (twr-follower
/// --delay, --jitter, --loss, --impair-seed, --compensate).
struct ImpairmentSpec {
  double delay_s = 0.0, jitter_s = 0.0;
  double loss_pct = 0.0;  ///< [0, 100)
  int seed = 1;
  bool compensate = false;
};

/// How a child is started elsewhere (`runner:`, docs/hosts.md): command words put before the
/// child's argv (["ssh", "-tt", "robot3"], ["ip", "netns", "exec", "ns3"]). An empty command
/// (`runner: local`) starts the child as it is, overriding a default runner.
struct Runner {
  std::vector<std::string> command;
  /// The program's directory on the other side; empty: the launcher's own path to it;
  /// "PATH": the program's bare name, found by the other side's PATH.
  std::string programs;
  std::string field;  ///< the key that gave it ("followers.list[1].runner"), for messages
};

/// A follower of the chain; by default id i tracks i - 1 with the convoy's controller.
struct FollowerSpec {
  int id = 1;
  std::optional<int> target;              ///< default id - 1
  std::optional<std::string> controller;  ///< default LaunchConfig::controller
  std::optional<double> gap_s, d0;        ///< default LaunchConfig's
  std::optional<double> rate_hz;          ///< its own control rate (real time)
  std::optional<ImpairmentSpec> impairment;  ///< default LaunchConfig's
  std::vector<std::string> extra_args;    ///< passed to twr-follower as they are
  Restart restart = Restart::kNever;
  std::optional<Runner> runner;           ///< default followers' runner, else LaunchConfig's
};

struct LaunchConfig {
  std::string source = "flags";  ///< the YAML file, for messages
  int domain = 0;
  std::string transport = "loopback";
  std::string security;          ///< directory scripts/make-pki wrote (with bundles/); empty: off
  std::string discovery_server;  ///< "IPv4:PORT" of a Fast DDS Discovery Server; empty: none
  /// How the processes discover each other: auto (SIMPLE up to kSimpleDiscoveryMaxFollowers
  /// followers, else a Discovery Server the launcher starts), simple, or server. A
  /// discovery_server address overrides it (the user's own server).
  std::string discovery = "auto";
  std::optional<Runner> runner;  ///< every child's runner (docs/hosts.md); none: started here
  // World
  bool lockstep = false;
  double rate_hz = core::kDefaultWorldRateHz;  ///< real time [Hz]
  double dt = 0.001;             ///< lockstep [s]
  double duration_s = 30.0;      ///< sim time [s]
  std::string scenario = "line"; ///< line | paper
  double line_spacing_m = 0.5;
  /// world.state_batch: auto (batched from kStateBatchMinFollowers followers, without
  /// security), true or false; when batched, twr-sim --state-batch is set on every child.
  std::string state_batch = "auto";
  std::vector<std::string> world_args;
  Restart world_restart = Restart::kNever;
  std::optional<Runner> world_runner;    ///< default: runner
  // Leader
  std::string profile = "circle";  ///< paper | circle | figure8 | stop-and-go | waypoints
  double speed = 1.0, radius = 3.0;
  std::string waypoints_file;
  std::vector<std::string> leader_args;
  Restart leader_restart = Restart::kNever;
  std::optional<Runner> leader_runner;   ///< default: runner
  // Followers (all the same unless listed one by one)
  int followers = 3;
  std::string controller = "2c";
  double gap_s = 0.5, d0 = 0.5;  // core::Spacing{}'s
  ImpairmentSpec impairment;
  std::vector<FollowerSpec> follower_specs;  ///< empty: followers 1..N with the defaults
  std::optional<Runner> followers_runner;    ///< default: runner
  // Monitor and output
  bool dashboard = false;
  std::optional<Runner> monitor_runner;  ///< default: runner
  bool force = false;  ///< start even if another convoy is live on the domain or out_dir
                       ///< holds an earlier run (which is then overwritten)
  std::string out_dir = "out/convoy";
  std::string summary_path;        ///< JSON summary; empty: <out_dir>/summary.json
  double grace_s = 3.0;            ///< SIGTERM -> SIGKILL [s]
  // Expectations (`expect:` and --expect): what `twr-convoy test` checks.
  std::vector<Expectation> expectations;
};

/// Reads `path` into `base` (keys present in the file replace base's values). Throws
/// std::invalid_argument with "file:line:column: message"; unknown keys and bad values
/// name the key and the allowed values.
LaunchConfig read_launch_file(const std::string& path, LaunchConfig base = {});

/// The followers to start: follower_specs, or 1..followers with the defaults.
std::vector<FollowerSpec> followers_of(const LaunchConfig& c);

/// Under security, the bundle child `name` ("world", "leader", "follower-3", "monitor")
/// is given: <security>/bundles/<name>, and nothing else of the directory.
std::string security_bundle_of(const LaunchConfig& c, const std::string& name);

/// Checks cross-field rules (targets exist, ids unique and > 0, paper scenario with one
/// chain, ...). Throws std::invalid_argument naming the field and value.
void validate(const LaunchConfig& c);

/// The highest domain whose default UDP ports (7400 + 250 * domain + offsets, Fast DDS's
/// port mapping) stay below Linux's ephemeral port range (32768-60999 by default).
inline constexpr int kHighestQuietDomain = 101;

/// A warning for a domain above kHighestQuietDomain (its ports lie in the ephemeral range,
/// where any program's outgoing connection may hold one and stop a participant from
/// starting); empty for the others.
std::string domain_warning(int domain);

/// The files a run writes in its output directory (besides logs/); a forced run removes
/// an earlier run's.
inline constexpr const char* kRunFiles[] = {"world.csv", "monitor.json", "summary.json",
                                            "samples.csv", "recording.mcap"};

/// The files in `dir` that show an earlier run (any of kRunFiles, logs/), joined with
/// ", "; empty when there are none (or `dir` does not exist).
std::string earlier_run_in(const std::string& dir);

}  // namespace twr::launch
