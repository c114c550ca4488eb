#include "robot/robot_flags.hpp"

#include "cli/text.hpp"

namespace twr::robot {

void add_leader_flags(CLI::App& app, LeaderFlags& f) {
  app.add_option("--id", f.id, "robot id")->capture_default_str();
  app.add_option("--duration", f.duration,
                 "stop after this much sim time [s] (default: paper 2 pi, others never)")
      ->check(CLI::NonNegativeNumber);
  add_node_flags(app, f.node);
  cli::add_profile_flags(app, f.profile);
}

namespace {

void add_wait_args(std::vector<std::string>& a, const WaitOptions& w) {
  const WaitOptions defaults;
  if (w.start_s != defaults.start_s) a.insert(a.end(), {"--start-timeout", cli::exact_text(w.start_s)});
  if (w.silence_s != defaults.silence_s) a.insert(a.end(), {"--silence-timeout", cli::exact_text(w.silence_s)});
}

WaitOptions wait_options_of(const NodeFlags& f) { return {f.start_timeout_s, f.silence_timeout_s}; }

}  // namespace

std::vector<std::string> leader_args(const LeaderOptions& o) {
  std::vector<std::string> a{"--profile", o.profile,
                             "--speed",   cli::exact_text(o.speed),
                             "--radius",  cli::exact_text(o.radius)};
  if (!o.waypoints_file.empty()) a.insert(a.end(), {"--waypoints", o.waypoints_file});
  add_wait_args(a, o.wait);
  if (o.state_batch) a.push_back("--state-batch");
  const std::vector<std::string> dds = cli::dds_args(o.dds);
  a.insert(a.end(), dds.begin(), dds.end());
  return a;
}

LeaderOptions leader_options_of(const LeaderFlags& f) {
  return {f.profile.profile, f.profile.speed,         f.profile.radius,  f.profile.waypoints_file,
          f.node.dds,        wait_options_of(f.node), f.node.state_batch};
}

void add_follower_flags(CLI::App& app, FollowerFlags& f) {
  app.add_option("--id", f.id, "robot id (>= 1)")->required()->check(CLI::PositiveNumber);
  app.add_option("--target", f.target, "robot to track (default: id - 1)");
  app.add_option("--silent-after", f.silent_after,
                 "fault injection: send no command from this sim time on [s]")
      ->group("Faults");
  add_node_flags(app, f.node);
  cli::add_controller_flags(app, f.controller);
  cli::add_spacing_flags(app, f.spacing);
  cli::add_safety_flags(app, f.safety, true);
  cli::add_impairment_flags(app, f.impairment);
}

std::vector<std::string> follower_args(const FollowerOptions& o) {
  std::vector<std::string> a{"--id", std::to_string(o.id)};
  if (o.target) a.insert(a.end(), {"--target", std::to_string(*o.target)});
  a.insert(a.end(), {"--controller", o.controller, "--gap-s", cli::exact_text(o.gap_s), "--d0",
                     cli::exact_text(o.d0)});
  if (o.rate != 0.0) a.insert(a.end(), {"--rate", cli::exact_text(o.rate)});
  const cli::ImpairmentFlags& i = o.impairment;
  if (!(i == cli::ImpairmentFlags{})) {
    a.insert(a.end(),
             {"--delay", cli::exact_text(i.delay_s), "--jitter", cli::exact_text(i.jitter_s),
              "--loss", cli::exact_text(i.loss_pct), "--impair-seed", std::to_string(i.seed)});
    if (i.compensate) a.push_back("--compensate");
  }
  add_wait_args(a, o.wait);
  if (o.state_batch) a.push_back("--state-batch");
  const std::vector<std::string> dds = cli::dds_args(o.dds);
  a.insert(a.end(), dds.begin(), dds.end());
  return a;
}

FollowerOptions follower_options_of(const FollowerFlags& f) {
  FollowerOptions o;
  o.id = f.id;
  o.target = f.target;
  o.controller = f.controller.controller;
  o.gap_s = f.spacing.gap_s;
  o.d0 = f.spacing.d0;
  o.rate = f.node.loop.rate;
  o.impairment = f.impairment;
  o.dds = f.node.dds;
  o.wait = wait_options_of(f.node);
  o.state_batch = f.node.state_batch;
  return o;
}

}  // namespace twr::robot
