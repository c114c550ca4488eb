#include "process_group.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace twr::test {

ProcessGroup::ProcessGroup(std::filesystem::path log_dir) : log_dir_(std::move(log_dir)) {
  std::filesystem::create_directories(log_dir_);
}

ProcessGroup::~ProcessGroup() {
  reap(false);
  bool any = false;
  for (auto& [name, c] : children_) {
    if (c.code < 0) {
      kill(c.pid, SIGCONT);  // a test may have stopped it
      kill(c.pid, SIGTERM);
      any = true;
    }
  }
  if (!any) return;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < deadline) {
    reap(false);
    bool running = false;
    for (auto& [name, c] : children_) running |= c.code < 0;
    if (!running) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& [name, c] : children_) {
    if (c.code < 0) kill(c.pid, SIGKILL);
  }
  reap(true);
}

void ProcessGroup::start(const std::string& name, const std::vector<std::string>& argv) {
  if (children_.count(name)) throw std::invalid_argument("process name used twice: " + name);
  const std::string log = (log_dir_ / (name + ".log")).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::to_string(rc));
  children_[name] = {pid, -1};
}

void ProcessGroup::reap(bool block) {
  for (auto& [name, c] : children_) {
    if (c.code >= 0) continue;
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, block ? 0 : WNOHANG);
    if (r == c.pid) {
      c.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
  }
}

bool ProcessGroup::wait_all(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    reap(false);
    bool running = false;
    for (auto& [name, c] : children_) running |= c.code < 0;
    if (!running) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void ProcessGroup::signal(const std::string& name, int sig) {
  reap(false);
  const auto it = children_.find(name);
  if (it != children_.end() && it->second.code < 0) kill(it->second.pid, sig);
}

bool ProcessGroup::wait_for(const std::string& name, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    reap(false);
    if (exit_code(name) >= 0) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int ProcessGroup::exit_code(const std::string& name) const {
  const auto it = children_.find(name);
  return it == children_.end() ? -1 : it->second.code;
}

std::string ProcessGroup::log(const std::string& name) const {
  return read_file(log_dir_ / (name + ".log"));
}

std::string ProcessGroup::report() const {
  std::ostringstream out;
  for (const auto& [name, c] : children_) {
    std::string text = log(name);
    if (text.size() > 1500) text = "..." + text.substr(text.size() - 1500);
    out << "--- " << name << " (exit " << c.code << ")\n" << text << "\n";
  }
  return out.str();
}

std::string test_domain() {
  const char* d = std::getenv("TWR_TEST_DOMAIN");
  if (d == nullptr || *d == '\0')
    throw std::runtime_error("TWR_TEST_DOMAIN is not set (ctest sets it)");
  return d;
}

std::filesystem::path test_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(TWR_TEST_TMP) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string skip_note(const std::string& reason) {
  const char* file = std::getenv("TWR_SKIP_NOTE");
  if (file != nullptr && *file != '\0') {
    const std::filesystem::path path{file};
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << reason << "\n";
  }
  return reason;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

// Waits for `fd` to become readable until `deadline`; false on timeout.
bool readable(int fd, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int n = poll(&p, 1, static_cast<int>(left.count()));
    if (n > 0) return true;
    if (n < 0 && errno != EINTR) return false;
  }
}

// Reads the inotify events readable() announced (what they name is looked up afterwards).
void drain(int fd) {
  alignas(inotify_event) char buffer[4096];
  [[maybe_unused]] const ssize_t n = read(fd, buffer, sizeof buffer);
}

}  // namespace

bool wait_for_file(const std::filesystem::path& path, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto written = [&] {
    std::error_code ec;
    return std::filesystem::file_size(path, ec) > 0 && !ec;
  };
  const int fd = inotify_init1(IN_CLOEXEC);
  if (fd < 0) throw std::runtime_error(std::string("inotify_init1: ") + std::strerror(errno));
  const std::string dir = path.parent_path().string(), name = path.filename().string();
  bool ok = inotify_add_watch(fd, dir.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO) >= 0;
  // Written before the watch began, or after: either way the file says so.
  while (ok && !written()) {
    if (!readable(fd, deadline)) break;
    drain(fd);  // which file was written: the file itself says
  }
  ok = written();
  close(fd);
  return ok;
}

bool wait_for_exit(pid_t pid, std::chrono::milliseconds timeout) {
  // The system call itself: glibc 2.36's <sys/pidfd.h> declares pidfd_open without C
  // linkage for C++.
  const int fd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
  if (fd < 0) return errno == ESRCH;  // gone already
  const bool ended = readable(fd, std::chrono::steady_clock::now() + timeout);
  close(fd);
  return ended;
}

OpenWatch::OpenWatch(const std::filesystem::path& path) : fd_(inotify_init1(IN_CLOEXEC)) {
  if (fd_ < 0 || inotify_add_watch(fd_, path.c_str(), IN_OPEN) < 0) {
    const std::string why = std::strerror(errno);
    if (fd_ >= 0) close(fd_);
    throw std::runtime_error("cannot watch " + path.string() + ": " + why);
  }
}

OpenWatch::~OpenWatch() { close(fd_); }

bool OpenWatch::wait(std::chrono::milliseconds timeout) {
  return readable(fd_, std::chrono::steady_clock::now() + timeout);
}

}  // namespace twr::test
