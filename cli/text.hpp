#pragma once
// Small text helpers for messages.

#include <charconv>
#include <sstream>
#include <string>

namespace twr::cli {

/// A number for a message: "5", "0.25" (no trailing zeros).
inline std::string number_text(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

/// A number for another program's argv: the shortest text that reads back as the same
/// double ("0.1", "1e+300").
inline std::string exact_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace twr::cli
