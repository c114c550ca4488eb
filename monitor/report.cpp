#include "monitor/report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace twr::monitor {
namespace {

nlohmann::json latency(const LatencySummary& h) {
  return {{"n", h.n},          {"p50_us", h.p50}, {"p90_us", h.p90},  {"p99_us", h.p99},
          {"p999_us", h.p999}, {"max_us", h.max}, {"mean_us", h.mean}};
}

nlohmann::json drops(const twr::SampleDrops& d) {
  nlohmann::json out{{"total", d.total()}};
  for (std::size_t i = 0; i < guard::kReasons; ++i) out[kDropKeys[i]] = d.by_reason()[i];
  out["last"] = d.last_detail().to_string();
  return out;
}

// NaN is not JSON: null instead.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

std::string json_report(const Snapshot& s, int domain, double duration_s) {
  nlohmann::json out;
  out["domain"] = domain;
  out["duration_s"] = duration_s;
  if (s.roster) {
    out["run_state"] = static_cast<int>(s.roster->state());
    out["lockstep"] = s.roster->lockstep();
    out["dt_s"] = s.roster->dt();
  }
  if (s.world) {
    out["world"] = {{"seq", s.world->seq()},
                    {"sim_time_s", s.world->sim_time()},
                    {"rate_hz", s.world->rate_hz()},
                    {"late_steps", s.world->late_steps()},
                    {"overruns", s.world->overruns()},
                    {"loop_p50_us", s.world->loop_p50_us()},
                    {"loop_p99_us", s.world->loop_p99_us()},
                    {"cmd_drops", drops(s.world->cmd_drops())}};
  }
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotView& v : s.robots) {
    nlohmann::json r{{"id", v.id},
                     {"role", v.leader ? "leader" : "follower"},
                     {"target", v.target},
                     {"states", v.states},
                     {"commands", v.commands},
                     {"bad_samples", v.bad_samples},
                     {"state_rate_hz", v.state_rate_hz},
                     {"state_hop", latency(v.state_hop)},
                     {"cmd_hop", latency(v.cmd_hop)},
                     {"loop", latency(v.loop)},
                     {"jitter_us",
                      {{"stddev", v.interarrival.stddev},
                       {"p99_minus_p50", v.interarrival.p99 - v.interarrival.p50}}},
                     {"max_error_m", v.max_error_m},
                     {"gap_m", number(v.gap_m)},
                     {"health", health_name(v.health)},
                     {"stale_events", v.stale_events}};
    if (v.state) {
      r["last_state"] = {{"seq", v.state->seq()}, {"sim_time", v.state->sim_time()},
                         {"x", v.state->x()},     {"y", v.state->y()},
                         {"psi", v.state->psi()}, {"u", v.state->u()},
                         {"r", v.state->r()}};
    }
    if (v.cmd && v.cmd->has_error()) {
      r["last_error"] = {{"x_e", v.cmd->x_e()}, {"y_e", v.cmd->y_e()}, {"psi_e", v.cmd->psi_e()}};
    }
    if (v.link) {
      r["late_steps"] = v.link->late_steps();
      r["cmd_drops"] = v.link->cmd_drops();
      r["cmd_writers"] = v.link->cmd_writers();
    }
    if (std::isfinite(v.string_ratio)) r["string_ratio"] = v.string_ratio;
    if (v.status) {
      r["controller"] = v.status->controller().to_string();
      r["status_health"] = static_cast<int>(v.status->health());
      r["status_detail"] = v.status->detail().to_string();
      r["state_drops"] = drops(v.status->state_drops());
      r["commands_sent"] = v.status->commands_sent();
      r["tracker_loop_mean_us"] = v.status->loop_mean_us();
      r["tracker_loop_max_us"] = v.status->loop_max_us();
      r["own_state_hop"] = {{"p50_us", v.status->hop_p50_us()},
                            {"p99_us", v.status->hop_p99_us()},
                            {"max_us", v.status->hop_max_us()}};
      r["own_jitter_us"] = {{"stddev", v.status->jitter_us()},
                            {"p99_minus_p50", v.status->jitter_p99_p50_us()}};
      if (!v.leader) {
        r["spacing_l2"] = v.status->spacing_l2();
        r["safety_binds"] = v.status->safety_binds();
        r["inputs"] = {{"age_ms", v.status->input_age_ms()},
                       {"dropped", v.status->inputs_dropped()},
                       {"held_steps", v.status->held_steps()}};
      }
    }
    robots.push_back(r);
  }
  out["robots"] = robots;
  nlohmann::json alerts = nlohmann::json::array();
  for (const Alert& a : s.alerts) alerts.push_back(a.text);
  out["alerts"] = alerts;
  out["bad_rosters"] = s.bad_rosters;
  // Text from the wire (a status detail) may not be UTF-8: replaced, never thrown.
  return out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace twr::monitor
