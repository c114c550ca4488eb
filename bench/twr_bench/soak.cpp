// twr-bench soak: one long real-time convoy (bench/README.md "soak").
#include "bench/twr_bench/soak.hpp"

#include <fstream>
#include <sstream>

#include "bench/twr_bench/convoy_run.hpp"

namespace twr::bench {

using namespace detail;

namespace {

// VmRSS from /proc/<pid>/status [kB]; NaN when the process is gone.
double rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr);
  }
  return kNaN;
}

// The world's progress lines "twr-sim: t = X s, N late steps, ..." as (t, N), in order.
std::vector<std::pair<double, double>> late_series(const std::string& log) {
  std::vector<std::pair<double, double>> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    double t = 0, late = 0;
    if (std::sscanf(line.c_str(), "twr-sim: t = %lf s, %lf late steps", &t, &late) == 2) out.emplace_back(t, late);
  }
  return out;
}

}  // namespace

nlohmann::json run_soak(Context& ctx, const SoakOptions& o) {
  const int domain = ctx.domain();
  const auto dds = dds_args(domain, std::min(120, o.followers + 6));
  const double duration = o.minutes * 60.0;
  ConvoySpec s;
  s.tag = "soak-d" + std::to_string(domain);
  // A circle big enough for the chain at 1 s gaps (docs/benchmarks.md).
  const double radius = std::max(3.0, 0.5 * (o.followers + 1));
  s.world = concat({"--rate", num(o.rate_hz), "--scenario", "line", "--followers", std::to_string(o.followers),
                    "--duration", num(duration), "--start-timeout", "60"},
                   dds);
  s.leader = concat({"--profile", "circle", "--radius", num(radius), "--start-timeout", "60"}, dds);
  s.follower = concat({"--start-timeout", "60"}, dds);
  s.followers = o.followers;
  s.timeout_s = duration + 120.0;

  // rss[name] = samples (t since start, kB)
  std::map<std::string, std::vector<std::pair<double, double>>> rss;
  std::string error;
  std::string world_log;
  const auto started = SteadyClock::now();
  double next_sample = 0.0, next_progress = 0.0;
  {
    Convoy convoy(ctx, s);
    error = convoy.run([&] {
      const double t = seconds_since(started);
      if (t >= next_sample) {
        for (Child& c : convoy.children()) {
          if (c.running()) rss[c.name()].emplace_back(t, rss_kb(c.pid()));
        }
        next_sample += o.sample_s;
      }
      if (t >= next_progress) {
        progress("soak: " + fmt(t) + " of " + fmt(duration) + " s, " + std::to_string(o.followers) +
                 " followers at " + rate_name(o.rate_hz) + " ...");
        next_progress += 30.0;
      }
    });
    world_log = read_text(convoy.world().log());
  }
  const WorldSummary w = parse_world_log(world_log);

  Table t({"process", "RSS at warm-up [MB]", "RSS at end [MB]", "growth [kB]", "target < " + fmt(o.rss_limit_kb) + " kB"});
  nlohmann::json procs = nlohmann::json::array();
  double worst_growth = 0.0;
  for (const auto& [name, samples] : rss) {
    double at_warm = kNaN, at_end = kNaN;
    for (const auto& [ts, kb] : samples) {
      if (ts >= o.warmup_s && std::isnan(at_warm)) at_warm = kb;
      if (std::isfinite(kb)) at_end = kb;
    }
    const double growth = at_end - at_warm;
    if (std::isfinite(growth)) worst_growth = std::max(worst_growth, growth);
    t.row({name, fmt(at_warm / 1024.0, 1), fmt(at_end / 1024.0, 1), fmt(growth), growth < o.rss_limit_kb ? "met" : "MISSED"});
    nlohmann::json js = nlohmann::json::array();
    for (const auto& [ts, kb] : samples) js.push_back({ts, jnum(kb)});
    procs.push_back({{"name", name}, {"rss_warmup_kb", jnum(at_warm)}, {"rss_end_kb", jnum(at_end)},
                     {"growth_kb", jnum(growth)}, {"samples", js}});
  }
  // Late steps per 2 s window: a burst is a window far above the run's median.
  const auto series = late_series(world_log);
  std::vector<double> per_window;
  for (std::size_t i = 1; i < series.size(); ++i) per_window.push_back(series[i].second - series[i - 1].second);
  const double med = median(per_window);
  double worst = 0.0, worst_t = kNaN;
  for (std::size_t i = 0; i < per_window.size(); ++i) {
    if (per_window[i] > worst) {
      worst = per_window[i];
      worst_t = series[i + 1].first;
    }
  }
  std::printf("soak: %d followers at %s for %s s (real time); RSS sampled every %s s, growth from %s s on\n\n",
              o.followers, rate_name(o.rate_hz).c_str(), fmt(duration).c_str(), fmt(o.sample_s).c_str(),
              fmt(o.warmup_s).c_str());
  t.print();
  const double robot_steps = w.steps * (o.followers + 1);
  std::printf("late steps: %s of %s robot-steps (%.3f %%); per 2 s window median %s, worst %s at t = %s s; "
              "overruns %s\n\n",
              fmt(w.late).c_str(), fmt(robot_steps).c_str(), robot_steps > 0 ? 100.0 * w.late / robot_steps : kNaN,
              fmt(med).c_str(), fmt(worst).c_str(), fmt(worst_t, 1).c_str(), fmt(w.overruns).c_str());
  if (!error.empty()) progress("soak: " + error);
  return {{"followers", o.followers}, {"rate_hz", o.rate_hz}, {"duration_s", duration}, {"error", error},
          {"worst_rss_growth_kb", worst_growth}, {"rss_target_met", worst_growth < o.rss_limit_kb},
          {"late_steps", w.late}, {"steps", w.steps}, {"overruns", w.overruns},
          {"late_per_window_median", jnum(med)}, {"late_per_window_worst", worst}, {"worst_window_t", jnum(worst_t)},
          {"processes", procs}, {"load_at_end", load_average()}};
}

}  // namespace twr::bench
