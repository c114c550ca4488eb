#pragma once
// WorldSource: which participant a robot (or a monitor) believes to be the world. Pure:
// participants come in as 64-bit keys (their GUID prefix hashed, comm::SampleOrigin), time
// as CLOCK_MONOTONIC nanoseconds from the caller.
//
// Rules.
//  - The participant of the first roster is the world. Until a roster is in, no state is
//    believed (the world writes its roster, reliable and transient-local, before its
//    first state; the lockstep world re-sends a state until it is answered).
//  - A state or roster of any other participant is foreign: dropped and counted before
//    any seq check sees it, so no sample of a foreign writer moves a counter that the
//    world's samples are judged by (a forged burst with seq 2^62 locks nothing out).
//  - The world is heard on each of its states and rosters. Another participant's roster
//    (a restarted world) makes that participant the world once the world has been silent
//    for `takeover_ns`: at once if it is silent already, else at the first tick() after
//    (a roster is written once per change, so the newest foreign one is kept for then).
//
// Without security any participant can write a roster while the world is silent, so the
// rule holds off forged states and rosters of a live world, not a forger that outlives
// it; origin authentication of twr/roster (docs/security.md) closes that.

#include <cstdint>
#include <optional>

namespace twr::protocol {

class WorldSource {
 public:
  /// `takeover_ns` > 0: how long the world must be silent before another participant's
  /// roster is believed [ns].
  explicit WorldSource(std::int64_t takeover_ns);

  enum class Verdict : std::uint8_t {
    kWorld,     ///< the world's: act on it
    kForeign,   ///< another participant's: drop it (counted)
    kNewWorld,  ///< a roster that made its participant the world: act on it as a new world's
    kUnknown,   ///< a state while no world is known: ignore it (not counted)
  };

  Verdict on_roster(std::uint64_t participant, std::int64_t now_ns);
  Verdict on_state(std::uint64_t participant, std::int64_t now_ns);
  /// True when the kept roster's participant became the world just now (the world went
  /// silent for takeover_ns): the caller acts on the roster it kept from it.
  bool tick(std::int64_t now_ns);

  std::optional<std::uint64_t> world() const noexcept { return world_; }
  /// The participant whose roster is kept for a takeover, if any.
  std::optional<std::uint64_t> candidate() const noexcept { return candidate_; }
  /// States of other participants dropped so far.
  std::uint64_t foreign() const noexcept { return foreign_; }
  /// Rosters of other participants not believed when they came (each kept for a takeover).
  std::uint64_t foreign_rosters() const noexcept { return foreign_rosters_; }
  /// The participant of the last foreign state or roster (0 before any).
  std::uint64_t last_foreign() const noexcept { return last_foreign_; }

 private:
  bool silent(std::int64_t now_ns) const noexcept { return now_ns - heard_ns_ >= takeover_ns_; }
  void become(std::uint64_t participant, std::int64_t now_ns) noexcept;

  std::int64_t takeover_ns_;
  std::optional<std::uint64_t> world_;
  std::optional<std::uint64_t> candidate_;
  std::int64_t heard_ns_ = 0;
  std::uint64_t foreign_ = 0;
  std::uint64_t foreign_rosters_ = 0;
  std::uint64_t last_foreign_ = 0;
};

}  // namespace twr::protocol
