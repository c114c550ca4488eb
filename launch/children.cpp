#include "launch/children.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "launch/grants.hpp"
#include "launch/port_room.hpp"
#include "launch/programs.hpp"
#include "launch/runner.hpp"
#include "monitor/monitor_flags.hpp"
#include "robot/robot_flags.hpp"
#include "sim_world/sim_flags.hpp"

namespace twr::launch {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The world's robots for a line start, with the followers' targets as configured.
std::string write_world_file(const LaunchConfig& c, const fs::path& dir) {
  const fs::path path = dir / "world.yaml";
  std::ofstream out(path);
  out << "# written by twr-convoy for this run\nrobots:\n  - {id: 0, pose: [0, 0, 0]}\n";
  int i = 0;
  for (const auto& f : followers_of(c)) {
    ++i;
    out << "  - {id: " << f.id << ", target: " << f.target.value_or(f.id - 1) << ", pose: ["
        << num(-c.line_spacing_m * i) << ", 0, 0]}\n";
  }
  out.close();  // the check sees the flush too
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path.string();
}

// A child's DDS flags: the convoy's, and under security only the child's own bundle.
twr::cli::DdsFlags dds_of(const LaunchConfig& c, const twr::cli::DdsFlags& dds,
                          const std::string& child) {
  twr::cli::DdsFlags out = dds;
  if (!c.security.empty()) out.secure = security_bundle_of(c, child);
  return out;
}

// A child's argv: its program, the typed options' flags (each child's own builder), then
// the file's extra args.
std::vector<std::string> argv_of(const std::string& bin, std::vector<std::string> args,
                                 const std::vector<std::string>& extra) {
  args.insert(args.begin(), bin);
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

}  // namespace

std::vector<ChildSpec> convoy_children(const LaunchConfig& config, const fs::path& dir,
                                       const DiscoveryPlan& plan) {
  // A large convoy's data over UDP (discovery.hpp).
  LaunchConfig c = config;
  if (!plan.transport.empty()) c.transport = plan.transport;
  const std::string& discovery_at = plan.server;
  // Next to this executable, else (from the build tree) the build's, else in PATH.
  const std::string sim_bin = find_program("twr-sim", TWR_SIM_BIN);
  const std::string leader_bin = find_program("twr-leader", TWR_LEADER_BIN);
  const std::string follower_bin = find_program("twr-follower", TWR_FOLLOWER_BIN);
  const std::string monitor_bin = find_program("twr-monitor", TWR_MONITOR_BIN);
  const auto followers = followers_of(c);
  twr::cli::DdsFlags dds;
  dds.domain = c.domain;
  dds.transport = c.transport;
  // UDP discovery probes this many participant ids per host: every process, + a margin.
  dds.max_peers = static_cast<unsigned>(peer_range(followers.size()));
  dds.discovery_server = discovery_at;
  std::vector<ChildSpec> out;

  twr::sim::SimOptions world;
  world.lockstep = c.lockstep;
  world.rate = c.rate_hz;
  world.dt = c.dt;
  world.scenario = c.scenario;
  world.followers = static_cast<int>(followers.size());
  if (c.scenario != "paper") world.robots_file = write_world_file(c, dir);
  world.duration = c.duration_s;
  world.monitors = 1;
  world.state_batch = plan.state_batch;
  world.record = (dir / "world.csv").string();
  world.dds = dds_of(c, dds, "world");
  const ConvoyWaits waits = convoy_waits(followers.size());
  world.start_timeout = waits.start_s;
  world.silence_timeout = waits.silence_s;
  out.push_back(
      {"world", argv_of(sim_bin, twr::sim::sim_args(world), c.world_args), c.world_restart, false});
  out.back().nice = plan.nice;  // ahead of the followers in a large convoy

  const twr::robot::WaitOptions robot_waits{waits.start_s, waits.silence_s};
  twr::robot::LeaderOptions leader{
      c.profile,   c.speed,         c.radius, c.waypoints_file, dds_of(c, dds, "leader"),
      robot_waits, plan.state_batch};
  out.push_back({"leader", argv_of(leader_bin, twr::robot::leader_args(leader), c.leader_args),
                 c.leader_restart, false});

  for (const auto& f : followers) {
    const std::string name = "follower-" + std::to_string(f.id);
    twr::robot::FollowerOptions o;
    o.id = static_cast<unsigned>(f.id);
    o.target = static_cast<unsigned>(f.target.value_or(f.id - 1));
    o.controller = f.controller.value_or(c.controller);
    o.gap_s = f.gap_s.value_or(c.gap_s);
    o.d0 = f.d0.value_or(c.d0);
    o.rate = f.rate_hz.value_or(0.0);
    const ImpairmentSpec& imp = f.impairment.value_or(c.impairment);
    o.impairment = {imp.delay_s, imp.jitter_s, imp.loss_pct, static_cast<std::uint64_t>(imp.seed),
                    imp.compensate};
    o.dds = dds_of(c, dds, name);
    o.wait = robot_waits;
    o.state_batch = plan.state_batch;
    out.push_back({name, argv_of(follower_bin, twr::robot::follower_args(o), f.extra_args),
                   f.restart, false});
  }

  twr::monitor::MonitorOptions monitor;
  monitor.json_path = (dir / "monitor.json").string();
  monitor.mcap_path = (dir / "recording.mcap").string();
  if (!c.dashboard) {
    monitor.headless = monitor.until_finished = true;
    monitor.csv_path = (dir / "samples.csv").string();
  }
  monitor.dds = dds_of(c, dds, "monitor");
  monitor.state_batch = plan.state_batch;
  out.push_back({"monitor", argv_of(monitor_bin, twr::monitor::monitor_args(monitor), {}),
                 Restart::kNever, c.dashboard});
  // Children started elsewhere: the runner's command in front (docs/hosts.md).
  const char* path = std::getenv("PATH");
  for (ChildSpec& child : out) {
    if (const auto r = runner_of(c, child.name)) {
      const std::string program = fs::path(child.argv.front()).filename().string();
      run_through(child, *r, program, path != nullptr ? path : "");
    }
  }
  return out;
}

}  // namespace twr::launch
