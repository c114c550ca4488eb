#pragma once
// The pieces of a benchmark convoy run that hop, scale and lockstep share.

#include "bench/twr_bench/convoy.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <thread>

namespace twr::bench::detail {


using SteadyClock = std::chrono::steady_clock;
inline const double kNaN = std::nan("");

inline double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

inline nlohmann::json jnum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// One convoy: the world, the leader, followers 1..n (each tracking the one ahead) and
// optionally a monitor, each a child process with its own log.
struct ConvoySpec {
  std::string tag;
  std::vector<std::string> world, leader, follower, monitor;  // flags after the binary
  int followers = 1;
  bool with_monitor = false;
  double timeout_s = 120.0;  // the world must end within this
  bool collision_ok = false;  // world exit 3 (a collision) is a result, not a failure
  double stagger_s = 0.0;     // between one follower's start and the next's
  std::function<void(int)> on_follower_started;  // called after each follower's spawn
  std::function<void(pid_t)> on_world_started;   // called right after the world's spawn
};

class Convoy {
 public:
  Convoy(Context& ctx, const ConvoySpec& s) : ctx_(ctx), spec_(s) {
    children_.reserve(static_cast<std::size_t>(s.followers) + 3);
    auto start = [&](const std::string& name, const std::string& bin, std::vector<std::string> args) {
      args.insert(args.begin(), bin);
      children_.emplace_back(name, std::move(args), ctx.log_path(s.tag + "." + name));
    };
    start("world", ctx.bin.sim, s.world);
    if (s.on_world_started) s.on_world_started(children_.back().pid());
    start("leader", ctx.bin.leader, s.leader);
    for (int i = 1; i <= s.followers; ++i) {
      std::vector<std::string> a{"--id", std::to_string(i)};
      a.insert(a.end(), s.follower.begin(), s.follower.end());
      start("follower-" + std::to_string(i), ctx.bin.follower, a);
      if (s.on_follower_started) s.on_follower_started(i);
      if (s.stagger_s > 0.0 && i < s.followers) {
        check_interrupt();
        std::this_thread::sleep_for(std::chrono::duration<double>(s.stagger_s));
      }
    }
    if (s.with_monitor) start("monitor", ctx.bin.monitor, s.monitor);
    started_ = SteadyClock::now();
  }
  ~Convoy() {
    for (Child& c : children_) c.stop();
  }
  Convoy(const Convoy&) = delete;
  Convoy& operator=(const Convoy&) = delete;

  Child& world() { return children_.front(); }
  // The world reported a collision (exit 3) and the spec allowed it.
  bool collision() const { return collision_; }
  std::vector<Child>& children() { return children_; }
  Child* leader() { return &children_[1]; }
  std::vector<Child*> followers() {
    std::vector<Child*> out;
    for (int i = 0; i < spec_.followers; ++i) out.push_back(&children_[static_cast<std::size_t>(2 + i)]);
    return out;
  }

  // Waits for the world to end (calling tick every 50 ms), then for the others (15 s),
  // stops what still runs, reaps everything. Returns "" or what went wrong.
  std::string run(const std::function<void()>& tick = {}) {
    while (world().running()) {
      check_interrupt();
      if (seconds_since(started_) > spec_.timeout_s) break;
      if (tick) tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const auto others_end = SteadyClock::now() + std::chrono::seconds(15);
    for (Child& c : children_) {
      while (c.running() && SteadyClock::now() < others_end) {
        check_interrupt();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    std::string error;
    int failures = 0;
    for (Child& c : children_) {
      std::string what;
      if (c.stop()) {
        what = c.name() + " had to be stopped";
      } else if (&c == &world() && spec_.collision_ok && c.status() == 3) {
        collision_ = true;
      } else if (c.status() != 0) {
        what = c.name() + " " + c.describe() + " (log " + c.log() + ")";
      }
      if (what.empty()) continue;
      if (++failures <= 3) error += (error.empty() ? "" : "; ") + what;
    }
    if (failures > 3) error += "; and " + std::to_string(failures - 3) + " more";
    std::vector<Child*> all;
    for (Child& c : children_) all.push_back(&c);
    ctx_.after_run(all, collision_);
    return error;
  }

 private:
  Context& ctx_;
  ConvoySpec spec_;
  std::vector<Child> children_;
  SteadyClock::time_point started_;
  bool collision_ = false;
};

inline std::vector<std::string> dds_args(int domain, std::optional<int> max_peers = std::nullopt) {
  std::vector<std::string> a{"--domain", std::to_string(domain)};
  if (max_peers) {
    a.push_back("--max-peers");
    a.push_back(std::to_string(*max_peers));
  }
  return a;
}

inline std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline std::string rate_name(double hz) { return hz >= 1000 ? num(hz / 1000) + " kHz" : num(hz) + " Hz"; }

inline double json_number(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return kNaN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : kNaN;
}


}  // namespace twr::bench::detail
