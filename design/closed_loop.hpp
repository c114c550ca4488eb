#pragma once
// One follower tracking one reference motion from a given initial posture error, in closed
// loop with a core tracker and the exact unicycle integrator of eq. (1). No DDS, no I/O.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/controllers.hpp"
#include "core/envelope.hpp"
#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::design {

/// The reference motions a region of attraction is measured on; each starts at (0, 0, 0).
enum class ReferenceKind {
  kStraight,  ///< u_b = 1 m/s, r_b = 0
  kTurn,      ///< u_b = 1 m/s, r_b = 0.5 rad/s: a left circle of radius 2 m
  kPaper,     ///< the paper's S, eq. (32) (core::paper_profile); stopped from 2 pi s on
};

/// "straight", "turn", "paper".
std::string_view reference_name(ReferenceKind kind);
/// Inverse of reference_name. Throws std::invalid_argument naming the value and the choices.
ReferenceKind parse_reference(std::string_view name);

/// The reference sampled at t_k = k dt, k = 0..steps: its posture and the velocity it holds
/// over [t_k, t_k + dt), integrated with core::integrate_exact as the world does.
struct ReferenceTrack {
  ReferenceKind kind = ReferenceKind::kPaper;
  double dt = 0.001;  ///< [s]
  std::vector<core::Posture> pose;
  std::vector<core::Velocity> velocity;
  std::size_t steps() const { return pose.empty() ? 0 : pose.size() - 1; }
};

/// Samples `kind` over [0, duration] at step dt. Throws std::invalid_argument for dt <= 0 or
/// a duration < dt (both named with the value).
ReferenceTrack make_reference(ReferenceKind kind, double duration, double dt);

/// How a run is simulated and judged.
struct SimOptions {
  double dt = 0.001;        ///< integration step, the paper runner's [s]
  double horizon = 6.0;     ///< T: the run lasts [0, T] [s]
  double band = 0.01;       ///< converged: |x_e|, |y_e| < band [m] and |psi_e| < band [rad]
  bool saturate = false;    ///< clip commands into `envelope` (else only flag them)
  core::Envelope envelope;  ///< the wheels' (u, r) envelope; infinite = no limit
};

enum class Outcome {
  kConverged,     ///< inside the band from some t_s <= T through T
  kNotConverged,  ///< outside the band at T
  kNoCommand,     ///< the tracker returned no command (non-finite numbers): diverged
};

struct RunResult {
  Outcome outcome = Outcome::kNotConverged;
  bool saturated = false;    ///< a command left the envelope at least once (clipped if saturate)
  double settle_time = 0.0;  ///< t_s [s] when converged, else NaN
};

/// Errors of a run, one sample per step (t_k = k dt).
struct ErrorTrace {
  std::vector<double> t, x_e, y_e, psi_e;
};

/// The follower posture whose body-frame error to `ref` is `e`, eq. (6) inverted:
/// psi_a = psi_b - psi_e, (x_a, y_a) = (x_b, y_b) - R(psi_a) (x_e, y_e).
core::Posture follower_start(const core::Posture& ref, const core::PostureError& e);

/// Runs `tracker` (built without an envelope: saturation is applied here, so that clipping
/// can be flagged) against `ref` from the initial error `e0` over [0, T], T = min(horizon,
/// the track's length). Fills `trace` when given; allocates only for it.
RunResult simulate(const core::Tracker& tracker, const ReferenceTrack& ref,
                   const core::PostureError& e0, const SimOptions& options,
                   ErrorTrace* trace = nullptr);

}  // namespace twr::design
