#include "cli/convoy_flags.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "cli/exit_codes.hpp"

namespace twr::cli {

void add_profile_flags(CLI::App& app, ProfileFlags& f) {
  const std::string group = "Leader profile";
  app.add_option("--profile", f.profile, "paper (eq. 32), circle, figure8, stop-and-go, waypoints")
      ->check(CLI::IsMember({"paper", "circle", "figure8", "stop-and-go", "waypoints"}))
      ->capture_default_str()
      ->group(group);
  app.add_option("--waypoints", f.waypoints_file,
                 "waypoints profile: YAML file with 'points: [[x, y], ...]' [m]")
      ->check(CLI::ExistingFile)
      ->group(group);
  app.add_option("--speed", f.speed, "cruise speed [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--radius", f.radius, "circle / figure8 radius [m] (circle: < 0 turns right)")
      ->capture_default_str()
      ->group(group);
  app.add_option("--accel", f.accel, "stop-and-go ramp [m/s^2]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--go-s", f.go_s, "stop-and-go: time at speed per cycle [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--stop-s", f.stop_s, "stop-and-go: time stopped per cycle [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--start-accel", f.start_accel,
                 "ramp the speed up from rest at this rate [m/s^2] (default: 0.5; paper: 0, "
                 "it starts at 1 m/s)")
      ->check(CLI::NonNegativeNumber)
      ->group(group);
  app.add_option("--turn-rate", f.turn_rate, "waypoints: turn-in-place rate [rad/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
}

double start_accel(const ProfileFlags& f) {
  return f.start_accel.value_or(f.profile == "paper" ? 0.0 : kDefaultStartAccel);
}

core::WaypointProfile read_waypoints(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("--waypoints " + path + ": " + e.what());
  }
  if (!root.IsMap())
    throw std::invalid_argument("--waypoints " + path + ": needs a map with a 'points' list");
  for (const auto& kv : root) {
    if (kv.first.Scalar() != "points") {
      throw std::invalid_argument("--waypoints " + path + ":" +
                                  std::to_string(kv.first.Mark().line + 1) + ":" +
                                  std::to_string(kv.first.Mark().column + 1) + ": unknown key '" +
                                  kv.first.Scalar() + "' (known: points)");
    }
  }
  const YAML::Node points = root["points"];
  if (!points || !points.IsSequence()) {
    throw std::invalid_argument("--waypoints " + path + ": needs a 'points' list of [x, y]");
  }
  core::WaypointProfile w;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const YAML::Node p = points[i];
    if (!p.IsSequence() || p.size() != 2) {
      throw std::invalid_argument("--waypoints " + path + ": points[" + std::to_string(i) +
                                  "] (line " + std::to_string(p.Mark().line + 1) +
                                  ") must be [x, y]");
    }
    try {
      w.points.push_back({p[0].as<double>(), p[1].as<double>()});
    } catch (const YAML::Exception&) {
      throw std::invalid_argument("--waypoints " + path + ": points[" + std::to_string(i) +
                                  "] (line " + std::to_string(p.Mark().line + 1) +
                                  ") is not two numbers");
    }
  }
  return w;
}

core::LeaderProfile::Shape profile_shape(const ProfileFlags& f) {
  if (f.profile == "paper") return std::monostate{};
  if (f.profile == "circle") return core::CircleProfile{f.speed, f.radius};
  if (f.profile == "figure8") return core::FigureEightProfile{f.speed, f.radius};
  if (f.profile == "stop-and-go") {
    return core::StopAndGoProfile{f.speed, f.accel, f.go_s, f.stop_s};
  }
  if (f.profile == "waypoints") {
    if (f.waypoints_file.empty()) {
      throw std::invalid_argument("--profile waypoints needs --waypoints FILE");
    }
    core::WaypointProfile w = read_waypoints(f.waypoints_file);
    w.speed = f.speed;
    w.turn_rate = f.turn_rate;
    return w;
  }
  throw std::invalid_argument("--profile: unknown profile '" + f.profile + "'");
}

void add_spacing_flags(CLI::App& app, SpacingFlags& f) {
  const std::string group = "Spacing";
  auto* gap_s = app.add_option("--gap-s", f.gap_s, "time gap to the target [s]")
                    ->check(CLI::NonNegativeNumber)
                    ->capture_default_str()
                    ->group(group);
  auto* d0 = app.add_option("--d0", f.d0, "standstill distance behind the target [m]")
                 ->check(CLI::NonNegativeNumber)
                 ->capture_default_str()
                 ->group(group);
  app.add_option("--gap-m", f.gap_m, "pure distance gap along the target's path [m]")
      ->check(CLI::NonNegativeNumber)
      ->excludes(gap_s)
      ->excludes(d0)
      ->group(group);
  app.add_option("--spacing-policy", f.policy,
                 "headway: gap d0 + gap_s * speed, string stable (docs/spacing.md); path-delay: the "
                 "target's path gap_s ago but no nearer than d0; auto: headway for gap_s > 0, "
                 "path-delay for gap_s = 0 or --gap-m")
      ->check(CLI::IsMember({"auto", "headway", "path-delay"}))
      ->capture_default_str()
      ->group(group);
}

core::Spacing spacing(const SpacingFlags& f) {
  core::Spacing s = f.gap_m ? core::Spacing::distance(*f.gap_m) : core::Spacing{f.gap_s, f.d0};
  s.policy = core::parse_spacing_policy(f.policy);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw BadFlag(std::string("--gap-s/--spacing-policy: ") + e.what());
  }
  return s;
}

void add_safety_flags(CLI::App& app, SafetyFlags& f, bool robot_flags) {
  const std::string group = "Safety filter (docs/spacing.md)";
  app.add_flag("--no-safety", f.off,
               "turn the safety filter off (it caps the forward speed so that the follower can always "
               "stop behind the robot ahead; off by itself when --gap-s and --d0 are 0)")
      ->group(group);
  app.add_option("--safety-gap", f.min_gap, "free space the safety filter keeps to the robot ahead at rest [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
  if (!robot_flags) return;
  app.add_option("--robot-radius", f.robot_radius, "radius of every robot, for the safety filter [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-wheel-accel", f.max_wheel_accel,
                 "the world's wheel acceleration limit: the braking the safety filter counts on, and the "
                 "headway reference's acceleration bound [m/s^2]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
}

core::SafetyConfig safety(const SafetyFlags& f) {
  core::SafetyConfig c;
  c.enabled = !f.off;
  c.min_gap = f.min_gap;
  c.robot_radius = f.robot_radius;
  c.own_brake = c.target_brake = f.max_wheel_accel;
  c.validate();
  return c;
}

void add_impairment_flags(CLI::App& app, ImpairmentFlags& f) {
  const std::string group = "Input impairment (sim time in lockstep, wall clock in real time)";
  app.add_option("--delay", f.delay_s, "fixed delay added to every input state [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--jitter", f.jitter_s, "random extra delay per state, uniform in [0, J) [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--loss", f.loss_pct, "percentage of input states dropped, each independently")
      ->check(CLI::Range(0.0, 99.999))
      ->capture_default_str()
      ->group(group);
  app.add_option("--impair-seed", f.seed, "seed of the jitter and loss draws")
      ->capture_default_str()
      ->group(group);
  app.add_flag("--compensate", f.compensate,
               "predict the own and the target's posture forward by the sample age (eq. 1)")
      ->group(group);
}

core::Impairment impairment(const ImpairmentFlags& f) {
  const core::Impairment i{f.delay_s, f.jitter_s, f.loss_pct / 100.0, f.seed};
  i.validate();
  return i;
}

}  // namespace twr::cli
