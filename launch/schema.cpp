#include "launch/schema.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cli/dds_flags.hpp"
#include "comm/transport.hpp"
#include "launch/launch_config.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/sim_flags.hpp"

namespace twr::launch {
namespace {

constexpr double kIntMax = std::numeric_limits<int>::max();

constexpr std::array<std::string_view, 9> kControllers{"1a", "1b", "1c", "2a", "2b",
                                                       "2c", "3a", "3b", "3c"};
constexpr std::array<std::string_view, 2> kModes{"realtime", "lockstep"};
constexpr std::array<std::string_view, 2> kScenarios{"line", "paper"};
constexpr std::array<std::string_view, 5> kProfiles{"paper", "circle", "figure8", "stop-and-go",
                                                    "waypoints"};
constexpr std::array<std::string_view, 2> kRestarts{"never", "on-failure"};
constexpr std::array<std::string_view, 3> kDiscoveries{"auto", "simple", "server"};
constexpr std::array<std::string_view, 3> kStateBatches{"auto", "true", "false"};

bool valid_transport(std::string_view t) {
  constexpr std::string_view kUdp = "udp:", kLossy = "lossy-udp:";
  if (t.substr(0, kLossy.size()) == kLossy) {
    const std::string_view pct = t.substr(kLossy.size());
    if (pct.empty() || pct.size() > 2 ||
        pct.find_first_not_of("0123456789") != std::string_view::npos)
      return false;
    const int v = std::stoi(std::string(pct));
    return v >= 1 && v <= 99;
  }
  return t == "loopback" || t == "shm" || t == "udp-loopback" ||
         (t.substr(0, kUdp.size()) == kUdp && t.size() > kUdp.size());
}

bool valid_address(std::string_view a) {
  return comm::try_parse_ipv4_port(std::string(a)).has_value();
}

// The table. To add a key: one row here, in the order it is to be listed (after its
// map's row); a row with a field needs nothing else (read, checked, overridden by its
// flag, documented); a custom row also needs its reading in read_launch_file and, for a
// new map, a `section()` call there. Then regenerate docs/launch.md's block with
// `twr-convoy schema`.
const std::array kKeys{
    SchemaKey{.path = "domain",
              .type = KeyType::kInt,
              .lo = 0,
              .hi = cli::kMaxDomain,
              .flag = "--domain",
              .help =
                  "DDS domain id (--domain and $TWR_DOMAIN win); above 101 its ports reach Linux's "
                  "ephemeral range (a warning)",
              .int_field = [](LaunchConfig& c) -> int& { return c.domain; }},
    SchemaKey{.path = "transport",
              .type = KeyType::kText,
              .form = "one of loopback, shm, udp-loopback, lossy-udp:<pct>, udp:<interface>",
              .valid = valid_transport,
              .flag = "--transport",
              .help = "how the processes talk (docs/topics-and-qos.md)",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.transport; }},
    SchemaKey{.path = "security",
              .type = KeyType::kText,
              .form = "a directory",
              .flag = "--secure",
              .def = "none (off)",
              .help =
                  "DDS Security: the directory scripts/make-pki wrote (with bundles/), relative to "
                  "the launch file; each process gets only its own bundle",
              .custom = true},
    SchemaKey{.path = "discovery",
              .type = KeyType::kChoice,
              .values = kDiscoveries,
              .flag = "--discovery",
              .help = "auto: SIMPLE discovery for a small convoy, else a Discovery Server the "
                      "launcher starts "
                      "(docs/scale.md)",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.discovery; }},
    SchemaKey{.path = "discovery_server",
              .type = KeyType::kText,
              .form = "A.B.C.D:PORT",
              .valid = valid_address,
              .flag = "--discovery-server",
              .help = "discover through this Fast DDS Discovery Server instead",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.discovery_server; }},
    SchemaKey{.path = "runner",
              .type = KeyType::kList,
              .form = "a list of words, {command, programs} or local",
              .def = "local",
              .help =
                  "the command put before every child's program to start it elsewhere: [ssh, -tt, "
                  "HOST], [ip, netns, exec, NS]; local: none (docs/hosts.md)",
              .custom = true},
    SchemaKey{.path = "runner.command",
              .type = KeyType::kList,
              .def = "-",
              .help = "the map form's command words",
              .custom = true},
    SchemaKey{.path = "runner.programs",
              .type = KeyType::kText,
              .form = "an absolute directory, or PATH",
              .def = "the launcher's own paths",
              .help = "where the programs are on the other side; PATH: their bare names",
              .custom = true},
    SchemaKey{.path = "world", .type = KeyType::kMap, .def = "-", .help = "the world, twr-sim"},
    SchemaKey{.path = "world.mode",
              .type = KeyType::kChoice,
              .values = kModes,
              .flag = "--lockstep",
              .def = "realtime",
              .help = "real time at rate_hz, or lockstep (deterministic) at dt",
              .custom = true},
    SchemaKey{.path = "world.rate_hz",
              .type = KeyType::kNumber,
              .lo = sim::kMinRateHz,
              .hi = sim::kMaxRateHz,
              .unit = "Hz",
              .whose = "twr-sim's --rate range",
              .flag = "--rate",
              .help = "real-time step rate",
              .number_field = [](LaunchConfig& c) -> double& { return c.rate_hz; }},
    SchemaKey{.path = "world.dt",
              .type = KeyType::kNumber,
              .lo = 0,
              .lo_open = true,
              .unit = "s",
              .help = "lockstep step",
              .number_field = [](LaunchConfig& c) -> double& { return c.dt; }},
    SchemaKey{.path = "world.duration_s",
              .type = KeyType::kNumber,
              .lo = 0,
              .lo_open = true,
              .unit = "s",
              .flag = "--duration",
              .help = "sim time to run (at least one step)",
              .number_field = [](LaunchConfig& c) -> double& { return c.duration_s; }},
    SchemaKey{.path = "world.scenario",
              .type = KeyType::kChoice,
              .values = kScenarios,
              .help = "line: all at rest in a line; paper: section IV (needs leader.profile paper)",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.scenario; }},
    SchemaKey{.path = "world.line_spacing_m",
              .type = KeyType::kNumber,
              .lo = 0,
              .lo_open = true,
              .unit = "m",
              .help = "distance between robots at a line start",
              .number_field = [](LaunchConfig& c) -> double& { return c.line_spacing_m; }},
    SchemaKey{.path = "world.state_batch",
              .type = KeyType::kChoice,
              .values = kStateBatches,
              .flag = "--state-batch",
              .help = "true: every robot's state in one twr/world/states sample per step (the "
                      "per-robot topics only for tools), set on every child; auto: true from 16 "
                      "followers without security (docs/scale.md \"Batched states\"; "
                      "--no-state-batch: false)",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.state_batch; }},
    SchemaKey{
        .path = "world.args",
        .type = KeyType::kList,
        .help = "extra twr-sim flags, as strings: [\"--cmd-timeout\", \"0.3\"]",
        .list_field = [](LaunchConfig& c) -> std::vector<std::string>& { return c.world_args; }},
    SchemaKey{.path = "world.restart",
              .type = KeyType::kChoice,
              .values = kRestarts,
              .help = "on-failure: restart a failed child up to 5 times",
              .restart_field = [](LaunchConfig& c) -> Restart& { return c.world_restart; }},
    SchemaKey{.path = "world.runner",
              .type = KeyType::kList,
              .form = "as runner",
              .def = "runner",
              .help = "the world's runner, over runner",
              .custom = true},
    SchemaKey{
        .path = "leader", .type = KeyType::kMap, .def = "-", .help = "the leader, twr-leader"},
    SchemaKey{.path = "leader.profile",
              .type = KeyType::kChoice,
              .values = kProfiles,
              .flag = "--profile",
              .help = "the leader's velocity profile",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.profile; }},
    SchemaKey{.path = "leader.speed",
              .type = KeyType::kNumber,
              .lo = 0,
              .lo_open = true,
              .unit = "m/s",
              .flag = "--speed",
              .help = "cruise speed",
              .number_field = [](LaunchConfig& c) -> double& { return c.speed; }},
    SchemaKey{.path = "leader.radius",
              .type = KeyType::kNumber,
              .nonzero = true,
              .unit = "m",
              .flag = "--radius",
              .help = "circle / figure-eight radius (circle: < 0 turns right)",
              .number_field = [](LaunchConfig& c) -> double& { return c.radius; }},
    SchemaKey{
        .path = "leader.waypoints",
        .type = KeyType::kText,
        .form = "a file",
        .def = "none",
        .help = "profile waypoints: YAML 'points: [[x, y], ...]', relative to the launch file",
        .custom = true},
    SchemaKey{
        .path = "leader.args",
        .type = KeyType::kList,
        .help = "extra twr-leader flags: [\"--go-s\", \"4\"]",
        .list_field = [](LaunchConfig& c) -> std::vector<std::string>& { return c.leader_args; }},
    SchemaKey{.path = "leader.restart",
              .type = KeyType::kChoice,
              .values = kRestarts,
              .help = "as world.restart",
              .restart_field = [](LaunchConfig& c) -> Restart& { return c.leader_restart; }},
    SchemaKey{.path = "leader.runner",
              .type = KeyType::kList,
              .form = "as runner",
              .def = "runner",
              .help = "the leader's runner, over runner",
              .custom = true},
    SchemaKey{.path = "followers",
              .type = KeyType::kMap,
              .def = "-",
              .help = "the followers, twr-follower"},
    SchemaKey{.path = "followers.count",
              .type = KeyType::kInt,
              .lo = 1,
              .hi = sim::kMaxFollowers,
              .flag = "--followers",
              .help = "followers 1..count, each tracking the one ahead",
              .custom = true,
              .int_field = [](LaunchConfig& c) -> int& { return c.followers; }},
    SchemaKey{.path = "followers.controller",
              .type = KeyType::kChoice,
              .values = kControllers,
              .flag = "--controller",
              .help = "the tracker of Table I/II (docs/controllers.md)",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.controller; }},
    SchemaKey{.path = "followers.gap_s",
              .type = KeyType::kNumber,
              .lo = 0,
              .unit = "s",
              .flag = "--gap-s",
              .help = "time headway (0: the target's path, docs/spacing.md)",
              .number_field = [](LaunchConfig& c) -> double& { return c.gap_s; }},
    SchemaKey{.path = "followers.d0",
              .type = KeyType::kNumber,
              .lo = 0,
              .unit = "m",
              .flag = "--d0",
              .help = "standstill distance",
              .number_field = [](LaunchConfig& c) -> double& { return c.d0; }},
    SchemaKey{.path = "followers.impairment",
              .type = KeyType::kMap,
              .def = "-",
              .help = "every follower's input links (docs/impairment.md)",
              .custom = true},
    SchemaKey{.path = "followers.impairment.delay_s",
              .type = KeyType::kNumber,
              .lo = 0,
              .unit = "s",
              .flag = "--delay",
              .help = "delay added to every input state",
              .number_field = [](LaunchConfig& c) -> double& { return c.impairment.delay_s; }},
    SchemaKey{.path = "followers.impairment.jitter_s",
              .type = KeyType::kNumber,
              .lo = 0,
              .unit = "s",
              .flag = "--jitter",
              .help = "extra delay per state, uniform in [0, J)",
              .number_field = [](LaunchConfig& c) -> double& { return c.impairment.jitter_s; }},
    SchemaKey{.path = "followers.impairment.loss_pct",
              .type = KeyType::kNumber,
              .lo = 0,
              .hi = 100,
              .hi_open = true,
              .unit = "%",
              .flag = "--loss",
              .help = "input states dropped, each independently",
              .number_field = [](LaunchConfig& c) -> double& { return c.impairment.loss_pct; }},
    SchemaKey{.path = "followers.impairment.seed",
              .type = KeyType::kInt,
              .lo = 0,
              .hi = kIntMax,
              .help = "seed of the jitter and loss draws (+ the follower's id)",
              .int_field = [](LaunchConfig& c) -> int& { return c.impairment.seed; }},
    SchemaKey{.path = "followers.impairment.compensate",
              .type = KeyType::kBool,
              .flag = "--compensate",
              .help = "predict by the sample age (eq. 1)",
              .bool_field = [](LaunchConfig& c) -> bool& { return c.impairment.compensate; }},
    SchemaKey{
        .path = "followers.list",
        .type = KeyType::kList,
        .form = "a list of maps (followers.list[] keys)",
        .def = "none (count)",
        .help = "instead of count: the followers one by one (keys below; unset ones: the above)",
        .custom = true},
    SchemaKey{.path = "followers.runner",
              .type = KeyType::kList,
              .form = "as runner",
              .def = "runner",
              .help = "every follower's runner, over runner",
              .custom = true},
    SchemaKey{.path = "followers.list[].id",
              .type = KeyType::kInt,
              .lo = 1,
              .hi = kIntMax,
              .def = "required",
              .help = "robot id, unique",
              .custom = true},
    SchemaKey{.path = "followers.list[].target",
              .type = KeyType::kInt,
              .lo = 0,
              .hi = kIntMax,
              .def = "id - 1",
              .help = "0 (the leader) or another follower's id; every chain must reach the leader",
              .custom = true},
    SchemaKey{.path = "followers.list[].controller",
              .type = KeyType::kChoice,
              .values = kControllers,
              .def = "followers.controller",
              .help = "its own tracker",
              .custom = true},
    SchemaKey{.path = "followers.list[].gap_s",
              .type = KeyType::kNumber,
              .lo = 0,
              .unit = "s",
              .def = "followers.gap_s",
              .help = "its own time headway",
              .custom = true},
    SchemaKey{.path = "followers.list[].d0",
              .type = KeyType::kNumber,
              .lo = 0,
              .unit = "m",
              .def = "followers.d0",
              .help = "its own standstill distance",
              .custom = true},
    SchemaKey{.path = "followers.list[].rate_hz",
              .type = KeyType::kNumber,
              .lo = 0,
              .hi = cli::kMaxLoopRateHz,
              .lo_open = true,
              .unit = "Hz",
              .whose = "twr-follower's --rate range",
              .def = "every state",
              .help = "its own control loop rate (real time)",
              .custom = true},
    SchemaKey{.path = "followers.list[].impairment",
              .type = KeyType::kMap,
              .def = "followers.impairment",
              .help = "its own input links: keys as followers.impairment, unset ones from it",
              .custom = true},
    SchemaKey{.path = "followers.list[].args",
              .type = KeyType::kList,
              .def = "[]",
              .help = "extra twr-follower flags: [\"--executor\", \"thread\"]",
              .custom = true},
    SchemaKey{.path = "followers.list[].restart",
              .type = KeyType::kChoice,
              .values = kRestarts,
              .def = "never",
              .help = "as world.restart",
              .custom = true},
    SchemaKey{.path = "followers.list[].runner",
              .type = KeyType::kList,
              .form = "as runner",
              .def = "runner",
              .help = "this follower's runner, over followers.runner",
              .custom = true},
    SchemaKey{
        .path = "monitor", .type = KeyType::kMap, .def = "-", .help = "the monitor, twr-monitor"},
    SchemaKey{.path = "monitor.dashboard",
              .type = KeyType::kBool,
              .flag = "--dashboard",
              .help = "full-screen twr-monitor (q ends the run); else headless",
              .bool_field = [](LaunchConfig& c) -> bool& { return c.dashboard; }},
    SchemaKey{.path = "monitor.runner",
              .type = KeyType::kList,
              .form = "as runner",
              .def = "runner",
              .help = "the monitor's runner, over runner",
              .custom = true},
    SchemaKey{
        .path = "output", .type = KeyType::kMap, .def = "-", .help = "where the run's files go"},
    SchemaKey{.path = "output.dir",
              .type = KeyType::kText,
              .flag = "--out-dir",
              .help = "logs, recordings, summary; relative to the current directory",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.out_dir; }},
    SchemaKey{.path = "output.summary",
              .type = KeyType::kText,
              .flag = "--summary",
              .def = "<dir>/summary.json",
              .help = "the summary JSON",
              .text_field = [](LaunchConfig& c) -> std::string& { return c.summary_path; }},
    SchemaKey{.path = "grace_s",
              .type = KeyType::kNumber,
              .lo = 0,
              .hi = 3600,
              .lo_open = true,
              .unit = "s",
              .flag = "--grace",
              .help = "SIGTERM to SIGKILL",
              .number_field = [](LaunchConfig& c) -> double& { return c.grace_s; }},
    SchemaKey{
        .path = "force",
        .type = KeyType::kBool,
        .flag = "--force",
        .help =
            "start even if another convoy is live on the domain, or output.dir holds an earlier "
            "run (overwritten)",
        .bool_field = [](LaunchConfig& c) -> bool& { return c.force; }},
    SchemaKey{.path = "expect",
              .type = KeyType::kMap,
              .flag = "--expect",
              .def = "none",
              .help = "what `twr-convoy test` checks: keys of docs/testing-convoys.md",
              .custom = true},
};

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string joined(std::span<const std::string_view> names, std::string_view sep = ", ") {
  std::string out;
  for (const std::string_view n : names) {
    if (!out.empty()) out += sep;
    out += n;
  }
  return out;
}

bool bounded_above(const SchemaKey& k) {
  return k.hi < (k.type == KeyType::kInt ? kIntMax : 1e308);
}
bool bounded_below(const SchemaKey& k) { return k.lo > -1e308; }

}  // namespace

std::span<const SchemaKey> schema_keys() { return kKeys; }

const SchemaKey& schema_key(std::string_view path) {
  for (const SchemaKey& k : kKeys) {
    if (k.path == path) return k;
  }
  throw std::logic_error("the launch schema has no key " + std::string(path));
}

std::vector<std::string_view> keys_of(std::string_view section) {
  std::vector<std::string_view> out;
  const std::string prefix = section.empty() ? "" : std::string(section) + ".";
  for (const SchemaKey& k : kKeys) {
    if (k.path.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = k.path.substr(prefix.size());
    if (rest.find('.') == std::string_view::npos) out.push_back(rest);
  }
  return out;
}

std::string range_text(const SchemaKey& k) {
  if (k.nonzero) return "nonzero";
  std::string out;
  const bool below = bounded_below(k), above = bounded_above(k);
  if (below && above && !k.lo_open && !k.hi_open) {
    out = "in " + num(k.lo) + ".." + num(k.hi);
  } else {
    if (below) out = (k.lo_open ? "> " : ">= ") + num(k.lo);
    if (above) out += (below ? " and " : "") + std::string(k.hi_open ? "< " : "<= ") + num(k.hi);
  }
  if (above && !k.unit.empty() && k.unit != "%") out += " " + std::string(k.unit);
  if (!k.whose.empty()) out += ", " + std::string(k.whose);
  return out;
}

std::string expected_text(const SchemaKey& k) {
  switch (k.type) {
    case KeyType::kInt:
      return "an integer " + range_text(k);
    case KeyType::kNumber:
      return k.nonzero ? "a nonzero number" : "a number " + range_text(k);
    case KeyType::kBool:
      return "true or false";
    case KeyType::kChoice:
      return "one of " + joined(k.values);
    case KeyType::kList:
      return k.form.empty() ? "a list of strings" : std::string(k.form);
    case KeyType::kMap:
      return "a map of keys";
    case KeyType::kText:
      break;
  }
  return k.form.empty() ? "a non-empty string" : std::string(k.form);
}

bool in_range(const SchemaKey& k, double v) {
  if (!std::isfinite(v)) return false;
  if (k.type == KeyType::kInt && v != std::floor(v)) return false;
  if (k.nonzero) return v != 0;
  return (k.lo_open ? v > k.lo : v >= k.lo) && (k.hi_open ? v < k.hi : v <= k.hi);
}

std::string default_text(const SchemaKey& k) {
  if (!k.def.empty()) return std::string(k.def);
  LaunchConfig c;
  if (k.int_field) return std::to_string(k.int_field(c));
  if (k.number_field) return num(k.number_field(c));
  if (k.bool_field) return k.bool_field(c) ? "true" : "false";
  if (k.text_field) return k.text_field(c).empty() ? "none" : k.text_field(c);
  if (k.list_field) return "[]";
  if (k.restart_field) return k.restart_field(c) == Restart::kOnFailure ? "on-failure" : "never";
  return "";
}

std::string schema_markdown() {
  std::ostringstream out;
  out << "| key | value | default | flag | meaning |\n|---|---|---|---|---|\n";
  for (const SchemaKey& k : kKeys) {
    std::string value;
    if (k.type == KeyType::kChoice) {
      for (const std::string_view v : k.values)
        value += (value.empty() ? "one of `" : ", `") + std::string(v) + "`";
    } else if (k.valid) {  // a form: as code
      const bool list = k.form.starts_with("one of ");
      value = (list ? "one of `" : "`") + std::string(k.form.substr(list ? 7 : 0)) + "`";
    } else {
      value = expected_text(k);
    }
    if ((k.type == KeyType::kNumber || k.type == KeyType::kInt) && !k.unit.empty() &&
        (!bounded_above(k) || k.unit == "%")) {
      value += " [" + std::string(k.unit) + "]";
    }
    const std::string def = default_text(k);
    out << "| `" << k.path << "` | " << value << " | " << (def == "-" ? "" : "`" + def + "`")
        << " | " << (k.flag.empty() ? "" : "`" + std::string(k.flag) + "`") << " | " << k.help
        << " |\n";
  }
  return out.str();
}

}  // namespace twr::launch
