// twr-bench: benchmarks of the convoy on this machine (bench/README.md "twr-bench").
//
//   twr-bench floor    raw RobotState writer -> reader in two processes: the latency floor
//   twr-bench hop      the follower's own state hop against the floor, interleaved
//   twr-bench scale    real-time convoys of 1 .. 100 followers: loop latency, misses, CPU, PSS
//   twr-bench lockstep steps/s of a lockstep convoy
//   twr-bench secure   the hop convoy with and without DDS Security: the latency cost
//   twr-bench all      floor, hop, scale and lockstep
//
// Global: --json FILE, --quick, --logs DIR, --domains A-B (default 80-99).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/twr_bench/common.hpp"
#include "bench/twr_bench/convoy.hpp"
#include "bench/twr_bench/floor.hpp"
#include "cli/shutdown.hpp"

namespace {

namespace fs = std::filesystem;
using namespace twr::bench;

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

  auto* all_cmd = app.add_subcommand("all", "floor, hop, scale and lockstep with their defaults");

  int peer_domain = 0, peer_samples = 0, peer_warmup = 0;
  double peer_rate = 100;
  auto* peer_cmd = app.add_subcommand("floor-peer", "");  // hidden: the floor's writer process
  peer_cmd->group("");
  peer_cmd->add_option("--domain", peer_domain)->required();
  peer_cmd->add_option("--rate", peer_rate)->required();
  peer_cmd->add_option("--samples", peer_samples)->required();
  peer_cmd->add_option("--warmup", peer_warmup)->required();

  for (auto* sc : {floor_cmd, hop_cmd, scale_cmd, lock_cmd, secure_cmd, all_cmd}) sc->fallthrough();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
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
        if (n > 114) throw std::invalid_argument("--sizes: at most 114 followers (max-peers N + 6 <= 120)");
      }
      out["scale"] = run_scale(ctx, scale_o);
    }
    if (secure_cmd->parsed()) {
      secure_o.rates = parse_int_list(secure_rates);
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
