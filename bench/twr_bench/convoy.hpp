// convoy.hpp: benchmarks of whole convoys (twr-sim, twr-leader, twr-follower and
// twr-monitor as separate processes): own state hop against the floor, scaling with
// the number of followers, and lockstep speed.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/twr_bench/common.hpp"
#include "bench/twr_bench/floor.hpp"

namespace twr::bench {

// What the world prints at the end of a run (sim_world/sim_main.cpp).
struct WorldSummary {
  std::optional<double> matched_s;  // "every endpoint matched after X s"
  bool complete = false;            // the "N steps in X s" line was there
  double steps = 0, wall_s = 0, steps_per_s = 0;
  double late = 0, overruns = 0, worst_us = 0, braked = 0;
  double loop_p50_us = 0, loop_p99_us = 0, loop_max_us = 0;
  double cmd_hop_p50_us = std::numeric_limits<double>::quiet_NaN();  // robot write -> world
  // The step's first state write -> the command (the loop starts at each robot's own state).
  double step_p50_us = std::numeric_limits<double>::quiet_NaN(), step_p99_us = step_p50_us;
};
WorldSummary parse_world_log(const std::string& text);

// ---- hop ----
inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();  // not measured
// One convoy run of the hop benchmark (world at `rate`, leader, 1 follower, monitor).
struct HopRun {
  double rate = 0;
  int domain = 0;
  std::string error;
  WorldSummary world;
  double hop_p50 = kUnset, hop_p99 = kUnset, hop_max = kUnset;  // the follower's own status
  double jitter_sd = kUnset, jitter_p99_p50 = kUnset;           // the follower's own status
  double mon_n = kUnset, mon_p50 = kUnset, mon_p90 = kUnset, mon_p99 = kUnset, mon_p999 = kUnset,
         mon_max = kUnset;
  double load = 0;
  double cpu_s = kUnset;  // user + system CPU of every process of the convoy [s]
  double loop_p50 = kUnset, cmd_p50 = kUnset;  // world.loop_p50_us, world.cmd_hop_p50_us
};
// `extra` DDS flags go to every process, `follower_extra` to the follower alone; `mode`
// names the run in its log files.
HopRun run_hop_once(Context& ctx, double rate, double duration, int rep,
                    const std::vector<std::string>& extra = {}, const std::string& mode = "",
                    const std::vector<std::string>& follower_extra = {},
                    const std::string& qos_file = "");

// One way to run the hop convoy, compared with the others in one invocation.
struct HopMode {
  std::string name;
  std::vector<std::string> all;                // flags for every process
  std::vector<std::string> follower;           // flags for the follower alone
  std::vector<std::string> no_data_sharing{};  // QoS profiles whose data-sharing is OFF
};
// The named modes: default, thread (--executor thread), shm, udp (--transport), cmd-shm,
// state-shm (data-sharing OFF on that profile: the SHM transport carries it), batch
// (--state-batch: one twr/world/states sample per step for every robot); throws
// std::invalid_argument naming an unknown one.
HopMode hop_mode(const std::string& name);

struct HopOptions {
  std::vector<int> rates{100, 1000};
  int reps = 5;
  double duration_s = 8.0;  // sim time per convoy run; the floor sends as many samples
  // Interleaved per repetition and rate (A/B in one invocation); the first is the baseline.
  std::vector<HopMode> modes{{"default", {}, {}}};
};
nlohmann::json run_hop(Context& ctx, const HopOptions& o);

// ---- scale ----
struct ScaleOptions {
  std::vector<int> sizes{1, 4, 16, 32, 64, 100};
  double rate_hz = 100.0;
  double duration_s = 10.0;
  bool lockstep = false;                  // the world steps once every robot answered
  std::string discovery = "auto";         // auto (server above 40 followers) | simple | server
  double stagger_s = 0.0;                 // between follower starts
  std::optional<double> start_timeout_s;  // every child's --start-timeout (default 60 + 2 N)
  std::vector<std::string> rt;            // --rt-prio / --cpus / --mlockall for every child
  std::vector<std::string> transport;     // --transport T for every child (empty: theirs)
  // Compare, per size and in one invocation: no knob, each of rt_prio, cpus and mlockall
  // alone, and all three.
  bool knobs = false;
  int rt_prio = 50;
  // > 0: the world (--rt-prio) and the Discovery Server (every thread) run SCHED_FIFO at
  // this priority, ahead of the followers.
  int world_rt_prio = 0;
  // Set: the world and the Discovery Server (every thread) run at this nice value.
  std::optional<int> world_nice;
  std::string cpus = "1";
  // Compare, per size and in one invocation: these modes (default, shm, udp, cmd-shm,
  // state-shm: hop_mode()), the first the baseline.
  std::vector<std::string> modes;
  int reps = 1;  // repetitions of every size and variant, interleaved
};
nlohmann::json run_scale(Context& ctx, const ScaleOptions& o);

// ---- lockstep ----
struct LockstepOptions {
  std::vector<int> followers{1, 19};
  int steps = 5000;
  int reps = 3;
};
nlohmann::json run_lockstep(Context& ctx, const LockstepOptions& o);

// ---- floor (standalone) ----
struct FloorOptions {
  std::vector<int> rates{100, 1000};
  int samples = 0;  // 0: 10 s worth at each rate (3 s with --quick)
};
nlohmann::json run_floor_command(Context& ctx, const FloorOptions& o);

// ---- secure ----
// The cost of DDS Security: the hop benchmark's convoy with the default transport
// (data-sharing), with --transport shm (what a secure convoy's data takes: data-sharing
// is off under security) and with --secure, interleaved.
struct SecureOptions {
  std::vector<int> rates{100, 1000};
  int reps = 3;
  double duration_s = 8.0;
  std::string pki;  // made by scripts/make-pki in the logs directory when empty
  // Which of loopback, shm, secure, secure-udp, secure-no-origin-auth to run (empty: all).
  std::vector<std::string> modes;
};
nlohmann::json run_secure(Context& ctx, const SecureOptions& o);

}  // namespace twr::bench
