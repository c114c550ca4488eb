#pragma once
// --version for every program: "<program> <project version>", then (for a program on
// Fast DDS) the Fast DDS it runs on, comm::fastdds_version().

#include <CLI/CLI.hpp>
#include <string>

#include "twr/version.hpp"

namespace twr::cli {

/// The text --version prints: "<program> <version>" and `more` on the next line if given.
inline std::string version_text(const std::string& program, const std::string& more = "") {
  return program + " " + kVersion + (more.empty() ? "" : "\n" + more);
}

/// Adds --version to `app` (prints version_text(program, more) and exits 0).
inline void add_version_flag(CLI::App& app, const std::string& program,
                             const std::string& more = "") {
  app.set_version_flag("--version", version_text(program, more),
                       "print the version (and the Fast DDS version it runs on) and exit");
}

}  // namespace twr::cli
