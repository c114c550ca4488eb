#pragma once
// Trajectory trackers: the LAS pole-domination law and the GAS (corrected Kanayama) law.
// Both map the body-frame posture error and the reference velocity to a velocity command.

#include <optional>

#include "core/envelope.hpp"
#include "core/pole_design.hpp"
#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::core {

/// How the LAS gains follow the reference speed u_b.
enum class GainSchedule {
  /// The paper: K designed once at PoleSpec::u_design and held. At u_b = 0 the y_e term
  /// still steers (k22 y_e), so a robot with a lateral error and a stopped reference turns
  /// toward it and settles where k22 y_e + k23 psi_e = 0 with x_e = 0: it stops, but not
  /// necessarily on the reference posture (y_e is uncontrollable at u_b = 0, eq. (11)).
  kFixed,
  /// k22 = omega_n^2 / u_s with u_s = sign(u_b) max(|u_b|, u_floor), so that u_b k22 =
  /// omega_n^2 (eq. (25)) at every speed above the floor and u_b k22 >= 0 (eq. (30)) below
  /// it (sign(0) is taken as +). Near standstill k22 is held at omega_n^2 / u_floor: the
  /// same behaviour as kFixed with a larger lateral gain.
  kScheduled,
};

struct LasConfig {
  PoleSpec poles;
  GainSchedule schedule = GainSchedule::kFixed;
  double u_floor = 0.2;  ///< smallest |u_b| the scheduled k22 is designed at [m/s], > 0
  Envelope envelope;     ///< commands are saturated into it
};

/// LAS tracker, eq. (15)/(33) with K from eq. (21):
///   u_a = u_b + k11 x_e,   r_a = r_b + k22 y_e + k23 psi_e.
class LasTracker {
 public:
  /// Designs the gains (see design_las_gains) and validates the config. Throws
  /// std::invalid_argument naming the bad field and value.
  explicit LasTracker(const LasConfig& config);

  /// Command for error `e` against reference velocity `ref`; std::nullopt when an input
  /// is not finite. Never throws, never allocates.
  std::optional<Velocity> command(const PostureError& e, const Velocity& ref) const noexcept;

  /// Gains used at reference speed u_b [m/s].
  LasGains gains_at(double u_b) const noexcept;
  const LasDesign& design() const noexcept { return design_; }
  const LasConfig& config() const noexcept { return config_; }

 private:
  LasConfig config_;
  LasDesign design_;
};

/// Gains of the GAS law, Table II; all > 0.
struct GasGains {
  double c0 = 50.0;  ///< weight of 1 - cos(psi_e) in V, eq. (34) [1/m^2]
  double c1 = 20.0;  ///< x_e -> u [1/s]
  double c2 = 10.0;  ///< sin(psi_e) -> r [1/s]
};

struct GasConfig {
  GasGains gains;
  Envelope envelope;
};

/// GAS tracker, eq. (36)-(37):
///   u_a = u_b cos(psi_e) + c1 x_e,   r_a = r_b + c0 u_b y_e + c2 sin(psi_e).
/// At u_b = 0 the y_e term vanishes: the robot drives x_e to 0 and aligns its heading
/// with the reference, leaving any lateral offset (uncontrollable at u_b = 0).
class GasTracker {
 public:
  explicit GasTracker(const GasConfig& config);
  std::optional<Velocity> command(const PostureError& e, const Velocity& ref) const noexcept;
  const GasConfig& config() const noexcept { return config_; }

 private:
  GasConfig config_;
};

}  // namespace twr::core
