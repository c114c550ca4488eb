// twr-follower: tracks its target (default: the robot ahead, id - 1) with a core tracker.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "cli/controller_flags.hpp"
#include "cli/convoy_flags.hpp"
#include "cli/exit_codes.hpp"
#include "cli/shutdown.hpp"
#include "cli/version.hpp"
#include "comm/version.hpp"
#include "core/delayed_follower.hpp"
#include "robot/robot_flags.hpp"

namespace {

// The follower behind its input links. Clock axis: sim time in lockstep (deterministic),
// CLOCK_MONOTONIC seconds in real time.
class FollowerProcess {
 public:
  explicit FollowerProcess(twr::core::DelayedFollower link) : link_(std::move(link)) {}

  void input(bool own, const twr::RobotState& s, const twr::robot::StepClock& received) {
    const twr::core::TargetSample sample{s.sim_time(), {s.x(), s.y(), s.psi()}, {s.u(), s.r()}};
    const double stamp = received.lockstep ? s.sim_time() : static_cast<double>(s.stamp_ns()) * 1e-9;
    const double arrived = received.lockstep ? s.sim_time() : static_cast<double>(received.now_ns) * 1e-9;
    if (own) {
      link_.receive_own(sample, stamp, arrived);
    } else {
      link_.receive_target(sample, stamp, arrived);
    }
  }

  twr::robot::Decision decide(const twr::RobotState& own, const twr::RobotState& target,
                              const twr::robot::StepClock& clock) {
    const double now = clock.lockstep ? own.sim_time() : static_cast<double>(clock.now_ns) * 1e-9;
    const auto step = link_.step(now);
    twr::robot::Decision d;
    d.gap = std::hypot(target.x() - own.x(), target.y() - own.y());
    const twr::core::LinkStats& stats = link_.stats();
    d.inputs_dropped = stats.own_dropped + stats.target_dropped;
    d.held_steps = stats.held_steps;
    d.input_age_s = stats.own_age;
    d.safety_binds = stats.safety_binds;
    d.safety_bound = step && step->safety_bound;
    if (step) {
      // The spacing error is the along-track error to the reference, x_e (eq. 8).
      if (last_t_) l2_sum_ += step->error.x_e * step->error.x_e * (own.sim_time() - *last_t_);
      last_t_ = own.sim_time();
    }
    d.spacing_l2 = std::sqrt(l2_sum_);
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

  const twr::core::DelayedFollower& link() const { return link_; }
  void reset(twr::core::DelayedFollower link) {
    link_ = std::move(link);
    last_t_.reset();
    l2_sum_ = 0.0;
  }

 private:
  twr::core::DelayedFollower link_;
  std::optional<double> last_t_;
  double l2_sum_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-follower: one follower of the convoy, tracking the robot ahead of it"};
  twr::cli::add_version_flag(app, "twr-follower", twr::comm::fastdds_version());
  twr::robot::FollowerFlags flags;
  twr::robot::add_follower_flags(app, flags);
  const twr::robot::NodeFlags& node_flags = flags.node;
  const twr::cli::ControllerFlags& controller = flags.controller;
  const twr::cli::SpacingFlags& spacing = flags.spacing;
  const twr::cli::SafetyFlags& safety = flags.safety;
  const twr::cli::ImpairmentFlags& impair = flags.impairment;
  const unsigned& id = flags.id;
  const std::optional<unsigned>& target = flags.target;
  const double& silent_after = flags.silent_after;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::parse_exit(app, e);
  }
  try {
    twr::cli::install_shutdown_handlers();
    const unsigned tracked = target.value_or(id - 1);
    if (tracked == id) throw std::invalid_argument("--target must differ from --id (" + std::to_string(id) + ")");
    twr::core::Impairment link = twr::cli::impairment(impair);
    link.seed += id;  // as the offline runner does: one stream per robot
    const twr::core::DriveLimits drive{controller.max_wheel_speed, safety.max_wheel_accel};
    const twr::core::Spacing sp = twr::cli::spacing(spacing);
    const twr::core::SafetyConfig filter = twr::cli::safety(safety);
    const auto make_link = [&] {
      return twr::core::DelayedFollower(
          twr::core::Follower(twr::core::Tracker(twr::cli::controller_spec(controller),
                                                 twr::cli::tracker_options(controller)),
                              sp, drive),
          link, impair.compensate, filter);
    };
    FollowerProcess follower(make_link());
    twr::robot::NodeConfig node =
        twr::robot::node_config(node_flags, "twr-follower-" + std::to_string(id), id);
    twr::cli::apply_rt_flags(node_flags.dds.rt);
    node.loop.target = tracked;
    node.loop.controller = follower.link().follower().tracker().name();
    node.loop.silent_after_s = silent_after;
    node.loop.wait_for_roster = true;  // the links' clock axis depends on the world's mode
    twr::robot::RobotNode robot(
        node,
        [&follower](const twr::RobotState& own, const twr::RobotState* tgt,
                    const twr::robot::StepClock& clock) { return follower.decide(own, *tgt, clock); },
        [&follower](bool own, const twr::RobotState& s, const twr::robot::StepClock& received) {
          follower.input(own, s, received);
        },
        [&follower, &make_link] { follower.reset(make_link()); });  // a new world: a new history
    // SIGINT / SIGTERM stop the robot, SIGUSR1 resumes a stopped one: events for the node.
    return robot.run(twr::robot::Signals{[] { return twr::cli::shutdown_signal(); },
                                         [] { return twr::cli::resume_requests(); }});
  } catch (const twr::cli::BadFlag& e) {
    std::fprintf(stderr, "twr-follower: error: %s\n", e.what());
    return twr::cli::kExitConfig;
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-follower", e);
  }
}
