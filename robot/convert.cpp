#include "robot/convert.hpp"

#include "guard/message_check.hpp"

#include <type_traits>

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

namespace {

// Each field a plain struct shares with its IDL type, listed once for both directions:
// op(plain field, IDL field), the IDL side through its accessors (a reference on a mutable
// sample, a value on a const one).
template <class P, class I, class Op>
void state_fields(P& p, I& i, Op op) {
  op(p.id, i.id());
  op(p.seq, i.seq());
  op(p.sim_time, i.sim_time());
  op(p.stamp_ns, i.stamp_ns());
  op(p.x, i.x());
  op(p.y, i.y());
  op(p.psi, i.psi());
  op(p.u, i.u());
  op(p.r, i.r());
}

template <class P, class I, class Op>
void command_fields(P& p, I& i, Op op) {
  op(p.id, i.id());
  op(p.seq, i.seq());
  op(p.state_seq, i.state_seq());
  op(p.state_stamp_ns, i.state_stamp_ns());
  op(p.stamp_ns, i.stamp_ns());
  op(p.u, i.u());
  op(p.r, i.r());
  op(p.mode, i.mode());  // the enums are tied above
  op(p.has_error, i.has_error());
  op(p.x_e, i.x_e());
  op(p.y_e, i.y_e());
  op(p.psi_e, i.psi_e());
}

constexpr auto kToIdl = [](const auto& plain, auto& idl) {
  idl = static_cast<std::remove_reference_t<decltype(idl)>>(plain);
};
constexpr auto kFromIdl = [](auto& plain, const auto& idl) {
  plain = static_cast<std::remove_reference_t<decltype(plain)>>(idl);
};

}  // namespace

protocol::State from_idl(const twr::RobotState& s) {
  protocol::State o;
  state_fields(o, s, kFromIdl);
  return o;
}

twr::RobotState to_idl(const protocol::State& s) {
  twr::RobotState o;
  state_fields(s, o, kToIdl);
  return o;
}

twr::VelocityCommand to_idl(const protocol::Command& c) {
  twr::VelocityCommand o;
  command_fields(c, o, kToIdl);
  return o;
}

protocol::Command from_idl(const twr::VelocityCommand& c) {
  protocol::Command o;
  command_fields(o, c, kFromIdl);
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
  o.detail = guard::printable(r.detail().to_string());  // printed in the robot's log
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
