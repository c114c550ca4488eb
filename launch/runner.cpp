#include "launch/runner.hpp"

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace twr::launch {
namespace fs = std::filesystem;

namespace {

std::optional<Runner> first_of(std::initializer_list<const std::optional<Runner>*> in_order) {
  for (const std::optional<Runner>* r : in_order) {
    if (r->has_value()) {
      if ((*r)->command.empty()) return std::nullopt;  // runner: local
      return *r;
    }
  }
  return std::nullopt;
}

std::string words(const std::vector<std::string>& w) {
  std::string out;
  for (const std::string& s : w) out += (out.empty() ? "" : " ") + s;
  return out;
}

bool runnable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::optional<Runner> runner_of(const LaunchConfig& c, const std::string& name) {
  if (name == "world") return first_of({&c.world_runner, &c.runner});
  if (name == "leader") return first_of({&c.leader_runner, &c.runner});
  if (name == "monitor") return first_of({&c.monitor_runner, &c.runner});
  for (const FollowerSpec& f : followers_of(c)) {
    if (name == "follower-" + std::to_string(f.id))
      return first_of({&f.runner, &c.followers_runner, &c.runner});
  }
  return std::nullopt;
}

std::vector<std::string> child_names(const LaunchConfig& c) {
  std::vector<std::string> out{"world", "leader"};
  for (const FollowerSpec& f : followers_of(c)) out.push_back("follower-" + std::to_string(f.id));
  out.push_back("monitor");
  return out;
}

std::vector<std::string> children_through_runners(const LaunchConfig& c) {
  std::vector<std::string> out;
  for (const std::string& name : child_names(c)) {
    if (const auto r = runner_of(c, name)) out.push_back(name + " (" + words(r->command) + ")");
  }
  return out;
}

void run_through(ChildSpec& child, const Runner& r, const std::string& program,
                 const std::string& path) {
  if (r.command.empty()) return;
  if (r.programs == "PATH") {
    child.argv.at(0) = program;
  } else if (!r.programs.empty()) {
    child.argv.at(0) = (fs::path(r.programs) / program).string();
  }
  std::string first = r.command.front();
  if (first.find('/') != std::string::npos) {
    if (!runnable(first)) {
      throw std::invalid_argument(r.field + ": cannot run " + first +
                                  " (no such program, or not executable)");
    }
  } else {
    std::stringstream dirs(path);
    std::string dir, found;
    while (found.empty() && std::getline(dirs, dir, ':')) {
      const fs::path candidate = fs::path(dir.empty() ? "." : dir) / first;
      if (runnable(candidate)) found = fs::absolute(candidate).string();
    }
    if (found.empty())
      throw std::invalid_argument(r.field + ": " + first + " not found in PATH (" + path + ")");
    first = found;
  }
  std::vector<std::string> argv{first};
  argv.insert(argv.end(), r.command.begin() + 1, r.command.end());
  argv.insert(argv.end(), child.argv.begin(), child.argv.end());
  child.argv = std::move(argv);
}

void check_runner_discovery(const LaunchConfig& c, const DiscoveryPlan& plan) {
  if (!plan.start_server) return;
  const auto remote = children_through_runners(c);
  if (remote.empty()) return;
  throw std::invalid_argument("discovery: the launcher's own Discovery Server (" + plan.why +
                              ") listens on 127.0.0.1 of the launcher's host, out of reach of a "
                              "child started through a runner (" +
                              remote.front() +
                              "); give discovery_server: IP:PORT, a server every host reaches "
                              "(scripts/discovery-server), or discovery: "
                              "simple");
}

std::string runner_transport_warning(const LaunchConfig& c) {
  if (c.transport.rfind("udp:", 0) == 0) return "";
  const auto remote = children_through_runners(c);
  if (remote.empty()) return "";
  return "transport " + c.transport +
         " stays on each host: a child started through a runner on another host (" +
         remote.front() + ") does not reach the others over it; use udp:<interface>";
}

}  // namespace twr::launch
