#include "bench/twr_bench/headway.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "bench/twr_bench/common.hpp"
#include "bench/twr_bench/convoy_run.hpp"
#include "core/controllers.hpp"
#include "core/defaults.hpp"
#include "core/headway.hpp"
#include "sim_world/offline.hpp"

namespace twr::bench {
namespace {

using detail::jnum;
using detail::num;

// The tracker's x_e gain: k11 of a LAS design, c1 of a GAS law.
double x_gain(const core::ControllerSpec& spec) {
  if (const auto* gas = std::get_if<core::GasGains>(&spec.law)) return gas->c1;
  core::LasConfig config;
  config.poles = std::get<core::PoleSpec>(spec.law);
  return core::LasTracker(config).gains_at(1.0).k11;
}

struct ChainFigures {
  double worst_l2_ratio = 0, worst_peak_ratio = 0, closest = 0;
};

// A stop-and-go chain at headway h: the largest per-link ratio of the x_e L2 norms and
// peaks, and the closest approach. x_e is taken to the true reference (each follower's
// reference replayed on its target's true states, as twr-bench sweep scores a recording).
ChainFigures chain(const std::string& controller, double h, double delay_s,
                   const HeadwayOptions& o) {
  const core::Spacing spacing{h, o.d0, core::SpacingPolicy::kHeadway};
  sim::Scenario s =
      sim::line_scenario(o.followers, o.d0, core::StopAndGoProfile{}, o.duration_s, spacing);
  s.limits.max_wheel_speed = core::kDefaultWheelSpeed;
  s.limits.max_wheel_accel = core::kDefaultWheelAccel;
  sim::OfflineOptions opt;
  opt.dt = o.dt;
  opt.impairment.delay_s = delay_s;
  std::vector<core::SpacingReference> truth;
  for (int i = 0; i < o.followers; ++i) {
    truth.emplace_back(
        spacing, core::DriveLimits{opt.tracker.envelope.max_wheel_speed, s.limits.max_wheel_accel},
        1 << 14);
  }
  std::vector<sim::Row> step(static_cast<std::size_t>(o.followers) + 1);
  std::map<int, double> l2, peak;
  const sim::Proximity near =
      sim::run_offline(s, core::paper_controller(controller), opt, [&](const sim::Row& r) {
        step[static_cast<std::size_t>(r.robot)] = r;
        if (r.robot != o.followers) return;  // the step's last row
        for (int i = 1; i <= o.followers; ++i) {
          const sim::Row& own = step[static_cast<std::size_t>(i)];
          const sim::Row& tgt = step[static_cast<std::size_t>(i - 1)];
          core::SpacingReference& ref = truth[static_cast<std::size_t>(i - 1)];
          ref.observe({tgt.t, tgt.pose, tgt.velocity});
          const auto at = ref.at(own.pose);
          if (!at) continue;
          const double x_e = core::body_frame_error(own.pose, at->pose).x_e;
          l2[i] += x_e * x_e * o.dt;
          peak[i] = std::max(peak[i], std::abs(x_e));
        }
      });
  ChainFigures f;
  f.closest = near.min_distance;
  for (int i = 2; i <= o.followers; ++i) {
    f.worst_l2_ratio = std::max(f.worst_l2_ratio, std::sqrt(l2[i] / l2[i - 1]));
    f.worst_peak_ratio = std::max(f.worst_peak_ratio, peak[i] / peak[i - 1]);
  }
  return f;
}

}  // namespace

nlohmann::json run_headway(const HeadwayOptions& o) {
  nlohmann::json rows = nlohmann::json::array();
  Table t({"controller", "k [1/s]", "delay [ms]", "predicted h_min [s]", "measured h_min [s]",
           "ratios at 0.5 s (L2 / peak)", "closest at 0.5 s [m]"});
  for (const std::string& c : o.controllers) {
    const double k = x_gain(core::paper_controller(c));
    for (const double d : o.delays_ms) {
      progress("headway: " + c + ", delay " + num(d) + " ms ...");
      const double tau = o.dt + d / 1000.0;
      const double predicted = core::min_string_stable_headway(k, tau);
      // Measured: the smallest h on a 0.01 s grid whose every link ratio (L2 and peak) is <= 1.
      const auto stable = [&](double h) {
        const ChainFigures f = chain(c, h, d / 1000.0, o);
        return f.worst_l2_ratio <= 1.0 && f.worst_peak_ratio <= 1.0;
      };
      double lo = 0.0, hi = 2.0;
      double measured = std::numeric_limits<double>::infinity();
      if (stable(hi)) {
        while (hi - lo > 0.01) {
          const double mid = 0.5 * (lo + hi);
          (stable(mid) ? hi : lo) = mid;
        }
        measured = hi;
      }
      const ChainFigures at_default = chain(c, 0.5, d / 1000.0, o);
      t.row({c, fmt(k, 0), num(d), fmt(predicted, 3), fmt(measured, 2),
             fmt(at_default.worst_l2_ratio, 3) + " / " + fmt(at_default.worst_peak_ratio, 3),
             fmt(at_default.closest, 3)});
      rows.push_back({{"controller", c},
                      {"k", k},
                      {"delay_ms", d},
                      {"predicted_h_min_s", jnum(predicted)},
                      {"measured_h_min_s", jnum(measured)},
                      {"l2_ratio_at_default", at_default.worst_l2_ratio},
                      {"peak_ratio_at_default", at_default.worst_peak_ratio},
                      {"closest_at_default_m", at_default.closest}});
    }
  }
  std::printf(
      "headway: smallest string-stable time headway, %d followers behind a stop-and-go leader, dt "
      "%g s, "
      "uncompensated input delay; predicted from |G(jw)| <= 1 with tau = dt + delay, measured as "
      "the "
      "smallest h (0.01 s grid) with every link's L2 and peak |x_e| ratio <= 1\n\n",
      o.followers, o.dt);
  t.print();
  return {{"followers", o.followers}, {"dt_s", o.dt}, {"rows", rows}};
}

}  // namespace twr::bench
