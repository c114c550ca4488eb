#include "cli/controller_flags.hpp"

#include <cmath>
#include <stdexcept>

#include "cli/text.hpp"

namespace twr::cli {

void add_controller_flags(CLI::App& app, ControllerFlags& f) {
  const std::string group = "Controller";
  app.add_option("--controller", f.controller,
                 "Table I/II controller: 1a 1b 1c 2a 2b 2c (LAS) or 3a 3b 3c (GAS)")
      ->capture_default_str()
      ->group(group);
  app.add_option("--tau", f.tau, "custom LAS: first-order time constant [s], > 0")->group(group);
  app.add_option("--zeta", f.zeta, "custom LAS: damping [-], > 0")->group(group);
  app.add_option("--omega-n", f.omega_n, "custom LAS: natural frequency [rad/s], > 0")
      ->group(group);
  app.add_option("--u-design", f.u_design, "custom LAS: design speed [m/s], != 0 (default 1)")
      ->group(group);
  app.add_option("--c0", f.c0, "custom GAS: c0 [1/m^2], > 0")->group(group);
  app.add_option("--c1", f.c1, "custom GAS: c1 [1/s], > 0")->group(group);
  app.add_option("--c2", f.c2, "custom GAS: c2 [1/s], > 0")->group(group);
  app.add_option("--schedule", f.schedule,
                 "LAS gains: 'fixed' at the design speed (the paper) or 'scheduled' on u_b")
      ->check(CLI::IsMember({"fixed", "scheduled"}))
      ->capture_default_str()
      ->group(group);
  app.add_option("--u-floor", f.u_floor, "scheduled LAS: smallest |u_b| designed at [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-wheel-speed", f.max_wheel_speed,
                 "saturate commands to this wheel speed [m/s] (default: none)")
      ->check(CLI::PositiveNumber)
      ->group(group);
  app.add_option("--track-width", f.track_width, "wheel track for saturation [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
}

namespace {

// A gain flag given as a number that is not finite, or <= 0 where > 0 is required.
void require(const char* flag, const std::optional<double>& v, bool positive) {
  if (!v) return;
  if (!std::isfinite(*v) || (positive && !(*v > 0.0))) {
    throw std::invalid_argument(std::string(flag) + " must be " +
                                (positive ? "finite and > 0" : "finite") + " (got " +
                                number_text(*v) + ")");
  }
}

}  // namespace

core::ControllerSpec controller_spec(const ControllerFlags& f) {
  // tau, zeta, omega_n and u_design may break the criteria (30) only together: the
  // design below names them; the GAS gains must each be > 0.
  require("--tau", f.tau, false);
  require("--zeta", f.zeta, false);
  require("--omega-n", f.omega_n, false);
  require("--u-design", f.u_design, false);
  require("--c0", f.c0, true);
  require("--c1", f.c1, true);
  require("--c2", f.c2, true);
  const bool custom_las = f.tau || f.zeta || f.omega_n || f.u_design;
  const bool custom_gas = f.c0 || f.c1 || f.c2;
  if (custom_las && custom_gas) {
    throw std::invalid_argument(
        "give either LAS gains (--tau --zeta --omega-n --u-design) or GAS gains "
        "(--c0 --c1 --c2), not both");
  }
  core::ControllerSpec base = core::paper_controller(f.controller);
  if (custom_las) {
    core::PoleSpec p = std::holds_alternative<core::PoleSpec>(base.law)
                           ? std::get<core::PoleSpec>(base.law)
                           : std::get<core::PoleSpec>(core::paper_controller("2c").law);
    p.tau = f.tau.value_or(p.tau);
    p.zeta = f.zeta.value_or(p.zeta);
    p.omega_n = f.omega_n.value_or(p.omega_n);
    p.u_design = f.u_design.value_or(p.u_design);
    try {
      (void)core::design_las_gains(p);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--tau " + number_text(p.tau) + " --zeta " + number_text(p.zeta) +
                                  " --omega-n " + number_text(p.omega_n) + " --u-design " +
                                  number_text(p.u_design) +
                                  " give no stable LAS design: " + e.what());
    }
    return {"custom-las", p};
  }
  if (custom_gas) {
    core::GasGains g = std::holds_alternative<core::GasGains>(base.law)
                           ? std::get<core::GasGains>(base.law)
                           : std::get<core::GasGains>(core::paper_controller("3c").law);
    g.c0 = f.c0.value_or(g.c0);
    g.c1 = f.c1.value_or(g.c1);
    g.c2 = f.c2.value_or(g.c2);
    return {"custom-gas", g};
  }
  return base;
}

core::TrackerOptions tracker_options(const ControllerFlags& f) {
  core::TrackerOptions o;
  o.schedule = f.schedule == "scheduled" ? core::GainSchedule::kScheduled
                                         : core::GainSchedule::kFixed;
  o.u_floor = f.u_floor;
  o.envelope = {f.max_wheel_speed, f.track_width};
  return o;
}

}  // namespace twr::cli
