#pragma once
// Small text helpers for messages.

#include <sstream>
#include <string>

namespace twr::cli {

/// A number for a message: "5", "0.25" (no trailing zeros).
inline std::string number_text(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

}  // namespace twr::cli
