// Micro-benchmarks of twr_core and the offline runner (twr_world). No DDS, no I/O.
//
// Inputs that could otherwise be folded come from small precomputed arrays (seeded), walked
// with an index that wraps; every result goes through benchmark::DoNotOptimize.

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "core/controllers.hpp"
#include "core/follower.hpp"
#include "core/profile.hpp"
#include "core/spacing.hpp"
#include "core/unicycle.hpp"
#include "sim_world/offline.hpp"

namespace twr::bench {
namespace {

using core::GainSchedule;
using core::Posture;
using core::PostureError;
using core::Velocity;

constexpr std::size_t kInputs = 64;  // a power of two: the index wraps with a mask
constexpr std::uint32_t kSeed = 20200247;
constexpr double kDt = 0.001;  // [s]

struct TrackerInput {
  PostureError e;
  Velocity ref;
};

// Errors within +-1 m and +-pi, reference speeds 0..1.5 m/s (some below the scheduled
// law's u_floor of 0.2 m/s), yaw rates +-1 rad/s.
const std::array<TrackerInput, kInputs>& tracker_inputs() {
  static const auto inputs = [] {
    std::mt19937 rng(kSeed);
    std::uniform_real_distribution<double> metres(-1.0, 1.0), angle(-core::kPi, core::kPi),
        speed(0.0, 1.5), rate(-1.0, 1.0);
    std::array<TrackerInput, kInputs> a{};
    for (TrackerInput& in : a) in = {{metres(rng), metres(rng), angle(rng)}, {speed(rng), rate(rng)}};
    return a;
  }();
  return inputs;
}

struct IntegratorInput {
  Posture p;
  Velocity v;
};

// Postures within +-10 m and +-pi, u 0..1.5 m/s, r within +-3 rad/s; every eighth input
// has r = 0 (the straight-line case).
const std::array<IntegratorInput, kInputs>& integrator_inputs() {
  static const auto inputs = [] {
    std::mt19937 rng(kSeed + 1);
    std::uniform_real_distribution<double> metres(-10.0, 10.0), angle(-core::kPi, core::kPi),
        speed(0.0, 1.5), rate(-3.0, 3.0);
    std::array<IntegratorInput, kInputs> a{};
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = {{metres(rng), metres(rng), angle(rng)}, {speed(rng), i % 8 == 0 ? 0.0 : rate(rng)}};
    }
    return a;
  }();
  return inputs;
}

core::Tracker make_tracker(const char* name, GainSchedule schedule) {
  core::TrackerOptions options;
  options.schedule = schedule;
  return core::Tracker(core::paper_controller(name), options);
}

// One iteration: one Tracker::command (law dispatch, gains, envelope saturation).
void tracker_step(benchmark::State& state, const char* name, GainSchedule schedule) {
  const core::Tracker tracker = make_tracker(name, schedule);
  const auto& inputs = tracker_inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const TrackerInput& in = inputs[i++ & (kInputs - 1)];
    auto cmd = tracker.command(in.e, in.ref);
    benchmark::DoNotOptimize(cmd);
  }
}
BENCHMARK_CAPTURE(tracker_step, las_2c_fixed, "2c", GainSchedule::kFixed);
BENCHMARK_CAPTURE(tracker_step, las_2c_scheduled, "2c", GainSchedule::kScheduled);
BENCHMARK_CAPTURE(tracker_step, gas_3c, "3c", GainSchedule::kFixed);

// One iteration: one step of eq. (1) over dt = 1 ms from a varying posture and velocity.
template <Posture (*Integrate)(const Posture&, const Velocity&, double)>
void integrator_step(benchmark::State& state) {
  const auto& inputs = integrator_inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const IntegratorInput& in = inputs[i++ & (kInputs - 1)];
    auto next = Integrate(in.p, in.v, kDt);
    benchmark::DoNotOptimize(next);
  }
}
BENCHMARK_TEMPLATE(integrator_step, core::integrate_exact)->Name("integrator_step/exact");
BENCHMARK_TEMPLATE(integrator_step, core::integrate_rk4)->Name("integrator_step/rk4");

// The target's state at step k of a 1 m/s drive on a circle of radius 3 m from (0, 0, 0).
core::TargetSample circle_sample(std::uint64_t k, double dt) {
  constexpr double kSpeed = 1.0, kRadius = 3.0;  // [m/s], [m]
  const double t = static_cast<double>(k) * dt;
  const double psi = kSpeed * t / kRadius;
  return {t,
          {kRadius * std::sin(psi), kRadius * (1.0 - std::cos(psi)), core::wrap_angle(psi)},
          {kSpeed, kSpeed / kRadius}};
}

// A full, never pruned history of `n` samples 2 ms apart (2 s for 1,000, 120 s for
// 60,000), so that a 1 s time gap falls inside it.
core::PathHistory circle_history(std::size_t n) {
  core::PathHistory history(n);
  for (std::size_t k = 0; k < n; ++k) history.push(circle_sample(k, 2.0 * kDt));
  return history;
}

// One iteration: one PathHistory::reference (binary search by time, then interpolation)
// on a history of range(0) samples; 1 s time gap, d0 = 0.5 m: the time term is the smaller.
void lookup_time_gap(benchmark::State& state) {
  core::PathHistory history = circle_history(static_cast<std::size_t>(state.range(0)));
  const core::Spacing spacing{1.0, 0.5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(history);  // the history may have changed: no hoisting
    auto ref = history.reference(spacing);
    benchmark::DoNotOptimize(ref);
  }
}
BENCHMARK(lookup_time_gap)->Arg(1000)->Arg(60000);

// One iteration: one PathHistory::reference under a pure 1 m distance gap (the time
// search runs against -inf, then the binary search by distance and the curvature).
void lookup_distance(benchmark::State& state) {
  core::PathHistory history = circle_history(static_cast<std::size_t>(state.range(0)));
  const core::Spacing spacing = core::Spacing::distance(1.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(history);
    auto ref = history.reference(spacing);
    benchmark::DoNotOptimize(ref);
  }
}
BENCHMARK(lookup_distance)->Arg(1000)->Arg(60000);

// A follower (2c, fixed gains, 1 s gap, d0 = 0.5 m) that has seen 2 s of its target at
// 1 kHz; its history is pruned as in the runner (about 1,000 samples kept).
core::Follower warm_follower() {
  core::Follower follower(make_tracker("2c", GainSchedule::kFixed), core::Spacing{1.0, 0.5});
  for (std::uint64_t k = 0; k <= 2000; ++k) follower.observe_target(circle_sample(k, kDt));
  return follower;
}

// One iteration: one Follower::step (reference lookup, eq. (8) error, tracker) from a
// varying own posture near the target's path; the history does not change.
void follower_step(benchmark::State& state) {
  core::Follower follower = warm_follower();
  std::array<Posture, kInputs> own{};
  {
    std::mt19937 rng(kSeed + 2);
    std::uniform_real_distribution<double> metres(-0.5, 0.5), angle(-0.5, 0.5);
    const Posture ref = follower.history().reference(follower.spacing())->pose;
    for (Posture& p : own) p = {ref.x + metres(rng), ref.y + metres(rng), ref.psi + angle(rng)};
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto out = follower.step(own[i++ & (kInputs - 1)]);
    benchmark::DoNotOptimize(out);
  }
  state.counters["history"] = static_cast<double>(follower.history().size());
}
BENCHMARK(follower_step);

// One iteration: one follower tick as the runner does it, observe_target (push + prune)
// then step, with the target advancing 1 ms on its circle each time (samples precomputed
// for one lap; the lap's tiny closing jump is harmless).
void follower_tick(benchmark::State& state) {
  core::Follower follower = warm_follower();
  constexpr std::uint64_t kLap = 18850;  // 2 pi 3 m / (1 m/s) / 1 ms, rounded
  std::vector<core::TargetSample> lap(kLap);
  for (std::uint64_t k = 0; k < kLap; ++k) lap[k] = circle_sample(k, kDt);
  const Posture own{-0.5, 0.1, 0.0};
  std::uint64_t k = 2001;
  for (auto _ : state) {
    core::TargetSample s = lap[k % kLap];
    s.t = static_cast<double>(k) * kDt;
    ++k;
    follower.observe_target(s);
    auto out = follower.step(own);
    benchmark::DoNotOptimize(out);
  }
  state.counters["history"] = static_cast<double>(follower.history().size());
}
BENCHMARK(follower_tick);

// One iteration: one whole sim::run_offline of line_scenario(range(0) followers, 0.5 m
// apart, leader on a 1 m/s circle of radius 3 m, 1 s gap, d0 = 0.5 m), 2 s at dt = 1 ms
// with controller 2c: 2,001 states of range(0) + 1 robots, each passed to a sink that only
// counts and sums. robot_steps/s counts every robot (the leader too) at every state.
void offline_runner(benchmark::State& state) {
  const int followers = static_cast<int>(state.range(0));
  const sim::Scenario scenario = sim::line_scenario(
      followers, 0.5, core::CircleProfile{1.0, 3.0}, 2.0, core::Spacing{1.0, 0.5});
  const core::ControllerSpec controller = core::paper_controller("2c");
  sim::OfflineOptions options;
  options.dt = kDt;
  std::uint64_t rows = 0;
  double sum = 0.0;
  const auto sink = [&](const sim::Row& row) {
    ++rows;
    sum += row.pose.x;
  };
  for (auto _ : state) {
    auto proximity = sim::run_offline(scenario, controller, options, sink);
    benchmark::DoNotOptimize(proximity);
  }
  benchmark::DoNotOptimize(sum);
  state.counters["robot_steps/s"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(offline_runner)->Arg(1)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);

// One iteration: the same run_offline for 0 s (one state, no world step): the fixed cost of
// a run, mostly each follower's history ring (65,536 samples by default) being allocated
// and zeroed. Subtract it from offline_runner to get the per-step cost.
void offline_runner_setup(benchmark::State& state) {
  const sim::Scenario scenario =
      sim::line_scenario(static_cast<int>(state.range(0)), 0.5, core::CircleProfile{1.0, 3.0},
                         2.0, core::Spacing{1.0, 0.5});
  const core::ControllerSpec controller = core::paper_controller("2c");
  sim::OfflineOptions options;
  options.dt = kDt;
  options.duration = 0.0;
  for (auto _ : state) {
    auto proximity = sim::run_offline(scenario, controller, options, [](const sim::Row&) {});
    benchmark::DoNotOptimize(proximity);
  }
}
BENCHMARK(offline_runner_setup)->Arg(1)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twr::bench
