#pragma once
// What the monitor knows about a convoy, fed from the DDS listener threads and read by
// the dashboard and the headless report. No DDS and no terminal here: plain data,
// thread-safe, testable.

#include <twr.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/latency.hpp"
#include "guard/sample_guard.hpp"

namespace twr::monitor {

enum class Health { kOk, kStale, kLost, kStopped, kWaiting };
const char* health_name(Health h);

/// Drops of one reader as JSON-friendly names: "non_finite", "out_of_limits", "wrong_id",
/// "seq_repeated", "seq_backwards", "future_stamp", "foreign_writer" (indexed by
/// twr::DropReason).
extern const char* const kDropKeys[guard::kReasons];

struct Thresholds {
  double stale_periods = 3.0;      ///< no state for this many world periods: STALE
  double lost_s = 2.0;             ///< no state for this long: LOST [s]
  double cmd_stale_s = 0.5;        ///< command older than this: STALE [s]
  double close_m = 0.3;            ///< robots closer than this raise an alert [m]
};

struct Alert {
  std::int64_t at_ns;  ///< CLOCK_MONOTONIC
  std::string text;
};

struct TrailPoint {
  double x, y;
};

/// Percentiles of a latency histogram, as copied into a snapshot [us].
struct LatencySummary {
  std::uint64_t n = 0;
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0, stddev = 0;
  static LatencySummary of(const core::LatencyHistogram& h);
};

/// One robot as shown: the newest samples and statistics over the run.
struct RobotView {
  std::uint32_t id = 0;
  bool leader = false;
  std::int32_t target = -1;
  std::optional<twr::RobotState> state;
  std::int64_t state_recv_ns = 0;
  std::optional<twr::VelocityCommand> cmd;
  std::int64_t cmd_recv_ns = 0;
  std::optional<twr::TrackerStatus> status;
  std::optional<twr::RobotLink> link;  ///< from the world status (real time)
  std::uint64_t states = 0, commands = 0, bad_samples = 0, stale_events = 0;
  double state_rate_hz = 0.0;          ///< 1 / (moving average of the inter-arrival time)
  double mean_period_us = 0.0;         ///< that moving average [us]
  double gap_m = NAN;                  ///< to its target [m]
  /// String stability: the L2 norm of its spacing error over its target's (both from
  /// their status, as each follower sees its error); NaN unless both are followers.
  double string_ratio = NAN;
  // Summaries of the model's histograms, filled by snapshot() (the histograms themselves
  // stay in the model: copying them every frame would hold the listeners up).
  LatencySummary state_hop;     ///< world write -> monitor [us]
  LatencySummary cmd_hop;       ///< robot write -> monitor [us]
  LatencySummary loop;          ///< state stamp -> monitor has the answer [us]
  LatencySummary interarrival;  ///< between states [us]
  std::deque<TrailPoint> trail;        ///< every 0.1 s of sim time, newest last
  std::deque<double> error_history;    ///< distance to reference, every 0.1 s
  double max_error_m = 0.0;
  std::int64_t error_tick = -1;        ///< 0.1 s tick of the last error_history point
  Health health = Health::kWaiting;
};

/// A consistent copy for drawing.
struct Snapshot {
  std::vector<RobotView> robots;  ///< roster order
  std::optional<twr::Roster> roster;
  std::optional<twr::WorldStatus> world;
  std::vector<Alert> alerts;      ///< newest last
  std::int64_t now_ns = 0;
  std::uint64_t bad_rosters = 0;  ///< rosters dropped by the checks (guard::roster_fault)
};

class Model {
 public:
  explicit Model(Thresholds thresholds = {});

  // Listener-thread entry points; `recv_ns` is CLOCK_MONOTONIC when the sample arrived.
  void on_roster(const twr::Roster& roster);
  void on_state(const twr::RobotState& s, std::int64_t recv_ns);
  void on_command(const twr::VelocityCommand& c, std::int64_t recv_ns);
  /// A status read on robot `topic_id`'s status topic: it belongs to that robot, whatever
  /// its payload's id says (under security only robot i may write twr/i/status, but
  /// nothing checks the id inside). A status whose id differs is counted in that robot's
  /// bad_samples, with an alert, and not shown.
  void on_status(std::uint32_t topic_id, const twr::TrackerStatus& s);
  void on_world(const twr::WorldStatus& w);
  /// A sample on robot `topic_id`'s topic that the link's checks dropped (`kind`: "state",
  /// "command"): counted in bad_samples, with an alert.
  void on_dropped(std::uint32_t topic_id, const char* kind, twr::DropReason reason,
                  std::int64_t recv_ns);

  /// Re-derives health and raises alerts for time passing with no data (call ~10 Hz).
  void tick(std::int64_t now_ns);
  Snapshot snapshot(std::int64_t now_ns) const;
  /// Ids in the newest roster (to subscribe to); empty before one arrives.
  std::vector<std::uint32_t> roster_ids() const;
  /// The same into `out`, whose capacity is kept (a per-step caller allocates nothing).
  void roster_ids(std::vector<std::uint32_t>& out) const;
  /// Robots the monitor follows at most (readers are made for at most this many ids: the
  /// newest roster's; those of ids it no longer names are reclaimed).
  static constexpr std::size_t kMaxRobots = 256;
  /// Ids followed now: the newest roster's, at most kMaxRobots.
  std::size_t followed() const;
  /// The roster's epoch and run state (-1 before one arrives).
  int run_state() const;

 private:
  RobotView* find(std::uint32_t id);
  void alert(std::int64_t now_ns, std::string text);

  Thresholds th_;
  mutable std::mutex mutex_;
  std::optional<twr::Roster> roster_;
  std::optional<twr::WorldStatus> world_;
  std::map<std::uint32_t, RobotView> robots_;
  struct Histograms {
    core::LatencyHistogram state_hop{20'000}, cmd_hop{20'000}, loop{20'000}, interarrival{200'000};
  };
  std::map<std::uint32_t, Histograms> hist_;
  std::vector<std::uint32_t> order_;
  std::set<std::uint32_t> named_;  // the ids followed: the newest roster's
  std::uint64_t bad_rosters_ = 0;
  std::deque<Alert> alerts_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, bool> close_pairs_;
};

}  // namespace twr::monitor
