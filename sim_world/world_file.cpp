#include "sim_world/world_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <map>
#include <set>
#include <stdexcept>

namespace twr::sim {
namespace {

[[noreturn]] void bad(const std::string& path, const YAML::Node& node, const std::string& what) {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) throw std::invalid_argument(path + ": " + what);
  throw std::invalid_argument(path + ":" + std::to_string(m.line + 1) + ":" +
                              std::to_string(m.column + 1) + ": " + what);
}

// Every key of map `node` (named `where`) must be one of `known` (a list for messages).
void known_keys(const std::string& path, const YAML::Node& node, const std::string& where,
                std::initializer_list<const char*> known) {
  if (!node.IsMap()) bad(path, node, where + " must be a map");
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) bad(path, kv.first, "keys in " + where + " must be names");
    const std::string key = kv.first.Scalar();
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok)
      bad(path, kv.first, "unknown key '" + key + "' in " + where + " (known: " + list + ")");
  }
}

double number(const std::string& path, const YAML::Node& node, const std::string& field) {
  double v = NAN;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
  }
  if (!std::isfinite(v))
    bad(path, node, field + " must be a finite number (got '" + YAML::Dump(node) + "')");
  return v;
}

// A robot id: a whole number in 0..kMaxRobotId (a fraction or a huge value is never cast).
constexpr double kMaxRobotId = 1'000'000;
int robot_id(const std::string& path, const YAML::Node& node, const std::string& field) {
  const double v = number(path, node, field);
  if (v < 0 || v > kMaxRobotId || v != std::floor(v)) {
    bad(path, node, field + " must be a whole number in 0..1000000 (got " + YAML::Dump(node) + ")");
  }
  return static_cast<int>(v);
}

}  // namespace

Scenario read_world_file(const std::string& path, Scenario s) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  known_keys(path, root, "the robots file", {"robot_radius", "limits", "robots"});
  if (const YAML::Node r = root["robot_radius"]) {
    s.robot_radius = number(path, r, "robot_radius");
    if (!std::isfinite(s.robot_radius) || s.robot_radius <= 0) {
      bad(path, r, "robot_radius must be a number > 0 (got " + YAML::Dump(r) + ")");
    }
  }
  if (const YAML::Node l = root["limits"]) {
    for (const auto& kv : l) {
      const std::string key = kv.first.Scalar();
      const double v = number(path, kv.second, "limits." + key);
      if (key == "max_wheel_speed") {
        s.limits.max_wheel_speed = v;
      } else if (key == "max_wheel_accel") {
        s.limits.max_wheel_accel = v;
      } else if (key == "track_width") {
        s.limits.track_width = v;
      } else {
        bad(path, kv.first, "unknown field limits." + key +
                                " (known: max_wheel_speed, max_wheel_accel, track_width)");
      }
    }
    try {
      s.limits.validate();
    } catch (const std::invalid_argument& e) {
      bad(path, l, std::string("limits: ") + e.what());
    }
  }
  const YAML::Node robots = root["robots"];
  if (!robots || !robots.IsSequence() || robots.size() == 0) {
    throw std::invalid_argument(path + ": needs a non-empty 'robots' list");
  }
  s.robots.clear();
  std::set<int> ids;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const YAML::Node r = robots[i];
    const std::string where = "robots[" + std::to_string(i) + "]";
    known_keys(path, r, where, {"id", "target", "pose"});
    if (!r["id"]) bad(path, r, where + " needs an id");
    ScenarioRobot robot;
    robot.id = robot_id(path, r["id"], where + ".id");
    if (!ids.insert(robot.id).second) {
      bad(path, r["id"], where + ".id " + std::to_string(robot.id) + " is negative or repeated");
    }
    if (r["target"]) robot.target = robot_id(path, r["target"], where + ".target");
    const YAML::Node pose = r["pose"];
    if (!pose || !pose.IsSequence() || pose.size() != 3) {
      bad(path, r, where + ".pose must be [x, y, psi]");
    }
    robot.start = {number(path, pose[0], where + ".pose[0]"), number(path, pose[1], where + ".pose[1]"),
                   number(path, pose[2], where + ".pose[2]")};
    s.robots.push_back(robot);
  }
  if (s.robots.front().target >= 0) {
    throw std::invalid_argument(path + ": robots[0] must be the leader (no target)");
  }
  for (const ScenarioRobot& r : s.robots) {
    if (r.target >= 0 && !ids.count(r.target)) {
      throw std::invalid_argument(path + ": robot " + std::to_string(r.id) + " tracks unknown robot " +
                                  std::to_string(r.target));
    }
  }
  if (const std::string cycle = target_cycle(s.robots); !cycle.empty()) throw std::invalid_argument(path + ": " + cycle);
  return s;
}

std::string target_cycle(const std::vector<ScenarioRobot>& robots) {
  std::map<int, int> target;
  for (const ScenarioRobot& r : robots) target[r.id] = r.target;
  for (const ScenarioRobot& r : robots) {
    if (r.target == r.id) return "robot " + std::to_string(r.id) + " tracks itself";
    // Follow the targets from r: a chain reaches a leader (or an unknown id) within n hops.
    std::string chain = std::to_string(r.id);
    int at = r.id;
    for (std::size_t hops = 0; hops <= robots.size(); ++hops) {
      const auto it = target.find(at);
      if (it == target.end() || it->second < 0) break;
      at = it->second;
      chain += " -> " + std::to_string(at);
      if (at == r.id) return "robots " + chain + " track each other in a cycle (none reaches the leader)";
    }
  }
  return "";
}

}  // namespace twr::sim
