#pragma once
// Checks on every received RobotState (at the robots) and VelocityCommand (at the world)
// before anything acts on it. Pure: no DDS, no clock of its own (the caller passes
// CLOCK_MONOTONIC now), no allocation per sample.
//
// A sample is dropped, and counted per reason (twr::DropReason), when
//   - a field is NaN or Inf;
//   - a value is beyond the limits: a state's sim_time below 0 or above kMaxSimTime, its
//     |x| or |y| above kMaxPosition, its wheel speeds |u| + |r| b / 2 above the
//     world's wheel limit by more than the margin (or, with no limit known, |u| or |r|
//     beyond what no two-wheeled robot does: kMaxPlausibleSpeed, kMaxPlausibleYawRate);
//     a command's |u| or |r| beyond those plausibility bounds (the world saturates
//     commands to its wheel limits itself), or a mode outside the enum;
//   - its id is not the id of the robot the topic belongs to;
//   - its seq equals the last accepted one with other content, or is lower;
//   - (decided by the caller, protocol::WorldSource; counted through count_drop) its writer
//     is not the world's participant: DROP_FOREIGN_WRITER;
//   - a stamp is later than now + the tolerance (one host shares CLOCK_MONOTONIC), or
//     negative (before CLOCK_MONOTONIC's zero: forged; counted as out of limits).
// A sample equal to the last accepted one is a repeat, not an error: the lockstep world
// re-sends state k (with a new stamp) until every answer is in, and a robot re-sends
// the same command for it.

#include <twr.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>

#include "core/defaults.hpp"

namespace twr::guard {

inline constexpr std::size_t kReasons = 7;             ///< values of twr::DropReason
static_assert(kReasons == static_cast<std::size_t>(twr::DROP_FOREIGN_WRITER) + 1,
              "kReasons counts the IDL's DropReason values");
static_assert(std::tuple_size_v<
                  std::remove_cvref_t<decltype(std::declval<twr::SampleDrops&>().by_reason())>> ==
                  kReasons,
              "SampleDrops.by_reason has one element per DropReason");
inline constexpr double kMaxPlausibleSpeed = 100.0;    ///< [m/s]
inline constexpr double kMaxPlausibleYawRate = 1.0e4;  ///< [rad/s]
inline constexpr double kMaxPosition = 1.0e6;          ///< |x|, |y| [m]
/// A state's sim_time above this is out of limits: no run lasts 31 years, and the robot's
/// rules turn sim_time into an integer count of status ticks [s].
inline constexpr double kMaxSimTime = 1.0e9;

/// "non-finite", "out of limits", "wrong id", "seq repeated", "seq backwards",
/// "future stamp", "foreign writer"; "?" for a value outside the enum.
const char* reason_name(twr::DropReason reason) noexcept;

/// What to do with a sample.
struct Verdict {
  enum Kind { kNew, kRepeat, kDrop } kind = kNew;
  twr::DropReason reason = twr::DROP_NON_FINITE;  ///< kDrop only
};

/// Drops per reason, and the last one.
struct DropCounts {
  std::array<std::uint64_t, kReasons> by_reason{};
  std::uint64_t total = 0;
  twr::DropReason last_reason = twr::DROP_NON_FINITE;
  std::uint64_t last_seq = 0;       ///< seq of the last dropped sample
  std::uint64_t last_good_seq = 0;  ///< seq of the last accepted sample before it

  void add(twr::DropReason reason, std::uint64_t seq, std::uint64_t good_seq) noexcept;
  /// The sum of two counts; the last drop is b's when b has any.
  static DropCounts merged(const DropCounts& a, const DropCounts& b) noexcept;
};

/// Fills the IDL form; `topic` names the reader in last_detail ("twr/1/state").
void to_idl(const DropCounts& counts, const char* topic, twr::SampleDrops& out);

struct StateLimits {
  double max_wheel_speed = std::numeric_limits<double>::infinity();  ///< [m/s]; inf: none known
  double track_width = core::kDefaultTrackWidth;                     ///< [m]
  double margin = 0.05;                           ///< relative slack over the wheel limit [-]
  bool check_stamps = true;                       ///< false when writers may be on other hosts
  std::int64_t future_tolerance_ns = 50'000'000;  ///< [ns]
};

struct CommandLimits {
  double max_speed = kMaxPlausibleSpeed;       ///< |u| [m/s]
  double max_yaw_rate = kMaxPlausibleYawRate;  ///< |r| [rad/s]
  bool check_stamps = true;
  std::int64_t future_tolerance_ns = 50'000'000;  ///< [ns]
};

/// The checks of one robot's topic of `Sample` (RobotState or VelocityCommand).
template <class Sample, class Limits>
class SampleGuard {
 public:
  explicit SampleGuard(std::uint32_t topic_id, Limits limits = {}) noexcept
      : id_(topic_id), limits_(limits) {}
  void set_limits(const Limits& limits) noexcept { limits_ = limits; }
  /// Another topic (a robot that re-targets): forgets the last sample, keeps the counts.
  void set_topic(std::uint32_t topic_id) noexcept {
    id_ = topic_id;
    last_.reset();
  }
  /// Forgets the last accepted sample (a new run of the world starts at seq 0).
  void reset() noexcept { last_.reset(); }
  /// Classifies `s` received at `now_ns`; remembers it when new, counts it when dropped.
  Verdict check(const Sample& s, std::int64_t now_ns) noexcept;
  /// The checks on the fields alone (no seq rule: the world counts seq per writer,
  /// protocol/world_loop.hpp); counts a drop.
  Verdict check_fields(const Sample& s, std::int64_t now_ns) noexcept;
  /// Counts a drop decided elsewhere (the world's rules).
  void count_drop(twr::DropReason reason, std::uint64_t seq, std::uint64_t good_seq) noexcept {
    drops_.add(reason, seq, good_seq);
  }
  const DropCounts& drops() const noexcept { return drops_; }
  /// The seq of the last accepted sample (0 before any).
  std::uint64_t last_seq() const noexcept { return last_ ? last_->seq() : 0; }

 private:
  std::uint32_t id_;
  Limits limits_;
  std::optional<Sample> last_;
  DropCounts drops_;
};

/// A robot's state topic, at the robot (and the monitor).
using StateGuard = SampleGuard<twr::RobotState, StateLimits>;
/// A robot's command topic, at the world (and the monitor).
using CommandGuard = SampleGuard<twr::VelocityCommand, CommandLimits>;
extern template class SampleGuard<twr::RobotState, StateLimits>;
extern template class SampleGuard<twr::VelocityCommand, CommandLimits>;

}  // namespace twr::guard
