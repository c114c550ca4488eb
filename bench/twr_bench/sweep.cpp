// twr-bench sweep: convoys with injected input delay and loss (bench/README.md "sweep").
#include "bench/twr_bench/sweep.hpp"

#include <filesystem>

#include "bench/twr_bench/convoy_run.hpp"
#include "bench/twr_bench/sweep_plot.hpp"
#include "plot/convoy_score.hpp"
#include "plot/recording.hpp"

namespace twr::bench {

using namespace detail;

namespace {

// The spacing every run uses (the followers' and the world's line defaults).
const core::Spacing kSpacing{};

SweepPoint make_point(const std::string& axis, const std::string& controller, bool compensate, double delay_ms,
                      double loss_pct) {
  SweepPoint p;
  p.axis = axis;
  p.controller = controller;
  p.compensate = compensate;
  p.delay_ms = delay_ms;
  p.loss_pct = loss_pct;
  return p;
}

std::string label(const SweepPoint& p) {
  std::string s = p.axis + " " + p.controller + (p.compensate ? " +comp" : "") +
                  (p.axis == "string" ? " " + p.policy : "") + ", delay " + num(p.delay_ms) +
                  " ms, loss " + num(p.loss_pct) + " %" + (p.realtime ? ", real time" : "");
  return s;
}

// Runs one convoy and scores its recording.
void run_point(Context& ctx, const SweepOptions& o, SweepPoint& p) {
  const int domain = ctx.domain();
  const auto dds = dds_args(domain);
  const int followers = p.axis == "string" ? o.string_followers : o.followers;
  const double duration = p.axis == "string" ? o.duration_s + 10.0 : o.duration_s;
  ConvoySpec s;
  s.tag = "sweep-" + std::to_string(p.index) + "-d" + std::to_string(domain);
  const std::string record = ctx.logs + "/" + s.tag + ".csv";
  std::vector<std::string> world = p.realtime ? std::vector<std::string>{"--rate", num(1.0 / o.dt)}
                                              : std::vector<std::string>{"--lockstep", "--dt", num(o.dt)};
  const bool string_run = p.axis == "string";
  core::Spacing spacing = string_run ? core::Spacing{o.string_gap_s, o.string_d0} : kSpacing;
  spacing.policy = core::parse_spacing_policy(p.policy);
  s.world = concat(concat(world, {"--scenario", "line", "--followers", std::to_string(followers), "--duration",
                                  num(duration), "--line-spacing", num(spacing.d0), "--record", record,
                                  "--start-timeout", "60"}),
                   dds);
  s.leader = p.axis == "string" ? std::vector<std::string>{"--profile", "stop-and-go"}
                                : std::vector<std::string>{"--profile", "figure8", "--radius", "3"};
  s.leader = concat(concat(s.leader, {"--start-timeout", "60"}), dds);
  s.follower = {"--controller", p.controller, "--gap-s", num(spacing.gap_s), "--d0", num(spacing.d0),
                "--spacing-policy", p.policy,
                "--start-timeout", "60", "--delay", num(p.delay_ms / 1000.0),
                "--loss", num(p.loss_pct), "--impair-seed", "1"};
  if (p.delay_ms > 0 && o.jitter_ms > 0) s.follower = concat(s.follower, {"--jitter", num(o.jitter_ms / 1000.0)});
  if (p.compensate) s.follower.push_back("--compensate");
  s.follower = concat(s.follower, dds);
  s.followers = followers;
  s.timeout_s = p.realtime ? duration + 90.0 : 300.0;
  s.collision_ok = true;  // a collision is a result: unstable
  const auto started = SteadyClock::now();
  {
    Convoy convoy(ctx, s);
    p.error = convoy.run();
    p.collision = convoy.collision();
  }
  p.wall_s = seconds_since(started);
  if (p.error.empty()) {
    try {
      const plot::Recording rec = plot::read_recording(record);
      p.score = plot::score_convoy(rec, spacing, o.settle_s);
      p.closest_m = plot::closest_approach(rec);
    } catch (const std::exception& e) {
      p.error = e.what();
    }
  }
  p.stable = p.error.empty() && !p.collision && std::isfinite(p.score.worst_max_error) &&
             p.score.worst_max_error < o.unstable_m;
  if (!ctx.keep_logs) std::filesystem::remove(record);
}

nlohmann::json point_json(const SweepPoint& p) {
  nlohmann::json per = nlohmann::json::array();
  for (const plot::FollowerScore& f : p.score.followers) {
    per.push_back({{"id", f.id}, {"position", f.position}, {"max_error_m", jnum(f.max_error)},
                   {"rms_error_m", jnum(f.rms_error)}, {"spacing_l2", jnum(f.spacing_l2)},
                   {"string_ratio", jnum(f.string_ratio)}, {"peak_x_e_m", jnum(f.peak_x_e)},
                   {"peak_ratio", jnum(f.peak_ratio)}});
  }
  return {{"axis", p.axis}, {"controller", p.controller}, {"compensate", p.compensate},
          {"delay_ms", p.delay_ms}, {"loss_pct", p.loss_pct}, {"realtime", p.realtime},
          {"stable", p.stable}, {"collision", p.collision}, {"error", p.error},
          {"worst_max_error_m", jnum(p.score.worst_max_error)}, {"worst_rms_error_m", jnum(p.score.worst_rms_error)},
          {"max_string_ratio", jnum(p.score.max_string_ratio)}, {"max_peak_ratio", jnum(p.score.max_peak_ratio)},
          {"policy", p.policy}, {"closest_m", jnum(p.closest_m)}, {"wall_s", p.wall_s}, {"followers", per}};
}

std::string cell(const SweepPoint& p) {
  if (!p.error.empty()) return "failed";
  const std::string v = fmt(p.score.worst_rms_error * 1000.0, 1) + " / " + fmt(p.score.worst_max_error * 1000.0, 1);
  return p.stable ? v : v + (p.collision ? " COLLISION" : " UNSTABLE");
}

// One table for one axis: a row per grid value, a column per curve.
void print_axis(const std::vector<SweepPoint>& points, const std::vector<Curve>& curves, const std::string& axis,
                const std::vector<double>& values) {
  std::vector<std::string> header{axis == "delay" ? "delay [ms]" : "loss [%]"};
  for (const Curve& c : curves) header.push_back(c.name() + " rms / max [mm]");
  Table t(header);
  for (const double v : values) {
    std::vector<std::string> row{num(v)};
    for (const Curve& c : curves) {
      const SweepPoint* p = find_point(points, axis, c, v, false);
      row.push_back(p ? cell(*p) : "-");
    }
    t.row(row);
  }
  std::printf("sweep: %s (lockstep; error to the true reference after t = settle, worst follower)\n\n",
              axis.c_str());
  t.print();
}

}  // namespace

nlohmann::json run_sweep(Context& ctx, const SweepOptions& o) {
  std::vector<Curve> curves;
  for (const std::string& c : o.controllers) {
    for (const bool comp : {false, true}) curves.push_back({c, comp});
  }
  std::vector<SweepPoint> points;
  for (const Curve& c : curves) {
    for (const double d : o.delays_ms) points.push_back(make_point("delay", c.controller, c.compensate, d, 0));
    for (const double l : o.losses_pct) points.push_back(make_point("loss", c.controller, c.compensate, 0, l));
  }
  if (o.realtime) {
    for (const Curve& c : curves) {
      points.push_back(make_point("delay", c.controller, c.compensate, o.spot_delay_ms, 0));
      points.back().realtime = true;
      points.push_back(make_point("loss", c.controller, c.compensate, 0, o.spot_loss_pct));
      points.back().realtime = true;
    }
  }
  if (o.string_runs) {
    for (const std::string& policy : o.string_policies) {
      for (const std::string& c : o.controllers) {
        points.push_back(make_point("string", c, false, 0, 0));
        points.push_back(make_point("string", c, false, o.string_delay_ms, 0));
        points.push_back(make_point("string", c, true, o.string_delay_ms, 0));
        for (std::size_t i = points.size() - 3; i < points.size(); ++i) points[i].policy = policy;
      }
    }
    if (o.realtime) {  // the headway chain's spot check in real time
      points.push_back(make_point("string", o.controllers.front(), false, o.string_delay_ms, 0));
      points.back().realtime = true;
    }
  }
  const auto started = SteadyClock::now();
  for (std::size_t i = 0; i < points.size(); ++i) {
    SweepPoint& p = points[i];
    p.index = static_cast<int>(i + 1);
    const double elapsed = seconds_since(started);
    const std::string eta = i == 0 ? "" : ", about " + fmt(elapsed / static_cast<double>(i) *
                                                           static_cast<double>(points.size() - i)) + " s left";
    progress("sweep " + std::to_string(i + 1) + " of " + std::to_string(points.size()) + ": " + label(p) + eta +
             " ...");
    run_point(ctx, o, p);
    if (!p.error.empty()) {
      ctx.failed = true;
      progress("sweep: " + label(p) + ": " + p.error);
    }
  }

  print_axis(points, curves, "delay", o.delays_ms);
  print_axis(points, curves, "loss", o.losses_pct);
  nlohmann::json limits = nlohmann::json::array();
  Table lt({"curve", "stable up to delay [ms]", "first unstable [ms]", "stable up to loss [%]", "first unstable [%]"});
  for (const Curve& c : curves) {
    const StabilityLimit d = stability_limit(points, "delay", c, o.delays_ms);
    const StabilityLimit l = stability_limit(points, "loss", c, o.losses_pct);
    lt.row({c.name(), fmt(d.stable_up_to, 0), fmt(d.first_unstable, 0), fmt(l.stable_up_to, 0),
            fmt(l.first_unstable, 0)});
    limits.push_back({{"curve", c.name()}, {"delay_stable_up_to_ms", jnum(d.stable_up_to)},
                      {"delay_first_unstable_ms", jnum(d.first_unstable)}, {"loss_stable_up_to_pct", jnum(l.stable_up_to)},
                      {"loss_first_unstable_pct", jnum(l.first_unstable)}});
  }
  std::printf("sweep: where the convoy stops being stable (worst max error >= %g m, or a collision)\n\n",
              o.unstable_m);
  lt.print();

  if (o.realtime) {
    Table rt({"curve", "point", "lockstep rms [mm]", "real time rms [mm]", "real time / lockstep"});
    for (const SweepPoint& p : points) {
      if (!p.realtime) continue;
      const SweepPoint* l = find_point(points, p.axis, {p.controller, p.compensate},
                                       p.axis == "delay" ? p.delay_ms : p.loss_pct, false);
      const double a = l ? l->score.worst_rms_error : kNaN, b = p.score.worst_rms_error;
      rt.row({Curve{p.controller, p.compensate}.name(),
              p.axis == "delay" ? num(p.delay_ms) + " ms" : num(p.loss_pct) + " %", fmt(a * 1000.0, 1),
              p.error.empty() ? fmt(b * 1000.0, 1) : "failed", fmt(b / a, 2)});
    }
    std::printf("sweep: real-time spot checks (world at %g Hz, wall-clock impairment)\n\n", 1.0 / o.dt);
    rt.print();
  }
  if (o.string_runs) {
    std::vector<std::string> header{"policy", "controller", "delay [ms]", "comp", "mode"};
    for (int i = 2; i <= std::min(o.string_followers, 10); ++i) header.push_back("f" + std::to_string(i));
    header.push_back("max L2");
    header.push_back("max peak");
    header.push_back("closest [m]");
    header.push_back("worst max error [m]");
    Table st(header);
    for (const SweepPoint& p : points) {
      if (p.axis != "string") continue;
      std::vector<std::string> row{p.policy, p.controller, num(p.delay_ms), p.compensate ? "yes" : "no",
                                   p.realtime ? "real time" : "lockstep"};
      // Per link: the L2 ratio (at most 9 columns; the JSON has every link).
      for (const plot::FollowerScore& f : p.score.followers) {
        if (f.position >= 2 && row.size() < 5 + 9) row.push_back(fmt(f.string_ratio, 2));
      }
      row.resize(header.size() - 4, "-");
      row.push_back(p.error.empty() ? fmt(p.score.max_string_ratio, 2) : "failed");
      row.push_back(p.error.empty() ? fmt(p.score.max_peak_ratio, 2) : "failed");
      row.push_back(fmt(p.closest_m, 3));
      row.push_back(fmt(p.score.worst_max_error, 3) + (p.collision ? " COLLISION" : ""));
      st.row(row);
    }
    std::printf("sweep: string stability, %d robots behind a stop-and-go leader, gap %g s, d0 %g m: "
                "||e_i||_2 / ||e_(i-1)||_2 of the spacing error per link, and the largest L2 and peak |x_e| "
                "ratios over every link (> 1: grows down the chain)\n\n",
                o.string_followers + 1, o.string_gap_s, o.string_d0);
    st.print();
  }

  nlohmann::json out{{"dt_s", o.dt}, {"duration_s", o.duration_s}, {"settle_s", o.settle_s},
                     {"unstable_m", o.unstable_m}, {"jitter_ms", o.jitter_ms}, {"limits", limits}};
  for (const SweepPoint& p : points) out["points"].push_back(point_json(p));
  try {
    const auto pngs = write_sweep_plots(o.out_dir, points, curves, o);
    for (const std::string& png : pngs) progress("sweep: wrote " + (std::filesystem::path(o.out_dir) / png).string());
    out["pngs"] = pngs;
  } catch (const std::exception& e) {
    progress(std::string("sweep: plots failed: ") + e.what());
    ctx.failed = true;
  }
  return out;
}

}  // namespace twr::bench
