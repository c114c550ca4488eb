// twr-bench record: what recording costs (docs/recording.md). The same real-time convoy
// (twr-sim --rate R --scenario line --followers N, twr-leader, twr-follower, a headless
// twr-monitor) with the monitor recording (--mcap) and without, interleaved per
// repetition: the monitor's CPU, the recording's size per minute and robot, the world's
// loop latency and the follower's own state hop.

#include "bench/twr_bench/record.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench/twr_bench/convoy_run.hpp"

namespace twr::bench {

using namespace detail;

namespace {

struct RecordRun {
  bool mcap = false;
  int domain = 0;
  std::string error;
  WorldSummary world;
  double monitor_cpu_s = kNaN, monitor_wall_s = kNaN, bytes = kNaN;
  double hop_p50 = kNaN, hop_p99 = kNaN;
  double load = 0;
};

RecordRun run_once(Context& ctx, const RecordOptions& o, bool mcap, int rep) {
  RecordRun r;
  r.mcap = mcap;
  r.domain = ctx.domain();
  r.load = load_average();
  const std::string tag = std::string("record-") + (mcap ? "mcap-" : "plain-") + o.compression +
                          "-rep" + std::to_string(rep) + "-d" + std::to_string(r.domain);
  const std::string json_path = ctx.logs + "/" + tag + ".monitor.json";
  const std::string mcap_path = ctx.logs + "/" + tag + ".mcap";
  const auto dds = dds_args(r.domain);
  ConvoySpec s;
  s.tag = tag;
  s.world = concat(
      {"--rate", num(o.rate_hz), "--scenario", "line", "--followers", std::to_string(o.followers),
       "--duration", num(o.duration_s), "--monitors", "1", "--start-timeout", "30"},
      dds);
  s.leader = concat({"--profile", "circle", "--start-timeout", "30"}, dds);
  s.follower = concat({"--start-timeout", "30"}, dds);
  s.monitor = concat({"--headless", "--until-finished", "--json", json_path}, dds);
  if (mcap)
    s.monitor = concat(s.monitor, {"--mcap", mcap_path, "--mcap-compression", o.compression});
  s.with_monitor = true;
  s.followers = o.followers;
  s.timeout_s = o.duration_s + 60.0;
  s.collision_ok = true;  // robots of the line meeting on the circle: a result, not a failure
  {
    Convoy convoy(ctx, s);
    Child& monitor = convoy.children().back();
    const auto started = SteadyClock::now();
    r.error = convoy.run([&] {
      if (!monitor.running()) return;
      if (const auto cpu = cpu_seconds(monitor.pid())) {
        r.monitor_cpu_s = *cpu;  // the last reading before it exits
        r.monitor_wall_s = seconds_since(started);
      }
    });
    r.world = parse_world_log(read_text(convoy.world().log()));
  }
  if (mcap) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(mcap_path, ec);
    if (!ec) r.bytes = static_cast<double>(size);
    if (!ctx.keep_logs) std::filesystem::remove(mcap_path, ec);
  }
  try {
    std::ifstream in(json_path);
    const nlohmann::json report = nlohmann::json::parse(in);
    for (const auto& robot : report.value("robots", nlohmann::json::array())) {
      if (robot.value("id", -1) != 1) continue;
      r.hop_p50 = json_number(robot, {"own_state_hop", "p50_us"});
      r.hop_p99 = json_number(robot, {"own_state_hop", "p99_us"});
    }
  } catch (const std::exception& e) {
    if (r.error.empty()) r.error = std::string("monitor JSON: ") + e.what();
  }
  return r;
}

}  // namespace

nlohmann::json run_record(Context& ctx, const RecordOptions& o) {
  std::vector<RecordRun> runs;
  for (int rep = 1; rep <= o.reps; ++rep) {
    for (bool mcap : {false, true}) {
      progress("record: rep " + std::to_string(rep) + " of " + std::to_string(o.reps) + ", " +
               (mcap ? "recording (" + o.compression + ")" : std::string("not recording")) +
               " ...");
      runs.push_back(run_once(ctx, o, mcap, rep));
      if (!runs.back().error.empty()) progress("record: " + runs.back().error);
    }
  }
  const int robots = o.followers + 1;
  Table table({"run", "rep", "monitor CPU [%]", "MB/min/robot", "loop p50 [us]", "loop p99 [us]",
               "own hop p50 [us]", "own hop p99 [us]", "late", "load"});
  nlohmann::json jruns = nlohmann::json::array();
  std::map<bool, std::vector<double>> cpu, loop50, loop99, hop50, hop99, mbpm;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RecordRun& r = runs[i];
    const double cpu_pct = r.monitor_cpu_s / r.monitor_wall_s * 100.0;
    const double mb_per_min_robot = r.bytes / 1e6 / (o.duration_s / 60.0) / robots;
    if (r.error.empty()) {
      cpu[r.mcap].push_back(cpu_pct);
      loop50[r.mcap].push_back(r.world.loop_p50_us);
      loop99[r.mcap].push_back(r.world.loop_p99_us);
      hop50[r.mcap].push_back(r.hop_p50);
      hop99[r.mcap].push_back(r.hop_p99);
      if (r.mcap) mbpm[true].push_back(mb_per_min_robot);
    }
    table.row({r.mcap ? "mcap " + o.compression : "no recording",
               std::to_string(i / 2 + 1) + (r.error.empty() ? "" : " (failed)"), fmt(cpu_pct, 1),
               r.mcap ? fmt(mb_per_min_robot, 3) : "-", fmt(r.world.loop_p50_us),
               fmt(r.world.loop_p99_us), fmt(r.hop_p50), fmt(r.hop_p99), fmt(r.world.late),
               fmt(r.load, 2)});
    jruns.push_back({{"mcap", r.mcap},
                     {"domain", r.domain},
                     {"error", r.error},
                     {"monitor_cpu_percent", jnum(cpu_pct)},
                     {"bytes", jnum(r.bytes)},
                     {"mb_per_min_per_robot", r.mcap ? jnum(mb_per_min_robot) : nlohmann::json()},
                     {"loop_p50_us", r.world.loop_p50_us},
                     {"loop_p99_us", r.world.loop_p99_us},
                     {"own_hop_p50_us", jnum(r.hop_p50)},
                     {"own_hop_p99_us", jnum(r.hop_p99)},
                     {"late_steps", r.world.late},
                     {"load", r.load}});
  }
  std::printf("### twr-bench record: %d followers at %g Hz, %g s, %d repetitions, %s chunks\n\n",
              o.followers, o.rate_hz, o.duration_s, o.reps, o.compression.c_str());
  table.print();
  Table summary({"medians", "monitor CPU [%]", "MB/min/robot", "loop p50 [us]", "loop p99 [us]",
                 "own hop p50 [us]", "own hop p99 [us]"});
  nlohmann::json med;
  for (bool m : {false, true}) {
    summary.row({m ? "recording" : "not recording", fmt(median(cpu[m]), 1),
                 m ? fmt(median(mbpm[true]), 3) : "-", fmt(median(loop50[m])),
                 fmt(median(loop99[m])), fmt(median(hop50[m])), fmt(median(hop99[m]))});
    med[m ? "recording" : "not_recording"] = {
        {"monitor_cpu_percent", jnum(median(cpu[m]))},
        {"mb_per_min_per_robot", m ? jnum(median(mbpm[true])) : nlohmann::json()},
        {"loop_p50_us", jnum(median(loop50[m]))},
        {"loop_p99_us", jnum(median(loop99[m]))},
        {"own_hop_p50_us", jnum(median(hop50[m]))},
        {"own_hop_p99_us", jnum(median(hop99[m]))}};
  }
  std::printf("\n");
  summary.print();
  std::printf("\n");
  return {{"followers", o.followers},
          {"rate_hz", o.rate_hz},
          {"duration_s", o.duration_s},
          {"reps", o.reps},
          {"compression", o.compression},
          {"runs", jruns},
          {"median", med}};
}

}  // namespace twr::bench
