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

#include "comm/profiles.hpp"
#include "convoy_run.hpp"

namespace twr::bench {
using namespace detail;

WorldSummary parse_world_log(const std::string& text) {
  WorldSummary w;
  std::smatch m;
  static const std::regex matched(R"(every endpoint matched after ([0-9.]+) s)");
  if (std::regex_search(text, m, matched)) w.matched_s = std::stod(m[1]);
  static const std::regex steps(R"(twr-sim: ([0-9]+) steps in ([0-9.]+) s: ([0-9]+) steps/s)");
  if (std::regex_search(text, m, steps)) {
    w.complete = true;
    w.steps = std::stod(m[1]);
    w.wall_s = std::stod(m[2]);
    w.steps_per_s = std::stod(m[3]);
  }
  static const std::regex late(R"(, ([0-9]+) late steps \()");
  if (std::regex_search(text, m, late)) w.late = std::stod(m[1]);
  static const std::regex over(R"(([0-9]+) overruns \(worst ([0-9]+) us late\), ([0-9]+) braked)");
  if (std::regex_search(text, m, over)) {
    w.overruns = std::stod(m[1]);
    w.worst_us = std::stod(m[2]);
    w.braked = std::stod(m[3]);
  }
  static const std::regex loop(R"(loop latency .* p50 ([0-9]+) us, p99 ([0-9]+) us, max ([0-9]+) us)");
  if (std::regex_search(text, m, loop)) {
    w.loop_p50_us = std::stod(m[1]);
    w.loop_p99_us = std::stod(m[2]);
    w.loop_max_us = std::stod(m[3]);
  }
  static const std::regex step(R"(step loop \(.*\) p50 ([0-9]+) us, p99 ([0-9]+) us)");
  if (std::regex_search(text, m, step)) {
    w.step_p50_us = std::stod(m[1]);
    w.step_p99_us = std::stod(m[2]);
  }
  static const std::regex cmd_hop(R"(command hop \(robot write -> world has it\) p50 ([0-9]+))");
  if (std::regex_search(text, m, cmd_hop)) w.cmd_hop_p50_us = std::stod(m[1]);
  return w;
}

// ---------------------------------------------------------------- floor (standalone)

nlohmann::json run_floor_command(Context& ctx, const FloorOptions& o) {
  std::vector<FloorResult> rows;
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < o.rates.size(); ++i) {
    const double rate = o.rates[i];
    const int samples = o.samples > 0 ? o.samples : static_cast<int>(rate * (ctx.quick ? 3.0 : 10.0));
    progress("floor: " + rate_name(rate) + ", " + std::to_string(samples) + " samples, " +
             std::to_string(i + 1) + " of " + std::to_string(o.rates.size()) + " ...");
    rows.push_back(run_floor(ctx, rate, samples));
    out.push_back(to_json(rows.back()));
  }
  print_floor(rows);
  return out;
}

// ---------------------------------------------------------------- hop

HopMode hop_mode(const std::string& name) {
  if (name == "default") return {name, {}, {}};
  if (name == "thread") return {name, {}, {"--executor", "thread"}};
  if (name == "shm") return {name, {"--transport", "shm"}, {}};
  if (name == "udp") return {name, {"--transport", "udp-loopback"}, {}};
  if (name == "cmd-shm") return {name, {}, {}, {"cmd"}};
  if (name == "state-shm") return {name, {}, {}, {"state"}};
  if (name == "batch") return {name, {"--state-batch"}, {}};
  throw std::invalid_argument(
      "--modes: unknown mode '" + name +
      "' (expected default, thread, shm, udp, cmd-shm, state-shm or batch)");
}

HopRun run_hop_once(Context& ctx, double rate, double duration, int rep,
                    const std::vector<std::string>& extra, const std::string& mode,
                    const std::vector<std::string>& follower_extra, const std::string& qos_file) {
  HopRun r;
  r.rate = rate;
  r.domain = ctx.domain();
  r.load = load_average();
  const std::string tag = "hop-" + (mode.empty() ? "" : mode + "-") +
                          std::to_string(static_cast<int>(rate)) + "hz-rep" + std::to_string(rep) +
                          "-d" + std::to_string(r.domain);
  const std::string json_path = ctx.logs + "/" + tag + ".monitor.json";
  const auto dds = concat(dds_args(r.domain), extra);
  ConvoySpec s;
  s.tag = tag;
  s.world = concat({"--rate", num(rate), "--scenario", "line", "--followers", "1", "--duration",
                    num(duration), "--monitors", "1", "--start-timeout", "30"},
                   dds);
  s.leader = concat({"--profile", "circle", "--start-timeout", "30"}, dds);
  s.follower = concat(concat({"--start-timeout", "30"}, dds), follower_extra);
  s.monitor = concat({"--headless", "--until-finished", "--json", json_path}, dds);
  s.with_monitor = true;
  s.followers = 1;
  s.timeout_s = duration + 60.0;
  {
    const ScopedEnv qos(comm::kProfilesEnvVar, qos_file);
    Convoy convoy(ctx, s);
    r.error = convoy.run();
    r.world = parse_world_log(read_text(convoy.world().log()));
    r.loop_p50 = r.world.loop_p50_us;
    r.cmd_p50 = r.world.cmd_hop_p50_us;
    double cpu = 0;
    for (Child& c : convoy.children()) cpu += c.cpu_s().value_or(kUnset);
    r.cpu_s = cpu;
  }
  if (!r.world.complete && r.error.empty()) r.error = "the world printed no summary";
  nlohmann::json report;
  try {
    std::ifstream in(json_path);
    report = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    if (r.error.empty()) r.error = std::string("monitor JSON: ") + e.what();
    return r;
  }
  for (const auto& robot : report.value("robots", nlohmann::json::array())) {
    if (robot.value("id", -1) != 1) continue;
    r.hop_p50 = json_number(robot, {"own_state_hop", "p50_us"});
    r.hop_p99 = json_number(robot, {"own_state_hop", "p99_us"});
    r.hop_max = json_number(robot, {"own_state_hop", "max_us"});
    r.jitter_sd = json_number(robot, {"own_jitter_us", "stddev"});
    r.jitter_p99_p50 = json_number(robot, {"own_jitter_us", "p99_minus_p50"});
    r.mon_n = json_number(robot, {"state_hop", "n"});
    r.mon_p50 = json_number(robot, {"state_hop", "p50_us"});
    r.mon_p90 = json_number(robot, {"state_hop", "p90_us"});
    r.mon_p99 = json_number(robot, {"state_hop", "p99_us"});
    r.mon_p999 = json_number(robot, {"state_hop", "p999_us"});
    r.mon_max = json_number(robot, {"state_hop", "max_us"});
  }
  if (!std::isfinite(r.hop_p50) && r.error.empty()) r.error = "no follower status in the monitor's report";
  return r;
}

namespace {

nlohmann::json to_json(const HopRun& r) {
  return {
      {"rate_hz", r.rate},
      {"domain", r.domain},
      {"load", r.load},
      {"error", r.error},
      {"own_state_hop",
       {{"p50_us", jnum(r.hop_p50)}, {"p99_us", jnum(r.hop_p99)}, {"max_us", jnum(r.hop_max)}}},
      {"own_jitter_us", {{"stddev", jnum(r.jitter_sd)}, {"p99_minus_p50", jnum(r.jitter_p99_p50)}}},
      {"monitor_state_hop",
       {{"n", jnum(r.mon_n)},
        {"p50_us", jnum(r.mon_p50)},
        {"p90_us", jnum(r.mon_p90)},
        {"p99_us", jnum(r.mon_p99)},
        {"p999_us", jnum(r.mon_p999)},
        {"max_us", jnum(r.mon_max)}}},
      {"world",
       {{"steps", r.world.steps},
        {"cmd_hop_p50_us", jnum(r.world.cmd_hop_p50_us)},
        {"late_steps", r.world.late},
        {"overruns", r.world.overruns},
        {"worst_late_us", r.world.worst_us},
        {"loop_p50_us", r.world.loop_p50_us},
        {"loop_p99_us", r.world.loop_p99_us},
        {"loop_max_us", r.world.loop_max_us},
        {"matched_s", jnum(r.world.matched_s.value_or(kNaN))}}}};
}

}  // namespace

nlohmann::json run_hop(Context& ctx, const HopOptions& o) {
  // hops[rate][mode][rep]; one floor per rate and repetition, right after its modes.
  std::map<int, std::vector<std::vector<HopRun>>> hops;
  std::map<int, std::vector<FloorResult>> floors;
  const std::size_t nm = o.modes.size();
  std::vector<std::string> qos_files;
  for (const HopMode& m : o.modes)
    qos_files.push_back(
        m.no_data_sharing.empty() ? "" : qos_without_data_sharing(ctx.logs, m.no_data_sharing));
  const int total = o.reps * static_cast<int>(o.rates.size() * nm);
  int done = 0;
  for (int rep = 1; rep <= o.reps; ++rep) {
    for (int rate : o.rates) {
      hops[rate].resize(nm);
      for (std::size_t m = 0; m < nm; ++m) {
        const HopMode& mode = o.modes[m];
        ++done;
        const std::string where = rate_name(rate) + (nm > 1 ? ", " + mode.name : "") + ", rep " +
                                  std::to_string(rep) + " of " + std::to_string(o.reps) + " (" +
                                  std::to_string(done) + " of " + std::to_string(total) + ")";
        progress("hop: " + where + ": convoy (world + leader + 1 follower + monitor) ...");
        hops[rate][m].push_back(run_hop_once(ctx, rate, o.duration_s, rep, mode.all,
                                             nm > 1 ? mode.name : "", mode.follower, qos_files[m]));
        if (!hops[rate][m].back().error.empty())
          progress("hop: " + where + ": " + hops[rate][m].back().error);
      }
      progress("hop: " + rate_name(rate) + ", rep " + std::to_string(rep) + ": floor ...");
      const int samples = static_cast<int>(std::lround(rate * o.duration_s));
      floors[rate].push_back(run_floor(ctx, rate, samples));
    }
  }
  nlohmann::json out;
  out["reps"] = o.reps;
  out["duration_s"] = o.duration_s;
  out["targets"] = {{"p50_ratio_max", 1.1}, {"p99_ratio_max", 1.5}};
  nlohmann::json per_rate = nlohmann::json::array();
  Table runs({"rate",
              "mode",
              "rep",
              "own hop p50 [us]",
              "p99",
              "max",
              "jitter sd",
              "jitter p99-p50",
              "monitor hop p50/p90/p99/p99.9",
              "floor p50 [us]",
              "p90",
              "p99",
              "p99.9",
              "max",
              "floor jitter sd",
              "p99-p50",
              "loop p50/p99 [us]",
              "cmd hop p50",
              "late",
              "overruns",
              "load"});
  Table summary({"rate", "mode", "runs ok", "own hop p50 [us]", "floor p50 [us]", "ratio p50",
                 "target p50", "own hop p99 [us]", "floor p99 [us]", "ratio p99", "target p99",
                 "monitor hop p50", "loop p50", "cmd hop p50", "p50 / " + o.modes[0].name,
                 "loop p50 / " + o.modes[0].name});
  // The median over repetitions of mode / baseline, each pair from one repetition.
  const auto paired = [&](int rate, std::size_t m, double HopRun::*field) {
    std::vector<double> r;
    for (std::size_t i = 0; i < hops[rate][m].size(); ++i) {
      const HopRun& a = hops[rate][m][i];
      const HopRun& b = hops[rate][0][i];
      if (a.error.empty() && b.error.empty() && b.*field > 0) r.push_back(a.*field / b.*field);
    }
    return median(r);
  };
  for (int rate : o.rates) {
    std::vector<double> fp50, fp99;
    nlohmann::json jf = nlohmann::json::array();
    for (const FloorResult& f : floors[rate]) {
      fp50.push_back(f.p50_us);
      fp99.push_back(f.p99_us);
      jf.push_back(to_json(f));
    }
    const double mf50 = median(fp50), mf99 = median(fp99);
    nlohmann::json jm = nlohmann::json::array();
    for (std::size_t m = 0; m < nm; ++m) {
      std::vector<double> hp50, hp99, mon50, loop50, cmd50;
      nlohmann::json jr = nlohmann::json::array();
      for (std::size_t i = 0; i < hops[rate][m].size(); ++i) {
        const HopRun& h = hops[rate][m][i];
        const FloorResult& f = floors[rate][i];
        if (h.error.empty()) {
          hp50.push_back(h.hop_p50);
          hp99.push_back(h.hop_p99);
          mon50.push_back(h.mon_p50);
          loop50.push_back(h.world.loop_p50_us);
          cmd50.push_back(h.world.cmd_hop_p50_us);
        }
        jr.push_back(to_json(h));
        runs.row(
            {rate_name(rate),
             o.modes[m].name,
             std::to_string(i + 1) + (h.error.empty() ? "" : " (failed)"),
             fmt(h.hop_p50),
             fmt(h.hop_p99),
             fmt(h.hop_max),
             fmt(h.jitter_sd, 1),
             fmt(h.jitter_p99_p50),
             fmt(h.mon_p50) + "/" + fmt(h.mon_p90) + "/" + fmt(h.mon_p99) + "/" + fmt(h.mon_p999),
             fmt(f.p50_us),
             fmt(f.p90_us),
             fmt(f.p99_us),
             fmt(f.p999_us),
             fmt(f.max_us),
             fmt(f.jitter_sd_us, 1),
             fmt(f.jitter_p99_p50_us),
             fmt(h.world.loop_p50_us) + "/" + fmt(h.world.loop_p99_us),
             fmt(h.world.cmd_hop_p50_us),
             fmt(h.world.late),
             fmt(h.world.overruns),
             fmt(h.load, 2)});
      }
      const double mh50 = median(hp50), mh99 = median(hp99);
      const double r50 = mh50 / mf50, r99 = mh99 / mf99;
      const bool ok50 = r50 <= 1.1, ok99 = r99 <= 1.5;
      const double vs50 = paired(rate, m, &HopRun::hop_p50);
      const double vsloop = paired(rate, m, &HopRun::loop_p50);
      summary.row({rate_name(rate), o.modes[m].name,
                   std::to_string(hp50.size()) + " of " + std::to_string(hops[rate][m].size()),
                   fmt(mh50), fmt(mf50), fmt(r50, 2),
                   std::string("<= 1.1: ") + (ok50 ? "met" : "MISSED"), fmt(mh99), fmt(mf99),
                   fmt(r99, 2), std::string("<= 1.5: ") + (ok99 ? "met" : "MISSED"),
                   fmt(median(mon50)), fmt(median(loop50)), fmt(median(cmd50)), fmt(vs50, 2),
                   fmt(vsloop, 2)});
      jm.push_back({{"mode", o.modes[m].name},
                    {"median",
                     {{"own_hop_p50_us", jnum(mh50)},
                      {"own_hop_p99_us", jnum(mh99)},
                      {"monitor_hop_p50_us", jnum(median(mon50))},
                      {"loop_p50_us", jnum(median(loop50))},
                      {"cmd_hop_p50_us", jnum(median(cmd50))}}},
                    {"ratio_p50", jnum(r50)},
                    {"ratio_p99", jnum(r99)},
                    {"p50_vs_first_mode", jnum(vs50)},
                    {"loop_p50_vs_first_mode", jnum(vsloop)},
                    {"p50_target_met", ok50},
                    {"p99_target_met", ok99},
                    {"runs", jr}});
    }
    nlohmann::json entry{{"rate_hz", rate},
                         {"floor_median", {{"p50_us", jnum(mf50)}, {"p99_us", jnum(mf99)}}},
                         {"floors", jf},
                         {"modes", jm}};
    // One mode: its figures at the top level too, as before modes existed.
    if (nm == 1) {
      for (const char* k :
           {"median", "ratio_p50", "ratio_p99", "p50_target_met", "p99_target_met", "runs"})
        entry[k] = jm[0][k];
      entry["median"]["floor_p50_us"] = jnum(mf50);
      entry["median"]["floor_p99_us"] = jnum(mf99);
    }
    per_rate.push_back(entry);
  }
  out["rates"] = per_rate;
  std::printf(
      "hop: the follower's own state hop (world stamps state k just before write() -> the "
      "follower's listener callback; from its TrackerStatus: p50/p99/max only) against the "
      "floor at the same rate, interleaved, %d rep(s), %g s each; loop = the world's state "
      "k published -> the command answering it, cmd hop = a robot's write -> the world "
      "has it (both robots)\n\n",
      o.reps, o.duration_s);
  runs.print();
  std::printf(
      "hop: medians over repetitions; targets: p50 within 1.1x and p99 within 1.5x of the "
      "floor; x / %s = the median over repetitions of the ratio within one repetition\n\n",
      o.modes[0].name.c_str());
  summary.print();
  return out;
}

nlohmann::json run_lockstep(Context& ctx, const LockstepOptions& o) {
  Table t({"convoy", "processes", "steps", "steps/s (median)", "min", "max", "runs"});
  nlohmann::json out = nlohmann::json::array();
  const int total = o.reps * static_cast<int>(o.followers.size());
  int done = 0;
  char dur[32];
  std::snprintf(dur, sizeof dur, "%.3f", o.steps / 1000.0);
  for (int f : o.followers) {
    std::vector<double> rates;
    nlohmann::json jr = nlohmann::json::array();
    for (int rep = 1; rep <= o.reps; ++rep) {
      ++done;
      progress("lockstep: " + std::to_string(f + 1) + " robots, rep " + std::to_string(rep) + " of " +
               std::to_string(o.reps) + " (" + std::to_string(done) + " of " + std::to_string(total) + ") ...");
      const int domain = ctx.domain();
      const auto dds = dds_args(domain);
      ConvoySpec s;
      s.tag = "lockstep-" + std::to_string(f + 1) + "robots-rep" + std::to_string(rep) + "-d" + std::to_string(domain);
      s.world = concat({"--lockstep", "--scenario", "line", "--followers", std::to_string(f), "--duration", dur,
                        "--start-timeout", "60"}, dds);
      s.leader = concat({"--profile", "circle", "--radius", "5", "--start-timeout", "60"}, dds);
      s.follower = concat({"--start-timeout", "60"}, dds);
      s.followers = f;
      s.timeout_s = 180.0;
      s.collision_ok = true;  // steps/s stay valid
      std::string error;
      WorldSummary w;
      {
        Convoy convoy(ctx, s);
        error = convoy.run();
        w = parse_world_log(read_text(convoy.world().log()));
      }
      if (!w.complete && error.empty()) error = "the world printed no summary";
      if (!error.empty()) progress("lockstep: " + error);
      else rates.push_back(w.steps_per_s);
      jr.push_back({{"domain", domain}, {"error", error}, {"steps", w.steps}, {"wall_s", w.wall_s},
                    {"steps_per_s", w.steps_per_s}, {"matched_s", jnum(w.matched_s.value_or(kNaN))},
                    {"load", load_average()}});
    }
    const double med = median(rates);
    const auto [mn, mx] = rates.empty() ? std::pair{kNaN, kNaN}
                                        : std::pair{*std::min_element(rates.begin(), rates.end()),
                                                    *std::max_element(rates.begin(), rates.end())};
    t.row({f == 1 ? "leader + 1 follower" : std::to_string(f + 1) + " robots", std::to_string(f + 2),
           std::to_string(o.steps), fmt(med), fmt(mn), fmt(mx),
           std::to_string(rates.size()) + " of " + std::to_string(o.reps)});
    nlohmann::json entry{{"followers", f}, {"robots", f + 1}, {"processes", f + 2}, {"steps", o.steps},
                         {"steps_per_s_median", jnum(med)}, {"min", jnum(mn)}, {"max", jnum(mx)}, {"runs", jr}};
    if (f == 1) entry["target_10k_met"] = std::isfinite(med) && med >= 10000.0;
    out.push_back(entry);
  }
  std::printf("lockstep: steps/s of twr-sim --lockstep (dt 1 ms), every robot its own process\n\n");
  t.print();
  for (const auto& e : out) {
    if (e["followers"] == 1) {
      std::printf("target: >= 10000 steps/s with leader + 1 follower: %s: %s\n\n",
                  fmt(json_number(e, {"steps_per_s_median"})).c_str(),
                  e.value("target_10k_met", false) ? "met" : "MISSED");
    }
  }
  return out;
}

}  // namespace twr::bench
