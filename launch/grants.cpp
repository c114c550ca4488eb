#include "launch/grants.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace twr::launch {

bool retargets(const FollowerSpec& f) {
  const auto& a = f.extra_args;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--on-target-lost=retarget") return true;
    if (a[i] == "--on-target-lost" && i + 1 < a.size() && a[i + 1] == "retarget") return true;
  }
  return false;
}

std::vector<int> tracked_robots(const LaunchConfig& c, const FollowerSpec& f) {
  std::map<int, int> target;  // follower id -> the robot it tracks
  for (const FollowerSpec& s : followers_of(c)) target[s.id] = s.target.value_or(s.id - 1);
  int t = f.target.value_or(f.id - 1);
  std::vector<int> out{t};
  if (!retargets(f)) return out;
  std::set<int> seen{f.id};
  while (t != 0 && target.count(t) && seen.insert(t).second) {
    t = target[t];
    out.push_back(t);
  }
  return out;
}

std::vector<std::string> subscribe_patterns(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t at = text.find("<subscribe>"); at != std::string::npos;
       at = text.find("<subscribe>", at + 1)) {
    const std::size_t end = text.find("</subscribe>", at);
    if (end == std::string::npos) break;
    const std::string rule = text.substr(at, end - at);
    for (std::size_t t = rule.find("<topic>"); t != std::string::npos;
         t = rule.find("<topic>", t + 1)) {
      const std::size_t from = t + 7, to = rule.find("</topic>", from);
      if (to == std::string::npos) break;
      out.push_back(rule.substr(from, to - from));
    }
  }
  return out;
}

std::vector<std::string> missing_grants(const LaunchConfig& c) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  if (c.security.empty()) return out;
  for (const FollowerSpec& f : followers_of(c)) {
    const std::string name = "follower-" + std::to_string(f.id);
    const fs::path file = fs::path(security_bundle_of(c, name)) / "permissions.p7s";
    std::ifstream in(file);
    if (!in) {
      out.push_back(name + " has no bundle (" + file.string() + " not found)");
      continue;
    }
    std::ostringstream text;
    text << in.rdbuf();
    const std::vector<std::string> granted = subscribe_patterns(text.str());
    for (const int t : tracked_robots(c, f)) {
      const std::string topic = "twr/" + std::to_string(t) + "/state";
      const bool ok = std::any_of(granted.begin(), granted.end(), [&](const std::string& p) {
        return fnmatch(p.c_str(), topic.c_str(), 0) == 0;
      });
      if (!ok) out.push_back(name + " may not read " + topic);
    }
  }
  return out;
}

}  // namespace twr::launch
