// common.hpp: what the twr-bench subcommands share: global options, DDS domains,
// progress lines, the run directory, medians and Markdown tables.
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/twr_bench/process.hpp"

namespace twr::bench {

// Paths of the convoy's programs: next to twr-bench, else (from the build tree) the
// build's, else in PATH (launch/programs.hpp). Empty until find() fills them.
struct Binaries {
  std::string sim, leader, follower, monitor;
  void find();  // throws std::runtime_error naming a program found nowhere
};

// Thrown when SIGINT/SIGTERM arrived: unwinding stops every child.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};
// Throws Interrupted if a shutdown signal arrived.
void check_interrupt();

struct Context {
  bool quick = false;
  int domain_first = 80;  // domains used: first .. last, one per run in turn
  int domain_last = 99;
  std::string logs;        // directory of every child's log (kept if --logs was given)
  bool keep_logs = false;
  std::set<std::string> shm_before;  // Fast DDS entries in /dev/shm when the bench started
  Binaries bin;
  int next = 0;
  mutable bool dirty = false;  // a child failed or had to be killed
  mutable bool failed = false;  // some run failed: keep the logs

  // The next domain of the cycle.
  int domain() { return domain_first + (next++ % (domain_last - domain_first + 1)); }
  // A fresh log path "<logs>/<tag>.log".
  std::string log_path(const std::string& tag) const { return logs + "/" + tag + ".log"; }
  // After a run: if any of `children` had to be signalled or failed, removes the Fast
  // DDS files in /dev/shm no process uses that were not there when the bench started.
  // `ended_by_collision`: the world reported a collision the run accepts as a result.
  void after_run(const std::vector<Child*>& children, bool ended_by_collision = false) const;
};

// "twr-bench: <text>" on stderr, at once.
void progress(const std::string& text);

double median(std::vector<double> v);
// The q quantile (0..1) of the samples by sorting (nearest rank); 0 when empty.
double quantile(std::vector<double> v, double q);

// A Markdown table printed to stdout.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  void print() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Number formatting for tables: fixed with `digits` decimals; "-" for NaN.
std::string fmt(double v, int digits = 0);

// The 1-minute load average now.
double load_average();

// Parses "1,4,16" into integers; throws std::invalid_argument naming the text.
std::vector<int> parse_int_list(const std::string& text);
// Parses "0,25.5,100" into numbers in [lo, hi); throws std::invalid_argument naming the
// flag and the item.
std::vector<double> parse_number_list(const std::string& flag, const std::string& text, double lo, double hi);

// A copy of the convoy's QoS profiles file (comm::profiles_path()) in `dir` with
// data-sharing OFF on the data_writer and data_reader profiles named in `profiles`
// ("cmd", "state"): their samples take the participant's transport. Returns its path;
// throws std::runtime_error naming a profile it cannot find.
std::string qos_without_data_sharing(const std::string& dir,
                                     const std::vector<std::string>& profiles);

// Sets an environment variable for the children spawned while it lives (empty value:
// leaves it as it is); restores the former value after.
class ScopedEnv {
 public:
  ScopedEnv(std::string name, const std::string& value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  bool set_ = false, had_ = false;
  std::string old_;
};

}  // namespace twr::bench
