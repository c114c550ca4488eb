// The lockstep world's loop: the DDS listener thread that delivers the last answer of
// step k carries out the step (LiveRun::on_command, under its lock): no hand-off to
// another thread per step. This thread only ticks the WorldLoop every resend period (a
// re-send of a stalled step, a silent robot) and passes a stop on.

#include "sim_world/live_world.hpp"

#include <chrono>

#include "sim_world/live_run.hpp"

namespace twr::sim {

LiveSummary::Percentiles percentiles(const core::LatencyHistogram& h) {
  return {h.count(),          h.percentile(0.5),   h.percentile(0.9),
          h.percentile(0.99), h.percentile(0.999), h.max()};
}

LiveSummary run_lockstep_world(const LiveConfig& c) {
  LiveRun run(c, /*lockstep=*/true);
  if (!run.discover()) {
    LiveSummary summary;
    summary.interrupted = true;
    return summary;
  }
  run.start();
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(c.resend_period_s));
  while (run.wait(period)) run.tick();
  return run.finish();
}

}  // namespace twr::sim
