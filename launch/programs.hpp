#pragma once
// Where a program finds the project's other programs and scripts at run time, installed or
// in the build tree. Search order for a name ("twr-sim"):
//   1. the directory of this process's own executable (/proc/self/exe): an installed
//      program's siblings in bin/;
//   2. when this executable lies in the build tree it was built in: the path CMake built
//      the program at (the build's own program, never an installed one);
//   3. the directories of PATH.
// Nothing in an installed program points into the source or the build tree unless it
// runs from that build tree.

#include <filesystem>
#include <string>

namespace twr::launch {

/// This process's executable (/proc/self/exe, symbolic links resolved); empty if unknown.
std::filesystem::path self_executable();

/// True when self_executable() lies inside `build_dir` (find_program uses the build tree
/// this library was built in, TWR_BUILD_DIR).
bool runs_from(const std::filesystem::path& build_dir);

/// The program `name` by the search order above; `built_at` is where the build tree holds
/// it (empty: none). Throws std::runtime_error naming every place looked at when it is
/// found nowhere.
std::string find_program(const std::string& name, const std::string& built_at);

}  // namespace twr::launch
