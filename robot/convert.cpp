#include "robot/convert.hpp"

namespace twr::robot {

// The loop's enums are the IDL's, value for value.
static_assert(static_cast<int>(protocol::Mode::kTrack) == twr::TRACK);
static_assert(static_cast<int>(protocol::Mode::kBrake) == twr::BRAKE);
static_assert(static_cast<int>(protocol::Mode::kHold) == twr::HOLD);
static_assert(protocol::kModes == static_cast<std::size_t>(twr::HOLD) + 1);
static_assert(static_cast<int>(protocol::Health::kOk) == twr::OK);
static_assert(static_cast<int>(protocol::Health::kStaleInput) == twr::STALE_INPUT);
static_assert(static_cast<int>(protocol::Health::kNoCommand) == twr::NO_COMMAND);
static_assert(static_cast<int>(protocol::Health::kAborted) == twr::ABORTED);
static_assert(static_cast<int>(protocol::Health::kWaiting) == twr::WAITING);
static_assert(protocol::kHealths == static_cast<std::size_t>(twr::WAITING) + 1);
static_assert(static_cast<int>(protocol::RunState::kStarting) == twr::RUN_STARTING);
static_assert(static_cast<int>(protocol::RunState::kActive) == twr::RUN_ACTIVE);
static_assert(static_cast<int>(protocol::RunState::kFinished) == twr::RUN_FINISHED);
static_assert(static_cast<int>(protocol::RunState::kAborted) == twr::RUN_ABORTED);
static_assert(protocol::kRunStates == static_cast<std::size_t>(twr::RUN_ABORTED) + 1);

protocol::State from_idl(const twr::RobotState& s) {
  return protocol::State{s.id(), s.seq(), s.sim_time(), s.stamp_ns(), s.x(),
                         s.y(),  s.psi(), s.u(),        s.r()};
}

twr::RobotState to_idl(const protocol::State& s) {
  twr::RobotState o;
  o.id(s.id);
  o.seq(s.seq);
  o.sim_time(s.sim_time);
  o.stamp_ns(s.stamp_ns);
  o.x(s.x);
  o.y(s.y);
  o.psi(s.psi);
  o.u(s.u);
  o.r(s.r);
  return o;
}

twr::VelocityCommand to_idl(const protocol::Command& c) {
  twr::VelocityCommand o;
  o.id(c.id);
  o.seq(c.seq);
  o.state_seq(c.state_seq);
  o.state_stamp_ns(c.state_stamp_ns);
  o.stamp_ns(c.stamp_ns);
  o.u(c.u);
  o.r(c.r);
  o.mode(static_cast<twr::CommandMode>(c.mode));
  o.has_error(c.has_error);
  o.x_e(c.x_e);
  o.y_e(c.y_e);
  o.psi_e(c.psi_e);
  return o;
}

protocol::Command from_idl(const twr::VelocityCommand& c) {
  protocol::Command o;
  o.id = c.id();
  o.seq = c.seq();
  o.state_seq = c.state_seq();
  o.state_stamp_ns = c.state_stamp_ns();
  o.stamp_ns = c.stamp_ns();
  o.u = c.u();
  o.r = c.r();
  o.mode = static_cast<protocol::Mode>(c.mode());
  o.has_error = c.has_error();
  o.x_e = c.x_e();
  o.y_e = c.y_e();
  o.psi_e = c.psi_e();
  return o;
}

protocol::Decision from_idl(const Decision& d) {
  protocol::Decision o;
  o.command = from_idl(d.command);
  o.gap = d.gap;
  o.spacing_l2 = d.spacing_l2;
  o.inputs_dropped = d.inputs_dropped;
  o.held_steps = d.held_steps;
  o.input_age_s = d.input_age_s;
  o.safety_binds = d.safety_binds;
  o.safety_bound = d.safety_bound;
  return o;
}

protocol::RosterIn from_idl(const twr::Roster& r) {
  protocol::RosterIn o;
  o.robots.reserve(r.robots().size());
  for (const twr::RosterEntry& e : r.robots()) o.robots.push_back({e.id(), e.target()});
  o.lockstep = r.lockstep();
  o.epoch = r.epoch();
  o.state = static_cast<protocol::RunState>(r.state());
  o.detail = r.detail();
  return o;
}

void to_idl(const protocol::Status& s, twr::TrackerStatus& o) {
  o.id(s.id);
  o.target(s.target);
  o.state_seq(s.state_seq);
  o.sim_time(s.sim_time);
  o.x_e(s.x_e);
  o.y_e(s.y_e);
  o.psi_e(s.psi_e);
  o.gap(s.gap);
  o.controller(s.controller);
  o.commands_sent(s.commands_sent);
  o.loop_mean_us(s.loop_mean_us);
  o.loop_max_us(s.loop_max_us);
  o.hop_p50_us(s.hop_p50_us);
  o.hop_p99_us(s.hop_p99_us);
  o.hop_max_us(s.hop_max_us);
  o.jitter_us(s.jitter_us);
  o.jitter_p99_p50_us(s.jitter_p99_p50_us);
  o.spacing_l2(s.spacing_l2);
  o.inputs_dropped(s.inputs_dropped);
  o.held_steps(s.held_steps);
  o.input_age_ms(s.input_age_ms);
  o.health(static_cast<twr::Health>(s.health));
  o.detail(s.detail);
  o.claim_key(s.claim_key);
  o.claim_settled(s.claim_settled);
  o.safety_binds(s.safety_binds);
  o.safety_bound(s.safety_bound);
}

}  // namespace twr::robot
