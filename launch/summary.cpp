#include "launch/summary.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "core/metrics.hpp"
#include "plot/recording.hpp"

namespace twr::launch {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

Summary summarize(const SummaryInputs& in) {
  const plot::Recording rec = plot::read_recording(in.recording);
  nlohmann::json monitor;
  std::string no_monitor;  // why there is no monitor report, when there is none
  if (in.monitor_json.empty()) {
    no_monitor = "none given";
  } else if (std::ifstream f(in.monitor_json); !f) {
    no_monitor = "missing: " + in.monitor_json + " (did the monitor exit cleanly?)";
  } else {
    try {
      monitor = nlohmann::json::parse(f);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(in.monitor_json + ": not the monitor's JSON: " + e.what());
    }
  }
  std::map<int, nlohmann::json> mon;
  if (monitor.contains("robots")) {
    for (const auto& r : monitor["robots"]) mon[r["id"].get<int>()] = r;
  }

  // Closest approach per robot (to any other) and overall, step by step.
  std::map<int, double> nearest;
  double overall = std::numeric_limits<double>::infinity();
  std::size_t steps = rec.robots.empty() ? 0 : rec.robots.front().samples.size();
  for (const auto& r : rec.robots) steps = std::min(steps, r.samples.size());
  for (std::size_t k = 0; k < steps; ++k) {
    for (std::size_t a = 0; a < rec.robots.size(); ++a) {
      for (std::size_t b = a + 1; b < rec.robots.size(); ++b) {
        const auto& p = rec.robots[a].samples[k];
        const auto& q = rec.robots[b].samples[k];
        const double d = std::hypot(p.x - q.x, p.y - q.y);
        overall = std::min(overall, d);
        double& na = nearest.try_emplace(rec.robots[a].id, INFINITY).first->second;
        double& nb = nearest.try_emplace(rec.robots[b].id, INFINITY).first->second;
        na = std::min(na, d);
        nb = std::min(nb, d);
      }
    }
  }

  nlohmann::json out;
  out["recording"] = in.recording;
  out["steps"] = steps;
  out["sim_time_s"] = steps ? rec.robots.front().samples[steps - 1].t : 0.0;
  out["min_distance_m"] = number(overall);
  out["converged_band_m"] = in.converged_band_m;
  if (monitor.contains("world")) out["world"] = monitor["world"];
  out["cut_rows"] = rec.cut_rows;
  if (!no_monitor.empty()) out["monitor_report"] = no_monitor;
  if (!in.discovery.empty()) out["discovery"] = in.discovery;
  if (in.launch_to_first_step_s >= 0.0) out["launch_to_first_step_s"] = in.launch_to_first_step_s;
  std::ostringstream table;
  if (in.launch_to_first_step_s >= 0.0) {
    table << "first step " << fmt("%.1f", in.launch_to_first_step_s) << " s after launch ("
          << (in.discovery.empty() ? std::string("discovery not said") : in.discovery) << ")\n";
  }
  if (!no_monitor.empty()) {
    table << "no monitor report (" << no_monitor << "): no sample counts, drops or latency\n";
  }
  if (rec.cut_rows > 0) {
    table << "the recording ended in a cut row: " << rec.cut_rows << " row cut at the end, left out\n";
  }
  table << "robot target  converged_at   max|e|    rms|e|   nearest  states(rx) cmds(tx/rx)  late  "
           "hop p50/p99 us  loop p50/p99 us\n";
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : rec.robots) {
    nlohmann::json j{{"id", r.id}, {"target", r.target}, {"nearest_m", number(nearest[r.id])}};
    double t_conv = NAN, max_e = NAN, rms_e = NAN;
    if (r.target >= 0) {
      std::vector<double> t, e;
      for (const auto& s : r.samples) {
        if (std::isnan(s.x_e)) continue;
        t.push_back(s.t);
        e.push_back(std::hypot(s.x_e, s.y_e));
      }
      t_conv = core::settling_time(t, e, in.converged_band_m);
      if (std::isfinite(t_conv)) {
        double sum = 0.0;
        std::size_t n = 0;
        max_e = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (t[i] < t_conv) continue;
          max_e = std::max(max_e, e[i]);
          sum += e[i] * e[i];
          ++n;
        }
        rms_e = n ? std::sqrt(sum / static_cast<double>(n)) : NAN;
      }
      j["converged_at_s"] = number(t_conv);
      j["max_error_after_m"] = number(max_e);
      j["rms_error_after_m"] = number(rms_e);
    }
    std::string rx = "-", tx = "-", late = "-", hop = "-", loop = "-";
    if (const auto it = mon.find(r.id); it != mon.end()) {
      const nlohmann::json& m = it->second;
      j["states_received"] = m["states"];
      j["commands_received"] = m["commands"];
      if (m.contains("commands_sent")) j["commands_sent"] = m["commands_sent"];
      j["state_hop_at_monitor"] = m["state_hop"];
      if (m.contains("own_state_hop")) j["state_hop"] = m["own_state_hop"];  // at the robot
      if (m.contains("own_jitter_us")) j["jitter_us"] = m["own_jitter_us"];
      j["cmd_hop"] = m["cmd_hop"];
      j["loop"] = m["loop"];
      j["deadline_misses"] = m.value("stale_events", 0);
      if (m.contains("late_steps")) j["late_steps"] = m["late_steps"];
      rx = std::to_string(m["states"].get<long long>());
      tx = (m.contains("commands_sent") ? std::to_string(m["commands_sent"].get<long long>()) : "-") +
           "/" + std::to_string(m["commands"].get<long long>());
      late = m.contains("late_steps") ? std::to_string(m["late_steps"].get<long long>()) : "-";
      const nlohmann::json& h = m.contains("own_state_hop") ? m["own_state_hop"] : m["state_hop"];
      hop = fmt("%.0f", h["p50_us"].get<double>()) + "/" + fmt("%.0f", h["p99_us"].get<double>());
      loop = fmt("%.0f", m["loop"]["p50_us"].get<double>()) + "/" +
             fmt("%.0f", m["loop"]["p99_us"].get<double>());
    }
    char line[256];
    std::snprintf(line, sizeof line, "%5d %6s %13s %9s %9s %8s %10s %12s %5s %15s %16s\n", r.id,
                  r.target < 0 ? "L" : std::to_string(r.target).c_str(),
                  r.target < 0 ? "-" : (std::isfinite(t_conv) ? fmt("%.2f s", t_conv) : "never").c_str(),
                  fmt("%.4f", max_e).c_str(), fmt("%.4f", rms_e).c_str(),
                  fmt("%.3f", nearest[r.id]).c_str(), rx.c_str(), tx.c_str(), late.c_str(),
                  hop.c_str(), loop.c_str());
    table << line;
    robots.push_back(j);
  }
  out["robots"] = robots;
  table << "closest approach of any two robots: " << fmt("%.3f", overall) << " m over "
        << steps << " steps\n";
  return {out.dump(2), table.str()};
}

}  // namespace twr::launch
