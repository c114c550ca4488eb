#include "launch/expect.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace twr::launch {
namespace {

constexpr double kBig = 1e12;

// The keys: name, bound, integer, range [lo, hi] (lo open?), default robots, during?, unit, help.
constexpr std::array<ExpectKey, 16> kKeys{{
    {"converged_within_s", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kFollowers, false,
     "s",
     "sim time by which the follower's error to its true reference is below 0.05 m and stays there "
     "for 1 s"},
    {"max_error_m", Bound::kAtMost, false, 0, 1e6, true, RobotsDefault::kFollowers, false, "m",
     "max error to the true reference after convergence (fails if never converged)"},
    {"rms_error_m", Bound::kAtMost, false, 0, 1e6, true, RobotsDefault::kFollowers, false, "m",
     "RMS error to the true reference after convergence (fails if never converged)"},
    {"closest_approach_m", Bound::kAtLeast, false, 0, 1e6, false, RobotsDefault::kAll, true, "m",
     "closest approach of the robot to any other, centre to centre"},
    {"late_step_rate", Bound::kAtMost, false, 0, 1, false, RobotsDefault::kAll, false, "",
     "fraction of steps whose applied command was late (real-time recording's late column)"},
    {"deadline_misses", Bound::kAtMost, true, 0, kBig, false, RobotsDefault::kAll, false, "",
     "stale events the monitor saw (a robot's states or commands past their deadline)"},
    {"dropped_samples", Bound::kAtMost, true, 0, kBig, false, RobotsDefault::kAll, false, "",
     "samples dropped by the checks: at the monitor, at the robot (states), at the world "
     "(commands)"},
    {"state_hop_p50_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "state hop (world to robot) median, as the robot measured it"},
    {"state_hop_p99_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "state hop 99th percentile"},
    {"state_hop_max_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "state hop maximum"},
    {"cmd_hop_p50_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "command hop (robot to world) median, at the monitor"},
    {"cmd_hop_p99_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "command hop 99th percentile"},
    {"cmd_hop_max_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "command hop maximum"},
    {"loop_p99_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "loop latency (state stamped to its answer received) 99th percentile; also loop_p50_us, "
     "loop_max_us"},
    {"string_ratio", Bound::kAtMost, false, 0, 1e6, true, RobotsDefault::kFollowers, false, "",
     "spacing-error L2 over the target's (followers behind a follower; > 1: the error grows down "
     "the chain)"},
    {"no_child_failed", Bound::kTrue, false, 1, 1, false, RobotsDefault::kRun, false, "",
     "every child exited cleanly (true is the only value)"},
}};
// loop_p50_us and loop_max_us: the same as loop_p99_us.
constexpr std::array<ExpectKey, 2> kLoopKeys{{
    {"loop_p50_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "loop latency median"},
    {"loop_max_us", Bound::kAtMost, false, 0, kBig, true, RobotsDefault::kAll, false, "us",
     "loop latency maximum"},
}};

std::string allowed_keys() {
  std::string out;
  for (const ExpectKey& k : kKeys) out += (out.empty() ? "" : ", ") + std::string(k.key);
  for (const ExpectKey& k : kLoopKeys) out += ", " + std::string(k.key);
  return out;
}

std::string num(double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string range_text(const ExpectKey& k) {
  if (k.bound == Bound::kTrue) return "true";
  std::string kind = k.integer ? "an integer" : "a number";
  return kind + (k.lo_open ? " > " : " >= ") + num(k.lo) + " and <= " + num(k.hi);
}

/// The limit `v` for key `k`, or an error message.
std::optional<std::string> check_limit(const ExpectKey& k, double v) {
  const bool ok = std::isfinite(v) && (k.lo_open ? v > k.lo : v >= k.lo) && v <= k.hi &&
                  (!k.integer || v == std::floor(v));
  if (ok) return std::nullopt;
  return std::string(k.key) + " must be " + range_text(k);
}

std::string where(const std::string& file, const YAML::Mark& m) {
  if (m.is_null()) return file + ": ";
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "'" + n.Scalar() + "'";
}

std::optional<double> number_of(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

RobotSelection robots_of(const std::string& text, const std::string& field, const std::string& at) {
  RobotSelection s;
  if (text == "all") {
    s.kind = RobotSelection::Kind::kAll;
    return s;
  }
  if (text == "followers") {
    s.kind = RobotSelection::Kind::kFollowers;
    return s;
  }
  s.kind = RobotSelection::Kind::kList;
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    int id = -1;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), id);
    if (ec != std::errc{} || end != item.data() + item.size() || id < 0) {
      throw std::invalid_argument(
          at + field + " must be all, followers or a list of robot ids (got '" + text + "')");
    }
    s.ids.push_back(id);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  if (s.ids.empty()) throw std::invalid_argument(at + field + " must not be an empty list");
  return s;
}

Expectation read_one(const ExpectKey& k, const YAML::Node& value, const YAML::Mark& mark,
                     const std::string& file, const std::string& field) {
  Expectation e;
  e.key = &k;
  e.where = where(file, mark);
  const auto limit_of = [&](const YAML::Node& n, const YAML::Mark& m, const std::string& f) {
    if (k.bound == Bound::kTrue) {
      bool b = false;
      try {
        b = n.IsScalar() && n.as<bool>();
      } catch (const YAML::Exception&) {
      }
      if (!b)
        throw std::invalid_argument(where(file, m) + f + " must be true (got " + describe(n) + ")");
      return 1.0;
    }
    const auto v = number_of(n);
    if (!v)
      throw std::invalid_argument(where(file, m) + f + " must be " + range_text(k) + " (got " +
                                  describe(n) + ")");
    if (const auto bad = check_limit(k, *v)) {
      throw std::invalid_argument(where(file, m) + "expect." + *bad + " (got " + describe(n) + ")");
    }
    return *v;
  };
  if (!value.IsMap()) {
    e.limit = limit_of(value, mark, field);
    return e;
  }
  const std::string bound_key = k.bound == Bound::kAtLeast  ? "min"
                                : k.bound == Bound::kAtMost ? "max"
                                                            : "value";
  bool has_limit = false;
  for (const auto& kv : value) {
    const std::string name = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    const YAML::Mark m = v.IsNull() ? kv.first.Mark() : v.Mark();
    if (name == bound_key) {
      e.limit = limit_of(v, m, field + "." + name);
      has_limit = true;
    } else if (name == "robots") {
      if (k.robots == RobotsDefault::kRun) {
        throw std::invalid_argument(where(file, kv.first.Mark()) + field +
                                    " applies to the run, not to robots");
      }
      std::string text;
      if (v.IsSequence()) {
        for (const auto& id : v)
          text += (text.empty() ? "" : ",") + (id.IsScalar() ? id.Scalar() : std::string("?"));
        if (text.empty()) text = "[]";
      } else if (v.IsScalar()) {
        text = v.Scalar();
      } else {
        text = describe(v);
      }
      e.robots = robots_of(text, field + ".robots", where(file, m));
    } else if (name == "during") {
      bool b = false;
      try {
        b = v.as<bool>();
      } catch (const YAML::Exception&) {
        throw std::invalid_argument(where(file, m) + field + ".during must be true or false (got " +
                                    describe(v) + ")");
      }
      if (b && !k.during) {
        throw std::invalid_argument(
            where(file, m) + field +
            " cannot be checked during the run (during: true is for closest_approach_m)");
      }
      e.during = b;
    } else {
      throw std::invalid_argument(where(file, kv.first.Mark()) + "unknown key '" + name + "' in " +
                                  field + " (allowed: " + bound_key +
                                  (k.robots == RobotsDefault::kRun ? "" : ", robots") +
                                  (k.during ? ", during" : "") + ")");
    }
  }
  if (!has_limit) throw std::invalid_argument(e.where + field + " needs " + bound_key);
  return e;
}

std::string robot_list(const std::vector<int>& ids) {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab and newline are not XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

double measure(const ExpectKey& k, const RobotMeasures& r) {
  const std::string_view n = k.key;
  if (n == "converged_within_s") return r.converged_at_s;
  if (n == "max_error_m") return r.max_error_m;
  if (n == "rms_error_m") return r.rms_error_m;
  if (n == "closest_approach_m") return r.nearest_m;
  if (n == "late_step_rate")
    return r.rows ? r.late_steps / static_cast<double>(r.rows) : kNotMeasured;
  if (n == "deadline_misses") return r.deadline_misses;
  if (n == "dropped_samples") return r.dropped_samples;
  if (n == "state_hop_p50_us") return r.state_hop.p50;
  if (n == "state_hop_p99_us") return r.state_hop.p99;
  if (n == "state_hop_max_us") return r.state_hop.max;
  if (n == "cmd_hop_p50_us") return r.cmd_hop.p50;
  if (n == "cmd_hop_p99_us") return r.cmd_hop.p99;
  if (n == "cmd_hop_max_us") return r.cmd_hop.max;
  if (n == "loop_p50_us") return r.loop.p50;
  if (n == "loop_p99_us") return r.loop.p99;
  if (n == "loop_max_us") return r.loop.max;
  if (n == "string_ratio") return r.string_ratio;
  return kNotMeasured;
}

// Why a measure is missing, for the failure message.
std::string not_measured(const ExpectKey& k, const RobotMeasures& r, const RunMeasures& m) {
  const std::string_view n = k.key;
  if (n == "converged_within_s" || n == "max_error_m" || n == "rms_error_m") {
    return "never converged (|e| at the end " + num(r.final_error_m) + " m)";
  }
  if (n == "late_step_rate")
    return "not measured: the recording has no late column (a lockstep run)";
  if (!m.monitor_report) return "not measured: no monitor report";
  return "not measured: the monitor's report has no figure for robot " + std::to_string(r.id);
}

}  // namespace

std::span<const ExpectKey> expectation_keys() { return kKeys; }

const ExpectKey* find_expectation_key(std::string_view key) {
  for (const ExpectKey& k : kKeys) {
    if (k.key == key) return &k;
  }
  for (const ExpectKey& k : kLoopKeys) {
    if (k.key == key) return &k;
  }
  return nullptr;
}

std::string Expectation::text() const {
  if (key->bound == Bound::kTrue) return std::string(key->key);
  std::string s =
      std::string(key->key) + (key->bound == Bound::kAtMost ? " <= " : " >= ") + num(limit);
  if (during) s += " (during)";
  return s;
}

std::vector<Expectation> read_expectations(const YAML::Node& node, const std::string& file) {
  std::vector<Expectation> out;
  if (node.IsNull()) return out;
  if (!node.IsMap()) {
    throw std::invalid_argument(where(file, node.Mark()) +
                                "expect must be a map of expectation keys (got " + describe(node) +
                                ")");
  }
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
    const ExpectKey* k = find_expectation_key(name);
    if (!k) {
      throw std::invalid_argument(where(file, kv.first.Mark()) + "unknown key '" + name +
                                  "' in expect (allowed: " + allowed_keys() + ")");
    }
    if (!seen.insert(name).second) {
      throw std::invalid_argument(where(file, kv.first.Mark()) + "duplicate key '" + name +
                                  "' in expect (give a list for several robot sets)");
    }
    const YAML::Node& v = kv.second;
    const std::string field = "expect." + name;
    if (v.IsSequence()) {
      if (v.size() == 0)
        throw std::invalid_argument(where(file, v.Mark()) + field + " must not be an empty list");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const YAML::Node e = v[i];
        if (!e.IsMap()) {
          throw std::invalid_argument(where(file, e.Mark()) + field + "[" + std::to_string(i) +
                                      "] must be a map (got " + describe(e) + ")");
        }
        out.push_back(read_one(*k, e, e.Mark(), file, field + "[" + std::to_string(i) + "]"));
      }
    } else {
      out.push_back(read_one(*k, v, v.IsNull() ? kv.first.Mark() : v.Mark(), file, field));
    }
  }
  return out;
}

Expectation parse_expect_flag(const std::string& text) {
  const std::string at = "--expect '" + text + "': ";
  std::string body = text;
  Expectation e;
  e.where = at;
  if (const std::size_t a = body.rfind("@during"); a != std::string::npos && a + 7 == body.size()) {
    e.during = true;
    body.resize(a);
  }
  const std::size_t op = body.find_first_of("<>=");
  if (op == std::string::npos || op == 0) {
    throw std::invalid_argument(
        at + "must be KEY<=VALUE, KEY>=VALUE or no_child_failed=true (KEY[1,3] for robots)");
  }
  std::string key = body.substr(0, op);
  std::string robots;
  if (const std::size_t b = key.find('['); b != std::string::npos) {
    if (key.back() != ']')
      throw std::invalid_argument(at + "robots go in brackets after the key: KEY[1,3]<=VALUE");
    robots = key.substr(b + 1, key.size() - b - 2);
    key.resize(b);
  }
  const ExpectKey* k = find_expectation_key(key);
  if (!k)
    throw std::invalid_argument(at + "unknown key '" + key + "' (allowed: " + allowed_keys() + ")");
  e.key = k;
  std::string opstr = body.substr(op, body.size() > op + 1 && body[op + 1] == '=' ? 2 : 1);
  const std::string value = body.substr(op + opstr.size());
  const std::string want = k->bound == Bound::kAtMost    ? "<="
                           : k->bound == Bound::kAtLeast ? ">="
                                                         : "=";
  if (opstr != want) {
    throw std::invalid_argument(at + key +
                                (k->bound == Bound::kAtMost    ? " is an upper bound: use <="
                                 : k->bound == Bound::kAtLeast ? " is a lower bound: use >="
                                                               : " takes =true"));
  }
  if (e.during && !k->during) {
    throw std::invalid_argument(
        at + key + " cannot be checked during the run (@during is for closest_approach_m)");
  }
  if (!robots.empty()) {
    if (k->robots == RobotsDefault::kRun)
      throw std::invalid_argument(at + key + " applies to the run, not to robots");
    e.robots = robots_of(robots, "robots", at);
  }
  if (k->bound == Bound::kTrue) {
    if (value != "true")
      throw std::invalid_argument(at + key + " must be true (got '" + value + "')");
    e.limit = 1.0;
    return e;
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc{} || end != value.data() + value.size()) {
    throw std::invalid_argument(at + key + " must be " + range_text(*k) + " (got '" + value + "')");
  }
  if (const auto bad = check_limit(*k, v))
    throw std::invalid_argument(at + *bad + " (got '" + value + "')");
  e.limit = v;
  return e;
}

void check_expectation_robots(const std::vector<Expectation>& es,
                              const std::vector<int>& follower_ids) {
  std::vector<int> ids{0};
  ids.insert(ids.end(), follower_ids.begin(), follower_ids.end());
  for (const Expectation& e : es) {
    for (int id : e.robots.ids) {
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
        throw std::invalid_argument(e.where + std::string(e.key->key) + ": robot " +
                                    std::to_string(id) +
                                    " is not in the convoy (ids: " + robot_list(ids) + ")");
      }
    }
  }
}

std::string GateViolation::describe(const std::vector<Expectation>& e) const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "robot %d came within %.3f m of robot %d at sim time %.3f s",
                robot, measured, other, t);
  return e.at(expectation).text() + " failed during the run: " + buf;
}

std::vector<CheckResult> evaluate(const std::vector<Expectation>& es, const RunMeasures& m,
                                  const RunOutcome& o) {
  std::vector<CheckResult> out;
  std::map<int, const RobotMeasures*> by_id;
  for (const RobotMeasures& r : m.robots) by_id[r.id] = &r;
  for (std::size_t i = 0; i < es.size(); ++i) {
    const Expectation& e = es[i];
    const ExpectKey& k = *e.key;
    if (k.robots == RobotsDefault::kRun) {
      CheckResult c{e.text(),
                    std::string(k.key),
                    -1,
                    o.failed_children.empty(),
                    static_cast<double>(o.failed_children.size()),
                    0.0,
                    ""};
      if (!c.passed) {
        for (const std::string& f : o.failed_children)
          c.message += (c.message.empty() ? "" : "; ") + f;
      }
      out.push_back(c);
      continue;
    }
    std::vector<int> ids;
    const RobotSelection::Kind kind =
        e.robots.kind == RobotSelection::Kind::kDefault
            ? (k.robots == RobotsDefault::kAll ? RobotSelection::Kind::kAll
                                               : RobotSelection::Kind::kFollowers)
            : e.robots.kind;
    const bool listed = kind == RobotSelection::Kind::kList;
    if (listed) {
      ids = e.robots.ids;
    } else {
      for (const RobotMeasures& r : m.robots) {
        if (kind == RobotSelection::Kind::kFollowers && r.target < 0) continue;
        ids.push_back(r.id);
      }
    }
    for (int id : ids) {
      CheckResult c{e.text(), std::string(k.key), id, false, kNotMeasured, e.limit, ""};
      const std::string who = "robot " + std::to_string(id) + ": " + std::string(k.key) + " ";
      const auto it = by_id.find(id);
      if (it == by_id.end()) {
        c.message = "robot " + std::to_string(id) + " is not in the recording";
        out.push_back(c);
        continue;
      }
      const RobotMeasures& r = *it->second;
      // Not applicable: a tracking figure of the leader, a string ratio behind the leader.
      const bool follower_key = k.robots == RobotsDefault::kFollowers;
      const bool behind_leader =
          r.target >= 0 && by_id.count(r.target) && by_id.at(r.target)->target < 0;
      if (!listed && follower_key && (r.target < 0 || (k.key == "string_ratio" && behind_leader)))
        continue;
      if (o.gate && o.gate->expectation == i && o.gate->robot == id) {
        c.measured = o.gate->measured;
        c.message = who + num(c.measured) + " " + std::string(k.unit) + " at sim time " +
                    num(o.gate->t) + " s (with robot " + std::to_string(o.gate->other) +
                    "), limit >= " + num(e.limit) + "; the run was stopped there";
        out.push_back(c);
        continue;
      }
      c.measured = measure(k, r);
      if (std::isnan(c.measured)) {
        c.message = who + not_measured(k, r, m);
        out.push_back(c);
        continue;
      }
      c.passed = k.bound == Bound::kAtMost ? c.measured <= e.limit : c.measured >= e.limit;
      const std::string unit = k.unit.empty() ? "" : " " + std::string(k.unit);
      c.message = who + num(c.measured) + unit + ", limit " +
                  (k.bound == Bound::kAtMost ? "<= " : ">= ") + num(e.limit) + unit;
      out.push_back(c);
    }
  }
  return out;
}

std::string results_table(const std::vector<CheckResult>& rs) {
  std::ostringstream out;
  char line[320];
  std::snprintf(line, sizeof line, "%-40s %6s %12s %12s  %s\n", "expectation", "robot", "measured",
                "limit", "result");
  out << line;
  std::size_t failed = 0;
  for (const CheckResult& r : rs) {
    failed += !r.passed;
    const bool flag = r.key == "no_child_failed";
    std::snprintf(line, sizeof line, "%-40s %6s %12s %12s  %s\n", r.name.c_str(),
                  r.robot < 0 ? "run" : std::to_string(r.robot).c_str(),
                  flag ? (r.passed ? "none" : (num(r.measured) + " failed").c_str())
                       : num(r.measured).c_str(),
                  flag ? "-" : num(r.limit).c_str(), r.passed ? "pass" : "FAIL");
    out << line;
    if (!r.passed && !r.message.empty()) out << "    " << r.message << "\n";
  }
  out << rs.size() - failed << " of " << rs.size() << " expectations hold";
  out << (failed ? ", " + std::to_string(failed) + " failed\n" : "\n");
  return out.str();
}

std::string junit_xml(const std::vector<CheckResult>& rs, const std::string& suite, double time_s) {
  std::size_t failures = 0;
  for (const CheckResult& r : rs) failures += !r.passed;
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"twr-convoy\" tests=\"" << rs.size() << "\" failures=\"" << failures
      << "\" errors=\"0\" time=\"" << num(time_s) << "\">\n";
  out << "  <testsuite name=\"" << xml_escape(suite) << "\" tests=\"" << rs.size()
      << "\" failures=\"" << failures << "\" errors=\"0\" skipped=\"0\" time=\"" << num(time_s)
      << "\">\n";
  for (const CheckResult& r : rs) {
    const std::string name =
        r.name + (r.robot < 0 ? std::string() : " [robot " + std::to_string(r.robot) + "]");
    out << "    <testcase classname=\"" << xml_escape("twr-convoy." + suite) << "\" name=\""
        << xml_escape(name) << "\" time=\"0\"";
    if (r.passed) {
      out << "/>\n";
      continue;
    }
    out << ">\n      <failure message=\"" << xml_escape(r.message) << "\" type=\"expectation\">"
        << xml_escape(r.name + (r.robot < 0 ? "" : " for robot " + std::to_string(r.robot)) + ": " +
                      r.message)
        << "</failure>\n    </testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

std::string keys_markdown() {
  std::ostringstream out;
  out << "| key | bound | limit | robots by default | during | help |\n|---|---|---|---|---|---|\n";
  const auto row = [&](const ExpectKey& k) {
    out << "| `" << k.key << "` | "
        << (k.bound == Bound::kAtMost    ? "at most"
            : k.bound == Bound::kAtLeast ? "at least"
                                         : "holds")
        << " | " << range_text(k) << (k.unit.empty() ? "" : " [" + std::string(k.unit) + "]")
        << " | "
        << (k.robots == RobotsDefault::kAll         ? "all"
            : k.robots == RobotsDefault::kFollowers ? "followers"
                                                    : "the run")
        << " | " << (k.during ? "yes" : "no") << " | " << k.help << " |\n";
  };
  for (const ExpectKey& k : kKeys) row(k);
  for (const ExpectKey& k : kLoopKeys) row(k);
  return out.str();
}

}  // namespace twr::launch
