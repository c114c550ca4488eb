#include "launch/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "plot/convoy_score.hpp"
#include "plot/recording.hpp"

namespace twr::launch {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Consecutive rows of `track` for which `on` holds, as sim-time intervals.
std::vector<Interval> intervals(const plot::RobotTrack& track,
                                const std::function<bool(std::size_t)>& on) {
  std::vector<Interval> out;
  bool open = false;
  for (std::size_t k = 0; k < track.samples.size(); ++k) {
    const double t = track.samples[k].t;
    if (on(k)) {
      if (!open) out.push_back({t, t});
      out.back().to_s = t;
      open = true;
    } else {
      open = false;
    }
  }
  return out;
}

nlohmann::json intervals_json(const std::vector<Interval>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const Interval& i : v) out.push_back({i.from_s, i.to_s});
  return out;
}

double total(const std::vector<Interval>& v) {
  double s = 0.0;
  for (const Interval& i : v) s += i.to_s - i.from_s;
  return s;
}

Percentiles percentiles_of(const nlohmann::json& h) {
  Percentiles p;
  auto get = [&](const char* key) {
    return h.contains(key) && h[key].is_number() ? h[key].get<double>() : kNotMeasured;
  };
  p.p50 = get("p50_us");
  p.p99 = get("p99_us");
  p.max = get("max_us");
  return p;
}

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

double converged_at(const std::vector<double>& t, const std::vector<double>& e, double band,
                    double hold_s) {
  std::size_t start = 0;
  bool inside = false;
  for (std::size_t i = 0; i < t.size() && i < e.size(); ++i) {
    if (e[i] < band) {  // false for NaN
      if (!inside) start = i;
      inside = true;
      if (t[i] - t[start] >= hold_s - 1e-9) return t[start];
    } else {
      inside = false;
    }
  }
  return inside ? t[start] : kNotMeasured;
}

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
  const auto spacing_of = in.spacing_of ? in.spacing_of : [](int) { return core::Spacing{}; };

  // Closest approach per robot (to any other) and overall, step by step.
  std::map<int, double> nearest;
  double overall = std::numeric_limits<double>::infinity();
  std::size_t steps = rec.robots.empty() ? 0 : rec.robots.front().samples.size();
  for (const auto& r : rec.robots) steps = std::min(steps, r.samples.size());
  for (const auto& r : rec.robots) nearest[r.id] = INFINITY;
  for (std::size_t k = 0; k < steps; ++k) {
    for (std::size_t a = 0; a < rec.robots.size(); ++a) {
      for (std::size_t b = a + 1; b < rec.robots.size(); ++b) {
        const auto& p = rec.robots[a].samples[k];
        const auto& q = rec.robots[b].samples[k];
        const double d = std::hypot(p.x - q.x, p.y - q.y);
        overall = std::min(overall, d);
        nearest[rec.robots[a].id] = std::min(nearest[rec.robots[a].id], d);
        nearest[rec.robots[b].id] = std::min(nearest[rec.robots[b].id], d);
      }
    }
  }
  const bool realtime = std::find(rec.extra_columns.begin(), rec.extra_columns.end(), "braking") !=
                        rec.extra_columns.end();
  std::map<int, const plot::RobotTrack*> by_id;
  for (const auto& r : rec.robots) by_id[r.id] = &r;
  // String ratios to the true reference (plot::score_convoy); a recording whose followers'
  // rows do not line up with their targets' has none.
  std::map<int, double> string_ratio;
  try {
    for (const auto& f : plot::score_convoy(rec, spacing_of, 0.0).followers)
      string_ratio[f.id] = f.string_ratio;
  } catch (const std::invalid_argument&) {
  }

  RunMeasures run;
  run.steps = steps;
  run.sim_time_s = steps ? rec.robots.front().samples[steps - 1].t : 0.0;
  run.closest_m = overall;
  run.realtime_columns = realtime;
  run.monitor_report = no_monitor.empty();

  nlohmann::json out;
  out["recording"] = in.recording;
  out["steps"] = steps;
  out["sim_time_s"] = run.sim_time_s;
  out["min_distance_m"] = number(overall);
  out["converged_band_m"] = in.converged_band_m;
  out["converged_hold_s"] = in.converged_hold_s;
  out["error_reference"] = "true: rebuilt from the target's recorded states";
  if (monitor.contains("world")) out["world"] = monitor["world"];
  out["cut_rows"] = rec.cut_rows;
  if (!rec.skipped.empty()) out["skipped_chunks"] = rec.skipped;
  if (!no_monitor.empty()) out["monitor_report"] = no_monitor;
  if (!in.discovery.empty()) out["discovery"] = in.discovery;
  if (!in.states.empty()) out["states"] = in.states;
  if (in.launch_to_first_step_s >= 0.0) out["launch_to_first_step_s"] = in.launch_to_first_step_s;
  if (!in.lost.empty()) out["lost"] = in.lost;
  std::ostringstream table;
  for (const std::string& l : in.lost) table << "lost: " << l << "\n";
  if (in.launch_to_first_step_s >= 0.0) {
    table << "first step " << fmt("%.1f", in.launch_to_first_step_s) << " s after launch ("
          << (in.discovery.empty() ? std::string("discovery not said") : in.discovery) << ")\n";
  }
  if (!in.states.empty()) table << "states: " << in.states << "\n";
  if (!no_monitor.empty()) {
    table << "no monitor report (" << no_monitor << "): no sample counts, drops or latency\n";
  }
  if (rec.cut_rows > 0) {
    table << "the recording ended in a cut row: " << rec.cut_rows
          << " row cut at the end, left out\n";
  }
  for (const std::string& chunk : rec.skipped) {
    table << "the recording's chunk could not be read, skipped: " << chunk << "\n";
  }
  table << "robot target  converged_at   max|e|    rms|e|   nearest  states(rx) cmds(tx/rx)  late  "
           "hop p50/p99 us  loop p50/p99 us\n";
  std::ostringstream notes;  // braked, held and late intervals, under the table
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : rec.robots) {
    RobotMeasures m;
    m.id = r.id;
    m.target = r.target;
    m.nearest_m = nearest[r.id];
    m.rows = r.samples.size();
    nlohmann::json j{{"id", r.id}, {"target", r.target}, {"nearest_m", number(nearest[r.id])}};
    if (r.target >= 0) {
      const auto target = by_id.find(r.target);
      if (target == by_id.end()) {
        throw std::runtime_error(in.recording + ": robot " + std::to_string(r.id) +
                                 " tracks robot " + std::to_string(r.target) +
                                 ", which is not in the recording");
      }
      const auto errors =
          plot::true_errors(r, *target->second, spacing_of(r.id), plot::default_drive());
      std::vector<double> t, e;
      for (std::size_t k = 0; k < r.samples.size(); ++k) {
        t.push_back(r.samples[k].t);
        e.push_back(std::hypot(errors[k].x_e, errors[k].y_e));
      }
      if (!e.empty()) m.final_error_m = e.back();
      m.converged_at_s = converged_at(t, e, in.converged_band_m, in.converged_hold_s);
      if (std::isfinite(m.converged_at_s)) {
        double sum = 0.0, worst = 0.0;
        std::size_t n = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (t[i] < m.converged_at_s) continue;
          // A state that is not a number after convergence: the error is not bounded.
          worst = std::isnan(e[i]) ? INFINITY : std::max(worst, e[i]);
          sum += e[i] * e[i];
          ++n;
        }
        m.max_error_m = worst;
        m.rms_error_m = n ? std::sqrt(sum / static_cast<double>(n)) : kNotMeasured;
      }
      if (const auto s = string_ratio.find(r.id); s != string_ratio.end())
        m.string_ratio = s->second;
      j["converged_at_s"] = number(m.converged_at_s);
      j["max_error_after_m"] = number(m.max_error_m);
      j["rms_error_after_m"] = number(m.rms_error_m);
      j["final_error_m"] = number(m.final_error_m);
      j["string_ratio"] = number(m.string_ratio);
    }
    if (realtime) {
      const auto& sm = r.samples;
      m.braked = intervals(r, [&](std::size_t k) { return sm[k].braking == 1; });
      m.late = intervals(r, [&](std::size_t k) { return sm[k].late == 1; });
      long long answered = -1;  // the newest state seq answered so far
      m.held = intervals(r, [&](std::size_t k) {
        const bool held = sm[k].answered_seq == 0 && answered > 0;
        answered = std::max(answered, sm[k].answered_seq);
        return held;
      });
      double late = 0;
      for (const auto& s : sm) late += s.late == 1;
      m.late_steps = late;
      j["late_steps_recorded"] = late;
      j["braked"] = intervals_json(m.braked);
      j["held"] = intervals_json(m.held);
      j["late"] = intervals_json(m.late);
      j["braked_s"] = total(m.braked);
      j["held_s"] = total(m.held);
      for (const auto& [name, v] : {std::pair{"braked", &m.braked}, {"held", &m.held}}) {
        if (v->empty()) continue;
        notes << "robot " << r.id << " " << name << " " << v->size() << " time(s), "
              << fmt("%.2f", total(*v)) << " s in all:";
        for (std::size_t i = 0; i < v->size() && i < 4; ++i) {
          notes << " " << fmt("%.2f", (*v)[i].from_s) << "-" << fmt("%.2f", (*v)[i].to_s) << " s";
        }
        notes << (v->size() > 4 ? " ...\n" : "\n");
      }
    }
    std::string rx = "-", tx = "-", late = "-", hop = "-", loop = "-";
    if (const auto it = mon.find(r.id); it != mon.end()) {
      const nlohmann::json& mj = it->second;
      j["states_received"] = mj["states"];
      j["commands_received"] = mj["commands"];
      if (mj.contains("commands_sent")) j["commands_sent"] = mj["commands_sent"];
      j["state_hop_at_monitor"] = mj["state_hop"];
      if (mj.contains("own_state_hop")) j["state_hop"] = mj["own_state_hop"];  // at the robot
      if (mj.contains("own_jitter_us")) j["jitter_us"] = mj["own_jitter_us"];
      j["cmd_hop"] = mj["cmd_hop"];
      j["loop"] = mj["loop"];
      j["deadline_misses"] = mj.value("stale_events", 0);
      if (mj.contains("late_steps")) j["late_steps"] = mj["late_steps"];
      m.deadline_misses = mj.value("stale_events", 0);
      double dropped = mj.value("bad_samples", 0.0) + mj.value("cmd_drops", 0.0);
      if (mj.contains("state_drops")) dropped += mj["state_drops"].value("total", 0.0);
      m.dropped_samples = dropped;
      j["dropped_samples"] = dropped;
      const nlohmann::json& h =
          mj.contains("own_state_hop") ? mj["own_state_hop"] : mj["state_hop"];
      m.state_hop = percentiles_of(h);
      m.cmd_hop = percentiles_of(mj["cmd_hop"]);
      m.loop = percentiles_of(mj["loop"]);
      rx = std::to_string(mj["states"].get<long long>());
      tx = (mj.contains("commands_sent") ? std::to_string(mj["commands_sent"].get<long long>())
                                         : "-") +
           "/" + std::to_string(mj["commands"].get<long long>());
      late = mj.contains("late_steps") ? std::to_string(mj["late_steps"].get<long long>()) : "-";
      hop = fmt("%.0f", m.state_hop.p50) + "/" + fmt("%.0f", m.state_hop.p99);
      loop = fmt("%.0f", m.loop.p50) + "/" + fmt("%.0f", m.loop.p99);
    }
    char line[256];
    std::snprintf(
        line, sizeof line, "%5d %6s %13s %9s %9s %8s %10s %12s %5s %15s %16s\n", r.id,
        r.target < 0 ? "L" : std::to_string(r.target).c_str(),
        r.target < 0
            ? "-"
            : (std::isfinite(m.converged_at_s) ? fmt("%.2f s", m.converged_at_s) : "never").c_str(),
        fmt("%.4f", m.max_error_m).c_str(), fmt("%.4f", m.rms_error_m).c_str(),
        fmt("%.3f", nearest[r.id]).c_str(), rx.c_str(), tx.c_str(), late.c_str(), hop.c_str(),
        loop.c_str());
    table << line;
    robots.push_back(j);
    run.robots.push_back(std::move(m));
  }
  out["robots"] = robots;
  table << notes.str();
  table << "errors are to the true reference (rebuilt from the recording); converged: below "
        << fmt("%.3f", in.converged_band_m) << " m for " << fmt("%.1f", in.converged_hold_s)
        << " s\n";
  table << "closest approach of any two robots: " << fmt("%.3f", overall) << " m over " << steps
        << " steps\n";
  return {out.dump(2), table.str(), std::move(run)};
}

}  // namespace twr::launch
