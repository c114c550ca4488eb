#include "cli/rt_flags.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "cli/exit_codes.hpp"

namespace twr::cli {

namespace {

constexpr int kMaxFifoPriority = 99;

int parse_cpu(const std::string& item, const std::string& list, int cpu_count) {
  std::size_t used = 0;
  int cpu = -1;
  try {
    cpu = std::stoi(item, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (item.empty() || used != item.size() || cpu < 0 || item[0] == '+') {
    throw BadFlag("--cpus '" + list + "': '" + item + "' is not a CPU number");
  }
  if (cpu >= cpu_count) {
    throw BadFlag("--cpus '" + list + "': CPU " + item + " does not exist (this system has CPUs 0-" +
                  std::to_string(cpu_count - 1) + ")");
  }
  return cpu;
}

std::string rlimit_text(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return "unknown";
  return r.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(r.rlim_cur);
}

}  // namespace

void add_rt_flags(CLI::App& app, RtFlags& f) {
  const std::string group = "Real time";
  app.add_option("--rt-prio", f.rt_prio,
                 "run under SCHED_FIFO at this priority (1-99), every thread of the process "
                 "(needs CAP_SYS_NICE or an RLIMIT_RTPRIO at least this high)")
      ->check(CLI::Range(1, kMaxFifoPriority))
      ->group(group);
  app.add_option("--cpus", f.cpus, "run only on these CPUs, e.g. 1 or 0,2-3")->group(group);
  app.add_flag("--mlockall", f.mlockall,
               "lock every page of the process in memory, now and later (needs CAP_IPC_LOCK or "
               "a big enough RLIMIT_MEMLOCK)")
      ->group(group);
}

std::vector<int> parse_cpu_list(const std::string& list, int cpu_count) {
  std::vector<int> cpus;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      cpus.push_back(parse_cpu(item, list, cpu_count));
    } else {
      const int lo = parse_cpu(item.substr(0, dash), list, cpu_count);
      const int hi = parse_cpu(item.substr(dash + 1), list, cpu_count);
      if (hi < lo) throw BadFlag("--cpus '" + list + "': the range '" + item + "' runs backwards");
      for (int c = lo; c <= hi; ++c) cpus.push_back(c);
    }
    start = comma + 1;
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

void apply_rt_flags(const RtFlags& f) {
  if (!f.cpus.empty()) {
    const int count = static_cast<int>(std::min<long>(sysconf(_SC_NPROCESSORS_CONF), CPU_SETSIZE));
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : parse_cpu_list(f.cpus, count)) CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      throw std::runtime_error("--cpus " + f.cpus + ": sched_setaffinity failed: " + std::strerror(errno) +
                               " (a CPU outside this process's cpuset?)");
    }
  }
  if (f.rt_prio > 0) {
    sched_param p{};
    p.sched_priority = f.rt_prio;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      const int e = errno;
      throw std::runtime_error("--rt-prio " + std::to_string(f.rt_prio) +
                               ": sched_setscheduler(SCHED_FIFO) failed: " + std::strerror(e) +
                               " (needs CAP_SYS_NICE, or an RLIMIT_RTPRIO of at least " +
                               std::to_string(f.rt_prio) + "; it is " + rlimit_text(RLIMIT_RTPRIO) + ")");
    }
  }
  if (f.mlockall && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int e = errno;
    throw std::runtime_error(std::string("--mlockall: mlockall failed: ") + std::strerror(e) +
                             " (needs CAP_IPC_LOCK, or an RLIMIT_MEMLOCK as big as the process; it is " +
                             rlimit_text(RLIMIT_MEMLOCK) + " bytes)");
  }
}

}  // namespace twr::cli
