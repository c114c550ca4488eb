#include "design/roa.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace twr::design {
namespace {

double centre(double lo, double hi, int i, int n) {
  return lo + (hi - lo) * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
}

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream msg;
  msg << field << " must be " << rule << " (got " << value << ")";
  throw std::invalid_argument(msg.str());
}

}  // namespace

void Grid::validate() const {
  require(radius > 0.0 && std::isfinite(radius), "grid radius", radius, "finite and > 0");
  require(n_xy >= 1, "grid n_xy", n_xy, ">= 1");
  require(n_psi >= 1, "grid n_psi", n_psi, ">= 1");
}

std::size_t Grid::cells() const {
  return static_cast<std::size_t>(n_xy) * static_cast<std::size_t>(n_xy) *
         static_cast<std::size_t>(n_psi);
}

double Grid::x(int i) const { return centre(-radius, radius, i, n_xy); }
double Grid::psi(int k) const { return centre(-core::kPi, core::kPi, k, n_psi); }

std::size_t Grid::index(int i, int j, int k) const {
  const auto n = static_cast<std::size_t>(n_xy);
  return (static_cast<std::size_t>(k) * n + static_cast<std::size_t>(j)) * n +
         static_cast<std::size_t>(i);
}

core::PostureError Grid::error(std::size_t index) const {
  const auto n = static_cast<std::size_t>(n_xy);
  const auto i = static_cast<int>(index % n);
  const auto j = static_cast<int>((index / n) % n);
  const auto k = static_cast<int>(index / (n * n));
  return {x(i), x(j), psi(k)};
}

int Grid::nearest_psi(double value) const {
  int best = 0;
  for (int k = 1; k < n_psi; ++k) {
    if (std::abs(psi(k) - value) < std::abs(psi(best) - value)) best = k;
  }
  return best;
}

double RoaResult::fraction_converged() const {
  return cells.empty() ? 0.0 : static_cast<double>(converged) / static_cast<double>(cells.size());
}

double RoaResult::fraction_saturated() const {
  return cells.empty() ? 0.0 : static_cast<double>(saturated) / static_cast<double>(cells.size());
}

int default_jobs() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

RoaResult sweep_roa(const RoaProblem& p, int jobs, const ProgressFn& progress) {
  if (jobs < 1) throw std::invalid_argument("jobs must be >= 1 (got " + std::to_string(jobs) + ")");
  p.grid.validate();
  require(p.sim.band > 0.0 && std::isfinite(p.sim.band), "band", p.sim.band, "finite and > 0");
  p.sim.envelope.validate();
  core::TrackerOptions raw = p.tracker;
  raw.envelope = {};  // simulate() applies the envelope itself, to flag clipping
  const core::Tracker tracker(p.controller, raw);
  const ReferenceTrack ref = make_reference(p.reference, p.sim.horizon, p.sim.dt);

  RoaResult result;
  result.grid = p.grid;
  result.cells.resize(p.grid.cells());
  const std::size_t total = result.cells.size();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex mutex;
  std::condition_variable finished;
  constexpr std::size_t kChunk = 8;  // cells a worker takes at a time
  const auto work = [&] {
    for (;;) {
      const std::size_t begin = next.fetch_add(kChunk);
      if (begin >= total) return;
      const std::size_t end = std::min(begin + kChunk, total);
      for (std::size_t c = begin; c < end; ++c) {
        result.cells[c] = simulate(tracker, ref, p.grid.error(c), p.sim);
      }
      if (done.fetch_add(end - begin) + (end - begin) == total) {
        const std::lock_guard<std::mutex> lock(mutex);
        finished.notify_all();
      }
    }
  };
  const std::size_t workers =
      std::min(static_cast<std::size_t>(jobs), (total + kChunk - 1) / kChunk);
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < workers; ++w) threads.emplace_back(work);
  if (progress) {
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(250),
                              [&] { return done.load() == total; })) {
      progress(done.load(), total);
    }
  }
  for (auto& t : threads) t.join();
  if (progress) progress(total, total);

  for (const RunResult& r : result.cells) {
    result.converged += r.outcome == Outcome::kConverged ? 1 : 0;
    result.saturated += r.saturated ? 1 : 0;
    result.no_command += r.outcome == Outcome::kNoCommand ? 1 : 0;
  }
  return result;
}

}  // namespace twr::design
