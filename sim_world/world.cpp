#include "sim_world/world.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace twr::sim {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

void WheelLimits::validate() const {
  std::ostringstream msg;
  if (std::isnan(max_wheel_speed) || !(max_wheel_speed > 0.0)) {
    msg << "max_wheel_speed must be > 0 (got " << max_wheel_speed << ")";
  } else if (std::isnan(max_wheel_accel) || !(max_wheel_accel > 0.0)) {
    msg << "max_wheel_accel must be > 0 (got " << max_wheel_accel << ")";
  } else if (!(track_width > 0.0) || !std::isfinite(track_width)) {
    msg << "track_width must be finite and > 0 (got " << track_width << ")";
  } else {
    return;
  }
  fail(msg.str());
}

core::Velocity apply_limits(const core::Velocity& wanted, const core::Velocity& previous,
                            const WheelLimits& limits, double dt) {
  const core::Velocity v = core::saturate(wanted, limits.envelope());
  if (!std::isfinite(limits.max_wheel_accel)) return v;
  // Wheel rim speeds: right = u + r b/2, left = u - r b/2.
  const double half = 0.5 * limits.track_width;
  const double step = limits.max_wheel_accel * dt;
  const auto clamp_wheel = [step](double want, double was) {
    return std::clamp(want, was - step, was + step);
  };
  const double right = clamp_wheel(v.u + half * v.r, previous.u + half * previous.r);
  const double left = clamp_wheel(v.u - half * v.r, previous.u - half * previous.r);
  return {0.5 * (right + left), (right - left) / limits.track_width};
}

World::World(std::vector<RobotBody> bodies, double dt) : bodies_(std::move(bodies)), dt_(dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream msg;
    msg << "dt must be finite and > 0 (got " << dt << ")";
    fail(msg.str());
  }
  std::set<int> ids;
  for (const RobotBody& b : bodies_) {
    if (!ids.insert(b.id).second) fail("robot id " + std::to_string(b.id) + " appears twice");
    if (!core::is_finite(b.start)) {
      fail("robot " + std::to_string(b.id) + ": start posture must be finite");
    }
    try {
      b.limits.validate();
    } catch (const std::invalid_argument& e) {
      fail("robot " + std::to_string(b.id) + ": " + e.what());
    }
    states_.push_back({b.id, {b.start.x, b.start.y, core::wrap_angle(b.start.psi)}, {}});
  }
  held_.resize(bodies_.size());
}

void World::step(std::span<const std::optional<core::Velocity>> commands) {
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (i < commands.size() && commands[i]) {
      held_[i] = core::is_finite(*commands[i]) ? *commands[i] : core::Velocity{};
    }
    BodyState& s = states_[i];
    s.velocity = apply_limits(held_[i], s.velocity, bodies_[i].limits, dt_);
    s.pose = core::integrate_exact(s.pose, s.velocity, dt_);
  }
  ++seq_;
}

}  // namespace twr::sim
