#include "launch/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace twr::launch {

struct Supervisor::Child {
  ChildSpec spec;
  pid_t pid = -1;
  int out = -1;  // read end of the child's stdout+stderr
  std::string partial;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log{nullptr, &std::fclose};
  Exit exit;
  int restarts = 0;
  bool stopping = false;
};

std::string Exit::describe() const {
  if (running) return "still running";
  if (signal != 0) {
    const char* abbrev = sigabbrev_np(signal);
    return "was killed by signal " + std::to_string(signal) + " (" +
           (abbrev ? "SIG" + std::string(abbrev) + ": " : std::string()) + strsignal(signal) + ")";
  }
  return "exited with status " + std::to_string(status);
}

Supervisor::Supervisor(std::string log_dir, bool echo) : log_dir_(std::move(log_dir)), echo_(echo) {
  std::filesystem::create_directories(log_dir_);
}

Supervisor::~Supervisor() { stop_all(std::chrono::milliseconds(2000)); }

void Supervisor::start(const ChildSpec& spec) {
  if (children_.count(spec.name)) throw std::invalid_argument("child name used twice: " + spec.name);
  auto c = std::make_unique<Child>();
  c->spec = spec;
  const std::string log = log_dir_ + "/" + spec.name + ".log";
  c->log.reset(std::fopen(log.c_str(), "we"));  // close-on-exec: no child inherits it
  if (!c->log) throw std::runtime_error("cannot write " + log);
  spawn(*c);
  order_.push_back(spec.name);
  children_[spec.name] = std::move(c);
}

void Supervisor::spawn(Child& c) {
  int fds[2] = {-1, -1};
  if (!c.spec.terminal && pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe: " + std::string(strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  if (!c.spec.terminal) {
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    // Its own process group: Ctrl-C reaches the launcher only, which then stops them all.
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  }
  std::vector<char*> args;
  for (const std::string& a : c.spec.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, args[0], &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (fds[1] >= 0) close(fds[1]);
  if (rc != 0) {
    if (fds[0] >= 0) close(fds[0]);
    throw std::runtime_error("cannot start " + c.spec.name + " (" + c.spec.argv[0] + "): " + strerror(rc));
  }
  c.out = fds[0];
  if (c.out >= 0) fcntl(c.out, F_SETFL, O_NONBLOCK);
  c.exit = Exit{};
  c.stopping = false;
}

void Supervisor::pump(Child& c, bool flush) {
  if (c.out < 0) return;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(c.out, buf, sizeof buf);
    if (n > 0) {
      c.partial.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {  // the child closed its output
      close(c.out);
      c.out = -1;
      flush = true;
    }
    break;
  }
  std::size_t start = 0;
  for (std::size_t nl; (nl = c.partial.find('\n', start)) != std::string::npos; start = nl + 1) {
    const std::string line = c.partial.substr(start, nl - start);
    std::fprintf(c.log.get(), "%s\n", line.c_str());
    if (echo_) std::printf("[%s] %s\n", c.spec.name.c_str(), line.c_str());
  }
  c.partial.erase(0, start);
  if (flush && !c.partial.empty()) {
    std::fprintf(c.log.get(), "%s\n", c.partial.c_str());
    if (echo_) std::printf("[%s] %s\n", c.spec.name.c_str(), c.partial.c_str());
    c.partial.clear();
  }
  std::fflush(c.log.get());
  if (echo_) std::fflush(stdout);
}

std::vector<std::string> Supervisor::poll(int wait_ms) {
  std::vector<pollfd> fds;
  for (auto& [name, c] : children_) {
    if (c->out >= 0) fds.push_back({c->out, POLLIN, 0});
  }
  if (fds.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
  } else {
    ::poll(fds.data(), fds.size(), wait_ms);
  }
  std::vector<std::string> ended;
  for (const std::string& name : order_) {
    Child& c = *children_[name];
    pump(c, false);
    if (!c.exit.running || c.pid < 0) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
    pump(c, true);
    c.exit.running = false;
    if (WIFEXITED(status)) c.exit.status = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) {
      c.exit.signal = WTERMSIG(status);
      signalled_ = true;
    }
    if (c.exit.failed() && !c.stopping && c.spec.restart == Restart::kOnFailure &&
        c.restarts < kMaxRestarts) {
      ++c.restarts;
      const std::string note = "restarting (" + std::to_string(c.restarts) + " of " +
                               std::to_string(kMaxRestarts) + ") after it " + c.exit.describe();
      std::fprintf(c.log.get(), "twr-convoy: %s\n", note.c_str());
      if (echo_) std::printf("[%s] twr-convoy: %s\n", name.c_str(), note.c_str());
      if (c.out >= 0) close(c.out);
      c.out = -1;
      spawn(c);
      continue;
    }
    ended.push_back(name);
  }
  return ended;
}

void Supervisor::stop(const std::string& name, std::chrono::milliseconds grace) {
  Child& c = *children_.at(name);
  if (!c.exit.running) return;
  c.stopping = true;
  kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (c.exit.running && std::chrono::steady_clock::now() < deadline) poll(20);
  if (c.exit.running) {
    kill(c.pid, SIGKILL);
    while (c.exit.running) poll(20);
  }
}

bool Supervisor::stop_all(std::chrono::milliseconds grace) {
  bool killed = false;
  for (auto& [name, c] : children_) {
    if (c->exit.running) {
      c->stopping = true;
      kill(c->pid, SIGTERM);
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + grace;
  auto any_running = [&] {
    for (auto& [name, c] : children_) {
      if (c->exit.running) return true;
    }
    return false;
  };
  while (any_running() && std::chrono::steady_clock::now() < deadline) poll(20);
  for (auto& [name, c] : children_) {
    if (c->exit.running) {
      kill(c->pid, SIGKILL);
      killed = true;
    }
  }
  while (any_running()) poll(20);
  return killed;
}

std::vector<std::string> Supervisor::crashed_while_stopping() const {
  std::vector<std::string> out;
  for (const std::string& name : order_) {
    const Child& c = *children_.at(name);
    const int sig = c.exit.signal;
    if (c.stopping && !c.exit.running && sig != 0 && sig != SIGTERM && sig != SIGINT && sig != SIGKILL) {
      out.push_back(name);
    }
  }
  return out;
}

const Exit& Supervisor::exit_of(const std::string& name) const { return children_.at(name)->exit; }
int Supervisor::restarts_of(const std::string& name) const { return children_.at(name)->restarts; }
bool Supervisor::running(const std::string& name) const { return children_.at(name)->exit.running; }
std::vector<std::string> Supervisor::names() const { return order_; }

}  // namespace twr::launch
