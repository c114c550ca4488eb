#pragma once
// The paper's named controllers (Tables I and II) and one tracker type that holds either law.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "core/trackers.hpp"

namespace twr::core {

/// A controller by law and parameters: LAS from a pole spec, or GAS from its gains.
struct ControllerSpec {
  std::string name;  ///< "1a".."3c", or "custom-las" / "custom-gas"
  std::variant<PoleSpec, GasGains> law;
};

/// The nine names of Tables I and II, in the paper's order.
std::span<const std::string_view> paper_controller_names();

/// Table I (1a-2c, designed at u_b = 1 m/s) or Table II (3a-3c). Throws
/// std::invalid_argument naming the value and listing the valid names.
ControllerSpec paper_controller(std::string_view name);

/// Options every tracker shares.
struct TrackerOptions {
  GainSchedule schedule = GainSchedule::kFixed;  ///< LAS only
  double u_floor = 0.2;                          ///< LAS scheduled only [m/s]
  Envelope envelope;
};

/// Either tracker behind one call.
class Tracker {
 public:
  /// Throws std::invalid_argument (from the law's constructor) on bad parameters.
  Tracker(const ControllerSpec& spec, const TrackerOptions& options);

  std::optional<Velocity> command(const PostureError& e, const Velocity& ref) const noexcept;
  const std::string& name() const noexcept { return name_; }
  /// One line naming the law and its gains, for logs and --help output.
  std::string describe() const;

 private:
  std::string name_;
  std::variant<LasTracker, GasTracker> law_;
};

}  // namespace twr::core
