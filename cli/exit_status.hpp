#pragma once
// The exit status of a program given bad input on its command line.

#include <CLI/CLI.hpp>
#include <stdexcept>

namespace twr::cli {

/// Exit status for bad input (a flag and its value named on stderr).
inline constexpr int kBadInput = 2;

/// A flag's value that was accepted by the parser but cannot be used (the message names
/// the flag and the value).
struct BadFlag : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Prints what CLI11 prints for `e` (the help, or the error naming the flag and value)
/// and returns 0 for --help, kBadInput for an error.
inline int exit_status(CLI::App& app, const CLI::ParseError& e) {
  return app.exit(e) == 0 ? 0 : kBadInput;
}

}  // namespace twr::cli
