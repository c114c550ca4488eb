#include "design/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/profile.hpp"

namespace twr::design {
namespace {

constexpr double kSpeed = 1.0;     // u_b of every reference [m/s]
constexpr double kTurnRate = 0.5;  // r_b of the constant turn [rad/s]

core::Velocity reference_velocity(ReferenceKind kind, double t) {
  switch (kind) {
    case ReferenceKind::kStraight:
      return {kSpeed, 0.0};
    case ReferenceKind::kTurn:
      return {kSpeed, kTurnRate};
    case ReferenceKind::kPaper:
      break;
  }
  return core::paper_profile(t);  // eq. (32)
}

}  // namespace

std::string_view reference_name(ReferenceKind kind) {
  switch (kind) {
    case ReferenceKind::kStraight:
      return "straight";
    case ReferenceKind::kTurn:
      return "turn";
    case ReferenceKind::kPaper:
      break;
  }
  return "paper";
}

ReferenceKind parse_reference(std::string_view name) {
  for (auto k : {ReferenceKind::kStraight, ReferenceKind::kTurn, ReferenceKind::kPaper}) {
    if (name == reference_name(k)) return k;
  }
  throw std::invalid_argument("unknown reference '" + std::string(name) +
                              "' (valid: straight turn paper)");
}

ReferenceTrack make_reference(ReferenceKind kind, double duration, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream msg;
    msg << "dt must be finite and > 0 (got " << dt << ")";
    throw std::invalid_argument(msg.str());
  }
  if (!(duration >= dt) || !std::isfinite(duration)) {
    std::ostringstream msg;
    msg << "the horizon must be finite and >= dt = " << dt << " (got " << duration << ")";
    throw std::invalid_argument(msg.str());
  }
  const auto steps = static_cast<std::size_t>(std::floor(duration / dt + 1e-9));
  ReferenceTrack ref;
  ref.kind = kind;
  ref.dt = dt;
  ref.pose.resize(steps + 1);
  ref.velocity.resize(steps + 1);
  for (std::size_t k = 0; k <= steps; ++k) {
    // t_k as a product, never a running sum (as the world keeps time).
    ref.velocity[k] = reference_velocity(kind, static_cast<double>(k) * dt);
    if (k < steps) ref.pose[k + 1] = core::integrate_exact(ref.pose[k], ref.velocity[k], dt);
  }
  return ref;
}

core::Posture follower_start(const core::Posture& ref, const core::PostureError& e) {
  const double psi_a = ref.psi - e.psi_e;
  const double c = std::cos(psi_a);
  const double s = std::sin(psi_a);
  return {ref.x - (c * e.x_e - s * e.y_e), ref.y - (s * e.x_e + c * e.y_e),
          core::wrap_angle(psi_a)};
}

RunResult simulate(const core::Tracker& tracker, const ReferenceTrack& ref,
                   const core::PostureError& e0, const SimOptions& o, ErrorTrace* trace) {
  RunResult result;
  result.settle_time = std::numeric_limits<double>::quiet_NaN();
  if (ref.pose.empty()) return result;
  const std::size_t steps =
      std::min(ref.steps(), static_cast<std::size_t>(std::floor(o.horizon / ref.dt + 1e-9)));
  if (trace) {
    *trace = {};
    for (auto* v : {&trace->t, &trace->x_e, &trace->y_e, &trace->psi_e}) v->reserve(steps + 1);
  }
  core::Posture a = follower_start(ref.pose[0], e0);
  // Index of the last sample outside the band; the run converged if it is before the end.
  std::ptrdiff_t last_out = -1;
  for (std::size_t k = 0;; ++k) {
    const core::PostureError e = core::body_frame_error(a, ref.pose[k]);  // eq. (8)
    if (trace) {
      trace->t.push_back(static_cast<double>(k) * ref.dt);
      trace->x_e.push_back(e.x_e);
      trace->y_e.push_back(e.y_e);
      trace->psi_e.push_back(e.psi_e);
    }
    if (!(std::abs(e.x_e) < o.band && std::abs(e.y_e) < o.band && std::abs(e.psi_e) < o.band)) {
      last_out = static_cast<std::ptrdiff_t>(k);
    }
    if (k == steps) break;
    std::optional<core::Velocity> cmd = tracker.command(e, ref.velocity[k]);
    if (!cmd) {
      result.outcome = Outcome::kNoCommand;
      return result;
    }
    if (!o.envelope.contains(*cmd)) {
      result.saturated = true;
      if (o.saturate) cmd = core::saturate(*cmd, o.envelope);
    }
    a = core::integrate_exact(a, *cmd, ref.dt);  // eq. (1), command held over the step
  }
  if (last_out < static_cast<std::ptrdiff_t>(steps)) {
    result.outcome = Outcome::kConverged;
    result.settle_time = static_cast<double>(last_out + 1) * ref.dt;
  }
  return result;
}

}  // namespace twr::design
