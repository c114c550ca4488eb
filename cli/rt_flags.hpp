#pragma once
// --rt-prio, --cpus and --mlockall: the real-time knobs every DDS program takes, applied
// before the program's first DDS participant so that every thread Fast DDS starts
// inherits them (a thread made with default attributes inherits its creator's policy,
// priority and CPU mask).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace twr::cli {

struct RtFlags {
  int rt_prio = 0;       ///< SCHED_FIFO priority 1..99; 0 = the normal scheduler
  std::string cpus;      ///< "0,2-3": the CPUs the process may run on; empty = all
  bool mlockall = false;  ///< lock every current and future page in memory
  bool operator==(const RtFlags&) const = default;
};

/// Adds --rt-prio, --cpus and --mlockall (group "Real time").
void add_rt_flags(CLI::App& app, RtFlags& flags);

/// "0,2-3" -> {0, 2, 3}, sorted, no duplicates. Throws BadFlag naming --cpus and the
/// value for anything else (an empty item, a reversed range, a CPU past `cpu_count`).
std::vector<int> parse_cpu_list(const std::string& list, int cpu_count);

/// Applies the flags to the calling process. Throws BadFlag for a CPU that does not
/// exist, std::runtime_error naming the flag, the system call's error and the privilege
/// it needs (CAP_SYS_NICE or RLIMIT_RTPRIO, CAP_IPC_LOCK or RLIMIT_MEMLOCK) where the
/// process may not.
void apply_rt_flags(const RtFlags& flags);

}  // namespace twr::cli
