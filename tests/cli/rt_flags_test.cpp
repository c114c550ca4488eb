// The real-time knobs (cli/rt_flags.hpp): the CPU list, and what applying them does to
// the process and to the threads it starts afterwards. Each apply runs in a forked child
// so that the test process keeps its own scheduler.
#include "cli/rt_flags.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <functional>
#include <string>
#include <thread>

#include "cli/exit_codes.hpp"

namespace twr::cli {
namespace {

using ::testing::HasSubstr;

TEST(CpuList, ReadsSinglesAndRangesSortedWithoutDuplicates) {
  EXPECT_EQ(parse_cpu_list("1", 2), (std::vector<int>{1}));
  EXPECT_EQ(parse_cpu_list("3,0-2,1", 8), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(parse_cpu_list("5-5", 8), (std::vector<int>{5}));
}

TEST(CpuList, RefusesWhatIsNotAListOfExistingCpusNamingIt) {
  struct Case {
    std::string list, needle;
  };
  for (const Case& c : {Case{"", "'' is not a CPU number"}, Case{"0,,1", "'' is not a CPU number"},
                        Case{"a", "'a' is not a CPU number"}, Case{"-1", "'' is not a CPU number"},
                        Case{"1x", "'1x' is not a CPU number"}, Case{"1-0", "the range '1-0' runs backwards"},
                        Case{"2", "CPU 2 does not exist (this system has CPUs 0-1)"},
                        Case{"99999999999", "'99999999999' is not a CPU number"}}) {
    SCOPED_TRACE(c.list);
    try {
      parse_cpu_list(c.list, 2);
      FAIL() << "accepted";
    } catch (const BadFlag& e) {
      EXPECT_THAT(e.what(), HasSubstr("--cpus '" + c.list + "'"));
      EXPECT_THAT(e.what(), HasSubstr(c.needle));
    }
  }
}

// Runs `body` in a forked child; returns its exit code (or 128 + signal).
int in_child(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) _exit(body());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool may_use_fifo() {
  rlimit r{};
  return geteuid() == 0 || (getrlimit(RLIMIT_RTPRIO, &r) == 0 && r.rlim_cur >= 5);
}

TEST(RtFlags, ApplyReachesTheProcessAndEveryThreadStartedAfterIt) {
  if (!may_use_fifo()) GTEST_SKIP() << "SCHED_FIFO needs root or an RLIMIT_RTPRIO >= 5";
  const int code = in_child([] {
    RtFlags f;
    f.rt_prio = 5;
    f.cpus = "0";
    f.mlockall = geteuid() == 0;
    try {
      apply_rt_flags(f);
    } catch (...) {
      return 10;
    }
    int thread_policy = -1;
    cpu_set_t thread_cpus;
    CPU_ZERO(&thread_cpus);
    std::thread([&] {
      thread_policy = sched_getscheduler(0);
      sched_getaffinity(0, sizeof thread_cpus, &thread_cpus);
    }).join();
    if (sched_getscheduler(0) != SCHED_FIFO) return 11;
    if (thread_policy != SCHED_FIFO) return 12;
    if (CPU_COUNT(&thread_cpus) != 1 || !CPU_ISSET(0, &thread_cpus)) return 13;
    return 0;
  });
  EXPECT_EQ(code, 0) << "10: apply threw, 11: process not SCHED_FIFO, 12: thread not, 13: thread's CPUs";
}

TEST(RtFlags, WithoutThePrivilegeTheErrorNamesTheFlagAndWhatItNeeds) {
  // A child that may not raise its priority: RLIMIT_RTPRIO 0 and, when root, no root.
  const int code = in_child([] {
    const rlimit zero{0, 0};
    if (setrlimit(RLIMIT_RTPRIO, &zero) != 0) return 20;
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) return 21;
    RtFlags f;
    f.rt_prio = 50;
    try {
      apply_rt_flags(f);
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      const bool named = what.find("--rt-prio 50: sched_setscheduler(SCHED_FIFO) failed") == 0 &&
                         what.find("needs CAP_SYS_NICE, or an RLIMIT_RTPRIO of at least 50; it is 0") !=
                             std::string::npos;
      return named ? 0 : 22;
    }
    return 23;
  });
  EXPECT_EQ(code, 0) << "20/21: could not drop the privilege, 22: message, 23: no error";
}

}  // namespace
}  // namespace twr::cli
