#pragma once
// During-run gates: follows the world's recording as it is written (the world flushes it
// every 100 ms) and finds the first step at which a during-run expectation (`during:
// true`) is violated, so that the launcher can stop the run there.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "launch/expect.hpp"

namespace twr::launch {

class RecordingWatch {
 public:
  /// `expectations`: all of the run's; only those with `during` are checked.
  RecordingWatch(std::string path, const std::vector<Expectation>& expectations);

  /// Reads what was appended since the last call (complete lines only) and checks every
  /// complete step. Returns the first violation, once; nothing while the file is missing.
  /// Throws std::runtime_error for a header that is not a recording.
  std::optional<GateViolation> poll();

  /// Sim time of the newest complete step read [s]; NaN before one.
  double last_step_t() const { return last_t_; }

 private:
  struct Pos {
    double x, y;
  };
  std::optional<GateViolation> check_step();
  std::optional<GateViolation> line(const std::string& text);

  std::string path_;
  const std::vector<Expectation>& expectations_;
  std::vector<std::size_t> during_;  // indices of the during-run expectations
  std::uint64_t offset_ = 0;
  std::string partial_;
  bool header_ = false;
  bool done_ = false;
  double step_t_ = 0.0, last_t_;
  bool have_step_ = false;
  std::map<int, Pos> step_;    // robot -> position at step_t_
  std::map<int, int> target_;  // robot -> target (-1: leader)
};

}  // namespace twr::launch
