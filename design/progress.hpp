#pragma once
// A one-line progress meter on stderr: percentage, rate and time left.

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace twr::design {

/// True when `stream` is a terminal.
bool is_terminal(std::FILE* stream);

class ProgressMeter {
 public:
  /// `unit` names what is counted ("cells"); nothing is printed unless `enabled`.
  ProgressMeter(std::string label, std::string unit, bool enabled, std::FILE* out = stderr);
  /// Redraws the line: "label: 42.0% (4200/10000 cells, 850 cells/s, ETA 7 s)".
  void update(std::size_t done, std::size_t total);
  /// Ends the line (with the elapsed time) when anything was drawn.
  void finish();
  ~ProgressMeter();

 private:
  std::string label_;
  std::string unit_;
  bool enabled_;
  bool drawn_ = false;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace twr::design
