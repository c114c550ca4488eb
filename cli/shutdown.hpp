#pragma once
// SIGINT / SIGTERM handling for the long-running programs: the handler only sets a flag;
// loops poll it (their waits are short and bounded).

namespace twr::cli {

/// Installs handlers for SIGINT and SIGTERM (idempotent).
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM has arrived.
bool shutdown_requested() noexcept;
/// The signal that asked for shutdown, or 0.
int shutdown_signal() noexcept;
/// Counts SIGUSR1 (installed with the shutdown handlers): a robot told to resume.
unsigned resume_requests() noexcept;

}  // namespace twr::cli
