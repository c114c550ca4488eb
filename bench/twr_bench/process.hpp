// process.hpp: child processes of twr-bench (posix_spawn), what /proc says about them,
// and the Fast DDS files in /dev/shm that killed children leave.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace twr::bench {

// One child process, started with posix_spawn, stdout and stderr appended to `log`.
// The destructor stops it if it still runs (SIGTERM, then SIGKILL after the grace
// time) and reaps it: no child outlives its Child.
class Child {
 public:
  Child(std::string name, std::vector<std::string> argv, const std::string& log);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& other) noexcept;
  Child& operator=(Child&&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::string& log() const { return log_; }
  // Reaps it if it has ended (never blocks); true while it runs.
  bool running();
  // Waits until it ends or `timeout` passes (polling); true if it ended.
  bool wait_for(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`; reaps. Returns true if it had to be signalled.
  bool stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  // After it ended: exit status (0..255), or 128 + signal.
  std::optional<int> status() const { return status_; }
  bool signalled() const { return signalled_; }
  // After it ended: its user + system CPU time [s] (wait4's rusage of it).
  std::optional<double> cpu_s() const { return cpu_s_; }
  // "exit 0", "exit 1", "killed by signal 9" (or "running").
  std::string describe() const;

 private:
  std::string name_;
  std::string log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
  bool signalled_ = false;
  std::optional<double> cpu_s_;
  void reap_status(int wstatus, const struct rusage& usage);
};

// utime + stime of a live process [s]; nullopt if it is gone.
std::optional<double> cpu_seconds(pid_t pid);
// Proportional set size from /proc/<pid>/smaps_rollup [kB]; nullopt if unavailable.
std::optional<double> pss_kb(pid_t pid);

// Fast DDS names in /dev/shm: fastrtps_*, fast_datasharing_*, sem.fastrtps_*.
std::set<std::string> fastdds_shm_entries();
// Removes Fast DDS entries not in `before` that no process has open or mapped (what a
// killed child left); returns how many.
int remove_orphaned_shm(const std::set<std::string>& before);

// The whole text of a file ("" if unreadable).
std::string read_text(const std::string& path);
// This executable's path (/proc/self/exe).
std::string self_exe();

}  // namespace twr::bench
