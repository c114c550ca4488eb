#include "design/tune.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/metrics.hpp"
#include "core/profile.hpp"
#include "sim_world/offline.hpp"

namespace twr::design {
namespace {

void require_range(const char* name, double lo, double hi) {
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) {
    std::ostringstream msg;
    msg << name << " range must satisfy 0 < min <= max < inf (got " << lo << ".." << hi << ")";
    throw std::invalid_argument(msg.str());
  }
}

void validate(const TuneOptions& o) {
  require_range("tau", o.bounds.tau_min, o.bounds.tau_max);
  require_range("zeta", o.bounds.zeta_min, o.bounds.zeta_max);
  require_range("omega_n", o.bounds.omega_min, o.bounds.omega_max);
  if (o.coarse < 2) {
    throw std::invalid_argument("coarse must be >= 2 (got " + std::to_string(o.coarse) + ")");
  }
  if (!(o.min_roa >= 0.0 && o.min_roa <= 1.0)) {
    std::ostringstream msg;
    msg << "min_roa must be in [0, 1] (got " << o.min_roa << ")";
    throw std::invalid_argument(msg.str());
  }
  if (o.max_evaluations < 1) {
    throw std::invalid_argument("max_evaluations must be >= 1 (got " +
                                std::to_string(o.max_evaluations) + ")");
  }
}

// A point of the search in log space: log(tau), log(zeta), log(omega_n).
using LogPoint = std::array<double, 3>;

core::ControllerSpec spec_at(const LogPoint& p, double u_design) {
  return {"tuned", core::PoleSpec{std::exp(p[0]), std::exp(p[1]), std::exp(p[2]), u_design}};
}

std::string describe(const Evaluation& e) {
  char buf[200];
  if (const auto* p = std::get_if<core::PoleSpec>(&e.spec.law)) {
    std::snprintf(buf, sizeof buf, "tau=%.4g zeta=%.4g omega_n=%.4g: IAE %.4f", p->tau, p->zeta,
                  p->omega_n, e.iae);
  } else {
    std::snprintf(buf, sizeof buf, "%s: IAE %.4f", e.spec.name.c_str(), e.iae);
  }
  std::string s = buf;
  if (e.roa) {
    std::snprintf(buf, sizeof buf, ", ROA %.1f%%", 100.0 * *e.roa);
    s += buf;
  }
  return s;
}

}  // namespace

Evaluation evaluate(const core::ControllerSpec& spec, const TuneOptions& o, bool with_roa) {
  const sim::Scenario paper = sim::paper_scenario(1);  // eq. (31)
  const core::PostureError e0 =
      core::body_frame_error(paper.robots[1].start, paper.robots[0].start);
  SimOptions sim = o.roa.sim;
  sim.horizon = paper.duration;
  const ReferenceTrack ref = make_reference(ReferenceKind::kPaper, sim.horizon, sim.dt);
  core::TrackerOptions raw = o.roa.tracker;
  raw.envelope = {};  // simulate() saturates
  const core::Tracker tracker(spec, raw);
  ErrorTrace trace;
  const RunResult run = simulate(tracker, ref, e0, sim, &trace);

  Evaluation e;
  e.spec = spec;
  e.iae_x = core::iae(trace.t, trace.x_e);
  e.iae_y = core::iae(trace.t, trace.y_e);
  e.iae_psi = core::iae(trace.t, trace.psi_e);
  e.iae = e.iae_x + e.iae_y + e.iae_psi;
  e.settle = std::max({core::settling_time(trace.t, trace.x_e, sim.band),
                       core::settling_time(trace.t, trace.y_e, sim.band),
                       core::settling_time(trace.t, trace.psi_e, sim.band)});
  for (const auto* v : {&trace.x_e, &trace.y_e, &trace.psi_e}) {
    if (std::isnan(core::settling_time(trace.t, *v, sim.band))) e.settle = NAN;
  }
  if (run.outcome == Outcome::kNoCommand) e.iae = e.settle = NAN;
  e.scenario_saturated = run.saturated;
  if (with_roa) {
    RoaProblem p = o.roa;
    p.controller = spec;
    e.roa = sweep_roa(p, o.jobs).fraction_converged();
  }
  return e;
}

TuneResult tune(const TuneOptions& o, const std::function<void(const std::string&)>& log) {
  validate(o);
  TuneResult result;
  const auto say = [&](const std::string& s) {
    if (log) log(s);
  };
  result.las_2c = evaluate(core::paper_controller("2c"), o, true);
  result.gas_3c = evaluate(core::paper_controller("3c"), o, true);
  result.roa_sweeps = 2;
  say("reference 2c: " + describe(result.las_2c));
  say("reference 3c: " + describe(result.gas_3c));

  const TuneBounds& b = o.bounds;
  const LogPoint lo{std::log(b.tau_min), std::log(b.zeta_min), std::log(b.omega_min)};
  const LogPoint hi{std::log(b.tau_max), std::log(b.zeta_max), std::log(b.omega_max)};
  const auto scenario = [&](const LogPoint& p) {
    ++result.evaluations;
    return evaluate(spec_at(p, o.u_design), o, false);
  };
  // A candidate becomes the best only with a lower IAE and, swept then, enough ROA.
  const auto try_accept = [&](Evaluation e) {
    if (!(e.iae < (result.best ? result.best->iae : INFINITY))) return false;
    RoaProblem p = o.roa;
    p.controller = e.spec;
    e.roa = sweep_roa(p, o.jobs).fraction_converged();
    ++result.roa_sweeps;
    if (*e.roa + 1e-12 < o.min_roa) {
      say("  rejected (ROA below " + std::to_string(o.min_roa) + "): " + describe(e));
      return false;
    }
    result.best = e;
    say("  best so far: " + describe(e));
    return true;
  };

  // Stage 1: the coarse grid, best IAE first, until one meets the ROA constraint.
  const int n = o.coarse;
  std::vector<std::pair<LogPoint, Evaluation>> coarse;
  for (int i = 0; i < n && result.evaluations < o.max_evaluations; ++i) {
    for (int j = 0; j < n && result.evaluations < o.max_evaluations; ++j) {
      for (int k = 0; k < n && result.evaluations < o.max_evaluations; ++k) {
        LogPoint p;
        const std::array<int, 3> idx{i, j, k};
        for (int a = 0; a < 3; ++a)
          p[a] = lo[a] + (hi[a] - lo[a]) * idx[a] / static_cast<double>(n - 1);
        coarse.emplace_back(p, scenario(p));
      }
    }
  }
  say("coarse grid: " + std::to_string(coarse.size()) + " designs on the scenario");
  std::stable_sort(coarse.begin(), coarse.end(), [](const auto& a, const auto& c) {
    if (std::isnan(a.second.iae)) return false;  // diverged designs last
    return std::isnan(c.second.iae) || a.second.iae < c.second.iae;
  });
  LogPoint at{};
  for (const auto& [p, e] : coarse) {
    if (std::isnan(e.iae)) continue;
    if (try_accept(e)) {
      at = p;
      break;
    }
  }
  if (!result.best) {
    say("no design of the coarse grid meets the ROA constraint");
    return result;
  }
  // Stage 2: compass search in log space from there.
  LogPoint step;
  for (int a = 0; a < 3; ++a) step[a] = std::max((hi[a] - lo[a]) / (n - 1) / 2.0, 0.02);
  const double kMinStep = 0.01;  // ~1 % in the parameter
  while (result.evaluations < o.max_evaluations) {
    bool moved = false;
    for (int a = 0; a < 3 && !moved && result.evaluations < o.max_evaluations; ++a) {
      for (double dir : {-1.0, 1.0}) {
        LogPoint p = at;
        p[a] = std::clamp(p[a] + dir * step[a], lo[a], hi[a]);
        if (p == at || result.evaluations >= o.max_evaluations) continue;
        if (try_accept(scenario(p))) {
          at = p;
          moved = true;
          break;
        }
      }
    }
    if (moved) continue;
    bool finer = false;
    for (int a = 0; a < 3; ++a) {
      step[a] /= 2.0;
      finer = finer || step[a] >= kMinStep;
    }
    if (!finer) break;
  }
  say("search done: " + std::to_string(result.evaluations) + " designs, " +
      std::to_string(result.roa_sweeps) + " ROA sweeps; best " + describe(*result.best));
  return result;
}

}  // namespace twr::design
