// The real-time world's loop: sleeps to each step's absolute deadline (clock_nanosleep
// TIMER_ABSTIME on CLOCK_MONOTONIC) and ticks the WorldLoop, which steps, brakes and
// removes robots (LiveRun carries out its actions).

#include <time.h>

#include <cerrno>

#include "sim_world/live_run.hpp"
#include "sim_world/live_world.hpp"

namespace twr::sim {
namespace {

// Sleeps until `deadline_ns`; a signal cuts it short when `stop` says so.
void sleep_until(std::int64_t deadline_ns, const LiveRun& run) {
  timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000),
              static_cast<long>(deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (run.stop_requested()) return;
  }
}

}  // namespace

LiveSummary run_realtime_world(const LiveConfig& c) {
  LiveRun run(c, /*lockstep=*/false);
  if (!run.discover()) {
    LiveSummary summary;
    summary.interrupted = true;
    summary.late_per_robot.assign(c.robots.size(), 0);
    return summary;
  }
  run.start();
  while (!run.ended()) {
    sleep_until(run.next_deadline(), run);
    run.tick();
  }
  return run.finish();
}

}  // namespace twr::sim
