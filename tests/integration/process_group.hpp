#pragma once
// Test helper: starts programs as child processes, waits for them with a bound, and
// kills (only) the ones it started when it goes out of scope.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace twr::test {

class ProcessGroup {
 public:
  /// Logs go to `log_dir`/<name>.log (stdout and stderr together).
  explicit ProcessGroup(std::filesystem::path log_dir);
  ~ProcessGroup();  // SIGTERM, then SIGKILL after 3 s, to every child still running
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  /// Starts `argv[0]` with `argv`; `name` labels it in logs and results. Throws on failure.
  void start(const std::string& name, const std::vector<std::string>& argv);

  /// Sends `sig` to the named child if it is still running.
  void signal(const std::string& name, int sig);

  /// Waits until every child has exited or `timeout` passes. Returns true if all exited.
  bool wait_all(std::chrono::milliseconds timeout);
  /// Waits until the named child has exited or `timeout` passes.
  bool wait_for(const std::string& name, std::chrono::milliseconds timeout);

  /// Exit code of a finished child (128 + signal if killed), -1 while it runs.
  int exit_code(const std::string& name) const;
  /// The child's log, for failure messages.
  std::string log(const std::string& name) const;
  /// Every child's name, exit code and last log lines.
  std::string report() const;

 private:
  struct Child {
    pid_t pid = -1;
    int code = -1;
  };
  void reap(bool block);
  std::filesystem::path log_dir_;
  std::map<std::string, Child> children_;
};

/// The DDS domain CMake assigned to this test (TWR_TEST_DOMAIN), as text.
std::string test_domain();

/// A fresh directory for this test's files under the build tree's temp area.
std::filesystem::path test_dir(const std::string& name);

/// `reason`, also written to the file TWR_SKIP_NOTE names (ctest sets it; the run prints
/// every such note at its end, tests/CMakeLists.txt): GTEST_SKIP() << skip_note("why").
std::string skip_note(const std::string& reason);

/// Whole file as a string.
std::string read_file(const std::filesystem::path& path);

/// Waits until a file at `path` has been written and closed (inotify on its directory, no
/// polling); true at once if it exists, not empty. False after `timeout`.
bool wait_for_file(const std::filesystem::path& path, std::chrono::milliseconds timeout);

/// Waits until process `pid` (any process, not only a child of this one) has ended (a
/// pidfd, no polling); true at once if none runs. False after `timeout`.
bool wait_for_exit(pid_t pid, std::chrono::milliseconds timeout);

/// The opens of one file from the watch's construction on (inotify): a sign that a process
/// which reads the file at its start, and can be watched no other way, has started.
class OpenWatch {
 public:
  explicit OpenWatch(const std::filesystem::path& path);  // throws if it cannot watch
  ~OpenWatch();
  OpenWatch(const OpenWatch&) = delete;
  OpenWatch& operator=(const OpenWatch&) = delete;
  /// True once the file was opened since construction; false after `timeout`.
  bool wait(std::chrono::milliseconds timeout);

 private:
  int fd_ = -1;
};

}  // namespace twr::test
