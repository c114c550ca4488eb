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
#include "launch/children.hpp"
#include "launch/discovery.hpp"
#include "comm/version.hpp"
#include "launch/expect.hpp"
#include "launch/gate.hpp"
#include "launch/grants.hpp"
#include "launch/launch_config.hpp"
#include "launch/port_room.hpp"
#include "launch/programs.hpp"
#include "launch/runner.hpp"
#include "launch/files.hpp"
#include "launch/shm_cleanup.hpp"
#include "launch/summary.hpp"
#include "launch/schema.hpp"
#include "launch/supervisor.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/sim_flags.hpp"

namespace {

using twr::launch::LaunchConfig;
namespace fs = std::filesystem;

// The world's recording (either mode) is longer than this only once it holds a step.
constexpr std::size_t kLongestRecordingHeader = std::char_traits<char>::length(twr::sim::kRealtimeCsvHeader) + 1;

// Refuses a domain on which participants are already talking (another convoy).
// Under security the probe holds the monitor's identity (it writes nothing and reads
// nothing), so it sees the participants of the same PKI only.
void check_domain_free(const LaunchConfig& c) {
  twr::comm::Transport transport = twr::comm::parse_transport(c.transport);
  transport.max_initial_peers =
      static_cast<unsigned>(twr::launch::peer_range(twr::launch::followers_of(c).size()));
  transport.discovery_server = c.discovery_server;
  if (!c.security.empty()) transport.security = {c.security, "monitor"};
  twr::comm::Participant probe(c.domain, "twr-convoy-probe", transport);
  // A Discovery Server is infrastructure, not a convoy: through one, the others follow it.
  auto members = [&probe] {
    std::vector<twr::comm::PeerInfo> out;
    for (auto& p : probe.peers()) {
      if (!p.discovery_server) out.push_back(std::move(p));
    }
    return out;
  };
  probe.wait_for_peers(1, std::chrono::milliseconds(1500));
  if (members().empty() && probe.peer_count() > 0) {
    probe.wait_for_peers(probe.peer_count() + 1, std::chrono::milliseconds(1500));
  }
  const auto peers = members();
  if (peers.empty()) return;
  std::string names;
  for (const auto& p : peers) names += (names.empty() ? "" : ", ") + p.name;
  throw std::runtime_error("domain " + std::to_string(c.domain) + " is in use by " +
                           std::to_string(peers.size()) + " participant(s): " + names +
                           "; pick another --domain, or --force");
}

// Under security, refuses a convoy whose followers the PKI does not allow to read the
// states they track (their readers would be refused at start), naming each gap.
void check_grants(const LaunchConfig& c) {
  const auto missing = twr::launch::missing_grants(c);
  if (missing.empty()) return;
  std::string list;
  for (const std::string& m : missing) list += (list.empty() ? "" : "; ") + m;
  throw std::invalid_argument(
      "security: the PKI in " + c.security + " does not grant what this convoy needs: " + list +
      " (make it with scripts/make-pki --launch FILE, or --targets ID:T and --retarget)");
}

// How a run is judged: `run` (expectations only listed), `test` / `run --check`.
struct Judging {
  bool check = false;
  std::string junit;  ///< JUnit XML path; empty: none
};

int run(const LaunchConfig& c, const Judging& judging) {
  twr::launch::validate(c);
  if (judging.check && c.expectations.empty()) {
    throw std::invalid_argument(
        c.source + ": nothing to check: give an expect: section or --expect KEY<OP>VALUE");
  }
  twr::launch::check_port_room(c);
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
  // Children through runners: the launcher's own server is on its loopback, out of their
  // reach; its domain probe sees its own network only (docs/hosts.md).
  twr::launch::check_runner_discovery(c, twr::launch::plan_discovery(c, 0));
  if (const std::string warning = twr::launch::runner_transport_warning(c); !warning.empty()) {
    std::fprintf(stderr, "twr-convoy: warning: %s\n", warning.c_str());
  }
  const auto remote = twr::launch::children_through_runners(c);
  if (!c.force && remote.size() == twr::launch::child_names(c).size()) {
    std::printf("twr-convoy: every child starts through a runner: no domain check (the launcher's "
                "network is none of theirs)\n");
  } else if (!c.force) {
    check_domain_free(c);
    if (!remote.empty()) {
      std::printf("twr-convoy: the domain check covered the launcher's own network only, not that of "
                  "the %zu child(ren) started through a runner\n",
                  remote.size());
    }
  }
  const fs::path dir = c.out_dir;
  fs::create_directories(dir);
  for (const char* stale : twr::launch::kRunFiles) {
    fs::remove(dir / stale);  // an earlier run's, with --force
  }
  twr::cli::install_shutdown_handlers();
  const twr::launch::DiscoveryPlan discovery =
      twr::launch::plan_discovery(c, c.discovery_server.empty() ? twr::launch::free_udp_port() : 0);
  const auto specs = twr::launch::convoy_children(c, dir, discovery);
  if (!discovery.transport.empty()) std::printf("twr-convoy: transport %s\n", discovery.transport_why.c_str());
  if (discovery.nice != 0) {
    std::printf("twr-convoy: the world and the Discovery Server run at niceness %d, ahead of the "
                "followers\n",
                discovery.nice);
  }
  const auto shm_before = twr::launch::fastdds_shm_entries();
  std::printf("twr-convoy: %zu processes on domain %d (%s, %s); logs in %s\n", specs.size(),
              c.domain, c.lockstep ? "lockstep" : "real time", c.source.c_str(),
              (dir / "logs").c_str());
  std::fflush(stdout);
  std::printf("twr-convoy: discovery by %s\n", discovery.why.c_str());
  std::printf("twr-convoy: %s\n", discovery.state_batch_why.c_str());
  std::fflush(stdout);
  twr::launch::Supervisor sup((dir / "logs").string(), !c.dashboard);
  const auto launched = std::chrono::steady_clock::now();
  if (discovery.start_server) {
    const int port = std::stoi(discovery.server.substr(discovery.server.find(':') + 1));
    sup.start(twr::launch::discovery_server_child(port, discovery.nice));
    twr::launch::wait_for_server(sup, port, 10'000, (dir / "logs/discovery-server.log").string());
  }
  for (const auto& s : specs) {
    sup.start(s);
    if (const auto r = twr::launch::runner_of(c, s.name)) {
      std::string through;
      for (const std::string& w : r->command) through += (through.empty() ? "" : " ") + w;
      std::printf("twr-convoy: %s started through %s (pid %d)\n", s.name.c_str(), through.c_str(),
                  static_cast<int>(sup.pid_of(s.name)));
    }
  }
  std::fflush(stdout);

  const auto grace = std::chrono::milliseconds(static_cast<long>(c.grace_s * 1000));
  const auto started = std::chrono::steady_clock::now();
  // During-run gates follow the world's recording as it is written.
  std::optional<twr::launch::RecordingWatch> watch;
  if (judging.check) watch.emplace((dir / "world.csv").string(), c.expectations);
  std::optional<twr::launch::GateViolation> gate;
  std::string failure;
  std::vector<std::string> failed_children;
  bool world_failed = false;
  // The world's recording holds its header until the first step: its first row is the
  // first step (the recording is flushed every 100 ms, so this is good to 0.2 s).
  double first_step_s = -1.0;
  const fs::path recording = dir / "world.csv";
  bool world_done = false;
  auto world_end = std::chrono::steady_clock::now();
  // How a child ended, with its last line (a failed child's error) and its log.
  const auto ended_how = [&](const std::string& name) {
    const std::string& said = sup.last_line_of(name);
    return name + " " + sup.exit_of(name).describe() + (said.empty() ? "" : " (last said: " + said + ")") +
           " (see " + (dir / "logs" / (name + ".log")).string() + ")";
  };
  for (;;) {
    if (first_step_s < 0.0) {
      std::error_code ec;
      if (fs::file_size(recording, ec) > kLongestRecordingHeader && !ec) {
        first_step_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - launched).count();
      }
    }
    for (const std::string& name : sup.poll(100)) {
      const auto& e = sup.exit_of(name);
      if (name == "world") {
        world_done = true;
        world_end = std::chrono::steady_clock::now();
        if (e.failed()) {
          failure = ended_how(name);
          world_failed = true;
        }
      } else if (name == "monitor" && c.dashboard) {
        if (e.failed() && e.status != 128 + SIGINT && !twr::cli::shutdown_requested()) {
          failure = ended_how(name);
        } else if (!world_done && !twr::cli::shutdown_requested()) {
          break;  // the user quit the dashboard
        }
      } else if (e.failed() && !twr::cli::shutdown_requested()) {
        failure = ended_how(name);
        failed_children.push_back(failure);
      }
    }
    if (!failure.empty() || twr::cli::shutdown_requested()) break;
    if (watch) {
      try {
        gate = watch->poll();
      } catch (const std::exception& e) {
        failure = std::string("cannot follow the recording: ") + e.what();
        break;
      }
      if (gate) {
        std::printf("twr-convoy: %s; stopping the run\n", gate->describe(c.expectations).c_str());
        std::fflush(stdout);
        break;
      }
    }
    bool others = false;
    for (const std::string& n : sup.names()) others |= sup.running(n);
    if (!others) break;
    if (c.dashboard && !sup.running("monitor")) break;
    // After the world ends, the robots leave on their own; the headless monitor too.
    if (world_done && !c.dashboard &&
        std::chrono::steady_clock::now() - world_end > grace + std::chrono::seconds(2))
      break;
  }
  const bool killed = sup.stop_all(grace) || sup.any_signalled();
  // A child that crashed on its way out (its recording or report may be incomplete).
  for (const std::string& name : sup.crashed_while_stopping()) {
    const std::string what = name + " crashed while stopping: it " + sup.exit_of(name).describe() +
                             " (see " + (dir / "logs" / (name + ".log")).string() + ")";
    failure += (failure.empty() ? "" : "; ") + what;
    failed_children.push_back(what);
    if (name == "world") world_failed = true;
  }
  if (killed) {
    // A process killed (or crashed) leaves its shared-memory files: remove the ones this
    // run made that nothing has open any more.
    // A data-sharing file (no lock) only if a child of this run made it: one of another
    // convoy, whose process the scan may not see (another PID namespace), stays.
    const std::vector<pid_t> dead = sup.ended_pids();
    twr::launch::ShmScan scan;
    scan.owner_dead = [&](std::uint16_t pid) {
      return std::any_of(dead.begin(), dead.end(),
                         [&](pid_t d) { return static_cast<std::uint16_t>(d & 0xffff) == pid; });
    };
    const int removed = twr::launch::remove_orphaned_segments(shm_before, scan);
    if (removed > 0)
      std::printf("twr-convoy: removed %d shared-memory files left by killed children\n", removed);
  }
  std::fflush(stdout);
  // Logs the launcher could not write: the run lost their lines (each said at once).
  for (const std::string& f : sup.log_failures()) failure += (failure.empty() ? "" : "; ") + f;
  std::vector<std::string> lost = sup.log_failures();
  if (world_failed) lost.push_back(ended_how("world"));
  for (const std::string& f : failed_children) lost.push_back(f);
  // A child that failed as it stopped (a monitor that could not write its files exits 1
  // when told to stop): the run lost what it was to write. When the launcher itself was
  // stopped by a signal, only that failure (1) counts: a remote child's ssh ends with 255
  // when the stop reaches the far side first.
  for (const std::string& name : sup.names()) {
    const auto& e = sup.exit_of(name);
    if (name == "world" || e.running || e.signal != 0 || e.status == 0 ||
        e.status == 128 + SIGTERM || e.status == 128 + SIGINT ||
        (twr::cli::shutdown_requested() && e.status != 1))
      continue;
    const std::string what = ended_how(name);
    if (failure.find(what) != std::string::npos) continue;  // named already
    lost.push_back(what);
    failure += (failure.empty() ? "" : "; ") + what;
  }
  std::optional<twr::launch::Summary> summary;
  // The world's CSV, else the monitor's recording.mcap (plot::read_recording reads both).
  fs::path summary_from = dir / "world.csv";
  if (!(fs::exists(summary_from) && fs::file_size(summary_from) > 100)) summary_from = dir / "recording.mcap";
  if (fs::exists(summary_from) && fs::file_size(summary_from) > 100) {
    try {
      const auto followers = twr::launch::followers_of(c);
      twr::launch::SummaryInputs in{summary_from.string(), (dir / "monitor.json").string()};
      in.spacing_of = [&](int id) {
        for (const auto& f : followers) {
          if (f.id == id) return twr::core::Spacing{f.gap_s.value_or(c.gap_s), f.d0.value_or(c.d0)};
        }
        return twr::core::Spacing{c.gap_s, c.d0};
      };
      in.discovery = discovery.why;
      in.states = discovery.state_batch_why;
      in.launch_to_first_step_s = first_step_s;
      in.lost = lost;
      summary = twr::launch::summarize(in);
      std::printf("\n%s", summary->table.c_str());
      const std::string path =
          c.summary_path.empty() ? (dir / "summary.json").string() : c.summary_path;
      if (const std::string error = twr::launch::write_whole_file(path, summary->json + "\n");
          error.empty()) {
        std::printf("twr-convoy: summary in %s\n", path.c_str());
      } else {
        std::fflush(stdout);
        std::fprintf(stderr, "twr-convoy: error: summary not written: %s\n", error.c_str());
        failure += (failure.empty() ? "summary not written: " : "; summary not written: ") + error;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "twr-convoy: no summary: %s\n", e.what());
    }
  } else {
    std::fprintf(stderr, "twr-convoy: no summary: neither %s nor %s holds a row\n",
                 (dir / "world.csv").c_str(), (dir / "recording.mcap").c_str());
  }
  if (!judging.check) {
    if (!c.expectations.empty()) {
      std::printf("twr-convoy: %zu expectation(s) not checked (twr-convoy test, or run --check)\n",
                  c.expectations.size());
    }
    if (!failure.empty()) {
      std::fprintf(stderr, "twr-convoy: error: %s\n", failure.c_str());
      return 1;
    }
    if (twr::cli::shutdown_requested()) return 128 + twr::cli::shutdown_signal();
    return 0;
  }
  // test / --check: 1 when the run itself failed (nothing to judge, the world failed, a
  // child failed that no no_child_failed expectation covers), 3 when an expectation failed.
  if (!failure.empty()) std::fprintf(stderr, "twr-convoy: error: %s\n", failure.c_str());
  if (twr::cli::shutdown_requested()) return 128 + twr::cli::shutdown_signal();
  if (!summary) {
    std::fprintf(
        stderr,
        "twr-convoy: error: the run itself failed: no recording to judge the expectations on\n");
    return 1;
  }
  const auto results =
      twr::launch::evaluate(c.expectations, summary->measures, {failed_children, gate});
  std::printf("\n%s", twr::launch::results_table(results).c_str());
  if (!judging.junit.empty()) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::string error = twr::launch::write_whole_file(
        judging.junit, twr::launch::junit_xml(results, fs::path(c.source).filename().string(), wall));
    if (!error.empty()) throw std::runtime_error("JUnit XML not written: " + error);
    std::printf("twr-convoy: JUnit XML in %s\n", judging.junit.c_str());
  }
  bool any_failed = false, child_covered = false;
  for (const auto& r : results) any_failed |= !r.passed;
  for (const auto& e : c.expectations) child_covered |= e.key->key == "no_child_failed";
  if (world_failed) {
    std::fprintf(stderr, "twr-convoy: error: the run itself failed: the world did not complete\n");
    return 1;
  }
  if (any_failed) return twr::launch::kExitExpectationFailed;
  if (!failed_children.empty() && !child_covered) return 1;
  if (!failure.empty() && failed_children.empty())
    return 1;  // e.g. the recording could not be followed
  return 0;
}

}  // namespace

// The options of `run` and `test` (the same, into one RunFlags: one subcommand is parsed).
struct RunFlags {
  std::string file;
  LaunchConfig flags;
  bool no_dashboard = false;
  std::vector<std::string> expect;
  std::string junit;
  bool check = false;
};

// A flag's check from its launch key's row: the range, the values or the form.
CLI::Validator schema_check(const twr::launch::SchemaKey& k) {
  using twr::launch::KeyType;
  return CLI::Validator(
      [&k](std::string& text) -> std::string {
        bool ok = true;
        if (k.type == KeyType::kInt || k.type == KeyType::kNumber) {
          double v = 0;
          ok = CLI::detail::lexical_cast(text, v) && twr::launch::in_range(k, v);
        } else if (k.type == KeyType::kChoice) {
          ok = std::find(k.values.begin(), k.values.end(), text) != k.values.end();
        } else if (k.valid) {
          ok = k.valid(text);
        }
        if (ok) return "";
        return "must be " + twr::launch::expected_text(k) + ", as " + std::string(k.path) +
               " in a launch file (got '" + text + "')";
      },
      "", "");
}

void add_run_options(CLI::App* cmd, RunFlags& f) {
  cmd->add_option("file", f.file, "launch file (YAML; see launch/*.yaml)")
      ->check(CLI::ExistingFile);
  // A launch key's flag (its row in launch/schema.cpp): the key's help and check.
  for (const twr::launch::SchemaKey& k : twr::launch::schema_keys()) {
    if (k.flag.empty() || k.custom) continue;
    const std::string flag(k.flag), help = std::string(k.help) + " (" + std::string(k.path) + ")";
    CLI::Option* o = nullptr;
    if (k.int_field) o = cmd->add_option(flag, k.int_field(f.flags), help);
    if (k.number_field) o = cmd->add_option(flag, k.number_field(f.flags), help);
    const bool tri_state = k.type == twr::launch::KeyType::kChoice && k.values.size() == 3 &&
                           k.values[1] == "true" && k.values[2] == "false";
    if (tri_state) {  // auto, true, false: --x is true, --no-x false, --x=auto
      o = cmd->add_flag(flag + "{true},--no-" + flag.substr(2) + "{false}", k.text_field(f.flags),
                        help);
    } else if (k.text_field) {
      o = cmd->add_option(flag, k.text_field(f.flags), help);
    }
    if (k.bool_field) o = cmd->add_flag(flag, k.bool_field(f.flags), help);
    if (o != nullptr && !k.bool_field && !k.nonzero) o->check(schema_check(k));
  }
  cmd->get_option("--domain")->envname("TWR_DOMAIN");
  // Keys whose flags do more than set them.
  cmd->add_option("--followers", f.flags.followers,
                  std::string(twr::launch::schema_key("followers.count").help) +
                      "; replaces the file's list (followers.count)")
      ->check(schema_check(twr::launch::schema_key("followers.count")));
  cmd->add_flag("--lockstep", f.flags.lockstep,
                "lockstep world (deterministic, as fast as it goes) (world.mode)");
  cmd->add_flag("--no-dashboard", f.no_dashboard, "no dashboard even if the file asks for one");
  cmd->add_option(
         "--secure", f.flags.security,
         "DDS Security: the directory scripts/make-pki wrote; each process gets only its own "
         "bundle from it (security)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--expect", f.expect,
                  "an expectation, repeatable: KEY<=VALUE, KEY>=VALUE, KEY[1,3]<=VALUE, "
                  "closest_approach_m>=0.3@during, no_child_failed=true (docs/testing-convoys.md)");
  cmd->add_option("--junit", f.junit,
                  "with test or --check: write the results as JUnit XML to this file");
}

// The flags given override the file's keys.
void apply_flags(CLI::App* cmd, const RunFlags& rf, LaunchConfig& c) {
  auto given = [&](std::string_view flag) { return cmd->count(std::string(flag)) > 0; };
  LaunchConfig flags = rf.flags;  // the accessors take a LaunchConfig to write to
  bool impairment = false;
  for (const twr::launch::SchemaKey& k : twr::launch::schema_keys()) {
    if (k.flag.empty() || k.custom || !given(k.flag)) continue;
    if (k.int_field) k.int_field(c) = k.int_field(flags);
    if (k.number_field) k.number_field(c) = k.number_field(flags);
    if (k.text_field) k.text_field(c) = k.text_field(flags);
    if (k.bool_field) k.bool_field(c) = true;
    impairment |= k.path.starts_with("followers.impairment.");
  }
  if (impairment) {
    for (twr::launch::FollowerSpec& f : c.follower_specs) f.impairment.reset();  // the flags apply to all
  }
  if (given("--followers")) {
    c.followers = flags.followers;
    c.follower_specs.clear();
  }
  if (given("--lockstep")) c.lockstep = true;
  if (rf.no_dashboard) c.dashboard = false;
  if (given("--secure")) c.security = fs::absolute(flags.security).string();
}

int main(int argc, char** argv) {
  CLI::App app{"twr-convoy: launch a multi-process convoy from one YAML file or flags"};
  twr::cli::add_version_flag(app, "twr-convoy", twr::comm::fastdds_version());
  app.require_subcommand(1);
  RunFlags rf;
  CLI::App* run_cmd = app.add_subcommand("run", "start the convoy, supervise it, print a summary");
  add_run_options(run_cmd, rf);
  run_cmd->add_flag("--check", rf.check,
                    "check the expectations as `test` does (exit 3 when one fails)");
  CLI::App* test_cmd = app.add_subcommand("test",
                                          "run the convoy and check its expectations: exit 0 when "
                                          "all hold, 3 when one fails, 1 when the run "
                                          "itself failed, 2 for a bad configuration");
  add_run_options(test_cmd, rf);
  bool list_keys = false;
  test_cmd->add_flag("--keys", list_keys,
                     "print the expectation keys as a Markdown table and exit");
  CLI::App* targets_cmd = app.add_subcommand(
      "targets",
      "print each follower's target and re-targeting (what scripts/make-pki --launch reads)");
  std::string targets_file;
  CLI::App* schema_cmd = app.add_subcommand(
      "schema", "print the launch file's keys as a Markdown table (docs/launch.md carries it)");
  targets_cmd->add_option("file", targets_file, "launch file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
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
  if (schema_cmd->parsed()) {
    std::printf("%s", twr::launch::schema_markdown().c_str());
    return 0;
  }
  if (list_keys) {
    std::printf("%s", twr::launch::keys_markdown().c_str());
    return 0;
  }
  CLI::App* cmd = test_cmd->parsed() ? test_cmd : run_cmd;
  try {
    LaunchConfig c = rf.file.empty() ? LaunchConfig{} : twr::launch::read_launch_file(rf.file);
    apply_flags(cmd, rf, c);
    for (const std::string& e : rf.expect)
      c.expectations.push_back(twr::launch::parse_expect_flag(e));
    if (!rf.junit.empty() && !(test_cmd->parsed() || rf.check)) {
      throw std::invalid_argument("--junit needs test or run --check");
    }
    return run(c, {test_cmd->parsed() || rf.check, rf.junit});
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-convoy", e);
  }
}
