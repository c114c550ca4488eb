#include "bench/twr_bench/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "launch/shm_cleanup.hpp"

extern char** environ;

namespace twr::bench {
namespace fs = std::filesystem;

Child::Child(std::string name, std::vector<std::string> argv, const std::string& log)
    : name_(std::move(name)), log_(log) {
  if (argv.empty()) throw std::invalid_argument("Child " + name_ + ": empty argv");
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawn(&pid_, args[0], &actions, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + name_ + " (" + argv[0] + "): " + std::strerror(rc));
  }
}

Child::Child(Child&& o) noexcept
    : name_(std::move(o.name_)),
      log_(std::move(o.log_)),
      pid_(o.pid_),
      status_(o.status_),
      signalled_(o.signalled_),
      cpu_s_(o.cpu_s_) {
  o.pid_ = -1;
}

Child::~Child() {
  if (pid_ > 0 && !status_) stop();
}

void Child::reap_status(int wstatus, const struct rusage& u) {
  cpu_s_ = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
  if (WIFEXITED(wstatus)) {
    status_ = WEXITSTATUS(wstatus);
  } else if (WIFSIGNALED(wstatus)) {
    status_ = 128 + WTERMSIG(wstatus);
    signalled_ = true;
  } else {
    status_ = 255;
  }
}

bool Child::running() {
  if (pid_ <= 0 || status_) return false;
  int ws = 0;
  struct rusage usage {};
  const pid_t r = wait4(pid_, &ws, WNOHANG, &usage);
  if (r == pid_) {
    reap_status(ws, usage);
    return false;
  }
  if (r < 0 && errno == ECHILD) {  // already reaped elsewhere: should not happen
    status_ = 255;
    return false;
  }
  return true;
}

bool Child::wait_for(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool Child::stop(std::chrono::milliseconds grace) {
  if (!running()) return false;
  kill(pid_, SIGTERM);
  if (wait_for(grace)) return true;
  kill(pid_, SIGKILL);
  int ws = 0;
  struct rusage usage {};
  while (wait4(pid_, &ws, 0, &usage) < 0 && errno == EINTR) {
  }
  reap_status(ws, usage);
  return true;
}

std::string Child::describe() const {
  if (!status_) return "running";
  if (signalled_) return "killed by signal " + std::to_string(*status_ - 128);
  return "exit " + std::to_string(*status_);
}

std::optional<double> cpu_seconds(pid_t pid) {
  const std::string text = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto close = text.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream in(text.substr(close + 1));
  std::string field;
  // Fields after the command name start at field 3 (state); utime is 14, stime 15.
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  static const long tick = sysconf(_SC_CLK_TCK);
  return static_cast<double>(utime + stime) / static_cast<double>(tick);
}

std::optional<double> pss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/smaps_rollup");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Pss:", 0) == 0) return std::stod(line.substr(4));
  }
  return std::nullopt;
}

std::set<std::string> fastdds_shm_entries() { return twr::launch::fastdds_shm_entries(); }

int remove_orphaned_shm(const std::set<std::string>& before) {
  return twr::launch::remove_orphaned_segments(before);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string self_exe() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot read /proc/self/exe: " + ec.message());
  // A rebuild replaces the file while it runs: the path then holds the new build.
  std::string s = p.string();
  const std::string deleted = " (deleted)";
  if (s.size() > deleted.size() && s.compare(s.size() - deleted.size(), deleted.size(), deleted) == 0) {
    s.resize(s.size() - deleted.size());
  }
  return s;
}

}  // namespace twr::bench
