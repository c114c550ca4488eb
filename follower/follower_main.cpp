// twr-follower: tracks its target (default: the robot ahead, id - 1) with a core tracker.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cli/controller_flags.hpp"
#include "cli/convoy_flags.hpp"
#include "cli/exit_status.hpp"
#include "cli/shutdown.hpp"
#include "core/follower.hpp"
#include "robot/node_flags.hpp"

namespace {

// The target's history gets every state (on_target); the step uses it up to the newest.
twr::robot::Decision decide(twr::core::Follower& f, const twr::RobotState& own,
                            const twr::RobotState& target) {
  const auto step = f.step({own.x(), own.y(), own.psi()});
  twr::robot::Decision d;
  d.gap = std::hypot(target.x() - own.x(), target.y() - own.y());
  if (!step) {  // no usable command: brake
    d.command.mode(twr::BRAKE);
    d.command.has_error(false);
    return d;
  }
  d.command.u(step->command.u);
  d.command.r(step->command.r);
  d.command.mode(twr::TRACK);
  d.command.has_error(true);
  d.command.x_e(step->error.x_e);
  d.command.y_e(step->error.y_e);
  d.command.psi_e(step->error.psi_e);
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-follower: one follower of the convoy, tracking the robot ahead of it"};
  twr::robot::NodeFlags node_flags;
  twr::cli::ControllerFlags controller;
  twr::cli::SpacingFlags spacing;
  unsigned id = 1;
  std::optional<unsigned> target;
  double silent_after = std::numeric_limits<double>::infinity();
  app.add_option("--id", id, "robot id (>= 1)")->required()->check(CLI::PositiveNumber);
  app.add_option("--target", target, "robot to track (default: id - 1)");
  app.add_option("--silent-after", silent_after,
                 "fault injection: send no command from this sim time on [s]")
      ->group("Faults");
  twr::robot::add_node_flags(app, node_flags);
  twr::cli::add_controller_flags(app, controller);
  twr::cli::add_spacing_flags(app, spacing);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::exit_status(app, e);
  }
  try {
    twr::cli::install_shutdown_handlers();
    const unsigned tracked = target.value_or(id - 1);
    if (tracked == id) throw std::invalid_argument("--target must differ from --id (" + std::to_string(id) + ")");
    twr::core::Follower follower(
        twr::core::Tracker(twr::cli::controller_spec(controller), twr::cli::tracker_options(controller)),
        twr::cli::spacing(spacing));
    twr::robot::NodeConfig node =
        twr::robot::node_config(node_flags, "twr-follower-" + std::to_string(id), id);
    node.target = tracked;
    node.controller = follower.tracker().name();
    node.silent_after_s = silent_after;
    twr::robot::RobotNode robot(node, [&follower](const twr::RobotState& own,
                                                  const twr::RobotState* tgt) {
          return decide(follower, own, *tgt);
        },
        [&follower](const twr::RobotState& t) {
          follower.observe_target({t.sim_time(), {t.x(), t.y(), t.psi()}, {t.u(), t.r()}});
        });
    return robot.run();
  } catch (const twr::cli::BadFlag& e) {
    std::fprintf(stderr, "twr-follower: error: %s\n", e.what());
    return twr::cli::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-follower: error: %s\n", e.what());
    return 1;
  }
}
