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

#include "comm/transport.hpp"
#include "launch/schema.hpp"

namespace twr::launch {
namespace {

using Names = std::span<const std::string_view>;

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

  /// Checks a map's keys against the schema's keys of `schema` ("" for the top level,
  /// "world", "followers.list[]"): known, not repeated; a null value is an empty map.
  Section section(const Value& v, std::string_view schema) const {
    Section s;
    if (v.node.IsNull()) return s;
    const std::vector<std::string_view> allowed = keys_of(schema);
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

  [[noreturn]] void bad(const Value& v, const SchemaKey& k) const {
    fail(v.mark, v.field + " must be " + expected_text(k) + " (got " + describe(v.node) + ")");
  }

  /// A number (kNumber) or an integer (kInt) in the key's range.
  double number(const Value& v, const SchemaKey& k) const {
    if (k.type == KeyType::kInt) {
      const auto x = as_integer(v.node);
      if (!x || !in_range(k, static_cast<double>(*x))) bad(v, k);
      return static_cast<double>(*x);
    }
    const auto x = as_number(v.node);
    if (!x || !in_range(k, *x)) bad(v, k);
    return *x;
  }
  int integer(const Value& v, const SchemaKey& k) const { return static_cast<int>(number(v, k)); }

  /// A kChoice's value, or a kText's (non-empty, of its form).
  std::string text(const Value& v, const SchemaKey& k) const {
    if (!v.node.IsScalar()) bad(v, k);
    const std::string& t = v.node.Scalar();
    // auto | true | false: a YAML boolean in any of its spellings (yes, On, TRUE) counts.
    const bool tri_state =
        k.type == KeyType::kChoice && is_one_of("true", k.values) && is_one_of("false", k.values);
    if (tri_state && !is_one_of(t, k.values)) {
      try {
        return v.node.as<bool>() ? "true" : "false";
      } catch (const YAML::Exception&) {
        bad(v, k);
      }
    }
    if (k.type == KeyType::kChoice ? !is_one_of(t, k.values) : (t.empty() || (k.valid && !k.valid(t)))) bad(v, k);
    return t;
  }

  bool boolean(const Value& v, const SchemaKey& k) const {
    try {
      if (v.node.IsScalar()) return v.node.as<bool>();
    } catch (const YAML::Exception&) {
    }
    bad(v, k);
  }

  /// A list of strings; an empty value is an empty list.
  std::vector<std::string> strings(const Value& v, const SchemaKey& k) const {
    std::vector<std::string> out;
    if (v.node.IsNull()) return out;
    if (!v.node.IsSequence()) bad(v, k);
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

  Restart restart(const Value& v, const SchemaKey& k) const {
    return text(v, k) == "on-failure" ? Restart::kOnFailure : Restart::kNever;
  }

  /// Reads every key of `s` whose row has a field (and is not custom) into `c`.
  void fields(const Section& s, std::string_view schema, LaunchConfig& c) const {
    const std::string prefix = schema.empty() ? "" : std::string(schema) + ".";
    for (const SchemaKey& k : schema_keys()) {
      if (k.custom || k.path.substr(0, prefix.size()) != prefix) continue;
      const std::string_view name = k.path.substr(prefix.size());
      if (name.find('.') != std::string_view::npos) continue;  // a key of a map inside
      const Value* v = s.get(std::string(name));
      if (!v) continue;
      if (k.int_field) k.int_field(c) = integer(*v, k);
      if (k.number_field) k.number_field(c) = number(*v, k);
      if (k.bool_field) k.bool_field(c) = boolean(*v, k);
      if (k.text_field) k.text_field(c) = text(*v, k);
      if (k.list_field) k.list_field(c) = strings(*v, k);
      if (k.restart_field) k.restart_field(c) = restart(*v, k);
    }
  }

  /// An impairment map; keys not given keep `base`'s values.
  ImpairmentSpec impairment(const Value& v, ImpairmentSpec base) const {
    const Section s = section(v, "followers.impairment");
    const auto key = [](const char* name) -> const SchemaKey& {
      return schema_key(std::string("followers.impairment.") + name);
    };
    if (const Value* x = s.get("delay_s")) base.delay_s = number(*x, key("delay_s"));
    if (const Value* x = s.get("jitter_s")) base.jitter_s = number(*x, key("jitter_s"));
    if (const Value* x = s.get("loss_pct")) base.loss_pct = number(*x, key("loss_pct"));
    if (const Value* x = s.get("seed")) base.seed = integer(*x, key("seed"));
    if (const Value* x = s.get("compensate")) base.compensate = boolean(*x, key("compensate"));
    return base;
  }

  /// `runner:` (docs/hosts.md): the command words put before a child's argv ([ssh, -tt,
  /// robot3]), or {command: [...], programs: DIR | PATH}, or `local` (none, over a default).
  Runner runner(const Value& v) const {
    Runner r;
    r.field = v.field;
    if (v.node.IsScalar() && v.node.Scalar() == "local") return r;
    Value command = v;
    if (v.node.IsMap()) {
      const Section s = section(v, "runner");
      const Value* c = s.get("command");
      if (!c) fail(v.mark, v.field + " needs a command (a list of strings: [ssh, -tt, robot3])");
      if (const Value* p = s.get("programs")) {
        r.programs = text(*p, schema_key("runner.programs"));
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
  const Section top = r.section({root, root.Mark(), ""}, "");
  r.fields(top, "", c);
  if (const Value* v = top.get("security")) {
    // Relative to the launch file, as leader.waypoints.
    std::filesystem::path p = r.text(*v, schema_key("security"));
    if (p.is_relative()) p = (std::filesystem::path(path).parent_path() / p).lexically_normal();
    if (!std::filesystem::is_directory(p / "bundles")) {
      r.fail(v->mark, "security: " + p.string() +
                          " has no bundles/ (give the directory scripts/make-pki wrote; each "
                          "process gets its own bundle from it)");
    }
    c.security = p.string();
  }

  if (const Value* v = top.get("runner")) c.runner = r.runner(*v);

  if (const Value* w = top.get("world")) {
    const Section s = r.section(*w, "world");
    r.fields(s, "world", c);
    if (const Value* v = s.get("runner")) c.world_runner = r.runner(*v);
    if (const Value* v = s.get("mode")) c.lockstep = r.text(*v, schema_key("world.mode")) == "lockstep";
  }

  if (const Value* l = top.get("leader")) {
    const Section s = r.section(*l, "leader");
    r.fields(s, "leader", c);
    if (const Value* v = s.get("runner")) c.leader_runner = r.runner(*v);
    if (const Value* v = s.get("waypoints")) {
      // Relative to the launch file, so a file and its points travel together.
      std::filesystem::path p = r.text(*v, schema_key("leader.waypoints"));
      if (p.is_relative()) p = (std::filesystem::path(path).parent_path() / p).lexically_normal();
      if (!std::filesystem::is_regular_file(p)) r.fail(v->mark, "leader.waypoints: cannot open " + p.string());
      c.waypoints_file = p.string();
    }
  }

  if (const Value* f = top.get("followers")) {
    const Section s = r.section(*f, "followers");
    r.fields(s, "followers", c);
    if (const Value* v = s.get("runner")) c.followers_runner = r.runner(*v);
    if (const Value* v = s.get("impairment")) c.impairment = r.impairment(*v, c.impairment);
    const Value* count = s.get("count");
    if (count) c.followers = r.integer(*count, schema_key("followers.count"));
    if (const Value* list = s.get("list")) {
      if (!list->node.IsSequence() || list->node.size() == 0) {
        r.fail(list->mark, "followers.list must be a non-empty list of followers (got " + describe(list->node) + ")");
      }
      const auto key = [](const char* name) -> const SchemaKey& {
        return schema_key(std::string("followers.list[].") + name);
      };
      std::vector<FollowerSpec> specs;
      std::vector<std::pair<YAML::Mark, YAML::Mark>> marks;  // each follower's id and target
      for (std::size_t i = 0; i < list->node.size(); ++i) {
        const YAML::Node e = list->node[i];
        const Value entry{e, e.IsNull() ? list->mark : e.Mark(), "followers.list[" + std::to_string(i) + "]"};
        const Section fs = r.section(entry, "followers.list[]");
        FollowerSpec spec;
        const Value* id = fs.get("id");
        if (!id) r.fail(entry.mark, entry.field + " needs an id");
        spec.id = r.integer(*id, key("id"));
        const Value* target = fs.get("target");
        if (target) spec.target = r.integer(*target, key("target"));
        if (const Value* v = fs.get("controller")) spec.controller = r.text(*v, key("controller"));
        if (const Value* v = fs.get("gap_s")) spec.gap_s = r.number(*v, key("gap_s"));
        if (const Value* v = fs.get("d0")) spec.d0 = r.number(*v, key("d0"));
        if (const Value* v = fs.get("rate_hz")) spec.rate_hz = r.number(*v, key("rate_hz"));
        if (const Value* v = fs.get("impairment")) spec.impairment = r.impairment(*v, c.impairment);
        if (const Value* v = fs.get("args")) spec.extra_args = r.strings(*v, key("args"));
        if (const Value* v = fs.get("restart")) spec.restart = r.restart(*v, key("restart"));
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
    const Section s = r.section(*m, "monitor");
    r.fields(s, "monitor", c);
    if (const Value* v = s.get("runner")) c.monitor_runner = r.runner(*v);
  }
  if (const Value* o = top.get("output")) r.fields(r.section(*o, "output"), "output", c);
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
  const auto check = [&](const SchemaKey& k, double v, const std::string& field) {
    if (!in_range(k, v)) fail(field + " must be " + range_text(k) + " (got " + format(v) + ")");
  };
  const auto controller = [&](const std::string& name, const std::string& field) {
    const SchemaKey& k = schema_key("followers.controller");
    if (!is_one_of(name, k.values)) fail(field + " must be " + expected_text(k) + " (got " + in_quotes(name) + ")");
  };
  // Every field the schema ranges or restricts; leader.radius only matters for some
  // profiles (below).
  LaunchConfig fields = c, defaults;  // the accessors take a LaunchConfig to write to
  for (const SchemaKey& k : schema_keys()) {
    const std::string field(k.path);
    if (k.int_field) check(k, k.int_field(fields), field);
    if (k.number_field && !k.nonzero) check(k, k.number_field(fields), field);
    if (k.text_field) {
      const std::string& t = k.text_field(fields);
      // A text that is empty by default (discovery_server) may stay empty: none.
      const bool none = t.empty() && k.text_field(defaults).empty();
      const bool ok = k.type == KeyType::kChoice ? is_one_of(t, k.values) : (none || !k.valid || k.valid(t));
      if (!ok) fail(field + " must be " + expected_text(k) + " (got " + in_quotes(t) + ")");
    }
  }
  if (!c.security.empty() && !std::filesystem::is_directory(std::filesystem::path(c.security) / "bundles")) {
    fail("security: " + c.security +
         " has no bundles/ (give the directory scripts/make-pki wrote; each process gets its own bundle from it)");
  }
  if (c.state_batch == "true" && !c.security.empty()) {
    fail("world.state_batch true with security " + c.security +
         ": the permissions grant states per robot topic (twr/<id>/state), not twr/world/states");
  }
  if (c.transport == "shm" && (c.discovery == "server" || !c.discovery_server.empty())) {
    fail("a Discovery Server needs a UDP transport (got transport shm with " +
         (c.discovery_server.empty() ? std::string("discovery server") : "discovery_server " + c.discovery_server) + ")");
  }
  if ((c.profile == "circle" || c.profile == "figure8") && (!std::isfinite(c.radius) || c.radius == 0)) {
    fail("leader.radius must be nonzero for profile " + in_quotes(c.profile) + " (got " + format(c.radius) + ")");
  }
  if (c.profile == "waypoints" && c.waypoints_file.empty()) fail("leader.profile 'waypoints' needs leader.waypoints");
  for (std::size_t i = 0; i < c.follower_specs.size(); ++i) {
    const FollowerSpec& f = c.follower_specs[i];
    const std::string name = "followers.list[" + std::to_string(i) + "]";
    if (f.controller) controller(*f.controller, name + ".controller");
    if (f.gap_s) check(schema_key("followers.list[].gap_s"), *f.gap_s, name + ".gap_s");
    if (f.d0) check(schema_key("followers.list[].d0"), *f.d0, name + ".d0");
    if (f.rate_hz) check(schema_key("followers.list[].rate_hz"), *f.rate_hz, name + ".rate_hz");
    if (f.impairment) {
      for (const char* x : {"delay_s", "jitter_s", "loss_pct"}) {
        const SchemaKey& k = schema_key(std::string("followers.impairment.") + x);
        LaunchConfig one;
        one.impairment = *f.impairment;
        check(k, k.number_field(one), name + ".impairment." + x);
      }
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
  const auto seen = [&](const char* name) {
    if (std::filesystem::exists(std::filesystem::path(dir) / name, ec)) {
      found += (found.empty() ? "" : ", ") + std::string(name);
    }
  };
  for (const char* name : kRunFiles) seen(name);
  seen("logs");
  return found;
}

}  // namespace twr::launch
