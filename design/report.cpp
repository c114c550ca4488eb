#include "design/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace twr::design {
namespace {

using nlohmann::json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * fraction);
  return buf;
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "never";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double slowest_settle(const RoaResult& r) {
  double worst = NAN;
  for (const RunResult& c : r.cells) {
    if (c.outcome == Outcome::kConverged && !(c.settle_time <= worst)) worst = c.settle_time;
  }
  return worst;
}

std::string law_text(const core::ControllerSpec& spec) {
  std::ostringstream out;
  if (const auto* p = std::get_if<core::PoleSpec>(&spec.law)) {
    out << "LAS tau=" << p->tau << " zeta=" << p->zeta << " omega_n=" << p->omega_n;
  } else {
    const auto& g = std::get<core::GasGains>(spec.law);
    out << "GAS c0=" << g.c0 << " c1=" << g.c1 << " c2=" << g.c2;
  }
  return out.str();
}

}  // namespace

json settings_json(const Grid& g, const SimOptions& s) {
  return {
      {"grid", {{"radius", g.radius}, {"n_xy", g.n_xy}, {"n_psi", g.n_psi}, {"cells", g.cells()}}},
      {"dt", s.dt},
      {"horizon", s.horizon},
      {"band", s.band},
      {"saturate", s.saturate},
      {"max_wheel_speed", finite_or_null(s.envelope.max_wheel_speed)},
      {"track_width", s.envelope.track_width}};
}

json roa_run_json(const RoaRun& run) {
  const RoaResult& r = run.result;
  json by_psi = json::array();
  for (int k = 0; k < r.grid.n_psi; ++k) {
    std::size_t ok = 0;
    for (int j = 0; j < r.grid.n_xy; ++j) {
      for (int i = 0; i < r.grid.n_xy; ++i) {
        ok += r.cells[r.grid.index(i, j, k)].outcome == Outcome::kConverged ? 1 : 0;
      }
    }
    by_psi.push_back({{"psi_e_deg", r.grid.psi(k) * 180.0 / core::kPi},
                      {"fraction_converged",
                       static_cast<double>(ok) / static_cast<double>(r.grid.n_xy * r.grid.n_xy)}});
  }
  return {{"controller", run.controller},
          {"reference", std::string(reference_name(run.reference))},
          {"cells", r.cells.size()},
          {"converged", r.converged},
          {"fraction_converged", r.fraction_converged()},
          {"saturated", r.saturated},
          {"fraction_saturated", r.fraction_saturated()},
          {"no_command", r.no_command},
          {"slowest_settle_time", finite_or_null(slowest_settle(r))},
          {"by_psi", by_psi}};
}

std::string roa_run_text(const RoaRun& run, const SimOptions& sim) {
  const RoaResult& r = run.result;
  std::ostringstream out;
  out << run.controller << " on " << reference_name(run.reference) << ": " << r.converged << "/"
      << r.cells.size() << " cells converge (" << percent(r.fraction_converged()) << ")";
  if (std::isfinite(sim.envelope.max_wheel_speed)) {
    out << "; " << percent(r.fraction_saturated()) << " command outside the envelope"
        << (sim.saturate ? " (clipped)" : " (not clipped)");
  }
  if (r.no_command) out << "; " << r.no_command << " without a command (diverged)";
  out << "; slowest settling " << fixed(slowest_settle(r), 3) << " s";
  return out.str();
}

json gains_json(const GainsReport& r) {
  const core::LasGains& k = r.design.gains;
  json poles = json::array();
  for (int i = 0; i < 3; ++i) {
    poles.push_back({{"re", r.design.poles[i].real()}, {"im", r.design.poles[i].imag()}});
  }
  const char* dominant = r.dominant == DominantPart::kFirstOrder    ? "first-order"
                         : r.dominant == DominantPart::kSecondOrder ? "second-order"
                                                                    : "neither";
  return {{"tau", r.spec.tau},
          {"zeta", r.spec.zeta},
          {"omega_n", r.spec.omega_n},
          {"u_b", r.spec.u_design},
          {"K", {{k.k11, 0.0, 0.0}, {0.0, k.k22, k.k23}}},
          {"poles", poles},
          {"dominant", dominant},
          {"ratio", r.ratio},
          {"criteria_30",
           {{"k11", k.k11}, {"k23", k.k23}, {"u_b_k22", r.spec.u_design * k.k22}, {"hold", true}}}};
}

json evaluation_json(const Evaluation& e) {
  json j{{"name", e.spec.name},
         {"law", law_text(e.spec)},
         {"iae", finite_or_null(e.iae)},
         {"iae_x", e.iae_x},
         {"iae_y", e.iae_y},
         {"iae_psi", e.iae_psi},
         {"settle_time", finite_or_null(e.settle)},
         {"scenario_saturated", e.scenario_saturated},
         {"roa", e.roa ? json(*e.roa) : json(nullptr)}};
  if (const auto* p = std::get_if<core::PoleSpec>(&e.spec.law)) {
    j["tau"] = p->tau;
    j["zeta"] = p->zeta;
    j["omega_n"] = p->omega_n;
  }
  return j;
}

json tune_json(const TuneResult& r, const TuneOptions& o) {
  return {{"settings", settings_json(o.roa.grid, o.roa.sim)},
          {"roa_reference", std::string(reference_name(o.roa.reference))},
          {"min_roa", o.min_roa},
          {"evaluations", r.evaluations},
          {"roa_sweeps", r.roa_sweeps},
          {"best", r.best ? evaluation_json(*r.best) : json(nullptr)},
          {"2c", evaluation_json(r.las_2c)},
          {"3c", evaluation_json(r.gas_3c)}};
}

std::string tune_text(const TuneResult& r, const TuneOptions& o) {
  std::ostringstream out;
  out << "| design | law | IAE x_e + y_e + psi_e | IAE x_e, y_e, psi_e | settling [s] | ROA ("
      << reference_name(o.roa.reference) << ", R = " << o.roa.grid.radius << " m) |\n"
      << "|---|---|---|---|---|---|\n";
  const auto row = [&](const char* name, const Evaluation& e) {
    out << "| " << name << " | " << law_text(e.spec) << " | " << fixed(e.iae, 3) << " | "
        << fixed(e.iae_x, 3) << ", " << fixed(e.iae_y, 3) << ", " << fixed(e.iae_psi, 3) << " | "
        << fixed(e.settle, 3) << " | " << (e.roa ? percent(*e.roa) : "-") << " |\n";
  };
  if (r.best) {
    row("best found", *r.best);
  } else {
    out << "| best found | none met ROA >= " << percent(o.min_roa) << " | | | | |\n";
  }
  row("2c", r.las_2c);
  row("3c", r.gas_3c);
  return out.str();
}

}  // namespace twr::design
