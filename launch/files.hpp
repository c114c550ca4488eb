#pragma once
// The launcher's own files (the summary, the JUnit XML, the world file): every step of a
// write checked, and a file not written whole removed, never left cut.

#include <string>

namespace twr::launch {

/// "No space left on device (errno 28)" for errno `error`.
std::string errno_text(int error);

/// Writes `text` to `path` (created or truncated), checking the open, the write, the
/// flush and the close. Returns "" when all of it is on disk, else what failed, e.g.
/// "writing 'out/summary.json' failed: No space left on device (errno 28)"; a regular
/// file that was not written whole is removed.
std::string write_whole_file(const std::string& path, const std::string& text);

}  // namespace twr::launch
