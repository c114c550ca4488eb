#pragma once
// Exit codes shared by the programs: 0 done, 1 a failure while running, 2 a bad
// configuration (a flag, a YAML file, an id already in use): nothing was started.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <stdexcept>

namespace twr::cli {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitConfig = 2;

/// A flag's value that was accepted by the parser but cannot be used (the message names
/// the flag and the value): exits kExitConfig.
struct BadFlag : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Prints a CLI11 parse error (or the help) and returns 0 for --help, kExitConfig else.
inline int parse_exit(CLI::App& app, const CLI::ParseError& e) {
  return app.exit(e) == 0 ? 0 : kExitConfig;
}

/// For a `catch` of the program's whole run: prints "<program>: error: <what>" and
/// returns kExitConfig for std::invalid_argument (configuration), kExitFailure else.
inline int error_exit(const char* program, const std::exception& e) {
  std::fprintf(stderr, "%s: error: %s\n", program, e.what());
  return dynamic_cast<const std::invalid_argument*>(&e) != nullptr ? kExitConfig : kExitFailure;
}

}  // namespace twr::cli
