// twr-convoy: launches a whole convoy (world, leader, followers, monitor) from one YAML
// file or flags, supervises it, stops it cleanly and prints a summary.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli/exit_codes.hpp"
#include "cli/shutdown.hpp"
#include "cli/version.hpp"
#include "comm/participant.hpp"
#include "comm/transport.hpp"
#include "launch/grants.hpp"
#include "comm/version.hpp"
#include "launch/launch_config.hpp"
#include "launch/programs.hpp"
#include "launch/shm_cleanup.hpp"
#include "launch/summary.hpp"
#include "launch/supervisor.hpp"

namespace {

using twr::launch::LaunchConfig;
namespace fs = std::filesystem;

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Refuses a domain on which participants are already talking (another convoy).
// Under security the probe holds the monitor's identity (it writes nothing and reads
// nothing), so it sees the participants of the same PKI only.
void check_domain_free(const LaunchConfig& c) {
  twr::comm::Transport transport = twr::comm::parse_transport(c.transport);
  transport.max_initial_peers = static_cast<unsigned>(
      std::min<std::size_t>(120, std::max<std::size_t>(32, twr::launch::followers_of(c).size() + 6)));
  transport.discovery_server = c.discovery_server;
  if (!c.security.empty()) transport.security = {c.security, "monitor"};
  twr::comm::Participant probe(c.domain, "twr-convoy-probe", transport);
  probe.wait_for_peers(1, std::chrono::milliseconds(1500));
  const auto peers = probe.peers();
  if (peers.empty()) return;
  std::string names;
  for (const auto& p : peers) names += (names.empty() ? "" : ", ") + p.name;
  throw std::runtime_error("domain " + std::to_string(c.domain) + " is in use by " +
                           std::to_string(peers.size()) + " participant(s): " + names +
                           "; pick another --domain, or --force");
}

// The world's robots for a line start, with the followers' targets as configured.
std::string write_world_file(const LaunchConfig& c, const fs::path& dir) {
  const fs::path path = dir / "world.yaml";
  std::ofstream out(path);
  out << "# written by twr-convoy for this run\nrobots:\n  - {id: 0, pose: [0, 0, 0]}\n";
  int i = 0;
  for (const auto& f : twr::launch::followers_of(c)) {
    ++i;
    out << "  - {id: " << f.id << ", target: " << f.target.value_or(f.id - 1) << ", pose: ["
        << num(-c.line_spacing_m * i) << ", 0, 0]}\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path.string();
}

// A child's DDS flags: the convoy's, and under security only the child's own bundle.
std::vector<std::string> dds_of(const LaunchConfig& c, const std::vector<std::string>& dds,
                                const std::string& child) {
  std::vector<std::string> out = dds;
  if (!c.security.empty()) out.insert(out.end(), {"--secure", twr::launch::security_bundle_of(c, child)});
  return out;
}

std::vector<twr::launch::ChildSpec> children(const LaunchConfig& c, const fs::path& dir) {
  using twr::launch::ChildSpec;
  // Next to this executable, else (from the build tree) the build's, else in PATH.
  const std::string sim_bin = twr::launch::find_program("twr-sim", TWR_SIM_BIN);
  const std::string leader_bin = twr::launch::find_program("twr-leader", TWR_LEADER_BIN);
  const std::string follower_bin = twr::launch::find_program("twr-follower", TWR_FOLLOWER_BIN);
  const std::string monitor_bin = twr::launch::find_program("twr-monitor", TWR_MONITOR_BIN);
  const auto followers = twr::launch::followers_of(c);
  // UDP discovery probes this many participant ids per host: every process, + a margin.
  const std::size_t peers = std::min<std::size_t>(120, std::max<std::size_t>(32, followers.size() + 6));
  std::vector<std::string> dds{"--domain",    std::to_string(c.domain), "--transport", c.transport,
                               "--max-peers", std::to_string(peers)};
  if (!c.discovery_server.empty())
    dds.insert(dds.end(), {"--discovery-server", c.discovery_server});
  std::vector<ChildSpec> out;

  ChildSpec world{"world", {sim_bin}, c.world_restart, false};
  if (c.lockstep) {
    world.argv.insert(world.argv.end(), {"--lockstep", "--dt", num(c.dt)});
  } else {
    world.argv.insert(world.argv.end(), {"--rate", num(c.rate_hz)});
  }
  if (c.scenario == "paper") {
    world.argv.insert(world.argv.end(), {"--scenario", "paper", "--followers", std::to_string(followers.size())});
  } else {
    world.argv.insert(world.argv.end(), {"--robots", write_world_file(c, dir)});
  }
  world.argv.insert(world.argv.end(), {"--duration", num(c.duration_s), "--monitors", "1", "--record",
                                       (dir / "world.csv").string()});
  const auto world_dds = dds_of(c, dds, "world");
  world.argv.insert(world.argv.end(), world_dds.begin(), world_dds.end());
  world.argv.insert(world.argv.end(), c.world_args.begin(), c.world_args.end());
  out.push_back(world);

  ChildSpec leader{
      "leader",
      {leader_bin, "--profile", c.profile, "--speed", num(c.speed), "--radius", num(c.radius)},
      c.leader_restart,
      false};
  if (!c.waypoints_file.empty()) leader.argv.insert(leader.argv.end(), {"--waypoints", c.waypoints_file});
  const auto leader_dds = dds_of(c, dds, "leader");
  leader.argv.insert(leader.argv.end(), leader_dds.begin(), leader_dds.end());
  leader.argv.insert(leader.argv.end(), c.leader_args.begin(), c.leader_args.end());
  out.push_back(leader);

  for (const auto& f : followers) {
    ChildSpec child{"follower-" + std::to_string(f.id),
                    {follower_bin, "--id", std::to_string(f.id), "--target",
                     std::to_string(f.target.value_or(f.id - 1)), "--controller",
                     f.controller.value_or(c.controller), "--gap-s", num(f.gap_s.value_or(c.gap_s)),
                     "--d0", num(f.d0.value_or(c.d0))},
                    f.restart,
                    false};
    if (f.rate_hz) child.argv.insert(child.argv.end(), {"--rate", num(*f.rate_hz)});
    const twr::launch::ImpairmentSpec& imp = f.impairment.value_or(c.impairment);
    if (imp.delay_s > 0 || imp.jitter_s > 0 || imp.loss_pct > 0 || imp.compensate) {
      child.argv.insert(child.argv.end(), {"--delay", num(imp.delay_s), "--jitter", num(imp.jitter_s), "--loss",
                                           num(imp.loss_pct), "--impair-seed", std::to_string(imp.seed)});
      if (imp.compensate) child.argv.push_back("--compensate");
    }
    const auto follower_dds = dds_of(c, dds, child.name);
    child.argv.insert(child.argv.end(), follower_dds.begin(), follower_dds.end());
    child.argv.insert(child.argv.end(), f.extra_args.begin(), f.extra_args.end());
    out.push_back(child);
  }

  ChildSpec monitor{"monitor",
                    {monitor_bin, "--json", (dir / "monitor.json").string(), "--mcap",
                     (dir / "recording.mcap").string()},
                    twr::launch::Restart::kNever,
                    c.dashboard};
  if (!c.dashboard) {
    monitor.argv.insert(monitor.argv.end(), {"--headless", "--until-finished", "--csv", (dir / "samples.csv").string()});
  }
  const auto monitor_dds = dds_of(c, dds, "monitor");
  monitor.argv.insert(monitor.argv.end(), monitor_dds.begin(), monitor_dds.end());
  out.push_back(monitor);
  return out;
}

// Under security, refuses a convoy whose followers the PKI does not allow to read the
// states they track (their readers would be refused at start), naming each gap.
void check_grants(const LaunchConfig& c) {
  const auto missing = twr::launch::missing_grants(c);
  if (missing.empty()) return;
  std::string list;
  for (const std::string& m : missing) list += (list.empty() ? "" : "; ") + m;
  throw std::invalid_argument("security: the PKI in " + c.security + " does not grant what this convoy needs: " +
                              list + " (make it with scripts/make-pki --launch FILE, or --targets ID:T and --retarget)");
}

int run(const LaunchConfig& c) {
  twr::launch::validate(c);
  check_grants(c);
  // A run never overwrites an earlier one unless forced (a configuration error: exit 2).
  if (const std::string earlier = twr::launch::earlier_run_in(c.out_dir);
      !earlier.empty() && !c.force) {
    throw std::invalid_argument("output directory '" + c.out_dir + "' holds an earlier run (" +
                                earlier +
                                "); choose another --out-dir, or --force to overwrite it");
  }
  if (const std::string warning = twr::launch::domain_warning(c.domain); !warning.empty()) {
    std::fprintf(stderr, "twr-convoy: warning: %s\n", warning.c_str());
  }
  if (!c.force) check_domain_free(c);
  const fs::path dir = c.out_dir;
  fs::create_directories(dir);
  for (const char* stale :
       {"world.csv", "monitor.json", "summary.json", "samples.csv", "recording.mcap"}) {
    fs::remove(dir / stale);  // an earlier run's, with --force
  }
  twr::cli::install_shutdown_handlers();
  const auto specs = children(c, dir);
  const auto shm_before = twr::launch::fastdds_shm_entries();
  std::printf("twr-convoy: %zu processes on domain %d (%s, %s); logs in %s\n", specs.size(), c.domain,
              c.lockstep ? "lockstep" : "real time", c.source.c_str(), (dir / "logs").c_str());
  std::fflush(stdout);
  twr::launch::Supervisor sup((dir / "logs").string(), !c.dashboard);
  for (const auto& s : specs) sup.start(s);

  const auto grace = std::chrono::milliseconds(static_cast<long>(c.grace_s * 1000));
  std::string failure;
  bool world_done = false;
  auto world_end = std::chrono::steady_clock::now();
  for (;;) {
    for (const std::string& name : sup.poll(100)) {
      const auto& e = sup.exit_of(name);
      if (name == "world") {
        world_done = true;
        world_end = std::chrono::steady_clock::now();
        if (e.failed()) failure = "world " + e.describe() + " (see " + (dir / "logs/world.log").string() + ")";
      } else if (name == "monitor" && c.dashboard) {
        if (e.failed() && e.status != 128 + SIGINT && !twr::cli::shutdown_requested()) {
          failure = "monitor " + e.describe() + " (see " + (dir / "logs/monitor.log").string() + ")";
        } else if (!world_done && !twr::cli::shutdown_requested()) {
          break;  // the user quit the dashboard
        }
      } else if (e.failed() && !twr::cli::shutdown_requested()) {
        failure = name + " " + e.describe() + " (see " + (dir / "logs" / (name + ".log")).string() + ")";
      }
    }
    if (!failure.empty() || twr::cli::shutdown_requested()) break;
    bool others = false;
    for (const std::string& n : sup.names()) others |= sup.running(n);
    if (!others) break;
    if (c.dashboard && !sup.running("monitor")) break;
    // After the world ends, the robots leave on their own; the headless monitor too.
    if (world_done && !c.dashboard && std::chrono::steady_clock::now() - world_end > grace + std::chrono::seconds(2)) break;
  }
  const bool killed = sup.stop_all(grace) || sup.any_signalled();
  // A child that crashed on its way out (its recording or report may be incomplete).
  for (const std::string& name : sup.crashed_while_stopping()) {
    const std::string what = name + " crashed while stopping: it " + sup.exit_of(name).describe() +
                             " (see " + (dir / "logs" / (name + ".log")).string() + ")";
    failure += (failure.empty() ? "" : "; ") + what;
  }
  if (killed) {
    // A process killed (or crashed) leaves its shared-memory files: remove the ones this
    // run made that nothing has open any more.
    const int removed = twr::launch::remove_orphaned_segments(shm_before);
    if (removed > 0) std::printf("twr-convoy: removed %d shared-memory files left by killed children\n", removed);
  }
  std::fflush(stdout);
  // The world's CSV, else the monitor's recording.mcap (plot::read_recording reads both).
  fs::path recording = dir / "world.csv";
  if (!(fs::exists(recording) && fs::file_size(recording) > 100)) recording = dir / "recording.mcap";
  if (fs::exists(recording) && fs::file_size(recording) > 100) {
    try {
      const auto summary = twr::launch::summarize({recording.string(), (dir / "monitor.json").string()});
      std::printf("\n%s", summary.table.c_str());
      const std::string path = c.summary_path.empty() ? (dir / "summary.json").string() : c.summary_path;
      std::ofstream(path) << summary.json << "\n";
      std::printf("twr-convoy: summary in %s\n", path.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "twr-convoy: no summary: %s\n", e.what());
    }
  }
  if (!failure.empty()) {
    std::fprintf(stderr, "twr-convoy: error: %s\n", failure.c_str());
    return 1;
  }
  if (twr::cli::shutdown_requested()) return 128 + twr::cli::shutdown_signal();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-convoy: launch a multi-process convoy from one YAML file or flags"};
  twr::cli::add_version_flag(app, "twr-convoy", twr::comm::fastdds_version());
  app.require_subcommand(1);
  CLI::App* run_cmd = app.add_subcommand("run", "start the convoy, supervise it, print a summary");
  std::string file;
  LaunchConfig flags;
  run_cmd->add_option("file", file, "launch file (YAML; see launch/*.yaml)")->check(CLI::ExistingFile);
  run_cmd->add_option("--followers", flags.followers,
                      "followers in the chain (up to 110: a domain's UDP port map holds ~120 participants)")
      ->check(CLI::Range(1, 110));
  run_cmd->add_option("--controller", flags.controller, "1a 1b 1c 2a 2b 2c 3a 3b 3c");
  run_cmd->add_option("--gap-s", flags.gap_s, "followers' time gap [s]")->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--d0", flags.d0, "followers' standstill distance [m]")->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--profile", flags.profile, "leader: paper circle figure8 stop-and-go waypoints");
  run_cmd->add_option("--speed", flags.speed, "leader speed [m/s]")->check(CLI::PositiveNumber);
  run_cmd->add_option("--radius", flags.radius, "leader circle / figure-eight radius [m]");
  run_cmd->add_option("--duration", flags.duration_s, "sim time [s]")->check(CLI::PositiveNumber);
  run_cmd->add_flag("--lockstep", flags.lockstep, "lockstep world (deterministic, as fast as it goes)");
  run_cmd->add_option("--rate", flags.rate_hz, "real-time world rate [Hz]")->check(CLI::PositiveNumber);
  run_cmd->add_flag("--dashboard", flags.dashboard, "show the live dashboard (q ends the run)");
  bool no_dashboard = false;
  run_cmd->add_flag("--no-dashboard", no_dashboard, "no dashboard even if the file asks for one");
  run_cmd
      ->add_option("--domain", flags.domain,
                   "DDS domain id (default: $TWR_DOMAIN, else the file's domain, else 0); above "
                   "101 its ports reach Linux's ephemeral range (a warning)")
      ->envname("TWR_DOMAIN")
      ->check(CLI::Range(0, 232));
  run_cmd->add_option("--transport", flags.transport, "loopback shm udp-loopback lossy-udp:<pct> udp:<interface>");
  run_cmd->add_option("--delay", flags.impairment.delay_s, "every follower: delay added to its inputs [s]")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--jitter", flags.impairment.jitter_s, "every follower: input jitter, U[0, J) [s]")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--loss", flags.impairment.loss_pct, "every follower: % of input states dropped")
      ->check(CLI::Range(0.0, 99.999));
  run_cmd->add_flag("--compensate", flags.impairment.compensate, "every follower: predict by the sample age");
  run_cmd
      ->add_option(
          "--secure", flags.security,
          "DDS Security: the directory scripts/make-pki wrote; each process gets only its own "
          "bundle from it")
      ->check(CLI::ExistingDirectory);
  run_cmd->add_option("--discovery-server", flags.discovery_server,
                      "IPv4:PORT of a Fast DDS Discovery Server every process discovers through");
  run_cmd->add_flag("--force", flags.force,
                    "start even if the domain is in use, or OUT_DIR holds an earlier run "
                    "(overwritten)");
  run_cmd->add_option("--out-dir", flags.out_dir, "recordings, logs and summary");
  run_cmd->add_option("--summary", flags.summary_path, "summary JSON (default: OUT_DIR/summary.json)");
  run_cmd->add_option("--grace", flags.grace_s, "SIGTERM to SIGKILL [s]")->check(CLI::PositiveNumber);
  CLI::App* targets_cmd = app.add_subcommand(
      "targets", "print each follower's target and re-targeting (what scripts/make-pki --launch reads)");
  std::string targets_file;
  targets_cmd->add_option("file", targets_file, "launch file (YAML)")->required()->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::parse_exit(app, e);
  }
  if (targets_cmd->parsed()) {
    try {
      const LaunchConfig c = twr::launch::read_launch_file(targets_file);
      twr::launch::validate(c);
      for (const auto& f : twr::launch::followers_of(c)) {
        std::printf("follower %d %d %s\n", f.id, f.target.value_or(f.id - 1),
                    twr::launch::retargets(f) ? "retarget" : "hold");
      }
      return 0;
    } catch (const std::exception& e) {
      return twr::cli::error_exit("twr-convoy", e);
    }
  }
  try {
    LaunchConfig c = file.empty() ? LaunchConfig{} : twr::launch::read_launch_file(file);
    // Flags override the file.
    auto given = [&](const char* f) { return run_cmd->count(f) > 0; };
    if (given("--followers")) { c.followers = flags.followers; c.follower_specs.clear(); }
    if (given("--controller")) c.controller = flags.controller;
    if (given("--gap-s")) c.gap_s = flags.gap_s;
    if (given("--d0")) c.d0 = flags.d0;
    if (given("--delay")) c.impairment.delay_s = flags.impairment.delay_s;
    if (given("--jitter")) c.impairment.jitter_s = flags.impairment.jitter_s;
    if (given("--loss")) c.impairment.loss_pct = flags.impairment.loss_pct;
    if (given("--compensate")) c.impairment.compensate = true;
    if (given("--delay") || given("--jitter") || given("--loss") || given("--compensate")) {
      for (twr::launch::FollowerSpec& f : c.follower_specs) f.impairment.reset();  // the flags apply to all
    }
    if (given("--profile")) c.profile = flags.profile;
    if (given("--speed")) c.speed = flags.speed;
    if (given("--radius")) c.radius = flags.radius;
    if (given("--duration")) c.duration_s = flags.duration_s;
    if (given("--lockstep")) c.lockstep = true;
    if (given("--rate")) c.rate_hz = flags.rate_hz;
    if (given("--dashboard")) c.dashboard = true;
    if (no_dashboard) c.dashboard = false;
    if (given("--domain")) c.domain = flags.domain;
    if (given("--transport")) c.transport = flags.transport;
    if (given("--secure")) c.security = fs::absolute(flags.security).string();
    if (given("--discovery-server")) c.discovery_server = flags.discovery_server;
    if (given("--force")) c.force = true;
    if (given("--out-dir")) c.out_dir = flags.out_dir;
    if (given("--summary")) c.summary_path = flags.summary_path;
    if (given("--grace")) c.grace_s = flags.grace_s;
    return run(c);
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-convoy", e);
  }
}
