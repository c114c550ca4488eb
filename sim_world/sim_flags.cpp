#include "sim_world/sim_flags.hpp"

#include "cli/text.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/offline.hpp"

namespace twr::sim {
namespace {

// Timeouts are kept in int64 nanoseconds: 1e6 s (11.6 days) is far from overflow (9.2e9 s).
constexpr double kMaxTimeout_s = 1e6;

}  // namespace

void add_sim_flags(CLI::App& app, SimFlags& f) {
  auto* offline = app.add_flag("--offline", f.offline,
                               "run the scenario in this process (leader, followers and world), "
                               "no DDS");
  app.add_flag("--lockstep", f.lockstep,
               "live world over DDS, stepping once every robot has answered (deterministic); "
               "without it (and without --offline) the world runs in real time at --rate")
      ->excludes(offline);
  app.add_option("--rate", f.rate, "real time: world steps per second [Hz]")
      ->check(CLI::Range(kMinRateHz, kMaxRateHz))
      ->capture_default_str();
  app.add_option(
         "--remove-after", f.remove_after,
         "real time: a robot whose commands stop for this long leaves the world (the robots "
         "tracking it are given its target in the roster) [s]; 0: never")
      ->check(CLI::Range(0.0, kMaxTimeout_s))
      ->capture_default_str();
  app.add_option("--cmd-timeout", f.cmd_timeout,
                 "real time: a robot whose newest command is older than this brakes [s]")
      ->check(CLI::PositiveNumber & CLI::Range(0.0, kMaxTimeout_s))
      ->capture_default_str();
  app.add_option("--noise-pos", f.noise_pos, "live: std dev of the published x and y [m]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--noise-psi", f.noise_psi, "live: std dev of the published heading [rad]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", f.seed, "live: seed of the state noise")->capture_default_str();
  app.add_flag("--state-batch", f.state_batch,
               "live: every robot's state in one twr/world/states sample per step; "
               "twr/<id>/state then only while a reader (a tool) matches it (the robots and "
               "monitors need --state-batch too)");
  app.add_option("--monitors", f.monitors,
                 "live: start stepping only once this many monitors read every robot's state")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  app.add_option("--scenario", f.scenario,
                 "paper: section IV of the paper (no limits, no spacing unless given); line: a "
                 "chain at rest in a line behind the leader")
      ->check(CLI::IsMember({"paper", "line"}))
      ->capture_default_str();
  app.add_option("--robots", f.robots_file,
                 "robots from a YAML file (see sim_world/world_file.hpp)")
      ->check(CLI::ExistingFile);
  app.add_option("--followers", f.followers, "number of followers, each tracking the one ahead")
      ->check(CLI::Range(1, kMaxFollowers))
      ->capture_default_str();
  app.add_option("--line-spacing", f.line_spacing,
                 "line scenario: distance between robots at the start [m] (default: d0)")
      ->check(CLI::PositiveNumber);
  app.add_option("--dt", f.dt, "world step [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--duration", f.duration, "simulated time [s] (default: paper 2 pi, else 30)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--forever", f.forever, "live: run until SIGINT/SIGTERM");
  app.add_option("--max-wheel-accel", f.max_wheel_accel,
                 "wheel acceleration limit [m/s^2] (default: " +
                     cli::number_text(core::kDefaultWheelAccel) + "; paper: none)")
      ->check(CLI::PositiveNumber);
  app.add_option("--robot-radius", f.robot_radius, "for the collision check [m] (default " +
                     cli::number_text(core::kDefaultRobotRadius) + ")")
      ->check(CLI::PositiveNumber);
  app.add_option("--csv", f.csv,
                 "offline recording ('-' = stdout), columns " + std::string(kCsvHeader))
      ->capture_default_str();
  app.add_option("--record", f.record, "live recording (CSV, the offline runner's columns)");
  app.add_option("--start-timeout", f.start_timeout, "live: wait this long for discovery [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--silence-timeout", f.silence_timeout,
                 "lockstep: abort when a robot answers nothing for this long [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli::add_dds_flags(app, f.dds);
  cli::add_controller_flags(app, f.controller);
  cli::add_profile_flags(app, f.profile);
  cli::add_spacing_flags(app, f.spacing);
  cli::add_safety_flags(app, f.safety, false);
  cli::add_impairment_flags(app, f.impairment);
  app.footer(
      "Offline, the controller, profile, spacing and input impairment flags configure the "
      "in-process leader and "
      "followers (--max-wheel-speed and --track-width also limit the world). Live, the robots "
      "are separate processes (twr-leader, twr-follower) and only the world flags apply. "
      "Default limits: " +
      cli::number_text(core::kDefaultWheelSpeed) + " m/s wheel speed, " +
      cli::number_text(core::kDefaultWheelAccel) + " m/s^2 wheel acceleration, " +
      cli::number_text(core::kDefaultTrackWidth) + " m track; the paper scenario has none.");
  app.parse_complete_callback([&app, &f] {
    f.spacing_given = app.count("--gap-s") + app.count("--d0") + app.count("--gap-m") +
                          app.count("--spacing-policy") >
                      0;
    f.wheel_speed_given = app.count("--max-wheel-speed") > 0;
    f.dt_given = app.count("--dt") > 0;
  });
}

std::vector<std::string> sim_args(const SimOptions& o) {
  std::vector<std::string> a;
  if (o.lockstep) {
    a.insert(a.end(), {"--lockstep", "--dt", cli::exact_text(o.dt)});
  } else {
    a.insert(a.end(), {"--rate", cli::exact_text(o.rate)});
  }
  a.insert(a.end(), {"--scenario", o.scenario, "--followers", std::to_string(o.followers)});
  if (!o.robots_file.empty()) a.insert(a.end(), {"--robots", o.robots_file});
  if (o.duration) a.insert(a.end(), {"--duration", cli::exact_text(*o.duration)});
  a.insert(a.end(), {"--monitors", std::to_string(o.monitors)});
  if (!o.record.empty()) a.insert(a.end(), {"--record", o.record});
  if (o.state_batch) a.push_back("--state-batch");
  const SimFlags defaults;
  if (o.start_timeout != defaults.start_timeout)
    a.insert(a.end(), {"--start-timeout", cli::exact_text(o.start_timeout)});
  if (o.silence_timeout != defaults.silence_timeout)
    a.insert(a.end(), {"--silence-timeout", cli::exact_text(o.silence_timeout)});
  const std::vector<std::string> dds = cli::dds_args(o.dds);
  a.insert(a.end(), dds.begin(), dds.end());
  return a;
}

SimOptions sim_options_of(const SimFlags& f) {
  SimOptions o;
  o.lockstep = f.lockstep;
  o.rate = f.rate;
  o.dt = f.dt;
  o.scenario = f.scenario;
  o.followers = f.followers;
  o.robots_file = f.robots_file;
  o.duration = f.duration;
  o.monitors = f.monitors;
  o.record = f.record;
  o.state_batch = f.state_batch;
  o.dds = f.dds;
  o.start_timeout = f.start_timeout;
  o.silence_timeout = f.silence_timeout;
  return o;
}

}  // namespace twr::sim
