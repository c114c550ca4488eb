#include "launch/launch_config.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "cli/dds_flags.hpp"
#include "comm/transport.hpp"
#include "sim_world/live_world.hpp"

namespace twr::launch {
namespace {

using Names = std::span<const std::string_view>;

constexpr std::array<std::string_view, 9> kControllers{"1a", "1b", "1c", "2a", "2b",
                                                       "2c", "3a", "3b", "3c"};
constexpr std::array<std::string_view, 2> kModes{"realtime", "lockstep"};
constexpr std::array<std::string_view, 2> kScenarios{"line", "paper"};
constexpr std::array<std::string_view, 5> kProfiles{"paper", "circle", "figure8", "stop-and-go",
                                                    "waypoints"};
constexpr std::array<std::string_view, 2> kRestarts{"never", "on-failure"};
constexpr std::array<std::string_view, 5> kTransports{"loopback", "shm", "udp-loopback", "lossy-udp:<pct>",
                                                      "udp:<interface>"};
constexpr int kMaxDomain = 232;  // Fast DDS's largest domain id on the default port mapping
constexpr int kMaxFollowers = 250;  // as --followers; SIMPLE discovery reaches fewer (port_room.hpp)

constexpr std::array<std::string_view, 14> kTopKeys{
    "domain",    "transport", "security", "discovery", "discovery_server", "world",
    "leader",    "followers", "monitor",  "output",    "grace_s",          "force", "expect",
    "runner"};
constexpr std::array<std::string_view, 3> kDiscoveries{"auto", "simple", "server"};
constexpr std::array<std::string_view, 9> kWorldKeys{"mode",     "rate_hz",        "dt",   "duration_s",
                                                     "scenario", "line_spacing_m", "args", "restart", "runner"};
constexpr std::array<std::string_view, 7> kLeaderKeys{"profile", "speed", "radius", "waypoints", "args", "restart",
                                                      "runner"};
constexpr std::array<std::string_view, 7> kFollowersKeys{"count", "controller", "gap_s", "d0", "impairment", "list",
                                                         "runner"};
constexpr std::array<std::string_view, 10> kFollowerKeys{"id", "target",  "controller", "gap_s",     "d0",
                                                         "rate_hz", "impairment", "args", "restart", "runner"};
constexpr std::array<std::string_view, 5> kImpairmentKeys{"delay_s", "jitter_s", "loss_pct", "seed", "compensate"};
constexpr std::array<std::string_view, 2> kMonitorKeys{"dashboard", "runner"};
constexpr std::array<std::string_view, 2> kRunnerKeys{"command", "programs"};
constexpr std::array<std::string_view, 2> kOutputKeys{"dir", "summary"};

std::string join(Names names) {
  std::string out;
  for (const std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

bool is_one_of(std::string_view v, Names names) {
  for (const std::string_view n : names) {
    if (v == n) return true;
  }
  return false;
}

bool valid_transport(std::string_view t) {
  constexpr std::string_view kUdp = "udp:", kLossy = "lossy-udp:";
  if (t.substr(0, kLossy.size()) == kLossy) {
    const std::string_view pct = t.substr(kLossy.size());
    if (pct.empty() || pct.size() > 2 || pct.find_first_not_of("0123456789") != std::string_view::npos) return false;
    const int v = std::stoi(std::string(pct));
    return v >= 1 && v <= 99;
  }
  return t == "loopback" || t == "shm" || t == "udp-loopback" ||
         (t.substr(0, kUdp.size()) == kUdp && t.size() > kUdp.size());
}

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::optional<double> as_number(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::optional<long long> as_integer(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  const std::string& s = node.Scalar();
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

/// What a node holds, for "(got ...)": numbers bare, text quoted.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (as_number(node)) return node.Scalar();
  return in_quotes(node.Scalar());
}

/// One value of the file: the node, where it is, and its dotted name ("world.rate_hz").
struct Value {
  YAML::Node node;
  YAML::Mark mark;
  std::string field;
};

/// A map of the file whose keys were checked against the allowed ones.
class Section {
 public:
  void add(const std::string& key, Value v) { entries_.emplace(key, std::move(v)); }
  const Value* get(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Value> entries_;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& what) const {
    throw std::invalid_argument(where(file_, m) + what);
  }

  static std::string where(const std::string& file, const YAML::Mark& m) {
    if (m.is_null()) return file + ": ";
    return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
  }

  /// Checks a map's keys (known, not repeated); a null value is an empty map.
  Section section(const Value& v, Names allowed) const {
    Section s;
    if (v.node.IsNull()) return s;
    const std::string name = v.field.empty() ? "the launch file" : v.field;
    const std::string in = v.field.empty() ? "at the top level" : "in " + v.field;
    if (!v.node.IsMap()) fail(v.mark, name + " must be a map of keys (got " + describe(v.node) + ")");
    std::set<std::string> seen;
    for (const auto& kv : v.node) {
      const YAML::Node& key = kv.first;
      if (!key.IsScalar()) fail(key.Mark(), "keys " + in + " must be names (got " + describe(key) + ")");
      const std::string& k = key.Scalar();
      if (!is_one_of(k, allowed)) {
        fail(key.Mark(), "unknown key " + in_quotes(k) + " " + in + " (allowed: " + join(allowed) + ")");
      }
      if (!seen.insert(k).second) fail(key.Mark(), "duplicate key " + in_quotes(k) + " " + in);
      // An empty value ("rate_hz:") has no position of its own: point at its key.
      const YAML::Node& value = kv.second;
      s.add(k, {value, value.IsNull() ? key.Mark() : value.Mark(), v.field.empty() ? k : v.field + "." + k});
    }
    return s;
  }

  double positive(const Value& v) const {
    const auto x = as_number(v.node);
    if (!x || !std::isfinite(*x) || *x <= 0) {
      fail(v.mark, v.field + " must be a number > 0 (got " + describe(v.node) + ")");
    }
    return *x;
  }

  double non_negative(const Value& v) const {
    const auto x = as_number(v.node);
    if (!x || !std::isfinite(*x) || *x < 0) {
      fail(v.mark, v.field + " must be a number >= 0 (got " + describe(v.node) + ")");
    }
    return *x;
  }

  double nonzero(const Value& v) const {
    const auto x = as_number(v.node);
    if (!x || !std::isfinite(*x) || *x == 0) {
      fail(v.mark, v.field + " must be a nonzero number (got " + describe(v.node) + ")");
    }
    return *x;
  }

  /// An integer in [lo, hi]; `rule` says so in words (">= 1", "in 0..232").
  int integer(const Value& v, long long lo, long long hi, const std::string& rule) const {
    const auto x = as_integer(v.node);
    if (!x || *x < lo || *x > hi) fail(v.mark, v.field + " must be an integer " + rule + " (got " + describe(v.node) + ")");
    return static_cast<int>(*x);
  }

  /// An impairment map; keys not given keep `base`'s values.
  ImpairmentSpec impairment(const Value& v, ImpairmentSpec base) const {
    const Section s = section(v, kImpairmentKeys);
    if (const Value* x = s.get("delay_s")) base.delay_s = non_negative(*x);
    if (const Value* x = s.get("jitter_s")) base.jitter_s = non_negative(*x);
    if (const Value* x = s.get("loss_pct")) {
      base.loss_pct = non_negative(*x);
      if (base.loss_pct >= 100) fail(x->mark, x->field + " must be below 100 (got " + describe(x->node) + ")");
    }
    if (const Value* x = s.get("seed")) base.seed = integer(*x, 0, std::numeric_limits<int>::max(), ">= 0");
    if (const Value* x = s.get("compensate")) base.compensate = boolean(*x);
    return base;
  }

  std::string choice(const Value& v, Names allowed) const {
    if (!v.node.IsScalar() || !is_one_of(v.node.Scalar(), allowed)) {
      fail(v.mark, v.field + " must be one of " + join(allowed) + " (got " + describe(v.node) + ")");
    }
    return v.node.Scalar();
  }

  std::string text(const Value& v) const {
    if (!v.node.IsScalar() || v.node.Scalar().empty()) {
      fail(v.mark, v.field + " must be a non-empty string (got " + describe(v.node) + ")");
    }
    return v.node.Scalar();
  }

  bool boolean(const Value& v) const {
    try {
      if (v.node.IsScalar()) return v.node.as<bool>();
    } catch (const YAML::Exception&) {
    }
    fail(v.mark, v.field + " must be true or false (got " + describe(v.node) + ")");
  }

  /// A list of strings; an empty value is an empty list.
  std::vector<std::string> strings(const Value& v) const {
    std::vector<std::string> out;
    if (v.node.IsNull()) return out;
    if (!v.node.IsSequence()) fail(v.mark, v.field + " must be a list of strings (got " + describe(v.node) + ")");
    for (std::size_t i = 0; i < v.node.size(); ++i) {
      const YAML::Node e = v.node[i];
      if (!e.IsScalar()) {
        fail(e.IsNull() ? v.mark : e.Mark(),
             v.field + "[" + std::to_string(i) + "] must be a string (got " + describe(e) + ")");
      }
      out.push_back(e.Scalar());
    }
    return out;
  }

  Restart restart(const Value& v) const {
    return choice(v, kRestarts) == "on-failure" ? Restart::kOnFailure : Restart::kNever;
  }

  /// `runner:` (docs/hosts.md): the command words put before a child's argv ([ssh, -tt,
  /// robot3]), or {command: [...], programs: DIR | PATH}, or `local` (none, over a default).
  Runner runner(const Value& v) const {
    Runner r;
    r.field = v.field;
    if (v.node.IsScalar() && v.node.Scalar() == "local") return r;
    Value command = v;
    if (v.node.IsMap()) {
      const Section s = section(v, kRunnerKeys);
      const Value* c = s.get("command");
      if (!c) fail(v.mark, v.field + " needs a command (a list of strings: [ssh, -tt, robot3])");
      if (const Value* p = s.get("programs")) {
        r.programs = text(*p);
        if (r.programs != "PATH" && r.programs.front() != '/') {
          fail(p->mark, p->field + " must be an absolute directory on the other side, or PATH (got " +
                            describe(p->node) + ")");
        }
      }
      command = *c;
    }
    // The value as written ([], {host: a}), so that the message shows it.
    const auto shown = [](const YAML::Node& n) {
      if (!n.IsDefined() || n.IsNull() || n.IsScalar()) return describe(n);
      YAML::Emitter e;
      e << YAML::Flow << n;
      return std::string(e.c_str());
    };
    if (!command.node.IsSequence() || command.node.size() == 0) {
      fail(command.mark, command.field +
                             " must be a non-empty list of strings: the command put before the child's "
                             "program ([ssh, -tt, robot3], [ip, netns, exec, NAME]), or local (got " +
                             shown(command.node) + ")");
    }
    for (std::size_t i = 0; i < command.node.size(); ++i) {
      const YAML::Node e = command.node[i];
      if (!e.IsScalar() || e.Scalar().empty()) {
        fail(e.IsNull() ? command.mark : e.Mark(),
             command.field + "[" + std::to_string(i) + "] must be a non-empty string (got " + shown(e) + ")");
      }
      r.command.push_back(e.Scalar());
    }
    return r;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// A problem of the follower list: which follower, whether its id or its target, and what.
struct FollowerProblem {
  std::size_t index;
  bool at_target;
  std::string message;
};

/// Ids unique and >= 1; each target 0 or another follower's id, not itself; every
/// follower's chain of targets reaches the leader (no cycle among followers).
std::optional<FollowerProblem> check_followers(const std::vector<FollowerSpec>& fs) {
  std::map<int, std::size_t> index_of;
  std::string ids;
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const std::string name = "followers.list[" + std::to_string(i) + "].id";
    if (fs[i].id < 1) return FollowerProblem{i, false, name + " must be >= 1 (got " + std::to_string(fs[i].id) + ")"};
    const auto [it, fresh] = index_of.emplace(fs[i].id, i);
    if (!fresh) {
      return FollowerProblem{i, false,
                             name + " " + std::to_string(fs[i].id) + " is already the id of followers.list[" +
                                 std::to_string(it->second) + "]"};
    }
    ids += (ids.empty() ? "" : ", ") + std::to_string(fs[i].id);
  }
  const auto target_of = [&](std::size_t i) { return fs[i].target.value_or(fs[i].id - 1); };
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const int t = target_of(i);
    const std::string name = "followers.list[" + std::to_string(i) + "].target";
    if (t == fs[i].id) {
      return FollowerProblem{i, true, name + " must differ from the follower's own id (got " + std::to_string(t) + ")"};
    }
    if (t != 0 && !index_of.count(t)) {
      return FollowerProblem{i, true,
                             name + " must be 0 (the leader) or another follower's id (got " + std::to_string(t) +
                                 "; ids: " + ids + ")"};
    }
  }
  for (std::size_t i = 0; i < fs.size(); ++i) {
    std::string path = std::to_string(fs[i].id);
    std::set<int> visited{fs[i].id};
    for (int t = target_of(i); t != 0; t = target_of(index_of.at(t))) {
      path += " -> " + std::to_string(t);
      if (!visited.insert(t).second) {
        return FollowerProblem{i, true,
                               "followers.list[" + std::to_string(i) + "].target: follower " +
                                   std::to_string(fs[i].id) + " never reaches the leader (" + path + ")"};
      }
    }
  }
  return std::nullopt;
}

}  // namespace

LaunchConfig read_launch_file(const std::string& path, LaunchConfig c) {
  if (std::filesystem::is_directory(path)) throw std::invalid_argument("cannot open " + path + " (a directory)");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open " + path);
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(Reader::where(path, e.mark) + "YAML syntax error: " + e.msg);
  }
  const Reader r(path);
  c.source = path;
  const Section top = r.section({root, root.Mark(), ""}, kTopKeys);

  if (const Value* v = top.get("domain")) c.domain = r.integer(*v, 0, kMaxDomain, "in 0..232");
  if (const Value* v = top.get("transport")) {
    if (!v->node.IsScalar() || !valid_transport(v->node.Scalar())) {
      r.fail(v->mark, "transport must be one of " + join(kTransports) + " (got " + describe(v->node) + ")");
    }
    c.transport = v->node.Scalar();
  }
  if (const Value* v = top.get("security")) {
    // Relative to the launch file, as leader.waypoints.
    std::filesystem::path p = r.text(*v);
    if (p.is_relative()) p = (std::filesystem::path(path).parent_path() / p).lexically_normal();
    if (!std::filesystem::is_directory(p / "bundles")) {
      r.fail(v->mark, "security: " + p.string() +
                          " has no bundles/ (give the directory scripts/make-pki wrote; each "
                          "process gets its own bundle from it)");
    }
    c.security = p.string();
  }
  if (const Value* v = top.get("runner")) c.runner = r.runner(*v);
  if (const Value* v = top.get("discovery")) c.discovery = std::string(r.choice(*v, kDiscoveries));
  if (const Value* v = top.get("discovery_server")) {
    c.discovery_server = r.text(*v);
    if (!comm::try_parse_ipv4_port(c.discovery_server)) {
      r.fail(v->mark, "discovery_server must be A.B.C.D:PORT (got " + describe(v->node) + ")");
    }
  }

  if (const Value* w = top.get("world")) {
    const Section s = r.section(*w, kWorldKeys);
    if (const Value* v = s.get("mode")) c.lockstep = r.choice(*v, kModes) == "lockstep";
    if (const Value* v = s.get("rate_hz")) c.rate_hz = r.positive(*v);
    if (const Value* v = s.get("dt")) c.dt = r.positive(*v);
    if (const Value* v = s.get("duration_s")) c.duration_s = r.positive(*v);
    if (const Value* v = s.get("scenario")) c.scenario = r.choice(*v, kScenarios);
    if (const Value* v = s.get("line_spacing_m")) c.line_spacing_m = r.positive(*v);
    if (const Value* v = s.get("args")) c.world_args = r.strings(*v);
    if (const Value* v = s.get("restart")) c.world_restart = r.restart(*v);
    if (const Value* v = s.get("runner")) c.world_runner = r.runner(*v);
  }

  if (const Value* l = top.get("leader")) {
    const Section s = r.section(*l, kLeaderKeys);
    if (const Value* v = s.get("profile")) c.profile = r.choice(*v, kProfiles);
    if (const Value* v = s.get("speed")) c.speed = r.positive(*v);
    if (const Value* v = s.get("radius")) c.radius = r.nonzero(*v);
    if (const Value* v = s.get("waypoints")) {
      // Relative to the launch file, so a file and its points travel together.
      std::filesystem::path p = r.text(*v);
      if (p.is_relative()) p = (std::filesystem::path(path).parent_path() / p).lexically_normal();
      if (!std::filesystem::is_regular_file(p)) r.fail(v->mark, "leader.waypoints: cannot open " + p.string());
      c.waypoints_file = p.string();
    }
    if (const Value* v = s.get("args")) c.leader_args = r.strings(*v);
    if (const Value* v = s.get("restart")) c.leader_restart = r.restart(*v);
    if (const Value* v = s.get("runner")) c.leader_runner = r.runner(*v);
  }

  if (const Value* f = top.get("followers")) {
    const Section s = r.section(*f, kFollowersKeys);
    if (const Value* v = s.get("controller")) c.controller = r.choice(*v, kControllers);
    if (const Value* v = s.get("gap_s")) c.gap_s = r.non_negative(*v);
    if (const Value* v = s.get("d0")) c.d0 = r.non_negative(*v);
    if (const Value* v = s.get("impairment")) c.impairment = r.impairment(*v, c.impairment);
    if (const Value* v = s.get("runner")) c.followers_runner = r.runner(*v);
    const Value* count = s.get("count");
    if (count) c.followers = r.integer(*count, 1, kMaxFollowers, "in 1..250");
    if (const Value* list = s.get("list")) {
      if (!list->node.IsSequence() || list->node.size() == 0) {
        r.fail(list->mark, "followers.list must be a non-empty list of followers (got " + describe(list->node) + ")");
      }
      std::vector<FollowerSpec> specs;
      std::vector<std::pair<YAML::Mark, YAML::Mark>> marks;  // each follower's id and target
      for (std::size_t i = 0; i < list->node.size(); ++i) {
        const YAML::Node e = list->node[i];
        const Value entry{e, e.IsNull() ? list->mark : e.Mark(), "followers.list[" + std::to_string(i) + "]"};
        const Section fs = r.section(entry, kFollowerKeys);
        FollowerSpec spec;
        const Value* id = fs.get("id");
        if (!id) r.fail(entry.mark, entry.field + " needs an id");
        spec.id = r.integer(*id, 1, std::numeric_limits<int>::max(), ">= 1");
        const Value* target = fs.get("target");
        if (target) spec.target = r.integer(*target, 0, std::numeric_limits<int>::max(), ">= 0");
        if (const Value* v = fs.get("controller")) spec.controller = r.choice(*v, kControllers);
        if (const Value* v = fs.get("gap_s")) spec.gap_s = r.non_negative(*v);
        if (const Value* v = fs.get("d0")) spec.d0 = r.non_negative(*v);
        if (const Value* v = fs.get("rate_hz")) spec.rate_hz = r.positive(*v);
        if (const Value* v = fs.get("impairment")) spec.impairment = r.impairment(*v, c.impairment);
        if (const Value* v = fs.get("args")) spec.extra_args = r.strings(*v);
        if (const Value* v = fs.get("restart")) spec.restart = r.restart(*v);
        if (const Value* v = fs.get("runner")) spec.runner = r.runner(*v);
        specs.push_back(std::move(spec));
        marks.emplace_back(id->mark, target ? target->mark : entry.mark);
      }
      if (const auto p = check_followers(specs)) {
        r.fail(p->at_target ? marks[p->index].second : marks[p->index].first, p->message);
      }
      if (count && static_cast<std::size_t>(c.followers) != specs.size()) {
        r.fail(count->mark, "followers.count " + std::to_string(c.followers) + " disagrees with followers.list (" +
                                std::to_string(specs.size()) + " followers); give one or the other");
      }
      c.followers = static_cast<int>(specs.size());
      c.follower_specs = std::move(specs);
    } else if (count) {
      c.follower_specs.clear();  // a count means followers 1..count, as the flags' --followers
    }
  }

  if (const Value* m = top.get("monitor")) {
    const Section s = r.section(*m, kMonitorKeys);
    if (const Value* v = s.get("dashboard")) c.dashboard = r.boolean(*v);
    if (const Value* v = s.get("runner")) c.monitor_runner = r.runner(*v);
  }

  if (const Value* o = top.get("output")) {
    const Section s = r.section(*o, kOutputKeys);
    if (const Value* v = s.get("dir")) c.out_dir = r.text(*v);
    if (const Value* v = s.get("summary")) c.summary_path = r.text(*v);
  }

  if (const Value* v = top.get("grace_s")) c.grace_s = r.positive(*v);
  if (const Value* v = top.get("force")) c.force = r.boolean(*v);
  if (const Value* v = top.get("expect")) {
    std::vector<Expectation> e = read_expectations(v->node, path);
    c.expectations.insert(c.expectations.end(), e.begin(), e.end());
  }
  return c;
}

std::vector<FollowerSpec> followers_of(const LaunchConfig& c) {
  if (!c.follower_specs.empty()) return c.follower_specs;
  std::vector<FollowerSpec> out;
  for (int id = 1; id <= c.followers; ++id) {
    FollowerSpec f;
    f.id = id;
    out.push_back(f);
  }
  return out;
}

std::string security_bundle_of(const LaunchConfig& c, const std::string& name) {
  return (std::filesystem::path(c.security) / "bundles" / name).string();
}

void validate(const LaunchConfig& c) {
  const auto fail = [&](const std::string& what) { throw std::invalid_argument(c.source + ": " + what); };
  const auto positive = [&](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0) fail(std::string(field) + " must be > 0 (got " + format(v) + ")");
  };
  const auto non_negative = [&](double v, const std::string& field) {
    if (!std::isfinite(v) || v < 0) fail(field + " must be >= 0 (got " + format(v) + ")");
  };
  const auto controller = [&](const std::string& name, const std::string& field) {
    if (!is_one_of(name, kControllers)) {
      fail(field + " must be one of " + join(kControllers) + " (got " + in_quotes(name) + ")");
    }
  };

  if (c.domain < 0 || c.domain > kMaxDomain) fail("domain must be in 0..232 (got " + std::to_string(c.domain) + ")");
  if (!c.security.empty() && !std::filesystem::is_directory(std::filesystem::path(c.security) / "bundles")) {
    fail("security: " + c.security +
         " has no bundles/ (give the directory scripts/make-pki wrote; each process gets its own bundle from it)");
  }
  if (!valid_transport(c.transport)) {
    fail("transport must be one of " + join(kTransports) + " (got " + in_quotes(c.transport) + ")");
  }
  if (!c.discovery_server.empty() && !comm::try_parse_ipv4_port(c.discovery_server)) {
    fail("discovery_server must be A.B.C.D:PORT (got " + in_quotes(c.discovery_server) + ")");
  }
  if (!is_one_of(c.discovery, kDiscoveries)) {
    fail("discovery must be one of " + join(kDiscoveries) + " (got " + in_quotes(c.discovery) + ")");
  }
  if (c.transport == "shm" && (c.discovery == "server" || !c.discovery_server.empty())) {
    fail("a Discovery Server needs a UDP transport (got transport shm with " +
         (c.discovery_server.empty() ? std::string("discovery server") : "discovery_server " + c.discovery_server) + ")");
  }
  positive(c.rate_hz, "world.rate_hz");
  // The children's own ranges, so that a bad value stops the launch before any child starts.
  if (!c.lockstep && (c.rate_hz < sim::kMinRateHz || c.rate_hz > sim::kMaxRateHz)) {
    fail("world.rate_hz must be in " + format(sim::kMinRateHz) + ".." + format(sim::kMaxRateHz) +
         " Hz, twr-sim's --rate range (got " + format(c.rate_hz) + ")");
  }
  positive(c.dt, "world.dt");
  positive(c.duration_s, "world.duration_s");
  if (!is_one_of(c.scenario, kScenarios)) {
    fail("world.scenario must be one of " + join(kScenarios) + " (got " + in_quotes(c.scenario) + ")");
  }
  positive(c.line_spacing_m, "world.line_spacing_m");
  if (!is_one_of(c.profile, kProfiles)) {
    fail("leader.profile must be one of " + join(kProfiles) + " (got " + in_quotes(c.profile) + ")");
  }
  positive(c.speed, "leader.speed");
  if ((c.profile == "circle" || c.profile == "figure8") && (!std::isfinite(c.radius) || c.radius == 0)) {
    fail("leader.radius must be nonzero for profile " + in_quotes(c.profile) + " (got " + format(c.radius) + ")");
  }
  if (c.profile == "waypoints" && c.waypoints_file.empty()) fail("leader.profile 'waypoints' needs leader.waypoints");
  if (c.follower_specs.empty() && c.followers < 1) {
    fail("followers.count must be >= 1 (got " + std::to_string(c.followers) + ")");
  }
  controller(c.controller, "followers.controller");
  non_negative(c.gap_s, "followers.gap_s");
  non_negative(c.d0, "followers.d0");
  for (std::size_t i = 0; i < c.follower_specs.size(); ++i) {
    const FollowerSpec& f = c.follower_specs[i];
    const std::string name = "followers.list[" + std::to_string(i) + "]";
    if (f.controller) controller(*f.controller, name + ".controller");
    if (f.gap_s) non_negative(*f.gap_s, name + ".gap_s");
    if (f.d0) non_negative(*f.d0, name + ".d0");
    if (f.rate_hz && (!std::isfinite(*f.rate_hz) || *f.rate_hz <= 0)) {
      fail(name + ".rate_hz must be > 0 (got " + format(*f.rate_hz) + ")");
    }
    if (f.rate_hz && *f.rate_hz > cli::kMaxLoopRateHz) {
      fail(name + ".rate_hz must be at most " + format(cli::kMaxLoopRateHz) + " Hz, twr-follower's --rate range (got " +
           format(*f.rate_hz) + ")");
    }
  }
  if (const auto p = check_followers(c.follower_specs)) fail(p->message);

  if (c.scenario == "paper") {
    // twr-sim's paper scenario is the section IV start (eq. 32 for the leader) and a chain.
    if (c.profile != "paper") {
      fail("world.scenario 'paper' requires leader.profile 'paper' (got " + in_quotes(c.profile) +
           "): the paper's leader drives eq. (32)");
    }
    const auto fs = followers_of(c);
    for (std::size_t i = 0; i < fs.size(); ++i) {
      const int id = static_cast<int>(i) + 1;
      if (fs[i].id != id || fs[i].target.value_or(fs[i].id - 1) != id - 1) {
        fail("world.scenario 'paper' needs one chain: follower ids 1.." + std::to_string(fs.size()) +
             " in order, each tracking id - 1 (followers.list[" + std::to_string(i) + "] is id " +
             std::to_string(fs[i].id) + " tracking " + std::to_string(fs[i].target.value_or(fs[i].id - 1)) + ")");
      }
    }
  }
  positive(c.grace_s, "grace_s");
  if (c.grace_s > 3600) fail("grace_s must be at most 3600 s (got " + format(c.grace_s) + ")");
  // The world's step count: at least one (0 would mean forever), and one it can count.
  const double step = c.lockstep ? c.dt : 1.0 / c.rate_hz;
  if (c.duration_s < step * (1 - 1e-9)) {
    fail("world.duration_s must be at least one step of " + format(step) + " s (got " + format(c.duration_s) + ")");
  }
  if (c.duration_s / step > 1e12) {
    fail("world.duration_s must be at most 1e+12 steps of " + format(step) + " s (got " + format(c.duration_s) + ")");
  }
  if (c.out_dir.empty()) fail("output.dir must not be empty");
  std::vector<int> ids;
  for (const FollowerSpec& f : followers_of(c)) ids.push_back(f.id);
  check_expectation_robots(c.expectations, ids);
}

std::string domain_warning(int domain) {
  if (domain <= kHighestQuietDomain) return "";
  return "domain " + std::to_string(domain) + " uses UDP ports from " +
         std::to_string(7400 + 250 * domain) +
         " up, inside Linux's ephemeral port range (net.ipv4.ip_local_port_range, 32768-60999 "
         "by default): a port held by any program's outgoing connection stops a participant "
         "from starting. Domains 0-" +
         std::to_string(kHighestQuietDomain) + " stay below it.";
}

std::string earlier_run_in(const std::string& dir) {
  std::string found;
  std::error_code ec;
  for (const char* name : {"world.csv", "monitor.json", "summary.json", "logs"}) {
    if (std::filesystem::exists(std::filesystem::path(dir) / name, ec)) {
      found += (found.empty() ? "" : ", ") + std::string(name);
    }
  }
  return found;
}

}  // namespace twr::launch
