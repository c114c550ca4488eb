// twr-bench scale: real-time convoys of growing size (bench/README.md).

#include "bench/twr_bench/convoy.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <thread>
#include "convoy_run.hpp"

namespace twr::bench {

using namespace detail;

// ---------------------------------------------------------------- scale

namespace {

struct Usage {
  double cpu_a = kNaN, cpu_b = kNaN, pss_kb = kNaN;
};

struct ScaleRun {
  int n = 0, max_peers = 0, domain = 0;
  std::string error;
  WorldSummary world;
  double window_s = kNaN;
  double spawn_to_matched_s = kNaN;  // first spawn -> the world's "matched" line seen (50 ms polls)
  Usage world_use, leader_use;
  std::vector<Usage> followers;
  double load = 0;
  bool collision = false;  // the world reported robots closer than two radii (exit 3)
};

double cpu_percent(const Usage& u, double window) { return (u.cpu_b - u.cpu_a) / window * 100.0; }

struct Agg {
  double mean = kNaN, max = kNaN;
};
Agg aggregate(const std::vector<double>& v) {
  Agg a;
  double sum = 0;
  int n = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    ++n;
    a.max = std::isfinite(a.max) ? std::max(a.max, x) : x;
  }
  if (n) a.mean = sum / n;
  return a;
}

ScaleRun run_scale_once(Context& ctx, int n, double rate, double duration) {
  ScaleRun r;
  r.n = n;
  r.max_peers = std::min(120, n + 6);
  r.domain = ctx.domain();
  r.load = load_average();
  const auto dds = dds_args(r.domain, r.max_peers);
  const std::string timeout = num(60.0 + 2.0 * n);
  ConvoySpec s;
  s.tag = "scale-n" + std::to_string(n) + "-d" + std::to_string(r.domain);
  s.world = concat({"--rate", num(rate), "--scenario", "line", "--followers", std::to_string(n),
                    "--duration", num(duration), "--start-timeout", timeout},
                   dds);
  s.leader = concat({"--profile", "circle", "--start-timeout", timeout}, dds);
  s.follower = concat({"--start-timeout", timeout}, dds);
  s.followers = n;
  s.timeout_s = duration + 120.0 + 2.0 * n;
  s.collision_ok = true;
  r.followers.resize(static_cast<std::size_t>(n));
  {
    const auto spawned = SteadyClock::now();
    Convoy convoy(ctx, s);
    std::optional<SteadyClock::time_point> matched, a_at, b_at;
    const double a_after = std::min(1.0, 0.2 * duration);
    const double b_after = std::max(a_after + 0.5, duration - 1.0);
    auto sample = [&](bool second) {
      auto take = [&](Child* c, Usage& u) {
        if (!c->running()) return;
        (second ? u.cpu_b : u.cpu_a) = cpu_seconds(c->pid()).value_or(kNaN);
        if (second) u.pss_kb = pss_kb(c->pid()).value_or(kNaN);
      };
      take(&convoy.world(), r.world_use);
      take(convoy.leader(), r.leader_use);
      auto fs = convoy.followers();
      for (std::size_t i = 0; i < fs.size(); ++i) take(fs[i], r.followers[i]);
    };
    auto last_progress = SteadyClock::now();
    r.error = convoy.run([&] {
      if (!matched) {
        if (parse_world_log(read_text(convoy.world().log())).matched_s) {
          matched = SteadyClock::now();
          r.spawn_to_matched_s = seconds_since(spawned);
        }
        if (seconds_since(last_progress) > 10.0) {
          progress("scale: N=" + std::to_string(n) + ": waiting for discovery ...");
          last_progress = SteadyClock::now();
        }
        return;
      }
      const double since = seconds_since(*matched);
      if (!a_at && since >= a_after) {
        sample(false);
        a_at = SteadyClock::now();
      }
      if (a_at && !b_at && since >= b_after) {
        sample(true);
        b_at = SteadyClock::now();
      }
    });
    r.collision = convoy.collision();
    if (a_at && b_at) r.window_s = std::chrono::duration<double>(*b_at - *a_at).count();
    r.world = parse_world_log(read_text(convoy.world().log()));
  }
  if (!r.world.complete && r.error.empty()) r.error = "the world printed no summary";
  if (!std::isfinite(r.window_s) && r.error.empty()) r.error = "no CPU/PSS samples (run too short?)";
  return r;
}

}  // namespace

nlohmann::json run_scale(Context& ctx, const ScaleOptions& o) {
  std::vector<ScaleRun> runs;
  for (std::size_t i = 0; i < o.sizes.size(); ++i) {
    const int n = o.sizes[i];
    progress("scale: N=" + std::to_string(n) + ", " + std::to_string(i + 1) + " of " +
             std::to_string(o.sizes.size()) + " (" + std::to_string(n + 2) + " processes, " +
             num(o.duration_s) + " s at " + rate_name(o.rate_hz) + ") ...");
    runs.push_back(run_scale_once(ctx, n, o.rate_hz, o.duration_s));
    if (!runs.back().error.empty()) progress("scale: N=" + std::to_string(n) + ": " + runs.back().error);
  }
  Table t({"followers", "max-peers", "matched [s] (world/spawn)", "steps", "loop p50 [us]", "p99 [us]", "max [us]",
           "late steps", "miss rate", "overruns (worst us)", "follower CPU mean/max [%]",
           "follower PSS mean/max [MB]", "world CPU [%]", "world PSS [MB]", "leader CPU [%]", "load"});
  nlohmann::json jruns = nlohmann::json::array();
  nlohmann::json targets = nlohmann::json::array();
  for (const ScaleRun& r : runs) {
    std::vector<double> cpu, pss;
    for (const Usage& u : r.followers) {
      cpu.push_back(cpu_percent(u, r.window_s));
      pss.push_back(u.pss_kb / 1024.0);
    }
    const Agg c = aggregate(cpu), p = aggregate(pss);
    const double robot_steps = r.world.steps * (r.n + 1);
    const double miss = robot_steps > 0 ? r.world.late / robot_steps : kNaN;
    const double wcpu = cpu_percent(r.world_use, r.window_s), lcpu = cpu_percent(r.leader_use, r.window_s);
    t.row({std::to_string(r.n) + (r.error.empty() ? "" : " (failed)") + (r.collision ? " (collision)" : ""), std::to_string(r.max_peers),
           fmt(r.world.matched_s.value_or(kNaN), 2) + "/" + fmt(r.spawn_to_matched_s, 2), fmt(r.world.steps), fmt(r.world.loop_p50_us),
           fmt(r.world.loop_p99_us), fmt(r.world.loop_max_us), fmt(r.world.late),
           fmt(miss * 100.0, 3) + " %", fmt(r.world.overruns) + " (" + fmt(r.world.worst_us) + ")",
           fmt(c.mean, 2) + "/" + fmt(c.max, 2), fmt(p.mean, 1) + "/" + fmt(p.max, 1), fmt(wcpu, 1),
           fmt(r.world_use.pss_kb / 1024.0, 1), fmt(lcpu, 2), fmt(r.load, 2)});
    nlohmann::json fj = nlohmann::json::array();
    for (std::size_t i = 0; i < r.followers.size(); ++i) {
      fj.push_back({{"id", i + 1}, {"cpu_percent", jnum(cpu[i])}, {"pss_mb", jnum(pss[i])}});
    }
    jruns.push_back({{"followers", r.n},
                     {"max_peers", r.max_peers},
                     {"domain", r.domain},
                     {"error", r.error},
                     {"collision", r.collision},
                     {"load", r.load},
                     {"matched_s", jnum(r.world.matched_s.value_or(kNaN))},
                     {"spawn_to_matched_s", jnum(r.spawn_to_matched_s)},
                     {"steps", r.world.steps},
                     {"wall_s", r.world.wall_s},
                     {"loop_p50_us", r.world.loop_p50_us},
                     {"loop_p99_us", r.world.loop_p99_us},
                     {"loop_max_us", r.world.loop_max_us},
                     {"late_steps", r.world.late},
                     {"robot_steps", robot_steps},
                     {"miss_rate", jnum(miss)},
                     {"overruns", r.world.overruns},
                     {"worst_late_us", r.world.worst_us},
                     {"braked", r.world.braked},
                     {"cpu_window_s", jnum(r.window_s)},
                     {"follower_cpu_percent", {{"mean", jnum(c.mean)}, {"max", jnum(c.max)}}},
                     {"follower_pss_mb", {{"mean", jnum(p.mean)}, {"max", jnum(p.max)}}},
                     {"world_cpu_percent", jnum(wcpu)},
                     {"world_pss_mb", jnum(r.world_use.pss_kb / 1024.0)},
                     {"leader_cpu_percent", jnum(lcpu)},
                     {"leader_pss_mb", jnum(r.leader_use.pss_kb / 1024.0)},
                     {"per_follower", fj}});
    if (r.n == 16 && o.rate_hz == 100.0) {
      const bool ok = r.error.empty() && r.world.loop_p99_us < 500.0;
      targets.push_back({{"target", "loop p99 < 0.5 ms with 16 followers at 100 Hz"},
                         {"value_us", r.world.loop_p99_us}, {"met", ok}});
      std::printf("target: loop p99 < 500 us with 16 followers at 100 Hz: %s us: %s\n",
                  fmt(r.world.loop_p99_us).c_str(), ok ? "met" : "MISSED");
    }
    if (r.n == 100) {
      const bool ok_miss = r.error.empty() && miss < 0.001;
      const bool ok_cpu = r.error.empty() && c.max < 1.0;
      const bool ok_pss = r.error.empty() && p.max < 20.0;
      targets.push_back({{"target", "100 followers: deadline misses < 0.1 %"}, {"value", jnum(miss)}, {"met", ok_miss}});
      targets.push_back({{"target", "100 followers: < 1 % of a core each"}, {"mean", jnum(c.mean)}, {"max", jnum(c.max)}, {"met", ok_cpu}});
      targets.push_back({{"target", "100 followers: < 20 MB PSS each"}, {"mean", jnum(p.mean)}, {"max", jnum(p.max)}, {"met", ok_pss}});
      std::printf("target: 100 followers, deadline misses < 0.1 %%: %s %%: %s\n", fmt(miss * 100, 3).c_str(),
                  ok_miss ? "met" : "MISSED");
      std::printf("target: 100 followers, < 1 %% of a core each: mean %s %%, max %s %%: %s\n",
                  fmt(c.mean, 2).c_str(), fmt(c.max, 2).c_str(), ok_cpu ? "met" : "MISSED");
      std::printf("target: 100 followers, < 20 MB PSS each: mean %s MB, max %s MB: %s\n",
                  fmt(p.mean, 1).c_str(), fmt(p.max, 1).c_str(), ok_pss ? "met" : "MISSED");
    }
  }
  std::printf("\nscale: real-time convoys at %s, %g s of sim time each; loop = world publishes state k "
              "-> receives the command answering k; miss rate = late steps / robot-steps; CPU over "
              "the stepping phase (utime+stime / wall), PSS near the end\n\n",
              rate_name(o.rate_hz).c_str(), o.duration_s);
  t.print();
  return {{"rate_hz", o.rate_hz}, {"duration_s", o.duration_s}, {"runs", jruns}, {"targets", targets}};
}

// ---------------------------------------------------------------- lockstep

}  // namespace twr::bench
