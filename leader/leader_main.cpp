// twr-leader: drives robot 0 along a velocity profile, evaluated at each state's sim time.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <limits>

#include "cli/convoy_flags.hpp"
#include "cli/exit_codes.hpp"
#include "cli/shutdown.hpp"
#include "cli/version.hpp"
#include "comm/version.hpp"
#include "core/profile.hpp"
#include "robot/robot_flags.hpp"

int main(int argc, char** argv) {
  CLI::App app{"twr-leader: drives the convoy's leader along a velocity profile"};
  twr::cli::add_version_flag(app, "twr-leader", twr::comm::fastdds_version());
  twr::robot::LeaderFlags flags;
  twr::robot::add_leader_flags(app, flags);
  const twr::robot::NodeFlags& node_flags = flags.node;
  const twr::cli::ProfileFlags& profile = flags.profile;
  const unsigned& id = flags.id;
  const std::optional<double>& duration = flags.duration;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::parse_exit(app, e);
  }
  try {
    twr::cli::install_shutdown_handlers();
    const double run_for = duration.value_or(profile.profile == "paper"
                                                 ? twr::core::kPaperDuration
                                                 : std::numeric_limits<double>::max());
    const twr::core::LeaderProfile::Shape shape = twr::cli::profile_shape(profile);
    // Validate now; the route is planned from the robot's first state (the world's start).
    const double ramp = twr::cli::start_accel(profile);
    twr::core::LeaderProfile leader(shape, {}, run_for, ramp);
    bool planned = false;
    twr::robot::NodeConfig node = twr::robot::node_config(node_flags, "twr-leader", id);
    twr::cli::apply_rt_flags(node_flags.dds.rt);
    node.loop.controller = "profile " + leader.name();
    twr::robot::RobotNode robot(node, [&](const twr::RobotState& own, const twr::RobotState*, const twr::robot::StepClock&) {
      if (!planned) {  // the first state is the start pose (nothing here throws: validated)
        leader = twr::core::LeaderProfile(shape, {own.x(), own.y(), own.psi()}, run_for, ramp);
        planned = true;
      }
      const twr::core::Velocity v = leader.at(own.sim_time());
      twr::robot::Decision d;
      d.command.u(v.u);
      d.command.r(v.r);
      d.command.mode(twr::TRACK);
      d.command.has_error(false);
      return d;
    });
    // SIGINT / SIGTERM stop the robot, SIGUSR1 resumes a stopped one: events for the node.
    return robot.run(twr::robot::Signals{[] { return twr::cli::shutdown_signal(); },
                                         [] { return twr::cli::resume_requests(); }});
  } catch (const twr::cli::BadFlag& e) {
    std::fprintf(stderr, "twr-leader: error: %s\n", e.what());
    return twr::cli::kExitConfig;
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-leader", e);
  }
}
