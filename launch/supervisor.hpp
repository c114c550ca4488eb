#pragma once
// Child processes of a launch: started with their output captured line by line (each
// line prefixed with the child's name on our stdout, and kept in a log file per child),
// restarted on failure when asked, stopped with SIGTERM then SIGKILL after a grace
// period, and always reaped. A child gets SIGTERM from the kernel when the launcher dies
// (PR_SET_PDEATHSIG), so none outlives a SIGKILLed launcher.

#include <sys/types.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "launch/launch_config.hpp"

namespace twr::launch {

struct ChildSpec {
  std::string name;               ///< "world", "leader", "follower-3", "monitor"
  std::vector<std::string> argv;  ///< argv[0] is the program's path
  Restart restart = Restart::kNever;
  bool terminal = false;          ///< keeps our terminal (the dashboard); no capture
  /// Its niceness, set before exec so that every thread inherits it (0: the launcher's).
  /// A niceness it may not take (below the launcher's without CAP_SYS_NICE) is reported
  /// on its output, and it runs at the launcher's.
  int nice = 0;
};

/// How a child ended.
struct Exit {
  bool running = true;
  int status = 0;  ///< exit status, when it exited
  int signal = 0;  ///< the signal that ended it, when one did
  std::string describe() const;  ///< "was killed by signal 11 (SIGSEGV: Segmentation fault)"
  bool failed() const { return !running && (signal != 0 || status != 0); }
};

class Supervisor {
 public:
  /// `echo`: prefix children's lines on stdout (off while a dashboard owns the terminal).
  Supervisor(std::string log_dir, bool echo);
  ~Supervisor();  // stops and reaps whatever still runs

  /// Throws std::runtime_error when the program cannot be started.
  void start(const ChildSpec& spec);

  /// Copies output and reaps for up to `wait_ms`; restarts children that failed and asked
  /// for it (up to kMaxRestarts each). Returns the names of children that ended since the
  /// last call and will not be restarted.
  std::vector<std::string> poll(int wait_ms);

  /// SIGTERM to every running child, SIGKILL to those still running after `grace`;
  /// reaps all. Returns true if any child had to be killed.
  bool stop_all(std::chrono::milliseconds grace);
  /// Stops one child the same way.
  void stop(const std::string& name, std::chrono::milliseconds grace);

  const Exit& exit_of(const std::string& name) const;
  int restarts_of(const std::string& name) const;
  /// The child's process (its latest run's): the runner's own process for a child started
  /// through a runner (ssh), the program after `ip netns exec` (which execs it).
  pid_t pid_of(const std::string& name) const;
  bool running(const std::string& name) const;
  std::vector<std::string> names() const;
  /// True once any child (or any earlier run of a restarted one) ended by a signal.
  bool any_signalled() const { return signalled_; }
  /// Children that a signal other than SIGTERM, SIGINT or SIGKILL ended after they were told
  /// to stop (a crash on the way out), in start order.
  std::vector<std::string> crashed_while_stopping() const;
  /// The processes of every child run that has ended and been reaped (a restarted
  /// child's earlier runs too): known dead.
  std::vector<pid_t> ended_pids() const;
  /// The last line the child wrote (its error, when it failed); empty: none yet.
  const std::string& last_line_of(const std::string& name) const;
  /// The logs that could not be written: "writing 'logs/world.log' failed: No space left
  /// on device (errno 28): world's output from then on is not in it", one per log, in the
  /// order they failed. Each is said on stderr at once; the child's lines still reach
  /// stdout (echo) and last_line_of().
  const std::vector<std::string>& log_failures() const { return log_failures_; }

  static constexpr int kMaxRestarts = 5;
  /// A child's line longer than this is written out in pieces of this size [bytes].
  static constexpr std::size_t kMaxLine = 64 * 1024;

 private:
  struct Child;
  void spawn(Child& c);
  void pump(Child& c, bool flush);
  void write_log(Child& c, const char* text, std::size_t n);  // text, then a newline
  std::string log_dir_;
  bool echo_;
  std::map<std::string, std::unique_ptr<Child>> children_;
  std::vector<std::string> order_;
  bool signalled_ = false;
  std::vector<std::string> log_failures_;
};

}  // namespace twr::launch
