// twr-bench scale: convoys of growing size, real time or lockstep, on a circle sized to
// the chain (bench/README.md, docs/scale.md).

#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "bench/twr_bench/convoy.hpp"
#include "bench/twr_bench/scale_plan.hpp"
#include "comm/profiles.hpp"
#include "convoy_run.hpp"
#include "core/defaults.hpp"
#include "core/spacing.hpp"
#include "launch/discovery.hpp"

namespace twr::bench {

using namespace detail;

// ---------------------------------------------------------------- scale

namespace {

constexpr double kSpeed = 1.0;  // the leader's cruise speed [m/s]

struct Usage {
  double cpu_a = kNaN, cpu_b = kNaN, pss_kb = kNaN, threads = kNaN;
  SteadyClock::time_point a_at, b_at;
};

struct Variant {
  std::string name;                // "" (no comparison), "none", "rt-prio", ...
  std::vector<std::string> flags;  // given to every child
  std::vector<std::string> no_data_sharing{};  // QoS profiles whose data-sharing is OFF
};

struct ScaleRun {
  int n = 0, domain = 0, rep = 1;
  Variant variant;
  std::string error, discovery;
  WorldSummary world;
  double radius_m = kNaN;
  double launch_to_first_step_s =
      kNaN;  // before the first spawn -> the world's "matched" line seen
  double closest_m = kNaN, closest_t = kNaN;  // from the world's recording
  int closest_a = -1, closest_b = -1;
  bool collision = false;
  Usage world_use, leader_use, server_use;
  std::vector<Usage> followers;
  std::string load_before, load_after;  // /proc/loadavg
};

double cpu_percent(const Usage& u) {
  const double window = std::chrono::duration<double>(u.b_at - u.a_at).count();
  return window > 0 ? (u.cpu_b - u.cpu_a) / window * 100.0 : kNaN;
}

std::string loadavg_text() {
  std::string t = read_text("/proc/loadavg");
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  return t;
}

double first_load(const std::string& loadavg) {
  try {
    return std::stod(loadavg);
  } catch (const std::exception&) {
    return kNaN;
  }
}

std::optional<double> threads_of(pid_t pid) {
  std::istringstream in(read_text("/proc/" + std::to_string(pid) + "/status"));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Threads:", 0) == 0) return std::stod(line.substr(8));
  }
  return std::nullopt;
}

// SCHED_FIFO at `prio` for every thread of process `pid`; "" or what failed.
std::string make_fifo(pid_t pid, int prio) {
  std::error_code ec;
  int done = 0;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const sched_param param{prio};
    if (sched_setscheduler(static_cast<pid_t>(std::stol(task.path().filename().string())),
                           SCHED_FIFO, &param) != 0) {
      return std::string("sched_setscheduler(SCHED_FIFO ") + std::to_string(prio) +
             ") of the Discovery Server: " + std::strerror(errno);
    }
    ++done;
  }
  return done > 0 ? "" : "the Discovery Server has no threads in /proc";
}

// Nice value `nice` for every thread of process `pid` (threads started later inherit it
// from their creator); "" or what failed.
std::string make_nice(pid_t pid, int nice) {
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const auto tid = static_cast<id_t>(std::stol(task.path().filename().string()));
    if (setpriority(PRIO_PROCESS, tid, nice) != 0) {
      return "setpriority(" + std::to_string(nice) + ") of process " + std::to_string(pid) + ": " +
             std::strerror(errno);
    }
  }
  return "";
}

// The first child of `pid` (the discovery-server script runs fast-discovery-server as one).
std::optional<pid_t> first_child(pid_t pid) {
  std::istringstream in(
      read_text("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children"));
  long c = 0;
  if (in >> c) return static_cast<pid_t>(c);
  return std::nullopt;
}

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

// Closest approach of two robot centres in the world's recording (t,robot,target,x,y,...):
// every pair at every recorded step.
void closest_approach(const std::string& path, ScaleRun& r) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  struct P {
    int id;
    double x, y;
  };
  std::vector<P> step;
  double t_step = kNaN, best = kNaN;
  auto judge = [&] {
    for (std::size_t i = 0; i < step.size(); ++i) {
      for (std::size_t j = i + 1; j < step.size(); ++j) {
        const double d = std::hypot(step[i].x - step[j].x, step[i].y - step[j].y);
        if (!std::isfinite(best) || d < best) {
          best = d;
          r.closest_t = t_step;
          r.closest_a = step[i].id;
          r.closest_b = step[j].id;
        }
      }
    }
    step.clear();
  };
  while (std::getline(in, line)) {
    double f[5];
    std::size_t at = 0;
    bool ok = true;
    for (int k = 0; k < 5 && ok; ++k) {
      const std::size_t comma = line.find(',', at);
      if (comma == std::string::npos) {
        ok = false;
        break;
      }
      try {
        f[k] = std::stod(line.substr(at, comma - at));
      } catch (const std::exception&) {
        ok = false;
      }
      at = comma + 1;
    }
    if (!ok) continue;  // the last row may be cut short
    if (f[0] != t_step) {
      judge();
      t_step = f[0];
    }
    step.push_back({static_cast<int>(f[1]), f[3], f[4]});
  }
  judge();
  r.closest_m = best;
}

bool use_server(const ScaleOptions& o, int n) {
  return o.discovery == "server" ||
         (o.discovery == "auto" &&
          static_cast<std::size_t>(n) > launch::kSimpleDiscoveryMaxFollowers);
}

ScaleRun run_scale_once(Context& ctx, int n, const ScaleOptions& o, const Variant& variant,
                        int rep) {
  ScaleRun r;
  r.n = n;
  r.rep = rep;
  r.variant = variant;
  r.domain = ctx.domain();
  r.load_before = loadavg_text();
  const core::Spacing spacing{};  // the followers' defaults
  r.radius_m = scale_circle_radius(n, spacing.d0, spacing.gap_s, kSpeed, o.duration_s,
                                   core::kDefaultRobotRadius);
  const std::string tag = scale_run_tag(n, variant.name, o.reps, rep, r.domain);
  const auto launched = SteadyClock::now();

  // Discovery: SIMPLE (every process probes max-peers ids) or a Discovery Server the
  // bench runs, as twr-convoy does (launch/discovery.hpp).
  std::optional<Child> server;
  std::vector<std::string> dds;
  if (use_server(o, n)) {
    const int port = launch::free_udp_port();
    server.emplace("discovery-server", launch::discovery_server_child(port).argv,
                   ctx.log_path(tag + ".server"));
    const auto until = SteadyClock::now() + std::chrono::seconds(30);
    while (!launch::udp_port_bound(read_text("/proc/net/udp"), port)) {
      check_interrupt();
      if (!server->running() || SteadyClock::now() > until) {
        r.error = "the Discovery Server did not bind 127.0.0.1:" + std::to_string(port) + " (log " +
                  server->log() + ")";
        r.load_after = loadavg_text();
        return r;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    r.discovery = "server 127.0.0.1:" + std::to_string(port);
    if (o.world_nice) {
      const auto fds = first_child(server->pid());
      const std::string failed =
          fds ? make_nice(*fds, *o.world_nice) : "no fast-discovery-server under the script";
      if (!failed.empty()) {
        r.error = failed;
        r.load_after = loadavg_text();
        return r;
      }
      r.discovery += ", nice " + std::to_string(*o.world_nice);
    }
    if (o.world_rt_prio > 0) {
      const auto fds = first_child(server->pid());
      const std::string failed =
          fds ? make_fifo(*fds, o.world_rt_prio) : "no fast-discovery-server under the script";
      if (!failed.empty()) {
        r.error = failed;
        r.load_after = loadavg_text();
        return r;
      }
      r.discovery += ", FIFO " + std::to_string(o.world_rt_prio);
    }
    dds = concat(dds_args(r.domain), {"--discovery-server", "127.0.0.1:" + std::to_string(port)});
  } else {
    const int max_peers = std::min(120, n + 6);
    r.discovery = "SIMPLE, max-peers " + std::to_string(max_peers);
    dds = dds_args(r.domain, max_peers);
  }
  dds = concat(concat(dds, o.transport), variant.flags);
  if (!o.transport.empty()) r.discovery += ", " + o.transport.back();

  const double start_timeout = o.start_timeout_s.value_or(60.0 + 2.0 * n);
  const std::string timeout = num(start_timeout);
  const std::string record = ctx.logs + "/" + tag + ".world.csv";
  ConvoySpec s;
  s.tag = tag;
  s.world = concat({"--scenario", "line", "--followers", std::to_string(n), "--duration",
                    num(o.duration_s), "--start-timeout", timeout, "--record", record},
                   dds);
  s.world =
      o.lockstep ? concat({"--lockstep"}, s.world) : concat({"--rate", num(o.rate_hz)}, s.world);
  // Lockstep: a robot whose endpoints matched last may see its first state late on a
  // loaded host; it has as long as discovery had (the world's default is 5 s).
  if (o.lockstep) s.world = concat(s.world, {"--silence-timeout", timeout});
  if (o.world_rt_prio > 0)
    s.world = concat(s.world, {"--rt-prio", std::to_string(o.world_rt_prio)});
  s.leader = concat({"--profile", "circle", "--radius", num(r.radius_m), "--speed", num(kSpeed),
                     "--start-timeout", timeout},
                    dds);
  s.follower = concat({"--start-timeout", timeout}, dds);
  s.followers = n;
  // Lockstep: each step is a round trip through every robot, about 0.3 ms a robot on 2 cores.
  const double stepping_s = o.lockstep ? o.duration_s / 0.001 * (n + 1) * 3e-4 : o.duration_s;
  s.timeout_s = o.stagger_s * n + start_timeout + stepping_s + 60.0;
  s.collision_ok = true;
  s.stagger_s = o.stagger_s;
  auto last_progress = SteadyClock::now();
  s.on_follower_started = [&](int i) {
    if (seconds_since(last_progress) > 10.0) {
      progress("scale: N=" + std::to_string(n) + ": " + std::to_string(i) + " followers started");
      last_progress = SteadyClock::now();
    }
  };
  std::string nice_error;
  if (o.world_nice) {
    s.on_world_started = [&](pid_t pid) { nice_error = make_nice(pid, *o.world_nice); };
  }
  r.followers.resize(static_cast<std::size_t>(n));
  {
    const ScopedEnv qos(comm::kProfilesEnvVar,
                        variant.no_data_sharing.empty()
                            ? ""
                            : qos_without_data_sharing(ctx.logs, variant.no_data_sharing));
    Convoy convoy(ctx, s);
    std::optional<SteadyClock::time_point> matched, a_at, b_last;
    const double a_after = o.lockstep ? 0.0 : std::min(1.0, 0.2 * o.duration_s);
    const double b_after = o.lockstep ? 0.2 : std::max(a_after + 0.5, o.duration_s - 1.0);
    auto sample = [&](bool second) {
      const auto now = SteadyClock::now();
      auto take = [&](pid_t pid, Usage& u) {
        const auto cpu = cpu_seconds(pid);
        if (!cpu) return;
        if (!second) {
          u.cpu_a = *cpu;
          u.a_at = now;
        } else {
          u.cpu_b = *cpu;
          u.b_at = now;
        }
        u.pss_kb = pss_kb(pid).value_or(u.pss_kb);
        u.threads = threads_of(pid).value_or(u.threads);
      };
      if (convoy.world().running()) take(convoy.world().pid(), r.world_use);
      if (convoy.leader()->running()) take(convoy.leader()->pid(), r.leader_use);
      if (server && server->running()) {
        if (const auto p = first_child(server->pid())) take(*p, r.server_use);
      }
      auto fs = convoy.followers();
      for (std::size_t i = 0; i < fs.size(); ++i) {
        if (fs[i]->running()) take(fs[i]->pid(), r.followers[i]);
      }
    };
    last_progress = SteadyClock::now();
    r.error = convoy.run([&] {
      if (!matched) {
        if (parse_world_log(read_text(convoy.world().log())).matched_s) {
          matched = SteadyClock::now();
          r.launch_to_first_step_s = seconds_since(launched);
          progress("scale: N=" + std::to_string(n) + ": first step " +
                   fmt(r.launch_to_first_step_s, 1) + " s after launch");
        } else if (seconds_since(last_progress) > 10.0) {
          progress("scale: N=" + std::to_string(n) + ": waiting for discovery, " +
                   fmt(seconds_since(launched), 0) + " s after launch (load " + loadavg_text() +
                   ")");
          last_progress = SteadyClock::now();
        }
        return;
      }
      const double since = seconds_since(*matched);
      if (!a_at && since >= a_after) {
        sample(false);
        a_at = SteadyClock::now();
      }
      // Real time: one sample 1 s before the end; lockstep: every second until the end.
      if (a_at && since >= b_after && (!b_last || (o.lockstep && seconds_since(*b_last) >= 1.0))) {
        if (!b_last || o.lockstep) sample(true);
        b_last = SteadyClock::now();
      }
      if (seconds_since(last_progress) > 10.0) {
        progress("scale: N=" + std::to_string(n) + ": stepping, " + fmt(since, 0) +
                 " s after the first step");
        last_progress = SteadyClock::now();
      }
    });
    r.collision = convoy.collision();
    if (!nice_error.empty() && r.error.empty()) r.error = nice_error;
    r.world = parse_world_log(read_text(convoy.world().log()));
  }
  server.reset();
  r.load_after = loadavg_text();
  closest_approach(record, r);
  if (std::isfinite(r.closest_m) && r.closest_m < 2.0 * core::kDefaultRobotRadius)
    r.collision = true;
  if (!r.world.complete && r.error.empty()) r.error = "the world printed no summary";
  if (!o.lockstep && !std::isfinite(r.world_use.cpu_b) && r.error.empty())
    r.error = "no CPU/PSS samples (run too short?)";
  return r;
}

std::vector<Variant> variants(const ScaleOptions& o) {
  if (!o.modes.empty()) {
    std::vector<Variant> v;
    for (const std::string& m : o.modes) {
      const HopMode h = hop_mode(m);
      if (!h.follower.empty())
        throw std::invalid_argument("scale --modes: '" + m + "' is a follower flag (hop only)");
      v.push_back({m, concat(o.rt, h.all), h.no_data_sharing});
    }
    return v;
  }
  if (!o.knobs) return {{"", o.rt}};
  const std::vector<std::string> prio{"--rt-prio", std::to_string(o.rt_prio)},
      cpus{"--cpus", o.cpus}, lock{"--mlockall"};
  return {{"none", {}},
          {"rt-prio " + std::to_string(o.rt_prio), prio},
          {"cpus " + o.cpus, cpus},
          {"mlockall", lock},
          {"all three", concat(concat(prio, cpus), lock)}};
}

}  // namespace

nlohmann::json run_scale(Context& ctx, const ScaleOptions& o) {
  std::vector<ScaleRun> runs;
  const std::vector<Variant> vs = variants(o);
  const std::size_t total = o.sizes.size() * vs.size() * static_cast<std::size_t>(o.reps);
  const std::string mode = o.lockstep ? "lockstep" : rate_name(o.rate_hz);
  for (int rep = 1; rep <= o.reps; ++rep) {
    for (std::size_t i = 0; i < o.sizes.size(); ++i) {
      for (const Variant& v : vs) {
        const int n = o.sizes[i];
        progress("scale: N=" + std::to_string(n) + (v.name.empty() ? "" : ", " + v.name) + ", " +
                 std::to_string(runs.size() + 1) + " of " + std::to_string(total) + " (" +
                 std::to_string(n + 2) + " processes, " + num(o.duration_s) + " s of sim time, " +
                 mode + "; load " + loadavg_text() + ") ...");
        runs.push_back(run_scale_once(ctx, n, o, v, rep));
        const ScaleRun& r = runs.back();
        progress("scale: N=" + std::to_string(n) + ": " + (r.error.empty() ? "done" : r.error) +
                 (r.collision ? " (COLLISION)" : "") + "; load " + r.load_after);
      }
    }
  }
  Table t({"followers", "knobs", "discovery", "launch to 1st step [s]", "steps", "steps/s",
           "loop p50 [us]", "p99 [us]", "late steps", "late %", "follower CPU mean/max [%]",
           "follower PSS mean/max [MB]", "threads/follower", "world CPU [%] / PSS [MB]",
           "server CPU [%]", "circle [m]", "closest [m]", "load before/after"});
  nlohmann::json jruns = nlohmann::json::array();
  std::map<std::pair<int, int>, const ScaleRun*> baseline;  // (n, rep)
  nlohmann::json targets = nlohmann::json::array();
  for (const ScaleRun& r : runs) {
    std::vector<double> cpu, pss, thr;
    for (const Usage& u : r.followers) {
      cpu.push_back(cpu_percent(u));
      pss.push_back(u.pss_kb / 1024.0);
      thr.push_back(u.threads);
    }
    const Agg c = aggregate(cpu), p = aggregate(pss), th = aggregate(thr);
    const double robot_steps = r.world.steps * (r.n + 1);
    const double late_pct =
        !o.lockstep && robot_steps > 0 ? r.world.late / robot_steps * 100.0 : kNaN;
    const double wcpu = cpu_percent(r.world_use), lcpu = cpu_percent(r.leader_use),
                 scpu = cpu_percent(r.server_use);
    std::string line = std::to_string(r.n);
    if (!r.error.empty()) line += " (failed: " + r.error.substr(0, 60) + ")";
    if (r.collision) line += " (COLLISION)";
    t.row({line, r.variant.name.empty() ? "-" : r.variant.name, r.discovery,
           fmt(r.launch_to_first_step_s, 2), fmt(r.world.steps), fmt(r.world.steps_per_s),
           r.world.complete ? fmt(r.world.loop_p50_us) : "-",
           r.world.complete ? fmt(r.world.loop_p99_us) : "-", o.lockstep ? "-" : fmt(r.world.late),
           fmt(late_pct, 3), fmt(c.mean, 2) + "/" + fmt(c.max, 2),
           fmt(p.mean, 1) + "/" + fmt(p.max, 1), fmt(th.mean, 1),
           fmt(wcpu, 1) + " / " + fmt(r.world_use.pss_kb / 1024.0, 1), fmt(scpu, 1),
           fmt(r.radius_m, 1), fmt(r.closest_m, 3),
           fmt(first_load(r.load_before), 2) + "/" + fmt(first_load(r.load_after), 2)});
    nlohmann::json fj = nlohmann::json::array();
    for (std::size_t i = 0; i < r.followers.size(); ++i) {
      fj.push_back({{"id", i + 1},
                    {"cpu_percent", jnum(cpu[i])},
                    {"pss_mb", jnum(pss[i])},
                    {"threads", jnum(thr[i])}});
    }
    jruns.push_back({{"followers", r.n},
                     {"knobs", r.variant.name},
                     {"knob_flags", r.variant.flags},
                     {"lockstep", o.lockstep},
                     {"domain", r.domain},
                     {"discovery", r.discovery},
                     {"error", r.error},
                     {"collision", r.collision},
                     {"circle_radius_m", jnum(r.radius_m)},
                     {"closest_approach",
                      {{"m", jnum(r.closest_m)},
                       {"t_s", jnum(r.closest_t)},
                       {"robots", {r.closest_a, r.closest_b}}}},
                     {"loadavg_before", r.load_before},
                     {"loadavg_after", r.load_after},
                     {"launch_to_first_step_s", jnum(r.launch_to_first_step_s)},
                     {"matched_s", jnum(r.world.matched_s.value_or(kNaN))},
                     {"steps", r.world.steps},
                     {"wall_s", r.world.wall_s},
                     {"steps_per_s", r.world.steps_per_s},
                     {"loop_p50_us", r.world.loop_p50_us},
                     {"step_p50_us", jnum(r.world.step_p50_us)},
                     {"step_p99_us", jnum(r.world.step_p99_us)},
                     {"loop_p99_us", r.world.loop_p99_us},
                     {"loop_max_us", r.world.loop_max_us},
                     {"late_steps", r.world.late},
                     {"robot_steps", robot_steps},
                     {"late_percent", jnum(late_pct)},
                     {"overruns", r.world.overruns},
                     {"worst_late_us", r.world.worst_us},
                     {"follower_cpu_percent", {{"mean", jnum(c.mean)}, {"max", jnum(c.max)}}},
                     {"follower_pss_mb", {{"mean", jnum(p.mean)}, {"max", jnum(p.max)}}},
                     {"follower_threads", {{"mean", jnum(th.mean)}, {"max", jnum(th.max)}}},
                     {"world_cpu_percent", jnum(wcpu)},
                     {"world_pss_mb", jnum(r.world_use.pss_kb / 1024.0)},
                     {"world_threads", jnum(r.world_use.threads)},
                     {"leader_cpu_percent", jnum(lcpu)},
                     {"leader_pss_mb", jnum(r.leader_use.pss_kb / 1024.0)},
                     {"server_cpu_percent", jnum(scpu)},
                     {"server_pss_mb", jnum(r.server_use.pss_kb / 1024.0)},
                     {"per_follower", fj}});
    if (r.variant.name == vs.front().name) baseline[{r.n, r.rep}] = &r;
    if (o.lockstep || r.variant.name != vs.front().name) continue;
    if (r.n == 16 && o.rate_hz == 100.0) {
      const bool ok = r.error.empty() && r.world.loop_p99_us < 500.0;
      targets.push_back({{"target", "loop p99 < 0.5 ms with 16 followers at 100 Hz"},
                         {"value_us", r.world.loop_p99_us},
                         {"met", ok}});
    }
    if (r.n == 100) {
      const bool ok_miss = r.error.empty() && late_pct < 0.1;
      const bool ok_cpu = r.error.empty() && c.max < 1.0;
      const bool ok_pss = r.error.empty() && p.max < 20.0;
      targets.push_back({{"target", "100 followers: late steps < 0.1 %"},
                         {"value_percent", jnum(late_pct)},
                         {"met", ok_miss}});
      targets.push_back({{"target", "100 followers: < 1 % of a core each"},
                         {"mean", jnum(c.mean)},
                         {"max", jnum(c.max)},
                         {"met", ok_cpu}});
      targets.push_back({{"target", "100 followers: < 20 MB PSS each"},
                         {"mean", jnum(p.mean)},
                         {"max", jnum(p.max)},
                         {"met", ok_pss}});
    }
  }
  for (const auto& tj : targets) {
    std::printf("target: %s: %s\n", tj["target"].get<std::string>().c_str(),
                tj["met"].get<bool>() ? "met" : "MISSED");
  }
  std::printf(
      "\nscale: %s convoys, %g s of sim time each, the leader on a circle sized to the chain "
      "(twr-bench scale_plan.hpp); launch to 1st step = before the first spawn -> the world's "
      "\"every endpoint matched\" line (50 ms polls); loop = world publishes state k -> receives "
      "the "
      "command answering k; late %% = late steps / robot-steps; CPU over the stepping phase "
      "(utime+stime / wall), PSS (smaps_rollup) and threads near the end; closest = closest "
      "approach "
      "of two robot centres in the world's recording (a collision below %.2f m); load = 1-min load "
      "average (/proc/loadavg) before/after the run\n\n",
      mode.c_str(), o.duration_s, 2.0 * core::kDefaultRobotRadius);
  t.print();
  nlohmann::json ratios = nlohmann::json::array();
  if (vs.size() > 1) {
    const std::string& base = vs.front().name;
    Table k({"followers", "rep", "knobs", "loop p50 [us]", "p99 [us]", "late %", "p50 / " + base,
             "p99 / " + base, "step p50 / p99 [us]", "step p50 / " + base, "world threads",
             "load before/after"});
    for (const ScaleRun& r : runs) {
      const ScaleRun* b = baseline.count({r.n, r.rep}) ? baseline[{r.n, r.rep}] : nullptr;
      const double robot_steps = r.world.steps * (r.n + 1);
      const double late_pct = robot_steps > 0 ? r.world.late / robot_steps * 100.0 : kNaN;
      const double r50 =
          b && b->world.loop_p50_us > 0 ? r.world.loop_p50_us / b->world.loop_p50_us : kNaN;
      const double r99 =
          b && b->world.loop_p99_us > 0 ? r.world.loop_p99_us / b->world.loop_p99_us : kNaN;
      const double s50 =
          b && b->world.step_p50_us > 0 ? r.world.step_p50_us / b->world.step_p50_us : kNaN;
      k.row({std::to_string(r.n) + (r.error.empty() ? "" : " (failed)"), std::to_string(r.rep),
             r.variant.name, fmt(r.world.loop_p50_us), fmt(r.world.loop_p99_us), fmt(late_pct, 3),
             fmt(r50, 2), fmt(r99, 2), fmt(r.world.step_p50_us) + " / " + fmt(r.world.step_p99_us),
             fmt(s50, 2), fmt(r.world_use.threads),
             fmt(first_load(r.load_before), 2) + "/" + fmt(first_load(r.load_after), 2)});
      ratios.push_back({{"followers", r.n},
                        {"rep", r.rep},
                        {"world_threads", jnum(r.world_use.threads)},
                        {"knobs", r.variant.name},
                        {"p50_ratio", jnum(r50)},
                        {"p99_ratio", jnum(r99)},
                        {"step_p50_ratio", jnum(s50)},
                        {"late_percent", jnum(late_pct)}});
    }
    std::printf("%s: the same convoy in each of %zu variants, interleaved in this run\n\n",
                o.knobs ? "knobs" : "modes", vs.size());
    k.print();
  }
  return {{"rate_hz", o.rate_hz},     {"lockstep", o.lockstep},   {"duration_s", o.duration_s},
          {"stagger_s", o.stagger_s}, {"discovery", o.discovery}, {"runs", jruns},
          {"knob_ratios", ratios},    {"targets", targets}};
}

}  // namespace twr::bench
