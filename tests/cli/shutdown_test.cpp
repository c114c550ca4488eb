// The programs' stop signals (cli/shutdown.hpp): SIGINT, SIGTERM and SIGHUP set the flag
// the loops poll; a SIGHUP ignored at start (nohup) stays ignored. Each case runs in a
// forked child, so that the test process keeps its own dispositions and flag.
#include "cli/shutdown.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <functional>

namespace twr::cli {
namespace {

// The exit code of `body` run in a child process (-1 if it did not exit normally).
int in_child(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) _exit(body());
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

TEST(Shutdown, SigintSigtermAndSighupAskToStopAndNameTheSignal) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(sig);
    EXPECT_EQ(in_child([sig] {
                std::signal(SIGHUP, SIG_DFL);  // as a terminal starts a program (not nohup)
                install_shutdown_handlers();
                if (shutdown_requested()) return 2;
                raise(sig);  // handled: the child lives on to report
                return shutdown_requested() && shutdown_signal() == sig ? 0 : 1;
              }),
              0);
  }
}

TEST(Shutdown, ASighupIgnoredAtStartStaysIgnored) {
  EXPECT_EQ(in_child([] {
              std::signal(SIGHUP, SIG_IGN);  // as nohup starts a program
              install_shutdown_handlers();
              raise(SIGHUP);
              return shutdown_requested() ? 1 : 0;
            }),
            0);
}

TEST(Shutdown, Sigusr1CountsResumesAndDoesNotStop) {
  EXPECT_EQ(in_child([] {
              install_shutdown_handlers();
              raise(SIGUSR1);
              raise(SIGUSR1);
              return resume_requests() == 2 && !shutdown_requested() ? 0 : 1;
            }),
            0);
}

}  // namespace
}  // namespace twr::cli
