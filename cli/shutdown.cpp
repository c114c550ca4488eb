#include "cli/shutdown.hpp"

#include <atomic>
#include <csignal>

namespace twr::cli {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs a lock-free flag");

std::atomic<unsigned> g_resume{0};

extern "C" void on_signal(int sig) { g_signal.store(sig); }
extern "C" void on_resume(int) { g_resume.fetch_add(1); }

}  // namespace

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  // Restart interrupted system calls: Fast DDS's shared-memory waits do not expect EINTR
  // (boost::interprocess throws on it, which would end the process).
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A hang-up (the terminal or the ssh -tt session gone) stops as SIGTERM does, unless
  // the program was started with SIGHUP ignored (nohup): that choice stays.
  struct sigaction hup {};
  if (sigaction(SIGHUP, nullptr, &hup) == 0 && hup.sa_handler != SIG_IGN)
    sigaction(SIGHUP, &sa, nullptr);
  sa.sa_handler = on_resume;
  sigaction(SIGUSR1, &sa, nullptr);
}

bool shutdown_requested() noexcept { return g_signal.load() != 0; }
int shutdown_signal() noexcept { return g_signal.load(); }
unsigned resume_requests() noexcept { return g_resume.load(); }

}  // namespace twr::cli
