#pragma once
// SIGINT / SIGTERM / SIGHUP handling for the long-running programs: the handler only sets
// a flag; loops poll it (their waits are short and bounded).

namespace twr::cli {

/// Installs handlers for SIGINT, SIGTERM and SIGHUP (idempotent). SIGHUP keeps an ignored
/// disposition it finds (a program started by nohup runs on after a hang-up).
void install_shutdown_handlers();
/// True once SIGINT, SIGTERM or SIGHUP has arrived.
bool shutdown_requested() noexcept;
/// The signal that asked for shutdown, or 0.
int shutdown_signal() noexcept;
/// Counts SIGUSR1 (installed with the shutdown handlers): a robot told to resume.
unsigned resume_requests() noexcept;

}  // namespace twr::cli
