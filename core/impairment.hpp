#pragma once
// What a follower's input link does to the states it carries: a fixed added delay, a
// random jitter and random loss, all seeded (so a lockstep run is repeatable). Times are
// on one clock axis chosen by the caller: sim time in lockstep, CLOCK_MONOTONIC seconds
// in real time.
//
// Distributions: jitter adds U[0, jitter_s) to the delay of each sample independently
// (so samples can overtake each other; the receiver keeps only newer ones, as a
// best-effort keep-last-1 reader does); loss drops each sample independently with
// probability `loss` (Bernoulli).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <iterator>
#include <optional>

#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::core {

struct Impairment {
  double delay_s = 0.0;   ///< fixed added delay [s], >= 0
  double jitter_s = 0.0;  ///< extra delay drawn from U[0, jitter_s) per sample [s], >= 0
  double loss = 0.0;      ///< probability a sample is dropped, in [0, 1)
  std::uint64_t seed = 1;

  bool active() const noexcept { return delay_s > 0.0 || jitter_s > 0.0 || loss > 0.0; }
  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// SplitMix64: a small generator whose output is the same on every platform (unlike the
/// standard distributions), so a seed names one run everywhere.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept;
  /// Uniform in [0, 1), 53 bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// Standard normal deviates N(0, 1) from a SplitMix64, the same on every platform (unlike
/// std::normal_distribution, whose algorithm each standard library chooses). Marsaglia's
/// polar method: draw u = 2 U1 - 1 and v = 2 U2 - 1 from uniform() until
/// 0 < s = u^2 + v^2 < 1; then u m and v m with m = sqrt(-2 ln(s) / s) are two independent
/// deviates. next() returns u m and keeps v m for the call after it.
class NormalDeviates {
 public:
  explicit NormalDeviates(std::uint64_t seed) noexcept : rng_(seed) {}
  double next() noexcept;

 private:
  SplitMix64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// One delayed, lossy link. offer() a sample when it would have arrived; release() hands
/// over, in arrival order, the ones whose delayed arrival time has come.
template <typename T>
class DelayLine {
 public:
  /// `stream` separates links that share a seed (e.g. own state and target state).
  DelayLine(const Impairment& impairment, std::uint64_t stream)
      : impairment_(impairment), rng_(impairment.seed * 0x9E3779B97F4A7C15ULL + stream) {}

  /// Samples held at most: a longer delay refuses (drops, counts) what comes beyond.
  static constexpr std::size_t kMaxPending = 1u << 16;

  /// A sample that reached the link at time `arrived`. Returns false if the link drops it
  /// (lost at random, or kMaxPending already held).
  bool offer(const T& sample, double arrived) {
    ++offered_;
    // Two draws per sample whatever the settings, so that changing one setting does not
    // shift the random sequence of the other.
    const double drop = rng_.uniform();
    const double extra = rng_.uniform() * impairment_.jitter_s;
    if (drop < impairment_.loss || pending_.size() >= kMaxPending) {
      ++dropped_;
      return false;
    }
    const double due = arrived + impairment_.delay_s + extra;
    auto it = pending_.end();
    while (it != pending_.begin() && std::prev(it)->due > due) --it;  // stable in order
    pending_.insert(it, {due, sample});
    return true;
  }

  /// Calls fn(sample) for every pending sample due at or before `now`, in due order.
  template <typename Fn>
  void release(double now, Fn&& fn) {
    while (!pending_.empty() && pending_.front().due <= now) {
      fn(pending_.front().sample);
      pending_.pop_front();
    }
  }

  std::uint64_t offered() const noexcept { return offered_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  std::size_t pending() const noexcept { return pending_.size(); }

 private:
  struct Pending {
    double due;
    T sample;
  };
  Impairment impairment_;
  SplitMix64 rng_;
  std::deque<Pending> pending_;
  std::uint64_t offered_ = 0, dropped_ = 0;
};

/// Kinematic prediction: where a robot at `pose` moving at `velocity` is `age` seconds
/// later, by eq. (1) with the velocity held (the exact arc). age <= 0: `pose` itself.
Posture predict(const Posture& pose, const Velocity& velocity, double age);

}  // namespace twr::core
