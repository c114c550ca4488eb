// twr-bench: benchmarks of the convoy on this machine (bench/README.md "twr-bench").
//
//   twr-bench floor    raw RobotState writer -> reader in two processes: the latency floor
//   twr-bench hop      the follower's own state hop against the floor, interleaved
//   twr-bench scale    convoys of 1 .. 250 followers: start-up, loop latency, late steps, CPU, PSS
//   twr-bench lockstep steps/s of a lockstep convoy
//   twr-bench secure   the hop convoy with and without DDS Security: the latency cost
//   twr-bench soak     a long real-time run: RSS growth per process, bursts of late steps
//   twr-bench sweep    tracking error against injected input delay and loss; string stability
//   twr-bench headway  smallest string-stable headway, measured offline against the analysis
//   twr-bench record   a real-time convoy with and without twr-monitor --mcap: what recording costs
//   twr-bench all      floor, hop, scale and lockstep
//
// Global: --json FILE, --quick, --logs DIR, --domains A-B (default 80-99).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench/twr_bench/common.hpp"
#include "bench/twr_bench/convoy.hpp"
#include "bench/twr_bench/record.hpp"
#include "bench/twr_bench/floor.hpp"
#include "bench/twr_bench/headway.hpp"
#include "bench/twr_bench/soak.hpp"
#include "bench/twr_bench/sweep.hpp"
#include "cli/shutdown.hpp"
#include "cli/version.hpp"
#include "comm/version.hpp"
#include "core/controllers.hpp"

namespace {

namespace fs = std::filesystem;
using namespace twr::bench;

// "a,b,,c" -> {"a", "b", "c"}.
std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a <= text.size();) {
    const std::size_t b = std::min(text.find(',', a), text.size());
    if (b > a) out.push_back(text.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

std::pair<int, int> parse_domains(const std::string& text) {
  const auto dash = text.find('-');
  try {
    const int a = std::stoi(text.substr(0, dash));
    const int b = dash == std::string::npos ? a : std::stoi(text.substr(dash + 1));
    if (a < 0 || b > 232 || b < a) throw std::invalid_argument(text);
    return {a, b};
  } catch (const std::exception&) {
    throw std::invalid_argument("--domains: expected A-B with 0 <= A <= B <= 232 (got '" + text + "')");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-bench: latency floor, own state hop, scaling and lockstep benchmarks of the convoy "
               "(every process on this machine; only the processes it starts are signalled)"};
  twr::cli::add_version_flag(app, "twr-bench", twr::comm::fastdds_version());
  app.require_subcommand(1);
  std::string json_path, logs, domains = "80-99";
  bool quick = false;
  app.add_option("--json", json_path, "write every figure as JSON to FILE");
  app.add_flag("--quick", quick, "shorter runs, fewer repetitions (each subcommand under a minute)");
  app.add_option("--logs", logs, "keep every child's log in DIR (default: a temporary directory, removed)");
  app.add_option("--domains", domains, "DDS domains to use, one per run in turn")->capture_default_str();

  FloorOptions floor_o;
  std::string floor_rates = "100,1000";
  auto* floor_cmd = app.add_subcommand("floor", "raw writer -> reader of twr::RobotState in two processes "
                                                "(\"state\" profile, loopback = data-sharing): one-way latency");
  floor_cmd->add_option("--rates", floor_rates, "rates [Hz]")->capture_default_str();
  floor_cmd->add_option("--samples", floor_o.samples, "samples per rate (default: 10 s worth; --quick 3 s)")
      ->check(CLI::PositiveNumber);

  HopOptions hop_o;
  std::string hop_rates = "100,1000";
  std::optional<int> hop_reps;
  std::optional<double> hop_duration;
  auto* hop_cmd = app.add_subcommand("hop", "the follower's own state hop (its status) against the floor, "
                                            "interleaved; medians over repetitions and ratios");
  hop_cmd->add_option("--rates", hop_rates, "world rates [Hz]")->capture_default_str();
  hop_cmd->add_option("--reps", hop_reps, "repetitions of each (default 5; --quick 2)")->check(CLI::PositiveNumber);
  hop_cmd->add_option("--duration", hop_duration, "sim time per convoy run [s] (default 8; --quick 3)")
      ->check(CLI::PositiveNumber);
  std::string hop_modes = "default";
  hop_cmd
      ->add_option("--modes", hop_modes,
                   "convoy modes, interleaved per repetition (the first is the baseline): "
                   "default, thread (the follower's --executor thread), shm, udp (every "
                   "process's --transport shm / udp-loopback), cmd-shm, state-shm, batch "
                   "(every process's --state-batch)")
      ->capture_default_str();

  ScaleOptions scale_o;
  std::optional<std::string> scale_sizes;
  std::optional<double> scale_duration;
  auto* scale_cmd = app.add_subcommand("scale", "real-time convoys of N followers: loop latency, late steps, "
                                                "discovery time, CPU and PSS per process");
  scale_cmd->add_option("--sizes", scale_sizes, "follower counts (default 1,4,16,32,64,100; --quick 1,4,16)");
  scale_cmd->add_option("--duration", scale_duration, "sim time per run [s] (default 10; --quick 5)")
      ->check(CLI::PositiveNumber);
  scale_cmd->add_option("--rate", scale_o.rate_hz, "world rate [Hz]")->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  scale_cmd->add_option("--followers", scale_sizes, "the same as --sizes (e.g. 16,32,100,250)");
  scale_cmd->add_flag("--lockstep", scale_o.lockstep, "the world steps once every robot answered (not real time)");
  scale_cmd->add_option("--discovery", scale_o.discovery,
                        "auto (a Discovery Server the bench runs above 40 followers, as twr-convoy), simple, server")
      ->check(CLI::IsMember({"auto", "simple", "server"}))->capture_default_str();
  scale_cmd->add_option("--stagger", scale_o.stagger_s, "time between one follower's start and the next's [s]")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  scale_cmd->add_option("--start-timeout", scale_o.start_timeout_s,
                        "every child's --start-timeout [s] (default 60 + 2 x followers)")->check(CLI::PositiveNumber);
  std::optional<int> scale_prio;
  std::optional<std::string> scale_cpus;
  bool scale_mlock = false;
  scale_cmd->add_option("--rt-prio", scale_prio, "every child runs SCHED_FIFO at this priority (1-99)")
      ->check(CLI::Range(1, 99));
  scale_cmd->add_option("--cpus", scale_cpus, "every child runs only on these CPUs (1, 0,2-3)");
  scale_cmd->add_flag("--mlockall", scale_mlock, "every child locks its memory");
  std::optional<std::string> scale_transport;
  scale_cmd->add_option("--transport", scale_transport, "every child's --transport (default: theirs, loopback)");
  scale_cmd->add_option("--world-nice", scale_o.world_nice,
                        "the world and the Discovery Server (every thread) run at this nice value (-20..19)")
      ->check(CLI::Range(-20, 19));
  scale_cmd->add_option("--world-rt-prio", scale_o.world_rt_prio,
                        "the world and the Discovery Server (every thread) run SCHED_FIFO at this priority")
      ->check(CLI::Range(1, 99));
  scale_cmd->add_flag("--knobs", scale_o.knobs,
                      "per size, interleaved: no knob, --rt-prio, --cpus, --mlockall alone, all three "
                      "(values from --rt-prio, default 50, and --cpus, default 1)");

  std::string scale_modes;
  scale_cmd->add_option("--modes", scale_modes,
                        "compare, interleaved per size: default, shm, udp (every child's "
                        "--transport), cmd-shm, state-shm, batch (every child's --state-batch); "
                        "the first is the baseline of the ratios");
  scale_cmd
      ->add_option("--reps", scale_o.reps, "repetitions of every size and variant, interleaved")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  LockstepOptions lock_o;
  std::optional<int> lock_steps, lock_reps;
  std::string lock_sizes = "1,19";
  auto* lock_cmd = app.add_subcommand("lockstep", "steps/s of twr-sim --lockstep with leader + 1 follower and 20 robots");
  lock_cmd->add_option("--steps", lock_steps, "steps per run (default 5000; --quick 2000)")->check(CLI::PositiveNumber);
  lock_cmd->add_option("--reps", lock_reps, "runs per size (default 3; --quick 1)")->check(CLI::PositiveNumber);
  lock_cmd->add_option("--followers", lock_sizes, "follower counts")->capture_default_str();

  SecureOptions secure_o;
  std::string secure_rates = "100,1000";
  std::optional<int> secure_reps;
  std::optional<double> secure_duration;
  std::string secure_modes;
  auto* secure_cmd =
      app.add_subcommand("secure",
                         "the hop convoy with the default transport, with shm and with "
                         "--secure, interleaved: the latency cost of DDS Security");
  secure_cmd->add_option("--rates", secure_rates, "world rates [Hz]")->capture_default_str();
  secure_cmd->add_option("--reps", secure_reps, "repetitions of each (default 3; --quick 1)")
      ->check(CLI::PositiveNumber);
  secure_cmd
      ->add_option("--duration", secure_duration,
                   "sim time per convoy run [s] (default 8; --quick 3)")
      ->check(CLI::PositiveNumber);
  secure_cmd
      ->add_option("--pki", secure_o.pki,
                   "a directory made by scripts/make-pki for 1+ followers "
                   "(default: one made in the logs directory)")
      ->check(CLI::ExistingDirectory);
  secure_cmd->add_option("--modes", secure_modes,
                         "comma list of loopback, shm, secure, secure-udp (--secure over UDP "
                         "on 127.0.0.1), secure-no-origin-auth (default: all; secure always)");

  auto* all_cmd = app.add_subcommand("all", "floor, hop, scale and lockstep with their defaults");

  SoakOptions soak_o;
  auto* soak_cmd = app.add_subcommand("soak", "a long real-time convoy: RSS growth of every process after "
                                              "warm-up, late steps per 2 s window (not in the tests)");
  soak_cmd->add_option("--followers", soak_o.followers, "followers")->check(CLI::Range(1, 100))->capture_default_str();
  soak_cmd->add_option("--minutes", soak_o.minutes, "run length [min]")->check(CLI::PositiveNumber)->capture_default_str();
  soak_cmd->add_option("--rate", soak_o.rate_hz, "world rate [Hz]")->check(CLI::Range(1.0, 2000.0))->capture_default_str();
  soak_cmd->add_option("--warmup", soak_o.warmup_s, "RSS growth counts from this time on [s]")
      ->check(CLI::NonNegativeNumber)->capture_default_str();

  SweepOptions sweep_o;
  std::optional<std::string> sweep_delays, sweep_losses;
  std::optional<double> sweep_duration, sweep_settle;
  std::string sweep_controllers = "2c,3c";
  bool sweep_no_rt = false, sweep_no_string = false;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "tracking error against injected input delay and loss (lockstep grid, LAS vs GAS, with and "
               "without compensation, one real-time spot check per curve) and string stability; PNGs");
  sweep_cmd->add_option("--delays", sweep_delays, "added delays [ms] (default 0,10,20,30,50,75,100,150,200; --quick 0,100,200)");
  sweep_cmd->add_option("--losses", sweep_losses, "input loss [%] (default 0,10,20,30,40,50; --quick 0,25,50)");
  sweep_cmd->add_option("--controllers", sweep_controllers, "paper table rows to compare")->capture_default_str();
  sweep_cmd->add_option("--jitter", sweep_o.jitter_ms, "jitter added at every delay point, U[0, J) [ms]")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  sweep_cmd->add_option("--followers", sweep_o.followers, "followers in the grid's chain")
      ->check(CLI::Range(1, 30))->capture_default_str();
  sweep_cmd->add_option("--string-followers", sweep_o.string_followers, "followers in the string-stability chain")
      ->check(CLI::Range(2, 100))->capture_default_str();
  std::string string_policies = "headway,path-delay";
  sweep_cmd->add_option("--string-policies", string_policies, "spacing policies of the string-stability runs")
      ->check([](const std::string& v) {
        for (const std::string& p : split_list(v)) {
          if (p != "headway" && p != "path-delay") return "unknown policy '" + p + "' (valid: headway, path-delay)";
        }
        return std::string();
      })
      ->capture_default_str();
  sweep_cmd->add_option("--string-gap-s", sweep_o.string_gap_s, "time gap of the string-stability chain [s]")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  sweep_cmd->add_option("--string-d0", sweep_o.string_d0, "standstill distance of the string-stability chain [m]")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sweep_cmd->add_option("--grid-policy", sweep_o.grid_policy, "spacing policy of the delay and loss grid")
      ->check(CLI::IsMember({"headway", "path-delay"}))->capture_default_str();
  sweep_cmd->add_option("--grid-gap-s", sweep_o.grid_gap_s, "time gap of the delay and loss grid [s] (d0 0.5 m)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sweep_cmd->add_option("--duration", sweep_duration, "sim time per run [s] (default 30; --quick 20)")
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--settle", sweep_settle, "errors count from this sim time on [s] (default 12; --quick 8)")
      ->check(CLI::NonNegativeNumber);
  sweep_cmd->add_option("--unstable", sweep_o.unstable_m, "a worst max error at least this is unstable [m]")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sweep_cmd->add_flag("--no-realtime", sweep_no_rt, "skip the real-time spot checks");
  sweep_cmd->add_flag("--no-string", sweep_no_string, "skip the string-stability runs");
  sweep_cmd->add_option("--out", sweep_o.out_dir, "directory of the PNGs and their data")->capture_default_str();

  HeadwayOptions headway_o;
  std::optional<std::string> headway_delays, headway_controllers;
  auto* headway_cmd = app.add_subcommand(
      "headway", "smallest string-stable time headway: measured with the offline runner against the "
                 "linearised analysis (docs/spacing.md); no processes");
  headway_cmd->add_option("--controllers", headway_controllers, "paper table rows (default 1a,1b,2c,3a,3c)");
  headway_cmd->add_option("--delays", headway_delays, "uncompensated input delays [ms] (default 0,50,100)");
  headway_cmd->add_option("--followers", headway_o.followers, "followers in the chain")
      ->check(CLI::Range(2, 200))->capture_default_str();
  headway_cmd->add_option("--duration", headway_o.duration_s, "sim time per run [s]")
      ->check(CLI::Range(1.0, 3600.0))->capture_default_str();

  RecordOptions record_o;
  auto* record_cmd = app.add_subcommand(
      "record", "a real-time convoy with the monitor recording (--mcap) and without, interleaved: "
                "monitor CPU, MB per minute per robot, loop latency, own state hop");
  record_cmd->add_option("--followers", record_o.followers, "followers")
      ->check(CLI::Range(1, 50))->capture_default_str();
  record_cmd->add_option("--rate", record_o.rate_hz, "world rate [Hz]")
      ->check(CLI::Range(1.0, 2000.0))->capture_default_str();
  record_cmd->add_option("--duration", record_o.duration_s, "sim time per run [s]")
      ->check(CLI::Range(1.0, 3600.0))->capture_default_str();
  record_cmd->add_option("--reps", record_o.reps, "repetitions of each")
      ->check(CLI::Range(1, 100))->capture_default_str();
  record_cmd->add_option("--compression", record_o.compression, "chunk compression")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))->capture_default_str();

  int peer_domain = 0, peer_samples = 0, peer_warmup = 0;
  double peer_rate = 100;
  auto* peer_cmd = app.add_subcommand("floor-peer", "");  // hidden: the floor's writer process
  peer_cmd->group("");
  peer_cmd->add_option("--domain", peer_domain)->required();
  peer_cmd->add_option("--rate", peer_rate)->required();
  peer_cmd->add_option("--samples", peer_samples)->required();
  peer_cmd->add_option("--warmup", peer_warmup)->required();

  for (auto* sc : {floor_cmd, hop_cmd, scale_cmd, lock_cmd, secure_cmd, all_cmd, sweep_cmd, soak_cmd, record_cmd}) sc->fallthrough();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  if (secure_cmd->parsed() && !secure_modes.empty()) {
    const std::vector<std::string> modes = split_list(secure_modes);
    for (const std::string& m : modes) {
      if (m != "loopback" && m != "shm" && m != "secure" && m != "secure-udp" &&
          m != "secure-no-origin-auth") {
        std::fprintf(stderr,
                     "twr-bench: secure --modes: unknown mode '%s' in '%s' (expected loopback, "
                     "shm, secure, secure-udp, secure-no-origin-auth)\n",
                     m.c_str(), secure_modes.c_str());
        return 2;
      }
    }
    if (std::find(modes.begin(), modes.end(), "secure") == modes.end()) {
      std::fprintf(stderr,
                   "twr-bench: secure --modes '%s' must include secure (the ratios' numerator)\n",
                   secure_modes.c_str());
      return 2;
    }
  }

  // Bad --modes exit 2 before any run starts.
  try {
    if (hop_cmd->parsed()) {
      hop_o.modes.clear();
      for (const std::string& m : split_list(hop_modes)) hop_o.modes.push_back(hop_mode(m));
      if (hop_o.modes.empty()) throw std::invalid_argument("hop --modes: no mode given");
    }
    if (scale_cmd->parsed()) {
      scale_o.modes = split_list(scale_modes);
      if (!scale_o.modes.empty() && (scale_o.knobs || scale_transport))
        throw std::invalid_argument("scale --modes: not with --knobs or --transport");
      for (const std::string& m : scale_o.modes) {
        if (!hop_mode(m).follower.empty())
          throw std::invalid_argument("scale --modes: '" + m + "' is a follower flag (hop only)");
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "twr-bench: %s\n", e.what());
    return 2;
  }

  if (peer_cmd->parsed()) {
    try {
      return floor_peer_main(peer_domain, peer_rate, peer_samples, peer_warmup);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "twr-bench floor-peer: error: %s\n", e.what());
      return 1;
    }
  }

  twr::cli::install_shutdown_handlers();
  Context ctx;
  ctx.quick = quick;
  int rc = 0;
  nlohmann::json out;
  try {
    std::tie(ctx.domain_first, ctx.domain_last) = parse_domains(domains);
    ctx.bin.find();
    if (logs.empty()) {
      std::string tmpl = (fs::temp_directory_path() / "twr-bench.XXXXXX").string();
      if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary directory");
      ctx.logs = tmpl;
    } else {
      fs::create_directories(logs);
      ctx.logs = fs::absolute(logs).string();
      ctx.keep_logs = true;
    }
    ctx.shm_before = fastdds_shm_entries();
    const unsigned cores = std::thread::hardware_concurrency();
    out["machine"] = {{"cores", cores}, {"load_at_start", load_average()}};
    out["quick"] = quick;
    std::printf("twr-bench: %u cores, load %.2f at start%s; domains %d-%d\n\n", cores, load_average(),
                quick ? ", --quick" : "", ctx.domain_first, ctx.domain_last);
    std::fflush(stdout);

    const bool all = all_cmd->parsed();
    if (floor_cmd->parsed() || all) {
      floor_o.rates = parse_int_list(floor_rates);
      out["floor"] = run_floor_command(ctx, floor_o);
    }
    if (hop_cmd->parsed() || all) {
      hop_o.rates = parse_int_list(hop_rates);
      hop_o.reps = hop_reps.value_or(quick ? 2 : 5);
      hop_o.duration_s = hop_duration.value_or(quick ? 3.0 : 8.0);
      out["hop"] = run_hop(ctx, hop_o);
    }
    if (scale_cmd->parsed() || all) {
      scale_o.sizes = scale_sizes ? parse_int_list(*scale_sizes)
                                  : (quick ? std::vector<int>{1, 4, 16} : scale_o.sizes);
      scale_o.duration_s = scale_duration.value_or(quick ? 5.0 : 10.0);
      for (int n : scale_o.sizes) {
        if (n > 250) throw std::invalid_argument("--sizes: at most 250 followers (got " + std::to_string(n) + ")");
        if (n > 114 && scale_o.discovery == "simple") {
          throw std::invalid_argument("--sizes: at most 114 followers with --discovery simple (max-peers N + 6 <= 120; got " +
                                      std::to_string(n) + ")");
        }
      }
      if (scale_transport) scale_o.transport = {"--transport", *scale_transport};
      if (scale_prio) scale_o.rt_prio = *scale_prio;
      if (scale_cpus) scale_o.cpus = *scale_cpus;
      if (!scale_o.knobs) {
        if (scale_prio) scale_o.rt = {"--rt-prio", std::to_string(*scale_prio)};
        if (scale_cpus) scale_o.rt.insert(scale_o.rt.end(), {"--cpus", *scale_cpus});
        if (scale_mlock) scale_o.rt.push_back("--mlockall");
      }
      out["scale"] = run_scale(ctx, scale_o);
    }
    if (secure_cmd->parsed()) {
      secure_o.rates = parse_int_list(secure_rates);
      if (!secure_modes.empty()) secure_o.modes = split_list(secure_modes);
      secure_o.reps = secure_reps.value_or(quick ? 1 : 3);
      secure_o.duration_s = secure_duration.value_or(quick ? 3.0 : 8.0);
      if (!secure_o.pki.empty()) secure_o.pki = fs::absolute(secure_o.pki).string();
      out["secure"] = run_secure(ctx, secure_o);
    }
    if (lock_cmd->parsed() || all) {
      lock_o.followers = parse_int_list(lock_sizes);
      lock_o.steps = lock_steps.value_or(quick ? 2000 : 5000);
      lock_o.reps = lock_reps.value_or(quick ? 1 : 3);
      out["lockstep"] = run_lockstep(ctx, lock_o);
    }
    if (soak_cmd->parsed()) {
      if (soak_o.warmup_s >= soak_o.minutes * 60.0) throw std::invalid_argument("--warmup must be shorter than the run");
      out["soak"] = run_soak(ctx, soak_o);
    }
    if (record_cmd->parsed()) {
      if (quick) {
        record_o.reps = 1;
        record_o.duration_s = std::min(record_o.duration_s, 5.0);
      }
      out["record"] = run_record(ctx, record_o);
    }
    if (headway_cmd->parsed()) {
      if (headway_delays) headway_o.delays_ms = parse_number_list("--delays", *headway_delays, 0, 1000);
      if (headway_controllers) {
        headway_o.controllers = split_list(*headway_controllers);
        for (const std::string& c : headway_o.controllers) twr::core::paper_controller(c);  // names the bad one
      }
      out["headway"] = run_headway(headway_o);
    }
    if (sweep_cmd->parsed()) {
      if (sweep_delays) sweep_o.delays_ms = parse_number_list("--delays", *sweep_delays, 0, 10'000);
      else if (quick) sweep_o.delays_ms = {0, 100, 200};
      if (sweep_losses) sweep_o.losses_pct = parse_number_list("--losses", *sweep_losses, 0, 100);
      else if (quick) sweep_o.losses_pct = {0, 25, 50};
      sweep_o.controllers = split_list(sweep_controllers);
      if (sweep_o.controllers.empty()) throw std::invalid_argument("--controllers: none given");
      sweep_o.string_policies = split_list(string_policies);
      if (sweep_o.string_policies.empty()) throw std::invalid_argument("--string-policies: none given");
      sweep_o.duration_s = sweep_duration.value_or(quick ? 20.0 : 30.0);
      sweep_o.settle_s = sweep_settle.value_or(quick ? 8.0 : 12.0);
      if (sweep_o.settle_s >= sweep_o.duration_s) {
        throw std::invalid_argument("--settle (" + std::to_string(sweep_o.settle_s) + " s) must be below --duration");
      }
      sweep_o.realtime = !sweep_no_rt;
      sweep_o.string_runs = !sweep_no_string;
      out["sweep"] = run_sweep(ctx, sweep_o);
    }
  } catch (const Interrupted&) {
    std::fprintf(stderr, "twr-bench: interrupted; every child stopped\n");
    rc = 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-bench: error: %s\n", e.what());
    ctx.failed = true;
    rc = 1;
  }

  // Nothing of this run may stay behind in /dev/shm.
  remove_orphaned_shm(ctx.shm_before);
  int left = 0;
  for (const std::string& n : fastdds_shm_entries()) left += ctx.shm_before.count(n) ? 0 : 1;
  if (left > 0) {
    std::fprintf(stderr, "twr-bench: note: %d Fast DDS file(s) in /dev/shm that were not there at the start "
                 "(in use by a live process)\n", left);
  }
  out["shm_left"] = left;

  if (!json_path.empty() && !out.is_null()) {
    std::ofstream f(json_path);
    f << out.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "twr-bench: error: writing '%s' failed\n", json_path.c_str());
      rc = rc ? rc : 1;
    }
  }
  if (!ctx.logs.empty() && !ctx.keep_logs) {
    if (ctx.failed) {
      std::fprintf(stderr, "twr-bench: a run failed; logs kept in %s\n", ctx.logs.c_str());
    } else {
      std::error_code ec;
      fs::remove_all(ctx.logs, ec);
    }
  }
  return rc;
}
