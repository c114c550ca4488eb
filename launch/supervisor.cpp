#include "launch/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "launch/files.hpp"

extern char** environ;

namespace twr::launch {

struct Supervisor::Child {
  ChildSpec spec;
  pid_t pid = -1;
  int out = -1;  // read end of the child's stdout+stderr
  std::string partial, last_line;
  std::string log_path;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log{nullptr, &std::fclose};
  Exit exit;
  int restarts = 0;
  bool stopping = false;
  std::vector<pid_t> earlier_pids;  // of the runs before a restart (all ended)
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
  c->log_path = log;
  c->log.reset(std::fopen(log.c_str(), "we"));  // close-on-exec: no child inherits it
  if (!c->log) throw std::runtime_error("cannot write " + log);
  std::string command;  // the log names what was started, flags included
  for (const std::string& a : spec.argv) command += (command.empty() ? "" : " ") + a;
  std::fprintf(c->log.get(), "twr-convoy: command: %s\n", command.c_str());
  spawn(*c);
  order_.push_back(spec.name);
  children_[spec.name] = std::move(c);
}

void Supervisor::spawn(Child& c) {
  if (c.pid > 0) c.earlier_pids.push_back(c.pid);
  int fds[2] = {-1, -1};
  if (!c.spec.terminal && pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe: " + std::string(strerror(errno)));
  }
  int status_pipe[2] = {-1, -1};  // the child's exec error, if any (closed by a good exec)
  if (pipe2(status_pipe, O_CLOEXEC) != 0) {
    const int e = errno;
    for (int fd : fds) {
      if (fd >= 0) close(fd);
    }
    throw std::runtime_error("pipe: " + std::string(strerror(e)));
  }
  std::vector<char*> args;
  for (const std::string& a : c.spec.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const bool capture = !c.spec.terminal;
  // Written by the child (no allocation after fork) when its niceness cannot be set.
  const std::string nice_refused = "twr-convoy: " + c.spec.name + ": niceness " + std::to_string(c.spec.nice) +
                                   " not set (it needs CAP_SYS_NICE); running at the launcher's\n";
  const int out_fd = fds[1];
  const pid_t pid = fork();
  if (pid == 0) {
    // The child: async-signal-safe calls only until exec.
    // Ends with the launcher, even a SIGKILLed one (then no one else would stop it); if
    // the launcher died before this line, the death signal would never come: leave.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    if (capture) {
      // Its own process group: Ctrl-C reaches the launcher only, which then stops them all.
      setpgid(0, 0);
      dup2(out_fd, 1);
      dup2(out_fd, 2);
      const int null = open("/dev/null", O_RDONLY);
      if (null >= 0) dup2(null, 0);
    }
    if (c.spec.nice != 0 && setpriority(PRIO_PROCESS, 0, c.spec.nice) != 0) {
      [[maybe_unused]] const ssize_t n = write(2, nice_refused.data(), nice_refused.size());
    }
    execve(args[0], args.data(), environ);
    const int e = errno;
    [[maybe_unused]] const ssize_t n = write(status_pipe[1], &e, sizeof e);
    _exit(127);
  }
  const int fork_errno = errno;
  close(status_pipe[1]);
  if (fds[1] >= 0) close(fds[1]);
  int exec_errno = pid < 0 ? fork_errno : 0;
  if (pid > 0) {
    ssize_t n;
    while ((n = read(status_pipe[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
    }
    if (n != static_cast<ssize_t>(sizeof exec_errno)) exec_errno = 0;  // closed by exec: started
    if (exec_errno != 0) waitpid(pid, nullptr, 0);
  }
  close(status_pipe[0]);
  if (exec_errno != 0) {
    if (fds[0] >= 0) close(fds[0]);
    throw std::runtime_error("cannot start " + c.spec.name + " (" + c.spec.argv[0] + "): " + strerror(exec_errno));
  }
  c.pid = pid;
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
      if (c.partial.size() >= kMaxLine) break;  // written out below, then read on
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
    // A line from a terminal (a child through `ssh -tt`) ends with \r\n: the \r goes.
    const std::size_t end = nl > start && c.partial[nl - 1] == '\r' ? nl - 1 : nl;
    const std::string line = c.partial.substr(start, end - start);
    write_log(c, line.data(), line.size());
    c.last_line = line;
    if (echo_) std::printf("[%s] %s\n", c.spec.name.c_str(), line.c_str());
  }
  c.partial.erase(0, start);
  // A line that does not end: out in pieces of kMaxLine, so the buffer stays bounded.
  for (; c.partial.size() >= kMaxLine; c.partial.erase(0, kMaxLine)) {
    write_log(c, c.partial.data(), kMaxLine);
    if (echo_) std::printf("[%s] %.*s\n", c.spec.name.c_str(), static_cast<int>(kMaxLine), c.partial.c_str());
  }
  if (flush && !c.partial.empty()) {
    write_log(c, c.partial.data(), c.partial.size());
    if (echo_) std::printf("[%s] %s\n", c.spec.name.c_str(), c.partial.c_str());
    c.last_line = c.partial;
    c.partial.clear();
  }
  if (c.log) {
    errno = 0;
    if (std::fflush(c.log.get()) != 0 || std::ferror(c.log.get()) != 0) {
      const int error = errno;
      log_failures_.push_back("writing '" + c.log_path + "' failed: " + errno_text(error) + ": " +
                              c.spec.name + "'s output from then on is not in it");
      std::fprintf(stderr, "twr-convoy: error: %s\n", log_failures_.back().c_str());
      std::fflush(stderr);
      c.log.reset();  // written no more
    }
  }
  if (echo_) std::fflush(stdout);
}

void Supervisor::write_log(Child& c, const char* text, std::size_t n) {
  if (!c.log) return;  // it failed: said once (pump)
  std::fwrite(text, 1, n, c.log.get());
  std::fputc('\n', c.log.get());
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
      const std::string logged = "twr-convoy: " + note;
      write_log(c, logged.data(), logged.size());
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
std::vector<pid_t> Supervisor::ended_pids() const {
  std::vector<pid_t> out;
  for (const auto& [name, c] : children_) {
    out.insert(out.end(), c->earlier_pids.begin(), c->earlier_pids.end());
    if (!c->exit.running && c->pid > 0) out.push_back(c->pid);
  }
  return out;
}

const std::string& Supervisor::last_line_of(const std::string& name) const {
  return children_.at(name)->last_line;
}
int Supervisor::restarts_of(const std::string& name) const { return children_.at(name)->restarts; }
pid_t Supervisor::pid_of(const std::string& name) const { return children_.at(name)->pid; }
bool Supervisor::running(const std::string& name) const { return children_.at(name)->exit.running; }
std::vector<std::string> Supervisor::names() const { return order_; }

}  // namespace twr::launch
